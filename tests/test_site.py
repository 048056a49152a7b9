"""The course website (``python -m ekfteach site``), built once and read in a real headless Chromium.

The site is built once per session and every page is visited once in one browser session (a few tabs
at a time); the tests below check what that visit recorded. The browser is Debian's
``chromium-headless-shell`` (Chromium's own headless build, the one Playwright runs headless by default;
about a quarter less CPU here than the full ``chromium`` in headless mode), or ``chromium`` where only
that is installed. Skipped only where neither (or Playwright) is installed, and never when ``CI=true``:
there a missing browser fails.
"""
import asyncio
import functools
import glob
import io
import json
import os
import re
import shutil
import threading
import time
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from urllib.parse import urlsplit

import pytest

# Sphinx 9 announces its API changes to the extensions; not this project's warnings
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning", "ignore::PendingDeprecationWarning")

from ekfteach.tools import site
from ekfteach.tools.cli import main
from ekfteach.presentation.figures import FIGURES

#: the first that exists is used: the headless build, then the full browser
BROWSERS = ("/usr/bin/chromium-headless-shell", "/usr/bin/chromium")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
NOTEBOOKS = sorted(glob.glob(os.path.join(site.ROOT, "notebooks", "[0-9][0-9]_*.ipynb")))
# what a reader must never see: TeX that MathJax did not typeset (in prose), a widget's repr (in outputs)
RAW = re.compile(r"\$|\\begin\{|\\end\{|\\\(|\\\[|\\frac|\\Sigma|\\mu\b")
WIDGET_REPR = re.compile(r"\b[A-Z]\w*\((children|value|description)=")

COLLECT = """async () => {
    if (window.MathJax && MathJax.startup && MathJax.startup.promise) await MathJax.startup.promise;
    await document.fonts.ready;
    const visible = [];
    const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
    for (let n = walker.nextNode(); n; n = walker.nextNode()) {
        const el = n.parentElement;
        // code is shown verbatim on purpose; typeset math is MathJax's
        if (el.closest('script, style, pre, code, mjx-container') || !el.checkVisibility()) continue;
        visible.push(n.textContent);
    }
    const math = [...document.querySelectorAll('.math')];
    return {
        text: visible.join(' '),
        outputs: [...document.querySelectorAll('.cell_output')].map(e => e.innerText).join(' '),
        math: math.length,
        untypeset: math.filter(e => !e.querySelector('mjx-container')).map(e => e.textContent.slice(0, 80)),
        mjx: document.querySelectorAll('mjx-container').length,
        images: [...document.images].map(i => [i.getAttribute('src'), i.complete && i.naturalWidth > 0]),
        // loaded here: a headless browser never asks for a page's icon itself
        icons: await Promise.all([...document.querySelectorAll('link[rel~="icon"]')].map(async l => {
            const i = new Image();
            i.src = l.href;
            return [l.getAttribute('href'), await i.decode().then(() => i.naturalWidth > 0, () => false)];
        })),
        next: document.querySelector('a.right-next') ? document.querySelector('a.right-next').href : null,
    };
}"""


@pytest.fixture(scope="module")
def chromium():
    """Skip (or, with CI=true, fail) before building anything when there is no browser."""
    why, browser = None, next((b for b in BROWSERS if os.path.isfile(b) and os.access(b, os.X_OK)), None)
    if browser is None:
        why = f"none of {', '.join(BROWSERS)} is installed (apt-get install chromium-headless-shell)"
    else:
        try:
            import playwright.sync_api  # noqa: F401
        except ImportError:
            why = "playwright is not installed (pip install -r requirements.txt)"
    if why and os.environ.get("CI") == "true":
        pytest.fail(f"CI=true and {why}")
    if why:
        pytest.skip(why)
    return browser


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("site") / "site"
    names = site.build(str(out))
    return str(out), names


class _Handler(SimpleHTTPRequestHandler):
    def log_request(self, code="-", size="-"):
        self.server.served.append((self.path, int(code) if str(code).isdigit() else 0))


#: pages open at once: a page mostly waits (fonts, MathJax, the icon fetch), so a few tabs keep the CPU busy
TABS = 3


@pytest.fixture(scope="module")
def visit(chromium, built, tmp_path_factory):
    """Every page of the site, visited once: what the browser saw and every request it made."""
    out, _ = built
    server = ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_Handler, directory=out))
    server.served = []
    threading.Thread(target=server.serve_forever, daemon=True).start()
    base = f"http://127.0.0.1:{server.server_port}/"
    pages = sorted(os.path.relpath(p, out) for p in glob.glob(os.path.join(out, "**", "*.html"), recursive=True)
                   if not os.path.relpath(p, out).startswith(("_static", "_sources")))
    seen = {p: {"console": [], "requests": [], "failed": []} for p in pages}
    try:
        asyncio.run(_walk(chromium, str(tmp_path_factory.mktemp("chromium-profile")), base, pages, seen))
    finally:
        server.shutdown()
        server.server_close()
    return {"pages": seen, "base": base, "served": server.served}


