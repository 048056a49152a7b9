"""NEES and NIS tell an honest filter from an over- or under-confident one (fixed seed)."""
import numpy as np
import pytest
from scipy.stats import chi2

from ekfteach.studies.consistency import CONTROL_COV, chi2_bounds, fractions, monte_carlo, nees, verdict
from ekfteach.studies.simulation import MEASUREMENT_COV

SEED, RUNS = 2026, 60


def test_nees_by_hand():
    Sigma = np.diag([0.04, 0.01, 0.0025])
    # e = [0.2, -0.1, 0.05] -> 1 + 1 + 1; the theta error of 2 pi - 0.05 wraps to -0.05
    assert nees([0.2, -0.1, 0.05], [0, 0, 0], Sigma) == pytest.approx(3.0)
    assert nees([0.2, -0.1, np.pi - 0.02], [0, 0, -np.pi + 0.03], Sigma) == pytest.approx(3.0)


def test_bounds_are_chi_square_quantiles():
    lo, hi = chi2_bounds(3 * 10, 10)
    # P(chi2_30 <= 10 * lo) = 0.025 by definition; check with the distribution's cdf
    assert chi2.cdf(10 * lo, 30) == pytest.approx(0.025) and chi2.cdf(10 * hi, 30) == pytest.approx(0.975)
    assert fractions([1, 2, 3, np.nan], [1.5, 2.5]) == {"below": 1 / 3, "inside": 1 / 3, "above": 1 / 3}


@pytest.mark.parametrize("scale_R, scale_Q, expected", [
    (1, 1, "consistent"),
    (0.1, 1, "over-confident"),
    (1, 0.1, "over-confident"),
    (10, 1, "under-confident"),
    (1, 10, "under-confident"),
])
def test_verdicts(scale_R, scale_Q, expected):
    mc = monte_carlo(RUNS, seed=SEED, filter_control_cov=scale_R * CONTROL_COV,
                     filter_measurement_cov=scale_Q * MEASUREMENT_COV)
    assert verdict(mc) == expected
    if expected == "consistent":
        assert fractions(mc["nees"], mc["nees_bounds"])["inside"] >= 0.8


def test_same_seed_same_study():
    a, b = monte_carlo(5, seed=3, n_steps=6), monte_carlo(5, seed=3, n_steps=6)
    np.testing.assert_array_equal(a["nees"], b["nees"])
    assert not np.array_equal(a["nees"], monte_carlo(5, seed=4, n_steps=6)["nees"])


# ---- bad input: ValueError naming the argument -------------------------------------------------------
@pytest.mark.parametrize("call, word", [
    (lambda: nees([0, 0, 0], [0, 0, 0], np.diag([1.0, 1.0, 0.0])), "singular"),
    (lambda: nees([0, 0, 0], [0, 0, 0], np.ones((3, 3))), "singular"),
    (lambda: nees([0, 0], [0, 0, 0], np.eye(3)), "true"),
    (lambda: nees([0, 0, 0], [0, 1j, 0], np.eye(3)), "mu"),
    (lambda: chi2_bounds(3, 10, level=2), "level"),
    (lambda: chi2_bounds(3, 10, level=None), "level"),
    (lambda: chi2_bounds(0, 10), "dof"),
    (lambda: chi2_bounds(3, np.nan), "n_runs"),
    (lambda: monte_carlo(None), "n_runs"),
    (lambda: monte_carlo(np.nan), "n_runs"),
    (lambda: monte_carlo(np.inf), "n_runs"),
    (lambda: monte_carlo(2.5), "n_runs"),
    (lambda: monte_carlo(10 ** 9), "n_runs"),
    (lambda: monte_carlo(2, skip=-1), "skip"),
    (lambda: monte_carlo(2, n_steps=None), "n_steps"),
    # the noise-free world drives onto a landmark at (1, 0): its bearing is undefined
    (lambda: monte_carlo(2, n_steps=2, control_cov=np.zeros((2, 2)), landmarks=[[1.0, 0.0]]), "at a landmark"),
    # noise-free, so the filter's prediction stays finite: the true pose itself leaves the float range
    (lambda: monte_carlo(2, n_steps=3, step_length=1e308, control_cov=np.zeros((2, 2))), "true pose leaves the floating-point range"),
])
def test_bad_input_is_refused_naming_the_argument(call, word):
    with pytest.raises(ValueError, match=word):
        call()


def test_chi2_bounds_level_is_the_coverage():
    lo, hi = chi2_bounds(20, 10, level=0.5)
    assert chi2.cdf(10 * hi, 20) - chi2.cdf(10 * lo, 20) == pytest.approx(0.5)


def test_nis_is_averaged_over_the_runs_that_had_a_reading():
    # recompute the runs of monte_carlo with a plain loop; a run without a reading has no NIS at that step
    from ekfteach.studies.simulation import straight_line_run
    mc = monte_carlo(8, seed=5, n_steps=12)
    runs = [straight_line_run(c, n_steps=12, control_cov=CONTROL_COV) for c in np.random.SeedSequence(5).spawn(8)]
    for k in range(12):
        had = [r["nis"][k] for r in runs if r["n_readings"][k] > 0]
        if had:
            assert mc["nis"][k] == pytest.approx(np.mean(had)) and mc["nis_runs"][k] == len(had)
            n_read = sum(r["n_readings"][k] for r in runs)
            np.testing.assert_allclose(mc["nis_bounds"][k], chi2.ppf([0.025, 0.975], 2 * n_read) / len(had))
        else:
            assert np.isnan(mc["nis"][k])
    assert mc["steps"][0] == 2  # NEES from step 2: step 1's covariance has rank 2
