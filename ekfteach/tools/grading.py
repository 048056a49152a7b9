"""Grading a student's hand-worked example, and naming the known mistake that produced it.

A student redoes the worked example (:func:`ekfteach.lecture.example.worked_example`, the reference case
or the exercise ``example --seed N`` drew) and writes the numbers into an answers file with the
keys and shapes of ``example --format json``: ``mu_pred``, ``Sigma_pred`` (steps 2-5), ``z_hat``,
``H`` (steps 8-11 at the predicted pose), ``incremental`` (4 x ``{z_hat, H, S, K, mu, Sigma}``:
steps 8-15 for each landmark, z_hat and H at the estimate before it, mu and Sigma after it) and
``batch`` (``{H, S, K, mu, Sigma}``). Any subset may be given; a quantity
left out or left ``null`` is not graded.

Tolerance (:func:`entry_tolerance`): an entry ``g`` of a quantity whose expected value is ``e``
is right when ``|g - e| <= 0.5 * 10**(floor(log10(max(|e|, f))) - (digits - 1))`` with
``f = s * 10**(1 - digits)`` and ``s`` the largest ``|entry|`` of the expected quantity: half a
unit in the ``digits``-th significant digit of ``e`` (4 by default), where entries smaller than
``f`` (a thousandth of ``s`` for 4 digits) count as having size ``f``, so that 0 is right for a
true 0 computed as 1e-18. Bearings and headings are compared modulo 2 pi.

Diagnosis (:func:`grade`): each known mistake (:data:`MISTAKES`) is switched on, alone, in one
computation of the whole example (:func:`worked_with`); a mistake reproduces a wrong quantity
when the student's value is right against that computation by the same tolerance (it agrees with
it to ``digits`` significant digits). A mistake whose computation changes none of the quantities
given cannot be seen there, and the grade says so instead of claiming it.
"""
import json
import math
import os
import sys

import numpy as np
from scipy.linalg import block_diag

from ekfteach.lecture.errata import box_jacobian, literal_box_update, measure_atan
from ekfteach.lecture.example import worked_example
from ekfteach.core.filter import bearing_residual
from ekfteach.core.models import measure, measurement_jacobian, motion, motion_jacobians, wrap_angle
from ekfteach.tools.files import replace_all

#: The known mistakes, by id, in the order a student meets them in Algorithm 1.
MISTAKES = {
    "squared_cov": "R and Q entries squared (the box's sigma names read as standard deviations)",
    "atan": "bearing by atan(dy/dx) instead of atan2 (step 10)",
    "degrees": "bearings in degrees (z_hat and the bearing innovation)",
    "box_H": "step 11 as printed in the box (other signs, -1 divided by q)",
    "minus_Q": "step 12 with H Sigma H^T - Q",
    "no_wrap": "bearing innovation z - z_hat not wrapped to [-pi, pi)",
    "no_relinearise": "each incremental update takes z_hat and H at the predicted pose, not at the current estimate",
    "literal_sum": "steps 12-15 read literally: every gain from the prior, corrections summed",
}

#: Significant digits a hand-worked number must have right (see :func:`entry_tolerance`).
DIGITS = 4

#: A wrong number right to this many significant digits is flagged ``near_expected``: rounded
#: intermediate values carried through (I - K H) lose about two digits, a mistake loses more.
NEAR_DIGITS = 2

N_LANDMARKS = 4

#: An answers file longer than this is not one (a filled template is a few thousand characters).
MAX_FILE_CHARS = 10 ** 6

#: The graded keys of one incremental step and of the batch update, in the order of Algorithm 1.
STEP_KEYS = ("z_hat", "H", "S", "K", "mu", "Sigma")
BATCH_KEYS = ("H", "S", "K", "mu", "Sigma")


def quantity_shapes(n=N_LANDMARKS):
    """Every graded quantity, by path, with its shape, in the order of Algorithm 1.

    Incremental steps come before the batch update, as in the handout.

    >>> list(quantity_shapes())[:6]
    ['mu_pred', 'Sigma_pred', 'z_hat', 'H', 'incremental[0].z_hat', 'incremental[0].H']
    """
    shapes = {"mu_pred": (3,), "Sigma_pred": (3, 3), "z_hat": (n, 2), "H": (n, 2, 3)}
    step = {"z_hat": (2,), "H": (2, 3), "S": (2, 2), "K": (3, 2), "mu": (3,), "Sigma": (3, 3)}
    for i in range(n):
        shapes.update({f"incremental[{i}].{k}": step[k] for k in STEP_KEYS})
    batch = {"H": (2 * n, 3), "S": (2 * n, 2 * n), "K": (3, 2 * n), "mu": (3,), "Sigma": (3, 3)}
    shapes.update({f"batch.{k}": batch[k] for k in BATCH_KEYS})
    return shapes


