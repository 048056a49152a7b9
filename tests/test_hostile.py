"""Hostile but realistic use of the command line and the public API: each case here once broke.

A refused command exits 2 with one line on stderr naming the user's flag or the answers file's
key, prints nothing on stdout and writes nothing; a refused API call raises ValueError naming the
argument and leaves the object as it was.
"""
import json
import os

import numpy as np
import pytest

from ekfteach.tools import cli


def refused(capsys, *argv):
    """Run the CLI in-process; assert exit 2, one stderr line, empty stdout; return the line."""
    with pytest.raises(SystemExit) as exc:
        cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert exc.value.code == 2 and err.count("\n") == 1 and out == "", (out, err)
    return err


def listing(folder):
    """Every file under ``folder`` with its bytes: what a refused run must leave as it was."""
    return {os.path.relpath(os.path.join(d, f), folder): open(os.path.join(d, f), "rb").read()
            for d, _, fs in os.walk(folder) for f in fs}


# --- grade: answers files a student or a script might hand in -----------------------------------

@pytest.mark.parametrize("content, words", [
    (b"\xff\xfe{\x00}\x00", "not UTF-8"),  # a UTF-16 export from a spreadsheet
    (b"[" * 100_000, "nested"),  # json's parser recurses: RecursionError before
    (b'{"mu_pred": [' + b"9" * 500 + b", 0, 0]}", "mu_pred[0]"),  # an int beyond any float: OverflowError before
    (b'{"mu_pred": [1, 0, 0], "pad": "' + b"x" * 2_000_000 + b'"}', "more than"),
])
def test_grade_refuses_unreadable_answers_files_in_one_line(tmp_path, capsys, content, words):
    path = tmp_path / "a.json"
    path.write_bytes(content)
    err = refused(capsys, "grade", path)
    assert err.startswith(f"python -m ekfteach grade: error: {path}: ") and words in err, err
    assert len(err) < 300  # a 500-digit number is not echoed in full


def test_grade_seed_flag_is_checked_like_examples(capsys, tmp_path):
    path = tmp_path / "a.json"
    path.write_text("{}")
    assert "argument --seed" in refused(capsys, "grade", path, "--seed", "-5")


def class_of_two(tmp_path):
    folder = tmp_path / "class"
    folder.mkdir()
    for name, seed in (("alice.json", 1), ("bob.json", 1)):
        (folder / name).write_text(json.dumps({"seed": seed, "mu_pred": [1, 0, 0]}))
    return folder


@pytest.mark.parametrize("flags, words", [
    (["--csv", "{folder}"], "--csv {folder}: is a folder"),  # os.replace onto a folder: a traceback before
    (["--plot", "{tmp}/out"], "--plot {tmp}/out: the name must end in .png, .pdf or .svg"),
    (["--plot", "{tmp}/out.png"], "--plot {tmp}/out.png: is a folder"),
    (["--csv", "{folder}/alice.json"], "--csv {folder}/alice.json: is an answers file"),  # overwrote alice's work
    (["--csv", "{tmp}/s.svg", "--plot", "{tmp}/s.svg"], "--plot {tmp}/s.svg: is the same file as --csv"),
])
def test_grade_outputs_never_land_on_a_folder_a_student_file_or_each_other(tmp_path, capsys, flags, words):
    folder = class_of_two(tmp_path)
    (tmp_path / "out").mkdir()
    (tmp_path / "out.png").mkdir()
    fill = {"folder": folder, "tmp": tmp_path}
    before = listing(tmp_path)
    err = refused(capsys, "grade", folder, *[f.format(**fill) for f in flags])
    assert words.format(**fill) in err, err
    assert listing(tmp_path) == before


# --- student-edition: the instructor's notebooks are never overwritten --------------------------

def instructor_course(tmp_path):
    """A course folder with one notebook holding a solution cell (as an instructor writes it)."""
    import nbformat

    nb = nbformat.v4.new_notebook()
    cell = nbformat.v4.new_code_cell("def my_H(mu, m):\n    return 42\n")
    cell.metadata = {"tags": ["solution", "hide-input"], "jupyter": {"source_hidden": True}}
    nb.cells = [nbformat.v4.new_markdown_cell("# 01 · T"), cell]
    src = tmp_path / "course"
    src.mkdir()
    nbformat.write(nb, str(src / "01_t.ipynb"))
    return src


def test_student_edition_never_overwrites_an_instructors_notebook(tmp_path, capsys):
    src = instructor_course(tmp_path)
    # --out at another copy of the instructor's notebooks (the repository's notebooks/ from a course copy)
    other = tmp_path / "repo_notebooks"
    other.mkdir()
    (other / "01_t.ipynb").write_bytes((src / "01_t.ipynb").read_bytes())
    (other / "01_t.py").write_text("# the jupytext source\n")
    before = listing(tmp_path)
    err = refused(capsys, "student-edition", "--dir", src, "--out", other)
    assert f"--out {other}: 01_t.ipynb there is not a student edition" in err
    # the instructor's own folder under another name (a symlink) is the instructor's folder
    os.symlink(src, tmp_path / "link")
    assert "instructor's folder" in refused(capsys, "student-edition", "--dir", src, "--out", tmp_path / "link")
    assert listing(tmp_path) == before


