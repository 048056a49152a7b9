"""LectureEKF against a plain-numpy Algorithm 1 written here, and its behaviour on bad input."""
import numpy as np
import pytest

from ekfteach import LectureEKF
from ekfteach.studies.linearisation import incremental_at_fixed_point

R = np.diag([0.01, 0.0025])  # lecture's control covariance
Q = np.diag([0.01, 0.0004])  # lecture's measurement covariance
LANDMARKS = np.array([[5.0, 5.0], [-5.0, 5.0], [-5.0, -5.0], [5.0, -5.0], [0.0, 8.0]])
SEED = 7


# ---- Algorithm 1 in plain numpy, independent of ekfteach ----------------------------------------
def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def plain_predict(mu, Sigma, u):
    T, phi = u
    a = mu[2] + phi
    mu_hat = mu + np.array([T * np.cos(a), T * np.sin(a), phi])
    mu_hat[2] = wrap(mu_hat[2])
    F = np.array([[1, 0, -T * np.sin(a)], [0, 1, T * np.cos(a)], [0, 0, 1]])
    G = np.array([[np.cos(a), -T * np.sin(a)], [np.sin(a), T * np.cos(a)], [0, 1]])
    return mu_hat, F @ Sigma @ F.T + G @ R @ G.T


def plain_h_and_H(mu, m):
    dx, dy = m[0] - mu[0], m[1] - mu[1]
    q = dx * dx + dy * dy
    z_hat = np.array([np.sqrt(q), wrap(np.arctan2(dy, dx) - mu[2])])
    H = np.array([[-dx / np.sqrt(q), -dy / np.sqrt(q), 0], [dy / q, -dx / q, -1]])
    return z_hat, H


def plain_update(mu, Sigma, z, landmarks):
    """Steps 8-15 for the readings z (N, 2) at once; N = 1 is the incremental update."""
    pairs = [plain_h_and_H(mu, m) for m in landmarks]
    z_hat = np.concatenate([p[0] for p in pairs])
    H = np.vstack([p[1] for p in pairs])
    Qn = np.kron(np.eye(len(landmarks)), Q)
    K = Sigma @ H.T @ np.linalg.inv(H @ Sigma @ H.T + Qn)
    y = z.ravel() - z_hat
    y[1::2] = wrap(y[1::2])
    mu = mu + K @ y
    mu[2] = wrap(mu[2])
    return mu, (np.eye(3) - K @ H) @ Sigma


def simulate(n_steps, seed):
    """True poses and readings of every landmark, from noisy controls and noisy readings."""
    rng = np.random.default_rng(seed)
    truth, out = np.zeros(3), []
    for k in range(n_steps):
        u = np.array([0.5, 0.3 * np.sin(0.2 * k)])
        truth, _ = plain_predict(truth, np.zeros((3, 3)), u + rng.multivariate_normal(np.zeros(2), R))
        z = np.array([plain_h_and_H(truth, m)[0] for m in LANDMARKS])
        z = z + rng.multivariate_normal(np.zeros(2), Q, size=len(LANDMARKS))
        z[:, 1] = wrap(z[:, 1])
        out.append((u, z))
    return out


def new_filter():
    return LectureEKF(np.zeros(3), np.diag([0.01, 0.01, 0.001]), R, Q)


# ---- agreement with plain numpy --------------------------------------------------------------------
@pytest.mark.parametrize("mode", ["incremental", "batch"])
def test_matches_plain_numpy_over_a_run(mode):
    ekf = new_filter()
    mu, Sigma = np.zeros(3), np.diag([0.01, 0.01, 0.001])
    for u, z in simulate(60, SEED):
        ekf.predict(u)
        mu, Sigma = plain_predict(mu, Sigma, u)
        np.testing.assert_allclose(ekf.mu, mu, atol=1e-9, rtol=0)
        np.testing.assert_allclose(ekf.Sigma_hat, Sigma, atol=1e-9, rtol=0)
        if mode == "batch":
            ekf.update_batch(z, LANDMARKS)
            mu, Sigma = plain_update(mu, Sigma, z, LANDMARKS)
        else:
            for z_i, m in zip(z, LANDMARKS):
                ekf.update_landmark(z_i, m)
                mu, Sigma = plain_update(mu, Sigma, z_i[None], m[None])
        np.testing.assert_allclose(ekf.mu, mu, atol=1e-9, rtol=0)
        np.testing.assert_allclose(ekf.Sigma, Sigma, atol=1e-9, rtol=0)
    assert abs(ekf.mu[2]) <= np.pi


