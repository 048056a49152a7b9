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
# right. Over many simulated runs of the straight-line drive ([notebook 05](05_straight_line.ipynb)), the
# NEES $e^T\Sigma^{-1}e$ ($e$ = true pose - estimate, heading error wrapped) should average 3 and the NIS
# $y^TS^{-1}y$ of each reading (innovation $y$, its covariance $S$ from step 12) should average 2. Averaged
# over $M$ runs, $M$ times the average is chi-square with $M$ times the degrees of freedom, which gives 95 %
# bounds (Bar-Shalom). Then: what a filter that assumes too little noise (over-confident) or too much
# (under-confident) looks like.
#
# Needs from before: the straight-line run of [notebook 05](05_straight_line.ipynb) and $S$ from
# [notebook 03](03_incremental_update.ipynb).

# %%
# %matplotlib inline
# %config InlineBackend.figure_formats = ["png"]
import numpy as np

from ekfteach.studies.consistency import CONTROL_COV, chi2_bounds, fractions, monte_carlo, scaled_studies, verdict
from ekfteach.lecture.exercises import check_answer
from ekfteach.presentation.formatting import number, show
from ekfteach.presentation.plotting import plot_consistency
from ekfteach.studies.simulation import CONTROL_COV as FIGURE1_CONTROL_COV
from ekfteach.studies.simulation import MEASUREMENT_COV

SEED, RUNS = 2026, 60
show("R (world and filter)", CONTROL_COV, note="heading std 0.02 rad")
show("R of notebook 05    ", FIGURE1_CONTROL_COV, note="heading std 0.04 rad")
show("Q (world and filter)", MEASUREMENT_COV)

# %% [markdown]
# ## the same drive with a smaller heading noise
# The drive is notebook 05's, but with half its heading noise (standard deviation 0.02 rad per step, not
# 0.04). The reason: this notebook tests the *filter's bookkeeping* (does it report the covariance its errors
# have?), and with 0.04 rad the long stretch without a landmark (steps 10-12) bends the cloud of true poses
# enough that the linearised filter itself becomes over-confident there. 60 runs are too few to see that;
# exercise 1 shows it with 400.
#
# Run $r$ uses the $r$-th child of `np.random.SeedSequence(2026)`. **NEES starts at step 2:** the filter starts
# from an exact pose ($\Sigma_0 = 0$), so after step 1 its covariance is $GRG^T$, of rank 2 ($y$ and $\theta$ move
# together), and $e^T\Sigma^{-1}e$ is undefined. **NIS** exists only at steps where a landmark was in range; at
# each step it is averaged over the runs that had a reading there (how many varies: the true path decides
# when a landmark comes within 3 m), and the bounds use that number of runs.

# %%
mc = monte_carlo(RUNS, seed=SEED)
f = fractions(mc["nees"], mc["nees_bounds"])
print(f"NEES bounds for {RUNS} runs: [{mc['nees_bounds'][0]:.3f}, {mc['nees_bounds'][1]:.3f}]")
print(f"steps with NEES inside: {100 * f['inside']:.0f} %, below: {100 * f['below']:.0f} %, above: {100 * f['above']:.0f} %"
      f" (of {len(mc['nees'])} steps)")
print("runs with a reading, per step:", mc["nis_runs"].tolist())
print(f"average NIS per reading {mc['nis_mean']:.2f} (2 expected)")
print("verdict:", verdict(mc))

# %% [markdown]
# ## what a finite run implies
# A correct filter still has steps outside the bounds: each step's bound is a 95 % interval of a random
# average, so each step falls outside with probability 5 %. And neighbouring steps share the same 60 runs,
# so their averages are correlated: one unlucky set of runs pushes several neighbouring steps out together.
# Three steps of 19 below the lower bound (16 %) is therefore weak evidence. Other seeds of the same study:

# %%
for seed in (2026, 2027, 2028):
    fe = fractions(monte_carlo(RUNS, seed=seed)["nees"], mc["nees_bounds"])
    print(f"seed {seed}: NEES steps below / inside / above: {fe['below']:.2f} / {fe['inside']:.2f} / {fe['above']:.2f}")

