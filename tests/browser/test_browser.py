"""Every chapter in a real browser: JupyterLab (default settings) + Debian's Chromium.

For each chapter the test opens it in JupyterLab, runs all cells from the Run menu, and
checks what a student would see: every cell ran, no error or warning output, no "Error
displaying widget", no page errors. It checks the chapter's first 3D explorer in the page
(``tests/browser/test_browser_live.py``: a slider burst ends on the picture of the last values, the
mouse turns the view without the kernel). Then every explorer of the chapter is laid out as
a student needs it: at a 1024-px and a 1400-px-wide window every control lies inside the
notebook's visible width and views of one kind side by side share one size. At 1400 px the
test drags the chapter's first slider with the keyboard and checks that the view beside it
(an image, or a live 3D view's canvas) changed, is a real rendered frame (mostly background,
a moderate number of colours — not black, not pixel noise) and settles; and every visible
slider, moved, changes a picture or a readout in its cell.

Playwright's sync API handles events only while the test calls into it: waits use
``page.wait_for_timeout`` or wait for a condition in the page, never ``time.sleep``.

Chromium is started by the test itself (headless, remote debugging on a free loopback port)
and driven through Playwright's CDP connection, so both processes are ours to stop by pid,
always. Every request to a non-loopback address is blocked: the book must work offline.

Without /usr/bin/chromium or Playwright the tests skip with the reason, unless
``QANIM_REQUIRE_BROWSER=1`` (set by ``.ci/run``), where a skip would hide a failure and
becomes one. Screenshots of failures are kept in a temporary folder whose path is printed.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from harness.browser import (
    ARTIFACTS,
    CHAPTERS,
    HANDLE,
    REASON,
    VIEW,
    Kernel,
    Page,
    assert_real_frame,
    changed_picture,
    explorers,
    first_painted_frame,
    layout,
    rows,
    set_width,
    sliders_that_change_nothing,
)
from tests.browser.test_browser_live import check_live_explorer

pytestmark = [pytest.mark.browser, pytest.mark.skipif(bool(REASON), reason=REASON)]


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_chapter_in_jupyterlab(chapters, chapter):
    with chapters.run(chapter) as view:
        check_chapter(view)


def check_chapter(view: Page) -> None:
    notebook = view.run_all()
    kernel = Kernel(view)
    try:
        check_live_explorer(view, kernel)  # the chapter's first 3D explorer, if it has one
    finally:
        kernel.close()
    streams = [o for c in notebook["cells"] for o in c["outputs"] if o["output_type"] == "stream"]
    stderr = [o["text"] for o in streams if o["name"] == "stderr"]
    assert not stderr, f"warning or error text in a cell's output: {stderr[:2]}"
    slider_found = check_explorers(view)
    cells = len(json.loads(view.chapter.read_text(encoding="utf-8"))["cells"])
    shown = view.page.locator(".jp-Notebook .jp-Cell").count()
    assert shown == cells, f"{shown} of {cells} cells in the page after scrolling through"
    assert "Error displaying widget" not in view.page.text_content(".jp-Notebook")
    widgets_shown = any(
        "application/vnd.jupyter.widget-view+json" in o.get("data", {})
        for c in notebook["cells"]
        for o in c["outputs"]
    )
    assert slider_found == widgets_shown, "explorers were displayed but no slider found"
    assert not view.errors, view.errors
    if view.blocked:
        print(f"blocked requests to other hosts (the book works without them): {view.blocked}")


def check_first_slider(view: Page, handle) -> None:
    """Drag the first slider; its explorer's view must change to a real, stable frame."""
    explorer = handle.locator("xpath=ancestor::div[contains(@class, 'jp-OutputArea-output')]")
    image = explorer.locator(VIEW).first
    image.scroll_into_view_if_needed()
    image.wait_for(state="visible")
    before = first_painted_frame(image)
    assert_real_frame(before)
    for _ in range(15):
        handle.press("ArrowRight")  # focused for each press (see sliders_that_change_nothing)
    after, settled = changed_picture(image, before)
    explorer.screenshot(path=str(ARTIFACTS / f"{view.chapter.stem}-explorer.png"))
    assert after != before, "the view did not change when the slider moved"
    assert settled, "the view kept changing after the slider stopped"
    assert_real_frame(after)


WIDTHS = (1400, 1024)
"""Window widths (px) at which every control must be inside the notebook; the first is the
width of the other checks."""


def check_explorers(view: Page) -> bool:
    """For every explorer of the chapter, at each of :data:`WIDTHS`: every shown control's box
    lies inside the notebook's visible width, and views of one kind side by side have one
    size (±2 px). At the first width, the first slider's view changes (:func:`check_first_slider`)
    and every visible slider, moved, changes a picture or a readout. Whether a slider was
    found."""
    found = False
    try:
        for width in reversed(WIDTHS):  # one resize for each width, the first width last
            set_width(view, width)
            for key, explorer in explorers(view):
                check_layout(key, explorer, width)
                if width != WIDTHS[0]:
                    continue
                handles = explorer.locator(HANDLE)
                if not found and handles.count():
                    check_first_slider(view, handles.first)
                    found = True
                check_drawn(key, explorer, view)
                dead = sliders_that_change_nothing(explorer)
                assert not dead, f"cell {key}: sliders that change no picture or readout: {dead}"
    finally:
        set_width(view, WIDTHS[0])
    return found


def check_layout(key: str, explorer, width: int) -> None:
    """Every shown control inside the notebook's visible width; views side by side of one size."""
    seen = layout(explorer)
    outside = [c["name"] for c in seen["controls"] if not c["inside"]]
    assert not outside, (
        f"cell {key} at {width} px: controls outside the notebook's visible width "
        f"({seen['left']:.0f}–{seen['right']:.0f} px): {outside}"
    )
    for row in rows(seen["views"]):
        for kind in ("image", "live"):
            sizes = [(v["width"], v["height"]) for v in row if v["kind"] == kind]
            spread = np.ptp(sizes, axis=0) if len(sizes) > 1 else (0, 0)
            assert max(spread) <= 2, (
                f"cell {key} at {width} px: {kind} views side by side differ in size: {sizes}"
            )


def check_drawn(key: str, explorer, view: Page) -> None:
    """Every live view of the explorer drew its scene (slow under load: up to 20 s)."""
    from playwright.sync_api import TimeoutError as Timeout

    undrawn = ("e => [...e.querySelectorAll('.qanim-live-scene')]"
               ".filter(v => v.dataset.qanimUpdate === '0').length")
    try:
        explorer.page.wait_for_function(
            f"e => ({undrawn})(e) === 0", arg=explorer.element_handle(), timeout=20_000
        )
    except Timeout:
        raise AssertionError(
            f"cell {key}: {explorer.evaluate(undrawn)} live view(s) never drew their scene; "
            f"page errors: {view.errors}"
        ) from None