def test_intermediate_quantities_are_exposed():
    ekf = new_filter()
    u, z = simulate(1, SEED)[0]
    mu0, Sigma0 = ekf.mu, ekf.Sigma
    ekf.predict(u)
    mu_hat, Sigma_hat = plain_predict(mu0, Sigma0, u)
    a = u[1]
    np.testing.assert_allclose(ekf.G, [[np.cos(a), -u[0] * np.sin(a)], [np.sin(a), u[0] * np.cos(a)], [0, 1]])
    np.testing.assert_allclose(ekf.Sigma_hat, Sigma_hat, atol=1e-15)
    # filterpy's Q is the process noise G R G^T; its R is the lecture's Q
    np.testing.assert_allclose(ekf.Q, ekf.G @ R @ ekf.G.T)
    np.testing.assert_array_equal(ekf.R, Q)
    ekf.update_batch(z, LANDMARKS)
    n = len(LANDMARKS)
    assert ekf.H.shape == (2 * n, 3) and ekf.S.shape == (2 * n, 2 * n) and ekf.K.shape == (3, 2 * n)
    assert ekf.z_hat.shape == (2 * n,) and ekf.innovation.shape == (2 * n,)
    z_hat = np.concatenate([plain_h_and_H(mu_hat, m)[0] for m in LANDMARKS])
    np.testing.assert_allclose(ekf.z_hat, z_hat, atol=1e-12)
    np.testing.assert_allclose(ekf.innovation, wrap(z.ravel() - z_hat), atol=1e-12)
    np.testing.assert_allclose(ekf.S, ekf.H @ Sigma_hat @ ekf.H.T + np.kron(np.eye(n), Q), atol=1e-12)


def test_bearing_innovation_is_wrapped_near_pi():
    # landmark straight behind: expected bearing just under +pi, reading just over -pi
    ekf = LectureEKF([0, 0, 0], np.diag([0.01, 0.01, 0.01]), R, Q)
    ekf.update_landmark([5.0, -np.pi + 0.01], [-5.0, -0.02])
    assert abs(ekf.innovation[1]) < 0.1
    assert np.all(np.abs(ekf.mu) < 0.1)


def test_stacked_innovations_wrap_every_rows_bearings_and_no_range():
    """A (K, 2N) stack (one predicted reading per particle or sample) is wrapped row by row."""
    from ekfteach.core.filter import bearing_residual

    rng = np.random.default_rng(5)
    z = np.column_stack([rng.uniform(4, 6, 7), np.full(7, -np.pi + 0.01), rng.uniform(4, 6, 7), rng.uniform(-3, 3, 7)])
    z_hat = np.column_stack([z[:, 0] + 0.2, np.full(7, np.pi - 0.01), z[:, 2] - 3.5, rng.uniform(-3, 3, 7)])
    y = bearing_residual(z, z_hat)
    for k in range(7):
        plain = z[k] - z_hat[k]
        plain[1::2] = wrap(plain[1::2])
        np.testing.assert_allclose(y[k], plain, atol=1e-12)
    np.testing.assert_allclose(y[:, 1], 0.02, atol=1e-12)  # across the cut: -2 pi + 0.02, wrapped
    np.testing.assert_allclose(y[:, 2], 3.5, atol=1e-12)  # a range difference above pi is not an angle


