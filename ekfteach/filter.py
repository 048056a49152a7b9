"""``LectureEKF``: Algorithm 1 of the handout on top of filterpy's ExtendedKalmanFilter.

Notation: the lecture and filterpy swap the letters Q and R
-----------------------------------------------------------
This is the one place the mapping is defined; everything else refers here.

================================  =====================  ==========================
quantity                          lecture (handout)      filterpy / this class
================================  =====================  ==========================
pose estimate                     ``mu``                 ``x`` (3x1); ``mu`` (3,)
pose covariance                   ``Sigma``              ``P``; ``Sigma``
control covariance (on u)         ``R`` (2x2)            ``control_cov``
process noise on the pose         ``G R G^T`` (step 5)   ``Q`` (3x3, set by predict)
measurement covariance (per lm)   ``Q`` (2x2)            ``measurement_cov``; ``R``
predicted covariance              ``Sigma_hat``          ``P_prior``; ``Sigma_hat``
expected reading                  ``z_hat``              ``z_hat``
innovation                        ``z - z_hat``          ``y``; ``innovation``
================================  =====================  ==========================

So ``LectureEKF(mu0, Sigma0, control_cov=R_lecture, measurement_cov=Q_lecture)``, and
after ``predict`` filterpy's ``self.Q`` holds ``G R_lecture G^T``.
"""
import numpy as np
from filterpy.kalman import ExtendedKalmanFilter

from .models import measure, measurement_jacobian, motion, motion_jacobians, wrap_angle
from .validation import as_array, as_covariance, as_landmark, as_reading


def bearing_residual(z, z_hat):
    """Innovation ``z - z_hat`` of stacked ``[r, psi, r, psi, ...]`` with each bearing wrapped.

    Without the wrap a bearing of +3.1 against an expected -3.1 gives an innovation of 6.2
    instead of -0.08.

    >>> bearing_residual(np.array([1.0, 3.1]), np.array([1.0, -3.1])).round(4)
    array([ 0.    , -0.0832])
    """
    y = np.array(z, dtype=float) - z_hat
    y[1::2] = wrap_angle(y[1::2])
    return y


