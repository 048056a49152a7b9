"""`student-edition`: solution cells stubbed, <details> answers removed, still runs top to bottom."""
import ast
import contextlib
import io
import pathlib

import nbformat
import pytest

from ekfteach.tools import cli
from ekfteach.tools.edition import student_notebook, stub_source

NOTEBOOKS = pathlib.Path(__file__).resolve().parent.parent / "notebooks"

SOLUTION = '''# Exercise 1: F for a straight drive
def my_f(mu,
         u):
    """Step 3 for mu, u."""
    # the hint that gives it away
    return [mu, u]


@staticmethod
def my_g(x):
    return 2 * x
def one_liner(x): return x + 1
answer_1 = 0.83  # because 0.83
answer_2: float = 1.5
'''

CHECK = '''def feedback(f, *args):
    try:
        f(*args)
        return "answered"
    except NotImplementedError as exc:
        return f"not answered yet ({exc})"


print(feedback(my_f, 1, 2), feedback(my_g, 3), feedback(one_liner, 4))
print("answer_1:", "not answered yet" if answer_1 is None else answer_1, "answer_2:", answer_2)
'''


def solution_cell(source):
    cell = nbformat.v4.new_code_cell(source, execution_count=2,
                                     outputs=[nbformat.v4.new_output("stream", name="stdout", text="solved\n")])
    cell.metadata = {"tags": ["solution", "hide-input"], "jupyter": {"source_hidden": True}}
    return cell


def synthetic(solution=SOLUTION):
    nb = nbformat.v4.new_notebook()
    nb.metadata["jupytext"] = {"formats": "ipynb,py:percent"}
    nb.cells = [
        nbformat.v4.new_markdown_cell("# 99 · Test\n\n**What this teaches.** Nothing."),
        nbformat.v4.new_code_cell("x = 1\nprint(x)", execution_count=1,
                                  outputs=[nbformat.v4.new_output("stream", name="stdout", text="1\n")]),
        solution_cell(solution),
        nbformat.v4.new_code_cell(CHECK, execution_count=3,
                                  outputs=[nbformat.v4.new_output("stream", name="stdout", text="answered\n")]),
        nbformat.v4.new_markdown_cell("## Exercises\n1. Why?\n<details><summary>Answer</summary>\n\nBecause "
                                      "**this**.\n</details>\n2. And?\n<DETAILS open>x</DETAILS>"),
        nbformat.v4.new_markdown_cell("<details><summary>Answer</summary>all of it</details>"),
    ]
    return nb


def run_notebook(nb, path):
    from nbconvert.preprocessors import ExecutePreprocessor  # here: only one test starts a kernel

    ExecutePreprocessor(timeout=120, kernel_name="python3").preprocess(nb, {"metadata": {"path": str(path)}})
    return nb


def defs(source):
    return {n.name: n for n in ast.parse(source).body if isinstance(n, ast.FunctionDef)}


def test_stub_keeps_signatures_and_docstrings_and_blanks_bodies_and_answers():
    out = stub_source(SOLUTION)
    before, after = defs(SOLUTION), defs(out)
    assert before.keys() == after.keys() == {"my_f", "my_g", "one_liner"}
    for name, fn in after.items():
        assert ast.dump(fn.args) == ast.dump(before[name].args), name
        assert ast.get_docstring(fn) == ast.get_docstring(before[name]), name
        raise_ = fn.body[-1]
        assert isinstance(raise_, ast.Raise) and raise_.exc.func.id == "NotImplementedError"
        assert raise_.exc.args[0].value == "exercise: write this"
        assert len(fn.body) == (2 if ast.get_docstring(fn) else 1), name
        assert [ast.unparse(d) for d in fn.decorator_list] == [ast.unparse(d) for d in before[name].decorator_list]
    assigned = {n.targets[0].id: n.value.value for n in ast.parse(out).body if isinstance(n, ast.Assign)}
    assert assigned == {"answer_1": None, "answer_2": None}
    assert "answer_1 = None  # your answer" in out
    assert "# Exercise 1: F for a straight drive" in out  # top-level comments stay
    for secret in ("hint that gives it away", "return", "0.83", "1.5", "2 * x"):
        assert secret not in out, secret


