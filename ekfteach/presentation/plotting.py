"""One function per figure. Each takes computed results and returns a matplotlib ``Figure``.

The notebooks display these figures and ``python -m ekfteach figures`` saves them, so a figure
in a notebook and the same figure on a slide come from one function. No pyplot state is
touched: figures are made with ``matplotlib.figure.Figure`` and never need closing.
"""
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from matplotlib.ticker import MaxNLocator

from ekfteach.presentation.ellipse import ellipse_points, inside_fraction
from ekfteach.studies.simulation import CONTROL_COV, LANDMARKS, straight_line_run

#: Okabe and Ito's colour-blind-safe palette (https://jfly.uni-koeln.de/color/), by role.
OKABE_ITO = {"black": "#000000", "orange": "#E69F00", "sky blue": "#56B4E9", "bluish green": "#009E73",
             "yellow": "#F0E442", "blue": "#0072B2", "vermillion": "#D55E00", "reddish purple": "#CC79A7"}
TRUE, ESTIMATE, PREDICTED, LANDMARK = (OKABE_ITO["bluish green"], OKABE_ITO["blue"], OKABE_ITO["vermillion"],
                                       OKABE_ITO["reddish purple"])
#: Colours of successive states (after landmark 1, 2, ...; or one line per study), none of them PREDICTED.
SEQUENCE = [OKABE_ITO[k] for k in ("blue", "orange", "bluish green", "reddish purple", "sky blue", "black")]
#: Every figure is drawn at this dpi, so a user's matplotlibrc cannot change a stored notebook output.
DPI = 100


def _ellipse(ax, mean, cov, confidence, **style):
    p = ellipse_points(mean, cov, confidence)
    return ax.plot(p[:, 0], p[:, 1], **style)


def _pct(confidence):
    return f"{100 * confidence:g} %"


def _landmarks(ax, landmarks, label=True):
    ax.scatter(landmarks[:, 0], landmarks[:, 1], marker="*", s=160, color=LANDMARK, zorder=5,
               label="landmarks" if label else None)


def _metres(ax):
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def _pose(ax, pose, color, label, length=0.4, hollow=False):
    style = {"ms": 11, "mfc": "none", "mew": 2} if hollow else {"ms": 5}
    ax.plot(pose[0], pose[1], "o", color=color, label=label, zorder=6, **style)
    ax.annotate("", xy=(pose[0] + length * np.cos(pose[2]), pose[1] + length * np.sin(pose[2])),
                xytext=(pose[0], pose[1]), arrowprops={"arrowstyle": "->", "color": color})


def plot_prediction_cloud(samples, mu_hat, Sigma_hat, confidence=0.95, title=None, sample_mean=False):
    """Sampled true poses against the EKF's predicted ellipse (steps 2-5): the linearisation, seen.

    ``sample_mean=True`` also marks the mean of the samples, which a curved cloud pulls away from
    the EKF's predicted mean.
    """
    fig = Figure(figsize=(6.4, 4.8), dpi=DPI)
    ax = fig.add_subplot()
    ax.scatter(samples[:, 0], samples[:, 1], s=4, alpha=0.35, color=TRUE, label="sampled true poses", zorder=1)
    _ellipse(ax, mu_hat[:2], Sigma_hat[:2, :2], confidence, color=PREDICTED, lw=2,
             label=f"EKF {_pct(confidence)} ellipse (x, y)", zorder=3)
    ax.plot(mu_hat[0], mu_hat[1], "+", ms=14, mew=2, color=PREDICTED, label="EKF predicted mean", zorder=4)
    if sample_mean:
        m = samples[:, :2].mean(axis=0)
        ax.plot(m[0], m[1], "x", ms=10, mew=2, color=OKABE_ITO["black"], label="sample mean", zorder=5)
    frac = inside_fraction(samples[:, :2], mu_hat[:2], Sigma_hat[:2, :2], confidence)
    ax.set_title(title or f"Prediction: {100 * frac:.1f} % of samples inside the {_pct(confidence)} ellipse")
    _metres(ax)
    ax.axis("equal")
    ax.legend(loc="best", fontsize=8)
    return fig