class LectureEKF(ExtendedKalmanFilter):
    """EKF localization with a range-bearing sensor and known landmarks (Algorithm 1).

    Parameters
    ----------
    mu0 : array_like, shape (3,)
        Initial pose ``[x, y, theta]``.
    Sigma0 : array_like, shape (3, 3)
        Initial pose covariance, symmetric positive semi-definite.
    control_cov : array_like, shape (2, 2)
        The lecture's ``R``: covariance of the control ``u = [T, phi]``.
    measurement_cov : array_like, shape (2, 2)
        The lecture's ``Q``: covariance of one reading ``[r, psi]`` (variances, not
        standard deviations, whatever the handout's step 6 names them).

    Attributes
    ----------
    mu, Sigma : ndarray
        Current estimate, shapes (3,) and (3, 3) (copies; read only).
    F, G : ndarray
        Steps 3-4 of the last ``predict``.
    Sigma_hat : ndarray
        Step 5, the covariance after the last ``predict``.
    z_hat, H, S, K, innovation : ndarray
        Steps 10-14 of the last update: ``z_hat`` (2N,), ``H`` (2N, 3), ``S`` (2N, 2N),
        ``K`` (3, 2N), ``innovation`` (2N,) with N = 1 for ``update_landmark``.

    Examples
    --------
    >>> ekf = LectureEKF([0, 0, 0], np.zeros((3, 3)), np.diag([0.01, 0.01]), np.diag([0.001, 0.001]))
    >>> ekf.predict([1, 0])
    >>> ekf.mu
    array([1., 0., 0.])
    >>> ekf.Sigma_hat
    array([[0.01, 0.  , 0.  ],
           [0.  , 0.01, 0.01],
           [0.  , 0.01, 0.01]])
    """

    def __init__(self, mu0, Sigma0, control_cov, measurement_cov):
        mu0 = as_array(mu0, "mu0", (3,))
        Sigma0 = as_covariance(Sigma0, "Sigma0", 3)
        self.control_cov = as_covariance(control_cov, "control_cov", 2)
        self.measurement_cov = as_covariance(measurement_cov, "measurement_cov", 2)
        super().__init__(dim_x=3, dim_z=2, dim_u=2)
        self.x = mu0.reshape(3, 1).copy()
        self.x[2, 0] = wrap_angle(self.x[2, 0])
        self.P = Sigma0.copy()
        self.x_prior, self.P_prior = self.x.copy(), self.P.copy()
        self.x_post, self.P_post = self.x.copy(), self.P.copy()
        self.R = self.measurement_cov.copy()  # filterpy's R is the lecture's Q
        self.Q = np.zeros((3, 3))  # filterpy's Q is G R G^T, set by each predict
        self.G = None
        self.H = None
        self.z_hat = None
        self.innovation = None

    @property
    def mu(self):
        """Pose estimate ``[x, y, theta]``, shape (3,)."""
        return self.x[:, 0].copy()

    @property
    def Sigma(self):
        """Pose covariance, shape (3, 3)."""
        return self.P.copy()

    @property
    def Sigma_hat(self):
        """Step 5: the predicted covariance of the last ``predict``."""
        return self.P_prior.copy()

    def predict_x(self, u=0):
        """Step 2: the nonlinear motion model (filterpy's ``predict_x`` is linear)."""
        self.x = motion(self.x[:, 0], u).reshape(3, 1)

    def predict(self, u):
        """Steps 2-5: ``mu_hat = motion(mu, u)``, ``Sigma_hat = F Sigma F^T + G R G^T``.

        F and G are evaluated at the current ``mu`` and the commanded ``u``.

        Parameters
        ----------
        u : array_like, shape (2,)
            Commanded control ``[T, phi]``.
        """
        u = as_array(u, "u", (2,))
        F, G = motion_jacobians(self.mu, u)
        self.F, self.G = F, G
        self.Q = G @ self.control_cov @ G.T
        super().predict(u)  # x = predict_x(u); P = F P F^T + Q

    def update_landmark(self, z_i, landmark):
        """Steps 8-15 for one reading (incremental mode), linearised at the current estimate.

        Parameters
        ----------
        z_i : array_like, shape (2,)
            Reading ``[r, psi]`` of ``landmark``, bearing in the atan2 convention.
        landmark : array_like, shape (2,)
            Landmark position ``[m_x, m_y]``.
        """
        z = as_reading(z_i, "z_i")
        m = as_landmark(landmark, "landmark", self.mu)
        self._update(z.reshape(1, 2), m.reshape(1, 2))

    def update_batch(self, z, landmarks):
        """Steps 8-15 for all readings at once (batch mode).

        H (2N x 3) stacks the H^i, Q (2N x 2N) is block-diagonal with the lecture's Q.

        Parameters
        ----------
        z : array_like, shape (N, 2)
            Readings ``[r, psi]``, one row per landmark.
        landmarks : array_like, shape (N, 2)
            Landmark positions, in the same order as ``z``.
        """
        z = as_array(z, "z", (None, 2))
        landmarks = as_array(landmarks, "landmarks", (None, 2))
        if len(z) != len(landmarks):
            raise ValueError(f"z has {len(z)} readings but landmarks has {len(landmarks)} landmarks")
        if len(z) == 0:
            raise ValueError("z must hold at least one reading")
        mu = self.mu
        for i, (z_i, m) in enumerate(zip(z, landmarks)):
            as_reading(z_i, f"z[{i}]")
            as_landmark(m, f"landmarks[{i}]", mu)
        self._update(z, landmarks)

    def _update(self, z, landmarks):
        """filterpy's ``update`` with the stacked model, a wrapping residual and R = blockdiag(Q)."""
        mu_hat = self.mu
        z_hat = np.concatenate([measure(mu_hat, m) for m in landmarks])
        H = np.vstack([measurement_jacobian(mu_hat, m) for m in landmarks])
        n = len(landmarks)
        Q_stacked = self.measurement_cov if n == 1 else np.kron(np.eye(n), self.measurement_cov)
        saved = {k: getattr(self, k) for k in ("x", "P", "S", "SI", "K", "y", "z")}
        try:
            super().update(
                z.reshape(-1, 1),
                HJacobian=lambda x: H,
                Hx=lambda x: z_hat.reshape(-1, 1),
                R=Q_stacked,
                residual=bearing_residual,
            )
        except np.linalg.LinAlgError as exc:
            for k, v in saved.items():
                setattr(self, k, v)
            raise ValueError(f"S = H Sigma H^T + Q is singular; Sigma and measurement_cov are both degenerate ({exc})") from exc
        self.x[2, 0] = wrap_angle(self.x[2, 0])
        self.x_post = self.x.copy()
        self.z_hat, self.H = z_hat, H
        self.innovation = self.y[:, 0].copy()

    def update_unassociated(self, z, landmarks, gate=0.99):
        """Steps 8-15 for readings without landmark labels: associate (Table 7.3), gate, then update.

        Each reading goes to its most likely landmark inside the chi-square ``gate``
        (:func:`ekfteach.association.associate`, against the current estimate); the accepted
        readings update the filter together (``update_batch``). Refused readings change nothing.

        Parameters
        ----------
        z : array_like, shape (N, 2)
            Readings ``[r, psi]``.
        landmarks : array_like, shape (M, 2)
            The map.
        gate : float
            Probability of the chi-square gate with 2 degrees of freedom.

        Returns
        -------
        ndarray of int, shape (N,)
            The landmark index per reading, -1 where refused. Also kept as ``self.association``,
            with the distances in ``self.association_d2`` (N, M).
        """
        from .association import associate

        index, d2 = associate(z, self.mu, self.P, landmarks, self.measurement_cov, gate)
        accepted = index >= 0
        if accepted.any():
            saved = {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in vars(self).items()}
            try:
                self.update_batch(np.asarray(z, dtype=float)[accepted], np.asarray(landmarks, dtype=float)[index[accepted]])
            except BaseException:
                vars(self).clear()
                vars(self).update(saved)
                raise
        self.association, self.association_d2 = index, d2
        return index
