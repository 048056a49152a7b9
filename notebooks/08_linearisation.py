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
# # 08 · Where linearisation breaks
#
# **What this teaches.** The EKF replaces the curved motion and measurement models by their tangents
# (steps 3, 4 and 11). That is good while the uncertainty is small against the curvature. Here we watch
# it fail: the cloud of possible poses against the EKF's ellipse as the heading noise grows; the same for a
# measurement update; a single landmark, which cannot fix the pose; and a landmark behind the robot, where
# the bearing crosses $\pm\pi$.

# %%
# %matplotlib inline
import numpy as np

from ekfteach import LectureEKF
from ekfteach.ellipse import inside_fraction
from ekfteach.formatting import show
from ekfteach.linearisation import sampled_posterior_mean
from ekfteach.models import measure
from ekfteach.plotting import plot_prediction_cloud, plot_update_sequence
from ekfteach.simulation import sample_motion

SEED = 0
mu0, u = np.zeros(3), np.array([1.0, 0.0])

# %% [markdown]
# ## The prediction: heading noise bends the cloud
# One step of $T = 1$: with a heading standard deviation of 0.1 rad the samples fill the ellipse; at
# 0.8 rad they lie on an arc (a banana) and the ellipse, straight by construction, covers the wrong place.

# %%
for std_phi in [0.1, 0.4, 0.8, 1.2]:
    R = np.diag([0.01, std_phi ** 2])
    ekf = LectureEKF(mu0, np.zeros((3, 3)), R, np.eye(2))
    ekf.predict(u)
    s = sample_motion(mu0, u, R, 4000, seed=SEED)
    print(f"heading std {std_phi:.1f} rad: {100 * inside_fraction(s[:, :2], ekf.mu[:2], ekf.Sigma[:2, :2]):5.1f} % "
          f"of samples inside the 95 % ellipse; sample mean x {s[:, 0].mean():.3f} vs EKF {ekf.mu[0]:.3f}")

# %%
R = np.diag([0.01, 0.8 ** 2])
ekf = LectureEKF(mu0, np.zeros((3, 3)), R, np.eye(2))
ekf.predict(u)
plot_prediction_cloud(sample_motion(mu0, u, R, 4000, seed=SEED), ekf.mu, ekf.Sigma, 0.95)

# %% [markdown]
# ## The measurement update: a near landmark and a wide prior
# The update linearises the bearing at the estimate. With a landmark 1.5 m away and a prior spread of
# 0.5 m the bearing's curvature is large over the ellipse; the EKF's posterior mean can land away from the
# truth. We compare against importance-weighted prior samples (the exact posterior, numerically).

# %%
def posterior_check(distance, prior_std):
    """EKF posterior mean against the sampled exact one, for a truth at the origin."""
    Sigma, Q = np.diag([prior_std ** 2, prior_std ** 2, 0.01]), np.diag([0.01, 0.0025])
    m = np.array([distance, 0.0])
    z = measure(np.zeros(3), m)
    ekf = LectureEKF(np.zeros(3), Sigma, np.eye(2), Q)
    ekf.update_landmark(z, m)
    return ekf.mu, sampled_posterior_mean(np.zeros(3), Sigma, z, m, Q, n=20000, seed=SEED)


for distance, prior_std in [(10.0, 0.1), (10.0, 0.5), (1.5, 0.5)]:
    mu_ekf, mu_exact = posterior_check(distance, prior_std)
    print(f"landmark at {distance:4.1f} m, prior std {prior_std}: |EKF mean - sampled posterior mean| "
          f"= {np.max(np.abs(mu_ekf - mu_exact)):.3f}")

# %% [markdown]
# ## One landmark: the pose is not observable
# A single range-bearing reading constrains two of the three pose coordinates. The robot can slide along a
# circle around the landmark, turning to keep the same bearing, and see exactly the same reading. The
# direction that stays uncertain is the eigenvector of the posterior $\Sigma$ with the largest eigenvalue.

# %%
Sigma0 = np.diag([0.25, 0.25, 0.1])
m = np.array([5.0, 0.0])
ekf = LectureEKF(np.zeros(3), Sigma0, np.eye(2), np.diag([0.001, 0.001]))
ekf.update_landmark(measure(np.zeros(3), m), m)
vals, vecs = np.linalg.eigh(ekf.Sigma)
show("eigenvalues of Sigma after one landmark", vals, 5)
show("most uncertain direction [x, y, theta]", vecs[:, -1] * np.sign(vecs[1, -1]), 3)
print("moving along y by d while turning by d/5 keeps the reading:",
      np.allclose(measure(np.zeros(3), m), measure(np.array([0, 0.01, 0.01 / 5]), m), atol=1e-4))
plot_update_sequence(np.zeros(3), Sigma0, [{"mu": ekf.mu, "Sigma": ekf.Sigma}], ["after one landmark"],
                     np.zeros(3), 0.95, "One landmark at (5, 0)")

# %% [markdown]
# ## A landmark behind the robot
# Behind the robot the bearing is near $\pm\pi$, where it wraps. With the wrapped innovation the update is
# as good as anywhere else; without it the filter would see an innovation of about $2\pi$.

# %%
m_behind = np.array([-5.0, 0.02])
truth = np.array([0.0, 0.05, 0.0])
z = measure(truth, m_behind)
ekf = LectureEKF(np.zeros(3), np.diag([0.01, 0.01, 0.01]), np.eye(2), np.diag([0.001, 0.001]))
ekf.update_landmark(z, m_behind)
show("reading [r, psi]", z)
show("z_hat", ekf.z_hat)
show("innovation (wrapped)", ekf.innovation)
show("unwrapped it would be", z - ekf.z_hat)

# %% [markdown]
# ## Exercises
# 1. In the prediction cell, drive further (`u = [3, 0]`). Does the ellipse break at a smaller heading noise?
# 2. In `posterior_check`, find the prior spread at which the EKF error passes 0.05 for a landmark 3 m away.
# 3. Add a second landmark at `(0, 5)` in the one-landmark cell. Which eigenvalue collapses?
