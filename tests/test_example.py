"""The worked example: the reference case against hand calculations, and its JSON form."""
import json

import numpy as np
import pytest

from ekfteach import LectureEKF
from ekfteach.lecture.example import worked_example

LANDMARKS = np.array([[5.0, 5.0], [-5.0, 5.0], [-5.0, -5.0], [5.0, -5.0]])


@pytest.fixture(scope="module")
def ex():
    return worked_example()


def test_prediction_by_hand(ex):
    # from theta = 0 with u = [1, 0]: cos = 1, sin = 0, so G = [[1, 0], [0, 1], [0, 1]] and
    # G R G^T = 0.01 * [[1, 0, 0], [0, 1, 1], [0, 1, 1]]
    np.testing.assert_allclose(ex["mu_pred"], [1, 0, 0])
    np.testing.assert_allclose(ex["Sigma_pred"], [[0.01, 0, 0], [0, 0.01, 0.01], [0, 0.01, 0.01]], atol=1e-15)
    np.testing.assert_allclose(ex["F"], [[1, 0, 0], [0, 1, 1], [0, 0, 1]])


def test_reference_inputs_follow_the_errata(ex):
    np.testing.assert_allclose(ex["c"], [0.017, -0.103], atol=1e-12)
    np.testing.assert_allclose(ex["Q"], np.diag([0.001, 0.001]))
    # atan2 convention: landmarks 2 and 3 (behind) get the handout's bearing + pi, wrapped
    np.testing.assert_allclose(ex["z_noisy"][:, 1], [0.97, -0.65 + np.pi, 0.77 - np.pi, -0.77], atol=1e-12)
    # true pose from u_actual = [1.017, -0.103]: [T cos(phi), T sin(phi), phi]
    np.testing.assert_allclose(ex["true_pose"], [1.017 * np.cos(-0.103), 1.017 * np.sin(-0.103), -0.103])
    np.testing.assert_allclose(ex["true_pose"], [1.0116, -0.1046, -0.103], atol=5e-5)


def test_rank_two_structure_y_equals_theta(ex):
    states = [ex["incremental"][i] for i in range(4)] + [ex["batch"]]
    for s in states:
        assert s["mu"][1] == pytest.approx(s["mu"][2], abs=1e-12)
        S = s["Sigma"]
        np.testing.assert_allclose([S[1, 1], S[1, 2], S[2, 2]], S[1, 1], atol=1e-12)
        np.testing.assert_allclose(S[0, 1], S[0, 2], atol=1e-12)


def test_batch_mu_against_a_hand_calculation(ex):
    """Information form on the two free coordinates: x = 1 + a, y = theta = b, a, b ~ N(0, 0.01).

    For landmark m with d = m - (1, 0): q = |d|^2, z_hat = [sqrt(q), atan2(d_y, d_x)],
    and the reading depends on (a, b) through J = [[-d_x/sqrt(q), -d_y/sqrt(q)], [d_y/q, -d_x/q - 1]].
    The posterior mean is (P0^-1 + sum J^T Q^-1 J)^-1 sum J^T Q^-1 (z - z_hat).
    """
    z = np.array([[6.43, 0.97], [7.91, -0.65 + np.pi], [7.73, 0.77 - np.pi], [6.33, -0.77]])
    info = np.eye(2) / 0.01
    vec = np.zeros(2)
    for (r, psi), (mx, my) in zip(z, LANDMARKS):
        dx, dy = mx - 1.0, my - 0.0
        q = dx * dx + dy * dy
        J = np.array([[-dx / np.sqrt(q), -dy / np.sqrt(q)], [dy / q, -dx / q - 1.0]])
        y = np.array([r - np.sqrt(q), (psi - np.arctan2(dy, dx) + np.pi) % (2 * np.pi) - np.pi])
        info += J.T @ J / 0.001
        vec += J.T @ y / 0.001
    a, b = np.linalg.solve(info, vec)
    np.testing.assert_allclose(ex["batch"]["mu"], [1 + a, b, b], atol=1e-3)
    np.testing.assert_allclose(ex["batch"]["mu"], [1.0166, -0.0844, -0.0844], atol=1e-4)  # docs/errata.md


def test_relinearised_incremental_close_to_batch(ex):
    gap = np.abs(ex["incremental"][-1]["mu"] - ex["batch"]["mu"])
    assert np.max(gap) < 1e-3
    assert np.max(gap) > 0  # re-linearising does change something


def test_shapes(ex):
    assert ex["z_true"].shape == ex["z_noisy"].shape == ex["z_hat"].shape == (4, 2)
    assert ex["H"].shape == (4, 2, 3)
    assert ex["batch"]["H"].shape == (8, 3) and ex["batch"]["K"].shape == (3, 8)
    assert [s["K"].shape for s in ex["incremental"]] == [(3, 2)] * 4


def test_seed_changes_the_noise_and_nothing_else(ex):
    a, b = worked_example(seed=1), worked_example(seed=2)
    for key in ("mu0", "Sigma0", "u", "R", "Q", "landmarks", "mu_pred", "F", "G", "Sigma_pred", "z_hat", "H"):
        np.testing.assert_array_equal(a[key], ex[key], err_msg=key)
        np.testing.assert_array_equal(b[key], ex[key], err_msg=key)
    assert not np.allclose(a["c"], b["c"]) and not np.allclose(a["z_noisy"], b["z_noisy"])
    # same seed, same numbers
    np.testing.assert_array_equal(worked_example(seed=1)["z_noisy"], a["z_noisy"])


def test_seeded_example_is_a_consistent_filter_run():
    ex = worked_example(seed=5)
    rng = np.random.default_rng(5)
    c = rng.multivariate_normal(np.zeros(2), np.diag([0.01, 0.01]))
    np.testing.assert_array_equal(ex["c"], c)
    ekf = LectureEKF(np.zeros(3), np.zeros((3, 3)), ex["R"], ex["Q"])
    ekf.predict(ex["u"])
    ekf.update_batch(ex["z_noisy"], ex["landmarks"])
    np.testing.assert_allclose(ex["batch"]["mu"], ekf.mu)


def test_overriding_the_case_needs_a_seed():
    with pytest.raises(ValueError, match="seed"):
        worked_example(landmarks=[[1, 1]])


def test_cli_json_has_the_promised_keys(ex, capsys):
    from ekfteach.tools.cli import main

    assert main(["example", "--format", "json"]) == 0
    out = capsys.readouterr().out
    data = json.loads(out)
    for key in ("mu_pred", "F", "G", "Sigma_pred", "true_pose", "z_true", "z_noisy", "z_hat", "H",
                "incremental", "batch"):
        assert key in data, key
    assert np.array(data["z_noisy"]).shape == (4, 2) and np.array(data["H"]).shape == (4, 2, 3)
    assert len(data["incremental"]) == 4 and set(data["incremental"][0]) >= {"K", "mu", "Sigma"}
    assert set(data["batch"]) >= {"H", "K", "mu", "Sigma"}
    np.testing.assert_allclose(data["batch"]["mu"], ex["batch"]["mu"], rtol=0, atol=0)
    np.testing.assert_allclose(data["incremental"][2]["Sigma"], ex["incremental"][2]["Sigma"], rtol=0, atol=0)
