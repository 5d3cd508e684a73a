"""The explorable companions on the built pages: moved by keyboard, they show the package's numbers.

The pages are the ones the book publishes (``built_book`` and ``site`` of conftest.py). Headless
Chromium opens the numerical-examples chapter with every request outside the local server refused
(MathJax is answered from the local copy, as in tests/test_book.py). For each companion of Figures
5-10 it focuses the slider's handle (role="slider"), presses ArrowRight, and checks that the handle
announces the new value (aria-valuenow), that the figure's pixels changed, and that the printed
eigenvalues and verdict are those graspstab computes, in this test, at that kappa_co. The key
scenario: case 1 moved from 45 through 50 to 52 1/m turns unstable, and the drawing turns red.
On the design chapter, pointing at a cell of the map shows its values. Screenshots of the moved
states land in _build/screenshots/explore-*.png. Besides: no image of any chapter has an alt text
that is empty or a file name.
"""

from __future__ import annotations

import io
import re
from urllib.parse import urlparse

import numpy as np
import pytest
from helpers import CHROMIUM, CHROMIUM_ARGS
from numpy.testing import assert_allclose
from test_book import BENIGN, BUILD, _mathjax_es5, _toc_files

pytestmark = pytest.mark.slow

SHOTS = BUILD / "screenshots"
START, STEP = 45.0, 0.25  # where each companion starts and its slider's step (paper.KAPPA_CO)


@pytest.fixture(scope="module")
def browser_page(site):
    """A Chromium page that records console errors and every request that is not to the local site."""
    from playwright.sync_api import sync_playwright

    es5 = _mathjax_es5()
    host = urlparse(site).netloc
    log = {"errors": [], "elsewhere": []}

    def route(r):
        url = urlparse(r.request.url)
        if url.netloc == host:
            return r.continue_()
        m = re.search(r"/mathjax@3[^/]*/es5/(.+)$", url.path)
        if m and (es5 / m.group(1)).is_file():
            return r.fulfill(path=str(es5 / m.group(1)))
        log["elsewhere"].append(r.request.url)
        return r.abort()

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        page.route("**/*", route)
        page.on("console", lambda m: m.type == "error" and m.text not in BENIGN and log["errors"].append(m.text))
        page.on("pageerror", lambda e: str(e) not in BENIGN and log["errors"].append(str(e)))
        yield page, log
        browser.close()


# The text of Bokeh's tooltips shown on the page (BokehJS keeps them in shadow roots of its own).
TOOLTIPS = """() => { const out = []; const walk = (x) => { if (x.shadowRoot) walk(x.shadowRoot);
  for (let c = x.firstElementChild; c; c = c.nextElementSibling) {
    if (c.classList && c.classList.contains('bk-tooltip-content')) out.push(c.textContent); walk(c); } };
  walk(document.body); return out.join(' | '); }"""


def _pixels(locator) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(locator.screenshot())).convert("RGB"), dtype=np.int16)


def _readout(explorer) -> str:
    return explorer.locator("text=/^kappa_co = [0-9.]+ 1\\/m; eigenvalues/").first.inner_text()


def _parse(line: str):
    kappa = float(re.match(r"kappa_co = ([0-9.]+) 1/m;", line).group(1))
    values = [float(v) for v in re.findall(r"branch \d+: (-?[0-9.e+-]+)", line.split("; drawn")[0])]
    return kappa, np.array(values), re.search(r"verdict: (\w+);", line).group(1)


def _red_share(pixels: np.ndarray) -> float:
    """The share of pixels of the unstable colour (#b2182b) in an image."""
    return float(np.mean(np.all(np.abs(pixels - np.array([0xb2, 0x18, 0x2b])) < 40, axis=-1)))


# How many elements under an element match a CSS selector, open shadow roots included.
DEEP_COUNT = """([el, sel]) => { let n = 0; const walk = (x) => { if (x.shadowRoot) walk(x.shadowRoot);
  for (let c = x.firstElementChild; c; c = c.nextElementSibling) { if (c.matches(sel)) n++; walk(c); } };
  walk(el); return n; }"""


def _wait_for_explorers(page, count: int, selector: str = "canvas"):
    """Until each of the page's ``count`` companions has been drawn by BokehJS (a canvas in its shadow DOM)."""
    page.wait_for_function("(n) => document.querySelectorAll('.graspstab-explorer').length === n", arg=count,
                           timeout=20000)
    for k in range(count):
        el = page.locator(".graspstab-explorer").nth(k).element_handle()
        page.wait_for_function(f"([el, sel]) => ({DEEP_COUNT})([el, sel]) > 0", arg=[el, selector], timeout=30000)


