"""Numbers shown as they are: significant digits, round-off as 0, verdicts instead of round-off."""
import numpy as np
import pytest

from ekfteach.lecture.example import worked_example
from ekfteach.presentation.formatting import agree, fmt, latex, latex_number, markdown, number


def _values():
    rng = np.random.default_rng(7)
    return rng.choice([-1, 1], 400) * 10.0 ** rng.uniform(-8, 7, 400)


@pytest.mark.parametrize("digits", [1, 2, 4, 6])
def test_number_keeps_exactly_the_significant_digits_python_rounds_to(digits):
    for v in _values():
        assert float(number(v, digits)) == float(f"{v:.{digits - 1}e}"), v


def test_number_notation():
    assert number(3.24049e-4) == "3.24e-4"  # trailing zero dropped, scientific below 1e-3
    assert number(-4.79912e-5) == "-4.799e-5"
    assert number(0.0100000000000002) == "0.01"
    assert number(1234.5678) == "1235" and number(123456.0) == "1.235e5" and number(14917.3) == "1.492e4"
    assert number(0.00099996) == "0.001"  # rounding up crosses into the next decade
    assert number(-0.0) == "0" and number(-1e-9, decimals=3) == "0.000"


def test_incremental_and_batch_covariances_can_be_told_apart():
    ex = worked_example()
    inc, bat = fmt(ex["incremental"][-1]["Sigma"]), fmt(ex["batch"]["Sigma"])
    assert inc != bat
    assert "4.726e-4" in inc and "4.753e-4" in bat
    assert "-4.799e-5" in fmt(ex["incremental"][2]["Sigma"])  # fixed 4 decimals showed 0.0000
    assert "2.703e-7" in inc  # fixed 6 decimals showed 0.000000


def test_round_off_entries_print_as_zero_and_real_small_entries_do_not():
    a = np.array([[4.7e-4, 2.5e-19], [-3.1e-20, 2.7e-7]])
    text = fmt(a)
    assert "e-19" not in text and "e-20" not in text and "-0 " not in text
    assert "2.7e-7" in text and "4.7e-4" in text


def test_shown_text_parses_back_to_the_value_within_half_a_unit_of_the_last_digit():
    ex = worked_example()
    for a in (ex["Sigma_pred"], ex["batch"]["K"], ex["batch"]["S"], ex["incremental"][3]["Sigma"], ex["z_hat"]):
        shown = np.array([float(t) for t in fmt(a).replace("[", " ").replace("]", " ").split()]).reshape(a.shape)
        scale = np.abs(a).max()
        small = np.abs(a) <= 1e-10 * scale
        assert np.all(shown[small] == 0)
        np.testing.assert_allclose(shown[~small], a[~small], rtol=5e-4)


def test_the_text_does_not_move_with_round_off():
    """What another CPU's BLAS changes (the last bits) never changes what is printed."""
    ex = worked_example()
    arrays = [ex[k] for k in ("mu_pred", "Sigma_pred", "z_hat", "H")]
    arrays += [s[k] for s in ex["incremental"] for k in ("K", "mu", "Sigma", "S")]
    arrays += [ex["batch"][k] for k in ("K", "mu", "Sigma", "S")]
    for a in arrays:
        for scale in (1 + 4e-16, 1 - 4e-16, 1 + 1e-13):
            assert fmt(a * scale) == fmt(a)
        assert fmt(a + 1e-19 * np.sign(a + 0.5)) == fmt(a)


@pytest.mark.parametrize("kw", [{"digits": 0}, {"digits": 18}, {"digits": 2.5}, {"digits": True}, {"decimals": -1},
                                {"decimals": 18}, {"decimals": 309}])
def test_digits_and_decimals_are_bounded(kw):
    with pytest.raises(ValueError):
        fmt([1.0, 2.0], **kw)


def test_nan_cannot_be_shown_as_a_number():
    with pytest.raises(ValueError, match="finite"):
        fmt([1.0, np.nan])


def test_agree_prints_a_verdict_never_the_round_off():
    assert agree([1.0, 2.0], [1.0, 2.0 + 4e-16]) == "agree to 1e-8: True"
    assert agree([1.0, 2.0], [1.0, 2.00033], tol=1e-8) == "agree to 1e-8: False (largest gap 3.3e-4)"
    assert agree(np.eye(2), np.eye(2), tol=1e-6) == "agree to 1e-6: True"
    for tol in (1e-12, 0, -1, np.nan, "1e-8"):
        with pytest.raises(ValueError, match="tol"):
            agree(1.0, 1.0, tol)
    with pytest.raises(ValueError, match="shape"):
        agree([1.0], [1.0, 2.0])


def test_latex_uses_powers_of_ten_and_markdown_names_rows():
    assert latex_number(2.703e-7) == r"2.703 \times 10^{-7}"
    assert latex([[1, 0], [0, 4.7e-4]]) == r"\begin{bmatrix} 1 & 0 \\ 0 & 4.7 \times 10^{-4} \end{bmatrix}"
    md = markdown(np.diag([1.0, 2.0, 3.0]), row_names=["x", "y", "theta"], col_names=["x", "y", "theta"])
    assert md.splitlines()[0] == "| | x | y | theta |" and md.splitlines()[-1] == "| theta | 0 | 0 | 3 |"
    with pytest.raises(ValueError, match="row_names"):
        markdown(np.eye(2), row_names=["x"])