# ---- batch against incremental ---------------------------------------------------------------------
def test_batch_equals_incremental_at_one_linearisation_point():
    rng = np.random.default_rng(SEED)
    for _ in range(20):
        mu_hat = np.array([rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-np.pi, np.pi)])
        A = rng.normal(size=(3, 3)) * 0.1
        Sigma_hat = A @ A.T + 1e-4 * np.eye(3)
        z = np.array([plain_h_and_H(mu_hat, m)[0] for m in LANDMARKS]) + rng.normal(0, 0.05, (len(LANDMARKS), 2))
        ekf = LectureEKF(mu_hat, Sigma_hat, R, Q)
        ekf.update_batch(z, LANDMARKS)
        last = incremental_at_fixed_point(mu_hat, Sigma_hat, z, LANDMARKS, Q)[-1]
        np.testing.assert_allclose(last["mu"], ekf.mu, atol=1e-12, rtol=0)
        np.testing.assert_allclose(last["Sigma"], ekf.Sigma, atol=1e-12, rtol=0)


# ---- covariance stays a covariance -------------------------------------------------------------------
def test_covariance_stays_symmetric_psd_over_10000_steps():
    rng = np.random.default_rng(SEED)
    ekf = new_filter()
    truth = np.zeros(3)
    worst_asym, worst_eig = 0.0, np.inf
    control_noise = rng.multivariate_normal(np.zeros(2), R, 10_000)  # all draws at once: one factorisation
    reading_noise = rng.multivariate_normal(np.zeros(2), Q, 10_000)
    for k in range(10_000):
        u = np.array([0.3, 0.05])  # a circle of radius 6 through the landmark field
        truth, _ = plain_predict(truth, np.zeros((3, 3)), u + control_noise[k])
        ekf.predict(u)
        # one landmark in turn, so the filter sees only part of the state each step
        m = LANDMARKS[k % len(LANDMARKS)]
        z = plain_h_and_H(truth, m)[0] + reading_noise[k]
        ekf.update_landmark(z, m)
        S = ekf.Sigma
        worst_asym = max(worst_asym, np.max(np.abs(S - S.T)))
        worst_eig = min(worst_eig, np.min(np.linalg.eigvalsh(S)))
    assert worst_asym < 1e-12
    assert worst_eig > -1e-12


# ---- bad input -------------------------------------------------------------------------------------
def primed_filter():
    ekf = new_filter()
    ekf.predict([1.0, 0.1])
    return ekf


BAD_CALLS = {
    "u wrong shape": lambda f: f.predict([1.0]),
    "u NaN": lambda f: f.predict([np.nan, 0]),
    "u inf": lambda f: f.predict([1, np.inf]),
    "z_i wrong shape": lambda f: f.update_landmark([1, 2, 3], [5, 5]),
    "z_i NaN": lambda f: f.update_landmark([np.nan, 0], [5, 5]),
    "z_i negative range": lambda f: f.update_landmark([-1, 0], [5, 5]),
    "landmark wrong shape": lambda f: f.update_landmark([1, 0], [5, 5, 5]),
    "landmark inf": lambda f: f.update_landmark([1, 0], [np.inf, 5]),
    "landmark at robot": lambda f: f.update_landmark([1, 0], f.mu[:2]),
    "batch count mismatch": lambda f: f.update_batch(np.ones((3, 2)), LANDMARKS[:2]),
    "batch z 1-D": lambda f: f.update_batch(np.ones(4), LANDMARKS[:2]),
    "batch empty": lambda f: f.update_batch(np.ones((0, 2)), np.ones((0, 2))),
    "batch landmark at robot": lambda f: f.update_batch(np.ones((2, 2)), np.vstack([LANDMARKS[0], f.mu[:2]])),
    "batch negative range": lambda f: f.update_batch([[1, 0], [-2, 0]], LANDMARKS[:2]),
    "batch NaN": lambda f: f.update_batch([[1, 0], [np.nan, 0]], LANDMARKS[:2]),
}


@pytest.mark.parametrize("case", sorted(BAD_CALLS))
def test_bad_input_raises_and_leaves_state(case):
    ekf = primed_filter()
    before = {k: np.array(getattr(ekf, k), copy=True) for k in ("x", "P", "P_prior", "K", "S", "y")}
    with pytest.raises(ValueError):
        BAD_CALLS[case](ekf)
    for k, v in before.items():
        np.testing.assert_array_equal(getattr(ekf, k), v, err_msg=k)


