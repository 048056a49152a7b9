"""Simulated runs: the straight-line drive of the handout's Figure 1, and pose samples.

Every random draw comes from ``np.random.default_rng(seed)``; the same seed gives the same run.
"""
import numpy as np

from ekfteach.core.filter import LectureEKF
from ekfteach.core.models import _measure, _motion, motion
from ekfteach.core.validation import as_array, as_count, as_covariance, as_scalar

#: The Figure 1 scenario: drive straight along +x past two landmarks.
LANDMARKS = np.array([[7.0, 2.0], [15.0, -2.0]])
CONTROL_COV = np.diag([0.0025, 0.0016])  # lecture's R: std 0.05 on T, 0.04 rad on phi
MEASUREMENT_COV = np.diag([0.01, 0.0025])  # lecture's Q: std 0.1 on r, 0.05 rad on psi
#: Bounded work: at most this many samples or steps (a 10000-step run takes about a second).
MAX_SAMPLES = 1_000_000
MAX_STEPS = 100_000


def psd_cholesky(C):
    """A lower-triangular ``L`` with ``L L^T = C`` for a symmetric positive semi-definite ``C``.

    numpy's ``multivariate_normal`` factors the covariance by SVD by default, whose signs follow
    the LAPACK build, so the same seed gives other draws on another machine; its
    ``method="cholesky"`` refuses the singular covariances this course starts from (``Sigma_0 = 0``,
    the rank-2 ``G R G^T``). This is the plain Cholesky recurrence, with a zero pivot (below 1e-12
    of the largest diagonal entry) leaving its column zero: the same arithmetic everywhere.

    >>> psd_cholesky(np.array([[0.01, 0, 0], [0, 0.01, 0.01], [0, 0.01, 0.01]]))
    array([[0.1, 0. , 0. ],
           [0. , 0.1, 0. ],
           [0. , 0.1, 0. ]])
    """
    C = np.asarray(C, dtype=float)
    n = len(C)
    L = np.zeros((n, n))
    floor = 1e-12 * max(float(np.max(np.diag(C))), 0.0)
    for j in range(n):
        d = C[j, j] - sum(L[j, k] ** 2 for k in range(j))
        if d <= floor:
            continue  # a direction with no variance: its column stays zero
        L[j, j] = np.sqrt(d)
        for i in range(j + 1, n):
            L[i, j] = (C[i, j] - sum(L[i, k] * L[j, k] for k in range(j))) / L[j, j]
    return L


def gaussian_draws(rng, mean, cov, size):
    """``size`` draws (size, k) from N(mean, cov) through :func:`psd_cholesky`, portable across LAPACK builds.

    >>> gaussian_draws(np.random.default_rng(0), [1.0, 2.0], np.zeros((2, 2)), 2)
    array([[1., 2.],
           [1., 2.]])
    """
    return _factored_draws(rng, np.asarray(mean, dtype=float), psd_cholesky(cov), size)


def _factored_draws(rng, mean, L, size):
    """:func:`gaussian_draws` with the factor ``L`` computed once by the caller (a run draws every step)."""
    return mean + rng.standard_normal((int(size), len(mean))) @ L.T


def sample_motion(mu, u, control_cov, n, seed):
    """``n`` poses reached from ``mu`` under ``u + c``, ``c ~ N(0, R)``: where the robot may actually be.

    >>> sample_motion([0, 0, 0], [1, 0], np.zeros((2, 2)), 2, seed=0)
    array([[1., 0., 0.],
           [1., 0., 0.]])
    """
    mu = as_array(mu, "mu", (3,))
    u = as_array(u, "u", (2,))
    R = as_covariance(control_cov, "control_cov", 2)
    n = as_count(n, "n", 1, MAX_SAMPLES)
    c = gaussian_draws(np.random.default_rng(seed), np.zeros(2), R, n)
    return np.array([motion(mu, u + c_k) for c_k in c])


