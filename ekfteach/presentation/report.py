"""The worked example as text for a reader: plain text, Markdown, LaTeX or JSON.

Every quantity is shown with significant digits (:func:`ekfteach.presentation.formatting.fmt`), so that a
covariance of 4.726e-4 and one of 4.753e-4 can be told apart. Markdown tables name their rows
and columns (x, y, theta; r, psi); LaTeX labels are math (``\\hat\\Sigma_1``, ``H^{1}``).
"""
import json
import re
from collections import namedtuple

from ekfteach.lecture.example import to_jsonable
from ekfteach.presentation.formatting import MAX_DIGITS, fmt, latex, markdown

POSE, CONTROL, READING = ["x", "y", "theta"], ["T", "phi"], ["r", "psi"]
_TEX_NAMES = {"x": "x", "y": "y", "theta": r"\theta", "T": "T", "phi": r"\phi", "r": "r", "psi": r"\psi"}


#: One quantity of the example: its section, its label as text and as LaTeX math, its value, and the
#: names of its rows and columns (None: numbered).
Item = namedtuple("Item", "section label tex value rows cols", defaults=(None, None))


def _stacked(names, n):
    return [f"{name}{i + 1}" for i in range(n) for name in names]


def example_items(ex):
    """The quantities of ``ex`` in the order a student reads the example (Algorithm 1's order)."""
    n = len(ex["landmarks"])
    lms = [f"landmark {i + 1}" for i in range(n)]
    pre, meas = "Prediction (steps 2-5)", "Measurements (steps 6-11, at mu_hat)"
    items = [
        Item("Inputs", "mu_0 (initial pose)", r"\mu_0", ex["mu0"], POSE),
        Item("Inputs", "Sigma_0 (initial covariance)", r"\Sigma_0", ex["Sigma0"], POSE, POSE),
        Item("Inputs", "u_1 = [T, phi] (commanded control)", r"u_1 = [T, \phi]^T", ex["u"], CONTROL),
        Item("Inputs", "R (control covariance)", r"R", ex["R"], CONTROL, CONTROL),
        Item("Inputs", "Q (measurement covariance, per landmark)", r"Q", ex["Q"], READING, READING),
        Item("Inputs", "m (landmarks, one row each)", r"m", ex["landmarks"], lms, ["m_x", "m_y"]),
        Item("Inputs", "c (control noise)", r"c", ex["c"], CONTROL),
        Item("Inputs", "u_actual = u_1 + c", r"u_{1,\mathrm{actual}} = u_1 + c", ex["u_actual"], CONTROL),
        Item(pre, "mu_hat (step 2: where the robot thinks it is)", r"\hat\mu_1", ex["mu_pred"], POSE),
        Item(pre, "F (step 3)", "F", ex["F"], POSE, POSE),
        Item(pre, "G (step 4)", "G", ex["G"], POSE, CONTROL),
        Item(pre, "Sigma_hat (step 5)", r"\hat\Sigma_1", ex["Sigma_pred"], POSE, POSE),
        Item(meas, "true pose (where it actually is)", r"\mu_{1,\mathrm{actual}}", ex["true_pose"], POSE),
        Item(meas, "z noise-free [r, psi] per landmark", r"z_1 \text{ (noise-free)}", ex["z_true"], lms, READING),
        Item(meas, "z noisy (what the robot sees)", r"z_1", ex["z_noisy"], lms, READING),
        Item(meas, "z_hat (steps 8-10)", r"\hat z_1", ex["z_hat"], lms, READING),
    ]
    items += [Item(meas, f"H^{i + 1} (step 11, at mu_hat)", rf"H^{{{i + 1}}}(\hat\mu_1)", ex["H"][i], READING, POSE)
              for i in range(n)]
    for i, step in enumerate(ex["incremental"]):
        sec = f"Incremental update, landmark {i + 1} (steps 8-15, re-linearised at the current estimate)"
        k = i + 1
        at, at_tex = ("mu_hat", r"\hat\mu_1") if k == 1 else (f"mu^{k - 1}", rf"\mu^{{{k - 1}}}")
        if "S" in step:
            items += [Item(sec, f"z_hat^{k} (step 10, at {at})", rf"\hat z^{{{k}}}({at_tex})", step["z_hat"], READING),
                      Item(sec, f"H^{k} (step 11, at {at})", rf"H^{{{k}}}({at_tex})", step["H"], READING, POSE),
                      Item(sec, f"S^{k} (step 12)", f"S^{{{k}}}", step["S"], READING, READING)]
        items += [Item(sec, f"K^{k} (step 12)", f"K^{{{k}}}", step["K"], POSE, READING),
                  Item(sec, f"mu^{k} (step 14)", rf"\mu^{{{k}}}", step["mu"], POSE),
                  Item(sec, f"Sigma^{k} (step 15)", rf"\Sigma^{{{k}}}", step["Sigma"], POSE, POSE)]
    b = ex["batch"]
    sec = "Batch update (steps 8-15, all landmarks at once, at mu_hat)"
    stacked = _stacked(READING, n)
    items += [Item(sec, f"H ({2 * n}x3, stacked)", "H", b["H"], stacked, POSE),
              Item(sec, f"Q ({2 * n}x{2 * n}, block-diagonal)", r"Q_{\mathrm{batch}}", b["Q"], stacked, stacked),
              Item(sec, f"S ({2 * n}x{2 * n}, step 12)", "S", b["S"], stacked, stacked),
              Item(sec, f"K (3x{2 * n}, step 12)", "K", b["K"], POSE, stacked),
              Item(sec, "mu (step 14)", r"\mu_1", b["mu"], POSE),
              Item(sec, "Sigma (step 15)", r"\Sigma_1", b["Sigma"], POSE, POSE)]
    return items