def flatten(ex):
    """The graded quantities of a worked example (or an answers dict) as ``{path: array}``."""
    flat = {"mu_pred": ex["mu_pred"], "Sigma_pred": ex["Sigma_pred"], "z_hat": ex["z_hat"], "H": ex["H"]}
    for i, step in enumerate(ex["incremental"]):
        flat.update({f"incremental[{i}].{k}": step[k] for k in STEP_KEYS})
    flat.update({f"batch.{k}": ex["batch"][k] for k in BATCH_KEYS})
    return {k: np.asarray(v, dtype=float) for k, v in flat.items()}


def template_json(seed=None, n=N_LANDMARKS):
    """:func:`answer_template` as JSON text with one matrix row per line, to fill in by hand."""
    def dump(v, indent):
        pad = " " * indent
        if isinstance(v, dict):
            items = [f'{pad} "{k}": {dump(x, indent + 1).lstrip()}' for k, x in v.items()]
            return pad + "{\n" + ",\n".join(items) + "\n" + pad + "}"
        if isinstance(v, list) and v and isinstance(v[0], (list, dict)):
            return pad + "[\n" + ",\n".join(dump(x, indent + 1) for x in v) + "\n" + pad + "]"
        return pad + json.dumps(v)

    return dump(answer_template(seed, n), 0) + "\n"


def answer_template(seed=None, n=N_LANDMARKS):
    """A blank answers file: every quantity with ``null`` entries in its shape, and the seed.

    >>> answer_template(3)["mu_pred"]
    [None, None, None]
    """
    def blank(shape):
        return [blank(shape[1:]) for _ in range(shape[0])] if shape else None

    sh = quantity_shapes(n)
    return {
        "seed": seed,
        "mu_pred": blank(sh["mu_pred"]), "Sigma_pred": blank(sh["Sigma_pred"]),
        "z_hat": blank(sh["z_hat"]), "H": blank(sh["H"]),
        "incremental": [{k: blank(sh[f"incremental[{i}].{k}"]) for k in STEP_KEYS} for i in range(n)],
        "batch": {k: blank(sh[f"batch.{k}"]) for k in BATCH_KEYS},
    }


# ---------------------------------------------------------------------------------------------
# Reading an answers file


class AnswersError(ValueError):
    """A bad answers file; ``str`` names the key (``incremental[2].Sigma``) and what is wrong."""


def _entries(value, shape, key):
    """``value`` (nested lists) as a float array of ``shape``, or None when every entry is null."""
    if value is None:
        return None
    flat = []

    def walk(v, dims, where):
        if not dims:
            if v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)):
                if v is not None and not (abs(v) <= sys.float_info.max):  # NaN, inf, an int beyond any float
                    raise AnswersError(f"{key}{where}: {_short(v)} is not a finite number")
                flat.append(v)
                return
            raise AnswersError(f"{key}{where}: {json.dumps(v)} is not a number")
        if not isinstance(v, list) or len(v) != dims[0]:
            got = f"a list of {len(v)}" if isinstance(v, list) else json.dumps(v)
            raise AnswersError(f"{key}{where}: expected a list of {dims[0]}, got {got} (shape {'x'.join(map(str, shape))})")
        for j, item in enumerate(v):
            walk(item, dims[1:], f"{where}[{j}]")

    walk(value, shape, "")
    missing = sum(v is None for v in flat)
    if missing == len(flat):
        return None
    if missing:
        raise AnswersError(f"{key}: {missing} of {len(flat)} entries are null; fill them all or leave them all null")
    return np.array(flat, dtype=float).reshape(shape)


def _short(v):
    """``v`` as text for a message: one line, at most 40 characters."""
    text = str(v)
    return text if len(text) <= 40 else f"{text[:20]}...({len(text)} characters)"


def _check_keys(obj, allowed, where):
    if not isinstance(obj, dict):
        raise AnswersError(f"{where or 'the file'}: expected a JSON object, got {json.dumps(obj)[:40]}")
    for k in obj:
        if k not in allowed:
            raise AnswersError(f"{where + '.' if where else ''}{k}: unknown key (known: {', '.join(allowed)})")


