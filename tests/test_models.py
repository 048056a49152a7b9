"""Models against hand-derived values and their Jacobians against central finite differences."""
import numpy as np
import pytest

from ekfteach.core.models import measure, measurement_jacobian, motion, motion_jacobians, wrap_angle

RNG_SEED = 20261214


def central_difference(f, x, eps=1e-6, angle_rows=()):
    """d f / d x by central differences; rows in angle_rows are wrapped (they live on a circle)."""
    x = np.asarray(x, dtype=float)
    cols = []
    for j in range(len(x)):
        dx = np.zeros_like(x)
        dx[j] = eps
        diff = f(x + dx) - f(x - dx)
        for r in angle_rows:
            diff[r] = (diff[r] + np.pi) % (2 * np.pi) - np.pi
        cols.append(diff / (2 * eps))
    return np.column_stack(cols)


def random_cases(n):
    rng = np.random.default_rng(RNG_SEED)
    poses = np.column_stack([rng.uniform(-10, 10, n), rng.uniform(-10, 10, n), rng.uniform(-np.pi, np.pi, n)])
    # theta right at the wrap point, from both sides
    poses[:6, 2] = [np.pi - 1e-7, -np.pi + 1e-7, np.pi - 1e-3, -np.pi, 3.0, -3.0]
    controls = np.column_stack([rng.uniform(0, 3, n), rng.uniform(-np.pi, np.pi, n)])
    return poses, controls


def test_wrap_angle_range_and_equivalence():
    a = np.linspace(-20, 20, 4001)
    w = wrap_angle(a)
    assert np.all(w >= -np.pi) and np.all(w < np.pi)
    # same angle: differs by a whole number of turns
    turns = (a - w) / (2 * np.pi)
    np.testing.assert_allclose(turns, np.round(turns), atol=1e-12)
    assert float(wrap_angle(np.pi)) == -np.pi
    assert wrap_angle(np.zeros((2, 3))).shape == (2, 3)


def test_motion_hand_values():
    # turn by pi/2 from heading 0, drive 2: end up at (0, 2) facing +y
    np.testing.assert_allclose(motion([0, 0, 0], [2, np.pi / 2]), [0, 2, np.pi / 2], atol=1e-15)
    # heading wraps: from 3 rad turn 1 rad -> 4 rad == 4 - 2 pi
    mu = motion([1, 1, 3.0], [0, 1.0])
    np.testing.assert_allclose(mu, [1, 1, 4 - 2 * np.pi], atol=1e-15)


def test_measure_hand_values():
    # 3-4-5 triangle, robot facing +x: bearing atan2(4, 3)
    np.testing.assert_allclose(measure([0, 0, 0], [3, 4]), [5, np.arctan2(4, 3)])
    # landmark behind the robot: atan2 gives the quadrant atan loses
    r, psi = measure([0, 0, 0], [-1, -1])
    assert r == pytest.approx(np.sqrt(2)) and psi == pytest.approx(-3 * np.pi / 4)
    # bearing relative to the heading, wrapped
    assert measure([0, 0, 3.0], [-1, 0])[1] == pytest.approx(np.pi - 3.0)


def test_motion_jacobians_match_finite_differences():
    poses, controls = random_cases(300)
    for mu, u in zip(poses, controls):
        F, G = motion_jacobians(mu, u)
        F_num = central_difference(lambda x: motion(x, u), mu, angle_rows=(2,))
        G_num = central_difference(lambda v: motion(mu, v), u, angle_rows=(2,))
        np.testing.assert_allclose(F, F_num, atol=1e-7)
        np.testing.assert_allclose(G, G_num, atol=1e-7)


def test_measurement_jacobian_matches_finite_differences():
    poses, _ = random_cases(300)
    rng = np.random.default_rng(RNG_SEED + 1)
    landmarks = poses[:, :2] + rng.uniform(0.5, 8, (len(poses), 1)) * np.column_stack(
        [np.cos(a := rng.uniform(-np.pi, np.pi, len(poses))), np.sin(a)])
    # bearings right at +-pi: landmark straight behind the robot, a hair to either side
    for k, side in enumerate([1e-7, -1e-7, 1e-4, -1e-4]):
        th = poses[k, 2]
        landmarks[k] = poses[k, :2] + 3 * np.array([np.cos(th + np.pi + side), np.sin(th + np.pi + side)])
    for mu, m in zip(poses, landmarks):
        H = measurement_jacobian(mu, m)
        H_num = central_difference(lambda x: measure(x, m), mu, angle_rows=(1,))
        np.testing.assert_allclose(H, H_num, atol=1e-6)


