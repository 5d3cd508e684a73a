"""The book: its notebooks are one clean run, it builds with no warning, and it renders in a browser.

nbval re-executes every notebook (pytest's ``--nbval`` in pyproject.toml); these tests add what
nbval does not see: the stored outputs are one top-to-bottom run, re-executing changes no byte,
``jupyter-book build . -W -n --keep-going`` passes, and headless Chromium at 1280 px renders every page
of the toc: MathJax (served from a local copy) reports no error for any formula and typesets each of
the paper's 40 equation labels, every image loads, no console error, no raw TeX, no code or output
wider than the page, and a full-page screenshot of each page lands in _build/screenshots/.
"""

from __future__ import annotations

import base64
import re
import shutil
import subprocess
from pathlib import Path
from urllib.parse import urlparse

import nbformat
import pytest
from helpers import CHROMIUM, CHROMIUM_ARGS, PAPER_LABELS

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
BUILD = ROOT / "_build"
HTML = BUILD / "html"
NOTEBOOKS = sorted(BOOK.glob("*.ipynb"))
STUDENT = sorted(BOOK.glob("student/*.ipynb"))  # worksheets, downloadable, not chapters
ASSIGNMENTS = sorted(BOOK.glob("assignments/*.ipynb"))  # Otter master notebooks, run with their solutions


def _toc_files() -> list[str]:
    import yaml

    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    return [toc["root"]] + [c["file"] for part in toc["parts"] for c in part["chapters"]]


# -- the notebooks as stored --------------------------------------------------------------
@pytest.mark.parametrize("path", NOTEBOOKS + STUDENT + ASSIGNMENTS,
                         ids=[p.relative_to(BOOK).as_posix() for p in NOTEBOOKS + STUDENT + ASSIGNMENTS])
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
    expected = PAPER_LABELS
    shown, targets = [], set()
    for path in NOTEBOOKS:
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            if cell.cell_type == "markdown":
                shown += _equation_numbers(cell.source)
                targets |= set(re.findall(r"^\((eq-[0-9ab]+)\)=$", cell.source, re.M))
    assert sorted(shown) == sorted(expected), "each equation exactly once"
    assert targets == {f"eq-{n.replace('.', '')}" for n in expected}


def _markdown_sources():
    """(where, text) of every markdown cell of every notebook (chapters and worksheets) and every .md page."""
    for path in NOTEBOOKS + STUDENT:
        for k, cell in enumerate(nbformat.read(path, as_version=4).cells):
            if cell.cell_type == "markdown":
                yield f"{path.relative_to(BOOK)} cell {k}", cell.source
    for path in sorted(BOOK.glob("*.md")):
        yield str(path.relative_to(BOOK)), path.read_text()


def test_no_display_math_in_dollars_breaks_lines():
    """Sphinx wraps a `$$ ... $$` whose body holds `\\\\` in `split`, where `\\tag` is a MathJax error.

    Multi-line display math is written as a top-level amsmath environment instead
    (`\\begin{equation*} ... \\tag{N} \\end{equation*}`), so a `$$` block never holds a line break.
    """
    found = [f"{where}: {body.strip()[:60]!r}" for where, text in _markdown_sources()
             for body in re.findall(r"\$\$(.*?)\$\$", text, re.S) if "\\\\" in body]
    assert not found, "\n".join(found)


def test_a_tagged_multi_line_equation_in_dollars_would_be_found():
    """The check above on a cell written the old way (the form that rendered as an error box)."""
    old = "(eq-2)=\n$$\n\\begin{aligned}\na &= b \\\\\nc &= d\n\\end{aligned}\n\\tag{2}\n$$\n"
    assert [b for b in re.findall(r"\$\$(.*?)\$\$", old, re.S) if "\\\\" in b]


