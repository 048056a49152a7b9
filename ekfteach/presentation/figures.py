"""Every figure the notebooks show, by name, and byte-reproducible saving.

``FIGURES`` maps a name to a function ``(seed=0, confidence=0.95, **run_options) -> Figure``. The
notebooks call these same functions (or the plotting functions they wrap); ``run_options`` are the
straight-line options of :func:`ekfteach.studies.simulation.straight_line_run`, used by the figures that
simulate that run and ignored by the others.
"""
import io

import matplotlib
import numpy as np

from ekfteach.studies.consistency import scaled_studies
from ekfteach.lecture.example import worked_example
from ekfteach.studies.linearisation import single_landmark_posterior
from ekfteach.core.models import motion, motion_jacobians
from ekfteach.presentation.plotting import (plot_consistency, plot_measurement, plot_prediction_cloud, plot_straight_line,
                       plot_update_sequence)
from ekfteach.studies.simulation import sample_motion, straight_line_run

FORMATS = ("png", "pdf", "svg")
# Dates, software versions and random ids would make every run's bytes differ.
_METADATA = {
    "png": {"Software": None},
    "pdf": {"CreationDate": None, "Producer": None, "Creator": None},
    "svg": {"Date": None, "Creator": None},
}
N_SAMPLES = 2000
#: Width (m) of notebook 04's inset: the two means are 3.3e-4 m apart, the ellipses 0.1 m wide.
BATCH_ZOOM = 0.002


def prediction_cloud(seed=0, confidence=0.95, **_):
    """Notebook 01: the worked example's prediction against 2000 sampled true poses."""
    ex = worked_example()
    samples = sample_motion(ex["mu0"], ex["u"], ex["R"], N_SAMPLES, seed)
    return plot_prediction_cloud(samples, ex["mu_pred"], ex["Sigma_pred"], confidence)


def measurement(seed=0, confidence=0.95, **_):
    """Notebook 02: z (from the true pose) against z_hat (from mu_hat) for the four landmarks."""
    return plot_measurement(worked_example())


def incremental_update(seed=0, confidence=0.95, **_):
    """Notebook 03: the ellipse after each landmark of the incremental update."""
    ex = worked_example()
    return plot_update_sequence(ex["mu_pred"], ex["Sigma_pred"], ex["incremental"],
                                [f"after landmark {i + 1}" for i in range(len(ex["incremental"]))],
                                ex["true_pose"], confidence, "Incremental update")


def batch_vs_incremental(seed=0, confidence=0.95, **_):
    """Notebook 04: the batch result beside the re-linearised incremental result."""
    ex = worked_example()
    return plot_update_sequence(ex["mu_pred"], ex["Sigma_pred"], [ex["batch"], ex["incremental"][-1]],
                                ["batch (all 4 at once)", "incremental (after landmark 4)"],
                                ex["true_pose"], confidence, "Batch against incremental", zoom=BATCH_ZOOM)


def straight_line(seed=0, confidence=0.95, **run_options):
    """Notebooks 05 and 09, the handout's Figure 1: ellipses grow between sightings, shrink at each.

    ``run_options`` go to :func:`ekfteach.studies.simulation.straight_line_run`.
    """
    return plot_straight_line(straight_line_run(seed, **run_options), confidence)


def consistency(seed=0, confidence=0.95, **_):
    """Notebook 07: NEES and NIS of the correct and the mis-tuned filters (60 runs each)."""
    return plot_consistency(scaled_studies(60, seed))


def heading_banana(seed=0, confidence=0.95, heading_std=0.8, **_):
    """Notebook 08: one step with a large heading noise; the cloud bends, the ellipse cannot."""
    mu0, u, R = np.zeros(3), np.array([1.0, 0.0]), np.diag([0.01, heading_std ** 2])
    _, G = motion_jacobians(mu0, u)
    return plot_prediction_cloud(sample_motion(mu0, u, R, 4000, seed), motion(mu0, u), G @ R @ G.T, confidence,
                                 sample_mean=True)


