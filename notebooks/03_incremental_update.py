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
# **What this teaches.** Algorithm 1, steps 11-16 in incremental mode: one landmark at a time. For each
# reading: $H^i$ and $\hat z^i$ at the *current* estimate (re-linearised), the innovation covariance
# $S^i = H^i\Sigma H^{iT} + Q$ and the gain $K^i = \Sigma H^{iT} (S^i)^{-1}$ (step 12 with **+ Q**; the box's
# "- Q" is a typo), then $\mu \leftarrow \mu + K^i(z^i - \hat z^i)$ (step 14) and
# $\Sigma \leftarrow (I - K^iH^i)\Sigma$ (step 15), and the next landmark starts from the new estimate. Read
# literally, the box computes every gain from the prior and sums them: that over-corrects
# ([notebook 06](06_errata.ipynb)).
#
# Needs from before: steps 2-5 ([notebook 01](01_prediction.ipynb)) give $\hat\mu$ and $\hat\Sigma$; steps 6-11
# ([notebook 02](02_measurement.ipynb)) give $Q$, $\hat z$ and $H$.

# %%
# %matplotlib inline
# %config InlineBackend.figure_formats = ["png"]
import numpy as np

from ekfteach import LectureEKF
from ekfteach.lecture.example import worked_example
from ekfteach.lecture.exercises import check_answer
from ekfteach.presentation.formatting import agree, fmt, number, show
from ekfteach.core.models import measure, measurement_jacobian
from ekfteach.presentation.plotting import plot_update_sequence

ex = worked_example()
ekf = LectureEKF(ex["mu0"], ex["Sigma0"], control_cov=ex["R"], measurement_cov=ex["Q"])
ekf.predict(ex["u"])
show("mu_hat", ekf.mu, note="step 2")
show("Sigma_hat", ekf.Sigma_hat, note="step 5")

# %% [markdown]
# ## step 11 again the jacobian at the re-linearised point
# `LectureEKF.update_landmark` is steps 8-15 for one reading, linearised at the **current** estimate. For
# landmark 1 that is still $\hat\mu$; from landmark 2 on, $H^i$ and $\hat z^i$ are computed at the estimate left
# by the landmarks before, so they differ from the $H^i$ of [notebook 02](02_measurement.ipynb) (all at
# $\hat\mu$). After each update the filter keeps the step's $\hat z$, $H$, $S$, $K$ and innovation for display.

# %%
states, priors = [], []
for i, (z_i, m) in enumerate(zip(ex["z_noisy"], ex["landmarks"]), 1):
    priors.append({"mu": ekf.mu, "Sigma": ekf.Sigma})
    ekf.update_landmark(z_i, m)
    states.append({"mu": ekf.mu, "Sigma": ekf.Sigma, "H": ekf.H, "S": ekf.S.copy(), "K": ekf.K.copy(),
                   "z_hat": ekf.z_hat, "innovation": ekf.innovation})
    print(f"--- landmark {i} at {fmt(m)}, linearised at mu = {fmt(priors[-1]['mu'], 4)} ---")
    show(f"H^{i}", ekf.H, 4, note="step 11 at the current estimate")
    show(f"H^{i} at mu_hat", ex["H"][i - 1], 4, note="notebook 02: " + ("the same point" if i == 1 else "another point"))
    show(f"z_hat^{i}", ekf.z_hat, 4, note="step 10 at the current estimate")

# %% [markdown]
# ## step 12 innovation covariance and gain
# $S^i = H^i\Sigma H^{iT} + Q$ is the covariance of the innovation $z^i - \hat z^i$: the uncertainty of the
# prediction seen through $H^i$, plus the sensor's. The gain weighs the two: $K^i = \Sigma H^{iT} (S^i)^{-1}$.
# The first $S$ is dominated by the prediction ($\hat\Sigma$ is ten times $Q$); by landmark 4, $\Sigma$ is
# small and $S$ is close to $Q$: the filter trusts its estimate more, and each gain is smaller.

