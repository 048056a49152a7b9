"""LectureUKF against hand-derived sigma points, a closed-form Kalman filter, exact moments, and
a plain-numpy unscented update written here."""
import numpy as np
import pytest

from ekfteach import LectureUKF

R = np.diag([0.01, 0.0025])
Q = np.diag([0.01, 0.0004])
LANDMARKS = np.array([[5.0, 5.0], [-5.0, 5.0], [-5.0, -5.0], [5.0, -5.0]])
SIGMA = np.array([[0.04, 0.01, 0.0], [0.01, 0.03, 0.005], [0.0, 0.005, 0.02]])


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def plain_h(p, m):
    dx, dy = m[0] - p[0], m[1] - p[1]
    return np.array([np.hypot(dx, dy), wrap(np.arctan2(dy, dx) - p[2])])


def banana_moments(T, var_T, s):
    """Exact mean and covariance of [(T + c_T) cos c_phi, (T + c_T) sin c_phi, c_phi], c_phi ~ N(0, s^2)."""
    e1, e2 = np.exp(-s * s / 2), np.exp(-2 * s * s)
    m2 = T * T + var_T
    mean = np.array([T * e1, 0.0, 0.0])
    C = np.array([[m2 * (1 + e2) / 2 - (T * e1) ** 2, 0, 0],
                  [0, m2 * (1 - e2) / 2, T * s * s * e1],
                  [0, T * s * s * e1, s * s]])
    return mean, C


def test_weights_are_the_hand_derived_ones():
    ukf = LectureUKF(np.zeros(3), np.eye(3), R, Q)
    # update points: n = 3, alpha = 1, kappa = 0: lambda = 0, so Wm = [0, 1/6 ...], Wc0 = 0 + 1 - 1 + 2
    assert np.allclose(ukf.Wm, [0] + [1 / 6] * 6) and np.allclose(ukf.Wc, [2] + [1 / 6] * 6)
    # augmented points: n = 5, kappa = -2: lambda = -2, Wm0 = -2/3, Wc0 = -2/3 + 2, others 1/(2 * 3)
    pa = ukf.points_aug
    assert np.allclose(pa.Wm, [-2 / 3] + [1 / 6] * 10) and np.allclose(pa.Wc, [4 / 3] + [1 / 6] * 10)


def test_augmented_sigma_points_are_mean_plus_minus_sqrt3_std():
    mu = np.array([1.0, 2.0, 0.5])
    P = np.diag([0.04, 0.09, 0.01])
    ukf = LectureUKF(mu, P, R, Q)
    ukf.predict([1.0, 0.1])
    chi = ukf.sigmas_aug
    mean = np.r_[mu, 0, 0]
    stds = np.sqrt(np.r_[np.diag(P), np.diag(R)])
    want = [mean] + [mean + s * np.sqrt(3) * e for s, e in zip(stds, np.eye(5))] \
        + [mean - s * np.sqrt(3) * e for s, e in zip(stds, np.eye(5))]
    assert np.allclose(chi, np.array(want), atol=1e-12)
    # their images are the motion model applied point by point
    for c, p in zip(chi, ukf.sigmas_pred):
        T, phi = 1.0 + c[3], 0.1 + c[4]
        assert np.allclose(p, [c[0] + T * np.cos(c[2] + phi), c[1] + T * np.sin(c[2] + phi), wrap(c[2] + phi)])


def test_sigma_points_reproduce_a_full_covariance():
    ukf = LectureUKF(np.zeros(3), SIGMA, R, Q)
    ukf.predict([0.0, 0.0])  # T = 0: only the heading moves, by the phi noise
    d = ukf.sigmas_aug[1:6] - ukf.sigmas_aug[0]
    want = np.zeros((5, 5))
    want[:3, :3], want[3:, 3:] = SIGMA, R
    assert np.allclose(d.T @ d / 3, want, atol=1e-12)  # sum of outer products = (n + lambda) cov


def test_linear_case_equals_the_closed_form_kalman_prediction():
    # no heading uncertainty and no turn noise: the motion is linear in (x, y, c_T)
    theta, T = 0.7, 1.5
    P = np.array([[0.04, 0.01, 0.0], [0.01, 0.03, 0.0], [0.0, 0.0, 0.0]])
    Rl = np.diag([0.02, 0.0])
    ukf = LectureUKF([1.0, -1.0, theta], P, Rl, Q)
    ukf.predict([T, 0.0])
    F = np.eye(3)
    g = np.array([np.cos(theta), np.sin(theta), 0.0])
    assert np.allclose(ukf.mu, [1 + T * np.cos(theta), -1 + T * np.sin(theta), theta], atol=1e-12)
    assert np.allclose(ukf.Sigma, F @ P @ F.T + 0.02 * np.outer(g, g), atol=1e-12)


