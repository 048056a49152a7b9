"""The handout's mistakes, reproduced by computation (docs/errata.md).

Each function runs one mistaken computation, so that its output can be set beside the
printed digits and beside the correct value (notebook 06). None of these is used by the
filter itself.
"""
import numpy as np

from ekfteach.lecture import handout
from ekfteach.lecture.example import MEASUREMENT_COV, reference_readings, worked_example
from ekfteach.core.models import measurement_jacobian
from ekfteach.core.validation import as_array, as_covariance, as_landmark


def measure_atan(mu, landmark):
    """M2: ``[sqrt(q), atan(dy/dx) - theta]``, the handout's bearing, wrong by pi when dx < 0."""
    mu = as_array(mu, "mu", (3,))
    dx, dy = as_landmark(landmark, "landmark", mu) - mu[:2]
    with np.errstate(divide="ignore"):  # dx = 0: atan(+-inf) = +-pi/2, what a calculator's limit gives
        return np.array([np.hypot(dx, dy), np.arctan(dy / dx) - mu[2]])


def box_jacobian(mu, landmark):
    """Step 11 exactly as the box prints it: ``(1/q) [[sqrt(q) dx, -sqrt(q) dy, 0], [dy, dx, -1]]``."""
    mu = as_array(mu, "mu", (3,))
    dx, dy = as_landmark(landmark, "landmark", mu) - mu[:2]
    q = dx * dx + dy * dy
    return np.array([[np.sqrt(q) * dx, -np.sqrt(q) * dy, 0.0], [dy, dx, -1.0]]) / q


def jacobian_with_q(mu, landmark, q):
    """M4: the textbook H of step 11, but with a given (stale) ``q`` instead of this landmark's."""
    mu = as_array(mu, "mu", (3,))
    dx, dy = as_landmark(landmark, "landmark", mu) - mu[:2]
    sq = np.sqrt(q)
    return np.array([[-dx / sq, -dy / sq, 0.0], [dy / q, -dx / q, -1.0]])


def _gain(Sigma, H, Q):
    return Sigma @ H.T @ np.linalg.inv(H @ Sigma @ H.T + Q)


def five_block_update(mu_hat, Sigma_hat, z, landmarks, Q, n1=(0.0, 0.0)):
    """M3, M4, M6: the batch update that produced the handout's printed numbers.

    Five 2-row blocks: H and z_hat for landmarks [1, 2, 3, 4, 4] (atan bearings, one stale q,
    that of landmark 1, for every block), readings [n1, z1, z2, z3, z4]: each reading is paired
    with the next landmark's prediction. No innovation is wrapped.

    Returns
    -------
    dict
        ``H`` (10, 3), ``z_hat`` (10,), ``z`` (10,), ``K`` (3, 10), ``mu``, ``Sigma``.
        The handout's printed z_hat, H^1..H^4 and 3x8 K are blocks 2..5 (``K[:, 2:]``).
    """
    mu_hat = as_array(mu_hat, "mu_hat", (3,))
    Sigma_hat = as_covariance(Sigma_hat, "Sigma_hat", 3)
    z = as_array(z, "z", (None, 2))
    landmarks = as_array(landmarks, "landmarks", (len(z), 2))
    Q = as_covariance(Q, "Q", 2)
    order = list(range(len(landmarks))) + [len(landmarks) - 1]
    q_stale = float(np.sum((landmarks[0] - mu_hat[:2]) ** 2))
    H = np.vstack([jacobian_with_q(mu_hat, landmarks[i], q_stale) for i in order])
    z_hat = np.concatenate([measure_atan(mu_hat, landmarks[i]) for i in order])
    z_stacked = np.concatenate([as_array(n1, "n1", (2,)), z.ravel()])
    K = _gain(Sigma_hat, H, np.kron(np.eye(len(order)), Q))
    return {
        "H": H, "z_hat": z_hat, "z": z_stacked, "K": K,
        "mu": mu_hat + K @ (z_stacked - z_hat),
        "Sigma": (np.eye(3) - K @ H) @ Sigma_hat,
    }


def leftover_landmark1_update(mu, Sigma, reading, landmark, Q):
    """M7: one more update with landmark 1, started from the batch result (the state was not reset).

    Linearised at ``mu`` with the textbook H, atan bearing, reading ``n1`` (the first block of the
    five-block measurement array, a noise-sized value, not a reading).
    """
    mu = as_array(mu, "mu", (3,))
    Sigma = as_covariance(Sigma, "Sigma", 3)
    H = measurement_jacobian(mu, landmark)
    K = _gain(Sigma, H, as_covariance(Q, "Q", 2))
    y = as_array(reading, "reading", (2,)) - measure_atan(mu, landmark)
    return {"K": K, "mu": mu + K @ y, "Sigma": (np.eye(3) - K @ H) @ Sigma}


def literal_box_update(mu_hat, Sigma_hat, z, landmarks, Q, measure_fn, jacobian_fn, residual):
    """Steps 12-15 read literally: every gain from the prior, then the corrections summed.

    ``mu = mu_hat + sum_i K^i (z^i - z_hat^i)``, ``Sigma = (I - sum_i K^i H^i) Sigma_hat``,
    with ``K^i = Sigma_hat H^iT (H^i Sigma_hat H^iT + Q)^-1`` (step 12 with + Q). Each landmark
    is counted as if it were the only one, so the state is over-corrected and Sigma can lose
    positive semi-definiteness.
    """
    mu_hat = as_array(mu_hat, "mu_hat", (3,))
    Sigma_hat = as_covariance(Sigma_hat, "Sigma_hat", 3)
    dmu, KH = np.zeros(3), np.zeros((3, 3))
    for z_i, m in zip(as_array(z, "z", (None, 2)), as_array(landmarks, "landmarks", (None, 2))):
        H = jacobian_fn(mu_hat, m)
        K = _gain(Sigma_hat, H, Q)
        dmu += K @ residual(z_i, measure_fn(mu_hat, m))
        KH += K @ H
    return {"mu": mu_hat + dmu, "Sigma": (np.eye(3) - KH) @ Sigma_hat}


