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
    (["--plot", "{tmp}/out"], "--plot {tmp}/out: "),
    (["--csv", "{folder}/alice.json"], "--csv {folder}/alice.json: is an answers file"),  # overwrote alice's work
    (["--csv", "{tmp}/s.svg", "--plot", "{tmp}/s.svg"], "--plot {tmp}/s.svg: is the same file as --csv"),
])
def test_grade_outputs_never_land_on_a_folder_a_student_file_or_each_other(tmp_path, capsys, flags, words):
    folder = class_of_two(tmp_path)
    (tmp_path / "out").mkdir()
    fill = {"folder": folder, "tmp": tmp_path}
    before = listing(tmp_path)
    err = refused(capsys, "grade", folder, *[f.format(**fill) for f in flags])
    assert words.format(**fill) in err, err
    assert listing(tmp_path) == before