# %%
for i, s in enumerate(states, 1):
    show(f"S^{i}", s["S"], 4, note="step 12, 2x2")
    show(f"K^{i}", s["K"], 4, note="step 12, 3x2")

# %% [markdown]
# ## step 14 the mean update
# $\mu \leftarrow \mu + K^i(z^i - \hat z^i)$, the bearing innovation wrapped to $[-\pi, \pi)$.

# %%
for i, s in enumerate(states, 1):
    show(f"z^{i} - z_hat^{i}", s["innovation"], 4)
    show(f"mu^{i}", s["mu"], 5, note="step 14")

# %% [markdown]
# ## step 15 the covariance update in joseph form
# The handout's step 15 is $\Sigma \leftarrow (I - K H)\Sigma$. filterpy computes it in **Joseph form**,
# $\Sigma \leftarrow (I - KH)\Sigma(I - KH)^T + K Q K^T$, in `ExtendedKalmanFilter.update`
# (`filterpy/kalman/EKF.py`, the two lines after `I_KH = self._I - dot(self.K, H)`; filterpy's `R` there is the
# lecture's $Q$). For the optimal gain the two are equal (expand: $(I - KH)\Sigma H^T = K Q$, so the extra
# terms cancel); the Joseph form stays symmetric and positive semi-definite under round-off, and is right
# for *any* gain. With half the optimal gain, the short form is simply wrong.

# %%
for i, (p, s) in enumerate(zip(priors, states), 1):
    short = (np.eye(3) - s["K"] @ s["H"]) @ p["Sigma"]
    print(f"landmark {i}: filterpy's Joseph-form Sigma and (I - K H) Sigma", agree(s["Sigma"], short, 1e-8))
    show(f"Sigma^{i}", s["Sigma"], 4, note="step 15")
K_half = 0.5 * states[0]["K"]
I_KH = np.eye(3) - K_half @ states[0]["H"]
joseph = I_KH @ priors[0]["Sigma"] @ I_KH.T + K_half @ ex["Q"] @ K_half.T
print("gain K^1 / 2, Joseph form and (I - K H) Sigma:", agree(joseph, I_KH @ priors[0]["Sigma"], 1e-8))

# %% [markdown]
# ## step 16 the result after four landmarks
# The filter returns $\mu^4$ and $\Sigma^4$. Each reading adds information, so the covariance can only shrink.
# The first landmark removes most of it; later ones refine. The numbers above the figure are the standard
# deviations of $x$ and $y$ (m); the figure's markers are the means.

# %%
for i, s in enumerate(states, 1):
    print(f"after landmark {i}: std x = {number(np.sqrt(s['Sigma'][0, 0]), 3)} m, "
          f"std y = {number(np.sqrt(s['Sigma'][1, 1]), 3)} m")
plot_update_sequence(ex["mu_pred"], ex["Sigma_pred"], states, [f"after landmark {i}" for i in range(1, 5)],
                     ex["true_pose"], 0.95, "Incremental update")

# %% [markdown]
# ## Why y and theta stay equal
# $\hat\Sigma$ has rank 2 with $\Sigma_{yy} = \Sigma_{y\theta} = \Sigma_{\theta\theta}$. Every gain then has equal
# $y$ and $\theta$ rows, so every update moves $y$ and $\theta$ by the same amount, and the structure survives.

# %%
print("mu_y and mu_theta after every landmark:", agree([s["mu"][1] for s in states], [s["mu"][2] for s in states], 1e-9))

# %% [markdown]
# ## Exercises
# Each exercise has a cell to start from; numeric answers go into the `answer_...` name, checked below it.
# The answers are hidden under **Answer** and in collapsed solution cells: try first.
#
# **1.** Update with the landmarks in reverse order (`ex["z_noisy"][::-1]`, `ex["landmarks"][::-1]`), from
# the same prediction: write `reverse_order_mu(ex)` (a fresh `LectureEKF`, `predict`, then `update_landmark`
# in a loop). Give the final $\mu$. How much does it differ from the forward order? Why does the
# order matter at all? ([Notebook 04](04_batch_update.ipynb) explains it.)

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
def reverse_order_mu(ex):
    """Predict, then update with landmarks 4, 3, 2, 1; return the final mu."""
    ekf_rev = LectureEKF(ex["mu0"], ex["Sigma0"], control_cov=ex["R"], measurement_cov=ex["Q"])
    ekf_rev.predict(ex["u"])
    for z_i, m in zip(ex["z_noisy"][::-1], ex["landmarks"][::-1]):
        ekf_rev.update_landmark(z_i, m)
    return ekf_rev.mu


