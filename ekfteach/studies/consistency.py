"""Is the filter honest? NEES and NIS over Monte Carlo runs, against chi-square bounds.

NEES (normalised estimation error squared) ``e^T Sigma^-1 e`` with ``e = true - mu`` (theta error
wrapped) is chi-square with 3 degrees of freedom when the filter's covariance is right; NIS
``y^T S^-1 y`` of an innovation is chi-square with 2 per reading. Averaged over M runs, M times the
average is chi-square with M times the degrees of freedom, which gives the two-sided 95 % bounds
(Bar-Shalom, Li and Kirubarajan, *Estimation with Applications to Tracking and Navigation*, 5.4).
"""
import numpy as np
from scipy.stats import chi2

from ekfteach.core.models import wrap_angle
from ekfteach.studies.simulation import MEASUREMENT_COV, straight_line_run
from ekfteach.core.validation import as_array, as_count, as_probability, covariance_and_eigenvalues


def nees(true, mu, Sigma):
    """NEES of one estimate: ``e^T Sigma^-1 e``, theta error wrapped.

    A singular ``Sigma`` (smallest eigenvalue at most 1e-12 of the largest) has no NEES: refused.

    >>> nees([1, 0, 0], [0, 0, 0], np.eye(3))
    1.0
    """
    with np.errstate(over="ignore", invalid="ignore"):
        e = as_array(true, "true", (3,)) - as_array(mu, "mu", (3,))
    if not np.isfinite(e).all():
        raise ValueError(f"true - mu overflows: {e.tolist()}")
    Sigma, vals = covariance_and_eigenvalues(Sigma, "Sigma", 3)
    value = float(_nees(e[None], Sigma[None], vals[None])[0])
    if not np.isfinite(value):
        raise ValueError(f"NEES overflows for e = {e.tolist()}")
    return value


def _nees(e, Sigma, vals=None):
    """NEES of stacked errors ``(..., 3)`` (``true - mu``, theta not yet wrapped) and covariances ``(..., 3, 3)``.

    The covariances are the filter's (symmetric, finite); a singular one is refused, as in :func:`nees`.
    ``vals``: their eigenvalues (ascending), when the caller has them already.
    """
    e = np.array(e, dtype=float)
    e[..., 2] = wrap_angle(e[..., 2])
    vals = np.linalg.eigvalsh(Sigma) if vals is None else vals
    singular = ~(vals[..., 0] > 1e-12 * vals[..., -1])
    if singular.any():
        first = tuple(int(i) for i in np.argwhere(singular)[0])
        raise ValueError(f"Sigma is singular (eigenvalues {vals[first].tolist()}): NEES is undefined")
    with np.errstate(over="ignore", invalid="ignore"):
        return np.einsum("...i,...i->...", e, np.linalg.solve(Sigma, e[..., None])[..., 0])


def chi2_bounds(dof, n_runs, level=0.95):
    """Two-sided ``level`` bounds of the average of ``n_runs`` chi-square values with ``dof`` in all.

    ``dof`` is the total over the runs (for NEES, 3 per run).

    >>> np.round(chi2_bounds(3 * 50, 50), 3)
    array([2.36 , 3.716])
    """
    dof = as_count(dof, "dof", 1)
    n_runs = as_count(n_runs, "n_runs", 1)
    tail = (1 - as_probability(level, "level")) / 2
    return np.array([chi2.ppf(tail, dof), chi2.ppf(1 - tail, dof)]) / n_runs


