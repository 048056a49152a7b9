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
# # 12 · Which landmark was that? Data association
#
# **What this teaches.** The handout's robot knows which landmark each reading belongs to. A real sensor
# returns only ranges and bearings. Maximum-likelihood association (Probabilistic Robotics, Table 7.3)
# predicts every landmark's reading $\hat z_k$ with its covariance $S_k = H_k \Sigma H_k^T + Q$ (Algorithm
# 1's steps 8-12 once per candidate) and gives the reading to the most likely one. A chi-square gate refuses readings that
# fit no landmark (clutter). We watch it work, gate out a clutter reading, and fail when two landmarks are
# close: what a wrong association does to the estimate and to NIS. Last, what an update costs as the map
# grows.
#
# The Mahalanobis distance $d_k^2 = (z - \hat z_k)^T S_k^{-1} (z - \hat z_k)$ of the right landmark is
# chi-square with 2 degrees of freedom when the filter is honest, so a gate of 0.99 refuses 1 % of the good
# readings; the likelihood adds $\ln\det(2\pi S_k)$, which favours the landmark predicted most precisely.

# %%
# %matplotlib inline
# %config InlineBackend.figure_formats = ["png"]
import numpy as np

from ekfteach import LectureEKF, measure
from ekfteach.core.association import CLOSE_PAIR, close_landmarks_study, gate_threshold
from ekfteach.studies.comparison import seconds_per_update, update_multiplications
from ekfteach.studies.consistency import nees
from ekfteach.lecture.example import worked_example
from ekfteach.presentation.formatting import agree, fmt, show
from ekfteach.presentation.plotting import plot_association, plot_update_cost

SEED = 0
GATE = 0.99
print(f"gate {GATE}: refuse a reading when d^2 > {gate_threshold(GATE):.3f} for every landmark (chi-square, 2 dof)")

# %% [markdown]
# ## It works: the worked example without labels
# The handout's four readings, shuffled, with the map but no labels. After the prediction, each reading's
# $d^2$ against each landmark (rows: readings, columns: landmarks):

# %%
ex = worked_example()
order = np.array([2, 0, 3, 1])  # the readings arrive in this order of landmarks
ekf = LectureEKF(ex["mu0"], ex["Sigma0"], ex["R"], ex["Q"])
ekf.predict(ex["u"])
index = ekf.update_unassociated(ex["z_noisy"][order], ex["landmarks"], gate=GATE)
show("d^2", ekf.association_d2, decimals=1)
print("assigned landmarks", index.tolist(), "| true", order.tolist())
print("mu against the labelled batch update:", agree(ekf.mu, ex["batch"]["mu"]))
print("Sigma against the labelled batch update:", agree(ekf.Sigma, ex["batch"]["Sigma"]))

# %% [markdown]
# Each right landmark has $d^2$ below 1.5, every wrong one above 190: after a prediction of $\pm 0.1$ m the
# four landmarks, 10 m apart, cannot be confused.
#
# ## A clutter reading is gated out
# Add a reading of nothing (a person's leg at 3 m):

# %%
clutter = np.array([[3.0, 2.0]])
ekf = LectureEKF(ex["mu0"], ex["Sigma0"], ex["R"], ex["Q"])
ekf.predict(ex["u"])
z = np.vstack([ex["z_noisy"], clutter])
index = ekf.update_unassociated(z, ex["landmarks"], gate=GATE)
print("assigned landmarks", index.tolist())
print(f"clutter: smallest d^2 {ekf.association_d2[-1].min():.1f} > gate {gate_threshold(GATE):.2f}, refused")
print("mu against the labelled batch update of the four real readings:", agree(ekf.mu, ex["batch"]["mu"]))

