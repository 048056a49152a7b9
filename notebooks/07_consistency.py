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
# # 07 · Is the filter honest? NEES and NIS
#
# **What this teaches.** Beyond the handout: a filter reports a covariance, and we can test whether it is
# right. Over many simulated runs of the straight-line drive (notebook 05), the NEES
# $e^T\Sigma^{-1}e$ ($e$ = true pose - estimate, heading error wrapped) should average 3 and the NIS
# $y^TS^{-1}y$ of each reading 2. Averaged over $M$ runs, $M$ times the average is chi-square with $M$
# times the degrees of freedom, which gives 95 % bounds (Bar-Shalom). Then: what a filter that assumes too
# little noise (over-confident) or too much (under-confident) looks like.

# %%
# %matplotlib inline
import numpy as np

from ekfteach.consistency import CONTROL_COV, fractions, monte_carlo, scaled_studies, verdict
from ekfteach.formatting import show
from ekfteach.plotting import plot_consistency
from ekfteach.simulation import MEASUREMENT_COV

SEED, RUNS = 2026, 60
show("R (world and filter)", CONTROL_COV)
show("Q (world and filter)", MEASUREMENT_COV)
mc = monte_carlo(RUNS, seed=SEED)
f = fractions(mc["nees"], mc["nees_bounds"])
print(f"NEES bounds for {RUNS} runs: [{mc['nees_bounds'][0]:.3f}, {mc['nees_bounds'][1]:.3f}]")
print(f"steps with NEES inside: {100 * f['inside']:.0f} %; average NIS per reading {mc['nis_mean']:.2f} (2 expected)")
print("verdict:", verdict(mc))

# %% [markdown]
# ## Wrong noise settings
# The world keeps its noise; the filter assumes $R$ or $Q$ scaled by 0.1 (over-confident: it believes its
# motion or its sensor better than they are) or by 10 (under-confident).

# %%
studies = scaled_studies(RUNS, seed=SEED)  # the first is the study above, run again
for label, s in studies.items():
    fe, fn = fractions(s["nees"], s["nees_bounds"]), fractions(s["nis"], s["nis_bounds"])
    print(f"{label:13s} NEES steps below/inside/above {fe['below']:.2f}/{fe['inside']:.2f}/{fe['above']:.2f}   "
          f"NIS {fn['below']:.2f}/{fn['inside']:.2f}/{fn['above']:.2f}   -> {verdict(s)}")
plot_consistency(studies)

# %% [markdown]
# Over-confidence is the dangerous direction: the filter rejects the information it needs and its error
# leaves the ellipse it draws. Under-confidence wastes information but stays safe.

# %% [markdown]
# ## Exercises
# 1. Use the Figure 1 heading noise (`control_cov=np.diag([0.0025, 0.0016])` in `monte_carlo`). The
#    filter's settings are right, yet NEES creeps above the bound. Why? (Notebook 08.)
# 2. Halve `RUNS`. How do the bounds change, and why are fewer runs a weaker test?
# 3. Scale only the heading variance of $R$ by 0.1. Which of NEES and NIS notices first?