@pytest.mark.parametrize("source, found", [
    ("import numpy as np\ndef f(x):\n    return np.cos(x)\n", "Import"),
    ("for i in range(3):\n    pass\n", "For"),
    ("a, b = 1, 2\n", "Assign"),
    ("print(1)\n", "Expr"),
    ("class A:\n    pass\n", "ClassDef"),
    ("x = 1; y = 2\n", "two statements on one line"),
    ("%time x = 1\n", "plain Python"),
])
def test_anything_else_in_a_solution_cell_is_an_error_naming_the_cell_and_line(source, found):
    nb = synthetic(solution="answer = 1\n" + source)
    with pytest.raises(ValueError, match=rf"99_test.ipynb cell 3.*{found}"):
        student_notebook(nb, "99_test.ipynb")


def test_edition_of_a_synthetic_notebook():
    nb = synthetic()
    original = nbformat.writes(nb)
    ed, stubbed = student_notebook(nb, "99_test.ipynb")
    assert nbformat.writes(nb) == original  # the instructor's notebook is not changed
    assert stubbed == 1 and len(ed.cells) == 5  # the all-details cell is gone
    cell = ed.cells[2]
    assert cell.source == stub_source(SOLUTION)
    assert cell.metadata["tags"] == ["exercise"] and "jupyter" not in cell.metadata
    assert "<details" not in ed.cells[4].source.lower() and "Because" not in ed.cells[4].source
    assert ed.cells[4].source.startswith("## Exercises\n1. Why?\n2. And?")
    code = [c for c in ed.cells if c.cell_type == "code"]
    assert all(c.outputs == [] and c.execution_count is None for c in code)
    assert "jupytext" not in ed.metadata
    nbformat.validate(ed)
    # plain Python cells: run here, top to bottom in one namespace (notebook 10 below runs in a kernel)
    namespace, out = {}, io.StringIO()
    with contextlib.redirect_stdout(out):
        for c in code:
            exec(compile(c.source, "<cell>", "exec"), namespace)
    printed = out.getvalue()
    assert printed.count("not answered yet (exercise: write this)") == 3
    assert "answer_1: not answered yet answer_2: None" in printed


def test_a_notebook_without_solutions_keeps_its_outputs():
    nb = synthetic()
    nb.cells = [nb.cells[0], nb.cells[1], nb.cells[4]]
    ed, stubbed = student_notebook(nb)
    assert stubbed == 0 and ed.cells[1].outputs == nb.cells[1].outputs and ed.cells[1].execution_count == 1


def test_unclosed_details_is_an_error():
    nb = synthetic()
    nb.cells[4].source = "<details><summary>Answer</summary> never closed"
    with pytest.raises(ValueError, match="cell 5: <details> without a matching </details>"):
        student_notebook(nb, "n")


def snapshot(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_edition_of_the_repository_notebooks_and_notebook_10_runs(tmp_path, capsys):
    before = snapshot(NOTEBOOKS)
    out = tmp_path / "student"
    assert cli.main(["student-edition", "--out", str(out), "--dir", str(NOTEBOOKS)]) == 0
    assert snapshot(NOTEBOOKS) == before  # the repository stays the instructor's edition
    names = sorted(p.name for p in NOTEBOOKS.glob("[0-9]*.ipynb"))
    assert sorted(p.name for p in out.iterdir()) == names
    assert capsys.readouterr().out.count("wrote ") == len(names)
    for name in names:
        nb = nbformat.read(out / name, as_version=4)
        for cell in nb.cells:
            assert "solution" not in cell.metadata.get("tags", []), name
            assert "<details" not in cell.source.lower(), name
    # CPU: execute only notebook 10, the exercises
    nb10 = nbformat.read(out / "10_exercises.ipynb", as_version=4)
    ran = run_notebook(nb10, out)
    assert not any(o.output_type == "error" for c in ran.cells if c.cell_type == "code" for o in c.outputs)


def test_bad_solution_cell_from_the_cli_exits_2_and_writes_nothing(tmp_path, capsys):
    src = tmp_path / "src"
    src.mkdir()
    nbformat.write(synthetic(solution="import os\n"), src / "99_test.ipynb")
    for argv in (["--out", str(tmp_path / "out"), "--dir", str(src)], ["--out", str(src), "--dir", str(src)],
                 ["--out", str(tmp_path / "out"), "--dir", str(tmp_path / "empty")]):
        with pytest.raises(SystemExit) as exc:
            cli.main(["student-edition", *argv])
        err = capsys.readouterr().err
        assert exc.value.code == 2 and err.count("\n") == 1, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["src"]
    assert sorted(p.name for p in src.iterdir()) == ["99_test.ipynb"]
