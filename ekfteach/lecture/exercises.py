"""Exercises with feedback: a student's function against the reference, with where it goes wrong.

Each ``check_*`` takes the student's function, calls it at a fixed set of test cases and returns a
:class:`Check` whose message says what is right, or which row is wrong at which input. The
reference solutions are the package's own functions (:mod:`ekfteach.core.models`) and
:func:`reference_incremental_update`.
"""
from collections import namedtuple

import numpy as np

from ekfteach.core.filter import bearing_residual
from ekfteach.presentation.formatting import fmt, number
from ekfteach.core.models import measure, measurement_jacobian, motion_jacobians, wrap_angle
from ekfteach.core.validation import as_array, as_covariance, as_landmark, as_reading

Check = namedtuple("Check", "ok message")
Check.__str__ = lambda self: self.message

#: Test cases: a plain pose, a turn, headings near +-pi, and (last) a landmark straight behind the
#: robot, where reading and prediction fall on either side of +-pi.
POSES = np.array([[0.0, 0.0, 0.0], [1.0, -2.0, 0.7], [3.0, 1.0, np.pi - 0.05], [-2.0, 4.0, -np.pi + 0.1],
                  [0.0, 0.0, 0.0]])
CONTROLS = np.array([[1.0, 0.0], [0.5, 0.3], [2.0, -0.4], [1.5, 0.2], [1.0, 0.1]])
LANDMARKS = np.array([[5.0, 5.0], [-5.0, 5.0], [-4.0, 1.5], [5.0, 3.0], [-5.0, -0.02]])
#: The update check adds one case whose updated heading crosses +-pi and must be wrapped: the
#: prior heading is pi - 0.01 and the reading comes from a pose turned 0.06 further.
UPDATE_POSES = np.vstack([POSES, [[0.5, 0.5, np.pi - 0.01]]])
UPDATE_LANDMARKS = np.vstack([LANDMARKS, [[3.0, 4.0]]])
UPDATE_OFFSETS = np.array([[0.1, -0.05, 0.02]] * len(POSES) + [[0.02, -0.02, 0.06]])


def reference_incremental_update(mu, Sigma, z_i, landmark, Q):
    """Steps 8-15 for one reading: the reference solution of the incremental-update exercise.

    Returns ``(mu, Sigma)`` after the update, theta wrapped.
    """
    mu = as_array(mu, "mu", (3,))
    Sigma = as_covariance(Sigma, "Sigma", 3)
    z = as_reading(z_i, "z_i")
    m = as_landmark(landmark, "landmark", mu)
    Q = as_covariance(Q, "Q", 2)
    H = measurement_jacobian(mu, m)
    K = Sigma @ H.T @ np.linalg.inv(H @ Sigma @ H.T + Q)
    mu_new = mu + K @ bearing_residual(z, measure(mu, m))
    mu_new[2] = wrap_angle(mu_new[2])
    return mu_new, (np.eye(3) - K @ H) @ Sigma


def _call(student, args):
    try:
        got = student(*args)
    except NotImplementedError as exc:
        return None, f"not answered yet: your function raised NotImplementedError ({exc})"
    except Exception as exc:  # a student's bug is feedback, not a crash
        return None, f"your function raised {type(exc).__name__}: {exc}"
    except SystemExit as exc:  # exit() or sys.exit() left in a function is a bug too; Ctrl-C (KeyboardInterrupt) still stops
        return None, f"your function called exit() (SystemExit {exc.code}); return the result instead"
    if got is None:
        return None, "not answered yet: your function returned None"
    return got, None


def _pair(got, names):
    """``got`` split into two results, or the feedback that it is not a pair."""
    if isinstance(got, (str, bytes, dict)):
        return None, f"return {names} as a pair, got a {type(got).__name__}"
    try:
        first, second = got
        return (first, second), None
    except (TypeError, ValueError):
        return None, f"return {names} as a pair, got {type(got).__name__}"


