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
# $H$ that links a small pose error to a change in the readings. Why the bearing needs **atan2**, not atan,
# and why a bearing difference must be wrapped.

# %%
# %matplotlib inline
import numpy as np

from ekfteach import handout
from ekfteach.errata import box_jacobian, measure_atan, verdict
from ekfteach.example import worked_example
from ekfteach.filter import bearing_residual
from ekfteach.formatting import fmt, show
from ekfteach.models import measure, measurement_jacobian, numerical_jacobian
from ekfteach.plotting import plot_measurement

ex = worked_example()
show("landmarks m", ex["landmarks"], note="one row (m_x, m_y) each")
show("Q", ex["Q"], note="measurement covariance (ERRATA.md, M5)")

# %% [markdown]
# ## Steps 8-10: from a pose to a reading
# $\delta = m - (x, y)$, $q = \delta^T\delta$, $\hat z = [\sqrt q,\ \mathrm{atan2}(\delta_y, \delta_x) - \theta]$.
# Readings are rows $[r, \psi]$, one per landmark.

# %%
show("z (noise-free, from the true pose)", ex["z_true"])
show("z (noisy: what it sees)", ex["z_noisy"])
show("z_hat (from mu_hat: what it expects)", ex["z_hat"])
plot_measurement(ex)

# %% [markdown]
# ## Why atan2
# $\arctan(\delta_y/\delta_x)$ cannot tell a landmark in front from one behind: $(-6, 5)$ and $(6, -5)$
# give the same ratio. The handout's readings were computed with atan (ERRATA.md, M2): its noise-free
# $z$ is reproduced digit for digit by atan from its printed true pose, and the bearings to landmarks 2
# and 3 (behind the robot) are off by exactly $\pi$.

# %%
pose = handout.PRINTED["true_pose"]
z_atan = np.array([measure_atan(pose, m) for m in ex["landmarks"]])
z_atan2 = np.array([measure(pose, m) for m in ex["landmarks"]])
show("atan  bearings", z_atan[:, 1], 2)
show("atan2 bearings", z_atan2[:, 1], 2)
show("printed       ", handout.PRINTED["z_true"][:, 1], 2)
print("printed z against atan:", verdict("z_true", z_atan), "| against atan2:", verdict("z_true", z_atan2))

# %% [markdown]
# ## Wrap-around
# A landmark straight behind the robot has a bearing near $\pm\pi$. A reading of $-3.10$ against an
# expected $+3.10$ is an innovation of $+0.08$ rad, not $-6.20$: the filter wraps every bearing
# difference (`bearing_residual`). Without the wrap one reading would throw the heading round the circle.

# %%
z, z_hat = np.array([5.0, -3.10]), np.array([5.0, 3.10])
show("z - z_hat, unwrapped", z - z_hat, 2)
show("z - z_hat, wrapped  ", bearing_residual(z, z_hat), 2)

# %% [markdown]
# ## Step 11: the measurement Jacobian
# The textbook Jacobian is $H = \begin{bmatrix} -\delta_x/\sqrt q & -\delta_y/\sqrt q & 0 \\ \delta_y/q & -\delta_x/q & -1\end{bmatrix}$.
# The handout's box prints other signs and divides the $-1$ by $q$; a finite difference shows which one is
# the derivative. (The handout's printed $H$ are for other landmarks; see notebook 06.)

# %%
for i, m in enumerate(ex["landmarks"], 1):
    show(f"H^{i}", ex["H"][i - 1], 3)
m = ex["landmarks"][0]
H_num = numerical_jacobian(lambda x: measure(x, m), ex["mu_pred"], angle_rows=(1,))
print("largest |H - finite difference|, textbook:", f"{np.max(np.abs(ex['H'][0] - H_num)):.1e}",
      "| box as printed:", f"{np.max(np.abs(box_jacobian(ex['mu_pred'], m) - H_num)):.2f}")

# %% [markdown]
# ## Exercises
# 1. Move landmark 1 to `(1.0, 5.0)`, straight to the robot's left. What are $\hat z$ and $H$? Which
#    column of $H$'s first row is zero, and what does that say about what the range tells you?
# 2. Put the robot at `[0, 0, np.pi - 0.01]` and a landmark at `(-5, 0.1)`. Compute the bearing with
#    `measure` and with `measure_atan`. Which one is right?
# 3. Halve the distance to every landmark. How do the entries of $H$'s bearing row change, and why does a
#    near landmark pin down the position better?
