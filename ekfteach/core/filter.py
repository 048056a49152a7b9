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
import math

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter

from ekfteach.core.models import _measure, _measurement_jacobian, _motion, _motion_jacobians, _wrap_array, _wrap_scalar, motion, wrap_angle
from ekfteach.core.validation import as_array, as_covariance, as_landmark, as_reading, not_at_robot
from ekfteach.core.vectorised import reading_residual


def bearing_residual(z, z_hat):
    """Innovation ``z - z_hat`` of stacked ``[r, psi, r, psi, ...]`` with each bearing wrapped.

    Without the wrap a bearing of +3.1 against an expected -3.1 gives an innovation of 6.2
    instead of -0.08. Arrays of shape ``(K, 2N)`` (a reading per particle or sample, one per row)
    are wrapped along their last axis.

    >>> bearing_residual(np.array([1.0, 3.1]), np.array([1.0, -3.1])).round(4)
    array([ 0.    , -0.0832])
    """
    z, z_hat = as_array(z, "z"), as_array(z_hat, "z_hat")
    try:
        shape = np.broadcast_shapes(z.shape, z_hat.shape)
    except ValueError:
        raise ValueError(f"z {z.shape} and z_hat {z_hat.shape} do not match") from None
    if len(shape) == 0:
        raise ValueError("z must be a stacked [r, psi, ...], got a single number")
    with np.errstate(over="ignore", invalid="ignore"):
        y = reading_residual(z, z_hat)
    if not np.isfinite(y).all():
        raise ValueError("z - z_hat overflows")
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

    Notes
    -----
    Every public method validates its arguments once and refuses, with ``ValueError``, any call
    whose result would not be finite (a control of 1e300, a singular S). A refused call, or any
    exception raised inside (including ``KeyboardInterrupt``), leaves every attribute as it was:
    the instance's attributes are snapshotted before and restored on the way out.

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

    def _snapshot(self):
        # the methods below only ever rebind attributes (never write into an array), so a shallow
        # copy of the instance dict is a complete, bit-identical snapshot
        return dict(self.__dict__)

    def _restore(self, saved):
        self.__dict__.clear()
        self.__dict__.update(saved)

    def predict_x(self, u=0):
        """Step 2: the nonlinear motion model (filterpy's ``predict_x`` is linear)."""
        self.x = motion(self.x[:, 0], u).reshape(3, 1)

    def predict(self, u):
        """Steps 2-5: ``mu_hat = motion(mu, u)``, ``Sigma_hat = F Sigma F^T + G R G^T``.

        F and G are evaluated at the current ``mu`` and the commanded ``u``. The arithmetic is
        filterpy 2.0.0's ``ExtendedKalmanFilter.predict`` with this class's :meth:`predict_x`::

            x = predict_x(u);  P = F P F^T + Q;  x_prior = copy(x);  P_prior = copy(P)

        with filterpy's ``Q`` set to ``G R G^T`` first, computed on checked input and assigned
        only once the result is known to be finite.

        Parameters
        ----------
        u : array_like, shape (2,)
            Commanded control ``[T, phi]``.

        Raises
        ------
        ValueError
            If ``u`` is not a finite real (2,) array, or the predicted pose or covariance would not
            be finite. The filter is then unchanged.
        """
        u = as_array(u, "u", (2,))
        mu = self.x[:, 0]
        with np.errstate(over="ignore", invalid="ignore"):
            F, G = _motion_jacobians(mu, u)
            Q = G.dot(self.control_cov).dot(G.T)
            x = _motion(mu, u).reshape(3, 1)
            P = F.dot(self.P).dot(F.T) + Q
        if not np.isfinite(x).all():
            raise ValueError(f"u = {u.tolist()} from mu = {mu.tolist()} leaves the floating-point range")
        if not (np.isfinite(P).all() and np.isfinite(Q).all()):
            raise ValueError(f"u = {u.tolist()} makes the predicted covariance Sigma_hat overflow")
        saved = self._snapshot()
        try:
            self.F, self.G, self.Q = F, G, Q
            self.x, self.P = x, P
            self.x_prior, self.P_prior = x.copy(), P.copy()
        except BaseException:
            self._restore(saved)
            raise

    def update_landmark(self, z_i, landmark):
        """Steps 8-15 for one reading (incremental mode), linearised at the current estimate.

        Parameters
        ----------
        z_i : array_like, shape (2,)
            Reading ``[r, psi]`` of ``landmark``, bearing in the atan2 convention.
        landmark : array_like, shape (2,)
            Landmark position ``[m_x, m_y]``.

        Raises
        ------
        ValueError
            On a bad reading or landmark, a singular S, or a result that would not be finite.
            The filter is then unchanged.
        """
        z = as_reading(z_i, "z_i")
        m = as_landmark(landmark, "landmark", self.x[:, 0])
        mu = self.x[:, 0]
        z_hat = _measure(mu, m)
        self._update(z.reshape(2, 1), z_hat, _measurement_jacobian(mu, m), self.measurement_cov)

    def update_batch(self, z, landmarks):
        """Steps 8-15 for all readings at once (batch mode).

        H (2N x 3) stacks the H^i, Q (2N x 2N) is block-diagonal with the lecture's Q.

        Parameters
        ----------
        z : array_like, shape (N, 2)
            Readings ``[r, psi]``, one row per landmark.
        landmarks : array_like, shape (N, 2)
            Landmark positions, in the same order as ``z``.

        Raises
        ------
        ValueError
            On bad readings or landmarks, mismatched counts, a singular S, or a result that
            would not be finite. The filter is then unchanged.
        """
        z = as_array(z, "z", (None, 2))
        landmarks = as_array(landmarks, "landmarks", (None, 2))
        if len(z) != len(landmarks):
            raise ValueError(f"z has {len(z)} readings but landmarks has {len(landmarks)} landmarks")
        if len(z) == 0:
            raise ValueError("z must hold at least one reading")
        mu = self.x[:, 0]
        n = len(z)
        for i in range(n):
            if z[i, 0] < 0:
                raise ValueError(f"z[{i}] has a negative range {z[i, 0]}")
            not_at_robot(landmarks[i], "landmarks", mu, i)
        if n == 1:
            m = landmarks[0]
            self._update(z.reshape(2, 1), _measure(mu, m), _measurement_jacobian(mu, m), self.measurement_cov)
            return
        # the scalar arithmetic of update_landmark, landmark by landmark, stacked (H from the range)
        z_hat = np.concatenate([_measure(mu, m) for m in landmarks])
        H = np.vstack([_measurement_jacobian(mu, m) for m in landmarks])
        self._update(z.reshape(-1, 1), z_hat, H, _block_diagonal(self.measurement_cov, n))

    def _update(self, z, z_hat, H, R):
        """filterpy's ``ExtendedKalmanFilter.update`` for the stacked reading ``z`` (2N, 1), on checked input.

        Mirrors filterpy 2.0.0's ``EKF.update`` line by line, with ``H`` and ``hx = z_hat``
        already evaluated at the current ``x`` and ``R`` the block-diagonal lecture Q::

            PHT = P H^T;  S = H PHT + R;  SI = inv(S);  K = PHT SI        (steps 12-13)
            y = residual(z, hx);  x = x + K y                              (step 14)
            P = (I - K H) P (I - K H)^T + K R K^T                          (step 15, Joseph form)
            _log_likelihood = _likelihood = _mahalanobis = None
            z = copy(z);  x_post = copy(x);  P_post = copy(P)

        Two differences, both equivalent: the residual is :func:`bearing_residual` and theta is
        wrapped afterwards (the lecture's angles), and a 2x2 S is inverted in closed form
        (``[[d, -b], [-c, a]] / det``) instead of by ``scipy.linalg.inv``. Nothing is assigned
        until the result is known to be finite, so a refused update changes nothing; the snapshot
        covers an exception (``KeyboardInterrupt``) during the assignments.
        """
        P = self.P
        with np.errstate(all="ignore"):
            PHT = P.dot(H.T)
            S = H.dot(PHT) + R
            SI = _inverse(S)
            K = PHT.dot(SI)
            y = z - z_hat.reshape(-1, 1)
            y[1::2, 0] = _wrap_array(y[1::2, 0]) if len(y) > 2 else _wrap_scalar(float(y[1, 0]))
            x = self.x + K.dot(y)
            I_KH = self._I - K.dot(H)
            P = I_KH.dot(P).dot(I_KH.T) + K.dot(R).dot(K.T)
        if not (np.isfinite(x).all() and np.isfinite(P).all()):
            raise ValueError("the update would not be finite: S = H Sigma H^T + Q is near singular or the "
                             "reading is too far from z_hat")
        x[2, 0] = _wrap_scalar(float(x[2, 0]))
        saved = self._snapshot()
        try:
            self.S, self.SI, self.K, self.y = S, SI, K, y
            self.x, self.P = x, P
            self._log_likelihood = self._likelihood = self._mahalanobis = None
            self.z = z.copy()
            self.x_post, self.P_post = x.copy(), P.copy()
            self.z_hat, self.H = z_hat, H
            self.innovation = y[:, 0].copy()
        except BaseException:
            self._restore(saved)
            raise


    def update_unassociated(self, z, landmarks, gate=0.99):
        """Steps 8-15 for readings without landmark labels: associate (Table 7.3), gate, then update.

        Each reading goes to its most likely landmark inside the chi-square ``gate``
        (:func:`ekfteach.core.association.associate`, against the current estimate); the accepted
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
        from ekfteach.core.association import associate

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


def _block_diagonal(Q, n):
    """``np.kron(np.eye(n), Q)`` for a 2x2 ``Q``, without kron's cost: Q on the diagonal blocks."""
    out = np.zeros((n, 2, n, 2))
    i = np.arange(n)
    out[i, :, i, :] = Q
    return out.reshape(2 * n, 2 * n)


def _inverse(S):
    """inv(S); closed form for 2x2 (scaled so the determinant cannot overflow). Refuses a singular S."""
    if S.shape == (2, 2):
        a, b, c, d = float(S[0, 0]), float(S[0, 1]), float(S[1, 0]), float(S[1, 1])
        scale = max(abs(a), abs(b), abs(c), abs(d))  # S / scale has entries <= 1: det cannot overflow
        if 0.0 < scale < math.inf:
            a, b, c, d = a / scale, b / scale, c / scale, d / scale
            det = a * d - b * c
            if det != 0.0:
                return np.array([[d / det, -b / det], [-c / det, a / det]]) / scale
    else:
        try:
            return np.linalg.inv(S)
        except np.linalg.LinAlgError:
            pass
    raise ValueError("S = H Sigma H^T + Q is singular; Sigma and measurement_cov are both degenerate")
