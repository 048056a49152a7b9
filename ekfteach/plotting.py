"""One function per figure. Each takes computed results and returns a matplotlib ``Figure``.

The notebooks display these figures and ``python -m ekfteach figures`` saves them, so a figure
in a notebook and the same figure on a slide come from one function. No pyplot state is
touched: figures are made with ``matplotlib.figure.Figure`` and never need closing.
"""
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from .ellipse import ellipse_points, inside_fraction
from .simulation import CONTROL_COV, LANDMARKS, straight_line_run

TRUE, ESTIMATE, PREDICTED, LANDMARK = "#1b7837", "#2166ac", "#b2182b", "#762a83"


def _ellipse(ax, mean, cov, confidence, **style):
    p = ellipse_points(mean, cov, confidence)
    return ax.plot(p[:, 0], p[:, 1], **style)


def _pct(confidence):
    return f"{100 * confidence:g} %"


def _landmarks(ax, landmarks, label=True):
    ax.scatter(landmarks[:, 0], landmarks[:, 1], marker="*", s=160, color=LANDMARK, zorder=5,
               label="landmarks" if label else None)


def _pose(ax, pose, color, label, length=0.4):
    ax.plot(pose[0], pose[1], "o", color=color, label=label, zorder=6)
    ax.annotate("", xy=(pose[0] + length * np.cos(pose[2]), pose[1] + length * np.sin(pose[2])),
                xytext=(pose[0], pose[1]), arrowprops={"arrowstyle": "->", "color": color})


def plot_prediction_cloud(samples, mu_hat, Sigma_hat, confidence=0.95, title=None):
    """Sampled true poses against the EKF's predicted ellipse (steps 2-5): the linearisation, seen."""
    fig = Figure(figsize=(6.4, 4.8))
    ax = fig.add_subplot()
    ax.scatter(samples[:, 0], samples[:, 1], s=4, alpha=0.35, color=TRUE, label="sampled true poses")
    _ellipse(ax, mu_hat[:2], Sigma_hat[:2, :2], confidence, color=PREDICTED, lw=2,
             label=f"EKF {_pct(confidence)} ellipse (x, y)")
    ax.plot(mu_hat[0], mu_hat[1], "+", ms=12, color=PREDICTED, label="predicted mean")
    frac = inside_fraction(samples[:, :2], mu_hat[:2], Sigma_hat[:2, :2], confidence)
    ax.set_title(title or f"Prediction: {100 * frac:.1f} % of samples inside the {_pct(confidence)} ellipse")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.axis("equal")
    ax.legend(loc="best", fontsize=8)
    return fig


def plot_measurement(ex):
    """What the robot sees (from its true pose) against what it expects to see (from mu_hat)."""
    fig = Figure(figsize=(6.4, 5.6))
    ax = fig.add_subplot()
    true, mu_hat = ex["true_pose"], ex["mu_pred"]
    for k, ((r, psi), (r_hat, psi_hat)) in enumerate(zip(ex["z_noisy"], ex["z_hat"])):
        a = true[2] + psi
        ax.plot([true[0], true[0] + r * np.cos(a)], [true[1], true[1] + r * np.sin(a)], "-", color=TRUE,
                label="z: what it sees" if k == 0 else None)
        a = mu_hat[2] + psi_hat
        ax.plot([mu_hat[0], mu_hat[0] + r_hat * np.cos(a)], [mu_hat[1], mu_hat[1] + r_hat * np.sin(a)], "--",
                color=PREDICTED, label="z_hat: what it expects" if k == 0 else None)
    _landmarks(ax, ex["landmarks"])
    _pose(ax, true, TRUE, "true pose")
    _pose(ax, mu_hat, PREDICTED, "predicted pose mu_hat")
    ax.set_title("Range-bearing readings (steps 8-10)")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.axis("equal")
    ax.legend(loc="center left", fontsize=8)
    return fig


