"""Figures that show their point: fixed dpi, units, the palette, insets, the marks the text talks about."""
import functools

import matplotlib
import numpy as np
import pytest

from ekfteach.presentation.figures import FIGURES
from ekfteach.presentation.plotting import OKABE_ITO, PREDICTED, SEQUENCE


@functools.lru_cache(maxsize=None)
def drawn(name):
    """``FIGURES[name]`` with its defaults, drawn once (under a user's setting of another dpi); the tests only read it."""
    with matplotlib.rc_context({"figure.dpi": 150}):
        return FIGURES[name](0, 0.95)


@pytest.mark.parametrize("name", list(FIGURES))
def test_dpi_and_units_do_not_follow_the_users_settings(name):
    fig = drawn(name)
    assert fig.dpi == 100
    for ax in fig.axes:
        if ax.get_xlabel() in ("x [m]",):
            assert ax.get_ylabel() == "y [m]"
    assert any(ax.get_xlabel() for ax in fig.axes)


def test_palette_is_okabe_ito_and_prediction_differs_from_every_state():
    assert set(SEQUENCE) <= set(OKABE_ITO.values()) and PREDICTED not in SEQUENCE


def test_batch_figure_zooms_on_the_two_means():
    ax = drawn("batch_vs_incremental").axes[0]
    (inset,) = ax.child_axes
    (x0, x1), (y0, y1) = inset.get_xlim(), inset.get_ylim()
    assert x1 - x0 < 0.01  # the means are 3.3e-4 m apart: visible only at this scale
    from ekfteach.lecture.example import worked_example
    ex = worked_example()
    for mu in (ex["batch"]["mu"], ex["incremental"][-1]["mu"]):
        assert x0 < mu[0] < x1 and y0 < mu[1] < y1


def test_one_landmark_figure_shows_the_landmark():
    ax = drawn("one_landmark").axes[0]
    points = np.vstack([c.get_offsets() for c in ax.collections])
    assert np.any(np.all(np.isclose(points, [5.0, 0.0]), axis=1))


def test_banana_marks_the_sample_mean():
    ax = drawn("heading_banana").axes[0]
    labels = [line.get_label() for line in ax.lines]
    assert "sample mean" in labels
    line = ax.lines[labels.index("sample mean")]
    samples = ax.collections[0].get_offsets()
    np.testing.assert_allclose([line.get_xdata()[0], line.get_ydata()[0]], np.mean(samples, axis=0))


def test_consistency_axes_are_labelled_with_integer_steps_and_both_legends():
    fig = drawn("consistency")
    for ax in fig.axes:
        assert ax.get_xlabel() == "step" and ax.get_ylabel() and ax.get_legend() is not None
        ticks = [t for t in ax.get_xticks() if ax.get_xlim()[0] <= t <= ax.get_xlim()[1]]
        assert all(float(t).is_integer() for t in ticks)


def _points_under_legend(ax):
    """Data points of ``ax``'s lines (in display coordinates) that its legend box covers."""
    ax.figure.canvas.draw()
    box = ax.get_legend().get_window_extent()
    covered = []
    for line in ax.lines:
        xy = np.column_stack([line.get_xdata(), line.get_ydata()]).astype(float)
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        if len(xy):
            d = ax.transData.transform(xy)
            covered += [p for p in d if box.x0 <= p[0] <= box.x1 and box.y0 <= p[1] <= box.y1]
    return covered


def test_consistency_legends_hide_no_data_point():
    fig = drawn("consistency")
    for ax in fig.axes:
        assert _points_under_legend(ax) == []


def test_association_wrong_ray_differs_from_the_right_one_and_from_landmarks_and_robot():
    from ekfteach.presentation.plotting import LANDMARK, TRUE
    ax = drawn("association").axes[0]
    rays = {line.get_label(): line for line in ax.lines if line.get_label().startswith("reading")}
    wrong = [lab for lab in rays if lab.endswith("(wrong)")]
    assert wrong, "the close-pair case has a wrong association"
    for lab in wrong:
        target = lab.split("-> ")[1].split(" (")[0]
        right = [r for r in rays if r.endswith(target)]
        for r in right:
            assert rays[lab].get_linestyle() != rays[r].get_linestyle()
    colours = {matplotlib.colors.to_hex(line.get_color()) for line in rays.values()}
    assert not colours & {LANDMARK.lower(), TRUE.lower()}


def test_filters_nees_has_integer_steps_and_names_its_band_per_step():
    ax = drawn("filters_nees").axes[0]
    ticks = [t for t in ax.get_xticks() if ax.get_xlim()[0] <= t <= ax.get_xlim()[1]]
    assert ticks and all(float(t).is_integer() for t in ticks)
    labels = ax.get_legend_handles_labels()[1]
    assert "95 % band of a step" in labels