def _title(ex):
    if ex["seed"] is None:
        return ("EKF localization worked example: the reference case (handout section 2 with the project's "
                "corrections, docs/errata.md: c = u_actual - u_1, Q = diag(0.001, 0.001), readings in the atan2 "
                "convention)")
    return f"EKF localization worked example: a new exercise drawn with seed {ex['seed']}"


def _text_item(item, digits, decimals):
    return [f"{item.label}:"] + ["    " + line for line in fmt(item.value, digits, decimals).splitlines()]


def _markdown_item(item, digits, decimals):
    cols = item.cols if item.cols is not None else [""]
    return ["", f"**{item.label}**", "", markdown(item.value, digits, decimals, item.rows, cols)]


#: Matrices wider than this are set in a smaller font with tighter columns, so a 3x8 K fits the page.
_WIDE = 4


def _latex_item(item, digits, decimals):
    note = _tex_heading(item.label.split(" (", 1)[1].rstrip(")")) if " (" in item.label else ""
    cols = 1 if item.value.ndim < 2 else item.value.shape[1]
    matrix = rf"{item.tex} = {latex(item.value, digits, decimals)}"
    if cols <= _WIDE:
        return [rf"\[ {matrix}" + (rf" \quad \text{{({note})}}" if note else "") + r" \]"]
    # a 3x8 K or an 8x8 S: the note on its own line, the matrix small with tight columns
    size = r"\scriptsize" if r"\times" in matrix else r"\footnotesize"  # powers of ten are wider
    return ([rf"\noindent ${item.tex}$ ({note}):"] if note else []) + [
        rf"{{{size}\setlength{{\arraycolsep}}{{1.5pt}}", rf"\[ {matrix} \]", "}"]


def _tex_heading(text):
    """Text for LaTeX (a heading, a note): its symbols as math."""
    text = re.sub(r"mu\^(\d+)", r"$\\mu^{\1}$", text)
    return text.replace("mu_hat", r"$\hat\mu_1$")


def _latex_preamble(ex):
    # amsmath's bmatrix allows 10 columns unless told; a batch over many landmarks needs 2N
    return [f"% needs \\usepackage{{amsmath}}; \\input this fragment",
            rf"\setcounter{{MaxMatrixCols}}{{{max(10, 2 * len(ex['landmarks']))}}}"]


#: form -> (title line, section heading, one quantity's lines)
_FORMS = {
    "text": ("{}", "== {} ==", _text_item),
    "markdown": ("# {}", "## {}", _markdown_item),
    "latex": ("% {}", "\\subsection*{{{}}}", _latex_item),  # headings go through _tex_heading
}


def render(ex, form="text", digits=4, decimals=None):
    """The worked example ``ex`` (from :func:`ekfteach.lecture.example.worked_example`) as a string.

    Parameters
    ----------
    ex : dict
        The worked example.
    form : {"text", "markdown", "latex", "json"}
        JSON carries every number at full precision (and the inputs as given).
    digits : int
        Significant digits per entry, 1 to 17 (ignored for JSON).
    decimals : int or None
        Fixed decimals instead of significant digits, 0 to 17.
    """
    if form == "json":
        return json.dumps(to_jsonable(ex), indent=1)
    if form not in _FORMS:
        raise ValueError(f"form must be one of text, markdown, latex, json; got {form!r}")
    if decimals is None and not 1 <= digits <= MAX_DIGITS:
        raise ValueError(f"digits must be from 1 to {MAX_DIGITS}, got {digits}")
    title, heading, item_lines = _FORMS[form]
    out, section = [title.format(_title(ex))], None
    if form == "latex":
        out += _latex_preamble(ex)
    for item in example_items(ex):
        if item.section != section:
            out += ["", heading.format(_tex_heading(item.section) if form == "latex" else item.section)]
            section = item.section
        out += item_lines(item, digits, decimals)
    return "\n".join(out) + "\n"