answer_03_1 = reverse_order_mu(ex)

# %%
print(check_answer("03.1", answer_03_1))

# %% [markdown]
# <details><summary>Answer</summary>
#
# The reverse order ends at $\mu \approx [1.0162, -0.0844, -0.0844]$, about $9 \times 10^{-5}$ m from the forward
# order in $x$ and $3 \times 10^{-5}$ m in $y$ (`answer_03_1 - states[-1]["mu"]`). The order matters only
# because each landmark is linearised at a different estimate: with every $H$ at one point and first-order
# predictions, any order gives the batch result exactly.
# </details>
#
# **2.** Make $Q$ ten times larger (`measurement_cov=10 * ex["Q"]`): write `shrink_factor(ex, Q)`. By what factor does the first landmark
# shrink the standard deviation of $x$ now (std x before over std x after)? And with the original $Q$?

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
def shrink_factor(ex, Q):
    """std x after the prediction over std x after landmark 1, with measurement covariance Q."""
    ekf_q = LectureEKF(ex["mu0"], ex["Sigma0"], control_cov=ex["R"], measurement_cov=Q)
    ekf_q.predict(ex["u"])
    std_x_before = np.sqrt(ekf_q.Sigma[0, 0])
    ekf_q.update_landmark(ex["z_noisy"][0], ex["landmarks"][0])
    return std_x_before / np.sqrt(ekf_q.Sigma[0, 0])


answer_03_2 = shrink_factor(ex, 10 * ex["Q"])

# %%
print(check_answer("03.2", answer_03_2))

# %% [markdown]
# <details><summary>Answer</summary>
#
# With $10Q$ the first landmark shrinks std x by a factor of about 1.17 (0.1 m to 0.086 m); with the original
# $Q$ by about 2.1 (0.1 m to 0.048 m, the first line above the figure). A noisier sensor gets a smaller gain:
# $S$ is larger, so $K = \Sigma H^T S^{-1}$ is smaller.
# </details>
#
# **3.** Use only landmark 1. One reading is two numbers (range, bearing) for three unknowns
# $(x, y, \theta)$, yet here the $(x, y)$ ellipse shrinks in every direction. Give the largest eigenvalue of
# the $(x, y)$ block of $\Sigma$ after landmark 1 (m$^2$; it was 0.01 before), and explain why one landmark
# is enough in this example. (Hint: the rank of $\hat\Sigma$.)

# %%
ekf_one = LectureEKF(ex["mu0"], ex["Sigma0"], control_cov=ex["R"], measurement_cov=ex["Q"])
ekf_one.predict(ex["u"])
ekf_one.update_landmark(ex["z_noisy"][0], ex["landmarks"][0])

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_03_3 = np.linalg.eigvalsh(ekf_one.Sigma[:2, :2])[-1]

# %%
print(check_answer("03.3", answer_03_3))

# %% [markdown]
# <details><summary>Answer</summary>
#
# About $2.37 \times 10^{-3}$ m$^2$ (std 0.049 m), the other eigenvalue $5.0 \times 10^{-4}$. $\hat\Sigma$ has rank 2:
# the prediction knows that $\theta - \hat\mu_\theta = y - \hat\mu_y$ (both come from the one heading error), so
# only two unknowns are free, and a range and a bearing fix two. With a full-rank prior one landmark leaves
# one direction (slide around the landmark while turning) unobserved: [notebook 08](08_linearisation.ipynb)
# shows it.
# </details>
