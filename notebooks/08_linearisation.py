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
from ekfteach.formatting import fmt, show
from ekfteach.figures import heading_banana, one_landmark
from ekfteach.linearisation import sampled_posterior_mean, single_landmark_posterior
from ekfteach.models import measure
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
heading_banana(seed=SEED, confidence=0.95, heading_std=0.8)

# %% [markdown]
# ## The measurement update: a near landmark and a wide prior
# The update linearises the reading at the estimate. The truth is at (0.3, -0.3), the prior at the origin.
# With a far landmark and a tight prior the model is nearly straight over the ellipse and the EKF's
# posterior mean is the exact one; with a wide prior and a near landmark the bearing curves over the
# ellipse and the EKF mean drifts away from the exact posterior mean (importance-weighted prior samples).

# %%
def posterior_check(distance, prior_std):
    """EKF posterior mean against the sampled exact one; prior at the origin, truth at (0.3, -0.3)."""
    Sigma, Q = np.diag([prior_std ** 2, prior_std ** 2, 0.01]), np.diag([0.01, 0.0025])
    m = np.array([distance, 0.0])
    z = measure(np.array([0.3, -0.3, 0.05]), m)
    ekf = LectureEKF(np.zeros(3), Sigma, np.eye(2), Q)
    ekf.update_landmark(z, m)
    return ekf.mu, sampled_posterior_mean(np.zeros(3), Sigma, z, m, Q, n=20000, seed=SEED)


for distance, prior_std in [(10.0, 0.1), (10.0, 0.5), (3.0, 0.5), (1.5, 0.5)]:
    mu_ekf, mu_exact = posterior_check(distance, prior_std)
    print(f"landmark at {distance:4.1f} m, prior std {prior_std}: |EKF mean - sampled posterior mean| "
          f"= {np.max(np.abs(mu_ekf - mu_exact)):.3f}")

# %% [markdown]
# ## One landmark: the pose is not observable
# A single range-bearing reading constrains two of the three pose coordinates. The robot can slide along a
# circle around the landmark, turning to keep the same bearing, and see exactly the same reading. The
# direction that stays uncertain is the eigenvector of the posterior $\Sigma$ with the largest eigenvalue.

# %%
m = np.array([5.0, 0.0])
post = single_landmark_posterior(np.diag([0.25, 0.25, 0.1]), m, np.diag([0.001, 0.001]))
vals, vecs = np.linalg.eigh(post["Sigma"])
show("eigenvalues of Sigma after one landmark", vals, 5)
show("most uncertain direction [x, y, theta]", vecs[:, -1] * np.sign(vecs[1, -1]), 3)
print("moving up by d = 0.01 while turning right by d/5 changes the reading by",
      fmt(measure(np.array([0, 0.01, -0.01 / 5]), m) - measure(np.zeros(3), m), 6))
one_landmark(confidence=0.95)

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
