"""The live 3D views (:mod:`qanim.viz.live_scene`) in a real browser: JupyterLab + Chromium,
WebGL on the CPU (SwiftShader).

In one 3D explorer per chapter (the first with a live view and a slider; the kernel says
which explorers have one) :func:`check_live_explorer` checks, as a student would see it:

* the view draws a real picture (not black, not empty, not noise);
* a burst of slider steps ends on the picture of the last values: the page's
  ``data-qanim-update`` is the number of the kernel's last update, the kernel holds the
  slider's last value, and the picture equals a fresh render of the whole scene (the kernel
  sends it again, the page rebuilds every actor) — no stale or half-applied update; the frame
  counter advanced during the burst and the updates drawn never went back;
* dragging the mouse over the view turns the camera: the picture changes to another real
  picture, frames are drawn while the mouse moves, and no kernel message is sent or
  received meanwhile (the page did not wait for the kernel).

``tests/browser/test_browser.py`` runs it in every chapter's test (one Run All per chapter);
the test here runs it on chapter 03's gimbal: alone, a quick check of the live view; in the
whole run, again on the page of that chapter's test, after its slider was dragged.
"""

from __future__ import annotations

import pytest

from harness.browser import (
    CHAPTERS,
    HANDLE,
    LIVE,
    REASON,
    Kernel,
    Page,
    assert_real_frame,
    explorer_model_ids,
    first_painted_frame,
    log_socket,
    neighbour_difference,
    orbit,
    picture_difference,
    record_frames,
    recorded,
    rgb_of,
    wait_for_update,
    wait_until_quiet,
)

pytestmark = [pytest.mark.browser, pytest.mark.skipif(bool(REASON), reason=REASON)]

BURST = 12  # slider steps in a burst


def live_explorers() -> list[str]:
    """In the kernel: the model ids of the explorers with a live 3D view and a slider (runs
    there; see ``Kernel.call``)."""
    import gc

    from qanim.viz.explorer import Explorer

    return [
        o.widget.model_id
        for o in gc.get_objects()
        if isinstance(o, Explorer)
        and any(hasattr(v.widget, "send_scene") for v in o.views.values())
        and any(hasattr(c, "step") for c in o.controls.values())
    ]


def live_state(model_id: str, resend: bool = False) -> dict:
    """In the kernel: the explorer's numeric control values and the update number of each of
    its live views, in order; ``resend``: each view first sends its whole scene again (a
    fresh render in the page)."""
    import gc

    from qanim.viz.explorer import Explorer

    explorer = next(
        o for o in gc.get_objects() if isinstance(o, Explorer) and o.widget.model_id == model_id
    )
    scenes = [v.widget for v in explorer.views.values() if hasattr(v.widget, "send_scene")]
    if resend:
        for scene in scenes:
            scene.send_scene()
    values = {k: v for k, v in explorer.values().items() if isinstance(v, int | float)}
    return {"values": values, "numbers": [scene.number for scene in scenes]}


def find_live_explorer(view: Page, model_ids: list[str]) -> tuple[object, str] | None:
    """The output area of the chapter's first explorer (in cell order) among ``model_ids``
    (the kernel's explorers with a live view and a slider), scrolled into view once its live
    view is drawn, and its model id; None if the chapter has none."""
    live = [
        (index, model)
        for index, cell in enumerate(view.saved()["cells"])
        for model in explorer_model_ids({"cells": [cell]})
        if model in model_ids
    ]
    if not live:
        return None
    index, model = live[0]
    for _ in view.scroll_through():  # the windowed notebook renders the cells near the view
        found = view.page.locator(f'.jp-Cell[data-windowed-list-index="{index}"]')
        if found.count():
            explorer = found.locator(f".jp-OutputArea-output:has(:is({HANDLE}))").first
            explorer.scroll_into_view_if_needed()
            explorer.locator(LIVE).first.wait_for(timeout=60_000)  # the renderer loads once
            explorer.locator(LIVE).first.scroll_into_view_if_needed()
            return explorer, model
    raise AssertionError(f"cell {index}, the first live explorer's, is not in the page")


def _live_attribute(explorer: object, name: str) -> int:
    return int(explorer.locator(LIVE).first.get_attribute(f"data-qanim-{name}"))


