"""The lecture's motion and measurement models and their Jacobians (Algorithm 1).

State ``mu = [x, y, theta]``, control ``u = [T, phi]`` (turn by ``phi``, then drive ``T``
along the new heading), reading ``z = [r, psi]`` (range and bearing to a point landmark
``m = [m_x, m_y]``). Angles are wrapped to [-pi, pi).

These are plain numpy functions of one pose; :mod:`ekfteach.core.filter` plugs them into
filterpy.
"""
import math

import numpy as np

from ekfteach.core.validation import as_array, as_landmark, as_scalar


def wrap_angle(a):
    """Wrap an angle, or an array of angles, to [-pi, pi).

    >>> float(wrap_angle(3 * np.pi / 2))
    -1.5707963267948966
    >>> float(wrap_angle(np.pi))
    -3.141592653589793
    """
    if isinstance(a, float):  # the filter wraps one heading per step: keep that cheap
        if not math.isfinite(a):
            raise ValueError(f"a must be finite, got {a}")
        return _wrap_scalar(a)
    a = as_array(a, "a")
    if a.ndim == 0:
        return _wrap_scalar(float(a))
    return _wrap_array(a)


def _wrap_scalar(a):
    w = (a + math.pi) % (2 * math.pi) - math.pi
    return np.float64(w - 2 * math.pi if w >= math.pi else w)


def _wrap_array(a):
    """wrap_angle of a float array already checked finite."""
    wrapped = (a + np.pi) % (2 * np.pi) - np.pi
    # float rounding can land exactly on +pi; the interval is half-open
    return np.where(wrapped >= np.pi, wrapped - 2 * np.pi, wrapped)


def motion(mu, u):
    """Step 2: the next pose from pose ``mu`` under control ``u = [T, phi]``.

    ``mu_hat = mu + [T cos(theta + phi), T sin(theta + phi), phi]``, theta wrapped.

    >>> motion([0, 0, 0], [1, 0])
    array([1., 0., 0.])
    """
    mu = as_array(mu, "mu", (3,))
    u = as_array(u, "u", (2,))
    mu_hat = _motion(mu, u)
    if not np.isfinite(mu_hat).all():
        raise ValueError(f"u = {u.tolist()} from mu = {mu.tolist()} leaves the floating-point range")
    return mu_hat


def _motion(mu, u):
    """Step 2 on checked floats; may overflow to inf (callers check)."""
    T, heading = float(u[0]), float(mu[2]) + float(u[1])
    if not math.isfinite(heading):
        return np.full(3, np.inf)
    return np.array([float(mu[0]) + T * math.cos(heading), float(mu[1]) + T * math.sin(heading), _wrap_scalar(heading)])


def motion_jacobians(mu, u):
    """Steps 3-4: ``F = d motion / d mu`` (3x3) and ``G = d motion / d u`` (3x2) at ``(mu, u)``.

    >>> F, G = motion_jacobians([0, 0, 0], [1, 0])
    >>> F
    array([[1., 0., 0.],
           [0., 1., 1.],
           [0., 0., 1.]])
    >>> G
    array([[1., 0.],
           [0., 1.],
           [0., 1.]])
    """
    mu = as_array(mu, "mu", (3,))
    u = as_array(u, "u", (2,))
    F, G = _motion_jacobians(mu, u)
    if not (np.isfinite(F).all() and np.isfinite(G).all()):
        raise ValueError(f"u = {u.tolist()} from mu = {mu.tolist()} leaves the floating-point range")
    return F, G


def _motion_jacobians(mu, u):
    """Steps 3-4 on checked floats."""
    T, heading = float(u[0]), float(mu[2]) + float(u[1])
    if not math.isfinite(heading):
        return np.full((3, 3), np.inf), np.full((3, 2), np.inf)
    c, s = math.cos(heading), math.sin(heading)
    # + 0.0 turns -T sin(0) = -0.0 into 0.0, which a student would read as a sign
    F = np.array([[1.0, 0.0, -T * s + 0.0], [0.0, 1.0, T * c + 0.0], [0.0, 0.0, 1.0]])
    G = np.array([[c + 0.0, -T * s + 0.0], [s + 0.0, T * c + 0.0], [0.0, 1.0]])
    return F, G


