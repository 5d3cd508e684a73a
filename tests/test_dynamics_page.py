"""The chapter on motion, in a browser: its animation is on the built page, and playing it changes the frame.

The page is the one the book publishes (``built_book`` and ``site`` of conftest.py: a clean
``jupyter-book build`` served locally). Headless Chromium opens it with every request outside the
local server refused (and none but MathJax's asked for), finds matplotlib's JavaScript animation
(an ``img`` fed from frames embedded in the page, no kernel), presses its play button and waits
for the image to change. A screenshot of the animation lands in
_build/screenshots/dynamics_animation.png.
"""

from __future__ import annotations

from urllib.parse import urlparse

from helpers import CHROMIUM, CHROMIUM_ARGS
from test_book import BENIGN, BUILD


def test_the_animation_is_on_the_page_and_its_frame_changes_when_played(site):
    from playwright.sync_api import sync_playwright

    host = urlparse(site).netloc
    errors, elsewhere = [], []

    def route(r):
        if urlparse(r.request.url).netloc == host:
            return r.continue_()
        if "mathjax" not in r.request.url:  # MathJax is the book's (tests/test_book.py serves it); the rest, ours
            elsewhere.append(r.request.url)
        return r.abort()

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        page.route("**/*", route)
        page.on("pageerror", lambda e: str(e) not in BENIGN and errors.append(str(e)))
        page.goto(f"{site}/book/dynamics.html", wait_until="load")
        images = page.locator("div.animation img")
        assert images.count() == 1
        image = images.first
        image.scroll_into_view_if_needed()
        page.wait_for_function("() => { const i = document.querySelector('div.animation img');"
                               " return i && i.src.startsWith('data:image/jpeg;base64,') && i.complete; }")
        first = image.get_attribute("src")
        slider = page.locator("div.animation input.anim-slider")
        frames = int(slider.get_attribute("max")) + 1
        assert frames >= 24
        assert slider.input_value() == "0"
        page.locator("div.animation button[title='Play']").click()
        page.wait_for_function("(first) => document.querySelector('div.animation img').src !== first", arg=first,
                               timeout=5000)
        page.locator("div.animation button[title='Pause']").click()
        assert image.get_attribute("src") != first
        assert int(slider.input_value()) > 0
        shots = BUILD / "screenshots"
        shots.mkdir(parents=True, exist_ok=True)
        page.locator("div.animation").screenshot(path=str(shots / "dynamics_animation.png"))
        box = image.bounding_box()
        browser.close()
    assert box["width"] >= 600 and box["height"] >= 300
    assert not errors, errors
    assert not elsewhere, f"the page asks other servers: {elsewhere}"