def parse_answers(data, n=N_LANDMARKS):
    """Validate a loaded answers file: ``(seed, {path: array})`` with only the quantities given.

    Raises
    ------
    AnswersError
        Naming the key: unknown keys, wrong shapes, partly filled quantities, entries that are
        not finite numbers (strings, booleans, NaN, inf).

    >>> parse_answers({"mu_pred": [1, 0, 0], "batch": {"mu": None}})[1]
    {'mu_pred': array([1., 0., 0.])}
    >>> parse_answers({"mu_pred": [1, 0, "0"]})
    Traceback (most recent call last):
    ...
    ekfteach.tools.grading.AnswersError: mu_pred[2]: "0" is not a number
    """
    shapes = quantity_shapes(n)
    _check_keys(data, ["seed", "mu_pred", "Sigma_pred", "z_hat", "H", "incremental", "batch"], "")
    seed = data.get("seed")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
        raise AnswersError(f"seed: {json.dumps(seed)} is not a whole number >= 0 or null")
    given = {}
    for key in ("mu_pred", "Sigma_pred", "z_hat", "H"):
        given[key] = _entries(data.get(key), shapes[key], key)
    steps = data.get("incremental")
    if steps is not None:
        if not isinstance(steps, list) or len(steps) != n:
            raise AnswersError(f"incremental: expected a list of {n} objects {{{', '.join(STEP_KEYS)}}}, one per landmark")
        for i, step in enumerate(steps):
            if step is None:
                continue
            _check_keys(step, STEP_KEYS, f"incremental[{i}]")
            for k in STEP_KEYS:
                key = f"incremental[{i}].{k}"
                given[key] = _entries(step.get(k), shapes[key], key)
    batch = data.get("batch")
    if batch is not None:
        _check_keys(batch, BATCH_KEYS, "batch")
        for k in BATCH_KEYS:
            given[f"batch.{k}"] = _entries(batch.get(k), shapes[f"batch.{k}"], f"batch.{k}")
    return seed, {k: v for k, v in given.items() if v is not None}


def load_answers(path, n=N_LANDMARKS):
    """Read and validate an answers file (see :func:`parse_answers`); errors name the file's key."""
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read(MAX_FILE_CHARS + 1)
    except OSError as exc:
        raise AnswersError(f"cannot read it ({exc.strerror})") from None
    except UnicodeDecodeError as exc:  # a word-processor file, or a UTF-16 export
        raise AnswersError(f"not JSON (not UTF-8 text: {exc.reason} at byte {exc.start})") from None
    if len(text) > MAX_FILE_CHARS:
        raise AnswersError(f"not an answers file (more than {MAX_FILE_CHARS} characters; a filled template has about 6000)")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise AnswersError(f"not JSON ({exc})") from None
    except RecursionError:  # [[[[... nested deeper than the parser's stack
        raise AnswersError("not an answers file (lists nested far deeper than a 3 x 3 matrix)") from None
    return parse_answers(data, n)


# ---------------------------------------------------------------------------------------------
# The example with one mistake switched on


def _measure_degrees(mu, landmark):
    r, psi = measure(mu, landmark)
    return np.array([r, np.degrees(psi)])


def _residual_degrees(z, z_hat):
    # the reading's bearing converted to degrees too; the innovation wrapped to [-180, 180)
    y = np.array([z[0] - z_hat[0], np.degrees(z[1]) - z_hat[1]])
    y[1] = (y[1] + 180.0) % 360.0 - 180.0
    return y


def _plain_residual(z, z_hat):
    return np.asarray(z, dtype=float) - z_hat