def test_student_edition_replaces_its_own_previous_output_and_leaves_other_files(tmp_path, capsys):
    src = instructor_course(tmp_path)
    out = tmp_path / "handout"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    for _ in range(2):  # the second run replaces the first run's edition
        assert cli.main(["student-edition", "--dir", str(src), "--out", str(out)]) == 0
    capsys.readouterr()
    text = (out / "01_t.ipynb").read_text()
    assert "return 42" not in text and "NotImplementedError" in text
    assert sorted(p.name for p in out.iterdir()) == ["01_t.ipynb", "notes.txt"]
    assert (out / "notes.txt").read_text() == "mine"


def test_notebooks_only_with_an_empty_name_is_refused_before_anything_runs(tmp_path, capsys):
    (tmp_path / "01_a.py").write_text("# not run\n")
    before = listing(tmp_path)
    assert "--only: an empty name" in refused(capsys, "notebooks", "--dir", tmp_path, "--only", "")
    assert "--only 99" in refused(capsys, "notebooks", "--dir", tmp_path, "--only", "01", "99")
    assert listing(tmp_path) == before


# --- the filters' constructors and association -------------------------------------------------

R_CTRL, Q_MEAS = np.diag([0.0025, 0.0016]), np.diag([0.01, 0.0025])


@pytest.mark.parametrize("n", [None, float("nan"), 10 ** 12, "10", True, 1, 2.5])
def test_particle_count_is_a_bounded_whole_number(n):
    from ekfteach import LecturePF

    with pytest.raises(ValueError, match="^n_particles must be a whole number"):
        LecturePF(np.zeros(3), np.zeros((3, 3)), R_CTRL, Q_MEAS, n_particles=n, seed=0)


@pytest.mark.parametrize("seed", [-1, 1.5, "3", True, [1.5]])
def test_particle_seed_must_be_a_numpy_seed(seed):
    from ekfteach import LecturePF

    with pytest.raises(ValueError, match="^seed must be"):
        LecturePF(np.zeros(3), np.zeros((3, 3)), R_CTRL, Q_MEAS, n_particles=10, seed=seed)


def test_particle_seed_sequence_and_numpy_int_are_accepted_and_reproducible():
    from ekfteach import LecturePF

    a = LecturePF(np.zeros(3), 0.01 * np.eye(3), R_CTRL, Q_MEAS, n_particles=10, seed=np.int64(4))
    b = LecturePF(np.zeros(3), 0.01 * np.eye(3), R_CTRL, Q_MEAS, n_particles=10, seed=np.random.SeedSequence(4))
    # default_rng(4) and default_rng(SeedSequence(4)) are the same stream: the same particles
    assert a.particles.tobytes() == b.particles.tobytes()


@pytest.mark.parametrize("gate", ["0.9", None, [0.9], True, 1, 0, float("nan")])
def test_unassociated_gate_must_be_a_probability_and_a_refusal_changes_nothing(gate):
    from ekfteach import LectureEKF

    f = LectureEKF(np.zeros(3), 0.01 * np.eye(3), R_CTRL, Q_MEAS)
    before = {k: (v.tobytes() if isinstance(v, np.ndarray) else v) for k, v in vars(f).items()}
    with pytest.raises(ValueError, match="^gate must be a probability"):
        f.update_unassociated([[2.0, 0.0]], [[2.0, 0.0], [0.0, 2.0]], gate=gate)
    assert {k: (v.tobytes() if isinstance(v, np.ndarray) else v) for k, v in vars(f).items()}.keys() == before.keys()
    assert all(before[k] == (v.tobytes() if isinstance(v, np.ndarray) else v) for k, v in vars(f).items())


# --- exercise checks with hostile student code ---------------------------------------------------
# Decision: exit() inside a student's function is feedback (a bug like any other); KeyboardInterrupt
# is the student pressing stop and goes through, never swallowed by a check.

def test_a_student_function_calling_exit_is_feedback_and_ctrl_c_goes_through():
    import sys

    from ekfteach.lecture.exercises import check_measurement_jacobian

    got = check_measurement_jacobian(lambda mu, m: sys.exit(3))
    assert not got.ok and "exit()" in got.message

    def stop(mu, m):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        check_measurement_jacobian(stop)


def scalar_answer():
    from ekfteach.lecture.exercises import ANSWERS

    for key, (_, reference, _) in ANSWERS.items():
        if np.ndim(reference()) == 0:
            return key, float(reference())


@pytest.mark.parametrize("wrap", [str, lambda v: True, lambda v: 10 ** 400, lambda v: np.str_(v)])
def test_an_answer_typed_as_text_or_bool_is_not_a_number(wrap):
    from ekfteach.lecture.exercises import check_answer

    key, value = scalar_answer()
    assert check_answer(key, value).ok  # the number itself is right
    got = check_answer(key, wrap(value))  # "0.5095" was graded right, True as 1, 10**400 raised OverflowError
    assert not got.ok and "should be a number" in got.message


