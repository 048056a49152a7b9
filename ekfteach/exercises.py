"""Exercises with feedback: a student's function against the reference, with where it goes wrong.

Each ``check_*`` takes the student's function, calls it at a fixed set of test cases and returns a
:class:`Check` whose message says what is right, or which row is wrong at which input. The
reference solutions are the package's own functions (:mod:`ekfteach.models`) and
:func:`reference_incremental_update`.
"""
from collections import namedtuple

import numpy as np

from .filter import bearing_residual
from .formatting import fmt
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
        return student(*args), None
    except Exception as exc:  # a student's bug is feedback, not a crash
        return None, f"your function raised {type(exc).__name__}: {exc}"


def _pair(got, names):
    """``got`` split into two results, or the feedback that it is not a pair."""
    try:
        first, second = got
        return (first, second), None
    except (TypeError, ValueError):
        return None, f"return {names} as a pair, got {type(got).__name__}"


def _compare(name, got, want, where, tol):
    got = np.asarray(got, dtype=float) if got is not None else None
    if got is None or got.shape != want.shape:
        return f"{name} should have shape {want.shape}, got {None if got is None else got.shape} at {where}"
    bad = np.where(np.any(np.abs(got - want) > tol, axis=-1) if want.ndim > 1 else np.abs(got - want) > tol)[0]
    if len(bad) == 0:
        return None
    i = int(bad[0])
    if want.ndim == 1:
        return f"element {i + 1} of {name} is wrong at {where}: expected {want[i]:.4f}, got {got[i]:.4f}"
    return f"row {i + 1} of {name} is wrong at {where}: expected {fmt(want[i])}, got {fmt(got[i])}"


def check_motion_jacobians(student, tol=1e-6):
    """Check ``student(mu, u) -> (F, G)`` (steps 3-4) against :func:`ekfteach.models.motion_jacobians`."""
    for mu, u in zip(POSES, CONTROLS):
        where = f"mu = {fmt(mu, 2)}, u = {fmt(u, 2)}"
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
    for mu, m in zip(POSES, LANDMARKS):
        got, err = _call(student, (mu.copy(), m.copy()))
        if err:
            return Check(False, err)
        problem = _compare("H", got, measurement_jacobian(mu, m), f"mu = {fmt(mu, 2)}, landmark {fmt(m, 1)}", tol)
        if problem:
            return Check(False, problem)
    return Check(True, f"H is right at all {len(POSES)} test poses")


def check_incremental_update(student, tol=1e-8):
    """Check ``student(mu, Sigma, z_i, landmark, Q) -> (mu, Sigma)`` (steps 8-15, one landmark)."""
    Q = np.diag([0.01, 0.0025])
    Sigma = np.array([[0.04, 0.01, 0.0], [0.01, 0.03, 0.005], [0.0, 0.005, 0.01]])
    for k, (mu, m) in enumerate(zip(POSES, LANDMARKS)):
        z = measure(mu + np.array([0.1, -0.05, 0.02]), m)
        where = f"mu = {fmt(mu, 2)}, landmark {fmt(m, 1)}"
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
    return Check(True, f"mu and Sigma are right at all {len(POSES)} test cases")
