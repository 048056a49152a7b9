"""The handout's printed numbers shown exactly as printed, and computed values beside them.

A printed ``0.00029`` is shown as ``0.00029`` (not ``0.00029000``, which would invent three digits the
handout never gave), ``1.04852e-6`` as ``1.04852e-6``. Computed values are shown with two significant
digits more than the printed number has, so a reader sees *why* a verdict says agrees or differs.
"""
import numpy as np

from ekfteach.lecture import handout
from ekfteach.presentation.formatting import fmt


def significant_digits(token):
    """Significant digits a printed number shows: ``"0.00029"`` -> 2, ``"1.04852e-6"`` -> 6, ``"0.10"`` -> 2.

    >>> [significant_digits(t) for t in ("0.00029", "1.04852e-6", "0.10", "-0.098", "1", "0")]
    [2, 6, 2, 2, 1, 1]
    """
    mantissa = token.lower().partition("e")[0].lstrip("+-")
    digits = mantissa.replace(".", "").lstrip("0")
    return max(len(digits), 1)


def _blocks(key):
    return [[row.split() for row in block.split(";")] for block in handout.PRINTED_TEXT[key].split("|")]


def printed(key, block=None):
    """The transcription of ``handout.PRINTED_TEXT[key]`` as aligned rows, every token unchanged.

    ``block`` picks one block of a key printed as several matrices (``"H"``: H^1..H^4, from 0).

    >>> print(printed("Sigma1"))
    [[   0.00029  1.04852e-6  1.04852e-6]
     [1.04852e-6  9.90978e-5  9.90978e-5]
     [1.04852e-6  9.90978e-5  9.90978e-5]]
    """
    blocks = _blocks(key)
    width = max(len(t) for b in blocks for row in b for t in row)
    if block is not None:
        blocks = [blocks[block]]
    texts = []
    for b in blocks:
        rows = ["  ".join(t.rjust(width) for t in row) for row in b]
        texts.append(f"[{rows[0]}]" if len(rows) == 1 else "[" + "\n ".join(f"[{r}]" for r in rows) + "]")
    return "\n".join(texts)


def digits_for(key, extra=2, most=8):
    """Significant digits to show a computed value beside printed ``key``: the printed ones plus ``extra``."""
    tokens = [t for b in _blocks(key) for row in b for t in row]
    return min(max(significant_digits(t) for t in tokens) + extra, most)


def show_printed(name, key, note="", block=None):
    """Print ``name = <the printed numbers of key (or of one block), as printed>``."""
    _show(name, printed(key, block), note)


def show_computed(name, key, value, note=""):
    """Print ``name = <value>`` with :func:`digits_for` ``key`` significant digits."""
    value = np.asarray(value, dtype=float)
    shape = handout.PRINTED[key].shape
    # a whole printed quantity takes its printed shape (an 8-vector of readings as 4 rows); a block keeps its own
    _show(name, fmt(value.reshape(shape) if value.size == np.prod(shape) else value, digits_for(key)), note)


def _show(name, text, note):
    pad = " " * (len(name) + 3)
    print(f"{name} = " + ("\n" + pad).join(text.splitlines()) + (f"   ({note})" if note else ""))
