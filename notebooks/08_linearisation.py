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
#
# Every sampled number is a Monte Carlo estimate: another seed gives another value. Each is printed with its
# standard error (se), and a difference is called real only when it is larger than 3 standard errors
# (`ekfteach.studies.montecarlo`). Needs from before: the prediction ([notebook 01](01_prediction.ipynb)), the
# update ([notebook 03](03_incremental_update.ipynb)) and the wrap-around ([notebook 02](02_measurement.ipynb)).

# %%
# %matplotlib inline
# %config InlineBackend.figure_formats = ["png"]
import numpy as np

from ekfteach import LectureEKF
from ekfteach.presentation.ellipse import inside_fraction
from ekfteach.lecture.exercises import check_answer
from ekfteach.presentation.figures import heading_banana, one_landmark
from ekfteach.presentation.formatting import agree, fmt, number, show
from ekfteach.studies.linearisation import POSTERIOR_TRUTH, posterior_check, single_landmark_posterior
from ekfteach.core.models import measure, measurement_jacobian
from ekfteach.studies.montecarlo import binomial_se, differs, mean_and_se
from ekfteach.studies.simulation import sample_motion

SEED = 0
mu0, u = np.zeros(3), np.array([1.0, 0.0])

# %% [markdown]
# ## the prediction heading noise bends the cloud
# One step of $T = 1$ m, 4000 sampled true poses (seed 0): with a heading standard deviation of 0.1 rad the
# samples fill the ellipse; at 0.8 rad they lie on an arc (a banana) and the ellipse, straight by construction,
# covers the wrong place. The EKF's mean stays at $x = 1$; the samples' mean moves towards the start (on the arc,
# $x = \cos\phi \le 1$).

# %%
for std_phi in [0.1, 0.4, 0.8, 1.2]:
    R = np.diag([0.01, std_phi ** 2])
    ekf = LectureEKF(mu0, np.zeros((3, 3)), R, np.eye(2))
    ekf.predict(u)
    s = sample_motion(mu0, u, R, 4000, seed=SEED)
    p = inside_fraction(s[:, :2], ekf.mu[:2], ekf.Sigma[:2, :2])
    mx, se_x = mean_and_se(s[:, 0])
    print(f"heading std {std_phi:.1f} rad: {100 * p:4.1f} % (se {100 * binomial_se(p, len(s)):.1f} %) of samples inside "
          f"the 95 % ellipse; sample mean x {mx:.3f} m (se {se_x:.3f}) vs EKF {ekf.mu[0]:.3f} m, "
          f"{(ekf.mu[0] - mx) / se_x:.1f} se apart")

# %% [markdown]
# At 0.1 rad, 95.0 % (se 0.3 %) is 95 % within the noise, and the sample mean $x$ is 3.2 standard errors from 1:
# a small difference (0.005 m), just past the 3-se rule, at the edge of what 4000 samples can show. From 0.4 rad on, both gaps are many standard errors large: the linearisation fails. The
# figure (0.8 rad) marks both means.

# %%
heading_banana(seed=SEED, confidence=0.95, heading_std=0.8)

# %% [markdown]
# ## the measurement update a near landmark and a wide prior
# The update linearises the reading at the estimate. The truth is at (0.3, -0.3), the prior at the origin, the
# landmark straight ahead at distance $d$ (`ekfteach.studies.linearisation.posterior_check`). The exact posterior mean is
# sampled (20000 prior samples weighted by the likelihood, seed 0) and has a standard error. With a far landmark
# and a tight prior the model is nearly straight over the ellipse and the EKF mean is the exact one within the
# noise; with a wide prior and a near landmark the bearing curves over the ellipse and the EKF mean drifts away.

# %%
for distance, prior_std in [(10.0, 0.1), (10.0, 0.5), (3.0, 0.5), (1.5, 0.5)]:
    c = posterior_check(distance, prior_std, seed=SEED)
    real = ["x", "y", "theta"]
    flags = differs(c["ekf"], c["sampled"], c["se"])
    print(f"landmark at {distance:4.1f} m, prior std {prior_std} m: |EKF - sampled| = {fmt(c['gap'], 2)} "
          f"(se {fmt(c['se'], 2)}); larger than 3 se in: {', '.join(n for n, f in zip(real, flags) if f) or 'none'}")

# %% [markdown]
# Within the noise at 10 m with a tight prior. With the wide prior (0.5 m) the $x$ gap is real at every
# distance, about 0.01 m at 10 m and 3 m and 0.02 m at 1.5 m; the $y$ gap (0.04 m) is real only at 1.5 m. The
# 10 m and 3 m rows are *not* different from each other: their $x$ gaps (0.009 and 0.012 m) differ by less
# than 2 standard errors, so this run cannot say which is larger.

# %% [markdown]
# ## one landmark the pose is not observable
# A single range-bearing reading constrains two of the three pose coordinates. With a full-rank prior (here
# $\mathrm{diag}(0.25, 0.25, 0.1)$, unlike the rank-2 prediction of the worked example), the robot can slide along a
# circle around the landmark, turning to keep the same bearing, and see the same reading. The direction that
# stays uncertain is the eigenvector of the posterior $\Sigma$ with the largest eigenvalue: nearly the direction $H$
# maps to zero (nearly: the prior and $Q$ tilt it a little).

