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
# # 05 · Driving the straight line (the handout's Figure 1)
#
# **What this teaches.** The whole of Algorithm 1 over many steps: the robot drives a straight line; each
# prediction (steps 2-5) grows the error ellipse, and each time a landmark comes within sensing range the
# update (steps 6-15, incremental) shrinks it. The true path and the estimate are drawn with the 95 % ellipse
# after every prediction (vermillion) and after every update that saw a landmark (blue).
#
# Needs from before: one prediction ([notebook 01](01_prediction.ipynb)), one reading
# ([notebook 02](02_measurement.ipynb)) and one incremental update ([notebook 03](03_incremental_update.ipynb)).
# This run has its own noise levels (below), not the worked example's.

# %%
# %matplotlib inline
# %config InlineBackend.figure_formats = ["png"]
import numpy as np

from ekfteach.lecture.exercises import check_answer
from ekfteach.presentation.formatting import number, show
from ekfteach.presentation.plotting import plot_straight_line
from ekfteach.studies.simulation import CONTROL_COV, LANDMARKS, MEASUREMENT_COV, straight_line_run

SEED = 0
show("landmarks", LANDMARKS, note="m")
show("R (control covariance)", CONTROL_COV, note="std 0.05 m on T, 0.04 rad on phi")
show("Q (measurement covariance)", MEASUREMENT_COV, note="std 0.1 m on r, 0.05 rad on psi")

# %% [markdown]
# ## the whole loop over 20 steps
# `ekfteach.studies.simulation.straight_line_run` drives 20 commands $u = [1, 0]$ from the origin. At each step the
# world moves the true pose with noise drawn from $R$ (seed 0); the filter predicts with the commanded $u$;
# every landmark within 3 m of the true pose gives a reading with noise drawn from $Q$, and the filter
# updates with it (`LectureEKF.update_landmark`).

# %%
run = straight_line_run(SEED, n_steps=20, step_length=1.0, sensing_range=3.0)
plot_straight_line(run, confidence=0.95)

# %% [markdown]
# ## The uncertainty, step by step
# The standard deviation of the lateral position $y$ grows faster than linearly between sightings (a heading
# error turns into a growing sideways error) and drops at each step with a reading.

# %%
for k in range(run["params"]["n_steps"]):
    std_pred = np.sqrt(run["Sigma_hat"][k][1, 1])
    std_post = np.sqrt(run["Sigma"][k + 1][1, 1])
    seen = ", ".join(f"landmark {i + 1}" for i in run["seen"][k]) or "-"
    print(f"step {k + 1:2d}: std y after prediction {std_pred:.3f} m, after update {std_post:.3f} m   sees {seen}")

# %% [markdown]
# ## How far off is the estimate?
# The error against the true pose, and how many standard deviations that is: an honest filter is rarely
# more than 2 or 3 standard deviations off ([notebook 07](07_consistency.ipynb) makes this precise).

# %%
err = run["mu"] - run["true"]
std = np.sqrt(np.einsum("kii->ki", run["Sigma"]))[1:]
print(f"largest |x error| {np.max(np.abs(err[:, 0])):.3f} m, largest |y error| {np.max(np.abs(err[:, 1])):.3f} m")
print(f"largest |y error| / std y: {np.max(np.abs(err[1:, 1]) / std[:, 1]):.2f}")

# %% [markdown]
# ## Exercises
# Each exercise has a cell to start from; numeric answers go into the `answer_...` name, checked below it.
# The answers are hidden under **Answer** and in collapsed solution cells: try first.
#
# **1.** Change `SEED` to 1 and 2 and re-run the cells above. Which features of the figure stay the same and
# which change?
#
# <details><summary>Answer</summary>
#
# The true path, the estimate and the readings change with the seed. The ellipses hardly change: $\Sigma$ does
# not depend on the readings, only on the commands, $R$, $Q$ and the linearisation points, which move little.
# What does change them is *when* a landmark is in range, since that depends on the true pose: seed 0 sees
# landmark 2 at steps 14-16, seed 1 at steps 13-17, seed 2 at steps 13-18; std y after step 20 is 0.35,
# 0.36 and 0.38 m.
# </details>
#
# **2.** Set `sensing_range=0.5` (the robot never sees a landmark). How large is the standard deviation of
# $y$ after 20 steps, and how does it compare with that of $x$?

# %%
blind = straight_line_run(SEED, n_steps=20, step_length=1.0, sensing_range=0.5)

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_05_2 = np.sqrt(blind["Sigma"][-1][1, 1])

# %%
print(check_answer("05.2", answer_05_2))

# %% [markdown]
# <details><summary>Answer</summary>
#
# About 2.14 m in $y$ against 0.22 m in $x$. The $x$ error only adds up the noise on $T$ (variance
# $20 \times 0.0025$, std 0.22 m); the $y$ error adds up heading errors that each act on every later metre,
# which grows like $n^{1.5}$ ([notebook 01](01_prediction.ipynb), exercise 3).
# </details>
#
# **3.** Pass `control_cov=np.diag([0.0025, 0.01])` (heading std 0.1 rad). Where does the ellipse stop looking
# like the cloud of possible poses?
#
# <details><summary>Answer</summary>
#
# Far from the last sighting, where the heading uncertainty has had many metres to act: the poses the robot
# may have reached lie on an arc around where it last knew its heading, and the straight ellipse covers the
# wrong place at its ends. [Notebook 08](08_linearisation.ipynb) draws this for one step.
# </details>
#
# **4.** Add a third landmark at `(11, 0.5)`, between the two (`landmarks=np.vstack([LANDMARKS, [[11, 0.5]]])`).
# At which steps does the robot now see it, and what is the largest standard deviation of $y$ after a prediction
# over the whole run (it is 0.50 m without the third landmark)?

# %%
three = straight_line_run(SEED, n_steps=20, step_length=1.0, sensing_range=3.0,
                          landmarks=np.vstack([LANDMARKS, [[11.0, 0.5]]]))

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_05_4 = max(np.sqrt(S[1, 1]) for S in three["Sigma_hat"])

# %%
print("steps that see landmark 3:", [k + 1 for k, seen in enumerate(three["seen"]) if 2 in seen])
print(check_answer("05.4", answer_05_4))

# %% [markdown]
# <details><summary>Answer</summary>
#
# Landmark 3 is seen at steps 9-13, closing the gap between the two others; the largest predicted std y
# drops from 0.50 m (step 14, just before landmark 2 comes in range) to 0.37 m, now at the end of the run
# (step 20), where no landmark is left. The largest uncertainty sits wherever the longest stretch without a
# landmark ends. (The third landmark's readings also draw from the same random stream, so the noise of later
# steps differs from the two-landmark run.)
# </details>
