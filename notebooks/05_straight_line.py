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
# update (steps 8-15) shrinks it. The true path and the estimate are drawn with the 95 % ellipse after
# every prediction (red) and after every update that saw a landmark (blue).

# %%
# %matplotlib inline
import numpy as np

from ekfteach.formatting import show
from ekfteach.plotting import plot_straight_line
from ekfteach.simulation import CONTROL_COV, LANDMARKS, MEASUREMENT_COV, straight_line_run

SEED = 0
show("landmarks", LANDMARKS)
show("R (control covariance)", CONTROL_COV)
show("Q (measurement covariance)", MEASUREMENT_COV)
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
    print(f"step {k + 1:2d}: std y after prediction {std_pred:.3f}, after update {std_post:.3f}   sees {seen}")

# %% [markdown]
# ## How far off is the estimate?
# The error against the true pose, and how many standard deviations that is: an honest filter is rarely
# more than 2 or 3 standard deviations off (notebook 07 makes this precise).

# %%
err = run["mu"] - run["true"]
std = np.sqrt(np.einsum("kii->ki", run["Sigma"]))[1:]
print(f"largest |x error| {np.max(np.abs(err[:, 0])):.3f}, largest |y error| {np.max(np.abs(err[:, 1])):.3f}")
print(f"largest |y error| / std y: {np.max(np.abs(err[1:, 1]) / std[:, 1]):.2f}")

# %% [markdown]
# ## Exercises
# 1. Change `SEED` and re-run. Which features of the figure stay the same and which change?
# 2. Set `sensing_range=0.5` (the robot never sees a landmark). How does the ellipse grow over 20 steps?
# 3. Pass `control_cov=np.diag([0.0025, 0.01])` (more heading noise). Where does the ellipse stop looking like
#    the cloud of possible poses? (Notebook 08.)
# 4. Add a third landmark at `(11, 0.5)` with `landmarks=np.vstack([LANDMARKS, [[11, 0.5]]])`.
