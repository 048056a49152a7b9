"""The notebooks' numeric exercise answers: references against hand-derived values and plain numpy."""
import numpy as np
import pytest
from scipy.stats import chi2

from ekfteach.lecture.exercises import ANSWERS, check_answer


def _ref(key):
    return np.asarray(ANSWERS[key][1](), dtype=float)


def test_references_by_hand():
    # u = [1, pi/2] from the origin: G = [[0, -1], [1, 0], [0, 1]], R = 0.01 I
    np.testing.assert_allclose(_ref("01.1"), 0.01 * np.array([[1, 0, -1], [0, 1, 0], [-1, 0, 1]]), atol=1e-15)
    assert _ref("01.3") == pytest.approx(0.01 * (1 + 4 + 9))
    np.testing.assert_allclose(_ref("02.1"), [[0, -1, 0], [0.2, 0, -1]], atol=1e-15)
    assert _ref("02.2") == pytest.approx(np.arctan2(0.1, -5.0) - (np.pi - 0.01))
    np.testing.assert_allclose(_ref("02.3"), [5 / 41 * 2, -4 / 41 * 2, -1])  # delta (2, 2.5), q = 10.25
    np.testing.assert_allclose(_ref("07.2"), np.array([chi2.ppf(0.025, 90), chi2.ppf(0.975, 90)]) / 30)


def test_reverse_order_against_a_plain_numpy_filter():
    from ekfteach.lecture.example import worked_example
    ex = worked_example()
    mu, S = ex["mu_pred"].copy(), ex["Sigma_pred"].copy()
    for z, m in zip(ex["z_noisy"][::-1], ex["landmarks"][::-1]):
        d = m - mu[:2]
        q = d @ d
        H = np.array([[-d[0] / np.sqrt(q), -d[1] / np.sqrt(q), 0], [d[1] / q, -d[0] / q, -1]])
        K = S @ H.T @ np.linalg.inv(H @ S @ H.T + ex["Q"])
        y = z - np.array([np.sqrt(q), np.arctan2(d[1], d[0]) - mu[2]])
        y[1] = (y[1] + np.pi) % (2 * np.pi) - np.pi
        mu, S = mu + K @ y, (np.eye(3) - K @ H) @ S
    np.testing.assert_allclose(_ref("03.1"), mu, atol=1e-12)


def test_feedback_for_missing_wrong_and_malformed_answers():
    assert check_answer("01.3", 0.14).ok
    assert not check_answer("01.3", None).ok and "not answered yet" in check_answer("01.3", None).message
    wrong = check_answer("01.1", np.zeros((3, 3)))
    assert not wrong.ok and "entry 1, 1" in wrong.message and "0.01" not in wrong.message.split("(")[0]
    assert "NaN" in check_answer("01.3", float("nan")).message
    assert "shape" in check_answer("01.1", [1, 2]).message
    assert not check_answer("01.3", "0.14 please").ok
    with pytest.raises(ValueError):
        check_answer("99.9", 1)
