"""The student edition of the notebooks: solutions replaced by stubs, revealable answers removed.

The repository's notebooks are the instructor's edition. A code cell tagged ``solution`` holds
only top-level function definitions and simple assignments of an answer (plus comments); in the
student edition each ``def`` keeps its signature and docstring and its body becomes
``raise NotImplementedError("exercise: write this")``, each assignment becomes
``name = None  # your answer``, top-level comments stay. Anything else in a solution cell is an
error: the tool cannot know what to hide. Markdown ``<details> ... </details>`` blocks (the
answers to discussion exercises) are removed.

Outputs: a notebook with a stubbed cell has every output and execution count cleared. The
stored outputs after a stub were computed with the solution (a check printing "right", a
figure of the right answer): they would give the answer away and would not be what the
student's run shows. Clearing them costs nothing; re-executing would cost a kernel run per
notebook and store the "not answered yet" feedback the student gets anyway. A notebook
without solution cells keeps its outputs (its code is unchanged, so they are still true).
"""
import ast
import copy
import glob
import os
import re

STUB_BODY = 'raise NotImplementedError("exercise: write this")'
ANSWER_STUB = "None  # your answer"
_DETAILS = re.compile(r"<details\b[^>]*>.*?</details>[ \t]*\n?", re.DOTALL | re.IGNORECASE)


def _def_stub(node, lines):
    """The source of ``def`` ``node`` with its body replaced, signature and docstring as written."""
    body = node.body
    doc = body[0] if (isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
                      and isinstance(body[0].value.value, str)) else None
    keep_to = doc.end_lineno if doc is not None else body[0].lineno - 1  # last line kept, 1-based
    rest = body[1] if doc is not None and len(body) > 1 else None
    start = node.decorator_list[0].lineno if node.decorator_list else node.lineno
    on_header = body[0].lineno == node.lineno or (rest is not None and rest.lineno == doc.end_lineno)
    if doc is None:  # comments above the first statement belong to the solution
        while keep_to > node.lineno and (not lines[keep_to - 1].strip() or lines[keep_to - 1].lstrip().startswith("#")):
            keep_to -= 1
    if on_header:
        # body on the def line (or code after the docstring on its line): rebuild it
        new = copy.deepcopy(node)
        new.body = ([doc] if doc is not None else []) + [ast.parse(STUB_BODY).body[0]]
        return ast.unparse(new)
    indent = " " * body[0].col_offset
    header = lines[start - 1:keep_to]
    return "\n".join(header + [indent + STUB_BODY])


def stub_source(source, where="cell"):
    """The student's version of a solution cell's source.

    >>> print(stub_source('def f(x):\\n    "Twice x."\\n    return 2 * x\\n\\nanswer_1 = 0.83  # why\\n'))
    def f(x):
        "Twice x."
        raise NotImplementedError("exercise: write this")
    <BLANKLINE>
    answer_1 = None  # your answer
    <BLANKLINE>

    Raises
    ------
    ValueError
        Naming ``where`` and the line, for anything but ``def`` and ``name = value``.
    """
    try:
        tree = ast.parse(source)
    except SyntaxError as exc:
        raise ValueError(f"{where}: a solution cell must be plain Python (line {exc.lineno}: {exc.msg})") from None
    lines = source.splitlines()
    out, done = [], 0  # `done`: source lines already handled
    for node in tree.body:
        start = node.decorator_list[0].lineno if getattr(node, "decorator_list", None) else node.lineno
        if node.col_offset:
            raise ValueError(f"{where}, line {node.lineno}: two statements on one line")
        out += lines[done:start - 1]  # comments and blank lines between statements
        if isinstance(node, ast.FunctionDef):
            out.append(_def_stub(node, lines))
        elif isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
            out.append(f"{node.targets[0].id} = {ANSWER_STUB}")
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and node.value is not None:
            out.append(f"{node.target.id} = {ANSWER_STUB}")
        else:
            raise ValueError(f"{where}, line {node.lineno}: a solution cell may hold only function definitions and "
                             f"simple assignments `name = value`; found {type(node).__name__} "
                             f"`{lines[node.lineno - 1].strip()[:40]}`")
        done = node.end_lineno
    out += lines[done:]
    return "\n".join(out) + ("\n" if source.endswith("\n") else "")


