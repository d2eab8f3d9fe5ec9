"""The flow-control protocol's kernel side (qanim.viz.flow): a sender that the page
acknowledges. Its users are tested with it: the slider (tests/test_slider.py), the live view
(tests/test_live_scene.py), the player (tests/test_keyframes.py), and the page's side in the
browser tests (tests/test_browser_live.py, tests/test_browser_player.py)."""

from __future__ import annotations

import threading

from hypothesis import given
from hypothesis import strategies as st

from qanim.viz.flow import JS, STALL, WINDOW, Stream, acknowledge, acknowledged

# An event: ("send", seconds later) or ("ack", seconds later, which message: 0 the last,
# k the k-th before it, -1 one not sent yet).
EVENTS = st.lists(
    st.one_of(
        st.tuples(st.just("send"), st.floats(0, 0.6)),
        st.tuples(st.just("ack"), st.floats(0, 0.6), st.integers(-1, 3)),
    ),
    max_size=60,
)


@given(EVENTS)
def test_a_stream_is_full_only_while_window_are_unacknowledged_and_the_page_answers(events):
    """Over random sends (each made unless the stream is full, as the player's frames) and
    acknowledgements (late, repeated, of older messages, of one not sent yet): the stream is
    full exactly when WINDOW messages are unacknowledged and an acknowledgement came within
    STALL seconds (so never before the first one, nor after STALL seconds of silence); what
    is acknowledged never goes back nor past what was sent; numbers count up by one."""
    stream, now, heard, numbers = Stream(), 0.0, None, []
    for event in events:
        now += event[1]
        recent = heard is not None and now - heard < STALL
        assert stream.full(now) == (recent and stream.sent - stream.drawn >= WINDOW)
        if event[0] == "send" and not stream.full(now):
            numbers.append(stream.number())
            assert not recent or stream.sent - stream.drawn <= WINDOW
        elif event[0] == "ack":
            drawn = max(stream.drawn, min(stream.sent - event[2], stream.sent))
            stream.acknowledge(stream.sent - event[2], now=now)
            heard = now
            assert stream.drawn == drawn
    assert numbers == list(range(1, len(numbers) + 1))


def test_acknowledgements_from_another_thread_are_heard():
    """JupyterLab delivers the page's messages on a subshell thread while the main thread
    numbers what it sends."""
    stream = Stream()
    workers = [threading.Thread(target=lambda: [stream.number() for _ in range(500)])]
    workers += [threading.Thread(target=lambda: [stream.acknowledge(n) for n in range(500)])]
    for worker in workers:
        worker.start()
    for worker in workers:
        worker.join()
    assert stream.sent == 500 and stream.drawn <= 499


def test_acknowledgements_are_numbered_messages_and_anything_else_is_not_one():
    sent: list[dict] = []

    class Widget:
        send = staticmethod(sent.append)

    acknowledge(Widget(), 7)
    assert sent == [{"drawn": 7}] and acknowledged(sent[0]) == 7
    for message in (None, 7, "drawn", {}, {"drawn": "7"}, {"drawn": True}, {"drawn": 7.0},
                    {"value": 7}):
        assert acknowledged(message) is None, message


def test_the_page_side_speaks_the_same_protocol():
    """flow.js, which the slider and the live view use, has the same window and stall."""
    assert f"export const WINDOW = {WINDOW};" in JS
    assert f"export const STALL_MS = {round(STALL * 1000)};" in JS
    assert "export function sender(" in JS and "export function acknowledger(" in JS
