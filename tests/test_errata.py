"""Each mistake in docs/errata.md, reproduced by ekfteach.lecture.errata, gives the digits the audit reports."""
import numpy as np
import pytest

from ekfteach.lecture import errata, handout
from ekfteach.lecture.example import MEASUREMENT_COV, worked_example
from ekfteach.core.filter import bearing_residual
from ekfteach.studies.linearisation import incremental_at_fixed_point
from ekfteach.core.models import measure, measurement_jacobian

P = handout.PRINTED
L = handout.LANDMARKS


@pytest.fixture(scope="module")
def five():
    return errata.five_block_update(P["mu_pred"], P["Sigma_pred"], P["z_noisy"], L, MEASUREMENT_COV)


def test_transcription_shapes_and_precision():
    assert P["z_noisy"].shape == (4, 2) and P["H"].shape == (4, 2, 3) and P["K_batch"].shape == (3, 8)
    assert handout.PRINTED_DECIMALS["K_batch"][1, 2] == 2  # "0.10", not "0.1"
    assert handout.decimals_shown("1.04852e-6") == 11 and handout.decimals_shown("0") == 0


def test_m1_control_noise_typo():
    assert not np.allclose(P["c"] + handout.U1, P["u_actual"])
    true_pose = worked_example()["true_pose"]
    assert errata.verdict("true_pose", true_pose) != "agrees"  # printed pose came from other noise
    np.testing.assert_allclose(true_pose, P["true_pose"], atol=2e-3)


def test_m2_atan_reproduces_the_printed_noise_free_readings():
    z_atan = np.array([errata.measure_atan(P["true_pose"], m) for m in L])
    assert errata.verdict("z_true", z_atan) == "agrees"
    z_atan2 = np.array([measure(P["true_pose"], m) for m in L])
    np.testing.assert_allclose(z_atan2[1:3, 1], [2.54, -2.36], atol=5e-3)
    np.testing.assert_allclose(np.abs(z_atan2[1:3, 1] - z_atan[1:3, 1]), np.pi, atol=1e-12)


def test_m2_unconverted_readings_drive_y_and_theta_off():
    ex = worked_example()
    from ekfteach import LectureEKF
    ekf = LectureEKF(ex["mu0"], ex["Sigma0"], ex["R"], ex["Q"])
    ekf.predict(ex["u"])
    ekf.update_batch(P["z_noisy"], L)
    assert ekf.mu[1] == pytest.approx(0.83, abs=0.03) and ekf.mu[2] == pytest.approx(0.83, abs=0.03)


def test_m3_m4_five_blocks_reproduce_z_hat_h_and_k(five):
    assert errata.verdict("z_hat", five["z_hat"][2:].reshape(4, 2)) != "differs"
    assert errata.verdict("H", five["H"][2:].reshape(4, 2, 3)) == "agrees"
    assert errata.verdict("K_batch", five["K"][:, 2:]) != "differs"
    # M6: 14 of the 16 distinct values round to the printed digits; 0.1085 and -0.1061 do not
    computed, printed = five["K"][1:, 2:].ravel(), P["K_batch"][1:, :].ravel()
    off = {round(c, 4) for c, p in zip(computed, printed) if abs(round(c, 2) - p) > 1e-9}
    off |= {round(c, 4) for c, p in zip(five["K"][0, 2:], P["K_batch"][0]) if abs(round(c, 2) - p) > 1e-9}
    assert off == {0.1085, -0.1061}
    # the correct H of landmark 2 at [1, 0, 0] has q = 61, not 41
    assert not np.allclose(measurement_jacobian(P["mu_pred"], L[1]), P["H"][0], atol=0.01)


def test_m5_m6_batch_result(five):
    np.testing.assert_allclose(five["mu"], [1.7483, 0.7473, 0.7473], atol=1e-4)
    S = five["Sigma"]
    np.testing.assert_allclose([S[0, 0], S[0, 1], S[1, 1], S[1, 2], S[2, 2]],
                               [3.24049e-4, 1.39534e-5, 1.22253e-4, 1.22253e-4, 1.22253e-4], rtol=2e-6)
    assert errata.verdict("Sigma_batch", S) == "agrees"
    assert errata.verdict("mu_batch", five["mu"]) == "agrees"


