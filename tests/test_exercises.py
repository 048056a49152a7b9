"""The exercise checks accept the reference solutions and point at the row of a wrong one."""
import numpy as np
import pytest

from ekfteach import LectureEKF
from ekfteach.lecture.errata import box_jacobian
from ekfteach.lecture.exercises import (check_incremental_update, check_measurement_jacobian, check_motion_jacobians,
                                reference_incremental_update)
from ekfteach.core.models import measure, measurement_jacobian, motion_jacobians


def test_reference_incremental_update_matches_the_filter():
    mu, Sigma, Q, m = np.array([1.0, 2.0, 3.0]), np.diag([0.04, 0.03, 0.01]), np.diag([0.01, 0.0025]), [-3.0, 2.5]
    z = measure(mu + [0.1, 0.0, -0.05], m)
    ekf = LectureEKF(mu, Sigma, np.eye(2), Q)
    ekf.update_landmark(z, m)
    mu_ref, Sigma_ref = reference_incremental_update(mu, Sigma, z, m, Q)
    np.testing.assert_allclose(mu_ref, ekf.mu, atol=1e-12)
    np.testing.assert_allclose(Sigma_ref, ekf.Sigma, atol=1e-12)


def test_references_pass():
    assert check_motion_jacobians(motion_jacobians).ok
    assert check_measurement_jacobian(measurement_jacobian).ok
    assert check_incremental_update(reference_incremental_update).ok


def test_sign_error_in_F_is_located():
    def wrong(mu, u):
        F, G = motion_jacobians(mu, u)
        F[0, 2] = -F[0, 2]
        return F, G
    c = check_motion_jacobians(wrong)
    assert not c.ok and "row 1 of F" in c.message


def test_forgetting_phi_in_G_is_located():
    def wrong(mu, u):  # a common slip: cos(theta) instead of cos(theta + phi)
        T, th = u[0], mu[2]
        F, _ = motion_jacobians(mu, u)
        return F, np.array([[np.cos(th), -T * np.sin(th)], [np.sin(th), T * np.cos(th)], [0, 1]])
    c = check_motion_jacobians(wrong)
    assert not c.ok and "of G is wrong at mu = [1  -2  0.7]" in c.message


def test_the_handouts_box_jacobian_is_rejected():
    c = check_measurement_jacobian(box_jacobian)
    assert not c.ok and c.message.startswith("row 1 of H is wrong")


def test_minus_Q_update_is_rejected():
    def minus_q(mu, Sigma, z, m, Q):
        H = measurement_jacobian(mu, m)
        K = Sigma @ H.T @ np.linalg.inv(H @ Sigma @ H.T - Q)
        return mu + K @ (z - measure(mu, m)), (np.eye(3) - K @ H) @ Sigma
    c = check_incremental_update(minus_q)
    assert not c.ok and "of mu is wrong" in c.message


def test_unwrapped_bearing_is_caught_behind_the_robot():
    def unwrapped(mu, Sigma, z, m, Q):
        H = measurement_jacobian(mu, m)
        K = Sigma @ H.T @ np.linalg.inv(H @ Sigma @ H.T + Q)
        return mu + K @ (z - measure(mu, m)), (np.eye(3) - K @ H) @ Sigma
    c = check_incremental_update(unwrapped)
    assert not c.ok and "mu" in c.message


def test_crash_and_wrong_shape_are_feedback():
    def crash(mu, u):
        raise NotImplementedError("write F and G here")
    assert check_motion_jacobians(crash).message == "not answered yet: your function raised NotImplementedError (write F and G here)"
    c = check_measurement_jacobian(lambda mu, m: np.zeros(3))
    assert not c.ok and "shape (2, 3)" in c.message


