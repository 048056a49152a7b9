# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 02 · The range-bearing measurement model
#
# **What this teaches.** Algorithm 1, steps 6-11: what the robot *sees* (readings from its true pose,
# with noise $Q$), what it *expects* to see from where it thinks it is ($\hat z$), and the Jacobian
# $H$ that links a small pose error to a change in the readings, derived here the way
# [notebook 01](01_prediction.ipynb) derives $F$ and $G$. Why the bearing needs **atan2**, not atan,
# and why a bearing difference must be wrapped.
#
# Needs from before: the predicted pose $\hat\mu = [1, 0, 0]$ and the true pose of
# [notebook 01](01_prediction.ipynb) (recomputed here by `worked_example`).

# %%
# %matplotlib inline
# %config InlineBackend.figure_formats = ["png"]
import numpy as np

from ekfteach.lecture import handout
from ekfteach.lecture.errata import box_jacobian, measure_atan, verdict
from ekfteach.lecture.example import worked_example
from ekfteach.lecture.exercises import check_answer
from ekfteach.core.filter import bearing_residual
from ekfteach.presentation.formatting import agree, fmt, number, show
from ekfteach.core.models import measure, measurement_jacobian, numerical_jacobian
from ekfteach.presentation.plotting import plot_measurement

ex = worked_example()
show("landmarks m", ex["landmarks"], note="one row (m_x, m_y) each, in m")

# %% [markdown]
# ## step 6 the measurement covariance
# $Q$ is the covariance of one reading $[r, \psi]$: variances of the range (m$^2$) and of the bearing (rad$^2$).
# The handout writes $Q = \mathrm{diag}(\sigma_r, \sigma_\psi)$ with standard-deviation names but uses the
# entries as variances, and never prints its value; $\mathrm{diag}(0.001, 0.001)$ is the one its numbers imply
# (mistake M5 in [the errata](../docs/errata.md)).

# %%
show("Q", ex["Q"], note="measurement covariance per landmark (M5)")

# %% [markdown]
# ## steps 7 to 10 from a pose to a reading
# For every landmark (step 7): $\delta = m - (x, y)$ (step 8; the box calls it $\sigma$), $q = \delta^T\delta$
# (step 9), $\hat z = [\sqrt q,\ \mathrm{atan2}(\delta_y, \delta_x) - \theta]$ (step 10; `ekfteach.core.models.measure`).
# Readings are rows $[r, \psi]$ (m, rad), one per landmark. In the figure the true pose (filled) and
# $\hat\mu$ (hollow) are 0.1 m apart; the inset shows them.

# %%
show("z (noise-free, from the true pose)", ex["z_true"])
show("z (noisy: what it sees)", ex["z_noisy"])
show("z_hat (from mu_hat: what it expects)", ex["z_hat"])
plot_measurement(ex)

# %% [markdown]
# ## Why atan2
# $\arctan(\delta_y/\delta_x)$ cannot tell a landmark in front from one behind: $(-6, 5)$ and $(6, -5)$
# give the same ratio. The handout's readings were computed with atan (mistake M2): its noise-free
# $z$ is reproduced digit for digit by atan from its printed true pose, and the bearings to landmarks 2
# and 3 (behind the robot) are off by exactly $\pi$.

# %%
pose = handout.PRINTED["true_pose"]
z_atan = np.array([measure_atan(pose, m) for m in ex["landmarks"]])
z_atan2 = np.array([measure(pose, m) for m in ex["landmarks"]])
show("atan  bearings", z_atan[:, 1], 3)
show("atan2 bearings", z_atan2[:, 1], 3)
print("printed noise-free z, [r psi] per landmark:", handout.PRINTED_TEXT["z_true"])
print("printed z against atan:", verdict("z_true", z_atan), "| against atan2:", verdict("z_true", z_atan2))

# %% [markdown]
# ## Wrap-around
# A landmark straight behind the robot has a bearing near $\pm\pi$. A reading of $-3.10$ against an
# expected $+3.10$ is an innovation of $+0.08$ rad, not $-6.20$: the filter wraps every bearing
# difference (`ekfteach.core.filter.bearing_residual`). Without the wrap one reading would throw the heading
# round the circle.

# %%
z, z_hat = np.array([5.0, -3.10]), np.array([5.0, 3.10])
show("z - z_hat, unwrapped", z - z_hat, 3)
show("z - z_hat, wrapped  ", bearing_residual(z, z_hat), 3)

