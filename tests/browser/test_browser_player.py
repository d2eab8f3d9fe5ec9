"""The key-frame player in a real browser: press Play, see the frames advance, press pause.

Chapter 09 runs in JupyterLab + Debian's Chromium (the machinery of
``harness/browser.py``; in the whole run, on the page of ``tests/browser/test_browser.py``'s
chapter 09, after its checks). On the chapter's first player (the keyed wave, a live 3D view)
the test presses **play**, records every frame the page draws while it takes four pictures
0.4 s apart, presses **pause**, and checks that

* the frames advanced: many new frames were drawn, in order (never an older frame after a
  newer one), the pictures differ, each a real rendered frame (not black, empty or noise);
* the page acknowledged every frame sent (qanim.viz.flow: the kernel waits while the page is
  two frames behind);
* after pause the picture settles and stays put, the slider and the readout agree on the
  frame, the page shows the kernel's last update, and the picture is the kernel's pose of
  that frame (sent again: the same picture) and not of a frame five steps earlier.

:func:`harness.browser.play` is also what ``benchmarks/bench_keyframes.py --browser`` measures
playback with.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from harness.browser import (
    CHAPTERS,
    CLICK,
    HANDLE,
    LIVE,
    REASON,
    Kernel,
    Page,
    assert_real_frame,
    explorer_model_ids,
    neighbour_difference,
    picture_difference,
    play_button,
    record_frames,
    recorded,
    rgb_of,
    wait_for_update,
    wait_until_quiet,
)

pytestmark = [pytest.mark.browser, pytest.mark.skipif(bool(REASON), reason=REASON)]

CHAPTER = next(c for c in CHAPTERS if c.stem.startswith("09-"))

def player_state(model_id: str, frame: int | None = None) -> dict:
    """In the kernel: the player whose explorer has ``model_id`` — its slider's value, rate,
    and its live view's last update sent and acknowledged; ``frame``: first pose the view at
    that frame and send it (runs there; see ``Kernel.call``)."""
    import gc

    from qanim.viz.player import Player

    player = next(
        o
        for o in gc.get_objects()
        if isinstance(o, Player) and o.explorer().widget.model_id == model_id
    )
    if frame is not None:
        player.show_frame(frame)
        player.view.refresh()
    stream = player.view.widget.stream
    return {"value": player.slider.value, "fps": player.fps, "number": stream.sent,
            "drawn": stream.drawn}


@pytest.mark.parametrize("chapter", [CHAPTER], ids=lambda p: p.stem)
def test_play_advances_the_frames_and_pause_holds_the_frame_shown(chapters, chapter):
    with chapters.run(chapter, "player-failure") as view:
        check_play_and_pause(view)


def check_play_and_pause(view: Page) -> None:
    kernel = None
    try:
        notebook = view.run_all()
        explorer = view.first_explorer()
        assert explorer is not None, "chapter 09 shows no player"
        scene = explorer.locator(LIVE).first
        canvas = scene.locator("canvas")
        assert canvas.count(), "the player's view is not a live 3D view"
        view.page.wait_for_timeout(1000)
        record_frames(explorer)
        shots = []
        start = len(recorded(explorer)["frames"])
        pressed = play_button(explorer).evaluate(CLICK)
        for _ in range(4):  # pictures while it plays
            view.page.wait_for_timeout(400)
            shots.append(canvas.screenshot())
        paused = play_button(explorer).evaluate(CLICK)
        wait_until_quiet(explorer, 1000)
        frames = [f for f in recorded(explorer)["frames"][start:] if f["image"] == 0]
        during = [f["t"] for f in frames if pressed <= f["t"] <= paused]
        fps = 1e3 * (len(during) - 1) / (during[-1] - during[0]) if len(during) > 1 else 0.0
        print(f"playing: {len(during)} new frames drawn in {paused - pressed:.0f} ms "
              f"({fps:.1f} /s)")
        assert len(during) >= 8, f"only {len(during)} frames in {paused - pressed:.0f} ms of Play"
        updates = [f["update"] for f in frames]
        assert updates == sorted(updates), "the page drew an older frame after a newer one"
        assert len(set(shots)) >= 3, "the pictures did not advance while playing"
        for shot in shots:
            assert_real_frame(shot)
            assert neighbour_difference(rgb_of(shot)) < 12, "a picture of Play is noise"
        assert "play" in explorer.locator(".qanim-play").inner_text()  # the button says play

        count, before = len(recorded(explorer)["frames"]), canvas.screenshot()
        view.page.wait_for_timeout(1000)
        assert canvas.screenshot() == before, "the picture kept changing after pause"
        assert len(recorded(explorer)["frames"]) == count, "frames came after pause"

        readouts = explorer.locator(".widget-html-content, .widget-htmlmath-content")
        readout = readouts.filter(has_text=" s").first.inner_text()
        match = re.search(r"frame (\d+), t = ([\d.]+) s", readout)
        assert match, f"no time in the readout: {readout!r}"
        frame, seconds = int(match[1]), float(match[2])
        handle = explorer.locator(HANDLE).first
        assert float(handle.get_attribute("aria-valuenow")) == frame
        kernel = Kernel(view)
        model_id = explorer_model_ids(notebook)[0]
        state = kernel.call(player_state, model_id)
        assert state["value"] == frame, "the kernel shows the frame the page shows"
        assert int(scene.get_attribute("data-qanim-update")) == state["number"], (
            "the page shows the kernel's last update"
        )
        # every update was sent for a frame drawn, and the page acknowledged the last one
        assert state["number"] >= len(during) and state["drawn"] == state["number"]
        assert np.isclose(seconds, frame / state["fps"], atol=0.006)
        earlier = kernel.call(player_state, model_id, max(frame - 5, 0))["number"]
        wait_for_update(scene, earlier)
        assert picture_difference(canvas.screenshot(), before) > 0.3, (
            "the frame shown after pause looks like one five frames earlier"
        )
        again = kernel.call(player_state, model_id, frame)["number"]
        wait_for_update(scene, again)
        assert picture_difference(canvas.screenshot(), before) < 0.5, (
            "the picture after pause is the kernel's pose of the frame shown"
        )
    finally:
        if kernel is not None:
            kernel.close()