def _stacked_residual(residual, z, z_hat):
    return np.concatenate([residual(z[2 * i:2 * i + 2], z_hat[2 * i:2 * i + 2]) for i in range(len(z) // 2)])


def worked_with(ex, mistake=None):
    """The graded quantities of the example ``ex``, recomputed from its inputs with one mistake.

    ``ex`` is a :func:`ekfteach.lecture.example.worked_example`; its inputs ``mu0, Sigma0, u, R, Q,
    landmarks, z_noisy`` are used, its results are not. ``mistake=None`` computes Algorithm 1
    correctly (the test suite checks that this agrees with ``ex``), so that each mistake's
    effect is that mistake alone. The handout's own mistaken pieces are :mod:`ekfteach.lecture.errata`'s
    (``measure_atan``, ``box_jacobian``, ``literal_box_update``).

    Parameters
    ----------
    ex : dict
        A worked example.
    mistake : str or None
        A key of :data:`MISTAKES`.

    Returns
    -------
    dict
        ``{path: array}`` as :func:`flatten`.
    """
    if mistake is not None and mistake not in MISTAKES:
        raise ValueError(f"mistake must be one of {', '.join(MISTAKES)}; got {mistake!r}")
    R, Q = ex["R"], ex["Q"]
    if mistake == "squared_cov":
        R, Q = R ** 2, Q ** 2
    h = {"atan": measure_atan, "degrees": _measure_degrees}.get(mistake, measure)  # steps 8-10
    jac = box_jacobian if mistake == "box_H" else measurement_jacobian  # step 11
    residual = {"no_wrap": _plain_residual, "degrees": _residual_degrees}.get(mistake, bearing_residual)
    sign = -1.0 if mistake == "minus_Q" else 1.0  # step 12: S = H Sigma H^T + Q

    def innovation_cov(Sigma, H, Qm):
        return H @ Sigma @ H.T + sign * Qm

    F, G = motion_jacobians(ex["mu0"], ex["u"])  # steps 2-5
    mu_pred = motion(ex["mu0"], ex["u"])
    Sigma_pred = F @ ex["Sigma0"] @ F.T + G @ R @ G.T
    z, landmarks = ex["z_noisy"], ex["landmarks"]
    H_pred = np.array([jac(mu_pred, m) for m in landmarks])
    z_hat = np.array([h(mu_pred, m) for m in landmarks])
    out = {"mu_pred": mu_pred, "Sigma_pred": Sigma_pred, "z_hat": z_hat, "H": H_pred}

    if mistake == "literal_sum":
        # each landmark alone against the prior; incremental[i] holds the partial sums after 1..i+1,
        # the batch the whole sum with the K^i side by side (and the S^i on the diagonal)
        S_i = [innovation_cov(Sigma_pred, H, Q) for H in H_pred]
        K_i = [Sigma_pred @ H.T @ np.linalg.inv(S) for H, S in zip(H_pred, S_i)]
        for i in range(len(landmarks)):
            part = literal_box_update(mu_pred, Sigma_pred, z[:i + 1], landmarks[:i + 1], Q, h, jac, residual)
            out.update(_step(i, z_hat[i], H_pred[i], S_i[i], K_i[i], part["mu"], part["Sigma"]))
        out.update({"batch.H": np.vstack(H_pred), "batch.S": block_diag(*S_i), "batch.K": np.hstack(K_i),
                    "batch.mu": part["mu"], "batch.Sigma": part["Sigma"]})
        return out

    mu, Sigma = mu_pred, Sigma_pred  # incremental: steps 8-15 once per landmark
    for i, (z_i, m) in enumerate(zip(z, landmarks)):
        at = mu_pred if mistake == "no_relinearise" else mu
        H, zh = jac(at, m), h(at, m)
        S = innovation_cov(Sigma, H, Q)
        K = Sigma @ H.T @ np.linalg.inv(S)
        mu = mu + K @ residual(z_i, zh)
        mu[2] = wrap_angle(mu[2])
        Sigma = (np.eye(3) - K @ H) @ Sigma
        out.update(_step(i, zh, H, S, K, mu, Sigma))

    H = np.vstack(H_pred)  # batch: all landmarks at once at the predicted pose
    S = innovation_cov(Sigma_pred, H, np.kron(np.eye(len(landmarks)), Q))
    K = Sigma_pred @ H.T @ np.linalg.inv(S)
    mu = mu_pred + K @ _stacked_residual(residual, z.ravel(), z_hat.ravel())
    mu[2] = wrap_angle(mu[2])
    out.update({"batch.H": H, "batch.S": S, "batch.K": K, "batch.mu": mu,
                "batch.Sigma": (np.eye(3) - K @ H) @ Sigma_pred})
    return out


def _step(i, z_hat, H, S, K, mu, Sigma):
    values = dict(zip(STEP_KEYS, (z_hat, H, S, K, mu, Sigma)))
    return {f"incremental[{i}].{k}": v for k, v in values.items()}


# ---------------------------------------------------------------------------------------------
# Grading


def entry_tolerance(expected, digits=DIGITS):
    """Per-entry tolerance for a number worked to ``digits`` significant digits (module docstring).

    >>> entry_tolerance(np.array([1.0166, -0.0844, 0.0]))
    array([5.e-04, 5.e-06, 5.e-07])
    """
    e = np.abs(np.asarray(expected, dtype=float))
    size = np.maximum(e, e.max() * 10.0 ** (1 - digits))
    size = np.where(size > 0, size, 1.0)  # an all-zero quantity: 0 to `digits` decimals
    return 0.5 * 10.0 ** (np.floor(np.log10(size)) - (digits - 1))


def angle_entries(key, shape):
    """Where quantity ``key`` holds an angle in radians (bearings of z_hat, the heading of mu).

    >>> angle_entries("incremental[1].z_hat", (2,))
    array([False,  True])
    """
    mask = np.zeros(shape, dtype=bool)
    if key == "z_hat":
        mask[:, 1] = True
    elif key.endswith(".z_hat"):
        mask[1] = True
    elif key == "mu_pred" or key.endswith(".mu"):
        mask[2] = True
    return mask


def off_entries(given, expected, digits=DIGITS, key=""):
    """Boolean array: entries of ``given`` farther than :func:`entry_tolerance` from ``expected``.

    Angles (:func:`angle_entries` of ``key``) are compared modulo 2 pi: a bearing written as
    3.155 is -3.128.
    """
    gap = np.asarray(given, dtype=float) - expected
    angles = angle_entries(key, gap.shape)
    gap[angles] = (gap[angles] + np.pi) % (2 * np.pi) - np.pi
    # the tiny slack keeps a correctly rounded decimal (0.08445 for 0.084449999...) right
    return np.abs(gap) > entry_tolerance(expected, digits) * (1 + 1e-9)


def is_right(given, expected, digits=DIGITS, key=""):
    """Every entry of ``given`` within :func:`entry_tolerance` of ``expected`` (see :func:`off_entries`)."""
    return not off_entries(given, expected, digits, key).any()


def case_for(seed=None, **overrides):
    """The worked example of ``seed`` and every mistake's computation of it: ``(expected, {id: flat})``.

    ``overrides`` (``landmarks``, ``control_cov``, ``measurement_cov``) go to
    :func:`ekfteach.lecture.example.worked_example`, as ``example``'s options do.
    """
    ex = worked_example(seed, **overrides)
    return flatten(ex), {m: worked_with(ex, m) for m in MISTAKES}


def visible_mistakes(expected, mistaken, keys, digits=DIGITS):
    """The mistakes whose computation changes at least one of ``keys`` beyond the tolerance."""
    return [m for m in MISTAKES if any(not is_right(mistaken[m][k], expected[k], digits, k) for k in keys)]


def _check_given(given, shapes, digits):
    """Refuse what :func:`parse_answers` never returns: unknown keys, wrong shapes, non-numbers, bad ``digits``."""
    if isinstance(digits, bool) or not isinstance(digits, (int, np.integer)) or not 1 <= digits <= 17:
        raise ValueError(f"digits must be a whole number from 1 to 17, got {digits!r}")
    if not isinstance(given, dict):
        raise ValueError(f"given must be a dict {{key: array}} (see parse_answers), got {type(given).__name__}")
    for key, value in given.items():
        if key not in shapes:
            raise ValueError(f"given: {key!r} is not a graded quantity (known: {', '.join(shapes)})")
        arr = np.asarray(value)
        if arr.dtype.kind not in "iuf" or arr.shape != shapes[key] or not np.isfinite(arr).all():
            raise ValueError(f"given[{key!r}] must be finite real numbers of shape {shapes[key]}, "
                             f"got {arr.dtype} of shape {arr.shape}")


def grade(given, seed=None, digits=DIGITS, case=None):
    """Grade the quantities ``given`` (``{path: array}``, see :func:`parse_answers`).

    Returns
    -------
    dict
        ``seed``; ``quantities``: one dict per given quantity in the order of Algorithm 1 with
        ``key, right, expected, given, wrong_entries`` (index lists), ``reproduced_by`` (mistake
        ids; empty when right),
        ``near_expected`` (wrong, but right to :data:`NEAR_DIGITS` digits: rounding carried
        through?); ``right``, ``wrong``, ``given`` counts; ``first_wrong`` (a key or None);
        ``diagnosis``: mistake ids that reproduce at least one wrong quantity, most first;
        ``explains_all``: the diagnosed ids that reproduce every wrong quantity;
        ``unexplained``: wrong quantities no single mistake reproduces;
        ``not_visible``: mistakes that change none of the given quantities in this case.
    """
    expected, mistaken = case if case is not None else case_for(seed)
    shapes = quantity_shapes(len(expected["z_hat"]))
    _check_given(given, shapes, digits)
    rows = []
    for key in shapes:
        if key not in given:
            continue
        g, e = given[key], expected[key]
        bad = off_entries(g, e, digits, key)
        right = not bad.any()
        by = [] if right else [m for m in MISTAKES if is_right(g, mistaken[m][key], digits, key)]
        rows.append({"key": key, "right": right, "expected": e, "given": g, "wrong_entries": np.argwhere(bad).tolist(),
                     "reproduced_by": by, "near_expected": (not right) and is_right(g, e, NEAR_DIGITS, key)})
    wrong = [r for r in rows if not r["right"]]
    counts = {m: sum(m in r["reproduced_by"] for r in wrong) for m in MISTAKES}
    diagnosis = sorted((m for m in MISTAKES if counts[m]), key=lambda m: -counts[m])
    return {
        "seed": seed, "n_landmarks": len(expected["z_hat"]),
        "quantities": rows,
        "given": len(rows), "right": len(rows) - len(wrong), "wrong": len(wrong),
        "first_wrong": wrong[0]["key"] if wrong else None,
        "diagnosis": diagnosis,
        "explains_all": [m for m in diagnosis if counts[m] == len(wrong)],
        "unexplained": [r["key"] for r in wrong if not r["reproduced_by"]],
        "not_visible": [m for m in MISTAKES if m not in visible_mistakes(expected, mistaken, [r["key"] for r in rows], digits)],
    }


def grade_file(path, seed=None, digits=DIGITS, cache=None, overrides=None):
    """Load and grade one answers file; ``seed`` (if not None) must match the file's own.

    ``cache`` (a dict) keeps each seed's :func:`case_for` across the files of a class;
    ``overrides`` go to :func:`case_for`.
    """
    overrides = overrides or {}
    n = N_LANDMARKS if overrides.get("landmarks") is None else len(overrides["landmarks"])
    file_seed, given = load_answers(path, n)
    if seed is not None and file_seed is not None and seed != file_seed:
        raise AnswersError(f"seed: the file says {file_seed}, --seed says {seed}")
    use = seed if seed is not None else file_seed
    cache = {} if cache is None else cache
    if use not in cache:
        try:
            cache[use] = case_for(use, **overrides)
        except ValueError as exc:  # e.g. landmarks without a seed
            raise AnswersError(str(exc)) from None
    return grade(given, use, digits, cache[use])


# ---------------------------------------------------------------------------------------------
# Reports


def _num(a):
    """Values on one line, 6 significant digits: rows split by ``;``, blocks by ``|`` (as the handout's)."""
    a = np.asarray(a, dtype=float)
    if a.ndim == 0:
        return f"{float(a) + 0.0:.6g}"
    return (" | " if a.ndim == 3 else "; " if a.ndim == 2 else " ").join(_num(x) for x in a)


def grade_text(result, name="answers"):
    """One student's grade as text for the instructor."""
    case = "the reference case" if result["seed"] is None else f"the exercise of seed {result['seed']}"
    out = [f"{name}: {result['right']} of {result['given']} quantities right ({case})"]
    for r in result["quantities"]:
        if r["right"]:
            out.append(f"  right  {r['key']}")
            continue
        why = ", ".join(r["reproduced_by"]) if r["reproduced_by"] else "no known mistake"
        if r["near_expected"]:
            why += f"; right to {NEAR_DIGITS} significant digits (rounded intermediate values?)"
        where = ", ".join("[" + "][".join(map(str, ix)) + "]" for ix in r["wrong_entries"][:6])
        more = len(r["wrong_entries"]) - 6
        out += [f"  WRONG  {r['key']}  (reproduced by: {why})",
                f"         expected {_num(r['expected'])}", f"         given    {_num(r['given'])}",
                f"         wrong entries: {where}" + (f" and {more} more" if more > 0 else "")]
    out.append(f"first wrong: {result['first_wrong'] or 'none'}")
    if result["diagnosis"]:
        out.append("diagnosis: " + ", ".join(f"{m} ({MISTAKES[m]})" for m in result["diagnosis"]))
        if result["explains_all"]:
            out.append("  reproduces every wrong quantity: " + ", ".join(result["explains_all"]))
    elif result["wrong"]:
        out.append("diagnosis: none of the known mistakes reproduces these numbers")
    else:
        out.append("diagnosis: none needed")
    if result["unexplained"]:
        out.append("  not reproduced by any single known mistake: " + ", ".join(result["unexplained"]))
    if result["not_visible"]:
        out.append("not visible in the quantities given for this case (cannot be diagnosed): "
                   + ", ".join(result["not_visible"]))
    return "\n".join(out) + "\n"


def grade_jsonable(result, name=None):
    """One student's grade as plain JSON data (arrays as nested lists)."""
    out = dict(result, quantities=[dict(r, expected=r["expected"].tolist(), given=r["given"].tolist())
                                   for r in result["quantities"]])
    return out if name is None else {"file": name, **out}


def class_summary(results):
    """Counts over a class: ``results`` maps file name -> grade.

    Returns
    -------
    dict
        ``students``; ``quantities``: per key ``right, wrong, not_given``; ``mistakes``: per id
        ``students`` (diagnosed), ``explains_all`` and ``not_visible`` (students whose given
        quantities cannot show it); ``all_right``: students with every given quantity right.
    """
    n = len(results)
    q = {}
    for res in results.values():
        for r in res["quantities"]:
            q.setdefault(r["key"], None)
    n_landmarks = max((r["n_landmarks"] for r in results.values()), default=N_LANDMARKS)
    order = [k for k in quantity_shapes(n_landmarks) if k in q]  # Algorithm 1 order
    q = {k: {"right": 0, "wrong": 0, "not_given": n} for k in order}
    for res in results.values():
        for r in res["quantities"]:
            q[r["key"]]["right" if r["right"] else "wrong"] += 1
            q[r["key"]]["not_given"] -= 1
    mistakes = {m: {"students": sum(m in r["diagnosis"] for r in results.values()),
                    "explains_all": sum(m in r["explains_all"] for r in results.values()),
                    "not_visible": sum(m in r["not_visible"] for r in results.values())} for m in MISTAKES}
    return {"students": n, "quantities": q, "mistakes": mistakes,
            "all_right": sum(r["wrong"] == 0 for r in results.values()),
            "unexplained": sum(bool(r["unexplained"]) for r in results.values())}


def summary_text(results, summary):
    """The class summary as text: per quantity, per mistake, then one line per student."""
    out = [f"{summary['students']} students; {summary['all_right']} with every given quantity right", "",
           f"{'quantity':24} {'right':>6} {'wrong':>6} {'not given':>10}"]
    out += [f"{k:24} {v['right']:6d} {v['wrong']:6d} {v['not_given']:10d}" for k, v in summary["quantities"].items()]
    out += ["", f"{'mistake':16} {'students':>9} {'explains all':>13} {'not visible':>12}"]
    out += [f"{m:16} {v['students']:9d} {v['explains_all']:13d} {v['not_visible']:12d}"
            for m, v in summary["mistakes"].items()]
    out += [f"{'(none known)':16} {summary['unexplained']:9d}   students with a wrong number no single mistake reproduces",
            "", "per student:"]
    for name, r in results.items():
        diag = ", ".join(r["diagnosis"]) or "-"
        out.append(f"  {name}: {r['right']}/{r['given']} right, first wrong {r['first_wrong'] or '-'}, diagnosis {diag}")
    return "\n".join(out) + "\n"


def summary_csv(summary):
    """The class summary as CSV text: one row per quantity, then one per mistake."""
    rows = ["kind,name,right,wrong,not_given,students,explains_all,not_visible"]
    rows += [f"quantity,{k},{v['right']},{v['wrong']},{v['not_given']},,," for k, v in summary["quantities"].items()]
    rows += [f"mistake,{m},,,,{v['students']},{v['explains_all']},{v['not_visible']}"
             for m, v in summary["mistakes"].items()]
    return "\n".join(rows) + "\n"


def summary_figure(summary):
    """Bar charts: students right per quantity; students diagnosed with each mistake."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 7), dpi=100, layout="constrained")
    top, bottom = fig.subplots(2, 1, height_ratios=[2, 1])
    keys = list(summary["quantities"])
    right = [summary["quantities"][k]["right"] for k in keys]
    wrong = [summary["quantities"][k]["wrong"] for k in keys]
    top.bar(keys, right, color="tab:green", label="right")
    top.bar(keys, wrong, bottom=right, color="tab:red", label="wrong")
    top.set_ylabel("students")
    top.set_title(f"{summary['students']} students: right and wrong per quantity (Algorithm 1 order)")
    top.tick_params(axis="x", labelrotation=90, labelsize=7)
    top.set_ylim(0, summary["students"] * 1.15)
    top.legend(loc="upper center", ncols=2)
    ids = list(summary["mistakes"])
    counts = [summary["mistakes"][m]["students"] for m in ids]
    full = [summary["mistakes"][m]["explains_all"] for m in ids]
    bottom.bar(ids, full, color="tab:blue", label="explains every wrong number")
    bars = bottom.bar(ids, [c - f for c, f in zip(counts, full)], bottom=full, color="lightsteelblue",
                      label="reproduces some of them")
    # a mistake no student's answer could show is not the same as one nobody made
    labels = ["not visible" if summary["mistakes"][m]["not_visible"] == summary["students"] else str(c)
              for m, c in zip(ids, counts)]
    bottom.bar_label(bars, labels=labels, fontsize=8)
    bottom.set_ylim(0, max(counts + [1]) * 1.4)
    bottom.legend(loc="upper center", ncols=2, fontsize=8)
    bottom.set_ylabel("students")
    bottom.set_title("diagnosed mistakes (each reproduced by computation)")
    return fig


def grade_folder(folder, seed=None, digits=DIGITS, overrides=None):
    """Grade every ``*.json`` in ``folder`` (sorted by name): ``{file name: grade}``.

    Raises AnswersError naming the file and key of the first bad file; nothing is graded then.
    """
    try:
        names = sorted(n for n in os.listdir(folder) if n.endswith(".json"))
    except OSError as exc:
        raise AnswersError(f"{folder}: cannot read the folder ({exc.strerror})") from None
    if not names:
        raise AnswersError(f"{folder}: no answers files (*.json) in this folder")
    cache, results = {}, {}
    for name in names:
        try:
            results[name] = grade_file(os.path.join(folder, name), seed, digits, cache, overrides)
        except AnswersError as exc:
            raise AnswersError(f"{os.path.join(folder, name)}: {exc}") from None
    return results


def run_cli(answers, seed=None, form="text", digits=DIGITS, csv_path=None, plot_path=None, overrides=None):
    """``python -m ekfteach grade``: print a grade (a file) or a class summary (a folder).

    Everything is graded and drawn before anything is written; CSV and plot go through a
    temporary file each. Raises AnswersError (the CLI's one-line error) on bad input.
    """
    plot_fmt = None
    if not os.path.isdir(answers):
        if csv_path or plot_path:
            raise AnswersError(f"{'--csv' if csv_path else '--plot'} needs ANSWERS to be a folder of answers files")
        try:
            result = grade_file(answers, seed, digits, overrides=overrides)
        except AnswersError as exc:
            raise AnswersError(f"{answers}: {exc}") from None
        name = os.path.basename(answers)
        text = (json.dumps(grade_jsonable(result, name), indent=1) + "\n") if form == "json" else grade_text(result, name)
        print(text, end="")
        return 0
    if plot_path:
        plot_fmt = os.path.splitext(plot_path)[1].lstrip(".").lower()
        if plot_fmt not in ("png", "pdf", "svg"):
            raise AnswersError(f"--plot {plot_path}: the name must end in .png, .pdf or .svg")
    outputs = [(flag, path) for flag, path in (("--csv", csv_path), ("--plot", plot_path)) if path]
    for flag, path in outputs:
        if not os.access(os.path.dirname(os.path.abspath(path)), os.W_OK):
            raise AnswersError(f"{flag} {path}: its folder does not exist or is not writable")
        if os.path.isdir(path):
            raise AnswersError(f"{flag} {path}: is a folder; give a file name")
        # a student's answers file is never a summary's output
        if path.lower().endswith(".json") and os.path.samefile(os.path.dirname(os.path.abspath(path)), answers):
            raise AnswersError(f"{flag} {path}: is an answers file of {answers}; write the summary elsewhere")
    if len(outputs) == 2 and os.path.realpath(csv_path) == os.path.realpath(plot_path):
        raise AnswersError(f"--plot {plot_path}: is the same file as --csv")
    results = grade_folder(answers, seed, digits, overrides)
    summary = class_summary(results)
    files = []
    if csv_path:
        files.append((csv_path, summary_csv(summary).encode()))
    if plot_path:
        from ekfteach.presentation.figures import figure_bytes

        files.append((plot_path, figure_bytes(summary_figure(summary), plot_fmt)))
    progress = {}
    try:  # before printing: a failed write leaves nothing on stdout
        replace_all(files, progress)
    except OSError as exc:
        path, replaced = progress["path"], progress["replaced"]
        flag = "--csv" if path == csv_path else "--plot"
        kept = "nothing was replaced" if replaced == 0 else f"{files[0][0]} was already replaced"
        raise AnswersError(f"{flag} {path}: cannot write it ({exc.strerror}); {kept}") from None
    if form == "json":
        print(json.dumps({"summary": summary, "students": [grade_jsonable(r, n) for n, r in results.items()]}, indent=1))
    else:
        print(summary_text(results, summary), end="")
    for path, _ in files:
        print(f"wrote {path}", file=sys.stderr)
    return 0
