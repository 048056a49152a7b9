"""``LectureUKF``: the handout's robot and models with an unscented Kalman filter (filterpy).

Same interface as :class:`ekfteach.core.filter.LectureEKF` (and the same Q/R letters: see the mapping
table in :mod:`ekfteach.core.filter`'s docstring). Where the EKF linearises (steps 3, 4 and 11), the UKF
pushes sigma points through the unchanged models.

Prediction (replaces steps 2-5): Probabilistic Robotics' UKF localization (Thrun, Burgard and Fox,
Table 7.4). The state is augmented with the control noise, ``[x, y, theta, c_T, c_phi]`` with mean
``[mu, 0, 0]`` and covariance ``blockdiag(Sigma, R)``; its 2 * 5 + 1 sigma points go through
``motion(pose, u + c)``, so the control noise bends with the heading exactly as the true motion
does (no ``G R G^T``).

Update (replaces steps 8-15): filterpy's ``UnscentedKalmanFilter.update``, with sigma points drawn
afresh from the current ``(mu, Sigma)`` before each update, the way the EKF re-linearises at the
current estimate. The measurement noise is additive, so adding Q to the predicted reading
covariance equals Table 7.4's augmentation with it.

Angles: headings and bearings are averaged on the circle (``x_mean_fn`` / ``z_mean_fn``) and
differenced wrapped (``residual_x`` / ``residual_z``).

Singular covariances: the worked example starts from ``Sigma_0 = 0``, so the first augmented
covariance ``blockdiag(0, R)`` is singular and a plain Cholesky factor fails. The sigma points use
:func:`ekfteach.studies.simulation.psd_cholesky`, which is exact for a semi-definite matrix (a zero pivot
has a zero column): sigma points along a direction without uncertainty sit on the mean.

Sigma points: van der Merwe's scaled points with ``alpha = 1, beta = 2`` and Julier's
``kappa = 3 - n`` (``n = 5`` in the prediction, 3 in the update): the points sit ``sqrt(3)``
standard deviations out, which matches the fourth moment of a Gaussian, so they feel the curvature
of the models (a tiny alpha would make the UKF an EKF). The prediction's centre point then has the
mean weight -2/3, but every covariance weight is positive (the centre's is 4/3), so the predicted
Sigma stays positive semi-definite.
"""
import numpy as np
from filterpy.kalman import MerweScaledSigmaPoints, UnscentedKalmanFilter, unscented_transform

from ekfteach.core.models import wrap_angle
from ekfteach.core.updates import LandmarkUpdates, restore, snapshot
from ekfteach.core.validation import as_array, as_covariance
from ekfteach.studies.simulation import psd_cholesky
from ekfteach.core.vectorised import measure_poses, motion_poses, pose_mean, pose_residual, reading_mean, reading_residual


def upper_sqrt(A):
    """``U`` with ``U^T U = A`` for a PSD ``A``: filterpy's sigma points take the rows of ``U``."""
    return psd_cholesky(A).T


def _readings(pose, landmarks):
    return measure_poses(pose[None, :], landmarks)[0]