@pytest.mark.parametrize("call", [
    lambda: motion([0, 0], [1, 0]),
    lambda: motion([0, 0, 0], [1, np.nan]),
    lambda: motion([0, 0, np.inf], [1, 0]),
    lambda: motion_jacobians([0, 0, 0], [1, 0, 0]),
    lambda: measure([0, 0, 0], [0, 0]),
    lambda: measure([1, 2, 0], [1, 2]),
    lambda: measure([0, 0, 0], [[1, 2]]),
    lambda: measurement_jacobian([0, 0, 0], [0, 0]),
    lambda: measurement_jacobian([0, 0, 0], ["a", 1]),
    lambda: wrap_angle([0, np.nan]),
])
def test_bad_input_raises_value_error(call):
    with pytest.raises(ValueError):
        call()


def test_error_names_the_argument():
    with pytest.raises(ValueError, match="landmark"):
        measure([2, 3, 0], [2, 3])
    with pytest.raises(ValueError, match=r"u must have shape \(2,\)"):
        motion([0, 0, 0], [1, 2, 3])


# ---- hostile input: numbers only, no overflow, ValueError naming the argument ----------------------
from ekfteach.core.models import numerical_jacobian  # noqa: E402


@pytest.mark.parametrize("value, word", [
    (None, "real numbers"), (1 + 2j, "real numbers"), (True, "real numbers"), ("1.5", "numeric"),
    ([1, 2 + 0j], "real numbers"), (np.array([1, 2], dtype=object), "real numbers"), (10 ** 400, "real numbers"),
    (float("nan"), "finite"), ([0.0, np.inf], "finite"),
])
def test_wrap_angle_refuses_what_is_not_a_real_number(value, word):
    with pytest.raises(ValueError, match=f"a must .*{word}"):
        wrap_angle(value)


@pytest.mark.parametrize("bad, name", [
    ([1 + 1j, 0, 0], "mu"), (["0", "0", "0"], "mu"), ([True, False, True], "mu"), ([None, 0, 0], "mu"),
    ([10 ** 400, 0, 0], "mu"),
])
def test_models_refuse_non_real_input_naming_it(bad, name):
    for call in (lambda: motion(bad, [1, 0]), lambda: motion_jacobians(bad, [1, 0]),
                 lambda: measure(bad, [5, 5]), lambda: measurement_jacobian(bad, [5, 5])):
        with pytest.raises(ValueError, match=name):
            call()
    with pytest.raises(ValueError, match="^u "):
        motion([0, 0, 0], bad[:2])


def test_measurement_jacobian_of_a_distant_landmark_is_computed_from_the_range():
    # q = dx^2 + dy^2 = 1e400 overflows; H from the range: the unit vector and 1/r
    H = measurement_jacobian([0, 0, 0], [1e200, 0])
    np.testing.assert_array_equal(H, [[-1.0, -0.0, 0.0], [0.0, -1e-200, -1.0]])
    r, psi = measure([0, 0, 0], [3e200, 4e200])
    assert r == pytest.approx(5e200) and psi == pytest.approx(np.arctan2(4, 3))


@pytest.mark.parametrize("mu, u", [([1e308, 0, 0], [1e308, 0]), ([0, 0, 1e308], [1, 1e308]),
                                   ([0, -1e308, 0], [-1e308, np.pi / 2])])
def test_motion_that_leaves_the_float_range_is_refused(mu, u):
    with pytest.raises(ValueError, match="floating-point range"):
        motion(mu, u)


def test_motion_jacobians_that_overflow_are_refused():
    with pytest.raises(ValueError, match="floating-point range"):
        motion_jacobians([0, 0, 1e308], [1, 1e308])


@pytest.mark.parametrize("eps", [0, -1e-6, np.nan, np.inf, None, 1e-30])
def test_numerical_jacobian_refuses_a_step_that_does_not_move_x(eps):
    with pytest.raises(ValueError, match="eps"):
        numerical_jacobian(np.sin, [1.0], eps=eps)


def test_numerical_jacobian_refuses_a_function_that_overflows():
    with pytest.raises(ValueError, match="overflow|finite"), np.errstate(over="ignore"):
        numerical_jacobian(lambda v: np.exp(v * 1e3), [1.0])


def test_numerical_jacobian_matches_the_hand_derivative():
    J = numerical_jacobian(lambda v: np.array([v[0] ** 2 * v[1], np.sin(v[1])]), [1.5, 0.5])
    np.testing.assert_allclose(J, [[2 * 1.5 * 0.5, 1.5 ** 2], [0, np.cos(0.5)]], atol=1e-8)
