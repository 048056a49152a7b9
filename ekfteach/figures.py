"""Every figure the notebooks show, by name, and byte-reproducible saving.

``FIGURES`` maps a name to a function ``(seed, scenario) -> Figure``; ``scenario`` holds the
straight-line options (see :func:`ekfteach.simulation.straight_line_run`) and ``confidence``.
"""
import io

import matplotlib
import numpy as np

from .example import worked_example
from .plotting import plot_measurement, plot_prediction_cloud, plot_straight_line, plot_update_sequence
from .simulation import sample_motion, straight_line_run

FORMATS = ("png", "pdf", "svg")
# Dates, software versions and random ids would make every run's bytes differ.
_METADATA = {
    "png": {"Software": None},
    "pdf": {"CreationDate": None, "Producer": None, "Creator": None},
    "svg": {"Date": None, "Creator": None},
}
N_SAMPLES = 2000


def prediction_cloud(seed, scenario):
    """Notebook 01: the worked example's prediction against 2000 sampled true poses."""
    ex = worked_example()
    samples = sample_motion(ex["mu0"], ex["u"], ex["R"], N_SAMPLES, seed)
    return plot_prediction_cloud(samples, ex["mu_pred"], ex["Sigma_pred"], scenario["confidence"])


def measurement(seed, scenario):
    """Notebook 02: z (from the true pose) against z_hat (from mu_hat) for the four landmarks."""
    return plot_measurement(worked_example())


def incremental_update(seed, scenario):
    """Notebook 03: the ellipse after each landmark of the incremental update."""
    ex = worked_example()
    return plot_update_sequence(ex["mu_pred"], ex["Sigma_pred"], ex["incremental"],
                                [f"after landmark {i + 1}" for i in range(len(ex["incremental"]))],
                                ex["true_pose"], scenario["confidence"], "Incremental update")


def batch_vs_incremental(seed, scenario):
    """Notebook 04: the batch result beside the re-linearised incremental result."""
    ex = worked_example()
    return plot_update_sequence(ex["mu_pred"], ex["Sigma_pred"], [ex["batch"], ex["incremental"][-1]],
                                ["batch (all 4 at once)", "incremental (after landmark 4)"],
                                ex["true_pose"], scenario["confidence"], "Batch against incremental")


def straight_line(seed, scenario):
    """Notebook 05, the handout's Figure 1: ellipses grow between sightings and shrink at each."""
    opts = {k: v for k, v in scenario.items() if k != "confidence"}
    return plot_straight_line(straight_line_run(seed, **opts), scenario["confidence"])


FIGURES = {f.__name__: f for f in (prediction_cloud, measurement, incremental_update, batch_vs_incremental,
                                   straight_line)}


def figure_bytes(fig, fmt):
    """The bytes of ``fig`` saved as ``fmt``, the same on every run with the same matplotlib."""
    if fmt not in FORMATS:
        raise ValueError(f"fmt must be one of {', '.join(FORMATS)}; got {fmt!r}")
    buf = io.BytesIO()
    with matplotlib.rc_context({"svg.hashsalt": "ekfteach", "pdf.compression": 6}):
        fig.savefig(buf, format=fmt, dpi=150, metadata=_METADATA[fmt])
    return buf.getvalue()
