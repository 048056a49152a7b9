"""``python -m ekfteach``: reproducible figures in every format, the example formats, bad flags, faults.

Most tests call the entry point in this process (``run_cli``); a subprocess is used only where the
process is the point: byte-identical figures from a fresh interpreter, what ``--help`` imports, a
real Ctrl-C and a real file-size limit.
"""
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import time
import warnings
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from ekfteach.tools import cli
from ekfteach.tools.cli import main
from ekfteach.lecture.example import worked_example
from ekfteach.presentation.figures import FIGURES


def run_cli(capsys, *args):
    """``python -m ekfteach ARGS`` in this process: (exit status, stdout, stderr)."""
    capsys.readouterr()
    try:
        code = main(list(args))
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def run(*args, check=True, **kw):
    return subprocess.run([sys.executable, "-m", "ekfteach", *args], capture_output=True, text=True, check=check, **kw)


def read_all(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_every_figure_in_every_format_is_written(figures_run):
    a, out = figures_run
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


def test_same_seed_same_bytes_from_a_fresh_interpreter(tmp_path, figures_run):
    a, _ = figures_run
    run("figures", "--out", str(tmp_path))
    assert read_all(tmp_path) == read_all(a)


def test_figure_names_match_the_figures_module():
    assert cli.FIGURE_NAMES == tuple(FIGURES)


def test_other_seed_other_bytes(capsys, tmp_path, figures_run):
    a, _ = figures_run
    code, _, _ = run_cli(capsys, "figures", "--out", str(tmp_path), "--seed", "1", "--only", "straight_line",
                         "prediction_cloud", "--format", "png")
    assert code == 0
    for name in ("straight_line.png", "prediction_cloud.png"):
        assert (tmp_path / name).read_bytes() != (a / name).read_bytes()


def test_scenario_options_change_the_run(capsys, tmp_path, figures_run):
    a, _ = figures_run
    code, _, _ = run_cli(capsys, "figures", "--out", str(tmp_path), "--only", "straight_line", "--format", "svg",
                         "--sensing-range", "0", "--confidence", "0.5", "--steps", "5", "--landmarks", "3,1",
                         "--control-var", "0.01", "0.01")
    assert code == 0
    svg = (tmp_path / "straight_line.svg").read_bytes()
    assert svg != (a / "straight_line.svg").read_bytes()
    assert b"50 %" in svg  # the title names the confidence level


def test_example_json_round_trips(capsys):
    data = json.loads(run_cli(capsys, "example", "--format", "json")[1])
    ex = worked_example()
    np.testing.assert_array_equal(data["Sigma_pred"], ex["Sigma_pred"])
    np.testing.assert_array_equal(data["batch"]["K"], ex["batch"]["K"])
    seeded = json.loads(run_cli(capsys, "example", "--seed", "3", "--format", "json")[1])
    np.testing.assert_array_equal(seeded["z_noisy"], worked_example(seed=3)["z_noisy"])
    for key in ("landmarks", "u", "R", "Q", "mu_pred", "Sigma_pred", "z_hat", "H"):
        assert seeded[key] == data[key], key
    assert seeded["c"] != data["c"] and seeded["z_noisy"] != data["z_noisy"]


def test_latex_environments_balance(capsys):
    tex = run_cli(capsys, "example", "--format", "latex")[1]
    assert tex.count(r"\begin{bmatrix}") == tex.count(r"\end{bmatrix}") > 20
    assert tex.count("$") % 2 == 0


def test_markdown_has_tables(capsys):
    md = run_cli(capsys, "example", "--format", "markdown")[1]
    tables = [line for line in md.splitlines() if line.startswith("|---|")]
    assert len(tables) > 20
    assert all(line.count("|") >= 3 for line in md.splitlines() if line.startswith("| "))


# ---- refusals: status 2, one line on stderr naming the user's flag, nothing written ---------------
@pytest.mark.parametrize("args, flag", [
    (["figures", "--control-var", "-1", "0.1"], "--control-var"),
    (["figures", "--format", "gif"], "--format"),
    (["figures", "--confidence", "1.5"], "--confidence"),
    (["figures", "--steps", "0"], "--steps"),
    (["figures", "--landmarks", "1;2"], "--landmarks"),
    (["example", "--format", "xml"], "--format"),
    (["example", "--landmarks", "1,1"], "--landmarks"),
    (["example", "--measurement-var", "nan", "0.1"], "--measurement-var"),
    (["nosuchcommand"], "nosuchcommand"),
    # every scenario option is checked whatever --only asks for
    (["figures", "--only", "one_landmark", "--turn", "nan"], "--turn"),
    (["figures", "--only", "measurement", "--step-length", "1e300"], "--step-length"),
    (["figures", "--only", "measurement", "--sensing-range", "inf"], "--sensing-range"),
    (["figures", "--only", "measurement", "--landmarks", "1e300,0"], "--landmarks"),
    (["figures", "--only", "measurement", "--control-var", "1e300", "0"], "--control-var"),
    (["figures", "--only", "measurement", "--measurement-var", "0", "1e300"], "--measurement-var"),
    (["figures", "--only", "measurement", "--control-var", "0", "0", "--measurement-var", "0", "0"],
     "--measurement-var"),
    (["figures", "--only", "measurement", "--seed", "-1"], "--seed"),
    (["figures", "--steps", str(10 ** 9)], "--steps"),
    (["example", "--seed", "-1"], "--seed"),
    (["example", "--decimals", "100000"], "--decimals"),
    (["example", "--seed", "1", "--landmarks", "1,0"], "--landmarks"),
    (["example", "--seed", "1", "--control-var", "0", "0", "--measurement-var", "0", "0"], "--measurement-var"),
])
def test_bad_flags_exit_2_with_one_line_naming_the_flag(capsys, tmp_path, args, flag):
    out = tmp_path / "out"
    if args[0] == "figures":
        args = args + ["--out", str(out)]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning would be a second line on stderr
        code, stdout, stderr = run_cli(capsys, *args)
    assert code == 2
    assert len(stderr.splitlines()) == 1 and "error" in stderr and flag in stderr, stderr
    assert stdout == ""
    assert not out.exists()


def test_steps_has_an_upper_limit_that_says_so(capsys):
    code, _, err = run_cli(capsys, "figures", "--steps", str(cli.MAX_STEPS + 1))
    assert code == 2 and f"from 1 to {cli.MAX_STEPS}" in err and "--steps" in err
    assert str(cli.MAX_STEPS) in run_cli(capsys, "figures", "--help")[1]


def test_unwritable_out_exits_2_and_writes_nothing(capsys, tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a directory")
    code, _, err = run_cli(capsys, "figures", "--out", str(blocker / "figs"), "--only", "measurement")
    assert code == 2 and "--out" in err and len(err.splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]


def test_help_for_every_command(capsys):
    for cmd in ([], ["example"], ["figures"], ["notebooks"]):
        code, out, _ = run_cli(capsys, *cmd, "--help")
        assert code == 0 and "usage" in out


def test_help_imports_nothing_heavy():
    code = ("import sys, contextlib, io\n"
            "from ekfteach.tools.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    try: main(['figures', '--help'])\n"
            "    except SystemExit: pass\n"
            "print(sorted(m for m in ('filterpy', 'scipy', 'matplotlib', 'numpy') if m in sys.modules))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.strip() == "[]"


# ---- faults: existing files are never lost ---------------------------------------------------------
def seed_folder(folder):
    """An output folder as a user has it: an earlier figure, a file of their own, another run's file."""
    folder.mkdir(exist_ok=True)
    files = {"measurement.png": b"earlier figure", "notes.txt": b"mine", "straight_line.svg": b"<svg>old</svg>",
             ".other-run.tmp": b"another run's"}
    for name, data in files.items():
        (folder / name).write_bytes(data)
    return files


def test_a_failed_write_keeps_every_existing_file(capsys, tmp_path, monkeypatch):
    folder = tmp_path / "figs"
    before = seed_folder(folder)
    real_fdopen, opened = os.fdopen, []

    class Full:
        def __init__(self, fh):
            self.fh = fh

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.fh.close()

        def write(self, data):
            if len(opened) == 3:  # the third file: the disk is full
                raise OSError(28, "No space left on device")
            return self.fh.write(data)

    def fdopen(fd, mode):
        opened.append(fd)
        return Full(real_fdopen(fd, mode))
    monkeypatch.setattr(os, "fdopen", fdopen)
    code, out, err = run_cli(capsys, "figures", "--out", str(folder), "--only", "measurement", "straight_line")
    monkeypatch.undo()
    assert code == 1 and out == ""
    assert len(err.splitlines()) == 1 and "No space left on device" in err
    assert f"writing {folder / 'measurement.svg'}" in err and "0 of 6 files written" in err
    assert read_all(folder) == before


def test_an_interrupt_while_replacing_leaves_only_complete_files(capsys, tmp_path, monkeypatch, figures_run):
    a, _ = figures_run
    folder = tmp_path / "figs"
    before = seed_folder(folder)
    real_replace, calls = os.replace, []

    def replace(src, dst):
        calls.append(dst)
        if len(calls) == 4:
            raise KeyboardInterrupt
        real_replace(src, dst)
    monkeypatch.setattr(os, "replace", replace)
    code, out, err = run_cli(capsys, "figures", "--out", str(folder), "--only", "measurement", "straight_line")
    monkeypatch.undo()
    assert code == 130 and len(err.splitlines()) == 1 and "interrupted" in err and "3 of 6 files written" in err
    now = read_all(folder)
    for name, data in now.items():  # each file is the old one or the complete new one
        assert data == before.get(name) or data == (a / name).read_bytes(), name
    assert sum(now[n] == (a / n).read_bytes() for n in now if (a / n).exists()) == 3
    assert set(now) == set(before) | {"measurement.pdf", "measurement.svg"}


def test_a_failure_removes_only_the_folders_it_created(capsys, tmp_path, monkeypatch):
    def fail(src, dst):
        raise OSError(5, "Input/output error")
    monkeypatch.setattr(os, "replace", fail)
    code, _, err = run_cli(capsys, "figures", "--out", str(tmp_path / "new" / "deeper"), "--only", "measurement")
    monkeypatch.undo()
    assert code == 1 and "0 of 3 files written" in err
    assert list(tmp_path.iterdir()) == []


def test_a_real_file_size_limit_keeps_existing_files(capsys, tmp_path):
    folder = tmp_path / "figs"
    before = seed_folder(folder)
    soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
    resource.setrlimit(resource.RLIMIT_FSIZE, (20_000, hard))  # ulimit -f: the PNGs do not fit (Python ignores SIGXFSZ)
    try:
        code, out, err = run_cli(capsys, "figures", "--out", str(folder), "--only", "measurement", "one_landmark")
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))
    assert code == 1 and out == ""
    assert len(err.splitlines()) == 1 and "File too large" in err and "0 of 6 files written" in err
    assert read_all(folder) == before


def test_a_real_ctrl_c_leaves_no_partial_file(tmp_path, figures_run):
    a, _ = figures_run
    folder = tmp_path / "figs"
    before = seed_folder(folder)
    proc = subprocess.Popen([sys.executable, "-m", "ekfteach", "figures", "--out", str(folder)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)  # whatever it is doing by then: importing, drawing or writing
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode in (0, 130, -signal.SIGINT), err
    for name, data in read_all(folder).items():
        assert data == before.get(name) or data == (a / name).read_bytes(), name
    assert not [p for p in folder.iterdir() if p.name.endswith(".tmp") and p.name != ".other-run.tmp"]


def test_explore_figure_follows_its_knobs():
    from ekfteach.presentation.figures import figure_bytes
    from ekfteach.presentation.plotting import explore_figure
    base = figure_bytes(explore_figure(), "svg")
    assert figure_bytes(explore_figure(), "svg") == base
    assert figure_bytes(explore_figure(landmark_x=10.0), "svg") != base
    assert figure_bytes(explore_figure(heading_std=0.08), "svg") != base


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex is not installed")
def test_latex_fragment_compiles(capsys, tmp_path):
    (tmp_path / "frag.tex").write_text(run_cli(capsys, "example", "--seed", "4", "--format", "latex")[1])
    (tmp_path / "doc.tex").write_text("\\documentclass{article}\n\\usepackage{amsmath}\n\\begin{document}\n"
                                      "\\input{frag}\n\\end{document}\n")
    res = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "doc.tex"], cwd=tmp_path,
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stdout[-2000:]