# %%
m = np.array([5.0, 0.0])
post = single_landmark_posterior(np.diag([0.25, 0.25, 0.1]), m, np.diag([0.001, 0.001]))
vals, vecs = np.linalg.eigh(post["Sigma"])
v = vecs[:, -1] * np.sign(vecs[1, -1])
show("eigenvalues of Sigma after one landmark", vals, 4)
show("most uncertain direction [x, y, theta]", v, 3)
H0 = measurement_jacobian(np.zeros(3), m)
null = np.linalg.svd(H0)[2][-1]  # the direction H maps to zero
null = null * np.sign(null[1])
show("direction H maps to zero [x, y, theta]", null, 3)
print("most uncertain direction and H's null direction:", agree(v, null, 0.01))
dz = measure(np.array([0.0, 0.01, -0.01 / 5]), m) - measure(np.zeros(3), m)
print(f"moving up by 0.01 m while turning right by 0.002 rad changes the range by {number(dz[0], 2)} m "
      f"(second order) and the bearing by {number(dz[1], 2)} rad (third order)")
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
show("reading [r, psi]", z, 5)
show("z_hat", ekf.z_hat, 5)
show("innovation (wrapped)", ekf.innovation, 3)
show("unwrapped it would be", z - ekf.z_hat, 3)

# %% [markdown]
# ## Exercises
# Each exercise has a cell to start from; numeric answers go into the `answer_...` name, checked below it.
# The answers are hidden under **Answer** and in collapsed solution cells: try first.
#
# **1.** Drive further: `u = [3, 0]`. What fraction of 4000 samples (seed 0) is inside the 95 % ellipse at a heading
# standard deviation of 0.2 rad? Does the ellipse break at a smaller heading noise than for `u = [1, 0]`?

# %%
u_far, R_far = np.array([3.0, 0.0]), np.diag([0.01, 0.2 ** 2])
ekf_far = LectureEKF(mu0, np.zeros((3, 3)), R_far, np.eye(2))
ekf_far.predict(u_far)
s_far = sample_motion(mu0, u_far, R_far, 4000, seed=SEED)

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_08_1 = inside_fraction(s_far[:, :2], ekf_far.mu[:2], ekf_far.Sigma[:2, :2])

# %%
print(check_answer("08.1", answer_08_1))

# %% [markdown]
# <details><summary>Answer</summary>
#
# 87.5 % (se 0.5 %), against 94.8 % (se 0.4 %) for $T = 1$ m at the same 0.2 rad: yes, it breaks earlier. The arc's
# radius is $T$, so the cloud bends over $T\phi$ sideways while its thickness comes from the noise on $T$ alone
# (0.1 m); a longer drive makes the banana relatively thinner and more curved.
# </details>
#
# **2.** Keep the landmark 3 m away and widen the prior: `prior_std` in 0.1, 0.2, ..., 0.8. From which prior
# standard deviation on is the $x$ gap between the EKF and the sampled posterior mean larger than 3 standard errors?

# %%
for prior_std in [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]:
    c = posterior_check(3.0, prior_std, seed=SEED)
    # compare c["gap"][0] with 3 * c["se"][0]

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_08_2 = 0.3  # gap 0.0055 m against 3 se = 0.0042 m; at 0.2 the gap (0.0013) is within the noise

# %%
print(check_answer("08.2", answer_08_2))

# %% [markdown]
# <details><summary>Answer</summary>
#
# From 0.3 m on (gap 0.0055 m, se 0.0014 m); at 0.2 m the gap (0.0013 m) is smaller than one standard error. The
# gap grows with the prior spread because the bearing's curvature over the prior ellipse grows with its size
# against the 3 m distance.
# </details>
#
# **3.** Add a second landmark at `(0, 5)`: update `post`'s filter with a second exact reading (start a
# `LectureEKF` from $\mathrm{diag}(0.25, 0.25, 0.1)$, update with both). Which eigenvalue collapses? Give the largest
# eigenvalue after both.

# %%
ekf_two = LectureEKF(np.zeros(3), np.diag([0.25, 0.25, 0.1]), np.eye(2), np.diag([0.001, 0.001]))
second = np.array([0.0, 5.0])

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
def two_landmark_eigenvalues(ekf_two, landmarks):
    """Update with an exact reading of each landmark from the origin; eigenvalues of Sigma after."""
    for lm in landmarks:
        ekf_two.update_landmark(measure(np.zeros(3), lm), lm)
    return np.linalg.eigvalsh(ekf_two.Sigma)


answer_08_3 = two_landmark_eigenvalues(ekf_two, [m, second])[-1]

# %%
print(check_answer("08.3", answer_08_3))

# %% [markdown]
# <details><summary>Answer</summary>
#
# The largest one, 0.236, collapses to about 0.001 (all three end near $10^{-3}$: 4.8e-4, 9.6e-4, 1.03e-3). The
# second landmark sees the sliding-and-turning direction of the first from 90 degrees away, where it changes
# both range and bearing.
# </details>