def _numbers(got, name, where):
    """``got`` as a real float array, or the feedback that it is not one."""
    if isinstance(got, (str, bytes, dict, bool)) or got is None:
        return None, f"{name} should be an array of numbers, got a {type(got).__name__} at {where}"
    try:
        arr = np.asarray(got)
        if arr.dtype.kind not in "iuf":  # complex, bool, strings, objects, ragged lists
            raise TypeError(arr.dtype)
        return arr.astype(float), None
    except (TypeError, ValueError):
        return None, f"{name} should be an array of real numbers, got {type(got).__name__} at {where}"


def _compare(name, got, want, where, tol):
    got, err = _numbers(got, name, where)
    if err:
        return err
    if got.shape != want.shape:
        return f"{name} should have shape {want.shape}, got {got.shape} at {where}"
    wrong = ~(np.abs(got - want) <= tol)  # NaN and inf compare as wrong
    bad = np.where(np.any(wrong, axis=-1) if want.ndim > 1 else wrong)[0]
    if len(bad) == 0:
        return None
    i = int(bad[0])
    if want.ndim == 1:
        return f"element {i + 1} of {name} is wrong at {where}: expected {number(want[i])}, got {_shown(got[i])}"
    return f"row {i + 1} of {name} is wrong at {where}: expected {fmt(want[i])}, got {_shown(got[i])}"


def _shown(a):
    """A student's numbers, NaN and inf included (fmt refuses them)."""
    a = np.asarray(a, dtype=float)
    if np.isfinite(a).all():
        return fmt(a) if a.ndim else number(a)
    return np.array2string(a, precision=4) if a.ndim else str(float(a))


def _check_tol(tol):
    if isinstance(tol, bool) or not isinstance(tol, (int, float, np.integer, np.floating)) or not 0 < tol < np.inf:
        raise ValueError(f"tol must be a positive finite number, got {tol!r}")
    return float(tol)


def check_motion_jacobians(student, tol=1e-6):
    """Check ``student(mu, u) -> (F, G)`` (steps 3-4) against :func:`ekfteach.core.models.motion_jacobians`."""
    tol = _check_tol(tol)
    for mu, u in zip(POSES, CONTROLS):
        where = f"mu = {fmt(mu)}, u = {fmt(u)}"
        got, err = _call(student, (mu.copy(), u.copy()))
        if err:
            return Check(False, err)
        pair, err = _pair(got, "F and G")
        if err:
            return Check(False, err)
        F, G = pair
        F_ref, G_ref = motion_jacobians(mu, u)
        problem = _compare("F", F, F_ref, where, tol) or _compare("G", G, G_ref, where, tol)
        if problem:
            return Check(False, problem)
    return Check(True, f"F and G are right at all {len(POSES)} test poses")


def check_measurement_jacobian(student, tol=1e-6):
    """Check ``student(mu, landmark) -> H`` (step 11) against :func:`ekfteach.core.models.measurement_jacobian`."""
    tol = _check_tol(tol)
    for mu, m in zip(POSES, LANDMARKS):
        got, err = _call(student, (mu.copy(), m.copy()))
        if err:
            return Check(False, err)
        problem = _compare("H", got, measurement_jacobian(mu, m), f"mu = {fmt(mu)}, landmark {fmt(m)}", tol)
        if problem:
            return Check(False, problem)
    return Check(True, f"H is right at all {len(POSES)} test poses")


def check_incremental_update(student, tol=1e-8):
    """Check ``student(mu, Sigma, z_i, landmark, Q) -> (mu, Sigma)`` (steps 8-15, one landmark)."""
    tol = _check_tol(tol)
    Q = np.diag([0.01, 0.0025])
    Sigma = np.array([[0.04, 0.01, 0.0], [0.01, 0.03, 0.005], [0.0, 0.005, 0.01]])
    for mu, m, offset in zip(UPDATE_POSES, UPDATE_LANDMARKS, UPDATE_OFFSETS):
        z = measure(mu + offset, m)
        where = f"mu = {fmt(mu)}, landmark {fmt(m)}"
        got, err = _call(student, (mu.copy(), Sigma.copy(), z.copy(), m.copy(), Q.copy()))
        if err:
            return Check(False, err)
        pair, err = _pair(got, "mu and Sigma")
        if err:
            return Check(False, err)
        mu_s, Sigma_s = pair
        mu_ref, Sigma_ref = reference_incremental_update(mu, Sigma, z, m, Q)
        problem = _compare("mu", mu_s, mu_ref, where, tol) or _compare("Sigma", Sigma_s, Sigma_ref, where, tol)
        if problem:
            return Check(False, problem)
    return Check(True, f"mu and Sigma are right at all {len(UPDATE_POSES)} test cases")


