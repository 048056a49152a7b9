"""Incremental updates that keep one linearisation point: when incremental equals batch.

The usual incremental EKF (``LectureEKF.update_landmark``) re-linearises at the current
estimate after each landmark, and ends slightly away from the batch update. Keeping every
landmark's H at the predicted pose ``mu_hat`` and predicting later readings to first order,
``z_hat(mu_hat) + H (mu - mu_hat)``, makes the sequence of updates the batch update exactly
(independent noise across landmarks). Dropping that first-order term gives the batch Sigma
but a wrong mu: earlier corrections are counted again (docs/errata.md, last section).
"""
import numpy as np

from ekfteach.core.filter import LectureEKF, bearing_residual
from ekfteach.core.models import measure, measurement_jacobian
from ekfteach.core.vectorised import measure_poses
from ekfteach.studies.montecarlo import weighted_mean_and_se
from ekfteach.studies.simulation import gaussian_draws
from ekfteach.core.validation import as_array, as_covariance, as_landmark, as_reading


def incremental_at_fixed_point(mu_hat, Sigma_hat, z, landmarks, Q, first_order=True):
    """Steps 12-15 landmark by landmark, all linearised at ``mu_hat``.

    Parameters
    ----------
    mu_hat, Sigma_hat : array_like
        The predicted pose (3,) and covariance (3, 3) (step 2 and step 5).
    z, landmarks : array_like, shape (N, 2)
        Readings and landmarks, row by row.
    Q : array_like, shape (2, 2)
        The lecture's measurement covariance.
    first_order : bool
        True: predict reading i as ``z_hat_i(mu_hat) + H_i (mu - mu_hat)`` (equals batch).
        False: use ``z_hat_i(mu_hat)`` unchanged (batch Sigma, wrong mu).

    Returns
    -------
    list of dict
        ``K, mu, Sigma`` after each landmark.
    """
    mu_hat = as_array(mu_hat, "mu_hat", (3,))
    Sigma = as_covariance(Sigma_hat, "Sigma_hat", 3)
    z = as_array(z, "z", (None, 2))
    landmarks = as_array(landmarks, "landmarks", (None, 2))
    if len(z) != len(landmarks):
        raise ValueError(f"z has {len(z)} readings but landmarks has {len(landmarks)} landmarks")
    Q = as_covariance(Q, "Q", 2)
    mu = mu_hat.copy()
    steps = []
    for i, (z_i, m) in enumerate(zip(z, landmarks)):
        as_reading(z_i, f"z[{i}]")
        as_landmark(m, f"landmarks[{i}]", mu_hat)
        H = measurement_jacobian(mu_hat, m)
        z_hat = measure(mu_hat, m) + (H @ (mu - mu_hat) if first_order else 0.0)
        K = Sigma @ H.T @ np.linalg.inv(H @ Sigma @ H.T + Q)
        mu = mu + K @ bearing_residual(z_i, z_hat)
        Sigma = (np.eye(3) - K @ H) @ Sigma
        steps.append({"K": K, "mu": mu.copy(), "Sigma": Sigma.copy()})
    return steps


def sampled_posterior(mu, Sigma, z_i, landmark, Q, n=20000, seed=0):
    """The exact posterior mean of one reading, numerically, with its Monte Carlo standard error.

    Draws ``n`` poses from N(mu, Sigma) with ``np.random.default_rng(seed)`` (Cholesky factor,
    :func:`ekfteach.studies.simulation.gaussian_draws`),
    weights each by ``exp(-y^T Q^-1 y / 2)`` with the wrapped innovation ``y = z_i - measure(pose)``,
    and returns ``{"mean", "se"}``: the weighted mean (headings averaged as angles) and its standard
    error (:func:`ekfteach.studies.montecarlo.weighted_mean_and_se`). The EKF's update approximates the
    mean; the gap is the cost of linearising step 11, and it is real only where it is several
    standard errors large.
    """
    mu = as_array(mu, "mu", (3,))
    Sigma = as_covariance(Sigma, "Sigma", 3)
    z = as_reading(z_i, "z_i")
    m = as_array(landmark, "landmark", (2,))
    Q = as_covariance(Q, "Q", 2)
    poses = gaussian_draws(np.random.default_rng(seed), mu, Sigma, int(n))
    poses = poses[np.hypot(m[0] - poses[:, 0], m[1] - poses[:, 1]) > 1e-9]
    y = bearing_residual(z, measure_poses(poses, m[None]))
    logw = -0.5 * np.einsum("ij,jk,ik->i", y, np.linalg.inv(Q), y)
    mean, se = weighted_mean_and_se(poses, np.exp(logw - logw.max()), angle_cols=(2,))
    return {"mean": mean, "se": se}


def sampled_posterior_mean(mu, Sigma, z_i, landmark, Q, n=20000, seed=0):
    """The mean of :func:`sampled_posterior` alone."""
    return sampled_posterior(mu, Sigma, z_i, landmark, Q, n, seed)["mean"]


#: notebook 08's update check: the truth the reading comes from, and the sensor.
POSTERIOR_TRUTH = np.array([0.3, -0.3, 0.05])
POSTERIOR_Q = np.diag([0.01, 0.0025])


def posterior_check(distance, prior_std, n=20000, seed=0):
    """EKF posterior mean against the sampled exact one, for a landmark ``distance`` m ahead.

    Prior N(0, diag(prior_std^2, prior_std^2, 0.01)) at the origin, one noise-free reading of the
    landmark at ``(distance, 0)`` from :data:`POSTERIOR_TRUTH`, sensor :data:`POSTERIOR_Q`.

    Returns
    -------
    dict
        ``ekf`` (3,), ``sampled`` (3,) and its ``se`` (3,), and ``gap`` = ``|ekf - sampled|`` (3,).
    """
    Sigma = np.diag([prior_std ** 2, prior_std ** 2, 0.01])
    m = np.array([float(distance), 0.0])
    z = measure(POSTERIOR_TRUTH, m)
    ekf = LectureEKF(np.zeros(3), Sigma, np.eye(2), POSTERIOR_Q)
    ekf.update_landmark(z, m)
    post = sampled_posterior(np.zeros(3), Sigma, z, m, POSTERIOR_Q, n=n, seed=seed)
    return {"ekf": ekf.mu, "sampled": post["mean"], "se": post["se"], "gap": np.abs(ekf.mu - post["mean"])}


def single_landmark_posterior(Sigma0=np.diag([0.25, 0.25, 0.1]), landmark=(5.0, 0.0), Q=np.diag([0.001, 0.001])):
    """One exact reading of one landmark from the origin (facing +x): ``{"mu", "Sigma"}`` after the update.

    One range-bearing reading fixes two of the three pose coordinates: the largest eigenvector of
    the posterior Sigma is the direction (slide around the landmark while turning) it cannot see.
    """
    ekf = LectureEKF(np.zeros(3), Sigma0, np.eye(2), Q)
    ekf.update_landmark(measure(np.zeros(3), landmark), landmark)
    return {"mu": ekf.mu, "Sigma": ekf.Sigma}
