"""One flow-control protocol for everything that streams between the page and the kernel.

* The sender numbers its messages 1, 2, … (``"number"``); whoever draws them acknowledges
  the number of the last one drawn (``{"drawn": n}``). The kernel always acknowledges; the
  page acknowledges messages that ask (``"acknowledge": true``), as a sender that waits does.
* The sender keeps at most :data:`WINDOW` messages unacknowledged; a newer value meanwhile
  waits, replacing an older waiting one (the latest wins), and goes when an acknowledgement
  makes room.
* After :data:`STALL` seconds without an acknowledgement the sender stops waiting (a hidden
  page, a closed view, a frontend that does not answer): a stream never stops for good.

The slider and the player use it. A :class:`~qanim.viz.slider.Slider` streams values from
the page (``flow.js``'s ``sender``) and its :class:`~qanim.viz.explorer.Explorer`
acknowledges each value it drew (:func:`acknowledge`). A
:class:`~qanim.viz.live_scene.LiveScene` numbers the updates it sends to the page
(:class:`Stream`), which acknowledges each one it drew (``flow.js``'s ``acknowledger``); a
:class:`~qanim.viz.player.Playback` sends no frame while that stream is :meth:`Stream.full`
(the frames due meanwhile are skipped), so a slower page shows fewer, current frames; its
updates ask for acknowledgements while it plays. Other updates of a live view are neither
held nor acknowledged (a message to the kernel per picture costs kernel and server CPU): a
drag is paced by its slider's stream, and the page draws the latest update it has received.

Two in flight, not one: the drawer then has the next value in hand when it finishes a
drawing, instead of idling for a round trip, and is never more than two drawings behind
(``benchmarks/bench_browser.py``).
"""

from __future__ import annotations

import threading
import time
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
    it numbers the messages and hears the acknowledgements; a sender that can skip a message
    (the player's next frame) skips it while the stream is :meth:`full`.

    Examples
    --------
    >>> stream = Stream()
    >>> stream.number(), stream.number(), stream.full()
    (1, 2, False)
    >>> stream.acknowledge(1, now=0.0)
    >>> stream.full(now=0.5), stream.number(), stream.full(now=0.5), stream.full(now=1.5)
    (False, 3, True, False)
    """

    def __init__(self) -> None:
        self.sent = 0
        """The number of the last message sent."""
        self.drawn = 0
        """The number of the last message the page acknowledged."""
        self.asking = False
        """Whether the messages ask the page for acknowledgements (a sender waits for them)."""
        self._heard: float | None = None
        self._lock = threading.Lock()  # acknowledgements may arrive on another thread

    def number(self) -> int:
        """The number of a message being sent."""
        with self._lock:
            self.sent += 1
            return self.sent

    def full(self, now: float | None = None) -> bool:
        """Whether :data:`WINDOW` messages wait for an acknowledgement, one heard within
        :data:`STALL` seconds (before any, the page is not known to answer)."""
        now = time.monotonic() if now is None else now
        with self._lock:
            heard = self._heard is not None and now - self._heard < STALL
            return heard and self.sent - self.drawn >= WINDOW

    def acknowledge(self, number: int, now: float | None = None) -> None:
        """The page has drawn the messages up to ``number`` (called on any thread)."""
        with self._lock:
            self.drawn = max(self.drawn, min(number, self.sent))
            self._heard = time.monotonic() if now is None else now
