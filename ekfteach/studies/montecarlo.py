"""Monte Carlo estimates with their standard errors, so a notebook claims only what the noise allows.

A sampled estimate is a random number: another seed gives another value. Each function here
returns the estimate and its standard error (the standard deviation of the estimate over seeds,
estimated from the one sample), so a difference can be called real only when it is several
standard errors large (:func:`differs`).
"""
import numpy as np

from ekfteach.core.models import wrap_angle


def mean_and_se(x):
    """Sample mean of ``x`` (n,) or (n, d) along the first axis and its standard error ``s / sqrt(n)``.

    >>> mean_and_se([1.0, 2.0, 3.0, 4.0])
    (2.5, 0.6454972243679028)
    """
    x = np.asarray(x, dtype=float)
    if len(x) < 2:
        raise ValueError(f"x must hold at least 2 samples, got {len(x)}")
    m, se = x.mean(axis=0), x.std(axis=0, ddof=1) / np.sqrt(len(x))
    return (float(m), float(se)) if x.ndim == 1 else (m, se)


def fraction_and_se(flags):
    """Fraction of true ``flags`` (n,) and its binomial standard error ``sqrt(p (1 - p) / n)``.

    >>> fraction_and_se([True, False, True, True])
    (0.75, 0.21650635094610965)
    """
    flags = np.asarray(flags, dtype=bool)
    if flags.size < 1:
        raise ValueError("flags must hold at least one sample")
    p = float(flags.mean())
    return p, binomial_se(p, flags.size)


def binomial_se(p, n):
    """Standard error ``sqrt(p (1 - p) / n)`` of a fraction ``p`` estimated from ``n`` samples.

    >>> binomial_se(0.5, 100)
    0.05
    """
    if not 0 <= p <= 1 or int(n) != n or n < 1:
        raise ValueError(f"p must be in [0, 1] and n a positive whole number, got {p}, {n}")
    return float(np.sqrt(p * (1 - p) / n))


def weighted_mean_and_se(x, w, angle_cols=()):
    """Self-normalised importance-sampling mean of ``x`` (n, d) with weights ``w`` (n,), and its standard error.

    The mean is ``sum w_i x_i / sum w_i``; its standard error the delta-method one,
    ``sqrt(sum wbar_i^2 (x_i - mean)^2)`` with ``wbar = w / sum w`` (Owen, *Monte Carlo theory,
    methods and examples*, 9.2). Columns in ``angle_cols`` are angles: averaged as unit vectors,
    their deviations wrapped.
    """
    x, w = np.asarray(x, dtype=float), np.asarray(w, dtype=float)
    if x.ndim != 2 or w.shape != (len(x),):
        raise ValueError(f"x must be (n, d) and w (n,), got {x.shape} and {w.shape}")
    if not (np.all(np.isfinite(w)) and np.all(w >= 0) and w.sum() > 0):
        raise ValueError("w must be finite, non-negative and not all zero")
    wbar = w / w.sum()
    mean = wbar @ x
    for j in angle_cols:
        mean[j] = np.arctan2(wbar @ np.sin(x[:, j]), wbar @ np.cos(x[:, j]))
    dev = x - mean
    for j in angle_cols:
        dev[:, j] = wrap_angle(dev[:, j])
    return mean, np.sqrt(wbar ** 2 @ dev ** 2)


def differs(a, b, se, k=3.0):
    """True where ``|a - b|`` exceeds ``k`` standard errors ``se`` (of the difference): more than noise."""
    return np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float)) > k * np.asarray(se, dtype=float)
