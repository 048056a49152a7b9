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
# Every number is computed by `ekfteach`; the handout's printed values appear only to be compared.
# The lecture's **R** is the control covariance and its **Q** the measurement covariance (filterpy swaps the
# letters; see `ekfteach.filter`).

# %%
# %matplotlib inline
import numpy as np

from ekfteach import handout
from ekfteach.errata import verdict
from ekfteach.example import worked_example
from ekfteach.formatting import fmt, show
from ekfteach.models import motion, motion_jacobians, numerical_jacobian
from ekfteach.plotting import plot_prediction_cloud
from ekfteach.simulation import sample_motion

ex = worked_example()  # the reference case of ERRATA.md
show("mu_0", ex["mu0"])
show("u_1", ex["u"], note="commanded [T, phi]")
show("R", ex["R"], note="control covariance")

# %% [markdown]
# ## Step 2: where the robot thinks it is, and where it is
# The robot runs the motion model with the **commanded** control. The world applies the **actual** control
# $u + c$, with $c \sim N(0, R)$. The handout prints $c = [0.017, -0.013]$ but $u_{actual} = [1.017, -0.103]$:
# the typo is in $c$ (ERRATA.md, M1), so the reference case uses $c = u_{actual} - u_1$.

# %%
mu_hat = motion(ex["mu0"], ex["u"])
true_pose = motion(ex["mu0"], ex["u_actual"])
show("c", ex["c"])
show("mu_hat", mu_hat, note="step 2, where it thinks it is")
show("true pose", true_pose, note="where it actually is")
show("printed true pose", handout.PRINTED["true_pose"], note=verdict("true_pose", true_pose))

# %% [markdown]
# ## Steps 3-4: the Jacobians F and G
# Differentiating step 2, $x' = x + T\cos(\theta+\phi)$, $y' = y + T\sin(\theta+\phi)$, $\theta' = \theta + \phi$:
#
# $$F = \begin{bmatrix} 1 & 0 & -T\sin(\theta+\phi) \\ 0 & 1 & T\cos(\theta+\phi) \\ 0 & 0 & 1\end{bmatrix},\quad
# G = \begin{bmatrix} \cos(\theta+\phi) & -T\sin(\theta+\phi) \\ \sin(\theta+\phi) & T\cos(\theta+\phi) \\ 0 & 1\end{bmatrix}$$
#
# A central finite difference of the motion model checks them, here and at a pose where the heading is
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
    print(f"at mu = {fmt(mu, 2)}, u = {fmt(u, 2)}: largest |F - finite difference| < 1e-8: {bool(np.max(np.abs(F_a - F_num)) < 1e-8)}, "
          f"|G - finite difference| < 1e-8: {bool(np.max(np.abs(G_a - G_num)) < 1e-8)}")

# %% [markdown]
# ## Step 5: the predicted covariance
# Starting from $\Sigma_0 = 0$, all uncertainty comes from the control: $\hat\Sigma = G R G^T$. Its
# $y$ and $\theta$ entries are equal: after $u = [1, 0]$ from $\theta = 0$ both are driven by $\phi$
# alone, so $\hat\Sigma$ has rank 2. That is correct, although it looks odd.

# %%
Sigma_hat = F @ ex["Sigma0"] @ F.T + G @ ex["R"] @ G.T
show("Sigma_hat", Sigma_hat, note="step 5")
print("printed Sigma_hat:", verdict("Sigma_pred", Sigma_hat), "| rank:", np.linalg.matrix_rank(Sigma_hat))

# %% [markdown]
# ## The linearisation, seen
# Draw 2000 actual controls $u + c$ and push each through the motion model: the green cloud is where the
# robot may really be. The red curve is the EKF's 95 % ellipse of $(x, y)$ (chi-square quantile with
# 2 degrees of freedom). With small heading noise the cloud fills the ellipse; a larger $\phi$ noise bends it
# into a banana the ellipse cannot follow (notebook 08).

# %%
SEED = 0
samples = sample_motion(ex["mu0"], ex["u"], ex["R"], 2000, seed=SEED)
plot_prediction_cloud(samples, mu_hat, Sigma_hat, confidence=0.95)

# %% [markdown]
# ## Exercises
# 1. Set `u = np.array([1.0, np.pi / 2])` (turn left, then drive) and recompute $F$, $G$ and $\hat\Sigma$.
#    Which entries of $\hat\Sigma$ are now equal, and why?
# 2. Multiply the heading variance in $R$ by 100 (`R = np.diag([0.01, 1.0])`) and redraw the cloud. What
#    fraction of samples lands inside the 95 % ellipse now (the title says)? Why is it not 95 %?
# 3. Predict twice in a row (`motion(motion(mu, u), u)` and $F \hat\Sigma F^T + G R G^T$). Does the
#    uncertainty in $y$ grow linearly with the number of steps, or faster?