def test_figures_format_given_twice_writes_and_counts_one_file(tmp_path, capsys):
    assert cli.main(["figures", "--out", str(tmp_path), "--only", "one_landmark", "--format", "png", "png"]) == 0
    out = capsys.readouterr().out
    assert out.count("wrote ") == 1 and "1 files (1 figures x 1 formats)" in out, out
    assert sorted(os.listdir(tmp_path)) == ["one_landmark.png"]


# --- formatting: every refusal a ValueError naming the argument ----------------------------------

@pytest.mark.parametrize("a", [1 + 2j, [1.0, 2j], 10 ** 400, "x", [[1, 2], [3]]])
def test_fmt_refuses_what_is_not_real_numbers_by_name(a):
    from ekfteach.presentation.formatting import fmt

    with pytest.raises(ValueError, match="^a must hold real numbers"):  # was TypeError, OverflowError, numpy's text
        fmt(a)


@pytest.mark.parametrize("v", ["1", float("nan"), [1.0], 1j])
def test_number_is_one_finite_real_number(v):
    from ekfteach.presentation.formatting import number

    with pytest.raises(ValueError, match="^v must"):
        number(v)


def test_agree_refuses_infinities_without_a_warning_and_names_the_argument():
    import warnings

    from ekfteach.presentation.formatting import agree

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # inf - inf raised a RuntimeWarning before the ValueError
        with pytest.raises(ValueError, match="finite"):
            agree(np.inf, np.inf)
    with pytest.raises(ValueError, match="^b must hold real numbers"):
        agree(1.0, "1")
    assert agree([1.0, 2.0], [1.0, 2.0]) == "agree to 1e-8: True"


# --- grading from Python, as an instructor's script calls it ---------------------------------------

@pytest.mark.parametrize("given, kwargs, words", [
    ({"bogus": np.zeros(3)}, {}, "'bogus' is not a graded quantity"),  # was silently graded as nothing
    ({"mu_pred": np.zeros(4)}, {}, "given['mu_pred'] must be finite real numbers of shape (3,)"),
    ({"mu_pred": "abc"}, {}, "given['mu_pred']"),
    ({"mu_pred": [1.0, 0.0, np.nan]}, {}, "given['mu_pred']"),
    ({"mu_pred": [1.0, 0.0, 0.0]}, {"digits": 0}, "digits must be"),  # was accepted
    ({}, {"seed": "3"}, "seed must be a whole number"),  # was numpy's TypeError
    ({}, {"seed": -1}, "seed must be a whole number"),
])
def test_grade_from_python_refuses_by_name(given, kwargs, words):
    from ekfteach.tools import grading

    with pytest.raises(ValueError) as exc:
        grading.grade(given, **kwargs)
    assert words in str(exc.value), exc.value


def test_grade_folder_that_is_missing_is_an_answers_error(tmp_path):
    from ekfteach.tools import grading

    with pytest.raises(grading.AnswersError, match="cannot read the folder"):
        grading.grade_folder(str(tmp_path / "nope"))


def test_grading_a_case_with_a_landmark_straight_ahead_warns_nothing(tmp_path, capsys):
    # --landmarks 1,1: dx = 0 from the predicted pose [1, 0, 0]; the atan mistake's dy/dx warned on stderr
    import warnings

    path = tmp_path / "a.json"
    path.write_text("{}")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert cli.main(["grade", str(path), "--seed", "2", "--landmarks", "1,1", "--format", "json"]) == 0
    out, err = capsys.readouterr()
    assert err == "" and json.loads(out)["n_landmarks"] == 1


def test_particle_update_with_a_landmark_beyond_float_range_is_refused_and_changes_nothing():
    import warnings

    from ekfteach import LecturePF

    pf = LecturePF(np.zeros(3), 0.01 * np.eye(3), R_CTRL, Q_MEAS, n_particles=50, seed=0)
    pf.predict([0.5, 0.1])
    before = (pf.particles.tobytes(), pf.weights.tobytes(), str(pf.rng.bit_generator.state), pf.n_resampled)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an overflow warning in the covariance came first, then S = inf was kept
        with pytest.raises(ValueError, match="not finite"):
            pf.update_landmark([1.0, 0.0], [1e300, 0.0])
    assert (pf.particles.tobytes(), pf.weights.tobytes(), str(pf.rng.bit_generator.state), pf.n_resampled) == before
    assert pf.S is None  # the attribute of the refused call is not kept either


@pytest.mark.parametrize("command", [["example", "--seed", "1"], ["figures", "--out", "{tmp}/f"], ["grade", "{tmp}/a.json"]])
def test_more_landmarks_than_the_limit_are_refused_before_any_work(tmp_path, capsys, command):
    (tmp_path / "a.json").write_text("{}")
    many = [f"{i + 2},1" for i in range(cli.MAX_LANDMARKS + 1)]
    argv = [c.format(tmp=tmp_path) for c in command] + ["--landmarks", *many]
    err = refused(capsys, *argv)
    assert f"--landmarks: {cli.MAX_LANDMARKS + 1} given, at most {cli.MAX_LANDMARKS}" in err
    assert sorted(os.listdir(tmp_path)) == ["a.json"]