# --- Numeric answers of the notebooks' exercises -------------------------------------------------
# Each reference is computed here by the package, so a notebook's check cell shows no answer.
# ``check_answer(key, answer)``: key "NN.k" is exercise k of notebook NN.

def _ref_01_1():
    from ekfteach.lecture import handout
    _, G = motion_jacobians(handout.MU0, [1.0, np.pi / 2])
    return G @ handout.R @ G.T  # Sigma_0 = 0, so F Sigma_0 F^T drops


def _ref_01_2():
    from ekfteach.lecture import handout
    from ekfteach.presentation.ellipse import inside_fraction
    from ekfteach.core.models import motion
    from ekfteach.studies.simulation import sample_motion
    R = np.diag([0.01, 1.0])
    _, G = motion_jacobians(handout.MU0, handout.U1)
    samples = sample_motion(handout.MU0, handout.U1, R, 2000, seed=0)
    return inside_fraction(samples[:, :2], motion(handout.MU0, handout.U1)[:2], (G @ R @ G.T)[:2, :2], 0.95)


def _ref_01_3():
    from ekfteach.lecture import handout
    from ekfteach.core.models import motion
    mu, Sigma = handout.MU0, handout.SIGMA0
    for _ in range(3):
        F, G = motion_jacobians(mu, handout.U1)
        Sigma, mu = F @ Sigma @ F.T + G @ handout.R @ G.T, motion(mu, handout.U1)
    return Sigma[1, 1]


def _ref_02_1():
    return measurement_jacobian(np.array([1.0, 0.0, 0.0]), np.array([1.0, 5.0]))


def _ref_02_2():
    return measure(np.array([0.0, 0.0, np.pi - 0.01]), np.array([-5.0, 0.1]))[1]


def _ref_02_3():
    from ekfteach.lecture import handout
    mu_hat = np.array([1.0, 0.0, 0.0])
    return measurement_jacobian(mu_hat, mu_hat[:2] + (handout.LANDMARKS[0] - mu_hat[:2]) / 2)[1]


def _incremental(order=slice(None), Q_scale=1.0, Sigma0=None, n=None):
    from ekfteach.lecture.example import worked_example
    from ekfteach.core.filter import LectureEKF
    ex = worked_example()
    ekf = LectureEKF(ex["mu0"], ex["Sigma0"] if Sigma0 is None else Sigma0, ex["R"], Q_scale * ex["Q"])
    ekf.predict(ex["u"])
    pairs = list(zip(ex["z_noisy"][order], ex["landmarks"][order]))[:n]
    for z_i, m in pairs:
        ekf.update_landmark(z_i, m)
    return ekf


def _ref_03_2():
    before = np.sqrt(_incremental(Q_scale=10.0, n=0).Sigma[0, 0])
    return before / np.sqrt(_incremental(Q_scale=10.0, n=1).Sigma[0, 0])


def _ref_04_1():
    from ekfteach.lecture.example import worked_example
    ex = worked_example()
    H, Q = ex["batch"]["H"], ex["batch"]["Q"].copy()
    for i in range(len(ex["landmarks"]) - 1):
        Q[2 * i, 2 * i + 2] = Q[2 * i + 2, 2 * i] = 0.0005
    K = ex["Sigma_pred"] @ H.T @ np.linalg.inv(H @ ex["Sigma_pred"] @ H.T + Q)
    return ex["mu_pred"] + K @ bearing_residual(ex["z_noisy"].ravel(), ex["z_hat"].ravel())


def _ref_04_2():
    from ekfteach.lecture.example import worked_example
    from ekfteach.core.filter import LectureEKF
    ex = worked_example()
    batch = LectureEKF(ex["mu0"], np.eye(3), ex["R"], ex["Q"])
    batch.predict(ex["u"])
    batch.update_batch(ex["z_noisy"], ex["landmarks"])
    return np.max(np.abs(_incremental(Sigma0=np.eye(3)).mu - batch.mu))


