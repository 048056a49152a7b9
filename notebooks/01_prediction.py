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
# # 01 · The motion model and the prediction step
#
# **What this teaches.** Algorithm 1, steps 2-5 of the handout: where the robot *thinks* it is after a
# command, where it *actually* is, and how the EKF's covariance grows, $\hat\Sigma = F \Sigma F^T + G R G^T$.
# We derive $F$ and $G$, check them against finite differences, and look at the linearisation: a cloud of
# poses the robot may really have reached, against the predicted 95 % ellipse.
#
# Every number is computed by `ekfteach`; the handout's printed values appear only to be compared
# (the handout's mistakes are listed in [the errata](../docs/errata.md) and reproduced in
# [notebook 06](06_errata.ipynb)). The lecture's **R** is the control covariance and its **Q** the
# measurement covariance (filterpy swaps the letters; see the table in `ekfteach.core.filter`).
# The series starts at [the index](00_index.ipynb); this notebook needs nothing before it.

# %%
# %matplotlib inline
# %config InlineBackend.figure_formats = ["png"]
import numpy as np

from ekfteach.lecture import handout
from ekfteach.presentation.ellipse import inside_fraction
from ekfteach.lecture.errata import verdict
from ekfteach.lecture.example import worked_example
from ekfteach.lecture.exercises import check_answer
from ekfteach.presentation.formatting import agree, fmt, show
from ekfteach.core.models import motion, motion_jacobians, numerical_jacobian
from ekfteach.presentation.plotting import plot_prediction_cloud
from ekfteach.studies.simulation import sample_motion

ex = worked_example()  # the reference case (see the errata)
show("mu_0", ex["mu0"])
show("u_1", ex["u"], note="commanded [T, phi]: T in m, phi in rad")
show("R", ex["R"], note="control covariance: variances of T (m^2) and phi (rad^2)")

# %% [markdown]
# ## step 2 the motion model
# The robot runs the motion model (`ekfteach.core.models.motion`) with the **commanded** control
# $u = [T, \phi]$: turn by $\phi$, then drive $T$ along the new heading. The world applies the **actual**
# control $u + c$, with $c \sim N(0, R)$. The handout prints $c = [0.017, -0.013]$ but
# $u_{actual} = [1.017, -0.103]$: the typo is in $c$ (mistake M1 in [the errata](../docs/errata.md)), so the
# reference case uses $c = u_{actual} - u_1$.

# %%
mu_hat = motion(ex["mu0"], ex["u"])
true_pose = motion(ex["mu0"], ex["u_actual"])
show("c", ex["c"])
show("mu_hat", mu_hat, note="step 2, where it thinks it is [m, m, rad]")
show("true pose", true_pose, note="where it actually is")
show("printed true pose", handout.PRINTED["true_pose"], note=verdict("true_pose", true_pose))

# %% [markdown]
# ## steps 3 and 4 the motion jacobians
# Step 2 is $x' = x + T\cos(\theta+\phi)$, $y' = y + T\sin(\theta+\phi)$, $\theta' = \theta + \phi$.
# $F$ holds its derivatives with respect to the pose $(x, y, \theta)$ and $G$ with respect to the control
# $(T, \phi)$, one row per output $x', y', \theta'$. For example $\partial x'/\partial\theta = -T\sin(\theta+\phi)$
# and $\partial x'/\partial\phi = -T\sin(\theta+\phi)$ too: turning the robot before it drives, or turning the
# command, moves it the same way.
#
# $$F = \begin{bmatrix} 1 & 0 & -T\sin(\theta+\phi) \\ 0 & 1 & T\cos(\theta+\phi) \\ 0 & 0 & 1\end{bmatrix},\quad
# G = \begin{bmatrix} \cos(\theta+\phi) & -T\sin(\theta+\phi) \\ \sin(\theta+\phi) & T\cos(\theta+\phi) \\ 0 & 1\end{bmatrix}$$
#
# `ekfteach.core.models.motion_jacobians` computes both. A central finite difference of the motion model
# (step $10^{-6}$; its own error is about $10^{-10}$) checks them, here and at a pose where the heading is
# near $\pm\pi$.

# %%
F, G = motion_jacobians(ex["mu0"], ex["u"])
show("F", F, note="step 3")
show("G", G, note="step 4")
print("printed F:", verdict("F", F), "| printed G:", verdict("G", G))
for mu, u in [(ex["mu0"], ex["u"]), (np.array([2.0, -1.0, 3.1]), np.array([0.7, 0.2]))]:
    F_num = numerical_jacobian(lambda x: motion(x, u), mu, angle_rows=(2,))
    G_num = numerical_jacobian(lambda v: motion(mu, v), u, angle_rows=(2,))
    F_a, G_a = motion_jacobians(mu, u)
    print(f"at mu = {fmt(mu, 2)}, u = {fmt(u, 2)}: F and finite difference {agree(F_a, F_num, 1e-6)}; "
          f"G and finite difference {agree(G_a, G_num, 1e-6)}")

# %% [markdown]
# ## step 5 the predicted covariance
# $\hat\Sigma = F\Sigma F^T + G R G^T$ (`LectureEKF.predict`). Starting from $\Sigma_0 = 0$, all uncertainty
# comes from the control: $\hat\Sigma = G R G^T$. Its $y$ and $\theta$ entries are equal: after $u = [1, 0]$
# from $\theta = 0$ both are driven by $\phi$ alone, so $\hat\Sigma$ has rank 2. That is correct, although it
# looks odd.

