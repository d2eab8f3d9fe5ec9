"""The streaming slider (qanim.viz.slider): what its kernel side does with the values its
browser side streams, and what it sends back. The browser side itself runs in
tests/browser/test_browser.py (key presses on chapter 03's gimbal, the last frame checked)."""

from __future__ import annotations

import asyncio
import math
import threading

import ipywidgets as widgets
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from qanim.viz import Explorer, TextView, angle_slider
from qanim.viz.slider import IntSlider, Slider
from tests.frontend import from_page, shown_text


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


def test_a_streamed_value_is_taken_without_a_message_back():
    slider = Slider(30, -180, 180, 1, "first °")
    sent = sent_messages(slider)
    from_page(slider, {"value": 42, "number": 1})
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
    from_page(slider, {"value": 7.0})
    assert slider.value == 7 and isinstance(slider.value, int)
    assert slider.readout_format == "d"


@given(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=32), min_size=1))
def test_after_any_stream_the_value_is_the_last_finite_one_clamped(values):
    """Values in range (all a range input can send) are taken silently; one out of range is
    clamped, and the clamped value is sent so that the browser shows it."""
    slider = Slider(0, -10, 10, 0.5)
    sent = sent_messages(slider)
    for number, value in enumerate(values, 1):
        from_page(slider, {"value": value, "number": number})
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
    from_page(slider, content)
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
        (10, 0, 1, ValueError, "min ≤ max"),
        (0, 10, 0, ValueError, "step must be > 0"),
        (0, 10, -1, ValueError, "step must be > 0"),
        (0, math.inf, 1, ValueError, "finite"),
        (0, "10", 1, TypeError, "max must be a real number"),
        (False, 10, 1, TypeError, "min must be a real number"),
    ],
)
def test_a_bad_range_is_refused_with_what_was_expected(low, high, step, error, words):
    with pytest.raises(error, match=words):
        Slider(0, low, high, step)


NUMBERS = ("value", "min", "max", "step")
SLIDERS = {Slider: (5.0, 0.0, 10.0, 0.5), IntSlider: (5, 0, 10, 1)}
NOT_A_NUMBER = st.sampled_from([True, False, np.bool_(True), "3", None, 1j, [3], b"3"])
NOT_FINITE = st.sampled_from([math.nan, math.inf, -math.inf, np.float32("nan"), np.inf])


def _state(slider: Slider) -> tuple:
    return tuple(getattr(slider, name) for name in NUMBERS)


@given(
    st.sampled_from(list(SLIDERS)),
    st.sampled_from(NUMBERS),
    st.one_of(NOT_A_NUMBER, NOT_FINITE),
    st.booleans(),
)
def test_any_bad_number_is_refused_at_construction_and_later(kind, name, bad, later):
    """NaN, ±inf, booleans, strings and other non-numbers, for every number of both sliders,
    passed to the constructor or set afterwards: a TypeError or ValueError that names the
    number and what was expected, and a slider that keeps what it had."""
    good = dict(zip(NUMBERS, SLIDERS[kind]))
    slider = kind(**good)
    with pytest.raises((TypeError, ValueError)) as error:
        if later:
            setattr(slider, name, bad)
        else:
            kind(**{**good, name: bad})
    message = str(error.value)
    infinite = kind is Slider and isinstance(bad, float | np.floating)  # not an int: a type
    assert isinstance(error.value, ValueError if infinite else TypeError), message
    expected = "must be finite" if infinite else (
        "must be an integer" if kind is IntSlider else "must be a real number")
    assert f"a slider's {name} {expected}, got" in message
    assert _state(slider) == SLIDERS[kind]


NUMPY_INTS = [np.int8, np.int16, np.int32, np.int64, np.uint8, np.uint16, np.uint64]
NUMPY_FLOATS = [np.float16, np.float32, np.float64]