def plot_measurement(ex, zoom=0.25):
    """What the robot sees (from its true pose) against what it expects to see (from mu_hat).

    The two poses are 0.1 m apart, too close to tell apart at the scale of the landmarks: an
    inset shows the ``zoom`` m around them (None: no inset).
    """
    fig = Figure(figsize=(6.4, 5.6), dpi=DPI)
    ax = fig.add_subplot()
    true, mu_hat = ex["true_pose"], ex["mu_pred"]
    axes = [ax]
    if zoom:
        inset = ax.inset_axes([0.37, 0.66, 0.28, 0.28])  # between the two upper landmarks
        axes.append(inset)
    for a_ in axes:
        for k, ((r, psi), (r_hat, psi_hat)) in enumerate(zip(ex["z_noisy"], ex["z_hat"])):
            a = true[2] + psi
            a_.plot([true[0], true[0] + r * np.cos(a)], [true[1], true[1] + r * np.sin(a)], "-", color=TRUE,
                    label="z: what it sees" if k == 0 else None)
            a = mu_hat[2] + psi_hat
            a_.plot([mu_hat[0], mu_hat[0] + r_hat * np.cos(a)], [mu_hat[1], mu_hat[1] + r_hat * np.sin(a)], "--",
                    color=PREDICTED, label="z_hat: what it expects" if k == 0 else None)
        length = 0.4 if a_ is ax else 0.1
        _pose(a_, true, TRUE, "true pose", length)
        # hollow and larger, so the true pose stays visible where the two overlap
        _pose(a_, mu_hat, PREDICTED, "predicted pose mu_hat", length, hollow=True)
    _landmarks(ax, ex["landmarks"])
    if zoom:
        c = (true[:2] + mu_hat[:2]) / 2
        inset.set_xlim(c[0] - zoom, c[0] + zoom)
        inset.set_ylim(c[1] - zoom, c[1] + zoom)
        inset.set_aspect("equal")
        inset.tick_params(labelsize=6)
        inset.xaxis.set_major_locator(MaxNLocator(3))
        inset.yaxis.set_major_locator(MaxNLocator(3))
        inset.set_title(f"zoom: {2 * zoom:g} m wide", fontsize=7)
        ax.indicate_inset_zoom(inset, edgecolor="0.4")
    ax.set_title("Range-bearing readings (steps 8-10)")
    _metres(ax)
    ax.axis("equal")
    ax.legend(loc="center left", fontsize=8)
    return fig