# %%
Sigma_hat = F @ ex["Sigma0"] @ F.T + G @ ex["R"] @ G.T
show("Sigma_hat", Sigma_hat, note="step 5")
print("printed Sigma_hat:", verdict("Sigma_pred", Sigma_hat), "| rank:", np.linalg.matrix_rank(Sigma_hat))

# %% [markdown]
# ## The linearisation, seen
# Draw 2000 actual controls $u + c$ (seed 0) and push each through the motion model: the green cloud is
# where the robot may really be. The vermillion curve is the EKF's 95 % ellipse of $(x, y)$ (chi-square
# quantile with 2 degrees of freedom). With small heading noise the cloud fills the ellipse; a larger $\phi$
# noise bends it into a banana the ellipse cannot follow ([notebook 08](08_linearisation.ipynb)).

# %%
SEED = 0
samples = sample_motion(ex["mu0"], ex["u"], ex["R"], 2000, seed=SEED)
plot_prediction_cloud(samples, mu_hat, Sigma_hat, confidence=0.95)

# %% [markdown]
# ## Exercises
# Each exercise has a cell to start from. Where the answer is a number, write it into the `answer_...`
# name and run the check below it; the answer itself is hidden under **Answer** (or in a collapsed
# solution cell): try first.
#
# **1.** Turn left, then drive: `u = [1, pi/2]` from $\mu_0 = 0$, $\Sigma_0 = 0$. Compute $\hat\Sigma$ with
# `motion_jacobians`. Which entries are now equal (or opposite), and why?

# %%
u_turn = np.array([1.0, np.pi / 2])
F_turn, G_turn = motion_jacobians(ex["mu0"], u_turn)

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_01_1 = F_turn @ ex["Sigma0"] @ F_turn.T + G_turn @ ex["R"] @ G_turn.T

# %%
print(check_answer("01.1", answer_01_1))

# %% [markdown]
# <details><summary>Answer</summary>
#
# $\hat\Sigma = \begin{bmatrix} 0.01 & 0 & -0.01 \\ 0 & 0.01 & 0 \\ -0.01 & 0 & 0.01\end{bmatrix}$. The robot now
# drives along $+y$: the noise on $T$ moves it along $y$ only, and the heading noise moves it sideways,
# along $x$, and turns it. A heading error to the left (positive) pushes it to $-x$, so $x$ and $\theta$ are
# perfectly anti-correlated: $\Sigma_{x\theta} = -\Sigma_{xx} = -\Sigma_{\theta\theta}$. It is the same
# rank-2 structure as before, with the roles of $x$ and $y$ swapped.
# </details>
#
# **2.** Multiply the heading variance in $R$ by 100 (`R = np.diag([0.01, 1.0])`, a heading standard
# deviation of 1 rad) and redraw the cloud with seed 0. What fraction of samples lands inside the 95 %
# ellipse now (the title says)? Why is it not 95 %?

# %%
R_wide = np.diag([0.01, 1.0])
_, G_wide = motion_jacobians(ex["mu0"], ex["u"])
samples_wide = sample_motion(ex["mu0"], ex["u"], R_wide, 2000, seed=SEED)
plot_prediction_cloud(samples_wide, mu_hat, G_wide @ R_wide @ G_wide.T, confidence=0.95)

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_01_2 = inside_fraction(samples_wide[:, :2], mu_hat[:2], (G_wide @ R_wide @ G_wide.T)[:2, :2])  # the title's

# %%
print(check_answer("01.2", answer_01_2))

# %% [markdown]
# <details><summary>Answer</summary>
#
# About 51 % (1019 of the 2000 samples with seed 0, 50.95 %, which the title rounds to 50.9 %; another seed moves it by about one binomial standard error,
# $\sqrt{0.51 \cdot 0.49 / 2000} \approx 1.1$ %). The true poses lie on an arc of radius $T = 1$ around the start; the
# ellipse is the tangent at $\phi = 0$, a flat ellipse through $(1, 0)$ that is much too long in $y$ and
# too thin in $x$. Samples with a large $|\phi|$ sit at $x = \cos\phi < 1$, left of the ellipse. The 95 % holds
# only for a linear model.
# </details>
#
# **3.** Predict five times in a row with the commanded `u = [1, 0]` (start from $\mu_0, \Sigma_0$; use
# `motion` and $F\hat\Sigma F^T + G R G^T$ in a loop). Give $\Sigma_{yy}$ after 3 predictions. Does the
# standard deviation of $y$ grow linearly with the number of steps, or faster?

# %%
mu_k, Sigma_k = ex["mu0"], ex["Sigma0"]
# for k in range(5): ... F_k, G_k = motion_jacobians(mu_k, ex["u"]) ...

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_01_3 = 0.14  # 0.01 (1 + 4 + 9): the y variances after 1, 2, 3 steps are 0.01, 0.05, 0.14

# %%
print(check_answer("01.3", answer_01_3))

# %% [markdown]
# <details><summary>Answer</summary>
#
# $\Sigma_{yy}$ = 0.01, 0.05, 0.14, 0.30, 0.55 after 1 to 5 steps: $0.01\sum_{k=1}^n k^2 \approx 0.01\,n^3/3$. The
# standard deviation grows like $n^{1.5}$, faster than linearly: each step's heading error keeps turning
# every later step sideways, so an error made early is carried, and grows, for the rest of the drive.
# </details>