def _straight(**options):
    from ekfteach.studies.simulation import straight_line_run
    return straight_line_run(0, n_steps=20, step_length=1.0, **options)


def _ref_05_4():
    from ekfteach.studies.simulation import LANDMARKS
    run = _straight(sensing_range=3.0, landmarks=np.vstack([LANDMARKS, [[11.0, 0.5]]]))
    return max(np.sqrt(S[1, 1]) for S in run["Sigma_hat"])


def _ref_07_1():
    from ekfteach.studies.consistency import fractions, monte_carlo
    from ekfteach.studies.simulation import CONTROL_COV as FIGURE1_CONTROL_COV
    mc = monte_carlo(400, seed=2026, control_cov=FIGURE1_CONTROL_COV)
    return fractions(mc["nees"], mc["nees_bounds"])["above"]


def _ref_07_3():
    from ekfteach.studies.consistency import CONTROL_COV, fractions, monte_carlo
    mc = monte_carlo(60, seed=2026, filter_control_cov=np.diag([CONTROL_COV[0, 0], 0.1 * CONTROL_COV[1, 1]]))
    return fractions(mc["nis"], mc["nis_bounds"])["above"]


def _chi2_bounds_30():
    from ekfteach.studies.consistency import chi2_bounds
    return chi2_bounds(90, 30)


def _ref_08_1():
    from ekfteach.presentation.ellipse import inside_fraction
    from ekfteach.core.filter import LectureEKF
    from ekfteach.studies.simulation import sample_motion
    u, R = np.array([3.0, 0.0]), np.diag([0.01, 0.2 ** 2])
    ekf = LectureEKF(np.zeros(3), np.zeros((3, 3)), R, np.eye(2))
    ekf.predict(u)
    return inside_fraction(sample_motion(np.zeros(3), u, R, 4000, seed=0)[:, :2], ekf.mu[:2], ekf.Sigma[:2, :2])


def _ref_08_2():
    from ekfteach.studies.linearisation import posterior_check
    for prior_std in (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8):
        c = posterior_check(3.0, prior_std, seed=0)
        if c["gap"][0] > 3 * c["se"][0]:
            return prior_std
    return np.nan


def _ref_08_3():
    from ekfteach.core.filter import LectureEKF
    ekf = LectureEKF(np.zeros(3), np.diag([0.25, 0.25, 0.1]), np.eye(2), np.diag([0.001, 0.001]))
    for m in ([5.0, 0.0], [0.0, 5.0]):
        ekf.update_landmark(measure(np.zeros(3), m), m)
    return np.linalg.eigvalsh(ekf.Sigma)[-1]


def _first_sighting(sensing_range):
    from ekfteach.studies.simulation import straight_line_run
    run = straight_line_run(0, sensing_range=sensing_range)
    return next((k + 1 for k, seen in enumerate(run["seen"]) if 0 in seen), np.nan)


def _ref_06(which):
    from ekfteach.lecture import handout
    from ekfteach.lecture.errata import five_block_update, jacobian_with_q, measure_atan
    from ekfteach.lecture.example import MEASUREMENT_COV
    P, L = handout.PRINTED, handout.LANDMARKS
    if which == 1:
        args = (P["mu_pred"], P["Sigma_pred"], P["z_noisy"], L, MEASUREMENT_COV)
        return five_block_update(*args, n1=[0.05, -0.02])["mu"] - five_block_update(*args)["mu"]
    H = np.vstack([jacobian_with_q(P["mu_pred"], m, 41.0) for m in L])
    z_hat = np.concatenate([measure_atan(P["mu_pred"], m) for m in L])
    K = P["Sigma_pred"] @ H.T @ np.linalg.inv(H @ P["Sigma_pred"] @ H.T + np.kron(np.eye(len(L)), MEASUREMENT_COV))
    return P["mu_pred"] + K @ (P["z_noisy"].ravel() - z_hat)