def plot_update_sequence(mu_hat, Sigma_hat, states, labels, true_pose=None, confidence=0.95, title="",
                         zoom=None, landmarks=None):
    """x-y ellipses of the prediction and of each state in ``states`` (dicts with mu, Sigma).

    ``zoom`` (m): an inset, that many metres wide, centred on the states' means, for results too
    close to tell apart at full scale. ``landmarks`` (N, 2) are drawn as stars.
    """
    fig = Figure(figsize=(6.4, 4.8), dpi=DPI)
    ax = fig.add_subplot()
    axes = [ax]
    if zoom:
        inset = ax.inset_axes([0.64, 0.56, 0.34, 0.34])
        axes.append(inset)
    styles = ["-", "--", "-.", ":", (0, (5, 1, 1, 1)), (0, (1, 1))]
    for a_ in axes:
        _ellipse(a_, mu_hat[:2], Sigma_hat[:2, :2], confidence, color=PREDICTED, lw=2, ls=":",
                 label="prediction")
        for k, (s, label) in enumerate(zip(states, labels)):
            c = SEQUENCE[k % len(SEQUENCE)]
            # thinner and dashed on top, so a line drawn later never hides one drawn before
            _ellipse(a_, s["mu"][:2], s["Sigma"][:2, :2], confidence, color=c, lw=2.5 - 0.4 * k,
                     ls=styles[k % len(styles)], label=label)
            a_.plot(s["mu"][0], s["mu"][1], "+", ms=12 - 2 * k, mew=2, color=c)
        if true_pose is not None:
            a_.plot(true_pose[0], true_pose[1], "x", ms=9, mew=2, color=OKABE_ITO["black"], label="true pose",
                    zorder=6)
    if landmarks is not None:
        _landmarks(ax, np.asarray(landmarks, dtype=float))
    if zoom:
        c = np.mean([s["mu"][:2] for s in states], axis=0)
        inset.set_xlim(c[0] - zoom / 2, c[0] + zoom / 2)
        inset.set_ylim(c[1] - zoom / 2, c[1] + zoom / 2)
        inset.set_aspect("equal")
        inset.tick_params(labelsize=6)
        inset.ticklabel_format(useOffset=False)
        inset.xaxis.set_major_locator(MaxNLocator(3))
        inset.yaxis.set_major_locator(MaxNLocator(3))
        inset.set_title(f"zoom on the means: {zoom:g} m wide", fontsize=7)
        ax.indicate_inset_zoom(inset, edgecolor="0.4")
    ax.set_title(f"{title} ({_pct(confidence)} ellipses of x, y)")
    _metres(ax)
    ax.axis("equal")
    ax.legend(loc="upper left", fontsize=8)
    return fig


def plot_straight_line(run, confidence=0.95, every=1):
    """The handout's Figure 1: the error ellipse grows while driving, shrinks at each sighting."""
    p = run["params"]
    fig = Figure(figsize=(9.6, 4.2), dpi=DPI)
    ax = fig.add_subplot()
    true, mu, Sigma = run["true"], run["mu"], run["Sigma"]
    ax.plot(true[:, 0], true[:, 1], "-", color=TRUE, label="true path")
    ax.plot(mu[:, 0], mu[:, 1], ".-", color=ESTIMATE, label="EKF estimate")
    update_label = "after a landmark update"
    for k in range(1, len(mu), every):
        _ellipse(ax, run["mu_hat"][k - 1][:2], run["Sigma_hat"][k - 1][:2, :2], confidence, color=PREDICTED,
                 lw=0.8, alpha=0.6, label="after prediction" if k == 1 else None)
        if run["seen"][k - 1]:
            _ellipse(ax, mu[k][:2], Sigma[k][:2, :2], confidence, color=ESTIMATE, lw=1.5, label=update_label)
            update_label = None  # one legend entry
    _landmarks(ax, p["landmarks"])
    for m in p["landmarks"]:
        ax.add_patch(Circle(m, p["sensing_range"], fill=False, ls=":", color=LANDMARK, lw=1))
    ax.set_title(f"EKF localization on a straight line: {_pct(confidence)} error ellipses of (x, y); "
                 f"sensing range {p['sensing_range']:g} m (dotted)", fontsize=10)
    _metres(ax)
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="upper right", fontsize=8)
    return fig


