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
# # 03 · The incremental (per-landmark) update
#
# **What this teaches.** Algorithm 1, steps 12-15 in incremental mode: one landmark at a time, the gain
# $K^i = \hat\Sigma H^{iT}(H^i\hat\Sigma H^{iT} + Q)^{-1}$ (step 12 with **+ Q**; the box's "- Q" is a
# typo), then $\mu \leftarrow \mu + K^i(z^i - \hat z^i)$ and $\Sigma \leftarrow (I - K^iH^i)\Sigma$, and
# the next landmark starts from the new estimate, re-linearised there. Read literally, the box computes
# every gain from the prior and sums them: that over-corrects (notebook 06).

# %%
# %matplotlib inline
import numpy as np

from ekfteach import LectureEKF
from ekfteach.example import worked_example
from ekfteach.formatting import show
from ekfteach.plotting import plot_update_sequence

ex = worked_example()
ekf = LectureEKF(ex["mu0"], ex["Sigma0"], control_cov=ex["R"], measurement_cov=ex["Q"])
ekf.predict(ex["u"])
show("mu_hat", ekf.mu)
show("Sigma_hat", ekf.Sigma_hat)

# %% [markdown]
# ## One landmark at a time
# Each call to `update_landmark` is steps 8-15 for one reading, linearised at the current estimate. After
# it, the filter keeps the step's $\hat z$, $H$, $S$, $K$ and innovation for display.

# %%
states = []
for i, (z_i, m) in enumerate(zip(ex["z_noisy"], ex["landmarks"]), 1):
    ekf.update_landmark(z_i, m)
    print(f"--- landmark {i} at {m.tolist()} ---")
    show("z - z_hat", ekf.innovation)
    show(f"K^{i}", ekf.K)
    show(f"mu^{i}", ekf.mu)
    show(f"Sigma^{i}", ekf.Sigma, 6)
    states.append({"mu": ekf.mu, "Sigma": ekf.Sigma})

# %% [markdown]
# ## The ellipse shrinks landmark by landmark
# Each reading adds information, so the covariance can only shrink. The first landmark removes most of
# it; later ones refine. The numbers under the figure are the standard deviations of $x$ and $y$.

# %%
for i, s in enumerate(states, 1):
    print(f"after landmark {i}: std x = {np.sqrt(s['Sigma'][0, 0]):.4f}, std y = {np.sqrt(s['Sigma'][1, 1]):.4f}")
plot_update_sequence(ex["mu_pred"], ex["Sigma_pred"], states, [f"after landmark {i}" for i in range(1, 5)],
                     ex["true_pose"], 0.95, "Incremental update")

# %% [markdown]
# ## Why y and theta stay equal
# $\hat\Sigma$ has rank 2 with $\Sigma_{yy} = \Sigma_{y\theta} = \Sigma_{\theta\theta}$. Every gain then has equal
# $y$ and $\theta$ rows, so every update moves $y$ and $\theta$ by the same amount, and the structure survives.

# %%
print("mu_y == mu_theta after every landmark:", all(abs(s["mu"][1] - s["mu"][2]) < 1e-12 for s in states))

# %% [markdown]
# ## Exercises
# 1. Update with the landmarks in reverse order (`ex["z_noisy"][::-1]`, `ex["landmarks"][::-1]`). How much
#    does the final $\mu$ change? (Notebook 04 explains why it changes at all.)
# 2. Make $Q$ ten times larger (`measurement_cov=10 * ex["Q"]`). How much does the first landmark shrink
#    the ellipse now?
# 3. Use only landmark 1. Which direction of the ellipse stays long, and why can one landmark not fix it?
