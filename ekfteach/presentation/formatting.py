"""Numbers as a student reads them: significant digits, aligned, and the same text on every machine.

Covariances in this course span five orders of magnitude (0.01 after a prediction, 2.7e-7 for a
cross term after four landmarks), so fixed decimals either hide them (``0.0000``) or drown them in
zeros. Everything a notebook prints or nbval compares goes through :func:`fmt`, which shows each
entry with ``digits`` significant digits (scientific notation below 1e-3), and prints entries that
are floating-point round-off relative to their own array (below ``1e-10`` of its largest entry)
as ``0``. Round-off is the one thing whose digits change from one CPU or BLAS build to another;
two results that should agree are compared with :func:`agree`, which prints a verdict against a
stated tolerance and never the round-off itself.
"""
import math

import numpy as np

#: Entries smaller than this fraction of their array's largest entry are round-off and print as 0.
ZERO_FRACTION = 1e-10
#: A float holds 17 significant digits; more would print digits that are not there.
MAX_DIGITS = 17


def _check_digits(digits, decimals):
    if decimals is not None:
        if isinstance(decimals, bool) or not isinstance(decimals, (int, np.integer)) or not 0 <= decimals <= MAX_DIGITS:
            raise ValueError(f"decimals must be a whole number from 0 to {MAX_DIGITS}, got {decimals!r}")
    elif isinstance(digits, bool) or not isinstance(digits, (int, np.integer)) or not 1 <= digits <= MAX_DIGITS:
        raise ValueError(f"digits must be a whole number from 1 to {MAX_DIGITS}, got {digits!r}")


def _real(a, name):
    """``a`` as a new float array, or ValueError naming ``name`` (complex is refused, not cut to its real part)."""
    try:
        arr = np.asarray(a)
        if arr.dtype.kind in "bcUSO":  # "0.5" is text and True a flag, not numbers to show
            raise TypeError(arr.dtype)
        return np.array(arr, dtype=float)
    except (TypeError, ValueError, OverflowError):  # text, ragged lists, ints beyond any float
        text = repr(a)
        raise ValueError(f"{name} must hold real numbers, got {text if len(text) <= 60 else text[:57] + '...'}") from None


def _clean(a):
    """A float array with round-off entries (relative to the array) set to exactly 0.0."""
    arr = _real(a, "a")
    if not np.isfinite(arr).all():
        raise ValueError(f"a must be finite to be shown, got {arr.tolist()}")
    scale = float(np.max(np.abs(arr))) if arr.size else 0.0
    arr[np.abs(arr) <= ZERO_FRACTION * scale] = 0.0
    return arr + 0.0  # -0.0 becomes 0.0, which a student would otherwise read as a sign


def number(v, digits=4, decimals=None):
    """One number as text: ``digits`` significant digits, or fixed ``decimals`` when given.

    Trailing zeros are dropped (``0.01``, not ``0.01000``). Below 1e-3, and where fixed notation
    would show more digits than asked (``14917`` with 4 digits), the number is written in
    scientific notation with a plain exponent (``-4.799e-5``, ``1.492e4``).

    >>> number(3.240490e-4), number(0.0100000000000002), number(-4.79912e-5), number(2.0)
    ('3.24e-4', '0.01', '-4.799e-5', '2')
    >>> number(0.123456, decimals=3), number(-1e-9, decimals=3)
    ('0.123', '0.000')
    """
    arr = _real(v, "v")
    if arr.ndim != 0 or not math.isfinite(arr):
        raise ValueError(f"v must be one finite number, got {arr.tolist()}")
    v = float(arr) + 0.0
    if decimals is not None:
        return f"{round(v, decimals) + 0.0:.{decimals}f}"
    if v == 0.0:
        return "0"
    exponent = math.floor(math.log10(abs(float(f"{v:.{digits - 1}e}"))))  # after rounding: 9.9996 -> 10
    if -3 <= exponent < min(5, digits):  # fixed only where it shows no more digits than asked
        text = f"{v:.{max(digits - 1 - exponent, 0)}f}"
        return text.rstrip("0").rstrip(".") if "." in text else text
    mantissa, exp = f"{v:.{digits - 1}e}".split("e")
    if "." in mantissa:
        mantissa = mantissa.rstrip("0").rstrip(".")
    return f"{mantissa}e{int(exp)}"


def _cells(a, digits, decimals):
    arr = _clean(a)
    return arr, np.vectorize(lambda v: number(v, digits, decimals), otypes=[object])(arr) if arr.size else arr


