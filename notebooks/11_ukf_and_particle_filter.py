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
# # 11 · The same robot with a UKF and a particle filter
#
# **What this teaches.** The EKF replaces the curved models by tangents (steps 3, 4 and 11). Two
# alternatives keep the models as they are: the **unscented Kalman filter** pushes 2n + 1 sigma points
# through them and fits a Gaussian to the result; the **particle filter** pushes thousands of samples and
# keeps them as they are. Same robot, same models, same noise as the handout. We compare them where we know
# the right answer (the worked example; the heading banana of [notebook 08](08_linearisation.ipynb),
# against the exact answer), where we can test honesty (NEES on the straight-line drive, as in
# [notebook 07](07_consistency.ipynb)), and by cost.
#
# The UKF's control noise enters through its sigma points: the state is augmented to
# $[x, y, \theta, c_T, c_\phi]$ with covariance $\mathrm{blockdiag}(\Sigma, R)$ (Probabilistic Robotics,
# Table 7.4), so no $G R G^T$ is needed. Headings and bearings are averaged on the circle. The letters
# follow the handout: $R$ is the control covariance, $Q$ the measurement covariance.

# %%
# %matplotlib inline
# %config InlineBackend.figure_formats = ["png"]
import numpy as np

from ekfteach import LectureEKF, LecturePF, LectureUKF
from ekfteach.studies.comparison import (FILTERS, banana_comparison, importance_posterior, model_evaluations, nees_study,
                                 sample_prediction, seconds_per_step)
from ekfteach.studies.consistency import fractions, verdict
from ekfteach.lecture.example import worked_example
from ekfteach.presentation.formatting import fmt
from ekfteach.presentation.plotting import plot_filters_nees, plot_filters_one_step

SEED = 0

# %% [markdown]
# ## The worked example: three filters, one answer
# The handout's reference case: start exactly at the origin ($\Sigma_0 = 0$), drive $u = [1, 0]$, read four
# landmarks, batch update. $\Sigma_0 = 0$ is a trap for a UKF: its sigma points need a square root of
# $\mathrm{blockdiag}(\Sigma_0, R)$, which is singular, and a plain Cholesky factor fails.
# `LectureUKF` uses a square root for semi-definite matrices (a zero pivot has a zero column), so the
# points along a direction without uncertainty sit on the mean.
#
# The exact posterior: 400 000 exact samples of the prediction, weighted by the likelihood of the four
# readings (importance sampling). The gaps are in units of the exact posterior standard deviation.

# %%
ex = worked_example()
args = (ex["mu0"], ex["Sigma0"], ex["R"], ex["Q"])
ukf, pf = LectureUKF(*args), LecturePF(*args, n_particles=20000, seed=SEED)
for f in (ukf, pf):
    f.predict(ex["u"])
    f.update_batch(ex["z_noisy"], ex["landmarks"])
exact = importance_posterior(sample_prediction(ex["mu0"], ex["u"], ex["R"], 400_000, seed=SEED),
                             ex["z_noisy"], ex["landmarks"], ex["Q"])
std = np.sqrt(np.diag(exact["Sigma"]))
print(f"exact posterior mu      {fmt(exact['mu'], decimals=4)}  std {fmt(std, decimals=4)}")
print(f"  its Monte Carlo error {fmt(exact['se'], decimals=5)}  (largest {np.max(exact['se'] / std):.3f} std)")
for name, mu in [("EKF", ex["batch"]["mu"]), ("UKF", ukf.mu), ("PF ", pf.mu)]:
    gap = (mu - exact["mu"]) / std
    print(f"{name} mu {fmt(mu, decimals=4)}   gap {fmt(gap, decimals=2)} std")
gaps = {name: np.max(np.abs((mu - exact["mu"]) / std)) for name, mu in [("EKF", ex["batch"]["mu"]), ("UKF", ukf.mu),
                                                                        ("PF", pf.mu)]}
print("verdict:", "all three agree within 0.25 posterior std" if max(gaps.values()) < 0.25 else "a real gap")

# %% [markdown]
# All three agree: here the uncertainty (about 0.1 m and 0.1 rad before the update) is small against the
# curvature of the models, so the tangents the EKF uses are nearly exact. The remaining gaps, up to about
# a tenth of a standard deviation (the Gaussian filters' $y$), are real differences between the methods,
# not round-off: the largest are more than ten times the importance sampler's own error (0.006 standard
# deviations).

# %% [markdown]
# ## The heading banana: one prediction against the exact answer
# Notebook 08's step: from an exact start, $T = 1$ m with a heading standard deviation of 0.8 rad. The
# predicted pose $[(T + c_T)\cos c_\phi, (T + c_T)\sin c_\phi, c_\phi]$ has closed-form moments, e.g.
# $E[x] = T e^{-s^2/2}$: the exact answer, no sampling needed.

