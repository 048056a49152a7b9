"""The handout's numbers are shown exactly as printed: every token of the transcription, nothing added."""
import re

import pytest

from ekfteach.lecture import handout
from ekfteach.lecture.printed import digits_for, printed, significant_digits


@pytest.mark.parametrize("key", sorted(handout.PRINTED_TEXT))
def test_every_token_is_shown_unchanged(key):
    shown = re.findall(r"[^\s\[\]]+", printed(key))
    assert shown == handout.PRINTED_TEXT[key].replace(";", " ").replace("|", " ").split()


def test_no_invented_zeros():
    assert "0.00029 " in printed("Sigma1") + " " and "0.00029000" not in printed("Sigma1")
    assert "9.90978e-5" in printed("Sigma1") and "1.3953e-5" in printed("Sigma4")


def test_significant_digits_by_hand():
    assert [significant_digits(t) for t in ("0.00029", "9.90978e-5", "0.10", "-0.098", "7.81")] == [2, 6, 2, 2, 3]
    assert digits_for("Sigma4") == 7  # 1.3953e-5 has 5, two more for the computed value
    assert printed("H", block=1).count("[") == 3  # one 2x3 block
