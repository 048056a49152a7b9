"""``LecturePF``: the handout's robot and models with a particle filter.

Same interface as :class:`ekfteach.core.filter.LectureEKF` (and the same Q/R letters: see the mapping
table in :mod:`ekfteach.core.filter`'s docstring), plus ``n_particles`` and ``seed``. Nothing is
linearised: each particle moves under its own sampled control (step 2 with ``u + c``,
``c ~ N(0, R)``), each reading re-weights the particles by its likelihood ``N(z; h(pose), Q)``
(Probabilistic Robotics, Table 4.3 / 8.2), and the particles are resampled when the effective
sample size falls below half their number.

Resampling is filterpy's systematic scheme (``filterpy.monte_carlo.systematic_resample``) with one
change: filterpy draws its offset from numpy's global legacy generator, which no seed of ours
controls, so :func:`systematic_resample` takes the offset from the filter's own
``np.random.default_rng(seed)``. Given the same offset both pick the same indices
(``tests/test_pf.py``).

``mu`` is the weighted mean (heading on the circle), ``Sigma`` the weighted covariance (heading
differences wrapped). After each update ``z_hat`` and ``S`` are the particles' predicted reading and
its covariance plus Q, so NIS works as for the EKF.
"""
import numpy as np

from ekfteach.core.filter import bearing_residual
from ekfteach.core.models import wrap_angle
from ekfteach.core.updates import LandmarkUpdates, restore, snapshot
from ekfteach.core.validation import as_array, as_count, as_covariance
from ekfteach.studies.simulation import gaussian_draws
from ekfteach.core.vectorised import measure_poses, motion_poses, pose_mean, reading_mean, weighted_covariance


def systematic_resample(weights, rng):
    """Indices of a systematic resample of normalised ``weights``; one offset from ``rng``.

    filterpy's algorithm: N evenly spaced positions ``(offset + k) / N`` read off the cumulative
    weights.

    >>> systematic_resample(np.array([0.5, 0.0, 0.5, 0.0]), np.random.default_rng(0))
    array([0, 0, 2, 2])
    """
    N = len(weights)
    positions = (rng.random() + np.arange(N)) / N
    cumulative = np.cumsum(weights)
    cumulative[-1] = 1.0  # round-off must not leave a position past the end
    return np.searchsorted(cumulative, positions, side="right")


def effective_sample_size(weights):
    """``1 / sum w_k^2`` of normalised weights: N for equal weights, 1 when one particle has it all."""
    return 1.0 / float(weights @ weights)


#: More particles than this is a typo, not a lecture (10**7 particles hold 240 MB of poses alone).
MAX_PARTICLES = 10 ** 7


