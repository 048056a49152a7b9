"""Exercises with feedback: a student's function against the reference, with where it goes wrong.

Each ``check_*`` takes the student's function, calls it at a fixed set of test cases and returns a
:class:`Check` whose message says what is right, or which row is wrong at which input. The
reference solutions are the package's own functions (:mod:`ekfteach.models`) and
:func:`reference_incremental_update`.
"""
from collections import namedtuple

import numpy as np

from .filter import bearing_residual
from .formatting import fmt, number
from .models import measure, measurement_jacobian, motion_jacobians, wrap_angle
from .validation import as_array, as_covariance, as_landmark, as_reading

Check = namedtuple("Check", "ok message")
Check.__str__ = lambda self: self.message

#: Test cases: a plain pose, a turn, headings near +-pi, and (last) a landmark straight behind the
#: robot, where reading and prediction fall on either side of +-pi.
POSES = np.array([[0.0, 0.0, 0.0], [1.0, -2.0, 0.7], [3.0, 1.0, np.pi - 0.05], [-2.0, 4.0, -np.pi + 0.1],
                  [0.0, 0.0, 0.0]])
CONTROLS = np.array([[1.0, 0.0], [0.5, 0.3], [2.0, -0.4], [1.5, 0.2], [1.0, 0.1]])
LANDMARKS = np.array([[5.0, 5.0], [-5.0, 5.0], [-4.0, 1.5], [5.0, 3.0], [-5.0, -0.02]])
#: The update check adds one case whose updated heading crosses +-pi and must be wrapped: the
#: prior heading is pi - 0.01 and the reading comes from a pose turned 0.06 further.
UPDATE_POSES = np.vstack([POSES, [[0.5, 0.5, np.pi - 0.01]]])
UPDATE_LANDMARKS = np.vstack([LANDMARKS, [[3.0, 4.0]]])
UPDATE_OFFSETS = np.array([[0.1, -0.05, 0.02]] * len(POSES) + [[0.02, -0.02, 0.06]])


def reference_incremental_update(mu, Sigma, z_i, landmark, Q):
    """Steps 8-15 for one reading: the reference solution of the incremental-update exercise.

    Returns ``(mu, Sigma)`` after the update, theta wrapped.
    """
    mu = as_array(mu, "mu", (3,))
    Sigma = as_covariance(Sigma, "Sigma", 3)
    z = as_reading(z_i, "z_i")
    m = as_landmark(landmark, "landmark", mu)
    Q = as_covariance(Q, "Q", 2)
    H = measurement_jacobian(mu, m)
    K = Sigma @ H.T @ np.linalg.inv(H @ Sigma @ H.T + Q)
    mu_new = mu + K @ bearing_residual(z, measure(mu, m))
    mu_new[2] = wrap_angle(mu_new[2])
    return mu_new, (np.eye(3) - K @ H) @ Sigma


def _call(student, args):
    try:
        got = student(*args)
    except NotImplementedError as exc:
        return None, f"not answered yet: your function raised NotImplementedError ({exc})"
    except Exception as exc:  # a student's bug is feedback, not a crash
        return None, f"your function raised {type(exc).__name__}: {exc}"
    if got is None:
        return None, "not answered yet: your function returned None"
    return got, None


def _pair(got, names):
    """``got`` split into two results, or the feedback that it is not a pair."""
    if isinstance(got, (str, bytes, dict)):
        return None, f"return {names} as a pair, got a {type(got).__name__}"
    try:
        first, second = got
        return (first, second), None
    except (TypeError, ValueError):
        return None, f"return {names} as a pair, got {type(got).__name__}"


def _numbers(got, name, where):
    """``got`` as a real float array, or the feedback that it is not one."""
    if isinstance(got, (str, bytes, dict, bool)) or got is None:
        return None, f"{name} should be an array of numbers, got a {type(got).__name__} at {where}"
    try:
        arr = np.asarray(got)
        if arr.dtype.kind not in "iuf":  # complex, bool, strings, objects, ragged lists
            raise TypeError(arr.dtype)
        return arr.astype(float), None
    except (TypeError, ValueError):
        return None, f"{name} should be an array of real numbers, got {type(got).__name__} at {where}"