def plot_consistency(studies):
    """Run-averaged NEES and NIS per step against their 95 % chi-square bounds, one line per study.

    ``studies`` maps a label to a result of :func:`ekfteach.studies.consistency.monte_carlo`. The NIS of a
    step is averaged over the runs that had a reading at that step (steps without any are left out).
    """
    fig = Figure(figsize=(9.6, 5.0), dpi=DPI)
    ax_e, ax_n = fig.subplots(1, 2)
    first = next(iter(studies.values()))
    markers = ["o", "s", "^", "v", "D", "P"]
    for k, (label, mc) in enumerate(studies.items()):
        c, mk = SEQUENCE[k % len(SEQUENCE)], markers[k % len(markers)]
        ax_e.semilogy(mc["steps"], mc["nees"], "-", marker=mk, ms=4, color=c, label=label)
        ax_n.semilogy(np.arange(1, len(mc["nis"]) + 1), mc["nis"], "-", marker=mk, ms=4, color=c, label=label)
    lo, hi = first["nees_bounds"]
    ax_e.axhspan(lo, hi, color="0.85", label="95 % bounds", zorder=0)
    steps = np.arange(1, len(first["nis"]) + 1)
    ax_n.fill_between(steps, first["nis_bounds"][:, 0], first["nis_bounds"][:, 1], color="0.85", step="mid",
                      label="95 % bounds", zorder=0)
    ax_e.set_title(f"NEES, averaged over {first['n_runs']} runs (3 dof)", fontsize=10)
    ax_n.set_title("NIS per step, averaged over the runs with a reading", fontsize=10)
    ax_e.set_ylabel("average NEES (3 expected)")
    ax_n.set_ylabel("average NIS of a step (2 per reading expected)")
    for ax in (ax_e, ax_n):
        ax.set_xlabel("step")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_xlim(0.5, len(first["nis"]) + 0.5)
    for ax in (ax_e, ax_n):  # below the axes: the lines fill every corner of the log scale
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3)
    fig.tight_layout()
    return fig


def explore_figure(heading_std=0.04, range_std=0.1, bearing_std=0.05, landmark_x=7.0, landmark_y=2.0,
                   sensing_range=3.0, n_steps=20, seed=0, confidence=0.95):
    """Figure 1's run with its knobs as plain numbers: what notebook 09's sliders call.

    Noise levels are standard deviations (the figure's R and Q are their squares); the first
    landmark moves, the second stays where Figure 1 has it.
    """
    run = straight_line_run(
        seed, n_steps=n_steps, sensing_range=sensing_range,
        landmarks=np.array([[landmark_x, landmark_y], LANDMARKS[1]]),
        control_cov=np.diag([CONTROL_COV[0, 0], heading_std ** 2]),
        measurement_cov=np.diag([range_std ** 2, bearing_std ** 2]),
    )
    return plot_straight_line(run, confidence)


#: Okabe-Ito colours (safe for the common colour-vision deficiencies), one per filter.
FILTER_COLORS = {"EKF": "#D55E00", "UKF": "#0072B2", "PF": "#009E73", "exact": "#000000"}


def plot_filters_one_step(samples, weights, exact, results, confidence=0.95):
    """One step of every filter against the exact answer: prediction (left) and update (right).

    ``samples`` (K, 3) are exact samples of the prediction and ``weights`` (K,) their importance
    weights for the reading; ``exact`` has ``prediction`` and ``posterior`` dicts (``mu``,
    ``Sigma``); ``results`` maps a filter name to :func:`ekfteach.studies.comparison.one_step` output.
    """
    fig = Figure(figsize=(10.0, 4.4), dpi=100)
    axes = fig.subplots(1, 2)
    keep = slice(0, min(len(samples), 3000))
    show = np.random.default_rng(0).choice(len(samples), size=min(len(samples), 3000), p=weights)
    panels = [(axes[0], samples[keep], "prediction", "mu_hat", "Sigma_hat"),
              (axes[1], samples[show], "posterior", "mu", "Sigma")]
    for ax, pts, key, mu_key, Sigma_key in panels:
        ax.scatter(pts[:, 0], pts[:, 1], s=3, alpha=0.25, color="0.55",
                   label="exact samples" if key == "prediction" else "exact posterior (resampled)")
        ax.plot(*exact[key]["mu"][:2], "x", ms=10, mew=2, color=FILTER_COLORS["exact"], label="exact mean")
        for name, r in results.items():
            _ellipse(ax, r[mu_key][:2], r[Sigma_key][:2, :2], confidence, color=FILTER_COLORS[name], lw=1.8,
                     label=f"{name} {_pct(confidence)} ellipse")
            ax.plot(*r[mu_key][:2], "+", ms=10, mew=2, color=FILTER_COLORS[name])
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_aspect("equal", adjustable="datalim")
    axes[0].set_title("Prediction: one step, heading std 0.8 rad", fontsize=10)
    axes[1].set_title("After one reading", fontsize=10)
    axes[1].plot([], [], "+", color="0.3", label="filter means")
    axes[1].legend(fontsize=7, loc="best")
    return fig


