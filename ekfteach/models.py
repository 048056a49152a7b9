"""The lecture's motion and measurement models and their Jacobians (Algorithm 1).

State ``mu = [x, y, theta]``, control ``u = [T, phi]`` (turn by ``phi``, then drive ``T``
along the new heading), reading ``z = [r, psi]`` (range and bearing to a point landmark
``m = [m_x, m_y]``). Angles are wrapped to [-pi, pi).

These are plain numpy functions of one pose; :mod:`ekfteach.filter` plugs them into
filterpy.
"""
import math

import numpy as np

from .validation import as_array, as_landmark


def wrap_angle(a):
    """Wrap an angle, or an array of angles, to [-pi, pi).

    >>> float(wrap_angle(3 * np.pi / 2))
    -1.5707963267948966
    >>> float(wrap_angle(np.pi))
    -3.141592653589793
    """
    if np.ndim(a) == 0:  # the filter wraps one heading per step: keep that cheap
        a = float(a)
        if not math.isfinite(a):
            raise ValueError(f"a must be finite, got {a}")
        w = (a + math.pi) % (2 * math.pi) - math.pi
        return np.float64(w - 2 * math.pi if w >= math.pi else w)
    a = np.asarray(a, dtype=float)
    if not np.isfinite(a).all():
        raise ValueError(f"a must be finite, got {a.tolist()}")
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
    T, phi = as_array(u, "u", (2,))
    heading = mu[2] + phi
    return np.array([mu[0] + T * np.cos(heading), mu[1] + T * np.sin(heading), float(wrap_angle(heading))])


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
    T, phi = as_array(u, "u", (2,))
    c, s = np.cos(mu[2] + phi), np.sin(mu[2] + phi)
    F = np.array([[1.0, 0.0, -T * s], [0.0, 1.0, T * c], [0.0, 0.0, 1.0]])
    G = np.array([[c, -T * s], [s, T * c], [0.0, 1.0]])
    # + 0.0 turns -T sin(0) = -0.0 into 0.0, which a student would read as a sign
    return F + 0.0, G + 0.0


def measure(mu, landmark):
    """Steps 8-10: the range and bearing ``[sqrt(q), atan2(delta_y, delta_x) - theta]``.

    ``delta = m - [x, y]`` (the handout's step 8 calls it sigma), ``q = delta^T delta``;
    the bearing uses atan2 (all four quadrants) and is wrapped to [-pi, pi).

    >>> measure([0, 0, 0], [-1, 0])
    array([ 1.        , -3.14159265])
    """
    mu = as_array(mu, "mu", (3,))
    m = as_landmark(landmark, "landmark", mu)
    dx, dy = m - mu[:2]
    return np.array([np.hypot(dx, dy), float(wrap_angle(np.arctan2(dy, dx) - mu[2]))])


def measurement_jacobian(mu, landmark):
    """Step 11: ``H = d measure / d mu`` (2x3), the textbook form.

    ``H = [[-dx/sqrt(q), -dy/sqrt(q), 0], [dy/q, -dx/q, -1]]``. The handout's box prints
    other signs and divides the -1 by q; its own numbers used this form (ERRATA.md).

    >>> measurement_jacobian([0, 0, 0], [3, 4])
    array([[-0.6 , -0.8 ,  0.  ],
           [ 0.16, -0.12, -1.  ]])
    """
    mu = as_array(mu, "mu", (3,))
    m = as_landmark(landmark, "landmark", mu)
    dx, dy = m - mu[:2]
    q = dx * dx + dy * dy
    sq = np.sqrt(q)
    return np.array([[-dx / sq, -dy / sq, 0.0], [dy / q, -dx / q, -1.0]])


def numerical_jacobian(f, x, eps=1e-6, angle_rows=()):
    """Central-difference Jacobian of ``f`` at ``x``, to check an analytic one by.

    Rows listed in ``angle_rows`` are angles: their differences are wrapped, so a bearing that
    crosses +-pi does not show up as a jump of 2 pi.

    >>> numerical_jacobian(lambda v: np.array([v[0] * v[1]]), [2.0, 3.0]).round(6)
    array([[3., 2.]])
    """
    x = as_array(x, "x", (None,))
    cols = []
    for j in range(len(x)):
        step = np.zeros_like(x)
        step[j] = eps
        diff = np.asarray(f(x + step), dtype=float) - np.asarray(f(x - step), dtype=float)
        for r in angle_rows:
            diff[r] = wrap_angle(diff[r])
        cols.append(diff / (2 * eps))
    return np.column_stack(cols)
