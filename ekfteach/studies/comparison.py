"""EKF, UKF and particle filter on the lecture's robot: against the exact answer, and what each costs.

The exact answer of one step is available two ways: in closed form for the prediction from an
exact start (the predicted pose is ``[(T + c_T) cos c_phi, (T + c_T) sin c_phi, c_phi]``), and by
importance sampling for an update (exact samples of the prediction, weighted by the likelihood of
the reading), whose Monte Carlo standard error is returned with it.
"""
import time

import numpy as np

from ekfteach.studies.consistency import monte_carlo
from ekfteach.core.filter import LectureEKF, bearing_residual
from ekfteach.core.particle import LecturePF, effective_sample_size
from ekfteach.studies.simulation import gaussian_draws
from ekfteach.core.ukf import LectureUKF
from ekfteach.core.validation import as_array, as_covariance
from ekfteach.core.vectorised import measure_poses, motion_poses, pose_mean, pose_residual, weighted_covariance

FILTERS = ("EKF", "UKF", "PF")


def filter_factory(kind, n_particles=2000, seed=0):
    """``make_filter(mu0, Sigma0, R, Q)`` for ``kind`` in "EKF", "UKF", "PF".

    For the PF, the k-th filter made gets the k-th child of ``np.random.SeedSequence(seed)``, so a
    Monte Carlo study gives each run its own particle noise, the same on every call of the study.
    """
    if kind == "EKF":
        return LectureEKF
    if kind == "UKF":
        return LectureUKF
    if kind == "PF":
        parent = np.random.SeedSequence(seed)  # each spawn(1) hands out the next child
        return lambda mu0, Sigma0, R, Q: LecturePF(mu0, Sigma0, R, Q, n_particles=n_particles, seed=parent.spawn(1)[0])
    raise ValueError(f"kind must be one of {', '.join(FILTERS)}; got {kind!r}")


def exact_prediction_moments(step_length, control_cov):
    """Closed-form mean (3,) and covariance (3, 3) of one step ``u = [T, 0]`` from the exact pose 0.

    With ``c_T ~ N(0, s_T^2)`` and ``c_phi ~ N(0, s^2)`` independent (diagonal ``control_cov``):
    ``E x = T e^{-s^2/2}``, ``E x^2 = (T^2 + s_T^2)(1 + e^{-2 s^2}) / 2``, ``E y^2 = (T^2 + s_T^2)(1 - e^{-2 s^2}) / 2``,
    ``E y theta = T s^2 e^{-s^2/2}`` (heading not wrapped: fine while ``s`` is well below pi).

    >>> m, C = exact_prediction_moments(1.0, np.diag([0.0, 0.0]))
    >>> m
    array([1., 0., 0.])
    """
    R = as_covariance(control_cov, "control_cov", 2)
    if R[0, 1] != 0:
        raise ValueError("control_cov must be diagonal for the closed form")
    T, vT, s2 = float(step_length), R[0, 0], R[1, 1]
    e1, e2 = np.exp(-s2 / 2), np.exp(-2 * s2)
    m2 = T * T + vT
    mean = np.array([T * e1, 0.0, 0.0])
    C = np.array([[m2 * (1 + e2) / 2 - (T * e1) ** 2, 0.0, 0.0],
                  [0.0, m2 * (1 - e2) / 2, T * s2 * e1],
                  [0.0, T * s2 * e1, s2]])
    return mean, C


def sample_prediction(mu, u, control_cov, n, seed):
    """``n`` exact samples of the next pose from the exact pose ``mu`` (vectorised ``sample_motion``)."""
    mu = as_array(mu, "mu", (3,))
    u = as_array(u, "u", (2,))
    R = as_covariance(control_cov, "control_cov", 2)
    c = gaussian_draws(np.random.default_rng(seed), np.zeros(2), R, int(n))
    return motion_poses(np.tile(mu, (int(n), 1)), u + c)