@pytest.mark.parametrize("kwargs, word", [
    ({"mu0": [0, 0]}, "mu0"),
    ({"mu0": [0, np.nan, 0]}, "mu0"),
    ({"Sigma0": np.ones((3, 2))}, "Sigma0"),
    ({"Sigma0": [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]}, "symmetric"),
    ({"Sigma0": np.diag([1, -1, 1])}, "positive semi-definite"),
    ({"control_cov": np.diag([0.01, -0.01])}, "control_cov"),
    ({"measurement_cov": np.eye(3)}, "measurement_cov"),
    ({"measurement_cov": [[1, np.inf], [np.inf, 1]]}, "measurement_cov"),
])
def test_constructor_rejects_bad_arguments(kwargs, word):
    args = {"mu0": np.zeros(3), "Sigma0": np.eye(3), "control_cov": R, "measurement_cov": Q}
    args.update(kwargs)
    with pytest.raises(ValueError, match=word):
        LectureEKF(**args)


def test_singular_innovation_covariance_is_rejected_and_state_kept():
    ekf = LectureEKF(np.zeros(3), np.zeros((3, 3)), R, np.zeros((2, 2)))
    with pytest.raises(ValueError, match="singular"):
        ekf.update_landmark([5, 0], [5, 0])
    np.testing.assert_array_equal(ekf.x, np.zeros((3, 1)))
    np.testing.assert_array_equal(ekf.P, np.zeros((3, 3)))


# ---- the lean kernel is filterpy's update --------------------------------------------------------
def test_update_equals_filterpys_own_extended_kalman_filter_update():
    """LectureEKF's private kernel against filterpy's ExtendedKalmanFilter.update itself, random cases."""
    from filterpy.kalman import ExtendedKalmanFilter

    rng = np.random.default_rng(SEED + 3)
    for case in range(40):
        n = 1 + case % 5
        mu = np.array([rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-np.pi, np.pi)])
        A = rng.normal(size=(3, 3)) * rng.uniform(0.01, 1)
        Sigma = A @ A.T + 1e-6 * np.eye(3)
        landmarks = LANDMARKS[rng.permutation(len(LANDMARKS))[:n]]
        z = np.array([plain_h_and_H(mu, m)[0] for m in landmarks]) + rng.normal(0, 0.1, (n, 2))
        z[:, 0] = np.abs(z[:, 0])
        ref = ExtendedKalmanFilter(dim_x=3, dim_z=2 * n)
        ref.x, ref.P, ref.R = mu.reshape(3, 1).copy(), Sigma.copy(), np.kron(np.eye(n), Q)
        ref.update(z.reshape(-1, 1),
                   HJacobian=lambda x: np.vstack([plain_h_and_H(x[:, 0], m)[1] for m in landmarks]),
                   Hx=lambda x: np.concatenate([plain_h_and_H(x[:, 0], m)[0] for m in landmarks]).reshape(-1, 1),
                   residual=lambda a, b: np.where(np.arange(2 * n)[:, None] % 2 == 1, wrap(a - b), a - b))
        ekf = LectureEKF(mu, Sigma, R, Q)
        if n == 1:
            ekf.update_landmark(z[0], landmarks[0])
        else:
            ekf.update_batch(z, landmarks)
        x_ref = ref.x.copy()
        x_ref[2, 0] = wrap(x_ref[2, 0])
        for name, mine, theirs in [("x", ekf.x, x_ref), ("P", ekf.P, ref.P), ("S", ekf.S, ref.S),
                                   ("SI", ekf.SI, ref.SI), ("K", ekf.K, ref.K), ("y", ekf.y, ref.y),
                                   ("z", ekf.z, ref.z), ("P_post", ekf.P_post, ref.P_post)]:
            # the same arithmetic up to the inverse's round-off, relative to each matrix's own size
            np.testing.assert_allclose(mine, theirs, rtol=0, atol=1e-9 * np.abs(theirs).max(), err_msg=f"case {case}: {name}")