def fmt(a, digits=4, decimals=None):
    """Aligned text of a scalar, vector or matrix, ``digits`` significant digits per entry.

    ``decimals`` switches to fixed-point with that many decimals (for poses and readings, where
    the absolute size matters more than the relative one).

    >>> print(fmt([[3.240490e-4, 1.39534e-5], [1.39534e-5, 1.22253e-4]]))
    [[ 3.24e-4  1.395e-5]
     [1.395e-5  1.223e-4]]
    >>> print(fmt([1.0, -2.5e-19, 0.5]))
    [1  0  0.5]
    >>> fmt(-0.00001, decimals=3)
    '0.000'
    """
    _check_digits(digits, decimals)
    arr, cells = _cells(a, digits, decimals)
    if arr.ndim == 0:
        return cells.item() if arr.size else ""
    if arr.ndim == 1:  # one row: nothing to align with
        return "[" + "  ".join(cells) + "]"
    width = max((len(c) for c in cells.flat), default=0)
    rows = cells.reshape(-1, arr.shape[-1])
    lines = ["  ".join(c.rjust(width) for c in row) for row in rows]
    return "[" + "\n ".join(f"[{line}]" for line in lines) + "]"


def show(name, a, digits=4, decimals=None, note=""):
    """Print ``name = <matrix>`` with the matrix aligned under its first row, and an optional note."""
    lines = fmt(a, digits, decimals).splitlines()
    pad = " " * (len(name) + 3)
    print(f"{name} = " + ("\n" + pad).join(lines) + (f"   ({note})" if note else ""))


def tolerance_text(tol):
    """A tolerance as a reader writes it: ``1e-8``, ``5e-4``, ``0.01``."""
    return number(tol, 2)


def agree(a, b, tol=1e-8):
    """A verdict that two results agree to ``tol`` (largest absolute gap), never the round-off itself.

    ``tol`` must be at least 1e-9: a smaller one would be at the level of round-off, which
    differs from one machine to the next. A real gap (larger than ``tol``) is printed with 2
    significant digits.

    >>> agree([1.0, 2.0], [1.0, 2.0 + 3e-16])
    'agree to 1e-8: True'
    >>> agree([1.0, 2.0], [1.0, 2.0003])
    'agree to 1e-8: False (largest gap 3e-4)'
    """
    if isinstance(tol, bool) or not isinstance(tol, (int, float, np.floating)) or not 1e-9 <= float(tol) < math.inf:
        raise ValueError(f"tol must be a number of at least 1e-9 (smaller is round-off), got {tol!r}")
    a, b = _real(a, "a"), _real(b, "b")
    if a.shape != b.shape:
        raise ValueError(f"a and b must have the same shape, got {a.shape} and {b.shape}")
    if not (np.isfinite(a).all() and np.isfinite(b).all()):  # before subtracting: inf - inf warns
        raise ValueError("a and b must be finite")
    gap = float(np.max(np.abs(a - b))) if a.size else 0.0
    ok = gap <= tol
    return f"agree to {tolerance_text(tol)}: {ok}" + ("" if ok else f" (largest gap {number(gap, 2)})")


def latex_number(v, digits=4, decimals=None):
    r"""One number in LaTeX math: ``3.24 \times 10^{-4}`` rather than ``3.24e-4``.

    >>> latex_number(-4.79912e-5)
    '-4.799 \\times 10^{-5}'
    """
    text = number(v, digits, decimals)
    if "e" not in text:
        return text
    mantissa, exp = text.split("e")
    return rf"{mantissa} \times 10^{{{int(exp)}}}"


def latex(a, digits=4, decimals=None):
    r"""A ``bmatrix`` for LaTeX (vectors as columns), entries with ``digits`` significant digits.

    >>> print(latex([1, 0.5, 2.7e-7]))
    \begin{bmatrix} 1 \\ 0.5 \\ 2.7 \times 10^{-7} \end{bmatrix}
    """
    _check_digits(digits, decimals)
    arr = _clean(a)
    rows = arr.reshape(-1, 1) if arr.ndim <= 1 else arr
    body = r" \\ ".join(" & ".join(latex_number(v, digits, decimals) for v in row) for row in rows)
    return r"\begin{bmatrix} " + body + r" \end{bmatrix}"


def markdown(a, digits=4, decimals=None, row_names=None, col_names=None):
    """A Markdown table of a matrix (a vector as one column), rows and columns named or numbered from 1.

    >>> print(markdown([1.0, 0.0, 0.0], row_names=["x", "y", "theta"], col_names=[""]))
    | |  |
    |---|---:|
    | x | 1 |
    | y | 0 |
    | theta | 0 |
    """
    _check_digits(digits, decimals)
    arr = _clean(a)
    rows = arr.reshape(-1, 1) if arr.ndim <= 1 else arr
    row_names = [str(i + 1) for i in range(rows.shape[0])] if row_names is None else list(row_names)
    col_names = [str(j + 1) for j in range(rows.shape[1])] if col_names is None else list(col_names)
    if len(row_names) != rows.shape[0] or len(col_names) != rows.shape[1]:
        raise ValueError(f"row_names and col_names must name {rows.shape[0]} rows and {rows.shape[1]} columns")
    head = "| | " + " | ".join(col_names) + " |"
    rule = "|---|" + "---:|" * rows.shape[1]
    body = [f"| {name} | " + " | ".join(number(v, digits, decimals) for v in row) + " |"
            for name, row in zip(row_names, rows)]
    return "\n".join([head, rule] + body)
