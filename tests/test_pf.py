"""LecturePF against filterpy's resampler, exact moments, and an importance-sampling posterior
written here, with tolerances from the Monte Carlo standard error."""
import copy

import numpy as np
import pytest
from filterpy.monte_carlo import systematic_resample as filterpy_systematic

from ekfteach import LecturePF
from ekfteach.core.particle import effective_sample_size, systematic_resample

R = np.diag([0.01, 0.0025])
Q = np.diag([0.01, 0.0025])
LANDMARKS = np.array([[5.0, 5.0], [-5.0, 5.0], [-5.0, -5.0], [5.0, -5.0]])
SIGMA = np.diag([0.04, 0.03, 0.01])


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


class FixedOffset:
    def __init__(self, value):
        self.value = value

    def random(self):
        return self.value


def test_systematic_resample_picks_filterpys_indices_for_the_same_offset():
    w = np.random.default_rng(3).random(200) ** 4
    w /= w.sum()
    state = np.random.get_state()
    try:
        np.random.seed(42)
        want = filterpy_systematic(w)
        np.random.seed(42)
        offset = np.random.random()
    finally:
        np.random.set_state(state)
    assert np.array_equal(systematic_resample(w, FixedOffset(offset)), want)


def test_ess_of_equal_and_of_one_hot_weights():
    assert effective_sample_size(np.full(10, 0.1)) == pytest.approx(10)
    assert effective_sample_size(np.eye(10)[3]) == pytest.approx(1)


def test_zero_initial_covariance_puts_every_particle_at_mu0():
    pf = LecturePF([1.0, 2.0, 0.5], np.zeros((3, 3)), R, Q, n_particles=50, seed=0)
    assert np.array_equal(pf.particles, np.tile([1.0, 2.0, 0.5], (50, 1)))
    assert np.allclose(pf.Sigma, 0.0, atol=1e-20)  # weighted sums of equal values: round-off only


def test_prediction_mean_matches_the_exact_mean_of_the_curved_motion():
    """From an exact start E[x] = T exp(-s^2 / 2) (c_T, c_phi independent); 4 standard errors."""
    s = 0.5
    pf = LecturePF(np.zeros(3), np.zeros((3, 3)), np.diag([0.01, s * s]), Q, n_particles=20000, seed=1)
    pf.predict([1.0, 0.0])
    se = pf.particles.std(axis=0) / np.sqrt(pf.n_particles)
    assert abs(pf.mu[0] - np.exp(-s * s / 2)) < 4 * se[0]
    assert abs(pf.mu[1]) < 4 * se[1]
    assert abs(pf.Sigma[2, 2] - s * s) < 4 * s * s * np.sqrt(2 / pf.n_particles)


def importance_posterior(mu, Sigma, z, landmarks, Q, n, seed):
    """Exact posterior mean by prior samples weighted by the likelihood, with its standard error."""
    p = np.random.default_rng(seed).multivariate_normal(mu, Sigma, n, method="cholesky")
    dx = landmarks[None, :, 0] - p[:, 0, None]
    dy = landmarks[None, :, 1] - p[:, 1, None]
    yr = z[None, :, 0] - np.hypot(dx, dy)
    yb = wrap(z[None, :, 1] - (np.arctan2(dy, dx) - p[:, 2, None]))
    logw = -0.5 * (yr ** 2 / Q[0, 0] + yb ** 2 / Q[1, 1]).sum(axis=1)
    w = np.exp(logw - logw.max())
    w /= w.sum()
    mean = w @ p
    return mean, np.sqrt(((w[:, None] * (p - mean)) ** 2).sum(axis=0))


def test_update_mean_matches_importance_sampling_within_its_standard_error():
    mu = np.array([0.2, -0.1, 0.1])
    z = np.array([[7.0, 0.72]])
    Qw = np.diag([0.09, 0.01])  # wide enough that the weights stay spread (no resample)
    pf = LecturePF(mu, SIGMA, R, Qw, n_particles=20000, seed=2)
    pf.update_landmark(z[0], LANDMARKS[0])
    exact, se_exact = importance_posterior(mu, SIGMA, z, LANDMARKS[:1], Qw, 400_000, seed=9)
    assert pf.n_resampled == 0  # the weighted mean of all particles is an importance estimate itself
    w, p = pf.weights, pf.particles
    se_pf = np.sqrt(((w[:, None] * (p - pf.mu)) ** 2).sum(axis=0))
    assert np.all(np.abs(pf.mu - exact) < 4 * np.hypot(se_pf, se_exact))


