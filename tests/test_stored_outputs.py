"""Stored notebook outputs that hold on every machine, and a project that points nowhere outside itself.

nbval compares every stored text output with a fresh run. Round-off (1.9e-16 here, 2.5e-16 on an
AVX-512 CPU, other digits again under macOS's Accelerate) is the one thing whose digits change from
one machine to the next when nothing is wrong, so no stored output may show it.

The rule: no number in any stored text output (stdout, text/plain, Markdown, LaTeX, HTML) has a
nonzero magnitude below 1e-9, in any notation (1e-16, 0.0000000001, 2.5 \\times 10^{-16}). A
verdict states its tolerance instead (``agree to 1e-8: True``), and tolerances are 1e-9 or larger.
"""
import json
import pathlib
import re

import pytest
from nbval.plugin import get_sanitize_patterns

ROOT = pathlib.Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
TINY = 1e-9

_NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_POWER = re.compile(r"(\d+(?:\.\d+)?)\s*(?:\\times|\\cdot|\*|x|×)\s*10\^\{?\s*([-+−]?\d+)\s*\}?")


def tiny_numbers(text):
    """Every number in ``text`` whose magnitude is nonzero and below 1e-9."""
    found = []
    for m in _POWER.finditer(text):
        value = float(m.group(1)) * 10.0 ** int(m.group(2).replace("−", "-"))
        if 0 < abs(value) < TINY:
            found.append(m.group(0))
    for m in _NUMBER.finditer(_POWER.sub(" ", text)):
        try:
            value = float(m.group(0))
        except ValueError:
            continue
        if 0 < abs(value) < TINY:
            found.append(m.group(0))
    return found


def _texts(output):
    if output.get("output_type") == "stream":
        yield "".join(output["text"])
    for mime, data in output.get("data", {}).items():
        if mime.startswith("text/"):
            yield "".join(data)


@pytest.mark.parametrize("text, tiny", [
    ("max |mu - batch| = 1.9e-16   max |Sigma - batch| = 8.1e-20", ["1.9e-16", "8.1e-20"]),
    ("largest |H - finite difference| = 2.8e-10", ["2.8e-10"]),
    ("gap 0.0000000001 and 2.5 \\times 10^{-16}", ["2.5 \\times 10^{-16}", "0.0000000001"]),
    ("agree to 1e-8: True; Sigma_xy = -4.799e-5; 1e-9 is the floor", []),
    ("<Figure size 640x480 with 1 Axes> version 3.11.2 step 10", []),
])
def test_the_rule_finds_round_off_and_only_round_off(text, tiny):
    assert tiny_numbers(text) == tiny


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_no_stored_output_shows_round_off(path):
    nb = json.loads(path.read_text())
    bad = []
    for k, cell in enumerate(c for c in nb["cells"] if c["cell_type"] == "code"):
        for out in cell.get("outputs", []):
            for text in _texts(out):
                bad += [f"code cell {k}: {t}" for t in tiny_numbers(text)]
    assert not bad, f"{path.name} prints round-off (print a verdict against a tolerance instead): {bad}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_outputs_do_not_depend_on_the_users_settings(path):
    """Inline figures are PNG whatever an IPython profile says (SVG text would be compared), and no
    stored output is a warning (its text carries a per-run path)."""
    nb = json.loads(path.read_text())
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    if any("image/png" in o.get("data", {}) for c in code for o in c.get("outputs", [])):
        assert "InlineBackend.figure_formats" in "".join(code[0]["source"]), "pin the inline format in cell 1"
    for c in code:
        for o in c.get("outputs", []):
            assert "image/svg+xml" not in o.get("data", {})
            assert o.get("name") != "stderr", f"stderr output in {path.name}: {''.join(o['text'])[:200]}"


def _sanitize(text):
    for regex, replace in get_sanitize_patterns((ROOT / "tests" / "nbval-sanitize.cfg").read_text()):
        text = re.sub(regex, replace, text)
    return text


@pytest.mark.parametrize("varies", [
    "[<matplotlib.lines.Line2D at 0x7f3a2c1d0e50>]",
    "/tmp/ipykernel_4242/3187.py:7: UserWarning: x",
    "/var/folders/q1/abc_d/T/ipykernel_4242/3187.py:7: UserWarning: x",
    "C:\\Users\\ann\\AppData\\Local\\Temp\\ipykernel_4242\\3187.py:7: UserWarning: x",
])
def test_sanitize_rules_hide_what_varies(varies):
    assert _sanitize(varies) != varies
    assert "0x7f" not in _sanitize(varies) and "4242" not in _sanitize(varies)


@pytest.mark.parametrize("real", ["<Figure size 640x480 with 1 Axes>", "<Figure size 960x420 with 2 Axes>",
                                  "K (3x8)", "0x10 is not an address"])
def test_sanitize_rules_leave_real_output_alone(real):
    assert _sanitize(real) == real


def _user_facing():
    yield ROOT / "README.md"
    yield from sorted((ROOT / "ekfteach").rglob("*.py"))
    yield from sorted((ROOT / "notebooks").glob("*.py"))
    yield from sorted((ROOT / "docs").rglob("*.md"))


def test_nothing_points_outside_the_repository():
    """A user's clone has no ``shared/`` folder: the project states the handout's mistakes itself."""
    offenders = [str(p.relative_to(ROOT)) for p in _user_facing() if re.search(r"shared/|ERRATA\.md", p.read_text())]
    assert not offenders
    assert (ROOT / "docs" / "errata.md").exists()
    assert "docs/errata.md" in (ROOT / "README.md").read_text()