@pytest.mark.parametrize("case", [1, 2, 3, 4, 5, 6])
def test_each_companion_moved_by_keyboard_shows_the_packages_eigenvalues_and_verdict(browser_page, site, case):
    from graspstab import paper
    from graspstab.core.stability import is_stable
    from graspstab.paper import figures

    page, log = browser_page
    if not page.url.endswith("/book/examples.html"):
        page.goto(f"{site}/book/examples.html", wait_until="load")
        _wait_for_explorers(page, 6)
    explorer = page.locator(f"#explore-case{case}")
    label = explorer.get_attribute("aria-label")
    assert explorer.get_attribute("role") == "figure" and label.startswith("Explorable companion of Figure")
    explorer.scroll_into_view_if_needed()
    handle = explorer.locator("[role=slider]")
    assert handle.count() == 1 and handle.get_attribute("tabindex") == "0"
    page.wait_for_function("(el) => !!el.getAttribute('aria-label')", arg=handle.element_handle(), timeout=5000)
    assert handle.get_attribute("aria-label").startswith("kappa_co"), "the slider has an accessible name"
    assert float(handle.get_attribute("aria-valuenow")) == START
    kappa, values, verdict = _parse(_readout(explorer))
    assert kappa == START
    before = _pixels(explorer)
    presses = 28  # 45 -> 52 1/m, through 50
    handle.focus()
    for _ in range(presses):
        page.keyboard.press("ArrowRight")
    target = START + presses * STEP
    page.wait_for_function("([el, v]) => parseFloat(el.getAttribute('aria-valuenow')) === v",
                           arg=[handle.element_handle(), target], timeout=5000)
    page.wait_for_timeout(300)
    after = _pixels(explorer)
    assert before.shape == after.shape
    changed = float(np.mean(np.any(before != after, axis=-1)))
    assert changed > 0.002, f"only {changed:.4%} of the pixels changed"
    line = _readout(explorer)
    kappa, values, verdict = _parse(line)
    assert kappa == target
    # what graspstab says at that kappa_co, computed here: the figures' branches and the verdict
    t = int(np.argmin(np.abs(paper.KAPPA_CO - target)))
    expected = figures.branches(case).values[t]
    assert_allclose(values, expected, rtol=1e-4, atol=1e-9 * np.max(np.abs(expected)))
    stable = bool(is_stable(paper.example_grasp(case, target)))
    assert verdict == ("stable" if stable else "unstable")
    assert f"drawn: the mode of branch {int(np.argmin(expected)) + 1}," in line
    SHOTS.mkdir(parents=True, exist_ok=True)
    explorer.screenshot(path=str(SHOTS / f"explore-case{case}-moved.png"))
    assert not log["errors"], log["errors"]
    assert not log["elsewhere"], f"the page asks other servers: {log['elsewhere']}"


def test_case_1_turns_unstable_through_50_and_the_mode_is_drawn_red(browser_page, site):
    """The key scenario: a reader moves kappa_co from 45 through 50; the verdict and the drawing's colour follow."""
    page, log = browser_page
    page.goto(f"{site}/book/examples.html", wait_until="load")
    _wait_for_explorers(page, 6)
    explorer = page.locator("#explore-case1")
    explorer.scroll_into_view_if_needed()
    handle = explorer.locator("[role=slider]")
    handle.focus()
    seen = []
    for _ in range(4):  # 45 -> 46 -> ... -> 49
        for _ in range(4):
            page.keyboard.press("ArrowRight")
    for _ in range(8):  # 49 -> 51, a step at a time
        page.keyboard.press("ArrowRight")
        page.wait_for_timeout(50)
        kappa, _, verdict = _parse(_readout(explorer))
        seen.append((kappa, verdict))
    assert seen[0] == (49.25, "stable") and seen[-1] == (51.0, "unstable"), seen
    flips = [k for (k, v), (_, w) in zip(seen, seen[1:], strict=False) if v != w]
    assert len(flips) == 1, seen  # it turns once, and stays unstable
    red = _red_share(_pixels(explorer))
    assert red > 0.002, f"{red:.4%} of the companion is red after the turn"
    caption = explorer.locator("text=/^The grasp at kappa_co = 51.00 1\\/m is/").first.inner_text()
    assert "unstable" in caption and "exaggerated" in caption and "mm" in caption
    explorer.screenshot(path=str(SHOTS / "explore-case1-unstable.png"))
    for _ in range(8):
        page.keyboard.press("ArrowLeft")
    page.wait_for_timeout(200)
    assert _parse(_readout(explorer))[2] == "stable"
    assert _red_share(_pixels(explorer)) < red / 4, "back below 50 the drawing is blue again"
    assert not log["errors"], log["errors"]
    assert not log["elsewhere"], log["elsewhere"]