# %% [markdown]
# ## step 11 the measurement jacobian
# Differentiate step 10 as [notebook 01](01_prediction.ipynb) differentiates step 2. With
# $\delta_x = m_x - x$, $\delta_y = m_y - y$ and $r = \sqrt q$:
#
# * range: $\partial r/\partial x = \frac{1}{2\sqrt q}\,\partial q/\partial x = \frac{2\delta_x \cdot (-1)}{2\sqrt q} = -\delta_x/\sqrt q$,
#   likewise $\partial r/\partial y = -\delta_y/\sqrt q$, and $\partial r/\partial\theta = 0$ (turning on the spot
#   does not change a distance);
# * bearing: $\frac{d}{du}\mathrm{atan2}(\delta_y, \delta_x) = (\delta_x\,\partial\delta_y/\partial u - \delta_y\,\partial\delta_x/\partial u)/q$,
#   so $\partial\psi/\partial x = (\delta_x \cdot 0 - \delta_y \cdot (-1))/q = \delta_y/q$,
#   $\partial\psi/\partial y = (\delta_x \cdot (-1) - 0)/q = -\delta_x/q$, and $\partial\psi/\partial\theta = -1$.
#
# $$H = \begin{bmatrix} -\delta_x/\sqrt q & -\delta_y/\sqrt q & 0 \\ \delta_y/q & -\delta_x/q & -1\end{bmatrix}$$
#
# (`ekfteach.core.models.measurement_jacobian`). The handout's box prints other signs and divides the $-1$ by
# $q$; a finite difference shows which one is the derivative. (The handout's printed $H$ belong to other
# landmarks than their labels say: mistakes M3 and M4, [notebook 06](06_errata.ipynb).)

# %%
for i, m in enumerate(ex["landmarks"], 1):
    show(f"H^{i}", ex["H"][i - 1], 3)
m = ex["landmarks"][0]
H_num = numerical_jacobian(lambda x: measure(x, m), ex["mu_pred"], angle_rows=(1,))
print("landmark 1, textbook H and finite difference:", agree(ex["H"][0], H_num, 1e-6))
print("landmark 1, box as printed and finite difference:", agree(box_jacobian(ex["mu_pred"], m), H_num, 1e-6))

# %% [markdown]
# ## Exercises
# Each exercise has a cell to start from; numeric answers go into the `answer_...` name, checked below it.
# The answers are hidden under **Answer** and in collapsed solution cells: try first.
#
# **1.** Move landmark 1 to `(1.0, 5.0)`, straight to the robot's left (from $\hat\mu = [1, 0, 0]$). What are
# $\hat z$ and $H$? Which entry of $H$'s first (range) row is zero, and what does that say about what the
# range tells you?

# %%
m_left = np.array([1.0, 5.0])

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_02_1 = measurement_jacobian(ex["mu_pred"], m_left)

# %%
show("z_hat", measure(ex["mu_pred"], m_left))
print(check_answer("02.1", answer_02_1))

# %% [markdown]
# <details><summary>Answer</summary>
#
# $\hat z = [5, \pi/2]$ and $H = \begin{bmatrix} 0 & -1 & 0 \\ 0.2 & 0 & -1\end{bmatrix}$. The range row has a
# zero in the $x$ column: moving along $x$ (across the line of sight) does not change the distance to first
# order, so the range says nothing about $x$ here; only the bearing (0.2 rad per m) does.
# </details>
#
# **2.** Put the robot at `[0, 0, np.pi - 0.01]` and a landmark at `(-5, 0.1)`. Compute the bearing with
# `measure` and with `measure_atan`. Which one is right? Give the right bearing.

# %%
robot, landmark = np.array([0.0, 0.0, np.pi - 0.01]), np.array([-5.0, 0.1])

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_02_2 = measure(robot, landmark)[1]

# %%
print(check_answer("02.2", answer_02_2))

# %% [markdown]
# <details><summary>Answer</summary>
#
# `measure` gives $-0.0100$ rad: the robot faces $-x$ and the landmark is almost straight ahead, slightly to
# the right. `measure_atan` gives $-3.1516$ rad, off by $\pi$, because $\arctan(0.1/-5)$ puts the landmark in
# front of a robot facing $+x$.
# </details>
#
# **3.** Halve the distance to every landmark (landmark $i$ at $\hat\mu_{x,y} + (m_i - \hat\mu_{x,y})/2$). How do
# the entries of $H$'s bearing row change? Give the bearing row for landmark 1 at half the distance, and
# say why a near landmark pins down the position better.

# %%
near = ex["mu_pred"][:2] + (ex["landmarks"] - ex["mu_pred"][:2]) / 2

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_02_3 = measurement_jacobian(ex["mu_pred"], near[0])[1]

# %%
print(check_answer("02.3", answer_02_3))

# %% [markdown]
# <details><summary>Answer</summary>
#
# The $x$ and $y$ entries of the bearing row double ($\delta/q$ scales as one over the distance): for
# landmark 1 they go from $[0.122, -0.0976]$ to $[0.244, -0.195]$, and the $-1$ for $\theta$ stays. The
# range row does not change (it is a unit vector). A bearing error of 0.03 rad is 0.03 m of position at 1 m
# but 0.3 m at 10 m: the same angular noise says more about where you are when the landmark is near.
# </details>
