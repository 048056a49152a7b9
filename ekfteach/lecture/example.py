"""The handout's worked example (section 2), computed: one prediction, four landmarks,
an incremental and a batch update.

Without a seed this is the project's reference case (docs/errata.md, "The corrected worked
example"): the handout's inputs with its two typos fixed, c = [0.017, -0.103] (M1) and
Q = diag(0.001, 0.001) (M5), and its noisy readings converted to the atan2 convention (M2).
With a seed, the control noise and the measurement noise are drawn afresh from R and Q:
a new exercise of the same shape.
"""
from decimal import Decimal

import numpy as np

from ekfteach.lecture import handout
from ekfteach.core.filter import LectureEKF
from ekfteach.core.models import measure, measurement_jacobian, motion, motion_jacobians, wrap_angle
from ekfteach.studies.simulation import gaussian_draws
from ekfteach.core.validation import as_array, as_covariance

#: M5: the measurement covariance the handout's numbers imply (variances); never printed there.
MEASUREMENT_COV = np.diag([0.001, 0.001])


def reference_control_noise():
    """M1: the control noise is u_actual - u1 as printed, [0.017, -0.103] (the printed c has a typo).

    Subtracted in decimal, so that c is the handout's 0.017, not the float difference
    0.016999999999999904 (which JSON output would otherwise carry).

    >>> reference_control_noise()
    array([ 0.017, -0.103])
    """
    printed = (Decimal(t) for t in handout.PRINTED_TEXT["u_actual"].split())
    return np.array([float(p - Decimal(repr(float(u)))) for p, u in zip(printed, handout.U1)])


def to_atan2_convention(z, landmarks, pose):
    """M2: turn readings whose bearing came from ``atan(dy/dx)`` into atan2 readings.

    atan loses pi whenever the landmark lies behind (``m_x - x < 0``); add it back and wrap.

    >>> to_atan2_convention([[7.91, -0.65]], [[-5, 5]], [1, 0, 0]).round(4)
    array([[7.91  , 2.4916]])
    """
    z = as_array(z, "z", (None, 2)).copy()
    landmarks = as_array(landmarks, "landmarks", (len(z), 2))
    behind = landmarks[:, 0] - as_array(pose, "pose", (3,))[0] < 0
    z[behind, 1] = wrap_angle(z[behind, 1] + np.pi)
    return z


def reference_readings():
    """The handout's printed noisy readings in the atan2 convention (the reference case's z)."""
    return to_atan2_convention(handout.PRINTED["z_noisy"], handout.LANDMARKS, handout.PRINTED["mu_pred"])


