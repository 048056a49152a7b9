"""Property-based: the public API under generated input of every dtype, shape and magnitude.

Each call either returns finite numbers or raises ValueError (never TypeError, OverflowError,
LinAlgError, a NaN or a warning), and a refused filter call leaves the filter's state bit-identical.
Hypothesis runs derandomized (the same examples on every run) without a database.
"""
import copy
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis.control import currently_in_test_context
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from ekfteach import LectureEKF, bearing_residual, measure, measurement_jacobian, motion, motion_jacobians, wrap_angle
from ekfteach.studies.consistency import chi2_bounds, nees
from ekfteach.presentation.ellipse import chi2_2dof_quantile, ellipse_points, inside_fraction
from ekfteach.core.models import numerical_jacobian

SETTINGS = settings(derandomize=True, database=None, deadline=None, max_examples=150,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])

ANY_DTYPE = st.one_of(hnp.integer_dtypes(), hnp.unsigned_integer_dtypes(), hnp.floating_dtypes(),
                      hnp.complex_number_dtypes(), hnp.boolean_dtypes(), hnp.unicode_string_dtypes(max_len=3),
                      hnp.datetime64_dtypes())
ANY_SHAPE = hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=4)


def hostile(shape):
    """Anything a caller might pass where an array of ``shape`` belongs, biased towards that shape."""
    right_shape = st.just(shape)
    return st.one_of(
        hnp.arrays(ANY_DTYPE, st.one_of(right_shape, ANY_SHAPE)),                      # every dtype and shape
        hnp.arrays(np.float64, right_shape, elements=st.floats(width=64)),             # every magnitude, nan, inf
        hnp.arrays(np.float64, right_shape, elements=st.floats(-20, 20)),              # mostly valid values
        hnp.arrays(np.float64, right_shape, elements=st.sampled_from([0.0, -0.0, 1e-300, 1e300, -1e300, 1e308,
                                                                      5e-324, 1.0, -1.0, np.pi])),
        hnp.arrays(object, right_shape, elements=st.one_of(st.integers(-10 ** 400, 10 ** 400), st.none(),
                                                             st.floats(), st.text(max_size=2))),
        st.none(), st.booleans(), st.text(max_size=4), st.complex_numbers(),
        st.integers(-10 ** 400, 10 ** 400), st.floats(),
        st.lists(st.one_of(st.integers(-10 ** 30, 10 ** 30), st.floats(), st.booleans(), st.none()), max_size=4),
    )


def _event(text):
    if currently_in_test_context():
        event(text)


def plausible(shape):
    """Readings or controls that a filter would accept: where the interesting arithmetic happens."""
    return hnp.arrays(np.float64, shape, elements=st.floats(0, 20))


