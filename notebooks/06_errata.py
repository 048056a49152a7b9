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
# # 06 · Errata: the handout's numbers, reproduced and corrected
#
# **What this teaches.** How to audit a worked example. For every quantity the handout prints, we show the
# printed value, the correct value (the reference case of ERRATA.md), and, where ERRATA.md names a mistake
# (M1-M8), the mistaken computation run here: it reproduces the printed digits. Nothing is typed in as a
# result; the printed numbers live in `ekfteach.handout` and are only compared against.
#
# Verdicts compare at the printed precision: *agrees* (rounds to the printed digits), *agrees to the last
# digit* (off by one unit of the last digit: truncated, or computed from rounded inputs), *differs*.

# %%
import numpy as np

from ekfteach import handout
from ekfteach.errata import audit, literal_box_update
from ekfteach.example import worked_example
from ekfteach.filter import LectureEKF, bearing_residual
from ekfteach.formatting import show
from ekfteach.models import measure, measurement_jacobian

rows = audit()
for r in rows:
    tag = f"[{r['mistake']}] " if r["mistake"] else ""
    print(f"{r['what']:22s} {tag}printed vs correct: {r['verdict_correct']}"
          + (f"; printed vs mistaken computation: {r['verdict_reproduced']}" if r["reproduced"] is not None else ""))

# %% [markdown]
# ## Each quantity, side by side
# Printed, correct, and (where there is a mistake) what the mistaken computation gives. Decimals follow the
# printed precision plus one.

# %%
for r in rows:
    d = int(min(8, handout.PRINTED_DECIMALS[r["key"]].max() + 1))
    print(f"=== {r['what']} {('(' + r['mistake'] + ')') if r['mistake'] else ''} {r['note']}")
    show("printed  ", r["printed"], d)
    show("correct  ", r["correct"], d, note=r["verdict_correct"])
    if r["reproduced"] is not None:
        show("mistaken ", r["reproduced"], d, note=r["verdict_reproduced"])

# %% [markdown]
# ## Mistakes in the algorithm box
# Two are names, not numbers: step 8 calls the offset $\sigma = [\sigma_x, \sigma_y]$ and steps 9-11 then use
# $\delta_x, \delta_y$ (one vector, $\delta = m - \hat\mu_{x,y}$); step 6 writes $Q = \mathrm{diag}(\sigma_r, \sigma_\psi)$ with
# standard-deviation names, but its entries are used as variances. Step 11's printed signs (and its $-1/q$)
# are checked against a finite difference in notebook 02 and rejected by the exercise check in notebook 10.
# The other two are computed here.
#
# **Step 12, "- Q".** With $H\hat\Sigma H^T - Q$ the filter treats the sensor as if its noise were negative:
# the innovation covariance comes out smaller than the prediction's own spread, and the gain too large.
# Once $\Sigma$ is as tight as the sensor (after the batch update, say), $H\Sigma H^T - Q$ is not even
# positive definite. The printed numbers used + Q.

# %%
ex = worked_example()
m1 = ex["landmarks"][0]
for label, mu, Sigma in [("prior", ex["mu_pred"], ex["Sigma_pred"]), ("after batch", ex["batch"]["mu"], ex["batch"]["Sigma"])]:
    H1 = measurement_jacobian(mu, m1)
    show(f"{label}: eigenvalues of H Sigma H^T - Q", np.linalg.eigvalsh(H1 @ Sigma @ H1.T - ex["Q"]), 5)
    show(f"{label}: eigenvalues of H Sigma H^T + Q", np.linalg.eigvalsh(H1 @ Sigma @ H1.T + ex["Q"]), 5)

# %% [markdown]
# **Steps 12-15 read literally**: every gain from the prior, corrections summed. Each landmark acts as if
# it were the only one, so $\mu$ is over-corrected and $\Sigma$ is no longer a covariance.

# %%
lit = literal_box_update(ex["mu_pred"], ex["Sigma_pred"], ex["z_noisy"], ex["landmarks"], ex["Q"],
                         measure, measurement_jacobian, bearing_residual)
show("mu, literal box", lit["mu"])
show("mu, batch      ", ex["batch"]["mu"])
show("eigenvalues of Sigma, literal box", np.linalg.eigvalsh((lit["Sigma"] + lit["Sigma"].T) / 2), 5)

# %% [markdown]
# **M2 in the filter.** Fed the printed atan readings unconverted, a correct (atan2) filter believes landmarks
# 2 and 3 are seen half a turn away from where it expects them, and drags $y$ and $\theta$ far off.

# %%
ekf = LectureEKF(ex["mu0"], ex["Sigma0"], ex["R"], ex["Q"])
ekf.predict(ex["u"])
ekf.update_batch(handout.PRINTED["z_noisy"], ex["landmarks"])
show("mu from unconverted readings", ekf.mu)

# %% [markdown]
# ## Exercises
# 1. In `five_block_update`, pass `n1=[0.05, -0.02]` (a noise-sized first block). How much do the batch $\mu$
#    and the leftover $\mu^1$ move? Why can no choice of $n_1$ change the printed $\Sigma$?
# 2. Fix only M3 (four blocks, not five) but keep atan and the stale q. Which printed numbers still agree?
# 3. The printed $\Sigma^1$ has a smaller diagonal than the printed $\Sigma^4$. Explain why that alone proves
#    $\Sigma^4$ is not the result of three more updates.