@pytest.mark.parametrize("s", [0.1, 0.3])
def test_prediction_matches_the_exact_moments_of_the_curved_motion(s):
    """From an exact start the predicted pose has closed-form moments; the EKF misses the mean by
    T (1 - exp(-s^2 / 2)), the UT only by its fourth-order remainder."""
    ukf = LectureUKF(np.zeros(3), np.zeros((3, 3)), np.diag([0.01, s * s]), Q)
    ukf.predict([1.0, 0.0])
    mean, C = banana_moments(1.0, 0.01, s)
    ekf_error = 1 - mean[0]
    assert abs(ukf.mu[0] - mean[0]) < 0.01 * ekf_error
    assert np.allclose(ukf.mu[1:], 0, atol=1e-12)
    # covariance: within 6 % of its largest entry (not better than the EKF's everywhere: at
    # s = 0.1 the UT over-states var(x) by 1.5 % where G R G^T is off by 0.5 %)
    assert np.abs(ukf.Sigma - C).max() < 0.06 * np.abs(C).max()


def test_prediction_from_a_wide_prior_matches_monte_carlo():
    """No closed form: 400 000 samples; tolerance 5 standard errors plus the UT remainder (1e-3)."""
    mu, u = np.array([0.5, -0.2, 0.3]), np.array([1.0, 0.2])
    ukf = LectureUKF(mu, SIGMA, R, Q)
    ukf.predict(u)
    rng = np.random.default_rng(11)
    p = rng.multivariate_normal(mu, SIGMA, 400_000, method="cholesky")
    c = rng.multivariate_normal(np.zeros(2), R, 400_000, method="cholesky")
    h = p[:, 2] + u[1] + c[:, 1]
    x = np.column_stack([p[:, 0] + (u[0] + c[:, 0]) * np.cos(h), p[:, 1] + (u[0] + c[:, 0]) * np.sin(h), h])
    se = x.std(axis=0) / np.sqrt(len(x))
    assert np.all(np.abs(ukf.mu - x.mean(axis=0)) < 5 * se + 1e-3)
    assert np.allclose(ukf.Sigma, np.cov(x.T), atol=2e-3)


def plain_unscented_update(mu, P, z, landmarks):
    """Sigma points by hand (n = 3, lambda = 0), readings through h, the Kalman update by statistics."""
    L = np.linalg.cholesky(3 * P)
    pts = [mu] + [mu + L[:, k] for k in range(3)] + [mu - L[:, k] for k in range(3)]
    w = np.array([0] + [1 / 6] * 6)
    wc = np.array([2] + [1 / 6] * 6)
    Z = np.array([np.concatenate([plain_h(p, m) for m in landmarks]) for p in pts])
    zm = w @ Z
    zm[1::2] = np.arctan2(w @ np.sin(Z[:, 1::2]), w @ np.cos(Z[:, 1::2]))
    dZ = Z - zm
    dZ[:, 1::2] = wrap(dZ[:, 1::2])
    xm = w @ np.array(pts)
    dX = np.array(pts) - xm
    S = (wc[:, None] * dZ).T @ dZ + np.kron(np.eye(len(landmarks)), Q)
    Pxz = (wc[:, None] * dX).T @ dZ
    K = Pxz @ np.linalg.inv(S)
    y = z.ravel() - zm
    y[1::2] = wrap(y[1::2])
    new = xm + K @ y
    new[2] = wrap(new[2])
    return new, P - K @ S @ K.T


@pytest.mark.parametrize("mode", ["landmark", "batch"])
def test_update_equals_a_plain_unscented_update(mode):
    mu = np.array([0.3, -0.2, 0.4])
    truth = mu + np.array([0.1, -0.15, 0.05])
    z = np.array([plain_h(truth, m) for m in LANDMARKS])
    ukf = LectureUKF(mu, SIGMA, R, Q)
    if mode == "batch":
        ukf.update_batch(z, LANDMARKS)
        want_mu, want_P = plain_unscented_update(mu, SIGMA, z, LANDMARKS)
    else:
        ukf.update_landmark(z[0], LANDMARKS[0])
        want_mu, want_P = plain_unscented_update(mu, SIGMA, z[:1], LANDMARKS[:1])
    assert np.allclose(ukf.mu, want_mu, atol=1e-10)
    assert np.allclose(ukf.Sigma, want_P, atol=1e-10)
    assert np.allclose(ukf.innovation, ukf.z - ukf.z_hat, atol=1e-12)  # no bearing near +-pi here


