"""Every chapter in a real browser: JupyterLab (default settings) + Debian's Chromium.

For each chapter the test opens it in JupyterLab, runs all cells from the Run menu, and
checks what a student would see: every cell ran, no error or warning output, no "Error
displaying widget", no page errors. It checks the chapter's first 3D explorer in the page
(``tests/test_browser_live.py``: a slider burst ends on the picture of the last values, the
mouse turns the view without the kernel). Then it drags the first slider of the chapter with
the keyboard and checks that the view beside it (an image, or a live 3D view's canvas)
changed, is a real rendered frame (mostly background, a moderate number of colours — not
black, not pixel noise) and settles.

Playwright's sync API handles events (and so the offline routing of requests) only while the
test calls into it: waits use ``page.wait_for_timeout``, never ``time.sleep``.

Chromium is started by the test itself (headless, remote debugging on a free loopback port)
and driven through Playwright's CDP connection, so both processes are ours to stop by pid,
always. Every request to a non-loopback address is blocked: the book must work offline.

Without /usr/bin/chromium or Playwright the tests skip with the reason, unless
``QANIM_REQUIRE_BROWSER=1`` (set by ``.ci/run``), where a skip would hide a failure and
becomes one. Screenshots of failures are kept in a temporary folder whose path is printed.
"""

from __future__ import annotations

import pytest

from tests.browser_support import (
    ARTIFACTS,
    CHAPTERS,
    HANDLE,
    REASON,
    VIEW,
    Kernel,
    Page,
    assert_real_frame,
    first_painted_frame,
)
from tests.test_browser_live import check_live_explorer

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
    handle = None
    for _ in view.scroll_through():
        text = view.page.inner_text(".jp-Notebook")
        assert "Error displaying widget" not in text
        sliders = view.page.locator(f".jp-OutputArea-output :is({HANDLE})")
        if handle is None and sliders.count():
            handle = sliders.first
            check_first_slider(view, handle)
    widgets_shown = any(
        "application/vnd.jupyter.widget-view+json" in o.get("data", {})
        for c in notebook["cells"]
        for o in c["outputs"]
    )
    assert (handle is not None) == widgets_shown, "explorers were displayed but no slider found"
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
    handle.focus()
    for _ in range(15):
        handle.press("ArrowRight")
    handle.page.wait_for_timeout(2000)
    after = image.screenshot()
    handle.page.wait_for_timeout(1000)
    settled = image.screenshot()
    view.screenshot("after-slider")
    explorer.screenshot(path=str(ARTIFACTS / f"{view.chapter.stem}-explorer.png"))
    assert after != before, "the view did not change when the slider moved"
    assert_real_frame(after)
    assert settled == after, "the view kept changing after the slider stopped"