async def _walk(chromium, profile, base, pages, seen):
    """Visit ``pages`` in :data:`TABS` tabs of one browser; each tab records what its own page does."""
    from playwright.async_api import async_playwright

    todo = list(pages)
    async with async_playwright() as pw:
        ctx = await pw.chromium.launch_persistent_context(profile, executable_path=chromium, headless=True,
                                                          args=[f for f in FLAGS if f != "--headless"])

        async def tab():
            page = await ctx.new_page()
            current, pending = {}, set()
            page.on("console", lambda m: m.type == "error" and current["rec"]["console"].append(m.text))
            page.on("pageerror", lambda e: current["rec"]["console"].append(str(e)))
            page.on("request", lambda r: (current["rec"]["requests"].append(r.url), pending.add(r)))
            page.on("requestfinished", pending.discard)
            page.on("requestfailed", lambda r: (pending.discard(r),
                                                current["rec"]["failed"].append(f"{r.url} ({r.failure})")))
            page.on("response", lambda r: r.status >= 400 and current["rec"]["failed"].append(f"{r.url} ({r.status})"))
            while todo:
                p = todo.pop(0)
                current["rec"] = seen[p]
                await page.goto(base + p, wait_until="load")
                seen[p].update(await page.evaluate(COLLECT))
                await _settle(pending)  # late fonts, before the next page aborts them

        await asyncio.gather(*(tab() for _ in range(TABS)))
        await ctx.close()


async def _settle(pending, quiet_ms=150, limit_s=10):
    """Wait until no request of this tab has been in flight for ``quiet_ms``."""
    deadline, quiet = time.monotonic() + limit_s, 0
    while quiet < quiet_ms and time.monotonic() < deadline:
        await asyncio.sleep(0.025)
        quiet = 0 if pending else quiet + 25


def _notebook_page(path):
    return "notebooks/" + os.path.basename(path)[:-6] + ".html"


def test_site_has_every_notebook_errata_figures_and_api(built):
    out, names = built
    assert names == [os.path.basename(p)[:-6] for p in NOTEBOOKS]
    for page in [_notebook_page(p) for p in NOTEBOOKS] + ["index.html", "docs/errata.html", "figures.html", "api.html"]:
        assert os.path.isfile(os.path.join(out, page)), page
    assert os.path.isfile(os.path.join(out, site.MARKER))
    site.check_out(out)  # a previous build may be replaced


def test_no_console_errors(visit):
    bad = {p: r["console"] for p, r in visit["pages"].items() if r["console"]}
    assert not bad


def test_only_local_requests_and_none_failed(visit):
    port = urlsplit(visit["base"]).port
    outside = {p: [u for u in r["requests"] if urlsplit(u).scheme not in ("data", "blob")
                   and (urlsplit(u).hostname, urlsplit(u).port) != ("127.0.0.1", port)]
               for p, r in visit["pages"].items()}
    assert not {p: u for p, u in outside.items() if u}
    assert not {p: r["failed"] for p, r in visit["pages"].items() if r["failed"]}
    # the server's own log: nothing asked for that is not there (a missing file is a 404)
    assert [s for s in visit["served"] if s[1] >= 400] == []
    assert sum(len(r["requests"]) for r in visit["pages"].values()) >= len(visit["pages"])


def test_math_is_typeset_and_no_raw_tex_is_visible(visit):
    pages = visit["pages"]
    assert not {p: RAW.findall(r["text"])[:5] for p, r in pages.items() if RAW.search(r["text"])}
    assert not {p: r["untypeset"][:3] for p, r in pages.items() if r["untypeset"]}
    assert not {p: WIDGET_REPR.findall(r["outputs"]) for p, r in pages.items() if WIDGET_REPR.search(r["outputs"])}
    # independent of the build: a notebook whose markdown has $ ... $ must show MathJax output
    with_math = []
    for path in NOTEBOOKS:
        with open(path, encoding="utf-8") as fh:
            cells = json.load(fh)["cells"]
        if any(c["cell_type"] == "markdown" and "$" in "".join(c["source"]) for c in cells):
            with_math.append(_notebook_page(path))
    assert with_math, "no notebook has math: the check would prove nothing"
    assert not [p for p in with_math if pages[p]["mjx"] == 0 or pages[p]["mjx"] < pages[p]["math"]]


def test_every_image_loads(visit):
    pages = visit["pages"]
    assert not {p: [s for s, ok in r["images"] if not ok] for p, r in pages.items() if not all(ok for _, ok in r["images"])}
    for path in NOTEBOOKS:
        with open(path, encoding="utf-8") as fh:
            pngs = sum("image/png" in o.get("data", {}) for c in json.load(fh)["cells"] for o in c.get("outputs", []))
        assert len(pages[_notebook_page(path)]["images"]) >= pngs, path
    shown = " ".join(s for s, _ in pages["figures.html"]["images"])
    assert all(f"_images/{name}.png" in shown for name in FIGURES)


