"""The helpers notebooks 11 and 12 call: closed-form moments, importance sampling, counts, the study."""
import numpy as np
import pytest

from ekfteach.core.association import close_landmarks_study
from ekfteach.studies.comparison import (exact_prediction_moments, filter_factory, importance_posterior, one_step,
                                 sample_prediction, update_multiplications)


def test_exact_prediction_moments_match_a_large_sample():
    R = np.diag([0.02, 0.36])
    mean, C = exact_prediction_moments(1.5, R)
    x = sample_prediction(np.zeros(3), [1.5, 0.0], R, 400_000, seed=3)
    se = x.std(axis=0) / np.sqrt(len(x))
    assert np.all(np.abs(x.mean(axis=0) - mean) < 5 * se)
    # the sample covariance's own error: about sqrt(2 / n) of each variance; 1e-2 relative is 7 of them
    assert np.allclose(np.cov(x.T), C, rtol=1e-2, atol=1e-3)


def test_importance_posterior_with_a_flat_likelihood_is_the_sample_mean_and_its_standard_error():
    rng = np.random.default_rng(0)
    samples = rng.normal([1.0, 2.0, 0.1], [0.1, 0.2, 0.05], (5000, 3))
    post = importance_posterior(samples, [[10.0, 0.5]], [[8.0, 8.0]], 1e8 * np.eye(2))
    assert np.allclose(post["mu"], samples.mean(axis=0), atol=1e-6)
    assert np.allclose(post["se"], samples.std(axis=0) / np.sqrt(5000), rtol=1e-3)
    assert post["ess"] == pytest.approx(5000, rel=1e-6)


def test_importance_posterior_in_a_nearly_linear_case_matches_the_kalman_update():
    """Far landmark, tight prior: the reading is almost linear in the pose; tolerance 5 standard errors."""
    mu, Sigma, Q = np.zeros(3), np.diag([1e-4, 1e-4, 1e-6]), np.diag([1e-4, 1e-6])
    m = np.array([100.0, 0.0])
    z = np.array([[100.005, 0.0001]])
    samples = np.random.default_rng(1).multivariate_normal(mu, Sigma, 200_000, method="cholesky")
    post = importance_posterior(samples, z, m[None], Q)
    H = np.array([[-1.0, 0.0, 0.0], [0.0, -1.0 / 100.0, -1.0]])
    K = Sigma @ H.T @ np.linalg.inv(H @ Sigma @ H.T + Q)
    kalman = mu + K @ (z[0] - np.array([100.0, 0.0]))
    assert np.all(np.abs(post["mu"] - kalman) < 5 * post["se"] + 1e-7)


def test_importance_posterior_of_a_landmark_straight_behind_matches_the_kalman_update():
    """The same nearly linear case behind the robot: the sampled bearings straddle +-pi."""
    mu, Sigma, Q = np.zeros(3), np.diag([1e-4, 1e-4, 1e-2]), np.diag([1e-4, 1e-2])
    m = np.array([-100.0, 0.0])
    z = np.array([[100.005, -np.pi + 0.01]])
    samples = np.random.default_rng(2).multivariate_normal(mu, Sigma, 200_000, method="cholesky")
    post = importance_posterior(samples, z, m[None], Q)
    H = np.array([[1.0, 0.0, 0.0], [0.0, 1.0 / 100.0, -1.0]])  # dx = -100, dy = 0
    K = Sigma @ H.T @ np.linalg.inv(H @ Sigma @ H.T + Q)
    y = np.array([0.005, 0.01])  # z - z_hat(0) = [0.005, (-pi + 0.01) - (-pi)]
    kalman = mu + K @ y
    assert np.all(np.abs(post["mu"] - kalman) < 5 * post["se"] + 1e-7)
    # prior and likelihood equally wide in range and in bearing: about (sqrt(3) / 2)^2 = 0.75 of the
    # samples count; wrapping only every other sample's bearing would leave under 0.4
    assert post["ess"] > 0.6 * len(samples)


def test_multiplication_counts_by_hand():
    # one reading, n = 3: H Sigma 18, S 12, inverse 8, K 12, K y 6, Sigma update 18
    assert update_multiplications(1, True) == update_multiplications(1, False) == 74
    assert update_multiplications(2, False) == 2 * 74
    m = 8  # four readings in one batch
    assert update_multiplications(4, True) == m * 9 + m * m * 3 + m ** 3 + 3 * m * m + 3 * m + 9 * m
    with pytest.raises(ValueError, match="n_readings"):
        update_multiplications(0, True)


def test_one_step_of_each_filter_from_the_same_inputs_and_a_bad_kind():
    for kind in ("EKF", "UKF", "PF"):
        out = one_step(kind, np.zeros(3), np.zeros((3, 3)), [1.0, 0.0], np.diag([0.01, 0.0]), np.eye(2), n_particles=50)
        assert np.allclose(out["mu_hat"], [1.0, 0.0, 0.0], atol=0.05)
    with pytest.raises(ValueError, match="kind"):
        filter_factory("KF")


def test_far_apart_landmarks_are_never_confused_and_the_update_equals_the_labelled_one():
    lm = np.array([[5.0, 5.0], [-5.0, 5.0], [-5.0, -5.0], [5.0, -5.0]])
    r = close_landmarks_study(lm, np.diag([0.01, 0.01, 0.0025]), np.diag([0.01, 0.0025]), n_trials=30, seed=1,
                              gate=0.999999)
    assert not r["wrong"].any() and not r["refused"].any()
    assert np.allclose(r["nees"], r["nees_labelled"], rtol=1e-10)
