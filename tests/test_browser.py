"""Every chapter in a real browser: JupyterLab (default settings) + Debian's Chromium.

For each chapter the test opens it in JupyterLab, runs all cells from the Run menu, and
checks what a student would see: every cell ran, no error or warning output, no "Error
displaying widget", no page errors. Then it drags the first slider of the chapter with the
keyboard and checks that the view beside it changed, is a real rendered frame (mostly
background, a moderate number of colours — not black, not pixel noise) and settles.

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

import numpy as np
import pytest

from tests.browser_support import (  # noqa: F401  (lab and browser are fixtures)
    ARTIFACTS,
    CHAPTERS,
    HANDLE,
    REASON,
    Kernel,
    Page,
    assert_real_frame,
    browser,
    explorer_model_ids,
    first_painted_frame,
    frame_bytes,
    lab,
    neighbour_difference,
    record_frames,
    recorded,
    rgb_of,
    wait_until_quiet,
)

pytestmark = [pytest.mark.browser, pytest.mark.skipif(bool(REASON), reason=REASON)]


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_chapter_in_jupyterlab(browser, lab, chapter):  # noqa: F811
    view = Page(browser, lab, chapter)
    try:
        check_chapter(view)
    except BaseException:
        print(f"screenshot of the failure: {view.screenshot('failure')}")
        print(f"server log: {ARTIFACTS / 'server.log'}")
        raise
    finally:
        view.close()


def check_chapter(view: Page) -> None:
    notebook = view.run_all()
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
    image = explorer.locator("img").first
    image.scroll_into_view_if_needed()
    image.wait_for(state="visible")
    before = first_painted_frame(image)
    assert_real_frame(before)
    handle.focus()
    for _ in range(15):
        handle.press("ArrowRight")
    # the drafts, then (SETTLE_SECONDS after the last step) the full-quality frame
    handle.page.wait_for_timeout(2000)
    after = image.screenshot()
    handle.page.wait_for_timeout(1000)
    settled = image.screenshot()
    view.screenshot("after-slider")
    explorer.screenshot(path=str(ARTIFACTS / f"{view.chapter.stem}-explorer.png"))
    assert after != before, "the view did not change when the slider moved"
    assert_real_frame(after)
    assert settled == after, "the view kept changing after the slider stopped"


# ---- a burst of steps on a 3D explorer --------------------------------------------------------

BURST_CHAPTER = next(c for c in CHAPTERS if c.stem.startswith("03-"))  # the gimbal


def reference_frame(model_id: str, slider: int, offsets: list[float]) -> dict:
    """In the kernel: the explorer's values, and full-quality frames (base64 JPEG) of them
    with its ``slider``-th slider moved by each offset (runs there; see ``Kernel.call``)."""
    import base64
    import gc

    from qanim.viz.explorer import Explorer
    from qanim.viz.slider import Slider

    explorer = next(
        o for o in gc.get_objects() if isinstance(o, Explorer) and o.widget.model_id == model_id
    )
    names = [n for n, c in explorer.controls.items() if isinstance(c, Slider)]
    values = explorer.values()
    view = next(v for v in explorer.views.values() if hasattr(v, "scene"))
    frames = []
    for offset in offsets:
        explorer._update(**{**values, names[slider]: values[names[slider]] + offset})
        frames.append(base64.b64encode(view.encode(view.render())).decode())
    explorer.redraw()
    return {"value": values[names[slider]], "frames": frames}


def test_a_burst_of_steps_ends_on_the_picture_of_the_last_values(browser, lab):  # noqa: F811
    """20 quick steps of the gimbal's first slider: every frame on the way is a real frame and
    the last one is the kernel's full-quality render of the last value (no stale frame)."""
    import base64

    view = Page(browser, lab, BURST_CHAPTER)
    kernel = None
    try:
        notebook = view.run_all()
        explorer = view.first_explorer()
        handle = explorer.locator(HANDLE).first
        start = float(handle.get_attribute("aria-valuenow"))
        view.page.wait_for_timeout(1000)
        record_frames(explorer, keep=True)
        handle.focus()
        for _ in range(20):
            handle.press("ArrowRight")
        wait_until_quiet(explorer, 1000)  # the drafts, then the full-quality frame
        frames = [f for f in recorded(explorer)["frames"] if f["image"] == 0]
        assert 2 <= len(frames) <= 21, f"{len(frames)} frames for 20 steps"
        for k in range(len(frames)):
            shown = frame_bytes(explorer, k)
            assert_real_frame(shown)
            assert neighbour_difference(rgb_of(shown)) < 12, f"frame {k} of the burst is noise"
        kernel = Kernel(view)
        model_id = explorer_model_ids(notebook)[0]
        reference = kernel.call(reference_frame, model_id, 0, [0.0, -1.0])
        assert reference["value"] == start + 20, "the kernel has the slider's last value"
        assert float(handle.get_attribute("aria-valuenow")) == start + 20
        last, one_before = (rgb_of(base64.b64decode(f)) for f in reference["frames"])
        final = rgb_of(frame_bytes(explorer, len(frames) - 1))
        assert np.abs(final - last).mean() < 0.5, "the last frame shows the last value"
        assert np.abs(final - one_before).mean() > 1.0, "(one step earlier looks different)"
    except BaseException:
        print(f"screenshot of the failure: {view.screenshot('failure')}")
        raise
    finally:
        if kernel is not None:
            kernel.close()
        view.close()
