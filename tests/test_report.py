"""``python -m ekfteach example``: honest digits in every form, math labels, inputs as given, bounded flags."""
import json
import re
import shutil
import subprocess

import numpy as np
import pytest

from ekfteach.tools.cli import main
from ekfteach.lecture.example import worked_example
from ekfteach.presentation.report import example_items, render


def example(capsys, *args):
    assert main(["example", *args]) == 0
    return capsys.readouterr().out


def _numbers(text):
    return [float(t) for t in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", text)]


def test_every_quantity_in_the_text_parses_back_to_its_value(capsys):
    """The text shows each entry to 4 significant digits, round-off (below 1e-10 of its matrix) as 0."""
    text = example(capsys)
    blocks = text.split("\n\n")
    values = {item.label: np.asarray(item.value, dtype=float) for item in example_items(worked_example())}
    seen = 0
    for block in blocks:
        lines = block.splitlines()
        for i, line in enumerate(lines):
            label = line[:-1]
            if line.endswith(":") and label in values and i + 1 < len(lines):
                body = []
                for rest in lines[i + 1:]:
                    if not rest.startswith("    "):
                        break
                    body.append(rest)
                want = values[label].ravel()
                got = np.array(_numbers(" ".join(body)))
                assert got.shape == want.shape, label
                small = np.abs(want) <= 1e-10 * np.abs(want).max()
                assert np.all(got[small] == 0), label
                np.testing.assert_allclose(got[~small], want[~small], rtol=5e-4, err_msg=label)
                seen += 1
    assert seen >= 40


def test_incremental_and_batch_are_told_apart_in_every_form(capsys):
    for form in ("text", "markdown", "latex"):
        out = example(capsys, "--format", form)
        assert "4.726" in out and "4.753" in out, form  # Sigma^4_xx and batch Sigma_xx
        assert "4.799" in out, form  # Sigma^3_xy, which fixed decimals showed as 0.0000


def test_markdown_tables_name_their_rows(capsys):
    md = example(capsys, "--format", "markdown")
    assert "| theta |" in md and "| psi |" in md and "| r |" in md
    assert "| | r1 | psi1 | r2 |" in md  # the batch S and Q, stacked


def test_latex_labels_are_math(capsys):
    tex = example(capsys, "--format", "latex")
    for label in (r"\hat\Sigma_1 =", r"H^{1}(\hat\mu_1) =", r"H^{3}(\mu^{2}) =", r"u_1 = [T, \phi]^T =", r"K^{4} =", r"S^{2} ="):
        assert label in tex
    assert r"\_" not in tex and r"\^{}" not in tex
    assert tex.count(r"\begin{bmatrix}") == tex.count(r"\end{bmatrix}") > 40


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex is not installed")
@pytest.mark.parametrize("args", [[], ["--seed", "4"]])
def test_latex_compiles_without_overfull_boxes(tmp_path, capsys, args):
    (tmp_path / "frag.tex").write_text(example(capsys, "--format", "latex", *args))
    (tmp_path / "doc.tex").write_text("\\documentclass{article}\n\\usepackage{amsmath}\n\\begin{document}\n"
                                      "\\input{frag}\n\\end{document}\n")
    res = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "doc.tex"], cwd=tmp_path,
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stdout[-2000:]
    log = (tmp_path / "doc.log").read_text(errors="replace")
    assert "Overfull" not in log, [line for line in log.splitlines() if "Overfull" in line]


def test_json_carries_the_inputs_as_given(capsys):
    data = json.loads(example(capsys, "--format", "json"))
    assert data["c"] == [0.017, -0.103] and data["u_actual"] == [1.017, -0.103]
    assert data["Q"] == [[0.001, 0.0], [0.0, 0.001]] and data["R"] == [[0.01, 0.0], [0.0, 0.01]]


def test_json_batch_q_is_the_8x8_block_diagonal_and_s_is_step_12(capsys):
    data = json.loads(example(capsys, "--format", "json"))
    Q = np.zeros((8, 8))
    for i in range(4):
        Q[2 * i:2 * i + 2, 2 * i:2 * i + 2] = data["Q"]
    np.testing.assert_array_equal(data["batch"]["Q"], Q)
    H, Sigma_hat = np.array(data["batch"]["H"]), np.array(data["Sigma_pred"])
    np.testing.assert_allclose(data["batch"]["S"], H @ Sigma_hat @ H.T + Q, rtol=1e-12, atol=1e-15)
    # the incremental S^1 is step 12 at the predicted pose: the first landmark's block of the batch S
    np.testing.assert_allclose(data["incremental"][0]["S"], np.array(data["batch"]["S"])[:2, :2], rtol=1e-12)


@pytest.mark.parametrize("args", [["--decimals", "309"], ["--decimals", "-1"], ["--digits", "0"],
                                  ["--digits", "18"], ["--digits", "x"]])
def test_digits_and_decimals_are_bounded(capsys, args):
    with pytest.raises(SystemExit) as exc:
        main(["example", *args])
    assert exc.value.code == 2
    err = capsys.readouterr()
    assert err.out == "" and len(err.err.strip().splitlines()) == 1 and args[0] in err.err


def test_decimals_gives_fixed_point(capsys):
    out = example(capsys, "--decimals", "3")
    assert "[1.000  0.000  0.000]" in out


def test_render_refuses_unknown_forms():
    with pytest.raises(ValueError, match="form"):
        render(worked_example(), "xml")