class LecturePF(LandmarkUpdates):
    """Particle-filter localization with a range-bearing sensor and known landmarks.

    Parameters
    ----------
    mu0 : array_like, shape (3,)
        Initial pose ``[x, y, theta]``.
    Sigma0 : array_like, shape (3, 3)
        Initial pose covariance, symmetric positive semi-definite (zero: every particle at ``mu0``).
    control_cov : array_like, shape (2, 2)
        The lecture's ``R``: covariance of the control ``u = [T, phi]``.
    measurement_cov : array_like, shape (2, 2)
        The lecture's ``Q``, positive definite (the likelihood divides by it).
    n_particles : int
        Number of particles, 2 to :data:`MAX_PARTICLES`.
    seed : int or numpy.random.SeedSequence
        Seed of the filter's ``np.random.default_rng``; the same seed gives the same run.

    Attributes
    ----------
    particles : ndarray, shape (n_particles, 3)
    weights : ndarray, shape (n_particles,)
        Normalised weights.
    n_resampled : int
        How many updates ended in a resample.

    Examples
    --------
    >>> pf = LecturePF([0, 0, 0], np.zeros((3, 3)), np.diag([0.01, 0.0]), np.eye(2), n_particles=4000, seed=0)
    >>> pf.predict([1, 0])
    >>> print(f"{pf.mu[0]:.1f} {pf.Sigma[0, 0]:.2f}")
    1.0 0.01
    """

    def __init__(self, mu0, Sigma0, control_cov, measurement_cov, n_particles=1000, seed=0):
        mu0 = as_array(mu0, "mu0", (3,))
        Sigma0 = as_covariance(Sigma0, "Sigma0", 3)
        self.control_cov = as_covariance(control_cov, "control_cov", 2)
        self.measurement_cov = as_covariance(measurement_cov, "measurement_cov", 2)
        if np.linalg.eigvalsh(self.measurement_cov)[0] <= 1e-15 * max(1.0, np.abs(self.measurement_cov).max()):
            raise ValueError("measurement_cov must be positive definite for the particle filter's likelihood")
        n_particles = as_count(n_particles, "n_particles", 2, MAX_PARTICLES)
        if isinstance(seed, (bool, np.bool_, float, np.floating, str, bytes)):  # default_rng: TypeError or a silent cast
            raise ValueError(f"seed must be a whole number >= 0 or a numpy SeedSequence, got {seed!r}")
        try:
            rng = np.random.default_rng(seed)
        except (TypeError, ValueError):
            raise ValueError(f"seed must be a whole number >= 0 or a numpy SeedSequence, got {seed!r}") from None
        self.n_particles, self.seed, self.rng = n_particles, seed, rng
        self._Q_inv = np.linalg.inv(self.measurement_cov)
        self.particles = gaussian_draws(self.rng, mu0, Sigma0, self.n_particles)
        self.particles[:, 2] = wrap_angle(self.particles[:, 2])
        self.weights = np.full(self.n_particles, 1.0 / self.n_particles)
        self.n_resampled = 0
        self.z_hat = self.S = self.innovation = None

    @property
    def mu(self):
        """Weighted mean pose, heading averaged on the circle, shape (3,)."""
        return pose_mean(self.particles, self.weights)

    @property
    def Sigma(self):
        """Weighted covariance of the particles (heading differences wrapped), shape (3, 3)."""
        return weighted_covariance(self.particles, self.weights, self.mu)

    @property
    def ess(self):
        """Effective sample size of the current weights."""
        return effective_sample_size(self.weights)

    def predict(self, u):
        """Step 2 for every particle with its own control ``u + c``, ``c ~ N(0, R)`` (portable Cholesky draws).

        Parameters
        ----------
        u : array_like, shape (2,)
            Commanded control ``[T, phi]``.
        """
        u = as_array(u, "u", (2,))
        saved_rng = self.rng.bit_generator.state
        c = gaussian_draws(self.rng, np.zeros(2), self.control_cov, self.n_particles)
        moved = motion_poses(self.particles, u + c)
        if not np.isfinite(moved).all():
            self.rng.bit_generator.state = saved_rng
            raise ValueError(f"the prediction with u = {u.tolist()} is not finite; the state is unchanged")
        self.particles = moved

    def _update(self, z, landmarks):
        """Weight by the joint likelihood of the readings (independent given the pose); resample if ESS < N/2."""
        saved = snapshot(self)
        saved_rng = self.rng.bit_generator.state
        try:
            self._weigh(z.ravel(), landmarks)
        except BaseException:
            restore(self, saved)
            self.rng.bit_generator.state = saved_rng
            raise

    def _weigh(self, z, landmarks):
        h = measure_poses(self.particles, landmarks)
        n = len(landmarks)
        self.z_hat = reading_mean(h, self.weights)
        Q = np.kron(np.eye(n), self.measurement_cov)
        with np.errstate(over="ignore", invalid="ignore"):  # refused just below, not warned about
            self.S = weighted_covariance(h, self.weights, self.z_hat, residual=bearing_residual) + Q
        if not np.isfinite(self.S).all():
            raise ValueError("the predicted readings' covariance S is not finite (a landmark or range beyond "
                             "float range?); the state is unchanged")
        self.innovation = bearing_residual(z, self.z_hat)
        y = bearing_residual(np.broadcast_to(z, h.shape).copy(), h).reshape(len(h), n, 2)
        loglik = -0.5 * np.einsum("kni,ij,knj->k", y, self._Q_inv, y)
        with np.errstate(divide="ignore"):  # a weight that underflowed to 0 stays 0
            logw = np.log(self.weights) + loglik
        w = np.exp(logw - logw.max())
        if not np.isfinite(w).all() or w.sum() <= 0:
            raise ValueError("every particle has zero likelihood for these readings")
        self.weights = w / w.sum()
        if self.ess < self.n_particles / 2:
            idx = systematic_resample(self.weights, self.rng)
            self.particles = self.particles[idx]
            self.weights = np.full(self.n_particles, 1.0 / self.n_particles)
            self.n_resampled += 1