def test_m7_leftover_landmark1_update(five):
    after = errata.leftover_landmark1_update(five["mu"], five["Sigma"], [0.0, 0.0], L[0], MEASUREMENT_COV)
    np.testing.assert_allclose(after["K"], [[-0.1748, 0.0413], [-0.0794, -0.1102], [-0.0794, -0.1102]], atol=1e-4)
    assert after["Sigma"][0, 0] == pytest.approx(2.8637e-4, rel=1e-4)
    assert after["Sigma"][1, 1] == pytest.approx(9.91018e-5, rel=1e-5)
    np.testing.assert_allclose(after["mu"], [2.6768, 1.1909, 1.1909], atol=1e-4)
    assert errata.verdict("K1", after["K"]) == "agrees"


def test_m8_printed_incremental_result_is_the_batch_copy():
    np.testing.assert_array_equal(P["mu4"], P["mu_batch"])
    np.testing.assert_array_equal(P["Sigma4"], P["Sigma_batch"])
    # Sigma^1 printed has a smaller diagonal than Sigma^4: updates never grow the covariance
    assert np.all(np.diag(P["Sigma1"]) < np.diag(P["Sigma4"]))


def test_literal_box_over_corrects_and_breaks_the_covariance():
    ex = worked_example()
    lit = errata.literal_box_update(ex["mu_pred"], ex["Sigma_pred"], ex["z_noisy"], L, ex["Q"],
                                    measure, measurement_jacobian, bearing_residual)
    np.testing.assert_allclose(lit["mu"][:2], [1.054, -0.282], atol=1e-3)
    assert np.min(np.linalg.eigvalsh((lit["Sigma"] + lit["Sigma"].T) / 2)) < -1e-3


def test_box_jacobian_is_not_the_derivative():
    mu, m = np.array([1.0, 0.0, 0.0]), L[0]
    eps = 1e-6
    num = np.column_stack([(measure(mu + e, m) - measure(mu - e, m)) / (2 * eps) for e in np.eye(3) * eps])
    np.testing.assert_allclose(measurement_jacobian(mu, m), num, atol=1e-7)
    assert np.max(np.abs(errata.box_jacobian(mu, m) - num)) > 0.5


def test_fixed_point_without_first_order_term_double_counts():
    ex = worked_example()
    steps = incremental_at_fixed_point(ex["mu_pred"], ex["Sigma_pred"], ex["z_noisy"], L, ex["Q"], first_order=False)
    np.testing.assert_allclose(steps[-1]["Sigma"], ex["batch"]["Sigma"], atol=1e-12)
    assert 0.04 < np.max(np.abs(steps[-1]["mu"] - ex["batch"]["mu"])) < 0.08


def test_verdict_rejects_mismatched_shapes():
    with pytest.raises(ValueError, match="shape"):
        errata.verdict("mu_batch", np.zeros(2))


def test_audit_verdicts_match_the_errata():
    rows = {r["key"]: r for r in errata.audit()}
    assert set(rows) == set(P)  # every printed quantity is audited
    for key, r in rows.items():
        if not r["mistake"]:
            assert r["verdict_correct"] == "agrees", key
        else:
            assert r["verdict_correct"] == "differs", key
    for key in ("z_true", "z_hat", "H", "K_batch", "mu_batch", "Sigma_batch", "K1", "mu4", "Sigma4"):
        assert rows[key]["verdict_reproduced"] in ("agrees", "agrees to the last digit"), key
    # M7: mu^1 depends on the unknown n1; Sigma^1_yy 9.91018e-5 against the printed 9.90978e-5
    assert rows["mu1"]["verdict_reproduced"] == "differs"
    assert rows["Sigma1"]["reproduced"][0, 0] == pytest.approx(P["Sigma1"][0, 0], abs=5e-6)