# %% [markdown]
# ## Two landmarks 1 m apart: a wrong association
# Landmarks 0 and 1 are 1 m apart, 5 m ahead. The robot is at the origin facing $+x$; its prior
# ($\pm 0.2$ m, $\pm 0.1$ rad) thinks it faces 0.2 rad to the left, a two-standard-deviation error.
# Seen from the wrong heading, landmark 0's reading looks like landmark 1. (The figure draws each reading
# from the pose the filter believes, which is how the filter sees them.)

# %%
c = CLOSE_PAIR
landmarks, Q, prior, truth, mu0 = c["landmarks"], c["measurement_cov"], c["prior_cov"], c["truth"], c["mu0"]
show("landmarks", landmarks, decimals=1)
show("mu0", mu0, decimals=2, note="truth: the origin, facing +x")
z = np.array([measure(truth, m) for m in landmarks])  # noise-free readings, to isolate the association
ekf = LectureEKF(mu0, prior, np.zeros((2, 2)), Q)
index = ekf.update_unassociated(z, landmarks, gate=GATE)
labelled = LectureEKF(mu0, prior, np.zeros((2, 2)), Q)
labelled.update_batch(z, landmarks)
show("d^2", ekf.association_d2, decimals=1)
print("assigned landmarks", index.tolist(), "| true [0, 1, 2, 3]")
for name, f, n in [("unlabelled", ekf, (index >= 0).sum()), ("labelled  ", labelled, 4)]:
    nis = f.innovation @ np.linalg.solve(f.S, f.innovation) / n
    print(f"{name}: mu {fmt(f.mu, decimals=3)}  error {np.hypot(*f.mu[:2]):.3f} m, {abs(f.mu[2]):.3f} rad;  "
          f"NEES {nees(truth, f.mu, f.Sigma):.2f}  NIS per reading {nis:.2f}")

# %%
plot_association(mu0, landmarks, z, index, true_index=np.arange(4))

# %% [markdown]
# Reading 0 went to landmark 1 ($d^2$ 1.7 against 2.8 for the right one), so two readings pull towards
# landmark 1. The update then corrects the pose the wrong way: 0.11 m and 0.05 rad off where the labelled
# update is within 0.012, and NEES 8.3 (3 expected) against 0.24: the filter is sure of a wrong pose. NIS
# per reading rises to 4.3 (2 expected), against 0.94 labelled: the innovations no longer fit, which a
# monitor can catch.
#
# How often, and how much? 200 trials per separation, each with an honest prior drawn from the prior
# covariance and noisy readings:

# %%
for sep in (0.3, 1.0, 2.0):
    lm = np.array([[5.0, 1.0], [5.0, 1.0 + sep], [0.0, -5.0], [-4.0, 2.0]])
    r = close_landmarks_study(lm, prior, Q, n_trials=200, seed=SEED, gate=GATE)
    w = r["wrong"]
    print(f"separation {sep:.1f} m: wrong in {100 * w.mean():4.1f} % of trials; mean NEES {np.mean(r['nees'][w]):5.2f} "
          f"when wrong, {np.mean(r['nees'][~w]):.2f} when right, {np.mean(r['nees_labelled']):.2f} labelled; "
          f"NIS per reading {np.nanmean(r['nis'][w]):5.2f} when wrong, {np.mean(r['nis_labelled']):.2f} labelled")

# %% [markdown]
# At 0.3 m the two landmarks are confused in 80 % of the trials but it hardly matters (NEES 3.5): either
# one is nearly the same constraint. At 1 m a third of the trials go wrong, and then the NEES is 9.4 and
# the NIS 4.5 per reading. At 2 m only 3 % go wrong, but those few are the worst: NEES 35 and NIS 15. The
# further apart two confusable landmarks are, the rarer and the more damaging a wrong association.
#
# ## Cost as the map grows: one batch update against N incremental updates
# With N landmarks in view, the batch update inverts one $2N \times 2N$ matrix $S$; the incremental update
# inverts N matrices of $2 \times 2$. Counting the multiplications of steps 12-15 (textbook products,
# Gauss-Jordan inverse; `ekfteach.studies.comparison.update_multiplications`):