def test_pointing_at_a_cell_of_the_design_map_shows_its_values(browser_page, site):
    from graspstab import paper
    from graspstab.core.hessians import hessian
    from graspstab.core.stability import is_stable

    page, log = browser_page
    page.goto(f"{site}/book/design.html", wait_until="load")
    _wait_for_explorers(page, 1)
    readout = page.locator("#map-case2")
    assert readout.get_attribute("aria-label").startswith("Stability map of case 2")
    readout.scroll_into_view_if_needed()
    canvas = readout.locator("canvas").first
    box = canvas.bounding_box()
    shown = []
    for fx, fy in ((0.3, 0.5), (0.8, 0.4)):
        page.mouse.move(box["x"] + fx * box["width"], box["y"] + fy * box["height"], steps=4)
        page.wait_for_function(f"() => ({TOOLTIPS})().includes('smallest eigenvalue')", timeout=5000)
        text = page.evaluate(TOOLTIPS)
        shown.append(text)
        kappa = float(re.search(r"kappa_co:\s*([0-9.]+)", text).group(1))
        phi = float(re.search(r"phi:\s*([0-9.]+)", text).group(1))
        lam = float(re.search(r"smallest eigenvalue:\s*(-?[0-9.e+-]+)", text).group(1))
        expected = np.linalg.eigvalsh(hessian(paper.example_grasp(2, kappa, phi=phi)))[0]
        assert_allclose(lam, expected, rtol=1e-4)
        stable = bool(is_stable(paper.example_grasp(2, kappa, phi=phi)))
        assert re.search(r"verdict:\s*(\w+)", text).group(1) == ("stable" if stable else "unstable")
    readout.screenshot(path=str(SHOTS / "explore-map-readout.png"))
    assert shown[0] != shown[1]
    assert not log["errors"], log["errors"]
    assert not log["elsewhere"], log["elsewhere"]


def test_no_image_of_any_chapter_has_an_empty_or_file_name_alt_text(browser_page, site):
    page, log = browser_page
    bad = []
    for f in _toc_files():
        page.goto(f"{site}/{f}.html", wait_until="load")
        images = page.evaluate("() => [...document.images].map(i => [i.src.slice(0, 60), i.getAttribute('alt')])")
        for src, alt in images:
            if not alt or not alt.strip() or re.search(r"(^|/)[^ ]+\.(png|jpe?g|gif|svg)$", alt.strip()) \
                    or "_images/" in alt:
                bad.append(f"{f}: {src}: alt={alt!r}")
    assert not bad, "\n".join(bad)


def test_page_weights_with_their_assets_stay_under_5_mb(built_book):
    """Every chapter's HTML with what it loads from the site, written to _build/page_weights.txt: in all (the
    theme's scripts, styles and fonts, the same files on every page, included) and its own (the HTML, its images
    and, on a page with a companion, BokehJS). Its own weight is at most 5 MB."""
    from html.parser import HTMLParser

    html_dir = BUILD / "html"

    class Refs(HTMLParser):
        def __init__(self):
            super().__init__()
            self.refs = set()

        def handle_starttag(self, tag, attrs):  # what the browser fetches: scripts, images, styles, preloads
            a = dict(attrs)
            v = a.get("src") if tag in ("script", "img") else (
                a.get("href") if tag == "link" and {"stylesheet", "preload", "icon"} & set((a.get("rel") or "").split())
                else None)
            if v and not v.startswith(("http", "#", "data:", "mailto:", "//")):
                self.refs.add(v.split("?")[0].split("#")[0])

    weights, own = {}, {}
    for f in _toc_files():
        path = html_dir / f"{f}.html"
        text = path.read_text()
        parser = Refs()
        parser.feed(text)
        files = {(path.parent / r).resolve() for r in parser.refs}
        mine = {q for q in files if "_images" in q.parts}
        if "graspstab-explorer" in text:
            mine |= {html_dir / "_static" / "bokeh" / name for name in ("bokeh.min.js", "bokeh-widgets.min.js")}
        weights[f] = path.stat().st_size + sum(q.stat().st_size for q in files | mine if q.is_file())
        own[f] = path.stat().st_size + sum(q.stat().st_size for q in mine if q.is_file())
    (SHOTS.parent / "page_weights.txt").write_text("      all        own  page\n" + "\n".join(
        f"{weights[f]:9d}  {own[f]:9d}  {f}" for f in weights) + "\n")
    heavy = {f: w for f, w in own.items() if w > 5_000_000}
    assert not heavy, heavy