# %% [markdown]
# Below the bound now and then, never above, and less often for other seeds: consistent with a
# correct filter. The verdict function (`ekfteach.studies.consistency.verdict`) calls a filter consistent when at least
# 80 % of the steps are inside for both NEES and NIS.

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
# Both over-confident filters report a covariance smaller than their errors (NEES above), but for different
# reasons. With $R \times 0.1$ the filter trusts its *prediction* too much: its gains are too small, so it
# under-weights the readings it needs, and its error leaves the ellipse it draws. With $Q \times 0.1$ it trusts
# its *sensor* too much: it over-weights each reading and chases the sensor noise; it takes the readings in,
# but believes them more than they deserve (its NIS is high at nearly every reading). Under-confidence ($\times 10$)
# reports a covariance larger than the error: it wastes information (a too-large $Q$ under-weights the
# readings), but its ellipse still covers the truth.
# Before the first reading (steps 2-4) a filter with a scaled $Q$ has nothing to weigh, so its NEES is the
# correct filter's: the three lines lie on top of each other there.

# %% [markdown]
# ## Exercises
# Each exercise has a cell to start from; numeric answers go into the `answer_...` name, checked below it.
# The answers are hidden under **Answer** and in collapsed solution cells: try first.
#
# **1.** Use notebook 05's heading noise in the world and the filter (`control_cov=FIGURE1_CONTROL_COV` in
# `monte_carlo`), first with 60 runs, then with 400 (about a second). What fraction of the steps has its NEES above the
# upper bound with 400 runs, and at which steps? Why does it take 400 runs to see it?

# %%
fig1_60 = monte_carlo(RUNS, seed=SEED, control_cov=FIGURE1_CONTROL_COV)
print("60 runs:", fractions(fig1_60["nees"], fig1_60["nees_bounds"]), verdict(fig1_60))

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
fig1_400 = monte_carlo(400, seed=SEED, control_cov=FIGURE1_CONTROL_COV)
answer_07_1 = fractions(fig1_400["nees"], fig1_400["nees_bounds"])["above"]

# %%
print(check_answer("07.1", answer_07_1))

# %% [markdown]
# <details><summary>Answer</summary>
#
# With 60 runs every step is inside: consistent. With 400 runs, 8 of 19 steps (42 %) are above, steps 13-20:
# after the stretch without a landmark, where heading errors of 0.04 rad per step have bent the cloud of true
# poses and the linearised covariance is too small. The effect is a NEES of about 3.5-5.4 instead of 3; the
# bounds shrink like $1/\sqrt M$, and only at $M = 400$ ([2.76, 3.24]) are they tight enough to exclude it.
# </details>
#
# **2.** Halve `RUNS` to 30. What are the NEES bounds now (`chi2_bounds(3 * M, M)`)? Why are fewer runs a weaker test?

# %%
M_half = RUNS // 2

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_07_2 = chi2_bounds(3 * M_half, M_half)

# %%
print(check_answer("07.2", answer_07_2))

# %% [markdown]
# <details><summary>Answer</summary>
#
# [2.19, 3.94] instead of [2.41, 3.65]. The average of fewer chi-square values scatters more (its standard
# deviation is $\sqrt{2 \cdot 3 / M}$), so a filter must be further off before its average leaves the bounds.
# </details>
#
# **3.** Scale only the heading variance of the filter's $R$ by 0.1
# (`filter_control_cov=np.diag([CONTROL_COV[0, 0], 0.1 * CONTROL_COV[1, 1]])`). Which of NEES and NIS notices
# clearly? Give the fraction of NIS steps above their bound.

# %%
heading_only = monte_carlo(RUNS, seed=SEED, filter_control_cov=np.diag([CONTROL_COV[0, 0], 0.1 * CONTROL_COV[1, 1]]))

# %% tags=["solution", "hide-input"] jupyter={"source_hidden": true}
answer_07_3 = fractions(heading_only["nis"], heading_only["nis_bounds"])["above"]

# %%
print("NEES:", fractions(heading_only["nees"], heading_only["nees_bounds"]), "| verdict:", verdict(heading_only))
print(check_answer("07.3", answer_07_3))

# %% [markdown]
# <details><summary>Answer</summary>
#
# NEES notices at every step (all 19 above: NEES 10-23); NIS has only about half its steps above (0.55). NEES
# compares with the truth, which a real robot does not have; NIS needs only the filter's own innovations, but
# it sees the heading error only through the readings, at the 11 steps that have one. In a real system NIS is
# the test you can run, and a weak one.
# </details>