def remove_details(text, where="cell"):
    """Markdown ``text`` without its ``<details> ... </details>`` blocks.

    >>> remove_details("Why?\\n<details><summary>Answer</summary>Because.</details>\\nNext.")
    'Why?\\nNext.'
    """
    text, _ = _DETAILS.subn("", text)
    if re.search(r"<details\b", text, re.IGNORECASE):
        raise ValueError(f"{where}: <details> without a matching </details>")
    return text


def student_notebook(nb, name="notebook"):
    """The student edition of one notebook (an ``nbformat`` node); ``nb`` is not changed.

    Returns
    -------
    (NotebookNode, int)
        The new notebook and the number of solution cells stubbed.
    """
    nb = copy.deepcopy(nb)
    cells, stubbed = [], 0
    for i, cell in enumerate(nb.cells):
        where = f"{name} cell {i + 1}"
        tags = list(cell.get("metadata", {}).get("tags", []))
        if cell.cell_type == "code" and "solution" in tags:
            cell.source = stub_source(cell.source, where)
            # the stub is for filling in: shown, not collapsed, and no longer a solution
            cell.metadata["tags"] = [("exercise" if t == "solution" else t) for t in tags if t != "hide-input"]
            cell.metadata.get("jupyter", {}).pop("source_hidden", None)
            if "jupyter" in cell.metadata and not cell.metadata["jupyter"]:
                del cell.metadata["jupyter"]
            stubbed += 1
        elif cell.cell_type == "markdown" and "<details" in cell.source.lower():
            cell.source = remove_details(cell.source, where)
            if not cell.source.strip():
                continue
        cells.append(cell)
    nb.cells = cells
    if stubbed:
        for cell in nb.cells:  # see the module docstring
            if cell.cell_type == "code":
                cell.outputs, cell.execution_count = [], None
    nb.metadata.pop("jupytext", None)  # no .py twin: it would hold the solutions
    nb.metadata["ekfteach"] = {"edition": "student"}  # what lets a later run replace this file
    return nb, stubbed


def _is_student_edition(path):
    """Whether ``path`` is a notebook this tool wrote (an instructor's notebook never carries the mark)."""
    import json

    try:
        with open(path, encoding="utf-8") as fh:
            return json.load(fh)["metadata"]["ekfteach"]["edition"] == "student"
    except (OSError, ValueError, KeyError, TypeError, RecursionError):
        return False


def write_edition(src_dir, out_dir):
    """Write the student edition of every ``NN_*.ipynb`` in ``src_dir`` into ``out_dir``.

    Every notebook is converted before anything is written; each file goes through a
    temporary name in ``out_dir`` and ``os.replace``. Returns the paths written. Other files
    in ``out_dir`` are left alone; a notebook of the same name there is replaced only when it
    is a student edition written before (its metadata says so), never an instructor's notebook.

    Raises
    ------
    ValueError
        No notebooks, a solution cell the tool cannot stub (naming notebook, cell and line),
        an output folder that cannot be written, or ``out_dir`` the same folder as ``src_dir``.
    """
    import nbformat

    paths = sorted(glob.glob(os.path.join(src_dir, "[0-9]*.ipynb")))
    if not paths:
        raise ValueError(f"--dir {src_dir}: no numbered notebooks (NN_name.ipynb)")
    if os.path.abspath(out_dir) == os.path.abspath(src_dir) or (
            os.path.isdir(out_dir) and os.path.samefile(out_dir, src_dir)):  # a symlink, or ../repo/notebooks
        raise ValueError(f"--out {out_dir}: that is the instructor's folder; the edition would overwrite it")
    texts = []
    for path in paths:
        name = os.path.basename(path)
        nb, _ = student_notebook(nbformat.read(path, as_version=4), name)
        texts.append((os.path.join(out_dir, name), nbformat.writes(nb) + "\n"))
    for path, _ in texts:
        if os.path.lexists(path) and not _is_student_edition(path):
            raise ValueError(f"--out {out_dir}: {os.path.basename(path)} there is not a student edition "
                             f"(an instructor's notebook?); it is left alone, and nothing was written")
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"--out {out_dir}: cannot create it ({exc.strerror})") from None
    if not os.access(out_dir, os.W_OK):
        raise ValueError(f"--out {out_dir}: directory is not writable")
    from ekfteach.tools.files import write_atomic

    for path, text in texts:
        write_atomic(path, text.encode("utf-8"))
    return [p for p, _ in texts]