class LectureUKF(LandmarkUpdates, UnscentedKalmanFilter):
    """UKF localization with a range-bearing sensor and known landmarks (the lecture's models).

    Parameters
    ----------
    mu0 : array_like, shape (3,)
        Initial pose ``[x, y, theta]``.
    Sigma0 : array_like, shape (3, 3)
        Initial pose covariance, symmetric positive semi-definite (zero is allowed).
    control_cov : array_like, shape (2, 2)
        The lecture's ``R``: covariance of the control ``u = [T, phi]``.
    measurement_cov : array_like, shape (2, 2)
        The lecture's ``Q``: covariance of one reading ``[r, psi]``.
    alpha, beta : float
        van der Merwe's sigma-point parameters (see the module docstring for the defaults).
    kappa : float or None
        None: ``3 - n`` for each set of sigma points; a number: that kappa for both.

    Attributes
    ----------
    mu, Sigma : ndarray
        Current estimate, shapes (3,) and (3, 3) (copies).
    Sigma_hat : ndarray
        The covariance after the last ``predict``.
    sigmas_aug, sigmas_pred : ndarray
        The last prediction's augmented sigma points (11, 5) and their images under the motion
        model (11, 3).
    z_hat, S, K, innovation : ndarray
        The last update's predicted reading (2N,), its covariance including Q (2N, 2N), the gain
        (3, 2N) and the wrapped innovation (2N,).

    Examples
    --------
    >>> ukf = LectureUKF([0, 0, 0], np.zeros((3, 3)), np.diag([0.01, 0.0]), np.diag([0.001, 0.001]))
    >>> ukf.predict([1, 0])
    >>> ukf.mu
    array([1., 0., 0.])
    >>> ukf.Sigma.round(6)
    array([[0.01, 0.  , 0.  ],
           [0.  , 0.  , 0.  ],
           [0.  , 0.  , 0.  ]])
    """

    def __init__(self, mu0, Sigma0, control_cov, measurement_cov, alpha=1.0, beta=2.0, kappa=None):
        mu0 = as_array(mu0, "mu0", (3,))
        Sigma0 = as_covariance(Sigma0, "Sigma0", 3)
        self.control_cov = as_covariance(control_cov, "control_cov", 2)
        self.measurement_cov = as_covariance(measurement_cov, "measurement_cov", 2)
        for name, v in (("alpha", alpha), ("beta", beta), ("kappa", 0.0 if kappa is None else kappa)):
            if not np.isfinite(v):
                raise ValueError(f"{name} must be finite, got {v}")
        if not alpha > 0 or (kappa is not None and not kappa > -3):
            raise ValueError(f"alpha must be > 0 and kappa > -3 (or None), got alpha {alpha}, kappa {kappa}")
        points = MerweScaledSigmaPoints(3, alpha, beta, 0.0 if kappa is None else kappa,
                                        sqrt_method=upper_sqrt, subtract=pose_residual)
        self.points_aug = MerweScaledSigmaPoints(5, alpha, beta, -2.0 if kappa is None else kappa,
                                                 sqrt_method=upper_sqrt, subtract=pose_residual)
        super().__init__(dim_x=3, dim_z=2, dt=1.0, hx=_readings, fx=None, points=points,
                         x_mean_fn=pose_mean, z_mean_fn=reading_mean, residual_x=pose_residual,
                         residual_z=reading_residual)
        self.x = mu0.copy()
        self.x[2] = wrap_angle(self.x[2])
        self.P = Sigma0.copy()
        self.Q = np.zeros((3, 3))  # the control noise enters through the augmented sigma points
        self.R = self.measurement_cov.copy()  # filterpy's R is the lecture's Q
        self.x_prior, self.P_prior = self.x.copy(), self.P.copy()
        self.x_post, self.P_post = self.x.copy(), self.P.copy()
        self.sigmas_aug = self.sigmas_pred = None
        self.z_hat = self.innovation = None

    @property
    def mu(self):
        """Pose estimate ``[x, y, theta]``, shape (3,)."""
        return self.x.copy()

    @property
    def Sigma(self):
        """Pose covariance, shape (3, 3)."""
        return self.P.copy()

    @property
    def Sigma_hat(self):
        """The predicted covariance of the last ``predict``."""
        return self.P_prior.copy()

    def predict(self, u):
        """Steps 2-5 by the unscented transform of the augmented state (Table 7.4, lines 2-7).

        Parameters
        ----------
        u : array_like, shape (2,)
            Commanded control ``[T, phi]``.
        """
        u = as_array(u, "u", (2,))
        mean = np.concatenate([self.x, [0.0, 0.0]])
        cov = np.zeros((5, 5))  # block-diagonal [[Sigma, 0], [0, R]] (scipy's block_diag costs 40x this)
        cov[:3, :3], cov[3:, 3:] = self.P, self.control_cov
        chi = self.points_aug.sigma_points(mean, cov)
        with np.errstate(over="ignore", invalid="ignore"):  # checked just below
            poses = motion_poses(chi[:, :3], u + chi[:, 3:])
            x, P = unscented_transform(poses, self.points_aug.Wm, self.points_aug.Wc, None, pose_mean, pose_residual)
        if not (np.isfinite(x).all() and np.isfinite(P).all()):  # nothing assigned yet: the state is untouched
            raise ValueError(f"the prediction with u = {u.tolist()} is not finite; the state is unchanged")
        self.sigmas_aug, self.sigmas_pred = chi, poses
        self.x, self.P = x, (P + P.T) / 2
        self.x_prior, self.P_prior = self.x.copy(), self.P.copy()

    def _update(self, z, landmarks):
        """filterpy's update with sigma points drawn afresh at the current estimate (one set per call)."""
        saved = snapshot(self)
        try:
            n = len(landmarks)
            self.sigmas_f = self.points_fn.sigma_points(self.x, self.P)
            Q = self.measurement_cov if n == 1 else np.kron(np.eye(n), self.measurement_cov)
            with np.errstate(all="raise"):
                super().update(z.ravel(), R=Q, hx=lambda s: _readings(s, landmarks))
            self.x[2] = wrap_angle(self.x[2])
            self.P = (self.P + self.P.T) / 2
            if not np.all(np.isfinite(self.P)):
                raise np.linalg.LinAlgError("non-finite covariance")
        except (np.linalg.LinAlgError, FloatingPointError, ValueError) as exc:
            restore(self, saved)
            raise ValueError(f"the update failed and was undone: S is singular or the result not finite ({exc})") from exc
        except BaseException:
            restore(self, saved)
            raise
        self.x_post, self.P_post = self.x.copy(), self.P.copy()
        self.z_hat = reading_mean(self.sigmas_h, self.Wm)
        self.innovation = self.y.copy()
