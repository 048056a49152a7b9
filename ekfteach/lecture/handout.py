"""The handout's printed numbers, transcribed once, exactly as printed.

Source: the lecture handout *EKF Localization - Worked out example*, section 2 ("Example of EKF").
These are the handout's claims, not results: nothing in ekfteach uses them as an answer.
They are compared against computed values (notebook 06, ``ekfteach.lecture.errata``), and a few
are inputs of the worked example where the handout gives no other source (its noisy readings).
Bearings are in the handout's atan convention (M2). Where a value is wrong, the comment beside
it names the mistake, as listed in the project's errata document ``docs/errata.md``.
"""
import numpy as np

#: Section 2.1, "Motion model": mu0, Sigma0, u1, R, the control noise c and u_actual.
MU0 = np.array([0.0, 0.0, 0.0])
SIGMA0 = np.zeros((3, 3))
U1 = np.array([1.0, 0.0])
R = np.diag([0.01, 0.01])

#: Section 2.2, m: one row (m_x, m_y) per landmark, numbered 1..4 in this order.
LANDMARKS = np.array([[5.0, 5.0], [-5.0, 5.0], [-5.0, -5.0], [5.0, -5.0]])

#: Every printed number as the handout prints it: rows split by ";", blocks (H^1..H^4) by "|".
#: The text keeps the printed precision (0.10 is not 0.1), which the verdicts need.
PRINTED_TEXT = {
    # section 2.1
    "c": "0.017 -0.013",  # M1: typo, u_actual below needs phi noise -0.103
    "u_actual": "1.017 -0.103",
    "mu_pred": "1 0 0",
    "true_pose": "1.012 -0.1044 -0.1028",  # rounded from an unprinted control noise (M1)
    "F": "1 0 0; 0 1 1; 0 0 1",
    "G": "1 0; 0 1; 0 1",
    "Sigma_pred": "0.01 0 0; 0 0.01 0.01; 0 0.01 0.01",
    # section 2.2; printed as 8-vectors [r1, psi1, ..., r4, psi4], kept here as (4, 2)
    "z_true": "6.48 1.01; 7.89 -0.60; 7.75 0.79; 6.31 -0.78",  # M2: atan
    "z_noisy": "6.43 0.97; 7.91 -0.65; 7.73 0.77; 6.33 -0.77",  # M2: atan
    "z_hat": "7.81 -0.69; 7.81 0.69; 6.40 -0.89; 6.40 -0.89",  # M2, M3
    "H": (  # M3, M4: blocks of landmarks 2, 3, 4, 4 with q = 41
        "0.94 -0.78 0; 0.12 0.15 -1 | 0.94 0.78 0; -0.12 0.15 -1 | "
        "-0.62 0.78 0; -0.12 -0.098 -1 | -0.62 0.78 0; -0.12 -0.098 -1"
    ),
    "K1": "-0.17 0.04; -0.08 -0.11; -0.08 -0.11",  # M7
    "mu1": "2.6813 1.2049 1.2049",  # M7
    "Sigma1": (  # M7
        "0.00029 1.04852e-6 1.04852e-6; 1.04852e-6 9.90978e-5 9.90978e-5; 1.04852e-6 9.90978e-5 9.90978e-5"
    ),
    "mu4": "1.75 0.75 0.75",  # M8: a copy of the batch mu
    "Sigma4": (  # M8: a copy of the batch Sigma
        "0.00032 1.3953e-5 1.3953e-5; 1.3953e-5 0.000122 0.000122; 1.3953e-5 0.000122 0.000122"
    ),
    "K_batch": (  # M3, M6
        "0.29 0.03 0.31 -0.05 -0.19 -0.05 -0.19 -0.05; "
        "-0.08 -0.10 0.10 -0.10 0.09 -0.14 0.09 -0.14; "
        "-0.08 -0.10 0.10 -0.10 0.09 -0.14 0.09 -0.14"
    ),
    "mu_batch": "1.75 0.75 0.75",  # M3, M6
    "Sigma_batch": (  # M5, M6
        "0.00032 1.3953e-5 1.3953e-5; 1.3953e-5 0.000122 0.000122; 1.3953e-5 0.000122 0.000122"
    ),
}


def decimals_shown(token):
    """Decimals a printed number shows: ``"0.10"`` -> 2, ``"1.04852e-6"`` -> 11, ``"0"`` -> 0."""
    mantissa, _, exponent = token.lower().partition("e")
    shown = len(mantissa.partition(".")[2])
    return max(0, shown - int(exponent or 0))


def _parse(text, convert):
    blocks = [[[convert(t) for t in row.split()] for row in block.split(";")] for block in text.split("|")]
    arr = np.array(blocks if len(blocks) > 1 else blocks[0], dtype=float)
    return arr[0] if arr.shape[0] == 1 and ";" not in text else arr


#: The printed numbers as float arrays.
PRINTED = {k: _parse(v, float) for k, v in PRINTED_TEXT.items()}
#: How many decimals each printed number shows (same shapes as PRINTED).
PRINTED_DECIMALS = {k: _parse(v, decimals_shown) for k, v in PRINTED_TEXT.items()}