def importance_posterior(samples, z, landmarks, measurement_cov):
    """The exact posterior of readings ``z`` (N, 2) given prior ``samples`` (K, 3), by importance weights.

    Returns
    -------
    dict
        ``mu`` (3,) (heading on the circle), ``Sigma`` (3, 3), ``se`` (3,): the Monte Carlo standard
        error of ``mu`` (delta method, ``sqrt(sum w^2 (x - mu)^2)``), ``ess``: effective sample size.
    """
    samples = as_array(samples, "samples", (None, 3))
    z = as_array(z, "z", (None, 2))
    landmarks = as_array(landmarks, "landmarks", (len(z), 2))
    w = _importance_weights(samples, z, landmarks, as_covariance(measurement_cov, "measurement_cov", 2))
    mu = pose_mean(samples, w)
    d = pose_residual(samples, mu)
    return {"mu": mu, "Sigma": weighted_covariance(samples, w, mu), "se": np.sqrt((w[:, None] ** 2 * d ** 2).sum(axis=0)),
            "ess": effective_sample_size(w)}


def one_step(kind, mu0, Sigma0, u, R, Q, z=None, landmarks=None, n_particles=20000, seed=0):
    """One predict (and, with readings, one batch update) of filter ``kind``: ``{"mu_hat", "Sigma_hat", "mu", "Sigma"}``."""
    f = filter_factory(kind, n_particles, seed)(mu0, Sigma0, R, Q)
    f.predict(u)
    out = {"mu_hat": f.mu, "Sigma_hat": f.Sigma}
    if z is not None:
        f.update_batch(z, landmarks)
    out.update(mu=f.mu, Sigma=f.Sigma)
    return out


def nees_study(kind, n_runs=50, seed=0, n_particles=1000, **run_options):
    """:func:`ekfteach.studies.consistency.monte_carlo` of the straight-line drive with filter ``kind``."""
    return monte_carlo(n_runs, seed=seed, make_filter=filter_factory(kind, n_particles, seed), **run_options)


def model_evaluations(kind, n_readings, n_particles=1000):
    """How often each filter evaluates the lecture's models in one step with ``n_readings`` readings.

    EKF: one motion model and its two Jacobians, one reading model and its Jacobian per reading.
    UKF: 2 * 5 + 1 augmented sigma points through the motion model, 2 * 3 + 1 through the reading
    model per update (incremental: per reading). PF: every particle, every time.

    >>> model_evaluations("UKF", 2)
    {'motion': 11, 'reading': 14, 'jacobians': 0}
    """
    if kind == "EKF":
        return {"motion": 1, "reading": n_readings, "jacobians": 2 + n_readings}
    if kind == "UKF":
        return {"motion": 11, "reading": 7 * n_readings, "jacobians": 0}
    if kind == "PF":
        return {"motion": n_particles, "reading": n_particles * n_readings, "jacobians": 0}
    raise ValueError(f"kind must be one of {', '.join(FILTERS)}; got {kind!r}")


def update_multiplications(n_readings, batch, n=3):
    """Multiplications of steps 12-15 (textbook matrix products, Gauss-Jordan inverse) for ``n_readings``.

    One update with ``m`` stacked reading rows: ``H Sigma`` (m n^2), ``S = (H Sigma) H^T`` (m^2 n),
    ``S^-1`` (m^3), ``K = (H Sigma)^T S^-1`` (n m^2), ``K y`` (n m), ``Sigma - K (H Sigma)`` (n^2 m).
    Batch: once with ``m = 2N``; incremental: N times with ``m = 2``. The inverse makes batch cubic
    in N, incremental linear.

    >>> update_multiplications(1, batch=True) == update_multiplications(1, batch=False)
    True
    >>> update_multiplications(64, batch=True) // update_multiplications(64, batch=False)
    464
    """
    if int(n_readings) != n_readings or n_readings < 1:
        raise ValueError(f"n_readings must be a whole number >= 1, got {n_readings}")

    def one(m):
        return m * n * n + m * m * n + m ** 3 + n * m * m + n * m + n * n * m

    return one(2 * int(n_readings)) if batch else int(n_readings) * one(2)