def _textbook_update(wrap):
    """Steps 8-15 written out here, independently of ekfteach, with or without the two angle wraps."""
    def update(mu, Sigma, z, m, Q):
        dx, dy = m[0] - mu[0], m[1] - mu[1]
        q = dx * dx + dy * dy
        z_hat = np.array([np.sqrt(q), np.arctan2(dy, dx) - mu[2]])
        H = np.array([[-dx / np.sqrt(q), -dy / np.sqrt(q), 0.0], [dy / q, -dx / q, -1.0]])
        K = Sigma @ H.T @ np.linalg.inv(H @ Sigma @ H.T + Q)
        y = z - z_hat
        if wrap:
            y[1] = (y[1] + np.pi) % (2 * np.pi) - np.pi
        mu_new = mu + K @ y
        if wrap:
            mu_new[2] = (mu_new[2] + np.pi) % (2 * np.pi) - np.pi
        return mu_new, (np.eye(3) - K @ H) @ Sigma
    return update


def test_a_textbook_update_written_here_passes_and_the_heading_must_be_wrapped():
    assert check_incremental_update(_textbook_update(wrap=True)).ok

    def no_heading_wrap(mu, Sigma, z, m, Q):
        mu_new, Sigma_new = _textbook_update(wrap=True)(mu, Sigma, z, m, Q)
        dx, dy = m[0] - mu[0], m[1] - mu[1]
        H = np.array([[-dx / np.hypot(dx, dy), -dy / np.hypot(dx, dy), 0.0], [dy / (dx * dx + dy * dy), -dx / (dx * dx + dy * dy), -1.0]])
        K = Sigma @ H.T @ np.linalg.inv(H @ Sigma @ H.T + Q)
        y = z - np.array([np.hypot(dx, dy), np.arctan2(dy, dx) - mu[2]])
        y[1] = (y[1] + np.pi) % (2 * np.pi) - np.pi
        return mu + K @ y, Sigma_new  # innovation wrapped, the updated heading not

    c = check_incremental_update(no_heading_wrap)
    assert not c.ok and "element 3 of mu" in c.message and "3.132" in c.message  # the case at theta = pi - 0.01


def test_nan_and_inf_answers_are_wrong():
    assert not check_measurement_jacobian(lambda mu, m: np.full((2, 3), np.nan)).ok
    assert not check_measurement_jacobian(lambda mu, m: np.full((2, 3), np.inf)).ok
    assert not check_motion_jacobians(lambda mu, u: (np.full((3, 3), np.nan), np.full((3, 2), np.nan))).ok

    def nan_sigma(mu, Sigma, z, m, Q):
        mu_new, _ = reference_incremental_update(mu, Sigma, z, m, Q)
        return mu_new, np.full((3, 3), np.nan)
    c = check_incremental_update(nan_sigma)
    assert not c.ok and "row 1 of Sigma" in c.message and "nan" in c.message


@pytest.mark.parametrize("answer", ["H", {"H": 1}, [[1, 2, 3], [4, 5]], np.zeros((2, 3)) + 0j, None, True,
                                    np.array([["a", "b", "c"], ["d", "e", "f"]])])
def test_non_numeric_answers_get_feedback_not_a_crash(answer):
    c = check_measurement_jacobian(lambda mu, m: answer)
    assert not c.ok and c.message


@pytest.mark.parametrize("answer", ["FG", (np.eye(3), "G"), {"F": 1, "G": 2}, 7, (np.eye(3),)])
def test_non_pairs_get_feedback(answer):
    c = check_motion_jacobians(lambda mu, u: answer)
    assert not c.ok and c.message


@pytest.mark.parametrize("tol", [0, -1e-6, np.nan, np.inf, "1e-6", True, None])
def test_tol_must_be_a_positive_finite_number(tol):
    for check, ref in ((check_motion_jacobians, motion_jacobians), (check_measurement_jacobian, measurement_jacobian),
                       (check_incremental_update, reference_incremental_update)):
        with pytest.raises(ValueError, match="tol"):
            check(ref, tol=tol)


def test_feedback_shows_the_landmark_digits_that_matter():
    def wrong_far_behind(mu, m):
        H = measurement_jacobian(mu, m)
        return -H if abs(m[1] + 0.02) < 1e-12 else H  # wrong only for the landmark at (-5, -0.02)
    c = check_measurement_jacobian(wrong_far_behind)
    assert not c.ok and "landmark [-5  -0.02]" in c.message
