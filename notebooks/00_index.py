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
# # 00 · Index: Algorithm 1, step by step, and where each step is taught
#
# **What this teaches.** How the series is built. The lecture handout's Algorithm 1 (EKF localization with a
# range-bearing sensor and known landmarks) has steps 2-16. Each row below links the step to the `ekfteach`
# function that computes it and to the notebook section that computes it in front of you. Then: how to run
# the series, what each notebook needs from the ones before, and where the handout's mistakes are listed.
#
# The lecture's **R** is the control covariance and its **Q** the measurement covariance; filterpy swaps the
# letters (the table is in `ekfteach/core/filter.py`'s docstring and in the README).

# %% [markdown]
# ## algorithm 1 step by step
#
# | step | what it computes | in `ekfteach` | taught in |
# |---|---|---|---|
# | 2 | $\hat\mu = \mu + [T\cos(\theta+\phi), T\sin(\theta+\phi), \phi]$ | `models.motion` ([models.py](../ekfteach/core/models.py)) | [01, step 2](01_prediction.ipynb#step-2-the-motion-model) |
# | 3 | $F = \partial\,\text{motion} / \partial\mu$ | `models.motion_jacobians` ([models.py](../ekfteach/core/models.py)) | [01, steps 3 and 4](01_prediction.ipynb#steps-3-and-4-the-motion-jacobians) |
# | 4 | $G = \partial\,\text{motion} / \partial u$ | `models.motion_jacobians` ([models.py](../ekfteach/core/models.py)) | [01, steps 3 and 4](01_prediction.ipynb#steps-3-and-4-the-motion-jacobians) |
# | 5 | $\hat\Sigma = F\Sigma F^T + GRG^T$ | `LectureEKF.predict` ([filter.py](../ekfteach/core/filter.py)) | [01, step 5](01_prediction.ipynb#step-5-the-predicted-covariance) |
# | 6 | $Q$, the covariance of one reading | `LectureEKF(measurement_cov=Q)`, `example.MEASUREMENT_COV` ([example.py](../ekfteach/lecture/example.py)) | [02, step 6](02_measurement.ipynb#step-6-the-measurement-covariance) |
# | 7 | for every observed landmark | `LectureEKF.update_landmark` (one) or `update_batch` (all) ([filter.py](../ekfteach/core/filter.py)) | [02, steps 7 to 10](02_measurement.ipynb#steps-7-to-10-from-a-pose-to-a-reading) |
# | 8-10 | $\delta = m - (x, y)$, $q = \delta^T\delta$, $\hat z = [\sqrt q, \mathrm{atan2}(\delta_y, \delta_x) - \theta]$ | `models.measure` ([models.py](../ekfteach/core/models.py)) | [02, steps 7 to 10](02_measurement.ipynb#steps-7-to-10-from-a-pose-to-a-reading) |
# | 11 | $H = \partial\hat z / \partial\mu$ | `models.measurement_jacobian` ([models.py](../ekfteach/core/models.py)) | [02, step 11](02_measurement.ipynb#step-11-the-measurement-jacobian) (derived); [03, at the re-linearised point](03_incremental_update.ipynb#step-11-again-the-jacobian-at-the-re-linearised-point) |
# | 12 | $S = H\Sigma H^T + Q$, $K = \Sigma H^T S^{-1}$ | filterpy's `ExtendedKalmanFilter.update`, called by `LectureEKF._update` ([filter.py](../ekfteach/core/filter.py)) | [03, step 12](03_incremental_update.ipynb#step-12-innovation-covariance-and-gain); [04, batch](04_batch_update.ipynb#steps-11-to-15-in-batch-mode) |
# | 13 | end of the loop over landmarks | incremental: one `update_landmark` per reading | [03, step 11 again](03_incremental_update.ipynb#step-11-again-the-jacobian-at-the-re-linearised-point) (the loop) |
# | 14 | $\mu = \hat\mu + K(z - \hat z)$, bearing wrapped | filterpy's `update` with `filter.bearing_residual` ([filter.py](../ekfteach/core/filter.py)) | [03, step 14](03_incremental_update.ipynb#step-14-the-mean-update); [04, batch](04_batch_update.ipynb#steps-11-to-15-in-batch-mode) |
# | 15 | $\Sigma = (I - KH)\hat\Sigma$ (filterpy: Joseph form) | filterpy's `update` | [03, step 15](03_incremental_update.ipynb#step-15-the-covariance-update-in-joseph-form); [04, batch](04_batch_update.ipynb#steps-11-to-15-in-batch-mode) |
# | 16 | return $\mu$, $\Sigma$ | `LectureEKF.mu`, `LectureEKF.Sigma` ([filter.py](../ekfteach/core/filter.py)) | [03, step 16](03_incremental_update.ipynb#step-16-the-result-after-four-landmarks); [05, the whole loop](05_straight_line.ipynb#the-whole-loop-over-20-steps) |
#
# `worked_example()` ([example.py](../ekfteach/lecture/example.py)) runs steps 2-16 on the handout's example and keeps
# every intermediate quantity; `python -m ekfteach example` prints them.

