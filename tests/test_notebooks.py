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
    assert cells[-1].cell_type == "markdown" and cells[-1].source.startswith("## Exercises")