def one_landmark(seed=0, confidence=0.95, **_):
    """Notebook 08: one landmark leaves one direction of the pose unobserved."""
    Sigma0, landmark = np.diag([0.25, 0.25, 0.1]), (5.0, 0.0)
    post = single_landmark_posterior(Sigma0, landmark)
    return plot_update_sequence(np.zeros(3), Sigma0, [post], ["after one landmark"], np.zeros(3), confidence,
                                "One landmark at (5, 0)", landmarks=[landmark])


FIGURES = {f.__name__: f for f in (prediction_cloud, measurement, incremental_update, batch_vs_incremental,
                                   straight_line, consistency, heading_banana, one_landmark)}


def figure_bytes(fig, fmt):
    """The bytes of ``fig`` saved as ``fmt``, the same on every run with the same matplotlib."""
    if fmt not in FORMATS:
        raise ValueError(f"fmt must be one of {', '.join(FORMATS)}; got {fmt!r}")
    buf = io.BytesIO()
    with matplotlib.rc_context({"svg.hashsalt": "ekfteach", "pdf.compression": 6}):
        # zlib level 1 for PNG: a fifth faster to write than the default 6, files about 12 % larger
        extra = {"pil_kwargs": {"compress_level": 1}} if fmt == "png" else {}
        fig.savefig(buf, format=fmt, dpi=150, metadata=_METADATA[fmt], **extra)
    return buf.getvalue()


# ---- notebooks 11 and 12 (UKF, particle filter, data association) -------------------------------------
# Smaller sample counts than the notebooks use, so that `figures` stays fast; the plots are the same.

def filters_one_step(seed=0, confidence=0.95, **_):
    """Notebook 11: the heading banana by EKF, UKF and PF against the exact answer (50 000 samples, 3000 particles)."""
    from ekfteach.studies.comparison import banana_comparison
    from ekfteach.presentation.plotting import plot_filters_one_step

    b = banana_comparison(heading_std=0.8, n_samples=50_000, n_particles=3000, seed=seed)
    return plot_filters_one_step(b["samples"], b["weights"], b["exact"], b["results"], confidence)


def filters_nees(seed=0, confidence=0.95, **_):
    """Notebook 11: NEES of the three filters on the straight-line drive, heading std 0.1 rad (20 runs, 1000 particles as in the notebook; fewer collapse)."""
    from ekfteach.studies.comparison import FILTERS, nees_study
    from ekfteach.presentation.plotting import plot_filters_nees

    studies = {k: nees_study(k, 20, seed, 1000, control_cov=np.diag([0.0025, 0.01])) for k in FILTERS}
    return plot_filters_nees(studies, "NEES per step, heading std 0.1 rad, 20 runs per filter")


def association(seed=0, confidence=0.95, **_):
    """Notebook 12: two landmarks 1 m apart and a heading error: reading 0 goes to landmark 1."""
    from ekfteach.core.association import CLOSE_PAIR
    from ekfteach.core.filter import LectureEKF
    from ekfteach.core.models import measure
    from ekfteach.presentation.plotting import plot_association

    c = CLOSE_PAIR
    z = np.array([measure(c["truth"], m) for m in c["landmarks"]])
    ekf = LectureEKF(c["mu0"], c["prior_cov"], np.zeros((2, 2)), c["measurement_cov"])
    index = ekf.update_unassociated(z, c["landmarks"])
    return plot_association(c["mu0"], c["landmarks"], z, index, true_index=np.arange(len(z)))


def update_cost(seed=0, confidence=0.95, **_):
    """Notebook 12: multiplications of one batch update against N incremental ones, N = 1 to 64."""
    from ekfteach.studies.comparison import update_multiplications
    from ekfteach.presentation.plotting import plot_update_cost

    N = 2 ** np.arange(7)
    return plot_update_cost(N, [update_multiplications(n, True) for n in N], [update_multiplications(n, False) for n in N])


FIGURES.update({f.__name__: f for f in (filters_one_step, filters_nees, association, update_cost)})
