"""Argument checks shared by every public function.

Each check either returns a clean float array or raises ``ValueError`` naming the
argument and what was wrong with it. Nothing here mutates state, so a caller that
validates everything before touching its own state leaves that state unchanged
when a check fails.

Numbers only: integers and real floats are accepted; booleans, complex numbers,
strings, ``None`` and other objects are refused rather than silently converted
(``np.array(1 + 2j, dtype=float)`` would drop the imaginary part, ``"3"`` would parse).
"""
import math

import numpy as np

# dtype kinds that hold real numbers: signed and unsigned integers, floats
_REAL_KINDS = "iuf"


def _describe(value):
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _shape_fits(got, want):
    if len(got) != len(want):
        return False
    for g, w in zip(got, want):
        if w is not None and g != w:
            return False
    return True


def as_array(value, name, shape=None):
    """Return ``value`` as a finite float array of ``shape``.

    ``shape`` may contain ``None`` for a free dimension; ``shape=None`` accepts any shape.

    >>> as_array([1, 2], "u", (2,))
    array([1., 2.])
    >>> as_array([1, 2], "u", (3,))
    Traceback (most recent call last):
    ...
    ValueError: u must have shape (3,), got (2,)
    >>> as_array([1 + 2j, 0], "u", (2,))
    Traceback (most recent call last):
    ...
    ValueError: u must hold real numbers (int or float), got complex128: [(1+2j), 0]
    """
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError, OverflowError) as exc:  # ragged lists, odd objects
        raise ValueError(f"{name} must be numeric, got {_describe(value)}") from exc
    if arr.dtype.kind not in _REAL_KINDS:
        if arr.dtype.kind in "US":
            raise ValueError(f"{name} must be numeric, got {_describe(value)}")
        raise ValueError(f"{name} must hold real numbers (int or float), got {arr.dtype}: {_describe(value)}")
    if shape is not None and arr.shape != shape and not _shape_fits(arr.shape, shape):
        want = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"
        raise ValueError(f"{name} must have shape {want}, got {arr.shape}")
    with np.errstate(over="ignore"):  # a float128 beyond float64 becomes inf, refused just below
        arr = arr.astype(float)  # always a copy: the caller's array is never aliased
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must be finite, got {_describe(arr.tolist())}")
    return arr


def as_scalar(value, name):
    """Return ``value`` as a finite float (a Python or numpy real number, not a bool).

    >>> as_scalar(3, "tol")
    3.0
    >>> as_scalar(None, "tol")
    Traceback (most recent call last):
    ...
    ValueError: tol must be a real number, got None
    """
    if isinstance(value, float):  # the common case, and np.float64
        if math.isfinite(value):
            return float(value)
        raise ValueError(f"{name} must be finite, got {value}")
    arr = np.asarray(value) if isinstance(value, (int, np.generic, np.ndarray)) and not isinstance(value, bool) else None
    if arr is None or arr.ndim != 0 or arr.dtype.kind not in _REAL_KINDS:
        raise ValueError(f"{name} must be a real number, got {_describe(value)}")
    return float(as_array(arr, name, ()))


def as_count(value, name, low=1, high=None):
    """Return ``value`` as an int in ``[low, high]`` (a whole number; 3.0 is fine, 2.5 is not).

    >>> as_count(4.0, "n")
    4
    >>> as_count(0, "n")
    Traceback (most recent call last):
    ...
    ValueError: n must be a whole number >= 1, got 0
    """
    bound = f">= {low}" if high is None else f"in [{low}, {high}]"
    try:
        v = as_scalar(value, name)
    except ValueError:
        raise ValueError(f"{name} must be a whole number {bound}, got {_describe(value)}") from None
    if v != int(v) or v < low or (high is not None and v > high):
        raise ValueError(f"{name} must be a whole number {bound}, got {_describe(value)}")
    return int(v)


def as_probability(value, name):
    """Return ``value`` as a float strictly between 0 and 1.

    >>> as_probability(2, "level")
    Traceback (most recent call last):
    ...
    ValueError: level must be strictly between 0 and 1, got 2
    """
    v = as_scalar(value, name)
    if not 0 < v < 1:
        raise ValueError(f"{name} must be strictly between 0 and 1, got {_describe(value)}")
    return v


def as_covariance(value, name, size):
    """Return ``value`` as a ``size`` x ``size`` symmetric positive semi-definite matrix.

    The tolerances are relative to the matrix's own scale, its largest absolute entry: round-off
    (an eigenvalue of -1e-18 on a matrix of entries near 0.01) passes, while ``-1e-13 * I`` is
    refused because its negative eigenvalue is as large as the matrix itself. The zero matrix
    (an exactly known state) passes.

    >>> as_covariance([[1, 0], [0, -1]], "Q", 2)
    Traceback (most recent call last):
    ...
    ValueError: Q must be positive semi-definite, smallest eigenvalue is -1
    >>> as_covariance(-1e-13 * np.eye(2), "Q", 2)
    Traceback (most recent call last):
    ...
    ValueError: Q must be positive semi-definite, smallest eigenvalue is -1e-13
    """
    return covariance_and_eigenvalues(value, name, size)[0]


def covariance_and_eigenvalues(value, name, size):
    """:func:`as_covariance` and the matrix's eigenvalues (ascending), computed once for both."""
    arr = as_array(value, name, (size, size))
    scale = float(np.max(np.abs(arr)))
    with np.errstate(over="ignore"):  # entries near the float limit: their difference may overflow
        asymmetry = float(np.max(np.abs(arr - arr.T)))
    if not asymmetry <= 1e-12 * scale:
        raise ValueError(f"{name} must be symmetric, got {arr.tolist()}")
    with np.errstate(over="ignore", invalid="ignore"):
        vals = np.linalg.eigvalsh(arr) if scale > 0 else np.zeros(size)
    smallest = float(vals[0])
    if not math.isfinite(smallest):
        raise ValueError(f"{name} is too large to decompose (largest entry {scale:.3g})")
    if smallest < -1e-12 * scale:
        raise ValueError(f"{name} must be positive semi-definite, smallest eigenvalue is {smallest:.3g}")
    return arr, vals


def as_landmark(value, name, pose):
    """Return a landmark (2,) that is not at the position of ``pose`` (range 0 has no bearing)."""
    return not_at_robot(as_array(value, name, (2,)), name, pose)


def not_at_robot(m, name, pose, index=None):
    """``m`` (a checked float (2,) array) unless it is at the position of ``pose``; ``name[index]`` if given."""
    if math.hypot(m[0] - pose[0], m[1] - pose[1]) < 1e-9:
        name = name if index is None else f"{name}[{index}]"
        raise ValueError(f"{name} {m.tolist()} is at the robot's position {pose[:2].tolist()}: range 0 has no bearing")
    return m


def as_reading(value, name):
    """Return a range-bearing reading ``[r, psi]`` (2,) with a non-negative range."""
    z = as_array(value, name, (2,))
    if z[0] < 0:
        raise ValueError(f"{name} has a negative range {z[0]}")
    return z