def plot_update_sequence(mu_hat, Sigma_hat, states, labels, true_pose=None, confidence=0.95, title=""):
    """x-y ellipses of the prediction and of each state in ``states`` (dicts with mu, Sigma)."""
    fig = Figure(figsize=(6.4, 4.8))
    ax = fig.add_subplot()
    _ellipse(ax, mu_hat[:2], Sigma_hat[:2, :2], confidence, color=PREDICTED, lw=2, label="prediction")
    colors = [f"C{k}" for k in range(len(states))]
    for s, label, c in zip(states, labels, colors):
        _ellipse(ax, s["mu"][:2], s["Sigma"][:2, :2], confidence, color=c, lw=1.5, label=label)
        ax.plot(s["mu"][0], s["mu"][1], "+", color=c)
    if true_pose is not None:
        ax.plot(true_pose[0], true_pose[1], "o", color=TRUE, label="true pose")
    ax.set_title(f"{title} ({_pct(confidence)} ellipses of x, y)")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.axis("equal")
    ax.legend(loc="best", fontsize=8)
    return fig


def plot_straight_line(run, confidence=0.95, every=1):
    """The handout's Figure 1: the error ellipse grows while driving, shrinks at each sighting."""
    p = run["params"]
    fig = Figure(figsize=(9.6, 4.2))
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
                 f"sensing range {p['sensing_range']:g} (dotted)", fontsize=10)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="upper right", fontsize=8)
    return fig


def plot_consistency(studies):
    """Run-averaged NEES and NIS per step against their 95 % chi-square bounds, one line per study.

    ``studies`` maps a label to a result of :func:`ekfteach.consistency.monte_carlo`.
    """
    fig = Figure(figsize=(9.6, 3.8))
    ax_e, ax_n = fig.subplots(1, 2)
    first = next(iter(studies.values()))
    for label, mc in studies.items():
        ax_e.semilogy(mc["steps"], mc["nees"], ".-", label=label)
        ax_n.semilogy(np.arange(1, len(mc["nis"]) + 1), mc["nis"], ".", label=label)
    lo, hi = first["nees_bounds"]
    ax_e.axhspan(lo, hi, color="0.85", label="95 % bounds")
    steps = np.arange(1, len(first["nis"]) + 1)
    ax_n.fill_between(steps, first["nis_bounds"][:, 0], first["nis_bounds"][:, 1], color="0.85", step="mid",
                      label="95 % bounds (correct R, Q)")
    ax_e.set_title(f"NEES, averaged over {first['n_runs']} runs (3 dof)", fontsize=10)
    ax_n.set_title("NIS per step, averaged over runs (2 dof per reading)", fontsize=10)
    for ax in (ax_e, ax_n):
        ax.set_xlabel("step")
    ax_e.legend(fontsize=7)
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
    ``Sigma``); ``results`` maps a filter name to :func:`ekfteach.comparison.one_step` output.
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

    ``studies`` maps a filter name to :func:`ekfteach.consistency.monte_carlo` output.
    """
    fig = Figure(figsize=(7.0, 4.0), dpi=100)
    ax = fig.add_subplot()
    first = next(iter(studies.values()))
    lo, hi = first["nees_bounds"]
    ax.axhspan(lo, hi, color="0.85", label="95 % band")
    for name, mc in studies.items():
        ax.semilogy(mc["steps"], mc["nees"], ".-", color=FILTER_COLORS[name],
                    label=f"{name}: mean {mc['nees_mean']:.2f}")
    ax.set_xlabel("step (1 m each)")
    ax.set_ylabel("NEES (dimensionless, 3 dof)")
    ax.set_title(title or f"NEES averaged over {first['n_runs']} runs", fontsize=10)
    ax.legend(fontsize=8)
    return fig


def plot_association(pose, landmarks, z, index, true_index=None):
    """Readings drawn from ``pose`` as rays, coloured by the landmark each was given (-1: refused, dashed).

    ``true_index`` (optional) marks wrong associations with a ring at the landmark chosen.
    """
    fig = Figure(figsize=(6.4, 5.0), dpi=100)
    ax = fig.add_subplot()
    colors = ["#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#F0E442"]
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
            ax.plot(*zip(pose[:2], end), "-", color=colors[j % len(colors)], lw=1.5,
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