# ---- refusals never change state -----------------------------------------------------------------
def state_of(ekf):
    """Every attribute, deep-copied: bit-identity of the whole instance."""
    import copy
    return copy.deepcopy(ekf.__dict__)


def assert_same_state(ekf, before):
    after = ekf.__dict__
    assert set(after) == set(before)
    for k, v in before.items():
        if isinstance(v, np.ndarray):
            assert after[k].dtype == v.dtype and after[k].tobytes() == v.tobytes(), k
        else:
            assert after[k] == v or (after[k] is None and v is None), k


@pytest.mark.parametrize("call", [
    lambda f: f.predict([1e300, 0]),                      # G R G^T overflows
    lambda f: f.predict([1e308, 0]),                      # motion overflows
    lambda f: f.predict([1 + 2j, 0]), lambda f: f.predict(["1", "0"]), lambda f: f.predict([True, False]),
    lambda f: f.predict(np.array([1, 0], dtype=object)), lambda f: f.predict([10 ** 400, 0]),
    lambda f: f.update_landmark([1 + 0j, 0], [5, 5]), lambda f: f.update_landmark(["5", "0"], [5, 5]),
    lambda f: f.update_landmark([5, 0], [True, True]), lambda f: f.update_landmark([5, 0], None),
    lambda f: f.update_batch([[1, 0]], [[5 + 1j, 5]]), lambda f: f.update_batch("ab", LANDMARKS[:1]),
])
def test_refused_calls_leave_every_attribute_bit_identical(call):
    ekf = primed_filter()
    ekf.update_landmark([6.5, 0.7], LANDMARKS[0])
    before = state_of(ekf)
    with pytest.raises(ValueError):
        call(ekf)
    assert_same_state(ekf, before)


def test_predict_after_a_refused_overflow_still_works():
    ekf = primed_filter()
    with pytest.raises(ValueError, match="overflow"):
        ekf.predict([1e300, 0])
    assert np.isfinite(ekf.P).all()
    ekf.update_landmark([6.5, 0.7], LANDMARKS[0])  # no scipy error from an inf left in P
    assert np.isfinite(ekf.P).all()


@pytest.mark.parametrize("exc", [RuntimeError("boom"), KeyboardInterrupt(), np.linalg.LinAlgError("x")])
def test_any_exception_inside_predict_restores_every_attribute(monkeypatch, exc):
    import ekfteach.core.filter as filt
    ekf = primed_filter()
    ekf.update_landmark([6.5, 0.7], LANDMARKS[0])
    before = state_of(ekf)

    def explode(mu, u):
        raise exc
    monkeypatch.setattr(filt, "_motion", explode)  # raises after F, G and Q were computed
    with pytest.raises(type(exc)):
        ekf.predict([1, 0.1])
    assert_same_state(ekf, before)


CALLS = {
    "predict": lambda f: f.predict([1.0, 0.2]),
    "update_landmark": lambda f: f.update_landmark([6.5, 0.7], LANDMARKS[0]),
    "update_batch": lambda f: f.update_batch([[6.5, 0.7], [7.5, 2.0]], LANDMARKS[:2]),
}


@pytest.mark.parametrize("exc", [RuntimeError("boom"), KeyboardInterrupt()])
@pytest.mark.parametrize("call", sorted(CALLS))
@pytest.mark.parametrize("nth", [1, 3, 5])
def test_an_exception_while_assigning_restores_every_attribute(monkeypatch, exc, call, nth):
    """A Ctrl-C between two attribute assignments (the nth) still leaves the filter as it was."""
    ekf = primed_filter()
    before = state_of(ekf)
    calls = []
    original = LectureEKF.__setattr__

    def setattr_then_fail(self, name, value):
        calls.append(name)
        if len(calls) == nth:
            raise exc
        original(self, name, value)
    monkeypatch.setattr(LectureEKF, "__setattr__", setattr_then_fail)
    with pytest.raises(type(exc)):
        CALLS[call](ekf)
    monkeypatch.undo()
    assert len(calls) == nth
    assert_same_state(ekf, before)