def straight_line_run(seed=0, *, n_steps=20, step_length=1.0, turn=0.0, landmarks=LANDMARKS,
                      control_cov=CONTROL_COV, measurement_cov=MEASUREMENT_COV, sensing_range=3.0,
                      filter_control_cov=None, filter_measurement_cov=None, mode="incremental",
                      make_filter=LectureEKF):
    """Drive ``n_steps`` controls ``u = [step_length, turn]`` from the origin, filtering as we go.

    Each step: the true pose moves under ``u + c`` with ``c ~ N(0, control_cov)``; every landmark
    within ``sensing_range`` of the true pose gives a reading with noise ``~ N(0, measurement_cov)``;
    the filter predicts with the commanded ``u`` (steps 2-5) and updates with those readings
    (``mode`` "incremental" or "batch"). The filter may assume other covariances
    (``filter_control_cov``, ``filter_measurement_cov``) than the world uses. ``make_filter(mu0,
    Sigma0, R, Q)`` builds the filter (LectureEKF; :func:`ekfteach.studies.comparison.filter_factory` gives
    the UKF and the particle filter).

    Returns
    -------
    dict
        ``true`` (n+1, 3), ``mu`` (n+1, 3), ``Sigma`` (n+1, 3, 3) after each step's update (row 0 is
        the start); ``mu_hat`` (n, 3), ``Sigma_hat`` (n, 3, 3) after each prediction; ``seen``: the
        landmark indices read at each step; ``nis`` (n,): sum over the step's updates of
        ``y^T S^-1 y`` and ``n_readings`` (n,); ``params``: the arguments.
    """
    R = as_covariance(control_cov, "control_cov", 2)
    Q = as_covariance(measurement_cov, "measurement_cov", 2)
    R_f = R if filter_control_cov is None else as_covariance(filter_control_cov, "filter_control_cov", 2)
    Q_f = Q if filter_measurement_cov is None else as_covariance(filter_measurement_cov, "filter_measurement_cov", 2)
    landmarks = as_array(landmarks, "landmarks", (None, 2))
    n_steps = as_count(n_steps, "n_steps", 1, MAX_STEPS)
    step_length, turn = as_scalar(step_length, "step_length"), as_scalar(turn, "turn")
    sensing_range = as_scalar(sensing_range, "sensing_range")
    if not sensing_range >= 0:
        raise ValueError(f"sensing_range must be >= 0, got {sensing_range}")
    if mode not in ("incremental", "batch"):
        raise ValueError(f"mode must be 'incremental' or 'batch', got {mode!r}")
    rng = np.random.default_rng(seed)
    L_R, L_Q, zero = psd_cholesky(R), psd_cholesky(Q), np.zeros(2)
    u = np.array([step_length, turn], dtype=float)
    truth = np.zeros(3)
    ekf = make_filter(np.zeros(3), np.zeros((3, 3)), R_f, Q_f)
    out = {"true": [truth], "mu": [ekf.mu], "Sigma": [ekf.Sigma], "mu_hat": [], "Sigma_hat": [], "seen": [],
           "nis": [], "n_readings": []}
    for _ in range(n_steps):
        # the world's own arithmetic: inputs checked above, so the unchecked models (steps 2, 8-10)
        truth = _motion(truth, u + _factored_draws(rng, zero, L_R, 1)[0])
        if not np.isfinite(truth).all():
            raise ValueError(f"the true pose leaves the floating-point range (step_length {step_length}, turn {turn})")
        ekf.predict(u)
        out["mu_hat"].append(ekf.mu)
        out["Sigma_hat"].append(ekf.Sigma)
        d = np.hypot(landmarks[:, 0] - truth[0], landmarks[:, 1] - truth[1])
        seen = np.flatnonzero(d <= sensing_range).tolist()
        if seen and d[seen].min() < 1e-9:
            raise ValueError(f"the true pose {truth[:2].tolist()} is at a landmark: range 0 has no bearing")
        z = np.array([_measure(truth, landmarks[i]) for i in seen]).reshape(-1, 2)
        z = z + _factored_draws(rng, zero, L_Q, len(seen))
        z[:, 0] = np.abs(z[:, 0])
        nis = 0.0
        if seen and mode == "batch":
            ekf.update_batch(z, landmarks[seen])
            nis = float(ekf.innovation @ np.linalg.solve(ekf.S, ekf.innovation))
        elif seen:
            for z_i, i in zip(z, seen):
                ekf.update_landmark(z_i, landmarks[i])
                nis += float(ekf.innovation @ np.linalg.solve(ekf.S, ekf.innovation))
        out["true"].append(truth)
        out["mu"].append(ekf.mu)
        out["Sigma"].append(ekf.Sigma)
        out["seen"].append(seen)
        out["nis"].append(nis)
        out["n_readings"].append(len(seen))
    run = {k: (v if k == "seen" else np.array(v)) for k, v in out.items()}
    run["params"] = {"seed": seed, "n_steps": n_steps, "step_length": step_length, "turn": turn,
                     "landmarks": landmarks, "control_cov": R, "measurement_cov": Q, "sensing_range": sensing_range,
                     "filter_control_cov": R_f, "filter_measurement_cov": Q_f, "mode": mode}
    return run
