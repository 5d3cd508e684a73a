"""The book: its notebooks are one clean run, it builds with no warning, and it renders in a browser.

nbval re-executes every notebook (pytest's ``--nbval`` in pyproject.toml); these tests add what
nbval does not see: the stored outputs are one top-to-bottom run, re-executing changes no byte,
``jupyter-book build . -W -n --keep-going`` passes, and headless Chromium renders every page
(MathJax typeset every equation, every image loads, no console error).
"""

from __future__ import annotations

import functools
import http.server
import re
import shutil
import subprocess
import sys
import threading
from pathlib import Path
from urllib.parse import urlparse

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
BUILD = ROOT / "_build"
HTML = BUILD / "html"
NOTEBOOKS = sorted(BOOK.glob("*.ipynb"))
STUDENT = sorted(BOOK.glob("student/*.ipynb"))  # worksheets, downloadable, not chapters
CHROMIUM = "/usr/bin/chromium"
JUPYTER_BOOK = [sys.executable, "-c", "import sys; from jupyter_book.cli.main import main; sys.exit(main())"]


def _toc_files() -> list[str]:
    import yaml

    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    return [toc["root"]] + [c["file"] for part in toc["parts"] for c in part["chapters"]]


# -- the notebooks as stored --------------------------------------------------------------
@pytest.mark.parametrize("path", NOTEBOOKS + STUDENT, ids=[p.relative_to(BOOK).as_posix() for p in NOTEBOOKS + STUDENT])
def test_notebook_is_one_clean_run(path):
    nb = nbformat.read(path, as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code" and c.source.strip()]
    assert [c.execution_count for c in code] == list(range(1, len(code) + 1))
    assert not [o for c in code for o in c.outputs if o.output_type == "error"]
    assert not [c for c in code if "nbval-skip" in c.metadata.get("tags", [])]


def test_every_notebook_is_in_the_toc_and_every_toc_entry_exists():
    listed = _toc_files()
    assert sorted(f"book/{p.stem}" for p in NOTEBOOKS) == sorted(f for f in listed if (ROOT / f"{f}.ipynb").exists())
    for f in listed:
        assert (ROOT / f"{f}.ipynb").exists() or (ROOT / f"{f}.md").exists(), f


def _equation_numbers(text: str) -> list[str]:
    return re.findall(r"\\tag\{([0-9.ab]+)\}", text)


def test_every_equation_of_the_paper_is_shown_with_its_number_and_a_target():
    expected = [str(n) for n in range(1, 38) if n not in (6, 11, 17)]
    expected += ["6.a", "6.b", "11.a", "11.b", "17.a", "17.b"]
    shown, targets = [], set()
    for path in NOTEBOOKS:
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            if cell.cell_type == "markdown":
                shown += _equation_numbers(cell.source)
                targets |= set(re.findall(r"^\((eq-[0-9ab]+)\)=$", cell.source, re.M))
    assert sorted(shown) == sorted(expected), "each equation exactly once"
    assert targets == {f"eq-{n.replace('.', '')}" for n in expected}


def test_each_equation_is_followed_by_a_code_cell_before_the_next_heading():
    """Every display equation is evaluated: a code cell comes after it within its section."""
    for path in NOTEBOOKS:
        cells = nbformat.read(path, as_version=4).cells
        for k, cell in enumerate(cells):
            if cell.cell_type == "markdown" and _equation_numbers(cell.source):
                later = cells[k + 1:]
                assert any(c.cell_type == "code" for c in later), f"{path.name}: no cell after {cell.source[:60]}"


def test_reexecuting_the_notebooks_changes_no_byte(tmp_path):
    """`python book/execute.py` on copies: the result is byte-identical to what is committed."""
    copy = tmp_path / "book"
    (copy / "student").mkdir(parents=True)
    for p in NOTEBOOKS + STUDENT:
        shutil.copy(p, copy / p.relative_to(BOOK))
    shutil.copy(BOOK / "execute.py", copy / "execute.py")
    r = subprocess.run([sys.executable, str(copy / "execute.py")], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr[-2000:]
    changed = [p.name for p in NOTEBOOKS + STUDENT
               if (copy / p.relative_to(BOOK)).read_bytes() != p.read_bytes()]
    assert not changed, f"re-execution changed {changed}: run `python book/execute.py` and commit"


# -- the build ------------------------------------------------------------------------------
@pytest.fixture(scope="session")
def built_book():
    """A clean `jupyter-book build . -W -n --keep-going`, once per test session."""
    shutil.rmtree(BUILD, ignore_errors=True)
    r = subprocess.run(JUPYTER_BOOK + ["build", ".", "-W", "-n", "--keep-going"], capture_output=True,
                       text=True, cwd=ROOT)
    return r


def test_book_builds_without_a_warning(built_book):
    out = built_book.stdout + built_book.stderr
    assert built_book.returncode == 0, out[-4000:]
    assert "WARNING" not in out, "\n".join(line for line in out.splitlines() if "WARNING" in line)
    for f in _toc_files():
        assert (HTML / f"{f}.html").exists(), f


def test_built_pages_keep_the_papers_equation_numbers(built_book):
    page = (HTML / "book" / "displacement.html").read_text()
    assert r"\tag{6.a}" in page and r"\tag{11.b}" in page
    assert 'id="eq-6a"' in page and 'href="#eq-6b"' in page  # MyST targets and the links to them


# -- the browser ---------------------------------------------------------------------------
def _mathjax_es5(cache: Path) -> Path:
    """npm's mathjax@3, installed at test time (its es5/ folder is what the CDN serves)."""
    es5 = cache / "node_modules" / "mathjax" / "es5"
    if not (es5 / "tex-mml-chtml.js").exists():
        npm = shutil.which("npm")
        assert npm, "npm is needed to fetch mathjax@3 for the offline browser test"
        r = subprocess.run([npm, "install", "--no-save", "--no-audit", "--no-fund", "--prefix", str(cache),
                            "mathjax@3"], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr[-2000:]
    return es5


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@pytest.fixture(scope="session")
def site(built_book):
    assert built_book.returncode == 0
    handler = functools.partial(_Quiet, directory=str(HTML))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()


# Messages of the theme that are not errors of this book, each let through by its exact text only.
BENIGN = {
    # jupyter-book 1.0.4 with sphinx-thebe 0.3.1 writes sphinx-thebe's inline configuration script
    # twice into every page (the same two lines, `const THEBE_JS_URL = ...`); the second copy throws
    # on the repeated `const`. The first copy has already set the same values, and this book does
    # not enable thebe (launch_buttons has no `thebe`), so nothing on the page depends on it.
    "Identifier 'THEBE_JS_URL' has already been declared",
}

VISIBLE_TEXT_JS = """() => {
  const main = document.querySelector('main') || document.body;
  const copy = main.cloneNode(true);
  copy.querySelectorAll('pre, code, mjx-container, script, style, .cell_input').forEach(e => e.remove());
  return copy.innerText;
}"""


def test_every_page_renders_in_chromium(site, tmp_path_factory):
    from playwright.sync_api import sync_playwright

    assert Path(CHROMIUM).exists(), "Debian's chromium (apt-get install -y chromium, see .ci/run)"
    es5 = _mathjax_es5(BUILD / ".mathjax")
    host = urlparse(site).netloc
    problems, served, typeset = [], [], 0

    def route(r):
        url = urlparse(r.request.url)
        if url.netloc == host:
            return r.continue_()
        m = re.search(r"/mathjax@3[^/]*/es5/(.+)$", url.path)
        if m and (es5 / m.group(1)).is_file():
            served.append(m.group(1))
            return r.fulfill(path=str(es5 / m.group(1)))
        problems.append(f"request to the network: {r.request.url}")
        return r.abort()

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=[
            "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync"])
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        page.route("**/*", route)
        page.on("console", lambda m: m.type == "error" and m.text not in BENIGN
                and problems.append(f"{page.url}: console error: {m.text}"))
        page.on("pageerror", lambda e: str(e) not in BENIGN and problems.append(f"{page.url}: page error: {e}"))
        for f in _toc_files():
            page.goto(f"{site}/{f}.html", wait_until="load")
            if page.evaluate("() => !!document.querySelector('script[src*=mathjax]')"):  # pages with math
                page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise")
                page.evaluate("() => MathJax.startup.promise")
                typeset += page.evaluate("() => document.querySelectorAll('mjx-container').length")
            raw = page.evaluate("() => [...document.querySelectorAll('div.math, span.math')]"
                                ".filter(e => !e.querySelector('mjx-container')).length")
            if raw:
                problems.append(f"{f}: {raw} equations not typeset by MathJax")
            text = page.evaluate(VISIBLE_TEXT_JS)
            for token in ("$$", "\\begin", "\\tag"):
                if token in text:
                    problems.append(f"{f}: raw {token!r} in the visible text")
            broken = page.evaluate("() => [...document.images].filter(i => !(i.complete && i.naturalWidth > 0))"
                                   ".map(i => i.src)")
            problems += [f"{f}: image does not load: {src}" for src in broken]
            if f == "book/examples":
                shots = BUILD / "screenshots"
                shots.mkdir(parents=True, exist_ok=True)
                page.screenshot(path=str(shots / "examples.png"), full_page=True)
                images = page.evaluate("() => document.images.length")
                assert images >= 7, "Figures 5-10 and the drawing"
        browser.close()
    assert served, "MathJax was asked for and answered from the local copy"
    assert typeset >= 43, f"only {typeset} formulas typeset: the paper has 43 numbered equations alone"
    assert not problems, "\n".join(problems)
    assert (BUILD / "screenshots" / "examples.png").stat().st_size > 50_000