def worked_example(seed=None, *, landmarks=None, u=None, control_cov=None, measurement_cov=None):
    """Compute every quantity of the worked example.

    Parameters
    ----------
    seed : int or None
        None: the reference case. An int: control noise ``c ~ N(0, R)`` and reading noise
        ``~ N(0, Q)`` drawn from ``np.random.default_rng(seed)``, in that order.
    landmarks, u, control_cov, measurement_cov : array_like, optional
        Override the handout's landmarks (N, 2), control u1, R and Q. The reference case's
        readings belong to the handout's landmarks, so overriding landmarks, u or R needs a seed.

    Returns
    -------
    dict
        ``mu0, Sigma0, u, R, Q, landmarks, c, u_actual`` (inputs); ``mu_pred, F, G,
        Sigma_pred`` (steps 2-5); ``true_pose, z_true, z_noisy`` (the simulated world);
        ``z_hat`` (N, 2) and ``H`` (N, 2, 3) at the predicted pose (steps 8-11);
        ``incremental``: one dict per landmark with ``z_hat`` (2,), ``H`` (2, 3) at the estimate
        before that landmark (re-linearised), ``S`` (2, 2, step 12), ``K`` (3, 2), and ``mu``,
        ``Sigma`` after it; ``batch``: ``H`` (2N, 3), ``Q`` (2N, 2N, block-diagonal), ``S``
        (2N, 2N), ``K`` (3, 2N), ``mu``, ``Sigma``. Arrays are numpy arrays.

    Examples
    --------
    >>> ex = worked_example()
    >>> ex["mu_pred"]
    array([1., 0., 0.])
    >>> ex["batch"]["mu"].round(4)
    array([ 1.0166, -0.0844, -0.0844])
    """
    overridden = landmarks is not None or u is not None or control_cov is not None
    if seed is not None and (isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)) or seed < 0):
        raise ValueError(f"seed must be a whole number >= 0 or None, got {seed!r}")
    if seed is None and overridden:
        raise ValueError("seed is required when landmarks, u or control_cov change: the handout's readings fit only its own case")
    landmarks = handout.LANDMARKS if landmarks is None else as_array(landmarks, "landmarks", (None, 2))
    u = handout.U1 if u is None else as_array(u, "u", (2,))
    R = handout.R if control_cov is None else as_covariance(control_cov, "control_cov", 2)
    Q = MEASUREMENT_COV if measurement_cov is None else as_covariance(measurement_cov, "measurement_cov", 2)
    mu0, Sigma0 = handout.MU0, handout.SIGMA0

    if seed is None:
        c = reference_control_noise()
    else:
        rng = np.random.default_rng(seed)
        c = gaussian_draws(rng, np.zeros(2), R, 1)[0]
    u_actual = u + c
    true_pose = motion(mu0, u_actual)  # where the robot actually is
    z_true = np.array([measure(true_pose, m) for m in landmarks])
    if seed is None:
        z_noisy = reference_readings()
    else:
        z_noisy = z_true + gaussian_draws(rng, np.zeros(2), Q, len(landmarks))
        z_noisy[:, 0] = np.abs(z_noisy[:, 0])
        z_noisy[:, 1] = wrap_angle(z_noisy[:, 1])

    F, G = motion_jacobians(mu0, u)
    ekf = LectureEKF(mu0, Sigma0, R, Q)
    ekf.predict(u)
    mu_pred, Sigma_pred = ekf.mu, ekf.Sigma_hat
    z_hat = np.array([measure(mu_pred, m) for m in landmarks])
    H = np.array([measurement_jacobian(mu_pred, m) for m in landmarks])

    incremental = []
    for z_i, m in zip(z_noisy, landmarks):
        ekf.update_landmark(z_i, m)
        incremental.append({"z_hat": ekf.z_hat.copy(), "H": ekf.H.copy(), "S": ekf.S.copy(), "K": ekf.K.copy(),
                            "mu": ekf.mu, "Sigma": ekf.Sigma})

    batch_ekf = LectureEKF(mu0, Sigma0, R, Q)
    batch_ekf.predict(u)
    batch_ekf.update_batch(z_noisy, landmarks)
    # filterpy's update(R=...) does not store the stacked matrix; rebuild the one _update passed it
    Q_stacked = np.kron(np.eye(len(landmarks)), Q)
    batch = {"H": batch_ekf.H, "Q": Q_stacked, "S": batch_ekf.S.copy(), "K": batch_ekf.K.copy(), "mu": batch_ekf.mu,
             "Sigma": batch_ekf.Sigma}

    return {
        "seed": seed,
        "mu0": mu0, "Sigma0": Sigma0, "u": u, "R": R, "Q": Q, "landmarks": landmarks,
        "c": c, "u_actual": u_actual,
        "mu_pred": mu_pred, "F": F, "G": G, "Sigma_pred": Sigma_pred,
        "true_pose": true_pose, "z_true": z_true, "z_noisy": z_noisy,
        "z_hat": z_hat, "H": H,
        "incremental": incremental, "batch": batch,
    }


def to_jsonable(value):
    """Nested lists and floats for ``json.dumps`` (arrays become nested lists)."""
    if isinstance(value, dict):
        return {k: to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value