def monte_carlo(n_runs=50, seed=0, skip=1, **run_options):
    """NEES and NIS of ``n_runs`` straight-line runs (:func:`ekfteach.studies.simulation.straight_line_run`).

    The world's control covariance defaults to :data:`CONTROL_COV`. Run r uses the r-th child of ``np.random.SeedSequence(seed)``. The first ``skip`` steps are left
    out of the NEES: from an exact start the first predicted covariance ``G R G^T`` has rank 2 (y and
    theta move together), so its NEES is undefined; from step 2 on it has full rank.

    Returns
    -------
    dict
        ``nees`` (n_steps - skip,): NEES averaged over runs at each step, with ``nees_bounds`` (2,);
        ``nees_mean``: over steps and runs, with ``nees_mean_bounds``; ``nis`` (n_steps,): NIS summed
        over a step's readings and averaged over the runs that had a reading at that step (NaN
        where none had), ``nis_runs`` (n_steps,): how many runs that is, and ``nis_bounds``
        (n_steps, 2); ``nis_mean`` per reading-dof pair: the average NIS per reading,
        with ``nis_mean_bounds``; ``n_runs``, ``seed``.
    """
    n_runs = as_count(n_runs, "n_runs", 2, MAX_RUNS)
    skip = as_count(skip, "skip", 0)
    children = np.random.SeedSequence(seed).spawn(n_runs)
    run_options = {"control_cov": CONTROL_COV, **run_options}
    runs = [straight_line_run(child, **run_options) for child in children]
    n_steps = runs[0]["params"]["n_steps"]
    if not 0 <= skip < n_steps:
        raise ValueError(f"skip must be in [0, n_steps), got {skip}")
    M = len(runs)
    # every run's estimates after step 1 + skip, stacked: (runs, steps, ...)
    E = _nees(np.array([r["true"][1 + skip:] - r["mu"][1 + skip:] for r in runs]),
              np.array([r["Sigma"][1 + skip:] for r in runs]))
    if not np.isfinite(E).all():
        run, step = (int(i) for i in np.argwhere(~np.isfinite(E))[0])
        raise ValueError(f"NEES overflows in run {run} at step {1 + skip + step}")
    nis = np.array([r["nis"] for r in runs])
    readings = np.array([r["n_readings"] for r in runs])
    total = readings.sum(axis=0)
    # a run without a reading at a step has no NIS there (not a NIS of 0): average over those that do
    with_reading = (readings > 0).sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        nis_avg = np.where(with_reading > 0, nis.sum(axis=0) / np.maximum(with_reading, 1), np.nan)
    nis_bounds = np.array([chi2_bounds(2 * t, n) if n > 0 else [np.nan, np.nan] for t, n in zip(total, with_reading)])
    n_read = int(total.sum())
    return {
        "nees": E.mean(axis=0), "nees_bounds": chi2_bounds(3 * M, M),
        "nees_mean": float(E.mean()), "nees_mean_bounds": chi2_bounds(3 * E.size, E.size),
        "nis": nis_avg, "nis_runs": with_reading, "nis_bounds": nis_bounds,
        "nis_mean": float(nis.sum() / n_read) if n_read else float("nan"),
        "nis_mean_bounds": chi2_bounds(2 * n_read, n_read) if n_read else np.array([np.nan, np.nan]),
        "n_runs": M, "seed": seed, "steps": np.arange(1 + skip, n_steps + 1),
    }


#: Upper bound of ``n_runs``: bounded work (a study of 10000 runs of 20 steps takes minutes).
MAX_RUNS = 10_000

#: The consistency study's world: the Figure 1 run with a smaller heading noise (std 0.02 rad per
#: step), where the EKF's linearisation holds. With the Figure 1 value (0.04 rad) the EKF is already
#: somewhat over-confident: notebook 07's exercise.
CONTROL_COV = np.diag([0.0025, 0.0004])


def fractions(values, bounds):
    """Fractions of finite ``values`` below, inside and above ``bounds`` ((2,) or (n, 2))."""
    values = np.asarray(values, dtype=float)
    bounds = np.broadcast_to(np.asarray(bounds, dtype=float), values.shape + (2,))
    ok = np.isfinite(values)
    v, lo, hi = values[ok], bounds[ok, 0], bounds[ok, 1]
    return {"below": float(np.mean(v < lo)), "inside": float(np.mean((v >= lo) & (v <= hi))),
            "above": float(np.mean(v > hi))}


def verdict(mc, threshold=0.8):
    """``"consistent"``, ``"over-confident"`` or ``"under-confident"`` from the per-step NEES and NIS.

    Over-confident: most steps above the upper bound in NEES or NIS (the filter claims less
    uncertainty than it has); under-confident: most below; consistent: at least ``threshold`` of the
    steps inside for both.
    """
    f_nees, f_nis = fractions(mc["nees"], mc["nees_bounds"]), fractions(mc["nis"], mc["nis_bounds"])
    if f_nees["inside"] >= threshold and f_nis["inside"] >= threshold:
        return "consistent"
    if max(f_nees["above"], f_nis["above"]) > 0.5:
        return "over-confident"
    if max(f_nees["below"], f_nis["below"]) > 0.5:
        return "under-confident"
    return "inconclusive"


def scaled_studies(n_runs=60, seed=2026):
    """The correct filter and four mis-tuned ones (R or Q scaled by 0.1 and 10): label -> study."""
    settings = {
        "correct R, Q": {},
        "R x 0.1": {"filter_control_cov": 0.1 * CONTROL_COV},
        "R x 10": {"filter_control_cov": 10 * CONTROL_COV},
        "Q x 0.1": {"filter_measurement_cov": 0.1 * MEASUREMENT_COV},
        "Q x 10": {"filter_measurement_cov": 10 * MEASUREMENT_COV},
    }
    return {label: monte_carlo(n_runs, seed=seed, **kw) for label, kw in settings.items()}
