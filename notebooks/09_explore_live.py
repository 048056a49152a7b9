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
# # 09 · Explore it live
#
# **What this teaches.** How the straight-line run ([notebook 05](05_straight_line.ipynb), the handout's
# Figure 1) responds to its knobs: heading noise (the lecture's $R$), range and bearing noise (its $Q$), where
# the first landmark stands, and how far the sensor sees. Move a slider and the run is simulated and filtered
# again with the same seed, so only your change differs.
#
# Sliders need a live kernel (JupyterLab or Notebook: run the notebook, then move them). In a static view (a
# web page, or a viewer without a kernel) the sliders cannot run; the figure below them shows the run at its
# default values, drawn by the same function (`ekfteach.presentation.plotting.explore_figure`). Needs from before: the
# straight-line run of [notebook 05](05_straight_line.ipynb).

# %%
# %matplotlib inline
# %config InlineBackend.figure_formats = ["png"]
import ipywidgets as widgets
import numpy as np
from IPython.display import display

from ekfteach.lecture.exercises import check_answer
from ekfteach.presentation.plotting import explore_figure
from ekfteach.studies.simulation import LANDMARKS, straight_line_run

DEFAULTS = {"heading_std": 0.04, "range_std": 0.1, "bearing_std": 0.05, "landmark_x": 7.0, "landmark_y": 2.0,
            "sensing_range": 3.0, "seed": 0}

# %% [markdown]
# ## the sliders
# Noise levels are standard deviations (rad for the heading and the bearing, m for the range); the landmark
# position and the sensing range are in m.

# %% tags=["nbval-ignore-output"]
sliders = {
    "heading_std": widgets.FloatSlider(value=DEFAULTS["heading_std"], min=0.0, max=0.2, step=0.005,
                                       description="heading std", readout_format=".3f"),
    "range_std": widgets.FloatSlider(value=DEFAULTS["range_std"], min=0.01, max=1.0, step=0.01, description="range std"),
    "bearing_std": widgets.FloatSlider(value=DEFAULTS["bearing_std"], min=0.005, max=0.5, step=0.005,
                                       description="bearing std", readout_format=".3f"),
    "landmark_x": widgets.FloatSlider(value=DEFAULTS["landmark_x"], min=0.0, max=20.0, step=0.5, description="landmark x"),
    "landmark_y": widgets.FloatSlider(value=DEFAULTS["landmark_y"], min=-5.0, max=5.0, step=0.25, description="landmark y"),
    "sensing_range": widgets.FloatSlider(value=DEFAULTS["sensing_range"], min=0.0, max=10.0, step=0.5,
                                         description="sensing range"),
    "seed": widgets.IntSlider(value=DEFAULTS["seed"], min=0, max=50, description="seed"),
}


def redraw(**values):
    display(explore_figure(**values))


display(widgets.VBox([widgets.HBox(list(sliders.values())[:4]), widgets.HBox(list(sliders.values())[4:]),
                      widgets.interactive_output(redraw, sliders)]))

# %% [markdown]
# ## the run at the default values
# The same function the sliders call, drawn once, so the notebook shows the run without a live kernel.

# %%
explore_figure(**DEFAULTS)

# %% [markdown]
# ## Exercises
# Use the sliders (or call `explore_figure(...)` and `straight_line_run(...)` in a cell: at the default values
# `explore_figure` draws `straight_line_run(0)` with the landmarks `[[landmark_x, landmark_y], [15, -2]]`).
# Answers are hidden under **Answer**: try first.
#
# **1.** Set the sensing range to 0. How large is the ellipse after 20 steps? Now raise the range in steps of
# 0.5 m until the robot sees the first landmark: at which range, and at which step does the ellipse first shrink?

# %%
run_blind = straight_line_run(0, sensing_range=0.0)
print(f"std x {np.sqrt(run_blind['Sigma'][-1][0, 0]):.3f} m, std y {np.sqrt(run_blind['Sigma'][-1][1, 1]):.3f} m after 20 steps")

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
def first_sighting(sensing_range):
    """The first step (from 1) with a reading of landmark 1, or None."""
    run = straight_line_run(0, sensing_range=sensing_range)
    return next((k + 1 for k, seen in enumerate(run["seen"]) if 0 in seen), None)


answer_09_1 = first_sighting(2.0)

# %%
print(check_answer("09.1", answer_09_1))

# %% [markdown]
# <details><summary>Answer</summary>
#
# Blind, the 95 % ellipse after 20 steps has standard deviations 0.22 m in $x$ and 2.14 m in $y$: about $\pm 5$ m
# sideways. The path passes 2 m from the first landmark (7, 2), so at 1.5 m the robot never sees it; at 2.0 m it
# sees it at step 7 only (the true path has drifted a little towards it), and the ellipse first shrinks there.
# </details>
#
# **2.** Move the first landmark onto the path (`landmark_y` = 0). Which direction of the ellipse shrinks less,
# and why?

# %%
on_path = straight_line_run(0, landmarks=np.array([[7.0, 0.0], LANDMARKS[1]]))
explore_figure(**{**DEFAULTS, "landmark_y": 0.0})

# %% [markdown]
# <details><summary>Answer</summary>
#
# The lateral one, $y$. After the last sighting of the first landmark, std y is 0.20 m with the landmark on the
# path against 0.12 m at (7, 2), while std x is smaller (0.06 m against 0.10 m). A landmark straight ahead is seen
# along the direction of travel: its range measures $x$, and only its bearing, weakened by the distance and tied
# up with the heading, says anything about $y$. A landmark to the side is measured across the path by its range
# when the robot passes it.
# </details>
#
# **3.** Raise the heading noise to 0.15. Where does the estimate leave the true path, and does the ellipse still
# cover the truth? (Compare the over-confidence of [notebook 07](07_consistency.ipynb).)

# %%
explore_figure(**{**DEFAULTS, "heading_std": 0.15})

# %% [markdown]
# <details><summary>Answer</summary>
#
# After the first landmark (seen at steps 5-9 with seed 0). Its heading errors bend the true path upwards
# (heading 1.27 rad at step 20), so the robot never comes within 3 m of the second landmark, while the
# estimate, which only knows the commands, goes on straight. From step 17 on the truth is outside the 95 %
# ellipse: its squared Mahalanobis distance in $(x, y)$ is 6.1, 9.0, 17 and 35 at steps 17-20, against the
# 95 % bound of 5.99 (chi-square, 2 dof), for a position error of 0.9 to 3.2 m. The ellipses are long but
# thin across the direction the truth curls into: a straight band where the possible poses lie on an arc.
# The linearisation fails over the long blind stretch and the filter becomes over-confident, as in
# [notebook 07](07_consistency.ipynb)'s exercise 1 (one run shows it; 400 runs measure it). To check: with
# `r = straight_line_run(0, control_cov=np.diag([0.0025, 0.15 ** 2]))` and `d = r["mu"][k, :2] - r["true"][k, :2]`,
# compute `d @ np.linalg.solve(r["Sigma"][k][:2, :2], d)` at step `k`.
# </details>
