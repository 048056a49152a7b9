"""`grade`: a student's hand-worked example graded, each known mistake named, class mode, bad input.

Every answer here is built by a small plain-numpy EKF written in this file (with the student's
mistake switched on where one is wanted) and rounded to 4 significant digits, as a student
writes numbers down; none comes from the grader's own mistaken computations.
"""
import csv
import io
import json
import os

import numpy as np
import pytest

from ekfteach.tools import cli, grading
from ekfteach.lecture.example import worked_example

# The reference case as docs/errata.md ("The reference case this project computes") states it, typed in here.
MU0, SIGMA0, U = np.zeros(3), np.zeros((3, 3)), np.array([1.0, 0.0])
R_CTRL, Q_MEAS = np.diag([0.01, 0.01]), np.diag([0.001, 0.001])
LANDMARKS = np.array([[5.0, 5.0], [-5.0, 5.0], [-5.0, -5.0], [5.0, -5.0]])
Z_REF = np.array([[6.43, 0.97], [7.91, -0.65 + np.pi], [7.73, 0.77 - np.pi], [6.33, -0.77]])


def wrap(a, half=np.pi):
    return (a + half) % (2 * half) - half


def student(z=Z_REF, landmarks=LANDMARKS, R=R_CTRL, Q=Q_MEAS, mistake=None):
    """The worked example as a student works it, with at most one mistake; JSON-like answers."""
    if mistake == "squared_cov":
        R, Q = R * R, Q * Q
    T, phi = U
    c, s = np.cos(MU0[2] + phi), np.sin(MU0[2] + phi)
    mu_hat = MU0 + [T * c, T * s, phi]
    F = np.array([[1, 0, -T * s], [0, 1, T * c], [0, 0, 1]])
    G = np.array([[c, -T * s], [s, T * c], [0, 1]])
    S_hat = F @ SIGMA0 @ F.T + G @ R @ G.T

    def z_pred(mu, m):
        dx, dy = m - mu[:2]
        b = (np.arctan(dy / dx) if mistake == "atan" else np.arctan2(dy, dx)) - mu[2]
        return np.array([np.hypot(dx, dy), np.degrees(wrap(b)) if mistake == "degrees" else b])  # b: not wrapped

    def jac(mu, m):
        dx, dy = m - mu[:2]
        q = dx * dx + dy * dy
        if mistake == "box_H":
            return np.array([[np.sqrt(q) * dx, -np.sqrt(q) * dy, 0], [dy, dx, -1]]) / q
        return np.array([[-dx, -dy, 0], [dy / np.sqrt(q), -dx / np.sqrt(q), -np.sqrt(q)]]) / np.sqrt(q)

    def innov(zi, zh):
        y = zi - zh
        if mistake == "degrees":
            return np.array([y[0], wrap(np.degrees(zi[1]) - zh[1], 180.0)])
        return y if mistake == "no_wrap" else np.array([y[0], wrap(y[1])])

    def innov_cov(S, H, Qm):
        return H @ S @ H.T + (-Qm if mistake == "minus_Q" else Qm)

    ans = {"mu_pred": mu_hat, "Sigma_pred": S_hat, "z_hat": [z_pred(mu_hat, m) for m in landmarks],
           "H": [jac(mu_hat, m) for m in landmarks], "incremental": []}
    mu, S = mu_hat, S_hat
    sum_Ky, sum_KH = np.zeros(3), np.zeros((3, 3))
    for zi, m in zip(z, landmarks):
        if mistake == "literal_sum":  # every K^i from the prior; the corrections added up
            H, zh = jac(mu_hat, m), z_pred(mu_hat, m)
            Si = innov_cov(S_hat, H, Q)
            K = S_hat @ H.T @ np.linalg.inv(Si)
            sum_Ky, sum_KH = sum_Ky + K @ innov(zi, zh), sum_KH + K @ H
            mu, S = mu_hat + sum_Ky, (np.eye(3) - sum_KH) @ S_hat
        else:
            at = mu_hat if mistake == "no_relinearise" else mu
            H, zh = jac(at, m), z_pred(at, m)
            Si = innov_cov(S, H, Q)
            K = S @ H.T @ np.linalg.inv(Si)
            mu = mu + K @ innov(zi, zh)
            mu[2] = wrap(mu[2])
            S = (np.eye(3) - K @ H) @ S
        ans["incremental"].append({"z_hat": zh, "H": H, "S": Si, "K": K, "mu": mu, "Sigma": S})
    Hb = np.vstack(ans["H"])
    if mistake == "literal_sum":
        Kb = np.hstack([step["K"] for step in ans["incremental"]])
        Sb = np.zeros((8, 8))
        for i, step in enumerate(ans["incremental"]):
            Sb[2 * i:2 * i + 2, 2 * i:2 * i + 2] = step["S"]
        ans["batch"] = {"H": Hb, "S": Sb, "K": Kb, "mu": mu, "Sigma": S}
    else:
        Sb = innov_cov(S_hat, Hb, np.kron(np.eye(len(landmarks)), Q))
        Kb = S_hat @ Hb.T @ np.linalg.inv(Sb)
        y = np.concatenate([innov(zi, z_pred(mu_hat, m)) for zi, m in zip(z, landmarks)])
        mu_b = mu_hat + Kb @ y
        mu_b[2] = wrap(mu_b[2])
        ans["batch"] = {"H": Hb, "S": Sb, "K": Kb, "mu": mu_b, "Sigma": (np.eye(3) - Kb @ Hb) @ S_hat}
    return jsonable(ans)


