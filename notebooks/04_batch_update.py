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
# **What this teaches.** Algorithm 1, steps 12-15 in batch mode: all four readings in one update, with
# $H$ stacked (8x3), $Q$ block-diagonal (8x8) and one gain $K$ (3x8). Then: batch and incremental agree
# exactly when every landmark is linearised at the same point with first-order predictions, and differ
# slightly when the incremental update re-linearises after each landmark (ERRATA.md, last section).

# %%
# %matplotlib inline
import numpy as np

from ekfteach import LectureEKF
from ekfteach.example import worked_example
from ekfteach.formatting import show
from ekfteach.linearisation import incremental_at_fixed_point
from ekfteach.plotting import plot_update_sequence

ex = worked_example()
ekf = LectureEKF(ex["mu0"], ex["Sigma0"], control_cov=ex["R"], measurement_cov=ex["Q"])
ekf.predict(ex["u"])
ekf.update_batch(ex["z_noisy"], ex["landmarks"])
show("H (stacked, 8x3)", ekf.H, 3)

# %% [markdown]
# The stacked measurement covariance is block-diagonal: readings of different landmarks have independent noise.

# %%
show("Q (block-diagonal, 8x8)", ekf.R)

# %%
show("K (3x8)", ekf.K)
show("mu", ekf.mu, note="batch")
show("Sigma", ekf.Sigma, 6, note="batch")

# %% [markdown]
# ## Batch against incremental
# Three incremental variants, each against the batch result:
# * **re-linearised** (the usual incremental EKF, notebook 03): each $H$ and $\hat z$ at the current estimate;
# * **fixed point, first order**: every $H$ at $\hat\mu$ and each later reading predicted as
#   $\hat z(\hat\mu) + H(\mu - \hat\mu)$. This *is* the batch update, written as a sequence;
# * **fixed point, no correction**: $\hat z(\hat\mu)$ unchanged. $\Sigma$ comes out right, $\mu$ does not:
#   the corrections of earlier landmarks are counted again.

# %%
batch = {"mu": ekf.mu, "Sigma": ekf.Sigma}
variants = {
    "re-linearised": ex["incremental"][-1],
    "fixed point, first order": incremental_at_fixed_point(ex["mu_pred"], ex["Sigma_pred"], ex["z_noisy"],
                                                           ex["landmarks"], ex["Q"])[-1],
    "fixed point, no correction": incremental_at_fixed_point(ex["mu_pred"], ex["Sigma_pred"], ex["z_noisy"],
                                                             ex["landmarks"], ex["Q"], first_order=False)[-1],
}
for name, v in variants.items():
    dmu = np.max(np.abs(v["mu"] - batch["mu"]))
    dS = np.max(np.abs(v["Sigma"] - batch["Sigma"]))
    print(f"{name:28s} max |mu - batch| = {dmu:.1e}   max |Sigma - batch| = {dS:.1e}")

# %% [markdown]
# The first-order variant agrees to rounding (about 1e-16). Re-linearising moves the answer by about 3e-4:
# the measurement model is curved, and the later landmarks see it from a better estimate. Neither is
# "the" right answer; both are first-order approximations of the same Bayesian update.

# %%
plot_update_sequence(ex["mu_pred"], ex["Sigma_pred"], [batch, ex["incremental"][-1]],
                     ["batch (all 4 at once)", "incremental (after landmark 4)"], ex["true_pose"], 0.95,
                     "Batch against incremental")

# %% [markdown]
# ## Exercises
# 1. Correlate the readings: replace the block-diagonal $Q$ by one with off-diagonal blocks (use
#    `filterpy`'s `update` directly with your own `R=`). Does the first-order incremental sequence still
#    equal the batch?
# 2. Make $\hat\Sigma$ 100 times larger (`Sigma0 = np.eye(3)`). Does the gap between re-linearised
#    incremental and batch grow or shrink? Why?
# 3. Count the cost: the batch update inverts one 8x8 matrix, the incremental one four 2x2 matrices. Which
#    would you pick for 200 landmarks?