def test_a_landmark_straight_behind_weighs_particles_across_the_bearing_cut():
    """Predicted bearings straddle +-pi: every particle's innovation must be wrapped, not every other row's."""
    mu = np.array([0.0, 0.0, 0.0])
    Sigma = np.diag([0.01, 0.01, 0.04])
    m = np.array([[-5.0, 0.0]])
    z = np.array([[5.0, -np.pi + 0.02]])
    Qw = np.diag([0.09, 0.04])
    pf = LecturePF(mu, Sigma, R, Qw, n_particles=20000, seed=4)
    pf_prior = copy.deepcopy(pf)
    pf.update_landmark(z[0], m[0])
    exact, se_exact = importance_posterior(mu, Sigma, z, m, Qw, 400_000, seed=8)
    assert pf.n_resampled == 0
    w, p = pf.weights, pf.particles
    se_pf = np.sqrt(((w[:, None] * (p - pf.mu)) ** 2).sum(axis=0))
    assert np.all(np.abs(pf.mu - exact) < 4 * np.hypot(se_pf, se_exact))
    # S of the update: the prior particles' predicted bearings, spread measured on the circle, plus Q
    prior = pf_prior.particles
    bearing = np.arctan2(m[0, 1] - prior[:, 1], m[0, 0] - prior[:, 0]) - prior[:, 2]
    mean = np.arctan2(np.mean(np.sin(bearing)), np.mean(np.cos(bearing)))  # equal prior weights
    assert pf.z_hat[1] == pytest.approx(wrap(mean), abs=1e-12)
    assert pf.S[1, 1] == pytest.approx(np.mean(wrap(bearing - mean) ** 2) + Qw[1, 1], rel=1e-9)


def test_a_sharp_reading_resamples_and_resets_the_weights():
    pf = LecturePF(np.zeros(3), SIGMA, R, np.diag([1e-4, 1e-4]), n_particles=500, seed=3)
    pf.update_batch([[7.0, 0.8], [7.1, 2.4]], LANDMARKS[:2])
    assert pf.n_resampled == 1
    assert np.array_equal(pf.weights, np.full(500, 1 / 500))


def test_the_same_seed_gives_the_same_run_and_another_seed_another():
    def run(seed):
        pf = LecturePF(np.zeros(3), SIGMA, R, Q, n_particles=300, seed=seed)
        pf.predict([1.0, 0.1])
        pf.update_landmark([6.3, 0.8], LANDMARKS[0])
        return pf.mu
    assert np.array_equal(run(4), run(4))
    assert not np.array_equal(run(4), run(5))


def test_nis_statistics_are_the_particles_predicted_reading():
    pf = LecturePF(np.zeros(3), SIGMA, R, Q, n_particles=400, seed=6)
    h = np.column_stack([np.hypot(*(LANDMARKS[0][:, None] - pf.particles[:, :2].T)),
                         wrap(np.arctan2(LANDMARKS[0][1] - pf.particles[:, 1],
                                         LANDMARKS[0][0] - pf.particles[:, 0]) - pf.particles[:, 2])])
    pf.update_landmark([7.0, 0.7], LANDMARKS[0])
    # equal prior weights: range mean arithmetic, bearing mean on the circle
    assert np.allclose(pf.z_hat, [h[:, 0].mean(), np.arctan2(np.sin(h[:, 1]).mean(), np.cos(h[:, 1]).mean())])
    h[:, 1] = pf.z_hat[1] + wrap(h[:, 1] - pf.z_hat[1])
    d = h - pf.z_hat
    assert np.allclose(pf.S, d.T @ d / len(d) + Q, atol=1e-12)


def state_bytes(f):
    out = {k: (v.tobytes() if isinstance(v, np.ndarray) else repr(v)) for k, v in vars(f).items() if k != "rng"}
    out["rng"] = repr(f.rng.bit_generator.state)
    return out


@pytest.mark.parametrize("call", [
    lambda f: f.predict([1.0, np.nan]),
    lambda f: f.update_landmark([-1.0, 0.0], LANDMARKS[0]),
    lambda f: f.update_landmark([1.0, 0.0], f.mu[:2]),
    lambda f: f.update_batch(np.ones((3, 2)), LANDMARKS),
    lambda f: f.update_batch([[1.0, 0.0], [np.nan, 0.0]], LANDMARKS[:2]),
    lambda f: f.update_batch(np.zeros((0, 2)), np.zeros((0, 2))),
])
def test_refused_calls_leave_the_state_and_the_generator_bit_identical(call):
    pf = LecturePF([0.1, 0.2, 0.3], SIGMA, R, np.diag([1e-6, 1e-6]), n_particles=100, seed=7)
    pf.predict([1.0, 0.1])
    before = state_bytes(pf)
    with pytest.raises(ValueError):
        call(pf)
    assert state_bytes(pf) == before


@pytest.mark.parametrize("kw", [{"n_particles": 1}, {"n_particles": 2.5}, {"measurement_cov": np.zeros((2, 2))},
                                {"Sigma0": np.ones((3, 3)) - 2 * np.eye(3)}, {"mu0": [0, np.inf, 0]}])
def test_bad_construction_names_the_argument(kw):
    args = {"mu0": np.zeros(3), "Sigma0": SIGMA, "control_cov": R, "measurement_cov": Q, **kw}
    with pytest.raises(ValueError, match=next(iter(kw))):
        LecturePF(**args)
