"""``python -m ekfteach``: reproducible figures in every format, the example formats, bad flags."""
import json
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from ekfteach.example import worked_example
from ekfteach.figures import FIGURES


def run(*args, check=True):
    return subprocess.run([sys.executable, "-m", "ekfteach", *args], capture_output=True, text=True, check=check)


def read_all(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


@pytest.fixture(scope="module")
def figures_twice(tmp_path_factory):
    a, b = tmp_path_factory.mktemp("a"), tmp_path_factory.mktemp("b")
    out = run("figures", "--out", str(a)).stdout
    run("figures", "--out", str(b))
    return a, b, out


def test_every_figure_in_every_format_is_written(figures_twice):
    a, _, out = figures_twice
    names = {f"{n}.{fmt}" for n in FIGURES for fmt in ("png", "pdf", "svg")}
    assert set(read_all(a)) == names
    assert out.count("wrote ") == len(names)
    for name, data in read_all(a).items():
        if name.endswith(".png"):
            assert data.startswith(b"\x89PNG\r\n\x1a\n"), name
        elif name.endswith(".pdf"):
            assert data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF"), name
        else:
            assert ET.fromstring(data).tag.endswith("svg"), name


def test_same_seed_same_bytes(figures_twice):
    a, b, _ = figures_twice
    assert read_all(a) == read_all(b)


def test_other_seed_other_bytes(tmp_path, figures_twice):
    a, _, _ = figures_twice
    run("figures", "--out", str(tmp_path), "--seed", "1", "--only", "straight_line", "prediction_cloud",
        "--format", "png")
    for name in ("straight_line.png", "prediction_cloud.png"):
        assert (tmp_path / name).read_bytes() != (a / name).read_bytes()


def test_scenario_options_change_the_run(tmp_path, figures_twice):
    a, _, _ = figures_twice
    run("figures", "--out", str(tmp_path), "--only", "straight_line", "--format", "svg", "--sensing-range", "0",
        "--confidence", "0.5", "--steps", "5", "--landmarks", "3,1", "--control-var", "0.01", "0.01")
    svg = (tmp_path / "straight_line.svg").read_bytes()
    assert svg != (a / "straight_line.svg").read_bytes()
    assert b"50 %" in svg  # the title names the confidence level


def test_example_json_round_trips():
    data = json.loads(run("example", "--format", "json").stdout)
    ex = worked_example()
    np.testing.assert_array_equal(data["Sigma_pred"], ex["Sigma_pred"])
    np.testing.assert_array_equal(data["batch"]["K"], ex["batch"]["K"])
    seeded = json.loads(run("example", "--seed", "3", "--format", "json").stdout)
    np.testing.assert_array_equal(seeded["z_noisy"], worked_example(seed=3)["z_noisy"])
    for key in ("landmarks", "u", "R", "Q", "mu_pred", "Sigma_pred", "z_hat", "H"):
        assert seeded[key] == data[key], key
    assert seeded["c"] != data["c"] and seeded["z_noisy"] != data["z_noisy"]


def test_latex_environments_balance():
    tex = run("example", "--format", "latex").stdout
    assert tex.count(r"\begin{bmatrix}") == tex.count(r"\end{bmatrix}") > 20
    assert tex.count("$") % 2 == 0


def test_markdown_has_tables():
    md = run("example", "--format", "markdown").stdout
    tables = [line for line in md.splitlines() if line.startswith("|---|")]
    assert len(tables) > 20
    assert all(line.count("|") >= 3 for line in md.splitlines() if line.startswith("| "))


@pytest.mark.parametrize("args", [
    ["figures", "--control-var", "-1", "0.1"],
    ["figures", "--format", "gif"],
    ["figures", "--confidence", "1.5"],
    ["figures", "--steps", "0"],
    ["figures", "--landmarks", "1;2"],
    ["example", "--format", "xml"],
    ["example", "--landmarks", "1,1"],
    ["example", "--measurement-var", "nan", "0.1"],
    ["nosuchcommand"],
])
def test_bad_flags_exit_2_with_one_line(tmp_path, args):
    out = tmp_path / "out"
    if args[0] == "figures":
        args = args + ["--out", str(out)]
    res = run(*args, check=False)
    assert res.returncode == 2
    assert len(res.stderr.strip().splitlines()) == 1 and "error" in res.stderr
    assert res.stdout == ""
    assert not out.exists()


def test_unwritable_out_exits_2_and_writes_nothing(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a directory")
    res = run("figures", "--out", str(blocker / "figs"), "--only", "measurement", check=False)
    assert res.returncode == 2 and "--out" in res.stderr.splitlines()[-1]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]


def test_help_for_every_command():
    for cmd in ([], ["example"], ["figures"], ["notebooks"]):
        assert "usage" in run(*cmd, "--help").stdout


def test_explore_figure_follows_its_knobs():
    from ekfteach.figures import figure_bytes
    from ekfteach.plotting import explore_figure
    base = figure_bytes(explore_figure(), "svg")
    assert figure_bytes(explore_figure(), "svg") == base
    assert figure_bytes(explore_figure(landmark_x=10.0), "svg") != base
    assert figure_bytes(explore_figure(heading_std=0.08), "svg") != base


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex is not installed")
def test_latex_fragment_compiles(tmp_path):
    (tmp_path / "frag.tex").write_text(run("example", "--seed", "4", "--format", "latex").stdout)
    (tmp_path / "doc.tex").write_text("\\documentclass{article}\n\\usepackage{amsmath}\n\\begin{document}\n"
                                      "\\input{frag}\n\\end{document}\n")
    res = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "doc.tex"], cwd=tmp_path,
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stdout[-2000:]
