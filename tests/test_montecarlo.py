"""Monte Carlo estimates and their standard errors, against plain-numpy formulas and the spread over seeds."""
import numpy as np
import pytest

from ekfteach.studies.linearisation import posterior_check, sampled_posterior
from ekfteach.studies.montecarlo import binomial_se, differs, fraction_and_se, mean_and_se, weighted_mean_and_se


def test_mean_and_fraction_by_hand():
    assert mean_and_se([1.0, 3.0]) == pytest.approx((2.0, np.sqrt(2.0) / np.sqrt(2)))
    assert fraction_and_se([True, True, False, False]) == pytest.approx((0.5, 0.25))
    assert binomial_se(0.0, 10) == 0.0
    with pytest.raises(ValueError):
        binomial_se(1.5, 10)


def test_equal_weights_give_the_plain_mean_and_its_standard_error():
    x = np.random.default_rng(3).normal(size=(500, 2))
    mean, se = weighted_mean_and_se(x, np.ones(500))
    np.testing.assert_allclose(mean, x.mean(axis=0))
    np.testing.assert_allclose(se, x.std(axis=0) / np.sqrt(500))  # ddof 0: the delta method's own form


def test_angles_are_averaged_as_angles():
    x = np.array([[0.0, np.pi - 0.1], [0.0, -np.pi + 0.1]])
    mean, se = weighted_mean_and_se(x, np.ones(2), angle_cols=(1,))
    assert abs(abs(mean[1]) - np.pi) < 1e-12 and se[1] == pytest.approx(0.1 / np.sqrt(2))


def test_standard_error_matches_the_spread_over_seeds():
    # the sampled posterior mean of a curved update, 30 seeds: its standard deviation over seeds is what se estimates
    Sigma, Q, m = np.diag([0.25, 0.25, 0.01]), np.diag([0.01, 0.0025]), np.array([3.0, 0.0])
    z = np.array([2.7166, 0.1])
    posts = [sampled_posterior(np.zeros(3), Sigma, z, m, Q, n=2000, seed=s) for s in range(30)]
    spread = np.std([p["mean"] for p in posts], axis=0, ddof=1)
    se = np.mean([p["se"] for p in posts], axis=0)
    assert np.all(se / spread > 0.6) and np.all(se / spread < 1.6), (se, spread)


def test_posterior_check_ekf_is_one_plain_update():
    c = posterior_check(3.0, 0.5, n=500, seed=1)
    Sigma, Q, m = np.diag([0.25, 0.25, 0.01]), np.diag([0.01, 0.0025]), np.array([3.0, 0.0])
    dx, dy = m - np.array([0.3, -0.3])
    z = np.array([np.hypot(dx, dy), np.arctan2(dy, dx) - 0.05])
    H = np.array([[-1.0, 0.0, 0.0], [0.0, -1 / 3, -1.0]])  # textbook H at the origin, landmark (3, 0)
    K = Sigma @ H.T @ np.linalg.inv(H @ Sigma @ H.T + Q)
    np.testing.assert_allclose(c["ekf"], K @ (z - np.array([3.0, 0.0])), atol=1e-12)
    np.testing.assert_allclose(c["gap"], np.abs(c["ekf"] - c["sampled"]))
    assert list(differs([0.0, 1.0], [0.0, 0.0], [0.1, 0.1])) == [False, True]