def _shown_updates(explorer: object) -> list[int]:
    """The update number each live view of the explorer shows, in page order."""
    return [int(u) for u in explorer.locator(LIVE).evaluate_all(
        "views => views.map(v => v.dataset.qanimUpdate)"
    )]


def check_live_explorer(view: Page, kernel: Kernel) -> None:
    """The checks of this module's docstring on the chapter's first live explorer (the
    chapter has run); passes with a note when the chapter has no 3D explorer."""
    found = find_live_explorer(view, kernel.call(live_explorers))
    if found is None:
        print(f"{view.chapter.stem}: no 3D explorer with a slider")
        return
    explorer, model = found
    scene = explorer.locator(LIVE).first
    canvas = scene.locator("canvas")
    assert canvas.count() == 1, "a live view draws on one canvas"
    wait_for_update(scene, 1)
    start = first_painted_frame(canvas)
    assert_real_frame(start)
    assert neighbour_difference(rgb_of(start)) < 12, "the live view's first picture is noise"

    # a burst of slider steps ends on the picture of the last values
    record_frames(explorer)
    log_socket(view.page)
    handle = explorer.locator(HANDLE).first
    handle.focus()
    value = float(handle.get_attribute("aria-valuenow"))
    high, low = (float(handle.get_attribute(f"aria-value{k}")) for k in ("max", "min"))
    key = "ArrowLeft" if value > (low + high) / 2 else "ArrowRight"
    frames_before = _live_attribute(explorer, "frames")
    for _ in range(BURST):
        handle.press(key)  # focused for each press: a key on the notebook folds a heading
    wait_until_quiet(explorer, 1000)
    stepped = float(handle.get_attribute("aria-valuenow"))
    assert stepped != value, "the slider did not move"
    state = kernel.call(live_state, model)
    assert stepped in state["values"].values(), (
        f"the kernel does not hold the slider's last value {stepped}: {state['values']}"
    )
    assert _shown_updates(explorer) == state["numbers"], (
        "the page does not show the kernel's last updates"
    )
    log = recorded(explorer)
    updates = [f["update"] for f in log["frames"] if f["image"] == 0]
    assert updates and updates == sorted(updates), f"updates drawn out of order: {updates}"
    assert _live_attribute(explorer, "frames") >= frames_before + 2, (
        "the frame counter did not advance during the burst"
    )
    burst = canvas.screenshot()
    assert_real_frame(burst)
    assert picture_difference(burst, start) > 0.3, "the picture did not change with the slider"
    fresh = kernel.call(live_state, model, True)["numbers"]
    for element, number in zip(explorer.locator(LIVE).all(), fresh):
        wait_for_update(element, number)
    rebuilt = canvas.screenshot()
    assert picture_difference(burst, rebuilt) < 0.5, (
        "the picture after the burst differs from a fresh render of the same values"
    )

    # the mouse turns the camera, with no kernel message
    before = canvas.screenshot()
    turned = orbit(explorer, view.page, moves=30)
    after = canvas.screenshot()
    print(f"{view.chapter.stem}: orbit {turned['frames']} frames while the mouse moved "
          f"({turned['fps']:.0f} /s), kernel messages {turned['sent']} sent, "
          f"{turned['received']} received")
    assert turned["sent"] == 0 and turned["received"] == 0, "the orbit went through the kernel"
    assert turned["frames"] >= 5, "the view drew (almost) no frames while the mouse moved"
    assert _shown_updates(explorer) == fresh, "the orbit changed the updates shown"
    assert_real_frame(after)
    assert neighbour_difference(rgb_of(after)) < 12, "the turned view is noise"
    assert picture_difference(after, before) > 1.0, "dragging the mouse did not turn the view"


GIMBAL = next(c for c in CHAPTERS if c.stem.startswith("03-"))


@pytest.mark.parametrize("chapter", [GIMBAL], ids=lambda p: p.stem)
def test_the_gimbal_turns_with_the_mouse_and_a_burst_ends_on_its_last_values(chapters, chapter):
    with chapters.run(chapter, "live-failure") as view:
        kernel = Kernel(view)
        try:
            check_live_explorer(view, kernel)
        finally:
            kernel.close()
        assert not view.errors, view.errors
