"""Confidence ellipses of a 2-D Gaussian, with the chi-square quantile for 2 degrees of freedom.

A fraction ``p`` of a 2-D Gaussian lies inside ``(x - m)^T C^-1 (x - m) <= s`` with
``s = -2 ln(1 - p)``, the chi-square quantile with 2 degrees of freedom (5.991 for 95 %).
filterpy's deprecated ``plot_covariance_ellipse(interval=0.95)`` uses the 1-D quantile 1.96^2
instead, which encloses only about 85 %.
"""
import numpy as np

from ekfteach.core.validation import as_array, as_count, as_covariance, as_probability


def chi2_2dof_quantile(confidence):
    """``s`` with P(chi2_2 <= s) = confidence; closed form for 2 degrees of freedom.

    >>> round(float(chi2_2dof_quantile(0.95)), 3)
    5.991
    """
    return -2.0 * np.log1p(-as_probability(confidence, "confidence"))


def ellipse_points(mean, cov, confidence=0.95, n=100):
    """Points (n, 2) on the boundary of the ``confidence`` ellipse of N(mean, cov) in 2-D.

    ``n`` (at least 4, at most 100000) counts the first point twice: the outline is closed.

    >>> p = ellipse_points([0, 0], np.eye(2), 0.95, n=4)
    >>> np.round(np.hypot(p[:, 0], p[:, 1]), 4)
    array([2.4477, 2.4477, 2.4477, 2.4477])
    """
    mean = as_array(mean, "mean", (2,))
    cov = as_covariance(cov, "cov", 2)
    n = as_count(n, "n", 4, 100_000)
    s = chi2_2dof_quantile(confidence)
    vals, vecs = np.linalg.eigh(cov)
    radii = np.sqrt(np.clip(vals, 0, None) * s)
    t = np.linspace(0, 2 * np.pi, n)  # closed: the last point is the first
    circle = np.column_stack([np.cos(t), np.sin(t)])
    return mean + (circle * radii) @ vecs.T


def inside_fraction(points, mean, cov, confidence=0.95):
    """Fraction of ``points`` (n, 2), n >= 1, inside the ``confidence`` ellipse of N(mean, cov).

    >>> inside_fraction([[0, 0], [3, 0]], [0, 0], np.eye(2))
    0.5
    """
    points = as_array(points, "points", (None, 2))
    if len(points) == 0:
        raise ValueError("points must hold at least one point, got shape (0, 2)")
    s = chi2_2dof_quantile(confidence)
    with np.errstate(over="ignore", invalid="ignore"):  # far points overflow to inf: outside
        d = points - as_array(mean, "mean", (2,))
        m2 = np.einsum("ij,ij->i", d @ np.linalg.pinv(as_covariance(cov, "cov", 2)), d)
    return float(np.mean(m2 <= s))
