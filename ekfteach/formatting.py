"""Matrices as a student reads them: rounded, aligned, and the same text on every machine.

numpy's default repr changes with its version (``np.float64(2.33)``) and the last digits of a
product change with the BLAS thread count, so anything a notebook prints or nbval compares goes
through :func:`fmt`: round to fixed decimals, turn -0.0 into 0.0, print fixed-point.
"""
import numpy as np


def _clean(a, decimals):
    # adding 0.0 turns the -0.0 that rounding leaves into 0.0
    return np.round(np.asarray(a, dtype=float), decimals) + 0.0


def fmt(a, decimals=4):
    """Aligned fixed-point text of a scalar or array.

    >>> print(fmt([[1, -1e-9], [0.123456, 2]]))
    [[ 1.0000  0.0000]
     [ 0.1235  2.0000]]
    >>> fmt(-0.00001, 3)
    '0.000'
    """
    arr = _clean(a, decimals)
    if arr.ndim == 0:
        return f"{float(arr):.{decimals}f}"
    return np.array2string(arr, precision=decimals, floatmode="fixed", suppress_small=True, max_line_width=120,
                           separator=" ", sign=" ")


def show(name, a, decimals=4, note=""):
    """Print ``name = <matrix>`` with the matrix aligned under its first row, and an optional note."""
    lines = fmt(a, decimals).splitlines()
    pad = " " * (len(name) + 3)
    print(f"{name} = " + ("\n" + pad).join(lines) + (f"   ({note})" if note else ""))


def latex(a, decimals=4):
    r"""A bmatrix for LaTeX (vectors as columns).

    >>> print(latex([1, 0.5], 2))
    \begin{bmatrix} 1.00 \\ 0.50 \end{bmatrix}
    """
    arr = _clean(a, decimals)
    rows = arr.reshape(-1, 1) if arr.ndim == 1 else arr
    body = r" \\ ".join(" & ".join(f"{v:.{decimals}f}" for v in row) for row in rows)
    return r"\begin{bmatrix} " + body + r" \end{bmatrix}"


def markdown(a, decimals=4):
    """A Markdown table of a matrix (a vector as one column), columns numbered from 1.

    >>> print(markdown([[1, 2]], 1))
    | | 1 | 2 |
    |---|---:|---:|
    | 1 | 1.0 | 2.0 |
    """
    arr = _clean(a, decimals)
    rows = arr.reshape(-1, 1) if arr.ndim == 1 else arr
    head = "| | " + " | ".join(str(j + 1) for j in range(rows.shape[1])) + " |"
    rule = "|---|" + "---:|" * rows.shape[1]
    body = [f"| {i + 1} | " + " | ".join(f"{v:.{decimals}f}" for v in row) + " |" for i, row in enumerate(rows)]
    return "\n".join([head, rule] + body)
