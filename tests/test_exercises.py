"""The exercise checks accept the reference solutions and point at the row of a wrong one."""
import numpy as np

from ekfteach import LectureEKF
from ekfteach.errata import box_jacobian
from ekfteach.exercises import (check_incremental_update, check_measurement_jacobian, check_motion_jacobians,
                                reference_incremental_update)
from ekfteach.models import measure, measurement_jacobian, motion_jacobians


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
    assert not c.ok and "of G is wrong at mu = [ 1.00 -2.00  0.70]" in c.message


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
    assert check_motion_jacobians(crash).message == "your function raised NotImplementedError: write F and G here"
    c = check_measurement_jacobian(lambda mu, m: np.zeros(3))
    assert not c.ok and "shape (2, 3)" in c.message