def test_predict_equals_filterpys_own_predict():
    """predict's arithmetic against filterpy's ExtendedKalmanFilter.predict with the same F, Q and motion."""
    from filterpy.kalman import ExtendedKalmanFilter

    rng = np.random.default_rng(SEED + 4)
    for _ in range(30):
        mu = np.array([rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-np.pi, np.pi)])
        A = rng.normal(size=(3, 3)) * 0.2
        Sigma = A @ A.T
        u = np.array([rng.uniform(0, 2), rng.uniform(-1, 1)])
        ref = ExtendedKalmanFilter(dim_x=3, dim_z=2)
        ref.x, ref.P = mu.reshape(3, 1).copy(), Sigma.copy()
        mu_hat, _ = plain_predict(mu, np.zeros((3, 3)), u)
        ref.predict_x = lambda u: setattr(ref, "x", mu_hat.reshape(3, 1))
        a = mu[2] + u[1]
        ref.F = np.array([[1, 0, -u[0] * np.sin(a)], [0, 1, u[0] * np.cos(a)], [0, 0, 1]])
        G = np.array([[np.cos(a), -u[0] * np.sin(a)], [np.sin(a), u[0] * np.cos(a)], [0, 1]])
        ref.Q = G @ R @ G.T
        ref.predict(u)
        ekf = LectureEKF(mu, Sigma, R, Q)
        ekf.predict(u)
        for name in ("x", "P", "x_prior", "P_prior", "F", "Q"):
            np.testing.assert_allclose(getattr(ekf, name), getattr(ref, name), rtol=0, atol=1e-12, err_msg=name)


def test_update_whose_result_overflows_is_refused():
    ekf = LectureEKF([0, 0, 0], np.diag([1e300, 1e300, 1.0]), R, Q)
    before = state_of(ekf)
    with pytest.raises(ValueError, match="not be finite|singular"):
        ekf.update_batch([[1e300, 0], [1e300, 0]], [[1, 0], [-1, 0]])
    assert_same_state(ekf, before)


def test_large_but_finite_covariance_is_not_called_singular():
    # det(S) of a 1e200-scale S overflows a naive 2x2 inverse; the scaled one is exact
    ekf = LectureEKF([0, 0, 0], np.diag([1e200, 1e200, 1.0]), R, Q)
    ekf.update_landmark([5.0, 0.0], [5.0, 0.0])
    assert np.isfinite(ekf.P).all() and np.isfinite(ekf.mu).all()


# ---- covariance checks relative to the matrix's own scale ----------------------------------------
@pytest.mark.parametrize("Sigma0", [-1e-13 * np.eye(3), np.diag([-5e-13, -5e-13, -5e-13]),
                                    np.diag([1e-20, 1e-20, -1e-20]), np.diag([1.0, 1.0, -1e-6])])
def test_negative_covariances_are_refused_whatever_their_scale(Sigma0):
    with pytest.raises(ValueError, match="Sigma0 must be positive semi-definite"):
        LectureEKF(np.zeros(3), Sigma0, R, Q)


@pytest.mark.parametrize("name", ["control_cov", "measurement_cov"])
def test_tiny_negative_two_by_two_covariances_are_refused(name):
    args = {"mu0": np.zeros(3), "Sigma0": np.eye(3), "control_cov": R, "measurement_cov": Q}
    args[name] = np.diag([-5e-13, -5e-13])
    with pytest.raises(ValueError, match=f"{name} must be positive semi-definite"):
        LectureEKF(**args)


def test_round_off_and_zero_covariances_pass():
    # a 0.01-scale PSD matrix with an eigenvalue of -1e-18 from round-off
    V = np.linalg.qr(np.random.default_rng(SEED).normal(size=(3, 3)))[0]
    Sigma0 = V @ np.diag([0.01, 0.005, -1e-18]) @ V.T
    Sigma0 = (Sigma0 + Sigma0.T) / 2
    assert np.linalg.eigvalsh(Sigma0)[0] < 0
    LectureEKF(np.zeros(3), Sigma0, R, Q)
    LectureEKF(np.zeros(3), np.zeros((3, 3)), np.zeros((2, 2)), Q)  # the worked example starts from 0
