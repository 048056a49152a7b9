"""Data association: which landmark did a reading come from? (unknown correspondences)

Probabilistic Robotics' EKF localization with unknown correspondences (Thrun, Burgard and Fox,
Table 7.3): for each reading ``z_i`` and each candidate landmark ``k``, predict the reading
``z_hat_k`` and its covariance ``S_k = H_k Sigma H_k^T + Q`` (steps 8-13 with landmark k), and pick
the most likely candidate, ``argmax_k N(z_i; z_hat_k, S_k)``, i.e. the smallest
``d_k^2 + ln det(2 pi S_k)`` with the Mahalanobis distance ``d_k^2 = y^T S_k^-1 y``.

Gating: if the pose is right, ``d^2`` of the true landmark is chi-square with 2 degrees of freedom.
A reading whose ``d^2`` exceeds the ``gate`` quantile for every landmark is refused (clutter, an
unmapped landmark); the most likely candidate is chosen among those inside the gate.

All readings are associated against the same estimate (the prediction); readings may share a
landmark, as in Table 7.3.
"""
import numpy as np
from scipy.stats import chi2

from ekfteach.core.models import measure, measurement_jacobian
from ekfteach.core.vectorised import reading_residual
from ekfteach.core.validation import as_array, as_covariance, as_landmark, as_reading


def gate_threshold(gate, dof=2):
    """The chi-square quantile a Mahalanobis distance squared must not exceed.

    >>> round(float(gate_threshold(0.99)), 3)
    9.21
    """
    if isinstance(gate, (bool, np.bool_)) or not isinstance(gate, (int, float, np.integer, np.floating)) or not 0 < gate < 1:
        raise ValueError(f"gate must be a probability strictly between 0 and 1, got {gate!r}")
    return float(chi2.ppf(gate, dof))


def predicted_reading(mu, Sigma, landmark, Q):
    """Steps 8-13 with ``landmark``: the predicted reading ``z_hat`` (2,) and ``S = H Sigma H^T + Q`` (2, 2)."""
    H = measurement_jacobian(mu, landmark)
    return measure(mu, landmark), H @ Sigma @ H.T + Q


def innovation_stats(z_i, mu, Sigma, landmark, Q):
    """Wrapped innovation ``y`` (2,) and ``S = H Sigma H^T + Q`` (2, 2) of reading ``z_i`` against ``landmark``."""
    z_hat, S = predicted_reading(mu, Sigma, landmark, Q)
    return reading_residual(z_i, z_hat), S


def association_scores(z, mu, Sigma, landmarks, Q):
    """Mahalanobis distances squared and negative log-likelihoods, readings x landmarks.

    Returns
    -------
    d2 : ndarray, shape (N, M)
        ``y^T S^-1 y`` of reading i against landmark k.
    nll : ndarray, shape (N, M)
        ``(d2 + ln det(2 pi S)) / 2``, the negative log of ``N(z_i; z_hat_k, S_k)``.
    """
    d2 = np.empty((len(z), len(landmarks)))
    logdet = np.empty(len(landmarks))
    for k, m in enumerate(landmarks):
        z_hat, S = predicted_reading(mu, Sigma, m, Q)  # the landmark's alone: once, for every reading
        sign, logdet[k] = np.linalg.slogdet(2 * np.pi * S)
        if sign <= 0:
            raise ValueError(f"S for landmarks[{k}] is singular: Sigma and Q are both degenerate")
        for i, z_i in enumerate(z):
            y = reading_residual(z_i, z_hat)
            d2[i, k] = y @ np.linalg.solve(S, y)
    return d2, (d2 + logdet) / 2


def associate(z, mu, Sigma, landmarks, Q, gate=0.99):
    """Maximum-likelihood association with a chi-square gate (Table 7.3).

    Parameters
    ----------
    z : array_like, shape (N, 2)
        Readings ``[r, psi]`` without landmark labels.
    mu, Sigma : array_like
        The pose estimate (3,) and its covariance (3, 3), usually the prediction.
    landmarks : array_like, shape (M, 2)
        The map.
    Q : array_like, shape (2, 2)
        The lecture's measurement covariance.
    gate : float
        Probability of the chi-square gate (2 dof): 0.99 keeps 99 % of correct readings.

    Returns
    -------
    index : ndarray of int, shape (N,)
        The chosen landmark per reading, -1 where no landmark is inside the gate.
    d2 : ndarray, shape (N, M)
        The Mahalanobis distances squared behind the choice.

    Examples
    --------
    >>> lm = np.array([[5.0, 0.0], [0.0, 5.0]])
    >>> z = np.array([measure([0, 0, 0], lm[1]), [2.0, 2.5]])
    >>> associate(z, np.zeros(3), 0.01 * np.eye(3), lm, np.diag([0.01, 0.001]))[0]
    array([ 1, -1])
    """
    threshold = gate_threshold(gate)
    z = as_array(z, "z", (None, 2))
    mu = as_array(mu, "mu", (3,))
    Sigma = as_covariance(Sigma, "Sigma", 3)
    landmarks = as_array(landmarks, "landmarks", (None, 2))
    Q = as_covariance(Q, "Q", 2)
    if len(landmarks) == 0:
        raise ValueError("landmarks must hold at least one landmark")
    for i, z_i in enumerate(z):
        as_reading(z_i, f"z[{i}]")
    for k, m in enumerate(landmarks):
        as_landmark(m, f"landmarks[{k}]", mu)
    if len(z) == 0:
        return np.zeros(0, dtype=int), np.zeros((0, len(landmarks)))
    d2, nll = association_scores(z, mu, Sigma, landmarks, Q)
    nll = np.where(d2 <= threshold, nll, np.inf)
    index = np.where(np.isfinite(nll).any(axis=1), np.argmin(nll, axis=1), -1)
    return index, d2