@given(st.sampled_from(NUMPY_INTS + NUMPY_FLOATS), st.integers(0, 100), st.sampled_from(NUMBERS))
def test_numpy_numbers_are_numbers(dtype, number, name):
    """np.int64, np.float32, …: taken as Python's (integers only for IntSlider), set at
    construction or later."""
    for kind in (Slider, IntSlider):
        if kind is IntSlider and dtype in NUMPY_FLOATS:
            continue
        value = dtype(number)
        values = {"value": value, "min": 0, "max": 100, "step": 1} if name == "value" else {
            "value": 0, "min": 0, "max": 100, "step": 1, name: value}
        if number == 0 and name in ("step", "max"):
            continue  # a zero step is refused; max 0 clamps the value (both tested elsewhere)
        slider = kind(**values)
        assert getattr(slider, name) == number and type(getattr(slider, name)) is (
            int if kind is IntSlider else float)
        slider.value = dtype(min(number, slider.max))
        assert slider.value == min(number, slider.max)


CHANGES = st.lists(
    st.tuples(st.sampled_from(["min", "max", "step"]), st.integers(-20, 20)), max_size=12
)


@given(st.sampled_from(list(SLIDERS)), CHANGES)
def test_after_any_changes_the_range_is_ordered_and_holds_the_value(kind, changes):
    """A range changed after construction to min > max, or a step ≤ 0, is refused with a
    ValueError naming what was expected, and leaves the slider as it was; every change
    taken keeps ``min ≤ value ≤ max`` and ``step > 0``."""
    slider = kind(*SLIDERS[kind])
    for name, number in changes:
        before = _state(slider)
        low, high = (number, slider.max) if name == "min" else (slider.min, number)
        refused = (name == "step" and number <= 0) or (name != "step" and low > high)
        if refused:
            with pytest.raises(ValueError, match="step must be > 0" if name == "step" else
                               r"needs min ≤ max, got min=.*, max="):
                setattr(slider, name, number)
            assert _state(slider) == before
        else:
            setattr(slider, name, number)
        assert slider.min <= slider.value <= slider.max and slider.step > 0


def test_both_ends_move_at_once_when_held():
    slider = Slider(5, 0, 10)
    with slider.hold_trait_notifications():
        slider.min, slider.max = 20, 30
    assert (slider.min, slider.max, slider.value) == (20, 30, 20)
    with pytest.raises(ValueError, match="min ≤ max"), slider.hold_trait_notifications():
        slider.min, slider.max = 50, 40
    assert (slider.min, slider.max, slider.value) == (20, 30, 20), "rolled back"


def test_a_range_of_one_value_holds_the_slider_there():
    """min == max (a one-frame clip's frame slider) is a slider that stays put."""
    slider = IntSlider(0, 0, 0)
    from_page(slider, {"value": 3, "number": 1})
    assert slider.value == 0


def test_angle_slider_is_a_streaming_slider_in_degrees():
    slider = angle_slider("swing °", 70, 0, 150)
    assert isinstance(slider, Slider)
    assert (slider.value, slider.min, slider.max, slider.step) == (70, 0, 150, 1)
    assert (slider.description, slider.readout_format) == ("swing °", ".0f")
    assert slider.continuous_update


def test_the_browser_side_ships_with_the_widget():
    page = Slider().get_state()  # what the page gets: anywidget's module and style sheet
    assert "model.send(" in page["_esm"] and "export default" in page["_esm"]
    assert ".qanim-slider" in page["_css"]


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
            target=lambda: [from_page(slider, {"value": float(v), "number": v})
                            for v in range(1, 41)],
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
    from_page(slider, {"value": 20.0, "number": 7})  # no running loop: drawn at once
    assert "too far" in shown_text(explorer.widget)
    assert acknowledged(sent) == [7], "else the browser would stop sending values"


def test_a_slider_is_a_value_widget_an_explorer_can_lay_out():
    slider = Slider(0, 0, 1, 0.1, layout=widgets.Layout(width="320px"))
    assert slider.layout.width == "320px"
    assert isinstance(widgets.VBox([slider]).children[0], Slider)
