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
# # 04 · The batch update, and when it equals the incremental one
#
# **What this teaches.** Algorithm 1, steps 11-15 in batch mode: all four readings in one update, with
# $H$ stacked (8x3), $Q$ block-diagonal (8x8), one innovation covariance $S$ (8x8) and one gain $K$ (3x8).
# Then: batch and incremental agree exactly when every landmark is linearised at the same point with
# first-order predictions, and differ slightly when the incremental update re-linearises after each
# landmark (last section of [the errata](../docs/errata.md)).
#
# Needs from before: the prediction ([notebook 01](01_prediction.ipynb)), $Q$, $\hat z$ and $H$ at $\hat\mu$
# ([notebook 02](02_measurement.ipynb)), and the incremental result ([notebook 03](03_incremental_update.ipynb)).

# %%
# %matplotlib inline
# %config InlineBackend.figure_formats = ["png"]
import numpy as np

from ekfteach import LectureEKF
from ekfteach.lecture.example import worked_example
from ekfteach.lecture.exercises import check_answer
from ekfteach.core.filter import bearing_residual
from ekfteach.presentation.formatting import agree, show
from ekfteach.studies.linearisation import incremental_at_fixed_point
from ekfteach.presentation.plotting import plot_update_sequence

ex = worked_example()
batch = ex["batch"]  # LectureEKF.update_batch, all four readings at once

# %% [markdown]
# ## steps 11 to 15 in batch mode
# Step 11 for every landmark at $\hat\mu$, stacked into one $8 \times 3$ matrix; rows are
# $r^1, \psi^1, r^2, \psi^2, \ldots$

# %%
show("H (stacked, 8x3)", batch["H"], 3)

# %% [markdown]
# The stacked measurement covariance is block-diagonal: readings of different landmarks have independent
# noise, so every off-diagonal $2\times2$ block is 0. This is the matrix the update used (filterpy's
# `update(R=...)`, whose R is the lecture's Q, does not store it; `worked_example` keeps it).

# %%
show("Q (block-diagonal, 8x8)", batch["Q"])

# %% [markdown]
# Step 12: $S = H\hat\Sigma H^T + Q$ (8x8) and $K = \hat\Sigma H^T S^{-1}$ (3x8). Unlike $Q$, $S$ is full: all four
# innovations share the one prediction error, so they are correlated. Then steps 14 and 15.

# %%
show("S (8x8)", batch["S"], 3)
show("K (3x8)", batch["K"], 3)
show("mu", batch["mu"], 5, note="batch, step 14")
show("Sigma", batch["Sigma"], 4, note="batch, step 15")

# %% [markdown]
# ## Batch against incremental
# Three incremental variants, each against the batch result:
# * **re-linearised** (the usual incremental EKF, [notebook 03](03_incremental_update.ipynb)): each $H$ and
#   $\hat z$ at the current estimate;
# * **fixed point, first order**: every $H$ at $\hat\mu$ and each later reading predicted as
#   $\hat z(\hat\mu) + H(\mu - \hat\mu)$ (`ekfteach.studies.linearisation.incremental_at_fixed_point`). This *is* the batch
#   update, written as a sequence;
# * **fixed point, no correction**: $\hat z(\hat\mu)$ unchanged. $\Sigma$ comes out right, $\mu$ does not:
#   the corrections of earlier landmarks are counted again.
#
# Each line is a verdict against a tolerance of $10^{-8}$, with the largest gap where there is one.

# %%
variants = {
    "re-linearised": ex["incremental"][-1],
    "fixed point, first order": incremental_at_fixed_point(ex["mu_pred"], ex["Sigma_pred"], ex["z_noisy"],
                                                           ex["landmarks"], ex["Q"])[-1],
    "fixed point, no correction": incremental_at_fixed_point(ex["mu_pred"], ex["Sigma_pred"], ex["z_noisy"],
                                                             ex["landmarks"], ex["Q"], first_order=False)[-1],
}
for name, v in variants.items():
    print(f"{name:27s} mu and batch mu {agree(v['mu'], batch['mu'], 1e-8)};  "
          f"Sigma and batch Sigma {agree(v['Sigma'], batch['Sigma'], 1e-8)}")

# %% [markdown]
# The first-order variant agrees to rounding. Re-linearising moves $\mu$ by about $3.3 \times 10^{-4}$ m (in
# $x$) and $\Sigma$ by about $2.7 \times 10^{-6}$ m$^2$: the measurement model is curved, and the later landmarks
# see it from a better estimate. Neither is "the" right answer; both are first-order approximations of the same
# Bayesian update. At full scale the two ellipses lie on top of each other; the inset zooms on their means.