#: key -> (what the answer is, reference function, absolute tolerance)
ANSWERS = {
    "01.1": ("Sigma_hat after u = [1, pi/2]", _ref_01_1, 1e-6),
    "01.2": ("fraction of samples inside the 95 % ellipse, heading variance 1, seed 0", _ref_01_2, 0.005),
    "01.3": ("Sigma_yy after 3 predictions", _ref_01_3, 1e-6),
    "02.1": ("H for the landmark at (1, 5)", _ref_02_1, 1e-6),
    "02.2": ("the bearing psi in rad", _ref_02_2, 1e-4),
    "02.3": ("the bearing row of H at half the distance", _ref_02_3, 1e-4),
    "03.1": ("mu after the landmarks in reverse order", lambda: _incremental(order=slice(None, None, -1)).mu, 1e-6),
    "03.2": ("std x before / after the first landmark, with 10 Q", _ref_03_2, 1e-3),
    "03.3": ("largest eigenvalue of the (x, y) block after landmark 1",
             lambda: np.linalg.eigvalsh(_incremental(n=1).Sigma[:2, :2])[-1], 1e-6),
    "04.1": ("batch mu with correlated range noise", _ref_04_1, 1e-6),
    "04.2": ("largest |mu_incremental - mu_batch| with Sigma0 = I", _ref_04_2, 1e-6),
    "05.2": ("std y after 20 steps without a landmark", lambda: np.sqrt(_straight(sensing_range=0.5)["Sigma"][-1][1, 1]),
             1e-3),
    "05.4": ("largest std y after a prediction, three landmarks", _ref_05_4, 1e-3),
    "06.1": ("how far the batch mu moves with n1 = [0.05, -0.02]", lambda: _ref_06(1), 1e-6),
    "06.2": ("mu of the four-block update with atan and the stale q", lambda: _ref_06(2), 1e-6),
    "07.1": ("fraction of NEES steps above the bound, Figure 1 heading noise, 400 runs", _ref_07_1, 1e-6),
    "07.2": ("NEES bounds for 30 runs", _chi2_bounds_30, 1e-3),
    "07.3": ("fraction of NIS steps above the bound, heading variance x 0.1", _ref_07_3, 1e-6),
    "08.1": ("fraction inside the 95 % ellipse, u = [3, 0], heading std 0.2, seed 0", _ref_08_1, 0.001),
    "08.2": ("the first prior std (of 0.1 ... 0.8) with an x gap above 3 standard errors", _ref_08_2, 1e-9),
    "08.3": ("largest eigenvalue after two landmarks", _ref_08_3, 1e-6),
    "09.1": ("the first step that sees landmark 1 with a sensing range of 2 m", lambda: _first_sighting(2.0),
             1e-9),
}


def check_answer(key, answer):
    """Check a notebook exercise's numeric ``answer`` (``key`` "NN.k", see :data:`ANSWERS`).

    ``None`` is "not answered yet"; a wrong answer is told which entry is off, not what it should be.
    """
    if key not in ANSWERS:
        raise ValueError(f"key must be one of {', '.join(ANSWERS)}, got {key!r}")
    what, reference, tol = ANSWERS[key]
    if answer is None:
        return Check(False, f"exercise {key}: not answered yet ({what})")
    want = np.asarray(reference(), dtype=float)
    try:  # "0.51" or True is not a number a student worked out; 10**400 is no float
        got = np.asarray(answer)
        if got.dtype.kind not in "iuf":
            raise TypeError(got.dtype)
        got = got.astype(float)
    except (TypeError, ValueError):
        return Check(False, f"exercise {key}: the answer should be a number or an array of numbers, got {type(answer).__name__}")
    if got.shape != want.shape:
        return Check(False, f"exercise {key}: the answer should have shape {want.shape}, got {got.shape} ({what})")
    if not np.all(np.isfinite(got)):
        return Check(False, f"exercise {key}: the answer holds NaN or inf ({what})")
    bad = np.argwhere(np.abs(got - want) > tol)
    if len(bad):
        where = "" if want.ndim == 0 else " at entry " + ", ".join(str(int(i) + 1) for i in bad[0]) + " (from 1)"
        return Check(False, f"exercise {key}: not yet{where}; off by more than {number(tol, 2)} ({what})")
    return Check(True, f"exercise {key}: right ({what}, to {number(tol, 2)})")