# %% [markdown]
# ## the notebooks and what each needs
#
# | notebook | one idea | needs from before |
# |---|---|---|
# | [01 · prediction](01_prediction.ipynb) | steps 2-5: where the robot thinks it is, and how uncertain | nothing |
# | [02 · measurement](02_measurement.ipynb) | steps 6-11: readings, $\hat z$, $H$ derived; atan2 and wrap-around | $\hat\mu$ and the true pose (01) |
# | [03 · incremental update](03_incremental_update.ipynb) | steps 11-16, one landmark at a time: $S$, $K$, Joseph form | $\hat\mu, \hat\Sigma$ (01); $Q, \hat z, H$ (02) |
# | [04 · batch update](04_batch_update.ipynb) | steps 11-15 with all landmarks stacked; when batch equals incremental | 01, 02, and the incremental result (03) |
# | [05 · straight line](05_straight_line.ipynb) | the handout's Figure 1: the whole loop over 20 steps | 01-03 |
# | [06 · errata](06_errata.ipynb) | every printed number of the handout: printed, correct, the mistake reproduced | 01-04 |
# | [07 · consistency](07_consistency.ipynb) | NEES and NIS: does the filter report the covariance its errors have? | 05; $S$ (03) |
# | [08 · linearisation](08_linearisation.ipynb) | where the tangent models fail, with Monte Carlo standard errors | 01-03 |
# | [09 · explore live](09_explore_live.ipynb) | sliders over Figure 1's noise, landmark and sensing range | 05 |
# | [10 · exercises](10_exercises.ipynb) | write F, G, H and one update yourself; checks say where it is wrong | 01-03 |
# | [11 · UKF and particle filter](11_ukf_and_particle_filter.ipynb) | the same localization with an unscented Kalman filter and a particle filter, compared with the EKF | 05, 07, 08 |
# | [12 · data association](12_data_association.ipynb) | which reading belongs to which landmark: gating with the innovation covariance | 03, 07 |
#
# The handout's mistakes (M1-M8 and the algorithm box's) are listed in [the errata](../docs/errata.md) and
# reproduced one by one in [notebook 06](06_errata.ipynb), for example
# [M3, the five blocks](06_errata.ipynb#m3-arrays-one-block-too-long) and
# [the box's "- Q"](06_errata.ipynb#the-box-step-12-minus-q).

# %% [markdown]
# ## how to run the series
# 1. Set up once, from the repository's root: `python3 -m venv .venv && .venv/bin/pip install -r requirements.txt`.
# 2. Open the notebooks: `.venv/bin/jupyter lab notebooks/`. Run each top to bottom (*Run > Run All Cells*), in
#    the order above; every notebook recomputes what it needs, so any one also runs on its own.
# 3. Change a number and re-run: every random draw is seeded (`SEED`, `seed=`), so the same settings give the
#    same numbers, and a changed number shows only your change.
# 4. Exercises close each notebook. Each has a cell to start from; numeric answers go into an `answer_...` name
#    and a check says right or wrong. Answers are hidden under **Answer** and in collapsed solution cells.
#
# For maintainers: edit the jupytext source `NN_name.py`, then `.venv/bin/python -m ekfteach notebooks` (or
# `... notebooks --only 03 06` for some) rebuilds and re-executes the notebooks in place; `.venv/bin/python -m pytest`
# re-runs every notebook and compares each stored output (nbval).

# %% [markdown]
# ## Exercises
# **1.** Before opening notebook 01: which steps of Algorithm 1 use the motion model, which the measurement model,
# and which neither?
#
# <details><summary>Answer</summary>
#
# The motion model and its Jacobians: steps 2-5. The measurement model and its Jacobian: steps 8-11. Neither:
# steps 6-7 and 12-16 are the Kalman filter itself, the same for every model (which is why filterpy can do them).
# </details>
#
# **2.** The handout's step 12 reads $K = \hat\Sigma H^T(H\hat\Sigma H^T - Q)^{-1}$. Without computing anything: why
# must it be $+ Q$?
#
# <details><summary>Answer</summary>
#
# $S = H\hat\Sigma H^T + Q$ is the covariance of the innovation $z - \hat z$: the prediction's error seen through $H$
# plus the sensor's own, independent noise; variances of independent errors add. With $- Q$, a noisier sensor would
# get a *larger* gain. [Notebook 06](06_errata.ipynb#the-box-step-12-minus-q) computes what goes wrong.
# </details>
