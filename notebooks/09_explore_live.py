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
# **What this teaches.** How the straight-line run (notebook 05, the handout's Figure 1) responds to its
# knobs: heading noise (the lecture's $R$), range and bearing noise (its $Q$), where the first landmark
# stands, and how far the sensor sees. Move a slider and the run is simulated and filtered again with
# the same seed, so only your change differs.
#
# Sliders need a live kernel (Jupyter Lab or Notebook). Run headless (under nbval, or in a viewer) the
# notebook shows the run at its default values below the sliders.

# %%
# %matplotlib inline
import ipywidgets as widgets
from IPython.display import display

from ekfteach.plotting import explore_figure

DEFAULTS = {"heading_std": 0.04, "range_std": 0.1, "bearing_std": 0.05, "landmark_x": 7.0, "landmark_y": 2.0,
            "sensing_range": 3.0, "seed": 0}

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
# ## The run at the default values
# The same function the sliders call, drawn once so the notebook reads the same without a live kernel.

# %%
explore_figure(**DEFAULTS)

# %% [markdown]
# ## Exercises
# 1. Set the sensing range to 0. How large is the ellipse after 20 steps? Now raise it until the robot sees
#    the first landmark: at which step does the ellipse first shrink?
# 2. Move the first landmark onto the path (`landmark_y` = 0). Which direction of the ellipse shrinks less?
# 3. Raise the heading noise to 0.15. Where does the estimate leave the true path, and does the ellipse still
#    cover the truth? (Compare notebook 07's over-confidence.)
