"""The sampled posterior mean: the EKF matches it where the model is nearly linear."""
import numpy as np

from ekfteach import LectureEKF
from ekfteach.studies.linearisation import sampled_posterior_mean
from ekfteach.core.models import measure


def test_ekf_matches_sampled_posterior_when_nearly_linear():
    Sigma, Q, m = np.diag([0.01, 0.01, 0.001]), np.diag([0.01, 0.0025]), np.array([20.0, 0.0])
    z = measure(np.array([0.05, -0.05, 0.0]), m)
    ekf = LectureEKF(np.zeros(3), Sigma, np.eye(2), Q)
    ekf.update_landmark(z, m)
    np.testing.assert_allclose(sampled_posterior_mean(np.zeros(3), Sigma, z, m, Q, n=40000, seed=1), ekf.mu,
                               atol=0.01)


def test_sampled_posterior_without_information_is_the_prior():
    # a huge measurement noise makes every weight equal: the mean of the prior samples
    Sigma = np.diag([0.01, 0.01, 0.001])
    mean = sampled_posterior_mean([1, 2, 0.5], Sigma, [5, 0], [6, 2], np.eye(2) * 1e9, n=40000, seed=2)
    np.testing.assert_allclose(mean, [1, 2, 0.5], atol=0.005)
