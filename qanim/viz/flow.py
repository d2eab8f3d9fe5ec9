"""One flow-control protocol for everything that streams between the page and the kernel.

* The sender numbers its messages 1, 2, … (``"number"``); whoever draws them acknowledges
  the number of the last one drawn (``{"drawn": n}``).
* The sender keeps at most :data:`WINDOW` messages unacknowledged; a newer value meanwhile
  waits, replacing an older waiting one (the latest wins), and goes when an acknowledgement
  makes room.
* After :data:`STALL` seconds without an acknowledgement the sender stops waiting (a hidden
  page, a closed view, a frontend that does not answer): a stream never stops for good.

Two streams use it. A :class:`~qanim.viz.slider.Slider` streams values from the page
(``flow.js``'s ``sender``) and its :class:`~qanim.viz.explorer.Explorer` acknowledges each
value it drew (:func:`acknowledge`). A :class:`~qanim.viz.live_scene.LiveScene` streams
updates to the page (:class:`Stream`), which acknowledges each it drew (``flow.js``'s
``acknowledger``); a :class:`~qanim.viz.player.Playback` sends no frame while its view's
stream is full, so a slower page shows fewer, current frames instead of a backlog.

Two in flight, not one: the drawer then has the next value in hand when it finishes a
drawing, instead of idling for a round trip, and is never more than two drawings behind
(``benchmarks/bench_browser.py``).
"""

from __future__ import annotations

import asyncio
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

__all__ = ["JS", "STALL", "WINDOW", "Stream", "acknowledge", "acknowledged"]

WINDOW = 2
"""Messages a sender keeps unacknowledged at most."""
STALL = 1.0
"""Seconds without an acknowledgement after which a sender stops waiting for one."""
JS = (Path(__file__).parent / "flow.js").read_text(encoding="utf-8")
"""The page's side (an ES module: ``sender`` and ``acknowledger``)."""


def acknowledge(widget: Any, number: int) -> None:
    """Tell the page that ``widget`` has drawn its messages up to ``number``."""
    widget.send({"drawn": number})


def acknowledged(content: Any) -> int | None:
    """The number an acknowledgement message names, or ``None`` if it is not one."""
    number = content.get("drawn") if isinstance(content, dict) else None
    return number if isinstance(number, int) and not isinstance(number, bool) else None


class Stream:
    """The kernel's side of a stream it sends to the page (the module docstring's protocol):
    it says when to hold a message, numbers those sent and hears the acknowledgements.

    Parameters
    ----------
    release
        Called on the kernel's main thread (captured when the stream is built, in a cell)
        when an acknowledgement, which may arrive on another thread, makes room for a held
        message: it sends the latest state (asking :meth:`hold` again).

    Examples
    --------
    >>> stream = Stream(release=lambda: None)
    >>> stream.number(), stream.number()
    (1, 2)
    >>> stream.acknowledge(1, now=0.0)
    >>> stream.hold(now=0.5), stream.number(), stream.hold(now=0.5), stream.waiting
    (False, 3, True, True)
    """

    def __init__(self, release: Callable[[], Any]) -> None:
        self._release = release
        self.sent = 0
        """The number of the last message sent."""
        self.drawn = 0
        """The number of the last message the page acknowledged."""
        self.waiting = False
        """Whether a message is held until an acknowledgement makes room."""
        self._heard: float | None = None
        self._lock = threading.Lock()
        try:
            self._loop: asyncio.AbstractEventLoop | None = asyncio.get_running_loop()
        except RuntimeError:
            self._loop = None

    def full(self, now: float | None = None) -> bool:
        """Whether :data:`WINDOW` messages wait for an acknowledgement, one heard within
        :data:`STALL` seconds (before any, the page is not known to answer)."""
        now = time.monotonic() if now is None else now
        heard = self._heard is not None and now - self._heard < STALL
        return heard and self.sent - self.drawn >= WINDOW

    def hold(self, now: float | None = None) -> bool:
        """Whether to hold the next message (the stream is :meth:`full`): it is then
        :attr:`waiting`, and ``release`` sends it once there is room."""
        with self._lock:
            self.waiting = self.full(now)
            return self.waiting

    def number(self) -> int:
        """The number of a message being sent (with the latest state: none waits now)."""
        with self._lock:
            self.waiting = False
            self.sent += 1
            return self.sent

    def acknowledge(self, number: int, now: float | None = None) -> None:
        """The page has drawn the messages up to ``number`` (on any thread): a held message
        is released, on the main thread."""
        with self._lock:
            self.drawn = max(self.drawn, min(number, self.sent))
            self._heard = time.monotonic() if now is None else now
            release = self.waiting and self.sent - self.drawn < WINDOW
            self.waiting = self.waiting and not release
        if not release:
            return
        if self._loop is not None and self._loop.is_running():
            self._loop.call_soon_threadsafe(self._release)
        else:
            self._release()