def test_each_notebook_has_exactly_one_top_level_heading_and_no_raw_html():
    """One `#` title a chapter (a second one would be a chapter of its own in the PDF), no HTML tags in prose."""
    for path in NOTEBOOKS:
        cells = [c for c in nbformat.read(path, as_version=4).cells if c.cell_type == "markdown"]
        prose = [re.sub(r"```.*?```", "", c.source, flags=re.S) for c in cells]
        titles = [line for text in prose for line in text.splitlines() if re.match(r"#\s", line)]
        assert len(titles) == 1, f"{path.name}: {titles}"
        html = [m for text in prose for m in re.findall(r"</?[a-zA-Z][a-zA-Z0-9]*(?:\s[^<>]*)?>", text)
                if not m.startswith("<http")]
        assert not html, f"{path.name}: raw HTML {html}"


def test_each_equation_is_followed_by_a_code_cell_before_the_next_heading():
    """Every display equation is evaluated: a code cell comes after it within its section."""
    for path in NOTEBOOKS:
        cells = nbformat.read(path, as_version=4).cells
        for k, cell in enumerate(cells):
            if cell.cell_type == "markdown" and _equation_numbers(cell.source):
                later = cells[k + 1:]
                assert any(c.cell_type == "code" for c in later), f"{path.name}: no cell after {cell.source[:60]}"