def sig4(a):
    """Each entry rounded to 4 significant digits, as written by hand."""
    a = np.asarray(a, dtype=float)
    out = a.copy()
    nz = a != 0
    e = np.floor(np.log10(np.abs(a[nz]))) - 3
    out[nz] = np.round(a[nz] / 10 ** e) * 10 ** e
    return out


def jsonable(ans, rnd=sig4):
    if isinstance(ans, dict):
        return {k: jsonable(v, rnd) for k, v in ans.items()}
    if isinstance(ans, list) and ans and isinstance(ans[0], dict):
        return [jsonable(v, rnd) for v in ans]
    return rnd(np.asarray(ans, dtype=float)).tolist()


def grade_data(tmp_path, data, name="a.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return path


def run_grade(capsys, *argv):
    assert cli.main(["grade", *map(str, argv)]) == 0
    return capsys.readouterr().out


def graded(tmp_path, capsys, data, *flags):
    return json.loads(run_grade(capsys, grade_data(tmp_path, data), "--format", "json", *flags))


def test_the_typed_in_reference_case_is_the_packages():
    ex = worked_example()
    assert np.allclose(ex["z_noisy"], Z_REF) and np.allclose(ex["Q"], Q_MEAS) and np.allclose(ex["R"], R_CTRL)


def test_a_right_answer_rounded_to_4_digits_is_all_right(tmp_path, capsys):
    res = graded(tmp_path, capsys, student())
    assert res["given"] == 4 + 4 * 6 + 5 and res["right"] == res["given"]
    assert res["first_wrong"] is None and res["diagnosis"] == [] and res["unexplained"] == []
    text = run_grade(capsys, tmp_path / "a.json")
    assert "33 of 33 quantities right" in text and "first wrong: none" in text


def test_a_seeded_exercise_is_graded_against_its_own_numbers(tmp_path, capsys):
    ex = worked_example(5)  # the inputs of the exercise; the answer is worked here
    data = student(z=ex["z_noisy"])
    assert graded(tmp_path, capsys, data, "--seed", "5")["wrong"] == 0
    assert graded(tmp_path, capsys, dict(data, seed=5))["wrong"] == 0  # the file's own seed
    assert graded(tmp_path, capsys, data)["first_wrong"] == "incremental[0].mu"  # not the reference case


#: mistake -> the first quantity (Algorithm 1 order) it changes in the reference case
FIRST = {"squared_cov": "Sigma_pred", "atan": "z_hat", "degrees": "z_hat", "box_H": "H",
         "minus_Q": "incremental[0].S", "no_relinearise": "incremental[1].z_hat", "literal_sum": "incremental[1].z_hat"}
#: both take z_hat and H of every landmark at the predicted pose: those numbers cannot tell them apart
SAME_Z_HAT_AND_H = {"no_relinearise": "literal_sum", "literal_sum": "no_relinearise"}


@pytest.mark.parametrize("mistake", list(FIRST))
def test_each_mistake_is_named_from_an_answer_made_with_it(tmp_path, capsys, mistake):
    res = graded(tmp_path, capsys, student(mistake=mistake))
    assert res["first_wrong"] == FIRST[mistake]
    other = [SAME_Z_HAT_AND_H[mistake]] if mistake in SAME_Z_HAT_AND_H else []
    assert res["diagnosis"] == [mistake] + other and res["explains_all"] == [mistake] and res["unexplained"] == []
    assert "no_wrap" in res["not_visible"] and mistake not in res["not_visible"]
    first = next(q for q in res["quantities"] if q["key"] == FIRST[mistake])
    assert first["right"] is False and sorted(first["reproduced_by"]) == sorted([mistake] + other)
    # without the incremental z_hat and H, the answer names only the mistake made
    data = student(mistake=mistake)
    for step in data["incremental"]:
        del step["z_hat"], step["H"]
    assert graded(tmp_path, capsys, data)["diagnosis"] == [mistake]


def test_no_wrap_is_not_visible_in_the_reference_case_and_the_grader_says_so(tmp_path, capsys):
    res = graded(tmp_path, capsys, student(mistake="no_wrap"))
    assert res["wrong"] == 0 and res["not_visible"] == ["no_wrap"]
    assert "not visible in the quantities given for this case (cannot be diagnosed): no_wrap" in run_grade(
        capsys, tmp_path / "a.json")


def test_no_wrap_is_named_where_a_bearing_crosses_pi(tmp_path, capsys):
    # a landmark almost straight behind the predicted pose [1, 0, 0]: reading and z_hat straddle +-pi
    lms = np.array([[5.0, 5.0], [-5.0, 0.01], [-5.0, -5.0], [5.0, -5.0]])
    seed = next(s for s in range(100) if worked_example(s, landmarks=lms)["z_noisy"][1, 1] < 0)
    ex = worked_example(seed, landmarks=lms)
    # in-process: argparse takes "-5.0,0.01" after --landmarks for a flag (`example` has the same limit)
    path = grade_data(tmp_path, student(z=ex["z_noisy"], landmarks=lms))
    assert grading.grade_file(path, seed, overrides={"landmarks": lms})["wrong"] == 0
    path = grade_data(tmp_path, student(z=ex["z_noisy"], landmarks=lms, mistake="no_wrap"))
    res = grading.grade_file(path, seed, overrides={"landmarks": lms})
    assert res["first_wrong"] == "incremental[1].mu" and res["diagnosis"] == ["no_wrap"] and res["not_visible"] == []


def test_a_subset_is_graded_alone(tmp_path, capsys):
    full = student(mistake="minus_Q")
    data = {"mu_pred": full["mu_pred"], "Sigma_pred": full["Sigma_pred"], "batch": {"mu": full["batch"]["mu"]},
            "incremental": [full["incremental"][0], None, None, None]}
    res = graded(tmp_path, capsys, data)
    steps = ["z_hat", "H", "S", "K", "mu", "Sigma"]  # steps 10, 11, 12, 12, 14, 15
    assert [q["key"] for q in res["quantities"]] == (["mu_pred", "Sigma_pred"] + [f"incremental[0].{k}" for k in steps]
                                                     + ["batch.mu"])
    assert res["right"] == 4 and res["first_wrong"] == "incremental[0].S" and res["diagnosis"] == ["minus_Q"]
    # mu_pred alone: no mistake of the list changes it, and the grade says none can be seen
    res = graded(tmp_path, capsys, {"mu_pred": full["mu_pred"]})
    assert res["wrong"] == 0 and res["not_visible"] == list(grading.MISTAKES)


def test_two_mistakes_each_named_where_they_show(tmp_path, capsys):
    data = student(mistake="squared_cov")
    data["H"] = student(mistake="box_H")["H"]  # a second mistake, in step 11 only
    res = graded(tmp_path, capsys, data)
    assert set(res["diagnosis"]) == {"squared_cov", "box_H"} and res["explains_all"] == []
    by = {q["key"]: q["reproduced_by"] for q in res["quantities"]}
    assert by["Sigma_pred"] == ["squared_cov"] and by["H"] == ["box_H"]


def test_angles_are_compared_modulo_2_pi(tmp_path, capsys):
    data = student()
    data["z_hat"][1][1] -= 2 * np.pi  # 2.447 written as -3.836: the same bearing
    data["batch"]["mu"][2] += 2 * np.pi
    assert graded(tmp_path, capsys, data)["wrong"] == 0
    data["z_hat"][1][0] += 2 * np.pi  # a range is not an angle
    assert graded(tmp_path, capsys, data)["first_wrong"] == "z_hat"


def test_an_arithmetic_slip_is_wrong_and_reproduced_by_no_mistake(tmp_path, capsys):
    data = student()
    data["incremental"][2]["mu"][1] += 0.01
    res = graded(tmp_path, capsys, data)
    assert res["first_wrong"] == "incremental[2].mu" and res["wrong"] == 1 and res["diagnosis"] == []
    row = next(q for q in res["quantities"] if not q["right"])
    assert row["wrong_entries"] == [[1]] and row["expected"] == pytest.approx(worked_example()["incremental"][2]["mu"])


def test_tolerance_boundary_half_a_unit_in_the_4th_digit(tmp_path, capsys):
    e = worked_example()["batch"]["mu"]  # [1.0166..., -0.0844..., -0.0844...]
    unit_x, unit_y = 1e-3, 1e-5  # 4th significant digit of 1.017 and of 0.08440
    for dx, dy, right in [(0.49, 0, True), (0.51, 0, False), (0, 0.49, True), (0, -0.51, False)]:
        got = graded(tmp_path, capsys, {"batch": {"mu": [e[0] + dx * unit_x, e[1] + dy * unit_y, e[2]]}})
        assert got["wrong"] == (0 if right else 1), (dx, dy)
    # an entry that is 0: a thousandth of the largest entry sets its unit (0.01 / 1000 -> 1e-5 -> 5e-9)
    S = np.asarray(worked_example()["Sigma_pred"])
    for off, right in [(4.9e-9, True), (5.1e-9, False)]:
        T = S.copy()
        T[0, 1] = off
        assert graded(tmp_path, capsys, {"Sigma_pred": T.tolist()})["wrong"] == (0 if right else 1), off
    # --digits 2 accepts what 4 digits refuse
    got = graded(tmp_path, capsys, {"batch": {"mu": [e[0] + 0.004, e[1], e[2]]}}, "--digits", "2")
    assert got["wrong"] == 0


def test_the_answer_template_has_the_keys_and_shapes_of_the_example_json(capsys):
    assert cli.main(["example", "--seed", "7", "--answer-template"]) == 0
    tpl = json.loads(capsys.readouterr().out)
    assert cli.main(["example", "--seed", "7", "--format", "json"]) == 0
    ex = json.loads(capsys.readouterr().out)

    def shape(v):
        return (len(v),) + shape(v[0]) if isinstance(v, list) else ()

    assert tpl["seed"] == 7
    for key in ("mu_pred", "Sigma_pred", "z_hat", "H"):
        assert shape(tpl[key]) == np.shape(ex[key]), key
    for t, e in zip(tpl["incremental"], ex["incremental"], strict=True):
        assert set(t) == {"z_hat", "H", "S", "K", "mu", "Sigma"} <= set(e)
        assert {k: shape(v) for k, v in t.items()} == {k: np.shape(e[k]) for k in t}
    assert set(tpl["batch"]) == {"H", "S", "K", "mu", "Sigma"} <= set(ex["batch"])
    assert {k: shape(v) for k, v in tpl["batch"].items()} == {k: np.shape(ex["batch"][k]) for k in tpl["batch"]}
    flat = json.dumps(tpl)
    assert "null" in flat and not any(ch.isdigit() for ch in flat.replace('"seed": 7', ""))


def test_a_filled_in_template_grades(tmp_path, capsys):
    cli.main(["example", "--answer-template"])
    tpl = json.loads(capsys.readouterr().out)
    tpl["Sigma_pred"] = student()["Sigma_pred"]
    res = graded(tmp_path, capsys, tpl)
    assert res["given"] == 1 and res["right"] == 1


def class_folder(tmp_path):
    folder = tmp_path / "class"
    folder.mkdir()
    answers = {"ann.json": student(), "ben.json": student(mistake="atan"), "cho.json": student(mistake="atan"),
               "dan.json": student(mistake="box_H"), "eve.json": {"mu_pred": student()["mu_pred"]}}
    for name, data in answers.items():
        (folder / name).write_text(json.dumps(data))
    (folder / "notes.txt").write_text("not an answers file")
    return folder


def test_class_mode_counts_text_csv_and_plot(tmp_path, capsys):
    folder = class_folder(tmp_path)
    out = run_grade(capsys, folder, "--csv", tmp_path / "s.csv", "--plot", tmp_path / "s.png")
    assert "5 students; 2 with every given quantity right" in out
    assert "/33 right, first wrong z_hat, diagnosis atan" in next(line for line in out.splitlines() if "ben.json" in line)
    rows = list(csv.DictReader(io.StringIO((tmp_path / "s.csv").read_text())))
    q = {r["name"]: r for r in rows if r["kind"] == "quantity"}
    m = {r["name"]: r for r in rows if r["kind"] == "mistake"}
    assert (q["mu_pred"]["right"], q["mu_pred"]["wrong"], q["mu_pred"]["not_given"]) == ("5", "0", "0")
    assert (q["z_hat"]["right"], q["z_hat"]["wrong"], q["z_hat"]["not_given"]) == ("2", "2", "1")
    assert (q["H"]["right"], q["H"]["wrong"]) == ("3", "1")
    assert list(q) == list(grading.quantity_shapes())
    assert (m["atan"]["students"], m["box_H"]["students"], m["minus_Q"]["students"]) == ("2", "1", "0")
    assert m["no_wrap"]["not_visible"] == "5" and m["atan"]["not_visible"] == "1"  # eve gave mu_pred only
    assert (tmp_path / "s.png").read_bytes().startswith(b"\x89PNG")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["class", "s.csv", "s.png"]  # no temporary files left
    js = json.loads(run_grade(capsys, folder, "--format", "json"))
    assert js["summary"]["mistakes"]["atan"]["students"] == 2 and len(js["students"]) == 5


def test_class_mode_same_plot_bytes_twice(tmp_path, capsys):
    folder = class_folder(tmp_path)
    run_grade(capsys, folder, "--plot", tmp_path / "a.svg")
    run_grade(capsys, folder, "--plot", tmp_path / "b.svg")
    assert (tmp_path / "a.svg").read_bytes() == (tmp_path / "b.svg").read_bytes()


def bad(capsys, *argv):
    with pytest.raises(SystemExit) as exc:
        cli.main(["grade", *map(str, argv)])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and err.count("\n") == 1, err
    return err


@pytest.mark.parametrize("fail_at, replaced", [("write", 0), ("second rename", 1)])
def test_a_failed_summary_write_says_which_files_were_replaced(tmp_path, capsys, monkeypatch, fail_at, replaced):
    folder = class_folder(tmp_path)
    csv_path, plot_path = tmp_path / "s.csv", tmp_path / "s.png"
    csv_path.write_text("old csv")
    plot_path.write_bytes(b"old plot")
    real_fdopen, real_replace, calls = os.fdopen, os.replace, []

    def fdopen(fd, mode):
        calls.append("fdopen")
        if fail_at == "write" and calls.count("fdopen") == 2:
            os.close(fd)
            raise OSError(28, "No space left on device")
        return real_fdopen(fd, mode)

    def replace(src, dst):
        calls.append("replace")
        if fail_at == "second rename" and calls.count("replace") == 2:
            raise OSError(5, "Input/output error")
        real_replace(src, dst)
    monkeypatch.setattr(os, "fdopen", fdopen)
    monkeypatch.setattr(os, "replace", replace)
    err = bad(capsys, folder, "--csv", csv_path, "--plot", plot_path)
    monkeypatch.undo()
    assert f"--plot {plot_path}: cannot write it" in err
    assert ("nothing was replaced" if replaced == 0 else f"{csv_path} was already replaced") in err
    assert (csv_path.read_text() != "old csv") == bool(replaced)  # the csv is the new one only after its rename
    assert plot_path.read_bytes() == b"old plot"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["class", "s.csv", "s.png"]  # no temporary file left


VALID = student()


@pytest.mark.parametrize("data, key", [
    ({"mu_pred": [1, 0]}, "mu_pred"),
    ({"Sigma_pred": [1, 0, 0]}, "Sigma_pred[0]"),
    ({"incremental": [{"K": VALID["incremental"][0]["K"]}] * 3}, "incremental"),
    ({"incremental": [None, None, {"Sigma": [[1, 0, 0], [0, 1, 0], [0, 0, "1"]]}, None]}, "incremental[2].Sigma[2][2]"),
    ({"incremental": [None, None, {"Sigma": [[1, 0, 0], [0, 1, 0], [0, 0, None]]}, None]}, "incremental[2].Sigma"),
    ({"batch": {"mu": [1, 0, True]}}, "batch.mu[2]"),
    ({"batch": {"mu": [1, 0, float("nan")]}}, "batch.mu[2]"),
    ({"batch": {"mu": [1, 0, float("inf")]}}, "batch.mu[2]"),
    ({"batch": {"Q": [[1, 0], [0, 1]]}}, "batch.Q"),
    ({"mu_hat": [1, 0, 0]}, "mu_hat"),
    ({"incremental": [{"k": [1]}, None, None, None]}, "incremental[0].k"),
    ({"seed": "3"}, "seed"),
    ([1, 2, 3], "the file"),
])
def test_bad_answers_exit_2_with_one_line_naming_the_key(tmp_path, capsys, data, key):
    folder = tmp_path / "class"
    folder.mkdir()
    path = folder / "a.json"
    path.write_text(json.dumps(data))  # json writes NaN and Infinity, as a careless script would
    err = bad(capsys, path)
    assert err.startswith(f"python -m ekfteach grade: error: {path}: {key}"), err
    err = bad(capsys, folder, "--csv", tmp_path / "x.csv")  # class mode: refused, nothing written
    assert f"{path}: {key}" in err
    assert not (tmp_path / "x.csv").exists()


def test_missing_non_json_and_seed_mismatch_refused(tmp_path, capsys):
    assert "cannot read it" in bad(capsys, tmp_path / "nope.json")
    (tmp_path / "a.json").write_text("{mu_pred: [1, 0, 0]")
    assert "not JSON" in bad(capsys, tmp_path / "a.json")
    (tmp_path / "a.json").write_text(json.dumps({"seed": 3}))
    assert "seed: the file says 3, --seed says 4" in bad(capsys, tmp_path / "a.json", "--seed", "4")
    assert "--csv needs ANSWERS to be a folder" in bad(capsys, tmp_path / "a.json", "--csv", tmp_path / "x.csv")


def test_one_bad_file_in_a_class_refuses_the_run_and_writes_nothing(tmp_path, capsys):
    folder = class_folder(tmp_path)
    (folder / "zed.json").write_text(json.dumps({"batch": {"Sigma": [[0.1, 0, 0], [0, 0.1, 0], [0, 0, "x"]]}}))
    err = bad(capsys, folder, "--csv", tmp_path / "s.csv", "--plot", tmp_path / "s.png")
    assert "zed.json: batch.Sigma[2][2]" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["class"]
    assert "must end in .png, .pdf or .svg" in bad(capsys, folder, "--plot", tmp_path / "s.jpg")


def test_the_parameterised_computation_without_a_mistake_is_the_filters():
    for seed in (None, 2):
        ex = worked_example(seed)
        want, got = grading.flatten(ex), grading.worked_with(ex)
        assert want.keys() == got.keys()
        for k in want:
            assert np.allclose(got[k], want[k], rtol=0, atol=1e-12), k


def test_rounded_intermediates_are_flagged_at_4_digits_and_right_at_2(tmp_path, capsys):
    # a student who rounds every intermediate result to 4 digits and carries it on
    mu, S = np.array([1.0, 0, 0]), np.array([[0.01, 0, 0], [0, 0.01, 0.01], [0, 0.01, 0.01]])  # steps 2-5 by hand
    steps = []
    for zi, m in zip(Z_REF, LANDMARKS):
        dx, dy = m - mu[:2]
        q = dx * dx + dy * dy
        zh = sig4([np.sqrt(q), np.arctan2(dy, dx) - mu[2]])
        H = sig4([[-dx / np.sqrt(q), -dy / np.sqrt(q), 0], [dy / q, -dx / q, -1]])
        K = sig4(S @ H.T @ np.linalg.inv(sig4(H @ S @ H.T + Q_MEAS)))
        mu = sig4(mu + K @ np.array([zi[0] - zh[0], wrap(zi[1] - zh[1])]))
        S = sig4((np.eye(3) - K @ H) @ S)
        steps.append({"K": K.tolist(), "mu": mu.tolist(), "Sigma": S.tolist()})
    res = graded(tmp_path, capsys, {"incremental": steps})
    assert res["wrong"] >= 6 and res["diagnosis"] == []
    assert all(q["near_expected"] for q in res["quantities"] if not q["right"])
    assert graded(tmp_path, capsys, {"incremental": steps}, "--digits", "2")["wrong"] == 0