def plot_filters_nees(studies, title=""):
    """Run-averaged NEES per step of each filter against the 95 % chi-square band.

    ``studies`` maps a filter name to :func:`ekfteach.studies.consistency.monte_carlo` output.
    """
    fig = Figure(figsize=(7.0, 4.0), dpi=100)
    ax = fig.add_subplot()
    first = next(iter(studies.values()))
    lo, hi = first["nees_bounds"]
    # the band of one step's run average, wider than the band of the mean over all steps
    ax.axhspan(lo, hi, color="0.85", label="95 % band of a step")
    for name, mc in studies.items():
        ax.semilogy(mc["steps"], mc["nees"], ".-", color=FILTER_COLORS[name],
                    label=f"{name}: mean {mc['nees_mean']:.2f}")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("step (1 m each)")
    ax.set_ylabel("NEES (dimensionless, 3 dof)")
    ax.set_title(title or f"NEES averaged over {first['n_runs']} runs", fontsize=10)
    ax.legend(fontsize=8)
    return fig


def plot_association(pose, landmarks, z, index, true_index=None):
    """Readings drawn from ``pose`` as rays, coloured by the landmark each was given (-1: refused, dashed).

    ``true_index`` (optional) marks wrong associations with a ring at the landmark chosen and draws
    their ray dash-dotted, so it differs from a right reading given the same landmark.
    """
    fig = Figure(figsize=(6.4, 5.0), dpi=100)
    ax = fig.add_subplot()
    # none of them the landmarks' or the robot's colour
    colors = [OKABE_ITO[k] for k in ("blue", "orange", "sky blue", "black", "yellow")]
    _landmarks(ax, landmarks)
    for k, m in enumerate(landmarks):
        ax.annotate(str(k), m, xytext=(6, 6), textcoords="offset points", fontsize=9)
    for i, ((r, psi), j) in enumerate(zip(z, index)):
        a = pose[2] + psi
        end = pose[:2] + r * np.array([np.cos(a), np.sin(a)])
        if j < 0:
            ax.plot(*zip(pose[:2], end), "--", color="0.4", lw=1.2, label="refused (outside the gate)")
            ax.plot(*end, "X", color="0.4", ms=9)
        else:
            wrong = true_index is not None and true_index[i] != j
            ax.plot(*zip(pose[:2], end), "-." if wrong else "-", color=colors[j % len(colors)], lw=1.5,
                    label=f"reading {i} -> landmark {j}" + (" (wrong)" if wrong else ""))
            if wrong:
                ax.plot(*landmarks[j], "o", ms=18, mfc="none", mec="#D55E00", mew=2)
    _pose(ax, pose, TRUE, "robot (estimate)")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    ax.legend(unique.values(), unique.keys(), fontsize=7, loc="best")
    ax.set_title("Maximum-likelihood association with a chi-square gate", fontsize=10)
    return fig


def plot_update_cost(n_landmarks, batch, incremental, ylabel="multiplications per update"):
    """One batch update against N incremental ones, log-log, as the map grows."""
    fig = Figure(figsize=(6.4, 4.2), dpi=100)
    ax = fig.add_subplot()
    ax.loglog(n_landmarks, batch, "o-", color="#D55E00", label="batch: one 2N x 2N inverse")
    ax.loglog(n_landmarks, incremental, "s-", color="#0072B2", label="incremental: N 2 x 2 inverses")
    ax.set_xticks(n_landmarks, [str(n) for n in n_landmarks])
    ax.minorticks_off()
    ax.set_xlabel("landmarks seen in one step, N")
    ax.set_ylabel(ylabel)
    ax.set_title("Cost of one measurement update as the map grows", fontsize=10)
    ax.legend(fontsize=8)
    return fig
