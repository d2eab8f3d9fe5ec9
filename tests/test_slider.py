"""The streaming slider (qanim.viz.slider): what its kernel side does with the values its
browser side streams, and what it sends back. The browser side itself runs in
tests/test_browser.py (key presses on chapter 03's gimbal, the last frame checked)."""

from __future__ import annotations

import asyncio
import math
import threading

import ipywidgets as widgets
import pytest
from hypothesis import given
from hypothesis import strategies as st

from qanim.viz import Explorer, TextView, angle_slider
from qanim.viz.slider import IntSlider, Slider


def sent_messages(slider: Slider) -> list[dict]:
    """Record what the slider sends to its frontend from now on."""
    sent: list[dict] = []
    slider.comm.send = lambda data=None, metadata=None, buffers=None: sent.append(data)
    return sent


def states(sent: list[dict]) -> list[dict]:
    """The state updates among sent messages (not the acknowledgements)."""
    return [m for m in sent if m["method"] != "custom"]


def acknowledged(sent: list[dict]) -> list[int]:
    """The numbers acknowledged among sent messages."""
    return [m["content"]["drawn"] for m in sent if m["method"] == "custom"]


def stream(slider: Slider, content: object) -> None:
    """A custom message from the slider's browser side, as ipywidgets delivers it."""
    slider.comm.handle_msg(
        {"content": {"data": {"method": "custom", "content": content}}, "buffers": []}
    )


def test_a_streamed_value_is_taken_without_a_message_back():
    slider = Slider(30, -180, 180, 1, "first °")
    sent = sent_messages(slider)
    stream(slider, {"value": 42, "number": 1})
    assert slider.value == 42.0 and isinstance(slider.value, float)
    assert states(sent) == [], "no update and no echo: either would pull the thumb back"
    assert acknowledged(sent) == [1], "without an explorer, a value is acknowledged on receipt"


def test_a_change_made_in_the_kernel_is_sent_to_the_browser():
    slider = Slider(30, -180, 180)
    sent = sent_messages(slider)
    slider.value = 10
    assert sent == [{"method": "update", "state": {"value": 10.0}, "buffer_paths": []}]


def test_a_synced_value_from_a_frontend_link_is_taken_without_an_echo():
    """``jslink`` (a Play button driving the slider) syncs the value the ipywidgets way."""
    slider = IntSlider(0, 0, 100)
    sent = sent_messages(slider)
    slider.comm.handle_msg(
        {"content": {"data": {"method": "update", "state": {"value": 12}, "buffer_paths": []}},
         "buffers": []}
    )
    assert slider.value == 12
    assert sent == []


def test_an_integer_slider_keeps_integers():
    slider = IntSlider(3, 0, 10, description="frame")
    stream(slider, {"value": 7.0})
    assert slider.value == 7 and isinstance(slider.value, int)
    assert slider.readout_format == "d"


@given(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=32), min_size=1))
def test_after_any_stream_the_value_is_the_last_finite_one_clamped(values):
    """Values in range (all a range input can send) are taken silently; one out of range is
    clamped, and the clamped value is sent so that the browser shows it."""
    slider = Slider(0, -10, 10, 0.5)
    sent = sent_messages(slider)
    for number, value in enumerate(values, 1):
        stream(slider, {"value": value, "number": number})
    finite = [v for v in values if math.isfinite(v)]
    expected = min(max(finite[-1], -10), 10) if finite else 0.0
    assert slider.value == expected
    clamped = [min(max(v, -10), 10) for v in finite if abs(v) > 10]
    assert [m["state"]["value"] for m in states(sent)] == clamped
    assert acknowledged(sent) == list(range(1, len(values) + 1)), "every value, NaN too"


@pytest.mark.parametrize(
    "content", [{"value": "3"}, {"value": True}, {"value": None}, {"other": 3}, [3], "3"]
)
def test_messages_that_are_not_a_value_are_ignored(content):
    slider = Slider(5, 0, 10)
    stream(slider, content)
    assert slider.value == 5


def test_the_value_stays_in_range_when_the_range_changes():
    slider = Slider(90, -180, 180)
    slider.max = 45
    assert slider.value == 45
    slider.value = -500
    assert slider.value == -180


@pytest.mark.parametrize(
    ("low", "high", "step", "error", "words"),
    [
        (10, 10, 1, ValueError, "min < max"),
        (10, 0, 1, ValueError, "min < max"),
        (0, 10, 0, ValueError, "step must be > 0"),
        (0, 10, -1, ValueError, "step must be > 0"),
        (0, math.inf, 1, ValueError, "finite"),
        (0, "10", 1, TypeError, "must be a number"),
        (False, 10, 1, TypeError, "must be a number"),
    ],
)
def test_a_bad_range_is_refused_with_what_was_expected(low, high, step, error, words):
    with pytest.raises(error, match=words):
        Slider(0, low, high, step)


def test_angle_slider_is_a_streaming_slider_in_degrees():
    slider = angle_slider("swing °", 70, 0, 150)
    assert isinstance(slider, Slider)
    assert (slider.value, slider.min, slider.max, slider.step) == (70, 0, 150, 1)
    assert (slider.description, slider.readout_format) == ("swing °", ".0f")
    assert slider.continuous_update


def test_the_browser_side_ships_with_the_widget():
    assert "model.send(" in Slider._esm and "export default" in Slider._esm
    assert ".qanim-slider" in Slider._css


def test_a_streamed_burst_redraws_on_the_main_loop_and_ends_on_the_last_value():
    """Values streamed from another thread (where JupyterLab's subshell delivers them): fewer
    redraws than values, all on the main thread, and the last redraw has the last value."""
    calls: list = []

    def update(angle):
        calls.append((angle, threading.current_thread().name))
        return {"readout": f"{angle:.0f}"}

    async def scenario():
        slider = angle_slider("angle °", 0)
        explorer = Explorer({"angle": slider}, update, {"readout": TextView()})
        sent = sent_messages(slider)
        worker = threading.Thread(
            target=lambda: [stream(slider, {"value": float(v), "number": v}) for v in range(1, 41)],
            name="subshell",
        )
        worker.start()
        worker.join()
        await asyncio.sleep(0.3)  # the redraws, then the settled one
        return explorer, sent, threading.current_thread().name

    explorer, sent, main = asyncio.run(scenario())
    redraws = calls[1:]
    assert 1 <= len(redraws) < 40
    assert all(thread == main for _, thread in redraws)
    assert redraws[-1][0] == 40.0
    assert explorer.views["readout"].widget.value == "40"
    numbers = acknowledged(sent)
    assert len(numbers) == len(redraws), "one acknowledgement per drawing, none on receipt"
    assert numbers == sorted(numbers) and numbers[-1] == 40


def test_an_explorer_acknowledges_what_it_drew_even_when_the_update_fails():
    def update(angle):
        if angle > 10:
            raise ValueError("too far")

    slider = angle_slider("angle °", 0)
    explorer = Explorer({"angle": slider}, update, {"readout": TextView()})
    sent = sent_messages(slider)
    stream(slider, {"value": 20.0, "number": 7})  # no running loop: drawn at once
    assert "too far" in explorer._error.value
    assert acknowledged(sent) == [7], "else the browser would stop sending values"


def test_a_slider_is_a_value_widget_an_explorer_can_lay_out():
    slider = Slider(0, 0, 1, 0.1, layout=widgets.Layout(width="320px"))
    assert slider.layout.width == "320px"
    assert isinstance(widgets.VBox([slider]).children[0], Slider)