def test_every_page_has_an_icon_that_loads(visit):
    pages = visit["pages"]
    assert not [p for p, r in pages.items() if not r["icons"]]
    assert not {p: [h for h, ok in r["icons"] if not ok] for p, r in pages.items() if not all(ok for _, ok in r["icons"])}
    assert any(urlsplit(path).path.endswith("/favicon.svg") for path, code in visit["served"] if code == 200)


def test_next_links_walk_the_notebooks_in_order(visit):
    base, pages = visit["base"], visit["pages"]
    walk, page = [], "index.html"
    while page is not None and page not in walk:
        walk.append(page)
        nxt = pages[page]["next"]
        page = None if nxt is None else urlsplit(nxt).path.lstrip("/") or "index.html"
    assert nxt is None, f"the next links loop back to {page}"
    assert walk[:len(NOTEBOOKS) + 1] == ["index.html"] + [_notebook_page(p) for p in NOTEBOOKS]
    assert {"docs/errata.html", "figures.html", "api.html"} <= set(walk[len(NOTEBOOKS) + 1:])
    assert base.startswith("http://127.0.0.1:")


def test_widget_reprs_are_dropped_and_figures_kept():
    nb = {"metadata": {"widgets": {"state": {}}}, "cells": [{"cell_type": "code", "source": "", "outputs": [
        {"output_type": "display_data", "metadata": {}, "data": {"text/plain": ["VBox(children=(FloatSlider(value=0.04),))"]}},
        {"output_type": "display_data", "metadata": {},
         "data": {"text/plain": ["HBox()"], "application/vnd.jupyter.widget-view+json": {"model_id": "x"}}},
        {"output_type": "execute_result", "metadata": {}, "execution_count": 1,
         "data": {"text/plain": ["<Figure size 960x420 with 1 Axes>"], "image/png": "iVBORw0KGgo="}},
        {"output_type": "execute_result", "metadata": {}, "execution_count": 2, "data": {"text/plain": ["VBoxes(3)"]}},
    ]}]}
    outs = site.static_notebook(nb)["cells"][0]["outputs"]
    assert [sorted(o["data"]) for o in outs] == [["image/png", "text/plain"], ["text/plain"]]
    assert "widgets" not in nb["metadata"]


def _notebook(*markdown):
    return {"cells": [{"cell_type": "markdown", "id": f"c{i}", "metadata": {}, "source": [text]}
                      for i, text in enumerate(markdown)],
            "metadata": {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"}},
            "nbformat": 4, "nbformat_minor": 5}


def test_a_broken_link_fails_the_build(tmp_path, monkeypatch):
    """The site's own configuration (docs/conf.py, warnings as errors) on a two-notebook project.

    The session's full build above shows the real project builds without a warning; here a
    notebook links to one that does not exist, beside a link that resolves. The figures and the
    API reference, most of a build's time, are left out: they are not what this test is about.
    """
    monkeypatch.setattr(site, "_figures", lambda src: "")
    monkeypatch.setattr(site, "_api", lambda: "")
    root = tmp_path / "project"
    (root / "docs").mkdir(parents=True)
    shutil.copy(os.path.join(site.ROOT, "docs", "conf.py"), root / "docs" / "conf.py")
    shutil.copytree(os.path.join(site.ROOT, "docs", "_static"), root / "docs" / "_static")
    (root / "docs" / "index.md").write_text("# Test\n\n```{toctree}\n:glob:\n\nnotebooks/*\nfigures\napi\n```\n")
    (root / "docs" / "figures.md").write_text("# Figures\n")
    (root / "docs" / "api.md").write_text("# API\n")
    (root / "README.md").write_text("# Test\n")
    (root / "notebooks").mkdir()
    for name, nb in {"01_a": _notebook("# 01 A", "See [notebook 02](02_b.ipynb) and [notebook 99](99_gone.ipynb)."),
                     "02_b": _notebook("# 02 B", "Back to [notebook 01](01_a.ipynb).")}.items():
        (root / "notebooks" / f"{name}.ipynb").write_text(json.dumps(nb), encoding="utf-8")
    log = io.StringIO()
    with pytest.raises(RuntimeError, match="Sphinx build failed"):
        site.build(str(tmp_path / "out"), root=str(root), log=log)
    warnings = [line for line in log.getvalue().splitlines() if "WARNING" in line or "ERROR" in line]
    assert len(warnings) == 1 and "99_gone" in warnings[0], log.getvalue()
    assert sorted(os.listdir(tmp_path)) == ["project"]  # nothing left behind: no out, no temporary site


def test_refuses_a_non_empty_directory_that_is_not_a_site(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("a user's file")
    with pytest.raises(SystemExit) as exc:
        main(["site", "--out", str(out)])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and len(err.strip().splitlines()) == 1 and "--out" in err
    assert sorted(os.listdir(tmp_path)) == ["mine"] and os.listdir(out) == ["notes.txt"]
    assert (out / "notes.txt").read_text() == "a user's file"