# %%
N = np.array([1, 2, 4, 8, 16, 32, 64])
batch = np.array([update_multiplications(n, batch=True) for n in N])
incremental = np.array([update_multiplications(n, batch=False) for n in N])
for n, b_, i_ in zip(N, batch, incremental):
    print(f"N = {n:2d}: batch {b_:8d}, incremental {i_:5d} multiplications, ratio {b_ / i_:6.1f}")

# %%
plot_update_cost(N, batch, incremental)

# %% [markdown]
# The batch count grows as $(2N)^3$, the incremental one linearly: at 64 landmarks the batch update needs
# 464 times the multiplications. Measured time can tell another story. Each incremental update is a
# Python call with its own checks and small-matrix overheads (tens of microseconds), while one batch update
# hands numpy a single matrix, so the batch update can be the faster one despite its arithmetic: on the
# machine this course was measured on it still was at 64 landmarks, and the counts say incremental must
# win once N is large enough. Where the measured times cross depends on the machine, its BLAS and its
# load (compare yours below); the multiplication count is the part that holds everywhere. The timings vary
# per machine and run (nbval ignores them):

# %% tags=["nbval-ignore-output"]
for n in (1, 4, 16, 64):
    tb, ti = seconds_per_update(n, batch=True), seconds_per_update(n, batch=False)
    print(f"N = {n:2d}: batch {1e6 * tb:7.0f} us, {n:2d} incremental {1e6 * ti:7.0f} us")

# %% [markdown]
# ## Exercises
# Each exercise has a cell to start from. The answers are hidden under **Answer**: try first.
#
# **1.** In the close-pair case (`CLOSE_PAIR`: landmarks 0 and 1 are 1 m apart), lower the gate to 0.5. What happens to reading 0, and to the estimate?

# %%
ekf_tight = LectureEKF(mu0, prior, np.zeros((2, 2)), Q)
# ekf_tight.update_unassociated(z, landmarks, gate=...), then look at gate_threshold(...), its association_d2 and mu

# %% [markdown]
# <details><summary>Answer</summary>
#
# The threshold drops to 1.386: reading 0 ($d^2$ 1.7 to landmark 1, 2.8 to landmark 0) is refused,
# so is reading 1 ($d^2$ 2.9) and the others ($d^2$ 2.8 each): every reading is refused and the
# estimate stays at the prior. A tight gate refuses good readings too.
#
# </details>
#
# **2.** In the study at 1 m, give the filter a prior a quarter of the variance its mean is drawn from
# (`close_landmarks_study(..., filter_prior_cov=prior / 4)`). What changes: how often it goes wrong,
# how many readings it refuses, and the NEES? Why is an over-confident filter doubly dangerous with
# unknown correspondences?

# %%
lm_1m = np.array([[5.0, 1.0], [5.0, 2.0], [0.0, -5.0], [-4.0, 2.0]])
# r = close_landmarks_study(lm_1m, prior, Q, n_trials=200, seed=SEED, gate=GATE, filter_prior_cov=...)
# then r["wrong"].mean(), r["refused"].mean(), np.mean(r["nees"][r["wrong"]]), np.mean(r["nees"])

# %% [markdown]
# <details><summary>Answer</summary>
#
# Wrong associations stay about as frequent (30 % of trials against 32.5 %), but the filter now
# refuses 0.59 good readings per trial (against 0.02): its too small $S_k$ puts the right landmark
# outside the gate. When it goes wrong, the mean NEES is 22.6 (against 9.4), and 12.0 over all trials
# (against 5.0). Over-confidence shrinks the gate, so good readings are lost, and makes every wrong
# update count more.
#
# </details>
#
# **3.** From the multiplication counts, at which N does the batch update first need more than 10 times
# the incremental work?
#
# <details><summary>Answer</summary>
#
# From N = 8: the ratio is 3.6 at N = 4 and 10.1 at N = 8 (the table above).
#
# </details>