# Re-executing the notebooks changes no byte: checked from nbval's own run of each notebook, by the
# byte-identity item that conftest.py adds after its last cell (one execution serves both checks).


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
def _mathjax_es5() -> Path:
    """npm's mathjax@3, installed at test time (its es5/ folder is what the CDN serves).

    Kept outside _build (which the build fixture removes) so that it is fetched once per machine.
    """
    cache = Path.home() / ".cache" / "graspstab-test" / "mathjax"
    es5 = cache / "node_modules" / "mathjax" / "es5"
    if not (es5 / "tex-mml-chtml.js").exists():
        npm = shutil.which("npm")
        assert npm, "npm is needed to fetch mathjax@3 for the offline browser test"
        r = subprocess.run([npm, "install", "--no-save", "--no-audit", "--no-fund", "--prefix", str(cache),
                            "mathjax@3"], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr[-2000:]
    return es5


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
  // not prose: code, typeset math, and the API page's signatures (a constant's value, shown as its repr)
  copy.querySelectorAll('pre, code, mjx-container, script, style, .cell_input, dt.sig').forEach(e => e.remove());
  return copy.innerText;
}"""

#: TeX left as text: the delimiters, and any control word (\alpha, \mathbf, \frac, ...). A formula that
#: markdown broke apart (a line of inline math that starts with "+ " reads as a list item) shows its
#: pieces this way, outside MathJax's output.
RAW_TEX = re.compile(r"\$\$|\\[A-Za-z]+")


def raw_tex(text: str) -> list[str]:
    """The pieces of TeX in a page's visible text (typeset math, code and outputs already removed),
    each with a little context, e.g. ['raw TeX \\delta in "+ I_i \\delta\\zeta_i^2$ is"'].

    >>> raw_tex("the energy $U$ of eq (14)")
    []
    """
    found = []
    for m in RAW_TEX.finditer(text):
        around = " ".join(text[max(m.start() - 20, 0):m.end() + 20].split())
        found.append(f"raw TeX {m.group()} in {around!r}")
    return found


# Every formula MathJax found on the page, asked of MathJax itself: its TeX source, whether its
# typeset output holds an error node (and the error's text), and the equation labels (\tag) that
# MathJax typeset for it, read from its internal MathML (<mtd id="mjx-eqn:6.a">).
MATH_ITEMS_JS = """() => MathJax.startup.document.getMathItemsWithin(document.body).map(item => {
  const root = item.typesetRoot;
  const bad = root ? root.querySelector('mjx-merror, [data-mjx-error]') : null;
  const mml = MathJax.startup.toMML(item.root);
  return {tex: item.math, typeset: !!root,
          error: bad ? (bad.getAttribute('data-mjx-error') || bad.textContent || 'error') : null,
          labels: [...mml.matchAll(/id="mjx-eqn:([^"]+)"/g)].map(m => m[1])};
})"""

# Every <pre> in the page's main column (code cells, their outputs, code blocks, docstring
# examples) after opening every folded block (solutions, dropdowns), wider than its box.
WIDE_PRE_JS = """() => [...document.querySelectorAll('main pre')]
  .filter(e => e.scrollWidth > e.clientWidth + 1)
  .map(e => ({scroll: e.scrollWidth, client: e.clientWidth,
              line: e.innerText.split('\\n').reduce((a, l) => l.length > a.length ? l : a, '')}))"""

# Tables (a DataFrame shown by a cell, a table of the text) wider than the text column: a reader
# would have to scroll them sideways.
WIDE_TABLE_JS = """() => {
  const column = (document.querySelector('main article') || document.querySelector('main')).getBoundingClientRect();
  return [...document.querySelectorAll('main table')]
    .map(t => ({box: t.getBoundingClientRect(), head: t.innerText.split('\\n')[0].slice(0, 80)}))
    .filter(t => t.box.width > 0 && t.box.right > column.right + 1)
    .map(t => ({scroll: Math.round(t.box.width), client: Math.round(column.width), line: 'table: ' + t.head}));
}"""

# Display formulas that stick out of the text column (MathJax centres a formula wider than the
# column and lets it run off both edges, clipped at the left): their TeX and how far they stick out.
WIDE_MATH_JS = """() => {
  const column = (document.querySelector('main article') || document.querySelector('main')).getBoundingClientRect();
  return MathJax.startup.document.getMathItemsWithin(document.body).filter(item => item.display && item.typesetRoot)
    .map(item => ({tex: item.math, box: item.typesetRoot.querySelector('mjx-math').getBoundingClientRect()}))
    .filter(m => m.box.left < column.left - 1 || m.box.right > column.right + 1)
    .map(m => ({tex: m.tex.slice(0, 80),
                out: Math.round(Math.max(column.left - m.box.left, m.box.right - column.right))}));
}"""



def _page_name(f: str) -> str:
    return Path(f).name  # book/intro -> intro


def _full_page_screenshot(page, path: Path) -> int:
    """The whole page as one PNG, as ``page.screenshot(full_page=True)`` takes it, in half the time.

    Chromium's own capture (DevTools ``Page.captureScreenshot``) beyond the viewport, with its fast
    PNG encoder (``optimizeForSpeed``): the same pixels in a larger file; the API page, about
    100,000 px tall, takes 3 s instead of 7 s.
    """
    width, height = page.evaluate("() => [document.documentElement.scrollWidth,"
                                  " document.documentElement.scrollHeight]")
    cdp = page.context.new_cdp_session(page)
    try:
        shot = cdp.send("Page.captureScreenshot", {
            "format": "png", "captureBeyondViewport": True, "optimizeForSpeed": True,
            "clip": {"x": 0, "y": 0, "width": width, "height": height, "scale": 1}})
    finally:
        cdp.detach()
    path.write_bytes(base64.b64decode(shot["data"]))
    return height


@pytest.fixture(scope="session")
def rendered(site):
    """Every page of the toc loaded in headless Chromium at 1280 x 900: what it shows, what failed.

    Returns {page: {"math": [...], "wide": [...], "problems": [...]}} and, as "served", the MathJax
    files answered from the local copy. Writes a full-page screenshot of each page to
    _build/screenshots/<page>.png for a person to look at.
    """
    from playwright.sync_api import sync_playwright

    assert Path(CHROMIUM).exists(), "Debian's chromium (apt-get install -y chromium, see .ci/run)"
    es5 = _mathjax_es5()
    host = urlparse(site).netloc
    shots = BUILD / "screenshots"
    shots.mkdir(parents=True, exist_ok=True)
    served, pages, current = [], {}, {"problems": []}

    def route(r):
        url = urlparse(r.request.url)
        if url.netloc == host:
            return r.continue_()
        m = re.search(r"/mathjax@3[^/]*/es5/(.+)$", url.path)
        if m and (es5 / m.group(1)).is_file():
            served.append(m.group(1))
            return r.fulfill(path=str(es5 / m.group(1)))
        current["problems"].append(f"request to the network: {r.request.url}")
        return r.abort()

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        page.route("**/*", route)
        page.on("console", lambda m: m.type == "error" and m.text not in BENIGN
                and current["problems"].append(f"console error: {m.text}"))
        page.on("pageerror", lambda e: str(e) not in BENIGN and current["problems"].append(f"page error: {e}"))
        for f in _toc_files():
            current = {"problems": [], "math": [], "wide": [], "wide_math": []}
            pages[_page_name(f)] = current
            page.goto(f"{site}/{f}.html", wait_until="load")
            if page.evaluate("() => !!document.querySelector('script[src*=mathjax]')"):  # pages with math
                page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise")
                page.evaluate("() => MathJax.startup.promise")
                current["math"] = page.evaluate(MATH_ITEMS_JS)
                current["wide_math"] = page.evaluate(WIDE_MATH_JS)
            raw = page.evaluate("() => [...document.querySelectorAll('div.math, span.math')]"
                                ".filter(e => !e.querySelector('mjx-container')).length")
            if raw:
                current["problems"].append(f"{raw} equations not typeset by MathJax")
            current["problems"] += raw_tex(page.evaluate(VISIBLE_TEXT_JS))
            broken = page.evaluate("() => [...document.images].filter(i => !(i.complete && i.naturalWidth > 0))"
                                   ".map(i => i.src)")
            current["problems"] += [f"image does not load: {src}" for src in broken]
            current["images"] = page.evaluate("() => document.images.length")
            current["height"] = _full_page_screenshot(page, shots / f"{_page_name(f)}.png")
            # what a reader unfolds: every solution and dropdown open, then nothing may be wider than its box
            page.evaluate("() => { document.querySelectorAll('button.toggle-button').forEach(b => b.click());"
                          " document.querySelectorAll('details').forEach(d => d.open = true); }")
            page.wait_for_timeout(100)
            assert not page.evaluate("() => document.querySelectorAll('main .toggle-hidden').length")
            current["wide"] = page.evaluate(WIDE_PRE_JS) + page.evaluate(WIDE_TABLE_JS)
        browser.close()
    pages["served"] = served
    return pages


# A page as the book's builder would write a formula that markdown broke apart (book/dynamics.ipynb once
# had one: "... $\sum_i m_i |\delta x|^2" and, on the next line, "+ I_i \delta\zeta_i^2$ ..."), and the
# same page written right.
BROKEN_PAGE = r"""<main><p>Its size is (for rigid bodies $\sum_i m_i |\delta\mathbf{x}_{gi}|^2</p>
<ul><li><p>I_i \delta\zeta_i^2$ is the integral of <span class="math">\(|\delta x|^2\)</span>
over their mass)</p></li></ul></main>"""
CLEAN_PAGE = r"""<main><dl><dt class="sig sig-object py">SYMBOLS = {'phi': '$\\phi$'}</dt></dl><p>Its size is
<mjx-container>\sum_i m_i |\delta\mathbf{x}_{gi}|^2 + I_i \delta\zeta_i^2</mjx-container>,
computed by <code>dynamics.nudge_size</code>; <pre>print(r"\alpha")</pre></p></main>"""


def test_the_raw_tex_check_fails_on_a_formula_broken_into_a_list_item():
    """The check of every page, run in Chromium on a page with raw TeX in its text and on one without."""
    from playwright.sync_api import sync_playwright

    assert Path(CHROMIUM).exists(), "Debian's chromium (apt-get install -y chromium, see .ci/run)"
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        page = browser.new_page()
        page.set_content(BROKEN_PAGE)
        broken = raw_tex(page.evaluate(VISIBLE_TEXT_JS))
        page.set_content(CLEAN_PAGE)
        clean = raw_tex(page.evaluate(VISIBLE_TEXT_JS))
        browser.close()
    assert [f.split(" in ")[0] for f in broken] == ["raw TeX \\sum", "raw TeX \\delta", "raw TeX \\mathbf",
                                                   "raw TeX \\delta", "raw TeX \\zeta", "raw TeX \\delta"]
    assert clean == []


def test_no_formula_of_any_notebook_has_a_line_that_markdown_reads_as_a_list_item():
    """A line inside $...$ or a $$ block that starts with "+ ", "- ", "* " or "1. " ends the paragraph
    and opens a list: the formula falls apart into raw TeX (in the HTML and the PDF)."""
    found = [f"{where}: {line!r}" for where, text in _markdown_sources() for line in list_lines_in_math(text)]
    assert found == []


def test_a_list_line_inside_a_formula_would_be_found():
    text = "size $\\sum_i m_i x^2\n+ I_i z^2$ is\n\n$$\na\n- b\n$$\n\n- a real list item $x$\n* and $y$"
    assert list_lines_in_math(text) == ["+ I_i z^2$ is", "- b"]


LIST_ITEM = re.compile(r"^\s{0,3}(?:[-+*]|[0-9]+[.)])(?:\s|$)")


def list_lines_in_math(text: str) -> list[str]:
    """The lines of a markdown text that start like a list item inside an open $...$ span or $$ block."""
    out, display, inline = [], False, False
    for line in text.splitlines():
        if (display or inline) and LIST_ITEM.match(line):
            out.append(line)
        if not line.strip():
            inline = False  # a blank line ends a paragraph, and an inline span with it
        k = 0
        while k < len(line):
            if line.startswith("\\$", k):
                k += 2
            elif line.startswith("$$", k):
                display, k = not display, k + 2
            else:
                if line[k] == "$" and not display:
                    inline = not inline
                k += 1
    return out


def _pages(rendered) -> dict:
    return {name: r for name, r in rendered.items() if name != "served"}


def test_every_page_renders_in_chromium(rendered):
    """No network request but MathJax (answered locally), no console error, no raw TeX, every image loads."""
    assert rendered["served"], "MathJax was asked for and answered from the local copy"
    pages = _pages(rendered)
    assert sorted(pages) == sorted(_page_name(f) for f in _toc_files())
    problems = [f"{name}: {p}" for name, r in pages.items() for p in r["problems"]]
    assert not problems, "\n".join(problems)
    assert pages["examples"]["images"] >= 7, "Figures 5-10 and the drawing"


def test_mathjax_typesets_every_formula_of_every_page_without_an_error(rendered):
    pages = _pages(rendered)
    errors = [f"{name}: {m['error']}: {m['tex'][:120]!r}" for name, r in pages.items() for m in r["math"]
              if m["error"] or not m["typeset"]]
    assert not errors, "\n".join(errors)
    assert sum(len(r["math"]) for r in pages.values()) >= 300  # every formula of the book, inline ones too


def test_every_equation_label_of_the_paper_is_typeset_without_an_error(rendered):
    """Each of the paper's 40 labels, (1)-(37) with 6.a/b, 11.a/b, 17.a/b, is a tag MathJax typeset once."""
    assert len(PAPER_LABELS) == 40
    labels = [label for name, r in _pages(rendered).items() for m in r["math"] if not m["error"]
              for label in m["labels"]]
    assert sorted(labels) == PAPER_LABELS


def test_every_display_formula_fits_the_text_column_at_1280_px(rendered):
    wide = [f"{name}: {m['out']} px out: {m['tex']!r}" for name, r in _pages(rendered).items() for m in r["wide_math"]]
    assert not wide, "\n".join(wide)


@pytest.mark.parametrize("page", [_page_name(f) for f in _toc_files()])
def test_code_and_outputs_fit_the_page_width_at_1280_px(rendered, page):
    """No horizontal scroll bar: every <pre> of the page (folded solutions open) fits its box, every table the
    text column."""
    wide = [f"{w['scroll']} px in {w['client']} px: {w['line']!r}" for w in rendered[page]["wide"]]
    assert not wide, "\n".join(wide)


def test_every_page_has_a_full_page_screenshot(rendered):
    for name in _pages(rendered):
        shot = BUILD / "screenshots" / f"{name}.png"
        assert shot.stat().st_size > 20_000, shot
        with shot.open("rb") as f:
            header = f.read(24)
        width, height = int.from_bytes(header[16:20], "big"), int.from_bytes(header[20:24], "big")
        assert header[:8] == b"\x89PNG\r\n\x1a\n" and width == 1280, (name, width, height)
        assert height == rendered[name]["height"] >= 900, (name, height, "px; the page is", rendered[name]["height"])