def finite_or_value_error(call):
    """Run ``call``: True if it returned only finite numbers, False if it raised ValueError."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a RuntimeWarning (overflow, invalid) is a failure too
        try:
            out = call()
        except ValueError:
            _event("refused")
            return False
    _event("accepted")
    for part in out if isinstance(out, tuple) else (out,):
        arr = np.asarray(part)
        assert arr.dtype.kind == "f", arr.dtype
        assert np.isfinite(arr).all(), arr
    return True


@SETTINGS
@given(mu=hostile((3,)), u=hostile((2,)), m=hostile((2,)))
def test_models_return_finite_numbers_or_refuse(mu, u, m):
    finite_or_value_error(lambda: motion(mu, u))
    finite_or_value_error(lambda: motion_jacobians(mu, u))
    finite_or_value_error(lambda: measure(mu, m))
    finite_or_value_error(lambda: measurement_jacobian(mu, m))
    finite_or_value_error(lambda: wrap_angle(u))
    finite_or_value_error(lambda: bearing_residual(mu, u))


@SETTINGS
@given(x=hostile((2,)), eps=st.one_of(st.floats(), st.none(), st.integers(-3, 3), st.text(max_size=1), st.floats(1e-8, 1e-2)))
def test_numerical_jacobian_is_finite_or_refuses(x, eps):
    finite_or_value_error(lambda: numerical_jacobian(lambda v: np.array([v.sum(), v[0] * 2.0]), x, eps=eps))


SCALARS = st.one_of(st.floats(), st.integers(-10 ** 400, 10 ** 400), st.none(), st.booleans(), st.complex_numbers(),
                    st.text(max_size=3), st.floats(0, 1))


@SETTINGS
@given(mean=hostile((2,)), cov=hostile((2, 2)), points=hostile((5, 2)), level=SCALARS,
       n=st.one_of(SCALARS, st.integers(-5, 300)))
def test_ellipses_are_finite_or_refuse(mean, cov, points, level, n):
    finite_or_value_error(lambda: chi2_2dof_quantile(level))
    finite_or_value_error(lambda: ellipse_points(mean, cov, 0.95, n=n))
    finite_or_value_error(lambda: ellipse_points(mean, np.eye(2), level))
    finite_or_value_error(lambda: inside_fraction(points, mean, cov))


@SETTINGS
@given(true=hostile((3,)), mu=hostile((3,)), Sigma=hostile((3, 3)), dof=SCALARS, runs=SCALARS, level=SCALARS)
def test_consistency_measures_are_finite_or_refuse(true, mu, Sigma, dof, runs, level):
    finite_or_value_error(lambda: nees(true, mu, Sigma))
    finite_or_value_error(lambda: nees(true, mu, np.diag([0.1, 0.2, 0.3])))
    finite_or_value_error(lambda: chi2_bounds(dof, runs, level))


# ---- the filter: refused calls change nothing, accepted ones leave finite numbers -----------------
LANDMARKS = np.array([[5.0, 5.0], [-5.0, 5.0], [2.0, -4.0]])


def primed():
    ekf = LectureEKF(np.zeros(3), np.diag([0.01, 0.01, 0.001]), np.diag([0.01, 0.0025]), np.diag([0.01, 0.0004]))
    ekf.predict([1.0, 0.1])
    ekf.update_landmark(measure([1.0, 0.1, 0.1], LANDMARKS[0]), LANDMARKS[0])
    return ekf


def snapshot(ekf):
    return copy.deepcopy(ekf.__dict__)


def assert_bit_identical(ekf, before):
    assert set(ekf.__dict__) == set(before)
    for k, v in before.items():
        now = ekf.__dict__[k]
        if isinstance(v, np.ndarray):
            assert now.dtype == v.dtype and now.shape == v.shape and now.tobytes() == v.tobytes(), k
        else:
            assert type(now) is type(v) and (now == v or v is None), k


def extreme(shape):
    """Finite values that pass every check yet push the arithmetic to the edge of the float range."""
    return hnp.arrays(np.float64, shape, elements=st.sampled_from([1e300, -1e300, 1e308, 1e154, 1e-300, 0.0, 1.0, 20.0]))


def arg(shape, good=None):
    options = [hostile(shape), plausible(shape), extreme(shape)] + ([] if good is None else [st.just(good)])
    return st.one_of(*options)


CALLS = st.one_of(
    st.tuples(st.just("predict"), arg((2,))),
    st.tuples(st.just("update_landmark"), arg((2,)), st.one_of(arg((2,)), st.sampled_from(list(LANDMARKS)))),
    st.tuples(st.just("update_batch"), arg((3, 2)), arg((3, 2), LANDMARKS)),
    st.tuples(st.just("update_batch"), arg((1, 2)), arg((1, 2), LANDMARKS[:1])),
)


@settings(SETTINGS, max_examples=400)
@given(calls=st.lists(CALLS, min_size=1, max_size=4))
def test_filter_calls_are_finite_or_refused_without_a_trace(calls):
    ekf = primed()
    for name, *args in calls:
        before = snapshot(ekf)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            try:
                getattr(ekf, name)(*args)
            except ValueError:
                assert_bit_identical(ekf, before)
                event(f"{name} refused")
                continue
        event(f"{name} accepted")
        for attr in ("x", "P", "x_post", "P_post", "x_prior", "P_prior"):
            assert np.isfinite(getattr(ekf, attr)).all(), attr
        assert -np.pi <= ekf.mu[2] < np.pi


@pytest.mark.parametrize("mu0, Sigma0", [([0, 0, 0], np.full((3, 3), 1e308)), ([1e308, -1e308, 0], np.eye(3)),
                                          ([0, 0, 0], 1e-300 * np.eye(3))])
def test_extreme_but_valid_filters_stay_finite_or_refuse(mu0, Sigma0):
    def run():
        ekf = LectureEKF(mu0, Sigma0, np.diag([0.01, 0.0025]), np.diag([0.01, 0.0004]))
        ekf.predict([1.0, 0.1])
        ekf.update_batch([[5.0, 0.1], [6.0, 2.0]], [[5.0, 0.0], [-5.0, 5.0]])
        return ekf.x, ekf.P
    finite_or_value_error(run)


# ---- the list, one by one: ValueError naming the argument --------------------------------
from ekfteach.studies.simulation import MAX_STEPS, sample_motion, straight_line_run  # noqa: E402


@pytest.mark.parametrize("call, word", [
    (lambda: wrap_angle(None), "^a "), (lambda: wrap_angle(1 + 2j), "^a "), (lambda: wrap_angle("1"), "^a "),
    (lambda: ellipse_points([0, 0], np.eye(2), n=0), "^n "), (lambda: ellipse_points([0, 0], np.eye(2), n=2.5), "^n "),
    (lambda: ellipse_points([0, 0], np.eye(2), n=None), "^n "),
    (lambda: ellipse_points([0, 0], np.eye(2), confidence=1.0), "^confidence"),
    (lambda: inside_fraction(np.zeros((0, 2)), [0, 0], np.eye(2)), "^points"),
    (lambda: chi2_bounds(3, 10, level=2), "^level"), (lambda: chi2_2dof_quantile(np.nan), "^confidence"),
    (lambda: sample_motion([0, 0, 0], [1, 0], np.eye(2), None, 0), "^n "),
    (lambda: sample_motion([0, 0, 0], [1, 0], np.eye(2), np.nan, 0), "^n "),
    (lambda: sample_motion([0, 0, 0], [1, 0], np.eye(2), np.inf, 0), "^n "),
    (lambda: sample_motion([0, 0, 0], [1, 0], np.eye(2), 0, 0), "^n "),
    (lambda: straight_line_run(0, n_steps=None), "^n_steps"), (lambda: straight_line_run(0, n_steps=np.nan), "^n_steps"),
    (lambda: straight_line_run(0, n_steps=np.inf), "^n_steps"),
    (lambda: straight_line_run(0, n_steps=MAX_STEPS + 1), "^n_steps"),
    (lambda: straight_line_run(0, turn=np.nan), "^turn"), (lambda: straight_line_run(0, step_length="1"), "^step_length"),
    (lambda: straight_line_run(0, sensing_range=None), "^sensing_range"),
    (lambda: nees([0, 0, 0], [0, 0, 0], np.zeros((3, 3))), "^Sigma"),
])
def test_public_functions_refuse_bad_input_naming_the_argument(call, word):
    with pytest.raises(ValueError, match=word):
        call()


def test_inside_fraction_and_ellipse_points_by_hand():
    # 95 % ellipse of N(0, I) has radius sqrt(5.991) = 2.4477: points at radius 2 and 3
    assert inside_fraction([[2, 0], [0, -2], [3, 0], [0, 3]], [0, 0], np.eye(2)) == 0.5
    p = ellipse_points([1, 2], np.diag([4.0, 1.0]), 0.95, n=5)
    d = p - [1, 2]
    # every point on (x - m)^T C^-1 (x - m) = -2 ln(1 - 0.95), the outline closed
    np.testing.assert_allclose(d[:, 0] ** 2 / 4 + d[:, 1] ** 2, -2 * np.log(0.05), rtol=1e-12)
    np.testing.assert_allclose(p[0], p[-1], atol=1e-12)
