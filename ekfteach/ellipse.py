"""Confidence ellipses of a 2-D Gaussian, with the chi-square quantile for 2 degrees of freedom.

A fraction ``p`` of a 2-D Gaussian lies inside ``(x - m)^T C^-1 (x - m) <= s`` with
``s = -2 ln(1 - p)``, the chi-square quantile with 2 degrees of freedom (5.991 for 95 %).
filterpy's deprecated ``plot_covariance_ellipse(interval=0.95)`` uses the 1-D quantile 1.96^2
instead, which encloses only about 85 %.
"""
import numpy as np

from .validation import as_array, as_covariance


def chi2_2dof_quantile(confidence):
    """``s`` with P(chi2_2 <= s) = confidence; closed form for 2 degrees of freedom.

    >>> round(float(chi2_2dof_quantile(0.95)), 3)
    5.991
    """
    if not 0 < confidence < 1:
        raise ValueError(f"confidence must be strictly between 0 and 1, got {confidence}")
    return -2.0 * np.log1p(-confidence)


def ellipse_points(mean, cov, confidence=0.95, n=100):
    """Points (n, 2) on the boundary of the ``confidence`` ellipse of N(mean, cov) in 2-D.

    >>> p = ellipse_points([0, 0], np.eye(2), 0.95, n=4)
    >>> np.round(np.hypot(p[:, 0], p[:, 1]), 4)
    array([2.4477, 2.4477, 2.4477, 2.4477])
    """
    mean = as_array(mean, "mean", (2,))
    cov = as_covariance(cov, "cov", 2)
    vals, vecs = np.linalg.eigh(cov)
    radii = np.sqrt(np.clip(vals, 0, None) * chi2_2dof_quantile(confidence))
    t = np.linspace(0, 2 * np.pi, n)  # closed: the last point is the first
    circle = np.column_stack([np.cos(t), np.sin(t)])
    return mean + (circle * radii) @ vecs.T


def inside_fraction(points, mean, cov, confidence=0.95):
    """Fraction of ``points`` (n, 2) inside the ``confidence`` ellipse of N(mean, cov)."""
    points = as_array(points, "points", (None, 2))
    d = points - as_array(mean, "mean", (2,))
    m2 = np.einsum("ij,ij->i", d @ np.linalg.pinv(as_covariance(cov, "cov", 2)), d)
    return float(np.mean(m2 <= chi2_2dof_quantile(confidence)))