def close_landmarks_study(landmarks, prior_cov, measurement_cov, n_trials=200, seed=0, gate=0.99,
                          truth=(0.0, 0.0, 0.0), filter_prior_cov=None):
    """How often association goes wrong, and what it does: unlabelled against labelled updates.

    Each trial draws the filter's prior mean from ``N(truth, prior_cov)`` (so the prior is honest),
    reads every landmark from ``truth`` with noise ``N(0, measurement_cov)``, and updates one
    :class:`ekfteach.core.filter.LectureEKF` with :meth:`update_unassociated` and another with the true
    labels (``update_batch``). Draws from ``np.random.default_rng(seed)``. The filter may assume
    another prior covariance (``filter_prior_cov``) than the one its mean is drawn from.

    Returns
    -------
    dict of ndarray, one entry per trial
        ``wrong``: some accepted reading went to the wrong landmark; ``refused``: readings refused;
        ``nees`` / ``nees_labelled``: NEES of the truth after each update; ``nis`` /
        ``nis_labelled``: NIS of the update per accepted reading (NaN if all refused).
    """
    from ekfteach.studies.consistency import nees  # consistency imports the filter; import here to keep this module light
    from ekfteach.core.filter import LectureEKF
    from ekfteach.studies.simulation import _factored_draws, psd_cholesky

    landmarks = as_array(landmarks, "landmarks", (None, 2))
    P = as_covariance(prior_cov, "prior_cov", 3)
    Q = as_covariance(measurement_cov, "measurement_cov", 2)
    P_f = P if filter_prior_cov is None else as_covariance(filter_prior_cov, "filter_prior_cov", 3)
    truth = as_array(truth, "truth", (3,))
    rng = np.random.default_rng(seed)
    L_P, L_Q = psd_cholesky(P), psd_cholesky(Q)  # the draws of gaussian_draws, factored once
    out = {k: [] for k in ("wrong", "refused", "nees", "nees_labelled", "nis", "nis_labelled")}
    labels = np.arange(len(landmarks))
    for _ in range(int(n_trials)):
        mu0 = _factored_draws(rng, truth, L_P, 1)[0]
        z = np.array([measure(truth, m) for m in landmarks])
        z = z + _factored_draws(rng, np.zeros(2), L_Q, len(landmarks))
        z[:, 0] = np.abs(z[:, 0])
        ekf, ref = LectureEKF(mu0, P_f, np.zeros((2, 2)), Q), LectureEKF(mu0, P_f, np.zeros((2, 2)), Q)
        index = ekf.update_unassociated(z, landmarks, gate)
        ref.update_batch(z, landmarks)
        accepted = index >= 0
        out["wrong"].append(bool(np.any(index[accepted] != labels[accepted])))
        out["refused"].append(int((~accepted).sum()))
        out["nees"].append(nees(truth, ekf.mu, ekf.Sigma))
        out["nees_labelled"].append(nees(truth, ref.mu, ref.Sigma))
        nis = ekf.innovation @ np.linalg.solve(ekf.S, ekf.innovation) / accepted.sum() if accepted.any() else np.nan
        out["nis"].append(float(nis))
        out["nis_labelled"].append(float(ref.innovation @ np.linalg.solve(ref.S, ref.innovation) / len(landmarks)))
    return {k: np.array(v) for k, v in out.items()}


#: Notebook 12's wrong association: landmarks 0 and 1 are 1 m apart, 5 m ahead; the robot is at the
#: origin facing +x, its prior believes a heading of 0.2 rad (two prior standard deviations off).
CLOSE_PAIR = {"landmarks": np.array([[5.0, 1.0], [5.0, 2.0], [0.0, -5.0], [-4.0, 2.0]]),
              "prior_cov": np.diag([0.04, 0.04, 0.01]), "measurement_cov": np.diag([0.01, 0.0025]),
              "truth": np.zeros(3), "mu0": np.array([0.0, 0.0, 0.2])}