def verdict(key, computed):
    """Compare the handout's printed ``key`` with a computed array, at the printed precision.

    Returns ``"agrees"`` when every element rounds to the printed digits, ``"agrees to the last
    digit"`` when some differ by at most one unit of the last printed digit (truncated rather
    than rounded, or computed from rounded inputs), and ``"differs"`` otherwise.

    >>> verdict("Sigma_pred", np.array([[0.01, 0, 0], [0, 0.01, 0.01], [0, 0.01, 0.01]]))
    'agrees'
    >>> verdict("mu_batch", np.array([1.0166, -0.0844, -0.0844]))
    'differs'
    """
    printed = handout.PRINTED[key]
    computed = np.asarray(computed, dtype=float)
    if printed.shape != computed.shape:
        raise ValueError(f"computed has shape {computed.shape}, printed {key} has shape {printed.shape}")
    unit = 10.0 ** -handout.PRINTED_DECIMALS[key]
    gap = np.abs(printed - computed)
    if np.all(gap <= 0.5 * unit * (1 + 1e-9)):
        return "agrees"
    if np.all(gap <= unit * (1 + 1e-9)):
        return "agrees to the last digit"
    return "differs"


def audit():
    """Every printed quantity of the handout: printed, correct, the mistaken computation, verdicts.

    Correct values are the reference case (:func:`ekfteach.lecture.example.worked_example`); the
    mistaken computations start from the handout's printed inputs.

    Returns
    -------
    list of dict
        ``key`` (in :data:`ekfteach.lecture.handout.PRINTED`), ``what``, ``mistake`` (docs/errata.md label or
        ""), ``printed``, ``correct``, ``reproduced`` (None where no mistake is involved),
        ``verdict_correct`` and ``verdict_reproduced`` (see :func:`verdict`), ``note``.
    """
    P, L = handout.PRINTED, handout.LANDMARKS
    ex = worked_example()
    five = five_block_update(P["mu_pred"], P["Sigma_pred"], P["z_noisy"], L, MEASUREMENT_COV)
    leftover = leftover_landmark1_update(five["mu"], five["Sigma"], [0.0, 0.0], L[0], MEASUREMENT_COV)
    rows = [
        ("c", "control noise c", "M1", ex["c"], None, "typo: u_actual - u1 = [0.017, -0.103]"),
        ("u_actual", "u_actual = u1 + c", "", ex["u_actual"], None, ""),
        ("mu_pred", "mu_hat, step 2", "", ex["mu_pred"], None, ""),
        ("true_pose", "true pose", "M1", ex["true_pose"], None,
         "printed pose needs phi noise of about -0.1028; u_actual gives -0.103"),
        ("F", "F, step 3", "", ex["F"], None, ""),
        ("G", "G, step 4", "", ex["G"], None, ""),
        ("Sigma_pred", "Sigma_hat, step 5", "", ex["Sigma_pred"], None, ""),
        ("z_true", "noise-free z", "M2", ex["z_true"],
         np.array([measure_atan(P["true_pose"], m) for m in L]), "atan(dy/dx) from the printed true pose"),
        ("z_noisy", "noisy z (an input)", "M2", reference_readings(), None,
         "atan bearings; landmarks 2 and 3 converted by + pi for the reference case"),
        ("z_hat", "z_hat, steps 8-10", "M2, M3", ex["z_hat"], five["z_hat"][2:].reshape(-1, 2),
         "blocks 2-5 of the five-block arrays: landmarks 2, 3, 4, 4, atan"),
        ("H", "H^1..H^4, step 11", "M3, M4", ex["H"], five["H"][2:].reshape(-1, 2, 3),
         "blocks 2-5, landmarks 2, 3, 4, 4, all with q = 41"),
        ("K_batch", "batch K (3x8)", "M3, M6", ex["batch"]["K"], five["K"][:, 2:], "columns 3-10 of the 3x10 gain"),
        ("mu_batch", "batch mu", "M6", ex["batch"]["mu"], five["mu"], "five-block update with n1 = 0"),
        ("Sigma_batch", "batch Sigma", "M5, M6", ex["batch"]["Sigma"], five["Sigma"], "Q = diag(0.001, 0.001)"),
        ("K1", "incremental K^1", "M7", ex["incremental"][0]["K"], leftover["K"],
         "one more landmark-1 update after the batch, from the batch result"),
        ("mu1", "incremental mu^1", "M7", ex["incremental"][0]["mu"], leftover["mu"],
         "depends on the unknown n1 (0 here): same size only"),
        ("Sigma1", "incremental Sigma^1", "M7", ex["incremental"][0]["Sigma"], leftover["Sigma"],
         "Sigma_xx and Sigma_yy match to about 4 digits"),
        ("mu4", "incremental mu^4", "M8", ex["incremental"][3]["mu"], five["mu"], "a copy of the batch mu"),
        ("Sigma4", "incremental Sigma^4", "M8", ex["incremental"][3]["Sigma"], five["Sigma"],
         "a copy of the batch Sigma"),
    ]
    return [{
        "key": key, "what": what, "mistake": mistake, "printed": P[key], "correct": correct,
        "reproduced": reproduced, "verdict_correct": verdict(key, correct),
        "verdict_reproduced": None if reproduced is None else verdict(key, reproduced), "note": note,
    } for key, what, mistake, correct, reproduced, note in rows]