# %%
b = banana_comparison(heading_std=0.8, n_samples=400_000, n_particles=20000, seed=SEED)
pred = b["exact"]["prediction"]
print(f"exact     mean x {pred['mu'][0]:.4f} m   var x {pred['Sigma'][0, 0]:.4f}   var y {pred['Sigma'][1, 1]:.4f}")
for name, r in b["results"].items():
    print(f"{name:4}      mean x {r['mu_hat'][0]:.4f} m   var x {r['Sigma_hat'][0, 0]:.4f}   "
          f"var y {r['Sigma_hat'][1, 1]:.4f}   mean x error {r['mu_hat'][0] - pred['mu'][0]:+.4f} m")
pf_se = np.sqrt(pred["Sigma"][0, 0] / 20000)
print(f"(the PF's 20000 particles give its mean x a standard error of {pf_se:.4f} m)")

# %% [markdown]
# The EKF puts the mean at $x = 1$, the length of the step, because its tangent ignores that turning
# shortens the forward progress; the UKF's mean is more than 100 times closer (0.0019 m against 0.27 m).
# The UKF's variance of $x$ is another matter: with the standard parameters ($\beta = 2$, points
# $\sqrt{3}$ standard deviations out, here at $\pm 1.4$ rad) it is 2.6 times too large (0.31 against
# 0.12), where the EKF's is 12 times too small. The PF's mean is within two of its standard errors and its
# variances within 4 %: it just has the samples.
#
# ## ... and one update
# The true robot turned by 0.6 rad and reads a landmark 3 m ahead. The exact posterior is the 400 000
# samples above, weighted by the likelihood of that reading.

# %%
post = b["exact"]["posterior"]
std = np.sqrt(np.diag(post["Sigma"]))
print(f"exact posterior mu {fmt(post['mu'], decimals=4)}  std {fmt(std, decimals=4)}")
print(f"  Monte Carlo error {np.max(post['se'] / std):.3f} std at most (effective sample size {post['ess']:.0f})")
for name, r in b["results"].items():
    print(f"{name:4} mu {fmt(r['mu'], decimals=4)}   gap {fmt((r['mu'] - post['mu']) / std, decimals=2)} std")

# %%
plot_filters_one_step(b["samples"], b["weights"], b["exact"], b["results"])

# %% [markdown]
# After the reading, neither Gaussian filter is right: the EKF is off by up to 0.8 posterior standard
# deviations (in $\theta$) and the UKF by up to 2.1 (in $y$). Both update as if the prior were a Gaussian,
# and the banana is not one; the UKF, which fits a straight line to the reading model through its sigma
# points, spreads those points so widely here that the fit is worse still.
# The particle filter is within 0.03 standard deviations.
#
# ## The straight-line drive: which filter is honest?
# The drive of [notebook 07](07_consistency.ipynb): 20 steps of 1 m past two landmarks, 50 Monte Carlo runs
# per filter and setting, NEES averaged over runs (3 expected) from step 2 on (after step 1 Sigma is still
# rank 2 and NEES is undefined). Two bands: the mean over all runs and steps against its narrow 95 % band
# (printed as "band"; it treats the 50 x 19 values as independent, and neighbouring steps of one run are
# not, so read it as a rough guide), and each step's average against its own, wider band ("steps inside";
# the grey band of the figure). The heading noise
# per step grows from Figure 1's 0.04 rad; the particle filter has 1000 particles.

# %%
studies = {}
for heading_std in (0.04, 0.1, 0.2):
    for name in FILTERS:
        mc = nees_study(name, n_runs=50, seed=SEED, n_particles=1000, control_cov=np.diag([0.0025, heading_std ** 2]))
        studies[heading_std, name] = mc
        inside = fractions(mc["nees"], mc["nees_bounds"])["inside"]
        print(f"heading std {heading_std:.2f} rad  {name:3}: mean NEES {mc['nees_mean']:7.2f} (band "
              f"{mc['nees_mean_bounds'][0]:.2f}-{mc['nees_mean_bounds'][1]:.2f}), steps inside {100 * inside:3.0f} %, "
              f"NIS per reading {mc['nis_mean']:.2f}: {verdict(mc)}")

# %%
plot_filters_nees({name: studies[0.1, name] for name in FILTERS},
                  "NEES per step, heading std 0.1 rad, 50 runs per filter")

