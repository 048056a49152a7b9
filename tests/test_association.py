"""Maximum-likelihood association and gating against Mahalanobis distances and chi-square
quantiles computed here, and LectureEKF.update_unassociated against labelled batch updates."""
import numpy as np
import pytest
from scipy.stats import chi2

from ekfteach import LectureEKF
from ekfteach.core.association import associate, gate_threshold

R = np.diag([0.01, 0.0025])
Q = np.diag([0.01, 0.0025])
LANDMARKS = np.array([[5.0, 5.0], [-5.0, 5.0], [-5.0, -5.0], [5.0, -5.0], [6.0, 4.2]])
MU = np.array([0.2, -0.1, 0.1])
SIGMA = np.array([[0.04, 0.01, 0.0], [0.01, 0.03, 0.005], [0.0, 0.005, 0.02]])


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def plain_stats(z, mu, Sigma, m):
    """Wrapped innovation, S, Mahalanobis d^2 and the Gaussian negative log-likelihood, by hand."""
    dx, dy = m[0] - mu[0], m[1] - mu[1]
    q = dx * dx + dy * dy
    H = np.array([[-dx / np.sqrt(q), -dy / np.sqrt(q), 0], [dy / q, -dx / q, -1]])
    y = np.array([z[0] - np.sqrt(q), wrap(z[1] - np.arctan2(dy, dx) + mu[2])])
    S = H @ Sigma @ H.T + Q
    d2 = y @ np.linalg.inv(S) @ y
    return y, S, d2, 0.5 * (d2 + np.log(np.linalg.det(2 * np.pi * S)))


def reading(pose, m):
    return np.array([np.hypot(m[0] - pose[0], m[1] - pose[1]), wrap(np.arctan2(m[1] - pose[1], m[0] - pose[0]) - pose[2])])


def test_gate_threshold_is_the_chi_square_quantile():
    for p in (0.5, 0.95, 0.99):
        assert gate_threshold(p) == pytest.approx(chi2.ppf(p, 2), rel=1e-12)


def test_each_reading_goes_to_its_most_likely_landmark_and_d2_is_mahalanobis():
    rng = np.random.default_rng(0)
    z = np.array([reading(MU + rng.normal(0, 0.1, 3), m) for m in LANDMARKS[[3, 0, 4, 1]]])
    index, d2 = associate(z, MU, SIGMA, LANDMARKS, Q, gate=0.999999)
    for i, z_i in enumerate(z):
        stats = [plain_stats(z_i, MU, SIGMA, m) for m in LANDMARKS]
        assert np.allclose(d2[i], [s[2] for s in stats], rtol=1e-9)
        gated = [k for k, s in enumerate(stats) if s[2] <= chi2.ppf(0.999999, 2)]
        assert index[i] == min(gated, key=lambda k: stats[k][3])


def test_with_equal_S_the_choice_is_the_nearest_in_mahalanobis_distance():
    # two landmarks mirrored about the robot's axis with a symmetric Sigma have equal det S
    lm = np.array([[4.0, 1.0], [4.0, -1.0]])
    Sigma = np.diag([0.05, 0.05, 0.01])
    z = reading([0.0, 0.1, 0.0], lm[0])
    index, d2 = associate(z[None], np.zeros(3), Sigma, lm, Q)
    d2_here = [plain_stats(z, np.zeros(3), Sigma, m)[2] for m in lm]
    assert index[0] == int(np.argmin(d2_here)) == 0


@pytest.mark.parametrize("gate", [0.9, 0.99])
def test_the_gate_boundary(gate):
    m = LANDMARKS[:1]
    z_hat = reading(MU, m[0])
    S = plain_stats(z_hat, MU, SIGMA, m[0])[1]
    L = np.linalg.cholesky(S)
    t = chi2.ppf(gate, 2)
    inside = z_hat + np.sqrt(t * (1 - 1e-6)) * L @ np.array([0.6, 0.8])
    outside = z_hat + np.sqrt(t * (1 + 1e-6)) * L @ np.array([0.6, 0.8])
    assert associate(inside[None], MU, SIGMA, m, Q, gate)[0][0] == 0
    assert associate(outside[None], MU, SIGMA, m, Q, gate)[0][0] == -1


def state_bytes(f):
    return {k: (v.tobytes() if isinstance(v, np.ndarray) else repr(v)) for k, v in vars(f).items()
            if not callable(v)}


def test_update_unassociated_equals_the_labelled_batch_update_without_the_clutter():
    truth = MU + np.array([0.05, -0.04, 0.02])
    labels = [2, 0, 3]
    z = np.array([reading(truth, LANDMARKS[k]) for k in labels] + [[3.0, 2.0]])  # last: clutter
    ekf = LectureEKF(MU, SIGMA, R, Q)
    index = ekf.update_unassociated(z, LANDMARKS)
    assert index.tolist() == labels + [-1]
    ref = LectureEKF(MU, SIGMA, R, Q)
    ref.update_batch(z[:3], LANDMARKS[labels])
    assert np.array_equal(ekf.mu, ref.mu) and np.array_equal(ekf.Sigma, ref.Sigma)


def test_a_call_with_every_reading_refused_changes_nothing():
    ekf = LectureEKF(MU, SIGMA, R, Q)
    ekf.predict([1.0, 0.0])
    before = state_bytes(ekf)
    index = ekf.update_unassociated([[3.0, 2.0], [20.0, -1.0]], LANDMARKS)
    assert index.tolist() == [-1, -1]
    after = state_bytes(ekf)
    assert {k: v for k, v in after.items() if not k.startswith("association")} == before


@pytest.mark.parametrize("args", [
    ([[1.0, 0.0]], LANDMARKS, 1.5),
    ([[1.0, 0.0]], LANDMARKS, 0.0),
    ([[np.nan, 0.0]], LANDMARKS, 0.99),
    ([[-1.0, 0.0]], LANDMARKS, 0.99),
    ([[1.0, 0.0, 0.0]], LANDMARKS, 0.99),
    ([[1.0, 0.0]], np.zeros((0, 2)), 0.99),
    ([[1.0, 0.0]], [[0.2, -0.1]], 0.99),  # a landmark at the robot
])
def test_bad_input_is_refused_and_leaves_the_state_bit_identical(args):
    ekf = LectureEKF(MU, SIGMA, R, Q)
    before = state_bytes(ekf)
    with pytest.raises(ValueError):
        ekf.update_unassociated(*args)
    assert state_bytes(ekf) == before
