"""Argument checks shared by every public function.

Each check either returns a clean float array or raises ``ValueError`` naming the
argument and what was wrong with it. Nothing here mutates state, so a caller that
validates everything before touching its own state leaves that state unchanged
when a check fails.
"""
import numpy as np


def as_array(value, name, shape):
    """Return ``value`` as a finite float array of ``shape``.

    ``shape`` may contain ``None`` for a free dimension.

    >>> as_array([1, 2], "u", (2,))
    array([1., 2.])
    >>> as_array([1, 2], "u", (3,))
    Traceback (most recent call last):
    ...
    ValueError: u must have shape (3,), got (2,)
    """
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric, got {value!r}") from exc
    if arr.ndim != len(shape) or any(s is not None and s != a for s, a in zip(shape, arr.shape)):
        want = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"
        raise ValueError(f"{name} must have shape {want}, got {arr.shape}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must be finite, got {arr.tolist()}")
    return arr


def as_covariance(value, name, size):
    """Return ``value`` as a ``size`` x ``size`` symmetric positive semi-definite matrix.

    >>> as_covariance([[1, 0], [0, -1]], "Q", 2)
    Traceback (most recent call last):
    ...
    ValueError: Q must be positive semi-definite, smallest eigenvalue is -1
    """
    arr = as_array(value, name, (size, size))
    scale = max(1.0, float(np.max(np.abs(arr))))
    if not np.allclose(arr, arr.T, rtol=0.0, atol=1e-12 * scale):
        raise ValueError(f"{name} must be symmetric, got {arr.tolist()}")
    smallest = float(np.min(np.linalg.eigvalsh(arr)))
    if smallest < -1e-12 * scale:
        raise ValueError(f"{name} must be positive semi-definite, smallest eigenvalue is {smallest:.3g}")
    return arr


def as_landmark(value, name, pose):
    """Return a landmark (2,) that is not at the position of ``pose`` (range 0 has no bearing)."""
    m = as_array(value, name, (2,))
    if np.hypot(m[0] - pose[0], m[1] - pose[1]) < 1e-9:
        raise ValueError(f"{name} {m.tolist()} is at the robot's position {pose[:2].tolist()}: range 0 has no bearing")
    return m


def as_reading(value, name):
    """Return a range-bearing reading ``[r, psi]`` (2,) with a non-negative range."""
    z = as_array(value, name, (2,))
    if z[0] < 0:
        raise ValueError(f"{name} has a negative range {z[0]}")
    return z
