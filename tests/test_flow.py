"""The flow-control protocol's kernel side (qanim.viz.flow): a sender that the page
acknowledges. Its users are tested with it: the slider (tests/test_slider.py), the live view
(tests/test_live_scene.py), the player (tests/test_keyframes.py), and the page's side in the
browser tests (tests/test_browser_live.py, tests/test_browser_player.py)."""

from __future__ import annotations

import asyncio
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


class Sender:
    """A kernel-side sender as the live view is: offers its latest state, holds it when told,
    and sends it when released."""

    def __init__(self) -> None:
        self.stream = Stream(release=self.release)
        self.now = 0.0
        self.releases = 0
        self.sent: list[int] = []  # the numbers sent

    def offer(self) -> bool:
        if self.stream.hold(self.now):
            return False
        self.sent.append(self.stream.number())
        return True

    def release(self) -> None:
        self.releases += 1
        assert self.offer(), "released into a full stream"


@given(EVENTS)
def test_a_sender_holds_only_while_window_are_unacknowledged_and_sends_a_held_one_with_room(
    events,
):
    """Over random sends and acknowledgements (late, repeated, of older messages): a sender
    holds a message exactly when WINDOW are unacknowledged and an acknowledgement came within
    STALL seconds (so never before the first one, nor after STALL seconds of silence); a held
    message goes as soon as an acknowledgement makes room, and only then; the numbers count
    up by one."""
    sender = Sender()
    stream, heard = sender.stream, None
    for event in events:
        sender.now += event[1]
        if event[0] == "send":
            unacknowledged = stream.sent - stream.drawn
            recent = heard is not None and sender.now - heard < STALL
            held = recent and unacknowledged >= WINDOW
            assert sender.offer() == (not held) and stream.waiting == held
        elif stream.sent:
            waiting, releases, sent = stream.waiting, sender.releases, stream.sent
            number = sent - event[2]  # the last message, or an older one
            drawn = max(stream.drawn, min(number, sent))
            stream.acknowledge(number, now=sender.now)
            heard = sender.now
            room = sent - drawn < WINDOW
            assert stream.drawn == drawn, "drawn never goes back"
            assert sender.releases - releases == (waiting and room)
            assert stream.waiting == (waiting and not room)
        assert 0 <= stream.drawn <= stream.sent
    assert sender.sent == list(range(1, len(sender.sent) + 1))


def test_an_acknowledgement_from_another_thread_releases_on_the_main_loop():
    """JupyterLab delivers the page's messages on a subshell thread; the held message is
    sent on the thread whose loop built the stream (VTK's actors are read there)."""

    async def scenario() -> tuple[list[str], str]:
        threads: list[str] = []
        stream = Stream(release=lambda: threads.append(threading.current_thread().name))
        stream.number(), stream.number()
        stream.acknowledge(0)  # heard from the page, which has drawn nothing yet
        assert stream.hold() and stream.waiting
        worker = threading.Thread(target=stream.acknowledge, args=(2,), name="subshell")
        worker.start()
        worker.join()
        await asyncio.sleep(0.05)
        return threads, threading.current_thread().name

    threads, main = asyncio.run(scenario())
    assert threads == [main]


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