# %%
plot_update_sequence(ex["mu_pred"], ex["Sigma_pred"], [batch, ex["incremental"][-1]],
                     ["batch (all 4 at once)", "incremental (after landmark 4)"], ex["true_pose"], 0.95,
                     "Batch against incremental", zoom=0.002)

# %% [markdown]
# ## Exercises
# Each exercise has a cell to start from; numeric answers go into the `answer_...` name, checked below it.
# The answers are hidden under **Answer** and in collapsed solution cells: try first.
#
# **1.** Correlate the readings: give neighbouring landmarks' *range* noises a covariance of 0.0005
# (`Q_corr` below; it is still positive definite). Compute the batch update with it by hand
# ($K = \hat\Sigma H^T (H\hat\Sigma H^T + Q_{corr})^{-1}$, $\mu = \hat\mu + K (z - \hat z)$ with the bearings wrapped by
# `bearing_residual`). Does the first-order incremental sequence (which assumes independent readings) still
# equal this batch? Give the batch $\mu$.

# %%
Q_corr = batch["Q"].copy()
for i in range(3):
    Q_corr[2 * i, 2 * i + 2] = Q_corr[2 * i + 2, 2 * i] = 0.0005
z_stacked, z_hat_stacked = ex["z_noisy"].ravel(), ex["z_hat"].ravel()

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
K_corr = ex["Sigma_pred"] @ batch["H"].T @ np.linalg.inv(batch["H"] @ ex["Sigma_pred"] @ batch["H"].T + Q_corr)
answer_04_1 = ex["mu_pred"] + K_corr @ bearing_residual(z_stacked, z_hat_stacked)

# %%
print(check_answer("04.1", answer_04_1))

# %% [markdown]
# <details><summary>Answer</summary>
#
# No. The correlated batch gives $\mu \approx [1.0204, -0.0915, -0.0915]$, 8 mm from the independent
# batch in $(x, y)$, 7 mm of it in $y$ (and so from the first-order sequence). A sequence of independent updates can only represent
# block-diagonal $Q$: with correlated noise, a later reading is partly predictable from an earlier one's noise,
# and the sequential form must first decorrelate the readings (whiten them with a factor of $Q_{corr}$).
# </details>
#
# **2.** Make the prior wide: `Sigma0 = np.eye(3)` (the predicted $\Sigma$ about 100 times larger). Does the gap
# between re-linearised incremental and batch $\mu$ grow or shrink? Write `wide_prior_gap(ex, Sigma0)`
# (two `LectureEKF`s, one updated landmark by landmark, one with `update_batch`) and give the largest gap $\max|\mu_{inc} - \mu_{batch}|$.

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
def wide_prior_gap(ex, Sigma0):
    """Largest |mu_incremental - mu_batch| from the prior Sigma0 (both filters start at ex["mu0"])."""
    inc_wide = LectureEKF(ex["mu0"], Sigma0, ex["R"], ex["Q"])
    bat_wide = LectureEKF(ex["mu0"], Sigma0, ex["R"], ex["Q"])
    inc_wide.predict(ex["u"])
    bat_wide.predict(ex["u"])
    for z_i, m in zip(ex["z_noisy"], ex["landmarks"]):
        inc_wide.update_landmark(z_i, m)
    bat_wide.update_batch(ex["z_noisy"], ex["landmarks"])
    return np.max(np.abs(inc_wide.mu - bat_wide.mu))


answer_04_2 = wide_prior_gap(ex, np.eye(3))

# %%
print(check_answer("04.2", answer_04_2))

# %% [markdown]
# <details><summary>Answer</summary>
#
# It grows, but only a little: from $3.3 \times 10^{-4}$ to about $3.9 \times 10^{-4}$ m. The gap comes from
# how far the estimate moves *between* linearisation points, against the curvature of the model at the
# landmarks' distance (6-8 m). With a wide prior the first landmark moves the estimate further, but it also
# pins it down, and the later landmarks are linearised close to where the batch ends.
# </details>
#
# **3.** Count the cost: the batch update inverts one $2N \times 2N$ matrix, the incremental one $N$ matrices of
# $2 \times 2$. Which would you pick for 200 landmarks?
#
# <details><summary>Answer</summary>
#
# Counted as in [notebook 12](12_data_association.ipynb) (`ekfteach.studies.comparison.update_multiplications`:
# textbook products, Gauss-Jordan inverse), steps 12-15 for 200 landmarks cost $6.5 \times 10^7$ multiplications
# in one batch (the $400 \times 400$ inverse alone is $400^3 = 6.4 \times 10^7$), and 200 incremental updates of
# 74 multiplications each $1.5 \times 10^4$, about 4400 times fewer. Incremental, and it re-linearises for free. Batch is worth it only when the readings are correlated (exercise 1).
# </details>