def test_zero_initial_covariance_runs_the_worked_example():
    """Sigma_0 = 0 (the worked example): Cholesky of blockdiag(0, R) would fail; the result is finite
    and close to the exact posterior (importance sampling written here, 200 000 samples)."""
    landmarks = LANDMARKS
    z = np.array([[6.43, 0.97], [7.91, -0.65 + np.pi], [7.73, 0.77 - np.pi], [6.33, -0.77]])
    Qw, Rw = np.diag([0.001, 0.001]), np.diag([0.01, 0.01])
    ukf = LectureUKF(np.zeros(3), np.zeros((3, 3)), Rw, Qw)
    ukf.predict([1.0, 0.0])
    ukf.update_batch(z, landmarks)
    assert np.all(np.isfinite(ukf.Sigma)) and np.linalg.eigvalsh(ukf.Sigma)[0] > -1e-12
    rng = np.random.default_rng(5)
    c = rng.multivariate_normal(np.zeros(2), Rw, 200_000, method="cholesky")
    poses = np.column_stack([(1 + c[:, 0]) * np.cos(c[:, 1]), (1 + c[:, 0]) * np.sin(c[:, 1]), c[:, 1]])
    dx = landmarks[None, :, 0] - poses[:, 0, None]
    dy = landmarks[None, :, 1] - poses[:, 1, None]
    yr = z[None, :, 0] - np.hypot(dx, dy)
    yb = wrap(z[None, :, 1] - wrap(np.arctan2(dy, dx) - poses[:, 2, None]))
    logw = -0.5 * ((yr ** 2 + yb ** 2) / 0.001).sum(axis=1)
    w = np.exp(logw - logw.max())
    w /= w.sum()
    exact = w @ poses
    std = np.sqrt(np.diag(ukf.Sigma))
    assert np.all(np.abs(ukf.mu - exact) < 0.2 * std)


def test_heading_mean_is_taken_on_the_circle():
    ukf = LectureUKF([0, 0, np.pi - 0.01], np.zeros((3, 3)), np.diag([0.0, 0.04]), Q)
    ukf.predict([1.0, 0.0])
    assert abs(wrap(ukf.mu[2] - (np.pi - 0.01))) < 1e-3  # an arithmetic mean would land near 0


def state_bytes(f):
    return {k: (v.tobytes() if isinstance(v, np.ndarray) else repr(v)) for k, v in vars(f).items()
            if not callable(v) and k != "points_fn" and k != "points_aug"}


@pytest.mark.parametrize("call", [
    lambda f: f.predict([1.0, np.nan]),
    lambda f: f.predict([1.0]),
    lambda f: f.predict([1e308, 0.0]),  # finite input, overflowing prediction
    lambda f: f.update_landmark([-1.0, 0.0], LANDMARKS[0]),
    lambda f: f.update_landmark([1.0, 0.0], f.mu[:2]),
    lambda f: f.update_batch(np.ones((2, 2)), LANDMARKS),
    lambda f: f.update_batch(np.zeros((0, 2)), np.zeros((0, 2))),
    lambda f: f.update_batch([[1.0, 0.0], [np.inf, 0.0]], LANDMARKS[:2]),
])
def test_refused_calls_leave_the_state_bit_identical(call):
    ukf = LectureUKF([0.1, 0.2, 0.3], SIGMA, R, Q)
    ukf.predict([1.0, 0.1])
    before = state_bytes(ukf)
    with pytest.raises(ValueError):
        call(ukf)
    assert state_bytes(ukf) == before


def test_a_singular_S_is_refused_and_undone():
    ukf = LectureUKF(np.zeros(3), np.zeros((3, 3)), R, np.zeros((2, 2)))
    before = state_bytes(ukf)
    with pytest.raises(ValueError, match="undone"):
        ukf.update_landmark([5.0, 0.0], [5.0, 0.0])
    assert state_bytes(ukf) == before


@pytest.mark.parametrize("kw", [{"mu0": [0, 0]}, {"Sigma0": -np.eye(3)}, {"control_cov": [[1, 2], [0, 1]]},
                                {"measurement_cov": np.full((2, 2), np.nan)}, {"alpha": 0.0}, {"kappa": -3.0}])
def test_bad_construction_names_the_argument(kw):
    args = {"mu0": np.zeros(3), "Sigma0": np.eye(3), "control_cov": R, "measurement_cov": Q, **kw}
    with pytest.raises(ValueError, match=next(iter(kw))):
        LectureUKF(**args)