def seconds_per_step(kind, n_steps=200, n_particles=1000, seed=0, repeats=3):
    """Measured wall time of one predict + one reading, best of ``repeats`` (varies per machine and run)."""
    z, m = np.array([5.0, 0.9]), np.array([3.0, 4.0])
    best = np.inf
    for _ in range(repeats):
        f = filter_factory(kind, n_particles, seed)(np.zeros(3), np.diag([0.01, 0.01, 0.001]), np.diag([0.01, 0.001]),
                                                     np.diag([0.01, 0.0025]))
        t0 = time.perf_counter()
        for _ in range(n_steps):
            f.predict([0.0, 0.0])
            f.update_landmark(z, m)
        best = min(best, (time.perf_counter() - t0) / n_steps)
    return best


#: The one-step banana of notebook 08: from the exact pose 0, drive T = 1 with heading std 0.8 rad;
#: the true robot turned by 0.6 rad and reads a landmark 3 m ahead (noise-free reading).
BANANA = {"u": np.array([1.0, 0.0]), "turn": 0.6, "landmark": np.array([3.0, 0.0]),
          "measurement_cov": np.diag([0.01, 0.0025])}


def banana_comparison(heading_std=0.8, n_samples=400_000, n_particles=20000, seed=0):
    """The banana step (:data:`BANANA`) by every filter and exactly.

    Returns
    -------
    dict
        ``exact``: ``prediction`` (closed form ``mu``, ``Sigma``) and ``posterior``
        (:func:`importance_posterior` of ``n_samples`` exact samples); ``results``: filter name ->
        :func:`one_step` output; ``samples`` and ``weights`` (for plotting); ``truth``, ``z``.
    """
    u, m, Q = BANANA["u"], BANANA["landmark"], BANANA["measurement_cov"]
    R = np.diag([0.01, heading_std ** 2])
    truth = motion_poses(np.zeros((1, 3)), [u[0], BANANA["turn"]])[0]
    z = measure_poses(truth[None], m[None]).reshape(1, 2)
    mean, C = exact_prediction_moments(u[0], R)
    samples = sample_prediction(np.zeros(3), u, R, n_samples, seed)
    post = importance_posterior(samples, z, m[None], Q)
    w = _importance_weights(samples, z, m[None], Q)
    results = {k: one_step(k, np.zeros(3), np.zeros((3, 3)), u, R, Q, z, m[None], n_particles, seed) for k in FILTERS}
    return {"exact": {"prediction": {"mu": mean, "Sigma": C}, "posterior": post}, "results": results,
            "samples": samples, "weights": w, "truth": truth, "z": z}


def _importance_weights(samples, z, landmarks, Q):
    h = measure_poses(samples, landmarks)
    y = bearing_residual(np.broadcast_to(z.ravel(), h.shape).copy(), h).reshape(len(h), -1, 2)
    logw = -0.5 * np.einsum("kni,ij,knj->k", y, np.linalg.inv(Q), y)
    w = np.exp(logw - logw.max())
    return w / w.sum()


def seconds_per_update(n_landmarks, batch, repeats=20):
    """Measured wall time of one batch update, or of ``n_landmarks`` incremental ones, on a ring of landmarks.

    Best of ``repeats``; varies per machine and run (a benchmark, not a test).
    """
    angles = 2 * np.pi * np.arange(n_landmarks) / n_landmarks
    landmarks = np.column_stack([10 * np.cos(angles), 10 * np.sin(angles)])
    z = measure_poses(np.zeros((1, 3)), landmarks).reshape(-1, 2)
    best = np.inf
    for _ in range(repeats):
        f = LectureEKF(np.zeros(3), np.diag([0.01, 0.01, 0.001]), np.diag([0.01, 0.001]), np.diag([0.01, 0.0025]))
        t0 = time.perf_counter()
        if batch:
            f.update_batch(z, landmarks)
        else:
            for z_i, m in zip(z, landmarks):
                f.update_landmark(z_i, m)
        best = min(best, time.perf_counter() - t0)
    return best