def _compare(name, got, want, where, tol):
    got, err = _numbers(got, name, where)
    if err:
        return err
    if got.shape != want.shape:
        return f"{name} should have shape {want.shape}, got {got.shape} at {where}"
    wrong = ~(np.abs(got - want) <= tol)  # NaN and inf compare as wrong
    bad = np.where(np.any(wrong, axis=-1) if want.ndim > 1 else wrong)[0]
    if len(bad) == 0:
        return None
    i = int(bad[0])
    if want.ndim == 1:
        return f"element {i + 1} of {name} is wrong at {where}: expected {number(want[i])}, got {_shown(got[i])}"
    return f"row {i + 1} of {name} is wrong at {where}: expected {fmt(want[i])}, got {_shown(got[i])}"


def _shown(a):
    """A student's numbers, NaN and inf included (fmt refuses them)."""
    a = np.asarray(a, dtype=float)
    if np.isfinite(a).all():
        return fmt(a) if a.ndim else number(a)
    return np.array2string(a, precision=4) if a.ndim else str(float(a))


def _check_tol(tol):
    if isinstance(tol, bool) or not isinstance(tol, (int, float, np.integer, np.floating)) or not 0 < tol < np.inf:
        raise ValueError(f"tol must be a positive finite number, got {tol!r}")
    return float(tol)


def check_motion_jacobians(student, tol=1e-6):
    """Check ``student(mu, u) -> (F, G)`` (steps 3-4) against :func:`ekfteach.models.motion_jacobians`."""
    tol = _check_tol(tol)
    for mu, u in zip(POSES, CONTROLS):
        where = f"mu = {fmt(mu)}, u = {fmt(u)}"
        got, err = _call(student, (mu.copy(), u.copy()))
        if err:
            return Check(False, err)
        pair, err = _pair(got, "F and G")
        if err:
            return Check(False, err)
        F, G = pair
        F_ref, G_ref = motion_jacobians(mu, u)
        problem = _compare("F", F, F_ref, where, tol) or _compare("G", G, G_ref, where, tol)
        if problem:
            return Check(False, problem)
    return Check(True, f"F and G are right at all {len(POSES)} test poses")


def check_measurement_jacobian(student, tol=1e-6):
    """Check ``student(mu, landmark) -> H`` (step 11) against :func:`ekfteach.models.measurement_jacobian`."""
    tol = _check_tol(tol)
    for mu, m in zip(POSES, LANDMARKS):
        got, err = _call(student, (mu.copy(), m.copy()))
        if err:
            return Check(False, err)
        problem = _compare("H", got, measurement_jacobian(mu, m), f"mu = {fmt(mu)}, landmark {fmt(m)}", tol)
        if problem:
            return Check(False, problem)
    return Check(True, f"H is right at all {len(POSES)} test poses")


def check_incremental_update(student, tol=1e-8):
    """Check ``student(mu, Sigma, z_i, landmark, Q) -> (mu, Sigma)`` (steps 8-15, one landmark)."""
    tol = _check_tol(tol)
    Q = np.diag([0.01, 0.0025])
    Sigma = np.array([[0.04, 0.01, 0.0], [0.01, 0.03, 0.005], [0.0, 0.005, 0.01]])
    for mu, m, offset in zip(UPDATE_POSES, UPDATE_LANDMARKS, UPDATE_OFFSETS):
        z = measure(mu + offset, m)
        where = f"mu = {fmt(mu)}, landmark {fmt(m)}"
        got, err = _call(student, (mu.copy(), Sigma.copy(), z.copy(), m.copy(), Q.copy()))
        if err:
            return Check(False, err)
        pair, err = _pair(got, "mu and Sigma")
        if err:
            return Check(False, err)
        mu_s, Sigma_s = pair
        mu_ref, Sigma_ref = reference_incremental_update(mu, Sigma, z, m, Q)
        problem = _compare("mu", mu_s, mu_ref, where, tol) or _compare("Sigma", Sigma_s, Sigma_ref, where, tol)
        if problem:
            return Check(False, problem)
    return Check(True, f"mu and Sigma are right at all {len(UPDATE_POSES)} test cases")
