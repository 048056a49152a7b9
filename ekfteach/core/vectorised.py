"""The lecture's models for many poses at once (sigma points, particles), and angle-aware moments.

:mod:`ekfteach.core.models` evaluates one pose and validates it; a UKF needs 2n + 1 poses per step and a
particle filter thousands, so these take stacked poses ``(K, 3)`` and trust their caller (the
filters validate their inputs once). The moment functions average headings and bearings on the
circle: the mean of -3.1 and +3.1 rad is pi, not 0.
"""
import numpy as np

from ekfteach.core.models import _wrap_array


def motion_poses(poses, controls):
    """Step 2 for stacked poses ``(K, 3)`` and controls ``(K, 2)`` or ``(2,)``; headings wrapped.

    >>> motion_poses(np.zeros((2, 3)), [[1.0, 0.0], [1.0, np.pi / 2]]).round(4)
    array([[1.    , 0.    , 0.    ],
           [0.    , 1.    , 1.5708]])
    """
    poses, controls = np.asarray(poses, dtype=float), np.asarray(controls, dtype=float)
    T, phi = controls[..., 0], controls[..., 1]
    heading = poses[:, 2] + phi
    return np.column_stack([poses[:, 0] + T * np.cos(heading), poses[:, 1] + T * np.sin(heading),
                            _wrap_array(heading)])


def measure_poses(poses, landmarks):
    """Steps 8-10 for stacked poses ``(K, 3)`` and landmarks ``(N, 2)``: readings ``(K, 2N)``.

    Row k is ``[r_1, psi_1, ..., r_N, psi_N]`` seen from pose k, bearings wrapped.

    >>> measure_poses(np.zeros((1, 3)), [[3.0, 4.0], [-1.0, 0.0]]).round(4)
    array([[ 5.    ,  0.9273,  1.    , -3.1416]])
    """
    poses, landmarks = np.asarray(poses, dtype=float), np.asarray(landmarks, dtype=float)
    dx = landmarks[None, :, 0] - poses[:, 0, None]
    dy = landmarks[None, :, 1] - poses[:, 1, None]
    out = np.empty((len(poses), 2 * len(landmarks)))
    out[:, 0::2] = np.hypot(dx, dy)
    out[:, 1::2] = _wrap_array(np.arctan2(dy, dx) - poses[:, 2, None])
    return out


def circular_mean(angles, weights):
    """Weighted mean direction ``atan2(sum w sin, sum w cos)`` of angles along axis 0."""
    return np.arctan2(weights @ np.sin(angles), weights @ np.cos(angles))


def pose_mean(poses, weights):
    """Weighted mean of poses ``(K, 3)``: x and y arithmetic, theta on the circle (filterpy's x_mean_fn).

    >>> pose_mean(np.array([[0.0, 0.0, 3.1], [2.0, 0.0, -3.1]]), np.array([0.5, 0.5])).round(4)
    array([ 1.    ,  0.    , -3.1416])
    """
    poses = np.asarray(poses, dtype=float)
    return np.array([weights @ poses[:, 0], weights @ poses[:, 1], _wrap_array(circular_mean(poses[:, 2], weights))])


def pose_residual(a, b):
    """``a - b`` of poses (or augmented poses) with the heading difference (index 2) wrapped."""
    y = np.asarray(a, dtype=float) - b
    y[..., 2] = _wrap_array(y[..., 2])
    return y


def reading_residual(a, b):
    """``a - b`` of stacked readings ``[r, psi, ...]`` (or rows of them) with every bearing wrapped (residual_z).

    :func:`ekfteach.core.filter.bearing_residual` without its checks (shape, overflow), for callers that built ``a`` and ``b``.

    >>> reading_residual(np.array([[1.0, 3.1], [2.0, 0.5]]), np.array([1.0, -3.1])).round(4)
    array([[ 0.    , -0.0832],
           [ 1.    , -2.6832]])
    """
    y = np.asarray(a, dtype=float) - b
    y[..., 1::2] = _wrap_array(y[..., 1::2])
    return y


def reading_mean(readings, weights):
    """Weighted mean of stacked readings ``(K, 2N)``: ranges arithmetic, bearings on the circle (z_mean_fn)."""
    readings = np.asarray(readings, dtype=float)
    out = weights @ readings
    out[1::2] = _wrap_array(circular_mean(readings[:, 1::2], weights))
    return out


def weighted_covariance(points, weights, mean, residual=pose_residual):
    """``sum_k w_k r_k r_k^T`` with ``r_k = residual(points[k], mean)``, symmetrised."""
    r = residual(np.asarray(points, dtype=float), mean)
    C = (weights[:, None] * r).T @ r
    return (C + C.T) / 2
