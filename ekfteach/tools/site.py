"""The course as a static website that works offline: ``python -m ekfteach site --out DIR``.

:func:`build` assembles a temporary Sphinx source tree that mirrors the repository, so the relative
links the notebooks and the README use (``06_errata.ipynb``, ``../docs/errata.md``, ``docs/errata.md``)
resolve in the site as they do in JupyterLab::

    index.md figures.md api.md   from docs/ (the site's own pages; conf.py and _static/ stay in docs/)
    README.md                    included by index.md between its site markers
    notebooks/NN_*.ipynb         with their stored outputs (never re-executed), widget reprs dropped
    docs/*.md                    the project's documents (docs/errata.md)
    ekfteach/**/*.py             the package's sources, so the index notebook's links to them download
    _figures/NAME.png            every figure of :data:`ekfteach.presentation.figures.FIGURES`, shown by figures.md

and builds it with Sphinx with warnings as errors (a broken link fails the build), all in a temporary
directory. The new site is moved next to ``DIR`` and swapped in only when the build succeeded; a
non-empty ``DIR`` that is not a previous site build (it has no ``.ekfteach-site`` marker) is refused,
so a user's files are never lost.
"""
import glob
import io
import json
import os
import re
import shutil
import tempfile
from contextlib import nullcontext, redirect_stderr, redirect_stdout

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # ekfteach/tools/site.py
MARKER = ".ekfteach-site"
SITE_PAGES = ("index.md", "figures.md", "api.md")
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
# the modules a student calls first, then the rest alphabetically; the command line is not an API
API_FIRST = ("core.models", "core.filter")
API_SKIP = ("tools.cli", "tools.site")


def check_out(out):
    """Raise ``ValueError`` unless ``out`` may receive a site: absent, empty, or a previous site build."""
    if os.path.lexists(out) and not os.path.isdir(out):
        raise ValueError(f"--out {out}: exists and is not a directory")
    if os.path.isdir(out) and os.listdir(out) and not os.path.isfile(os.path.join(out, MARKER)):
        raise ValueError(f"--out {out}: directory is not empty and is not a previous site build "
                         f"(no {MARKER} file); choose a new or empty directory")


def _widget_repr():
    import ipywidgets

    names = sorted(n for n, obj in vars(ipywidgets).items() if isinstance(obj, type) and issubclass(obj, ipywidgets.Widget))
    return re.compile(r"^(%s)\(" % "|".join(names))


def static_notebook(nb):
    """``nb`` (notebook JSON) without widget views and their text reprs such as ``VBox(children=...)``.

    Without a kernel a widget shows nothing, and its repr is noise; the notebook's static figure
    (an ``image/png`` output) stays.
    """
    widget_repr = _widget_repr()
    for cell in nb["cells"]:
        if cell["cell_type"] != "code":
            continue
        kept = []
        for out in cell.get("outputs", []):
            data = out.get("data")
            if data is not None:
                data.pop(WIDGET_VIEW, None)
                text = "".join(data.get("text/plain", ""))
                if not data or (set(data) == {"text/plain"} and widget_repr.match(text)):
                    continue
            kept.append(out)
        cell["outputs"] = kept
    nb["metadata"].pop("widgets", None)
    return nb


def _write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)