# %% [markdown]
# At Figure 1's noise all three are consistent by this test of 50 runs (notebook 07's exercise 1 shows the
# EKF mildly over-confident after the landmark-free stretch once 400 runs are used). At 0.1 rad per step the EKF's average NEES is 42 where 3
# is expected: it claims about a fourteenth of the squared error it makes (over-confident). In the figure
# its NEES grows slowly over the landmark-free stretch (each prediction puts the mean too far forward and
# too narrow across) and jumps about tenfold at steps 13-14, when the second landmark comes into view:
# linearised at that poor estimate, the update shrinks Sigma far more than the error, and those last
# steps make most of the average. The UKF (4.7) and the PF (3.9) stay far
# closer; at 0.2 rad the EKF reaches 133, the UKF 5.0, the PF 4.4. None is inside the band there, but the
# EKF is off by a factor of 14 to 44, the others by less than 2.
#
# ## Cost per step
# Each filter's work in one step with one reading, counted (the same on every machine):

# %%
for name in FILTERS:
    print(f"{name}: model evaluations per step with one reading {model_evaluations(name, 1, n_particles=1000)}")

# %% [markdown]
# Measured wall time of one predict plus one update on this machine (it varies per run and machine, so
# nbval ignores this cell's output):

# %% tags=["nbval-ignore-output"]
for name in FILTERS:
    print(f"{name}: {1e6 * seconds_per_step(name, n_steps=50, n_particles=1000):.0f} microseconds per step")

# %% [markdown]
# ## What to take away
# - Where the uncertainty is small against the curvature (the worked example), the three agree within
#   about a tenth of a posterior standard deviation: the EKF is then the cheapest right answer.
# - The UKF's sigma points fix the EKF's predicted mean (error 0.0019 m against 0.27 m for the banana)
#   without a single Jacobian, for 11 evaluations of the motion model instead of one, but a Gaussian
#   still cannot hold a banana: after a sharp reading it was off by 2.1 standard deviations.
# - The particle filter gets the banana right (within 0.03 standard deviations). On the drive it is
#   inside the band with the other two at 0.04 rad and closest to honest at 0.1 and 0.2 rad (NEES 3.9
#   and 4.4), at 1000 model evaluations per step where the EKF makes one (and 20000 for the banana).
# - Consistency is the practical test: at 0.1 rad per step the EKF reports an error covariance about a
#   fourteenth of the truth (NEES 42), the UKF's is far closer (4.7).

# %% [markdown]
# ## Exercises
# Each exercise has a cell to start from. The answers are hidden under **Answer**: try first.
#
# **1.** In the banana prediction, build `LectureUKF(..., alpha=1e-3, kappa=0.0)`: sigma points very close
# to the mean. What happens to the UKF's mean error, and why?

# %%
R_banana = np.diag([0.01, 0.8 ** 2])
ukf_close = LectureUKF(np.zeros(3), np.zeros((3, 3)), R_banana, np.diag([0.01, 0.0025]), alpha=1e-3, kappa=0.0)
ukf_close.predict(np.array([1.0, 0.0]))
# compare ukf_close.mu[0] with the exact mean x, b["exact"]["prediction"]["mu"][0]

# %% [markdown]
# <details><summary>Answer</summary>
#
# The mean error changes from +0.0019 m to -0.046 m (the mean now falls short), a sixth of the EKF's
# 0.27 m. With points a tiny distance from the mean the unscented transform sees only the slope and
# curvature at the mean (a second-order Taylor expansion): it computes $E[\cos c_\phi] \approx 1 - s^2/2 =
# 0.68$ where the exact value is $e^{-s^2/2} = 0.726$ ($s = 0.8$ rad), and $\cos$ over a 0.8 rad spread is
# far from a parabola.
#
# </details>
#
# **2.** Rerun the NEES study at heading std 0.1 rad with `n_particles=300` for the PF. What happens, and
# why?

# %%
drive_01 = {"n_runs": 50, "seed": SEED, "control_cov": np.diag([0.0025, 0.1 ** 2])}
# nees_study("PF", n_particles=300, **drive_01) -- run it in a cell of your own

# %% [markdown]
# <details><summary>Answer</summary>
#
# The NEES cannot be computed: `nees_study` stops with `ValueError: Sigma is singular (...): NEES is
# undefined` (with 500 particles too). In some run, after a reading, resampling copied a few particles
# onto all of them, so the particle covariance is singular: its smallest eigenvalues are zero or
# round-off, and $e^T\Sigma^{-1}e$ has no meaning. This is particle depletion: with a range noise of 0.1 m
# few of 300 particles fall where the likelihood is, and the cloud collapses. A particle filter is only as
# good as its particle count.
#
# </details>
#
# **3.** The UKF's predicted variance of $x$ in the banana is too large. Would a too-large covariance show
# in NEES as over- or under-confidence? Why can the UKF still come out over-confident on the drive?
#
# <details><summary>Answer</summary>
#
# Too large a covariance makes NEES small (under-confident). But the prediction is only half of each
# step: every reading is then a Gaussian update, and the banana update above showed how far that can
# miss (2.1 posterior standard deviations for the UKF) while its covariance shrinks as if it were
# right. On the drive the heading noise per step is much milder, so the miss is smaller, but it
# repeats at every sighting.
#
# </details>
