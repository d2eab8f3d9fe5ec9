"""The key-frame player in a real browser: press Play, see the frames advance, press pause.

Chapter 09 runs in JupyterLab + Debian's Chromium (the machinery of ``tests/test_browser.py``
and ``tests/browser_support.py``: its fixtures are imported, not copied). On the chapter's
first player (the keyed wave) the test presses **play**, records every frame that reaches
the page for two seconds, presses **pause**, and checks that

* the frames advanced: many frames arrived, several of them distinct, each a real rendered
  frame (not black, not empty, not the pixel noise of VTK rendering off the main thread);
* the page acknowledged every frame sent (the kernel waits when too many are unanswered);
* after pause the picture settles and stays put, the slider and the readout agree on the
  frame, and the picture is the kernel's full-quality render of that frame (and not of a
  frame a few steps earlier).

:func:`play` is also what ``benchmarks/bench_keyframes.py --browser`` measures playback with.
"""

from __future__ import annotations

import base64
import re
from typing import Any

import numpy as np
import pytest

from tests.browser_support import (  # noqa: F401  (lab and browser are fixtures)
    CHAPTERS,
    HANDLE,
    REASON,
    Kernel,
    Page,
    assert_real_frame,
    browser,
    explorer_model_ids,
    frame_bytes,
    lab,
    neighbour_difference,
    record_frames,
    recorded,
    rgb_of,
    wait_until_quiet,
)

pytestmark = [pytest.mark.browser, pytest.mark.skipif(bool(REASON), reason=REASON)]

CHAPTER = next(c for c in CHAPTERS if c.stem.startswith("09-"))

_CLICK = "element => { element.click(); return performance.now(); }"


def _button(explorer: Any) -> Any:
    """The play/pause button: qanim's Playback toggle, or ipywidgets.Play's (the player
    before issue 13's kernel-driven playback, for ``bench_keyframes.py --compare``)."""
    toggle = explorer.locator(".qanim-play")
    return toggle.first if toggle.count() else explorer.locator(".widget-play button").first


def play(explorer: Any, milliseconds: float) -> dict[str, Any]:
    """Press play on ``explorer`` (recorded with :func:`record_frames`), wait, press pause and
    wait until no frame has come for a second. Returns the page times (ms) of the presses,
    the main image's frames after play (``t``, and ``index`` into the recording) and the
    frames per second shown while playing."""
    start = len(recorded(explorer)["frames"])
    pressed = _button(explorer).evaluate(_CLICK)
    explorer.page.wait_for_timeout(milliseconds)
    paused = _button(explorer).evaluate(_CLICK)
    wait_until_quiet(explorer, 1000)
    frames = [
        {"t": f["t"], "index": start + k}
        for k, f in enumerate(recorded(explorer)["frames"][start:])
        if f["image"] == 0
    ]
    during = [f["t"] for f in frames if f["t"] <= paused]
    fps = 1e3 * (len(during) - 1) / (during[-1] - during[0]) if len(during) > 1 else 0.0
    return {"pressed": pressed, "paused": paused, "frames": frames, "fps": fps}


def player_frame(model_id: str, frame: int) -> dict:
    """In the kernel: the full-quality frame (base64 JPEG) of the player whose explorer has
    ``model_id``, posed at ``frame``, and its slider's value (runs there; see ``Kernel.call``)."""
    import base64
    import gc

    from qanim.viz.player import Player

    player = next(
        o
        for o in gc.get_objects()
        if isinstance(o, Player) and o.explorer().widget.model_id == model_id
    )
    shown = player.slider.value
    player.show_frame(frame)
    image = base64.b64encode(player.view.encode(player.view.render())).decode()
    player.show_frame(shown)
    playback = player.playback
    return {"value": shown, "frame": image, "fps": player.fps,
            "sent": playback.sent.value, "acknowledged": playback.acknowledged.value}


def test_play_advances_the_frames_and_pause_holds_the_frame_shown(browser, lab):  # noqa: F811
    view = Page(browser, lab, CHAPTER)
    kernel = None
    try:
        notebook = view.run_all()
        explorer = view.first_explorer()
        assert explorer is not None, "chapter 09 shows no player"
        view.page.wait_for_timeout(1000)
        record_frames(explorer, keep=True)
        played = play(explorer, 2000)
        frames = played["frames"]
        during = [f for f in frames if f["t"] <= played["paused"]]
        print(f"playing: {len(during)} frames in 2 s ({played['fps']:.1f} /s)")
        assert len(during) >= 8, f"only {len(during)} frames in 2 s of Play"
        shown = [frame_bytes(explorer, f["index"]) for f in frames]
        assert len(set(shown)) >= 5, "the frames did not advance"
        for k in np.linspace(0, len(shown) - 1, min(len(shown), 12)).astype(int):
            assert_real_frame(shown[k])
            assert neighbour_difference(rgb_of(shown[k])) < 12, f"frame {k} of Play is noise"
        assert "play" in explorer.locator(".qanim-play").inner_text()  # the button says play

        image, count = explorer.locator("img").first, len(recorded(explorer)["frames"])
        before = image.screenshot()
        view.page.wait_for_timeout(1000)
        assert image.screenshot() == before, "the picture kept changing after pause"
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
        reference = kernel.call(player_frame, model_id, frame)
        assert reference["value"] == frame, "the kernel shows the frame the page shows"
        # the frontend's link echoed the frame counter: playback heard from the page
        assert reference["sent"] >= len(during) and reference["acknowledged"] == reference["sent"]
        assert np.isclose(seconds, frame / reference["fps"], atol=0.006)
        earlier = kernel.call(player_frame, model_id, max(frame - 5, 0))["frame"]
        final = rgb_of(shown[-1])
        assert np.abs(final - rgb_of(base64.b64decode(reference["frame"]))).mean() < 0.5, (
            "the picture after pause is the full-quality frame of the time shown"
        )
        assert np.abs(final - rgb_of(base64.b64decode(earlier))).mean() > 1.0
    except BaseException:
        print(f"screenshot of the failure: {view.screenshot('player-failure')}")
        raise
    finally:
        if kernel is not None:
            kernel.close()
        view.close()