def _figures(src):
    """Draw every figure into ``src/_figures`` and list them on the figures page (as markdown)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ekfteach.presentation.figures import FIGURES, figure_bytes

    os.makedirs(os.path.join(src, "_figures"))
    sections = []
    for name, draw in FIGURES.items():
        fig = draw()
        with open(os.path.join(src, "_figures", f"{name}.png"), "wb") as fh:
            fh.write(figure_bytes(fig, "png"))
        plt.close(fig)
        caption = (draw.__doc__ or name).strip().split("\n")[0]
        sections.append(f"\n## `{name}`\n\n```{{figure}} _figures/{name}.png\n:alt: {name}\n\n{caption}\n```\n")
    return "".join(sections)


def _api():
    """One automodule section per public module of the package, grouped by subpackage (markdown)."""
    import importlib
    import pkgutil

    import ekfteach

    out = []
    for group in sorted(m.name for m in pkgutil.iter_modules(ekfteach.__path__) if m.ispkg):
        package = importlib.import_module(f"ekfteach.{group}")
        names = [f"{group}.{m.name}" for m in pkgutil.iter_modules(package.__path__) if not m.name.startswith("_")]
        names = [n for n in names if n not in API_SKIP]
        names = [n for n in API_FIRST if n in names] + sorted(n for n in names if n not in API_FIRST)
        out.append(f"\n## `ekfteach.{group}`\n\n{package.__doc__.strip()}\n")
        out += [f"\n### `ekfteach.{n}`\n\n```{{eval-rst}}\n.. automodule:: ekfteach.{n}\n   :members:\n```\n"
                for n in names]
    return "".join(out)


def assemble(src, root=ROOT):
    """Lay out the Sphinx source tree in ``src`` from the project at ``root`` (see the module docstring).

    Returns the notebook names, in order.
    """
    docs = os.path.join(root, "docs")
    for page in SITE_PAGES:
        shutil.copy(os.path.join(docs, page), os.path.join(src, page))
    shutil.copy(os.path.join(root, "README.md"), os.path.join(src, "README.md"))
    for path in sorted(glob.glob(os.path.join(docs, "*.md"))):
        if os.path.basename(path) not in SITE_PAGES:
            os.makedirs(os.path.join(src, "docs"), exist_ok=True)
            shutil.copy(path, os.path.join(src, "docs", os.path.basename(path)))
    for path in sorted(glob.glob(os.path.join(root, "ekfteach", "**", "*.py"), recursive=True)):
        target = os.path.join(src, os.path.relpath(path, root))
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copy(path, target)
    names = []
    for path in sorted(glob.glob(os.path.join(root, "notebooks", "[0-9][0-9]_*.ipynb"))):
        with open(path, encoding="utf-8") as fh:
            nb = static_notebook(json.load(fh))
        _write(os.path.join(src, "notebooks", os.path.basename(path)), json.dumps(nb, indent=1))
        names.append(os.path.basename(path)[:-6])
    with open(os.path.join(src, "figures.md"), "a", encoding="utf-8") as fh:
        fh.write(_figures(src))
    with open(os.path.join(src, "api.md"), "a", encoding="utf-8") as fh:
        fh.write(_api())
    return names


def build(out, root=ROOT, log=None):
    """Build the site into ``out``; return the notebook names in page order.

    Raises ``ValueError`` (before writing anything) when ``out`` is not absent, empty or a previous
    site build, and ``RuntimeError`` when Sphinx reports a warning (nothing is written to ``out``;
    Sphinx's messages go to ``log``, default stderr).
    """
    from sphinx.cmd.build import build_main

    out = os.path.abspath(out)
    check_out(out)
    parent = os.path.dirname(out)
    work = tempfile.mkdtemp(prefix="ekfteach-site-")
    staging = None
    try:
        src, html = os.path.join(work, "src"), os.path.join(work, "html")
        os.makedirs(src)
        names = assemble(src, root)
        # myst-nb writes beside Sphinx's output folder (jupyter_execute/), so that folder stays in work
        argv = ["-b", "html", "-W", "--keep-going", "-q", "-c", os.path.join(root, "docs"),
                "-d", os.path.join(work, "doctrees"), src, html]
        with redirect_stdout(io.StringIO()), redirect_stderr(log) if log is not None else nullcontext():
            status = build_main(argv)
        if status != 0:
            raise RuntimeError("the Sphinx build failed (warnings are errors; see above)")
        _write(os.path.join(html, MARKER), "Built by `python -m ekfteach site`; the next build replaces this folder.\n")
        _write(os.path.join(html, ".nojekyll"), "")  # GitHub Pages: serve _static/ and _images/ as they are
        # stage next to out (same file system), then swap: out is never half written
        os.makedirs(parent, exist_ok=True)
        staging = tempfile.mkdtemp(prefix=f".{os.path.basename(out)}.", dir=parent)
        new = shutil.move(html, os.path.join(staging, "new"))
        os.chmod(new, 0o755)
        check_out(out)  # again: something may have appeared during the build
        if os.path.isdir(out):
            os.replace(out, os.path.join(staging, "old"))
        os.replace(new, out)
    finally:
        if staging is not None:
            shutil.rmtree(staging, ignore_errors=True)
        shutil.rmtree(work, ignore_errors=True)
    return names