def measure(mu, landmark):
    """Steps 8-10: the range and bearing ``[sqrt(q), atan2(delta_y, delta_x) - theta]``.

    ``delta = m - [x, y]`` (the handout's step 8 calls it sigma), ``q = delta^T delta``;
    the bearing uses atan2 (all four quadrants) and is wrapped to [-pi, pi).

    >>> measure([0, 0, 0], [-1, 0])
    array([ 1.        , -3.14159265])
    """
    mu = as_array(mu, "mu", (3,))
    z_hat = _measure(mu, as_landmark(landmark, "landmark", mu))
    if not math.isfinite(z_hat[0]):
        raise ValueError(f"landmark is too far from mu to range: {landmark!r}")
    return z_hat


def _measure(mu, m):
    """Steps 8-10 on checked floats, m not at the robot."""
    dx, dy = float(m[0]) - float(mu[0]), float(m[1]) - float(mu[1])
    return np.array([math.hypot(dx, dy), _wrap_scalar(math.atan2(dy, dx) - mu[2])])


def measurement_jacobian(mu, landmark):
    """Step 11: ``H = d measure / d mu`` (2x3), the textbook form.

    ``H = [[-dx/sqrt(q), -dy/sqrt(q), 0], [dy/q, -dx/q, -1]]``. The handout's box prints
    other signs and divides the -1 by q; its own numbers used this form (docs/errata.md). Computed
    from the range ``r = hypot(dx, dy)`` (``dx/r``, ``(dy/r)/r``), so a distant landmark does not
    overflow ``q``.

    >>> measurement_jacobian([0, 0, 0], [3, 4])
    array([[-0.6 , -0.8 ,  0.  ],
           [ 0.16, -0.12, -1.  ]])
    """
    mu = as_array(mu, "mu", (3,))
    H = _measurement_jacobian(mu, as_landmark(landmark, "landmark", mu))
    if not np.isfinite(H).all():
        raise ValueError(f"landmark is too far from mu to linearise: {landmark!r}")
    return H


def _measurement_jacobian(mu, m):
    """Step 11 on checked floats, m not at the robot."""
    dx, dy = float(m[0]) - float(mu[0]), float(m[1]) - float(mu[1])
    r = math.hypot(dx, dy)
    cx, cy = dx / r, dy / r  # unit vector to the landmark: no overflow, no underflow of q
    return np.array([[-cx, -cy, 0.0], [cy / r, -cx / r, -1.0]])


def numerical_jacobian(f, x, eps=1e-6, angle_rows=()):
    """Central-difference Jacobian of ``f`` at ``x``, to check an analytic one by.

    Rows listed in ``angle_rows`` are angles: their differences are wrapped, so a bearing that
    crosses +-pi does not show up as a jump of 2 pi.

    >>> numerical_jacobian(lambda v: np.array([v[0] * v[1]]), [2.0, 3.0]).round(6)
    array([[3., 2.]])
    """
    x = as_array(x, "x", (None,))
    eps = as_scalar(eps, "eps")
    if not eps > 0 or not np.isfinite(x + eps).all() or np.any(x + eps == x):
        raise ValueError(f"eps must be > 0 and change every entry of x, got {eps}")
    cols = []
    for j in range(len(x)):
        step = np.zeros_like(x)
        step[j] = eps
        diff = as_array(f(x + step), "f(x + eps)") - as_array(f(x - step), "f(x - eps)")
        for r in angle_rows:
            diff[r] = wrap_angle(diff[r])
        cols.append(diff / (2 * eps))
    J = np.column_stack(cols)
    if not np.isfinite(J).all():
        raise ValueError(f"the differences of f overflow at x = {x.tolist()} with eps = {eps}")
    return J
