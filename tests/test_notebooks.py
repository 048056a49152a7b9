"""The stored notebooks are fresh: paired with their sources, run top to bottom, python3 kernel.

nbval (in the same test command) re-runs every notebook and compares each stored output;
these checks catch what it does not: a notebook run out of order, edited without re-running,
or not rebuilt from its jupytext source.
"""
import json
import pathlib

import jupytext
import pytest

NOTEBOOKS = pathlib.Path(__file__).resolve().parent.parent / "notebooks"
SOURCES = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.py"))


def test_every_source_has_a_notebook_and_back():
    assert len(SOURCES) >= 6
    assert {p.stem for p in SOURCES} == {p.stem for p in NOTEBOOKS.glob("*.ipynb")}


@pytest.mark.parametrize("src", SOURCES, ids=lambda p: p.stem)
def test_notebook_is_fresh(src):
    nb = json.loads(src.with_suffix(".ipynb").read_text())
    assert nb["metadata"]["kernelspec"]["name"] == "python3"
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    assert [c["execution_count"] for c in code] == list(range(1, len(code) + 1)), "re-run: python -m ekfteach notebooks"
    assert not any(o.get("output_type") == "error" for c in code for o in c["outputs"])
    paired = jupytext.read(src)
    assert [c.source for c in paired.cells] == ["".join(c["source"]) for c in nb["cells"]], (
        f"{src.name} and its .ipynb differ: re-run python -m ekfteach notebooks")


@pytest.mark.parametrize("src", SOURCES, ids=lambda p: p.stem)
def test_notebook_opens_with_its_aim_and_closes_with_exercises(src):
    cells = jupytext.read(src).cells
    assert cells[0].cell_type == "markdown" and cells[0].source.startswith(f"# {src.stem[:2]} ")
    assert "**What this teaches.**" in cells[0].source
    # the exercises are the last section: its cells (questions, starting cells, solutions, answers) close it
    sections = [c.source for c in cells if c.cell_type == "markdown" and c.source.startswith("## ")]
    assert sections and sections[-1].startswith("## Exercises")


# --- links, anchors, figure settings and exercise conventions (issue 9) -------------------------------
import ast  # noqa: E402
import re  # noqa: E402

#: Link targets other engineers write; they need not exist on this branch.
RESERVED = {"11_ukf_and_particle_filter.ipynb", "12_data_association.ipynb", "../docs/errata.md"}
LINK = re.compile(r"\]\(([^)\s]+)\)")


def _markdown(path):
    return [c.source for c in jupytext.read(path).cells if c.cell_type == "markdown"]


def jupyterlab_id(heading):
    """JupyterLab's heading id: the heading's text with each space replaced by '-' (rendermime createHeaderId)."""
    return heading.replace(" ", "-")


def myst_slug(heading):
    """myst-parser's heading anchor (myst_heading_anchors): lower case, spaces to '-', other punctuation dropped."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower().replace(" ", "-"))


def _headings(path):
    return [line.lstrip("#").strip() for md in _markdown(path) for line in md.splitlines() if re.match(r"#{1,6} ", line)]


@pytest.mark.parametrize("src", SOURCES, ids=lambda p: p.stem)
def test_links_resolve_with_anchors_that_jupyterlab_and_myst_both_generate(src):
    for md in _markdown(src):
        for target in LINK.findall(md):
            if re.match(r"[a-z]+:", target):
                continue  # an absolute URL
            assert "shared/" not in target, f"{src.name} links to {target}: users do not have shared/"
            file, _, anchor = target.partition("#")
            if file in RESERVED:
                continue
            assert (NOTEBOOKS / file).exists(), f"{src.name} links to a missing {file}"
            if anchor:
                headings = _headings((NOTEBOOKS / file).with_suffix(".py"))
                assert any(jupyterlab_id(h) == anchor == myst_slug(h) for h in headings), (
                    f"{src.name}: no heading of {file} has the id {anchor!r} in both JupyterLab and myst")


def test_the_anchor_rules_match_their_definitions():
    # JupyterLab keeps case and punctuation, myst drops both: only plain lower-case headings agree
    assert jupyterlab_id("Step 12: the gain") == "Step-12:-the-gain"
    assert myst_slug("Step 12: the gain") == "step-12-the-gain"
    assert jupyterlab_id("step 12 the gain") == myst_slug("step 12 the gain") == "step-12-the-gain"


def test_index_links_every_step_of_algorithm_1():
    md = "\n".join(_markdown(NOTEBOOKS / "00_index.py"))
    rows = [line for line in md.splitlines() if re.match(r"\| (\d+(-\d+)?) \|", line)]
    steps = set()
    for row in rows:
        first, _, last = row.split("|")[1].strip().partition("-")
        steps |= set(range(int(first), int(last or first) + 1))
        assert re.search(r"\(0\d_\w+\.ipynb#[a-z0-9-]+\)", row), f"no section link in {row}"
        assert "`" in row.split("|")[3], f"no ekfteach function in {row}"
    assert steps == set(range(2, 17))
    for name in ("11_ukf_and_particle_filter", "12_data_association", "../docs/errata.md"):
        assert name in md


@pytest.mark.parametrize("src", SOURCES, ids=lambda p: p.stem)
def test_first_code_cell_pins_the_inline_png_format(src):
    code = [c.source for c in jupytext.read(src).cells if c.cell_type == "code"]
    if not code:
        return
    lines = code[0].splitlines()
    if any("matplotlib" in c or "plot" in c for c in code):
        assert "%matplotlib inline" in lines and '%config InlineBackend.figure_formats = ["png"]' in lines


@pytest.mark.parametrize("src", SOURCES, ids=lambda p: p.stem)
def test_solution_cells_follow_the_student_edition_convention(src):
    cells = jupytext.read(src).cells
    for k, c in enumerate(cells):
        tags = c.metadata.get("tags", [])
        if "solution" not in tags:
            continue
        assert c.cell_type == "code" and "hide-input" in tags and c.metadata["jupyter"]["source_hidden"] is True
        for node in ast.parse(c.source).body:
            assert isinstance(node, (ast.FunctionDef, ast.Assign)), f"{src.name}: a solution cell holds {type(node).__name__}"
        nxt = cells[k + 1]
        assert nxt.cell_type == "code" and "solution" not in nxt.metadata.get("tags", []), "a check cell follows"


@pytest.mark.parametrize("src", SOURCES, ids=lambda p: p.stem)
def test_every_exercise_has_an_answer_to_reveal(src):
    cells = jupytext.read(src).cells
    start = max(k for k, c in enumerate(cells) if c.cell_type == "markdown" and c.source.startswith("## Exercises"))
    md = "\n".join(c.source for c in cells[start:] if c.cell_type == "markdown")
    questions = re.findall(r"(?m)^(?:\*\*\d+\.\*\*|\d+\. )", md)
    answers = md.count("<summary>Answer</summary>")
    assert questions and answers == len(questions), f"{src.name}: {len(questions)} exercises, {answers} answers"
    assert md.count("<details>") == md.count("</details>") == answers


def test_the_files_the_suite_starts_with_exist():
    """conftest.py hands these out first; a renamed file would silently fall back to pytest's order."""
    import importlib.util

    root = NOTEBOOKS.parent
    spec = importlib.util.spec_from_file_location("root_conftest", root / "conftest.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.SLOWEST_FIRST and all((root / path).is_file() for path in module.SLOWEST_FIRST)
    assert len(set(module.SLOWEST_FIRST)) == len(module.SLOWEST_FIRST)
