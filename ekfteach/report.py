"""The worked example as text for a reader: plain text, Markdown, LaTeX or JSON."""
import json

from .example import to_jsonable
from .formatting import fmt, latex, markdown


def example_items(ex):
    """``(section, label, array)`` rows in the order a student reads the example."""
    n = len(ex["landmarks"])
    rows = [
        ("Inputs", "mu_0 (initial pose)", ex["mu0"]),
        ("Inputs", "Sigma_0", ex["Sigma0"]),
        ("Inputs", "u_1 = [T, phi] (commanded control)", ex["u"]),
        ("Inputs", "R (control covariance)", ex["R"]),
        ("Inputs", "Q (measurement covariance, per landmark)", ex["Q"]),
        ("Inputs", "m (landmarks, one row each)", ex["landmarks"]),
        ("Inputs", "c (control noise)", ex["c"]),
        ("Inputs", "u_actual = u_1 + c", ex["u_actual"]),
        ("Prediction (steps 2-5)", "mu_hat (step 2: where the robot thinks it is)", ex["mu_pred"]),
        ("Prediction (steps 2-5)", "F (step 3)", ex["F"]),
        ("Prediction (steps 2-5)", "G (step 4)", ex["G"]),
        ("Prediction (steps 2-5)", "Sigma_hat (step 5)", ex["Sigma_pred"]),
        ("Measurements", "true pose (where it actually is)", ex["true_pose"]),
        ("Measurements", "z noise-free [r, psi] per landmark", ex["z_true"]),
        ("Measurements", "z noisy (what the robot sees)", ex["z_noisy"]),
        ("Measurements", "z_hat (steps 8-10, at mu_hat)", ex["z_hat"]),
    ]
    rows += [("Measurements", f"H^{i + 1} (step 11, at mu_hat)", ex["H"][i]) for i in range(n)]
    for i, step in enumerate(ex["incremental"]):
        sec = f"Incremental update, landmark {i + 1} (steps 12-15)"
        rows += [(sec, f"K^{i + 1}", step["K"]), (sec, f"mu^{i + 1}", step["mu"]), (sec, f"Sigma^{i + 1}", step["Sigma"])]
    b = ex["batch"]
    sec = "Batch update (steps 12-15, all landmarks at once)"
    rows += [(sec, f"H ({2 * n}x3, stacked)", b["H"]), (sec, f"K (3x{2 * n})", b["K"]), (sec, "mu", b["mu"]),
             (sec, "Sigma", b["Sigma"])]
    return rows


def _title(ex):
    if ex["seed"] is None:
        return ("EKF localization worked example: the reference case (handout section 2 with ERRATA.md's fixes: "
                "c = u_actual - u_1, Q = diag(0.001, 0.001), readings in the atan2 convention)")
    return f"EKF localization worked example: a new exercise drawn with seed {ex['seed']}"


def _text_item(label, arr, decimals):
    return [f"{label}:"] + ["    " + line for line in fmt(arr, decimals).splitlines()]


def _markdown_item(label, arr, decimals):
    return ["", f"**{label}**", "", markdown(arr, decimals)]


def _latex_item(label, arr, decimals):
    text = label.replace("_", r"\_").replace("^", r"\^{}")
    return [f"{text}: $ {latex(arr, decimals)} $\\\\"]


#: form -> (title line, section heading, one quantity's lines)
_FORMS = {
    "text": ("{}", "== {} ==", _text_item),
    "markdown": ("# {}", "## {}", _markdown_item),
    "latex": ("% {}", "\\paragraph{{{}}}", _latex_item),
}


def render(ex, form="text", decimals=4):
    """The worked example ``ex`` (from :func:`ekfteach.example.worked_example`) as a string."""
    if form == "json":
        return json.dumps(to_jsonable(ex), indent=1)
    if form not in _FORMS:
        raise ValueError(f"form must be one of text, markdown, latex, json; got {form!r}")
    title, heading, item = _FORMS[form]
    out, section = [title.format(_title(ex))], None
    for sec, label, arr in example_items(ex):
        if sec != section:
            out += ["", heading.format(sec)]
            section = sec
        out += item(label, arr, decimals)
    return "\n".join(out) + "\n"
