"""A slider that streams its values to the kernel while it moves.

An ipywidgets slider's frontend model has one value in flight: after sending a value it holds
the next one until the kernel reports ``idle`` for the first. During a drag that round trip,
not the drawing, set the pace of the book's explorers (``benchmarks/bench_browser.py
--null``: a slider that only swaps pre-encoded pictures showed 15–18 frames/s, while pictures
pushed by the kernel reached the page at 29/s). :class:`Slider` sends every value the
student moves it to at once, as a custom message; the kernel keeps the latest value and the
:class:`qanim.viz.explorer.Explorer` collapses a burst of them into one redraw of the latest.
So the frames come as fast as the kernel draws them: with ``TCP_NODELAY`` on the server
(:mod:`qanim.websocket`), drags went from 17–20 to 25–31 frames/s in nine chapters of ten
on a 2-core machine (``benchmarks/bench_browser.py``).

Its browser side (``slider.js``, an `anywidget <https://anywidget.dev>`_ module shipped
with the package: no network, no build step) is a range input with the ipywidgets layout:
description, track, readout. Keys (arrows, Page Up/Down, Home, End) step it like
ipywidgets' slider. ``value`` is not echoed back (``echo_update=False``): an echo would
arrive after newer values and pull the thumb back.

Streaming without a limit would build a backlog (a kernel that draws a picture in 35 ms, sent
30 values a second, would show the last one a second after the drag), so the values follow
:mod:`qanim.viz.flow`: numbered, at most two waiting in the kernel, the latest waiting in the
browser meanwhile; the kernel acknowledges the last value it has drawn (:meth:`Slider.acknowledge`).
"""

from __future__ import annotations

import math
import numbers
from pathlib import Path
from typing import Any

import anywidget
import numpy as np
import traitlets

from qanim.viz import flow

__all__ = ["IntSlider", "Slider"]

_HERE = Path(__file__).parent


class _BadNumber(traitlets.TraitError, ValueError):
    """A slider's number out of its range: a ``ValueError`` that traitlets rolls back."""


class _NotANumber(traitlets.TraitError, TypeError):
    """A slider's number that is not a real number: a ``TypeError`` traitlets rolls back."""


class _Real(traitlets.Float):
    """A float trait that takes any finite real number, NumPy's too (not a bool)."""

    kinds: tuple[type, ...] = (numbers.Real,)
    expected = "a real number"
    cast: type = float

    def validate(self, obj: Any, value: Any) -> Any:
        if isinstance(value, bool | np.bool_) or not isinstance(value, self.kinds):
            raise _NotANumber(f"a slider's {self.name} must be {self.expected}, got {value!r}")
        if not math.isfinite(value):
            raise _BadNumber(f"a slider's {self.name} must be finite, got {value!r}")
        return self.cast(value)


class _Integer(_Real):
    """An int trait that takes any integer, NumPy's too (not a bool)."""

    kinds = (numbers.Integral,)
    expected = "an integer"
    cast = int


class Slider(anywidget.AnyWidget):
    """A float slider whose values reach the kernel while it is dragged (module docstring).

    Parameters
    ----------
    value, min, max, step
        As for ``ipywidgets.FloatSlider``: finite real numbers (Python's or NumPy's, not
        bools), ``min ≤ max`` (equal: a slider held at one value, e.g. a one-frame clip),
        ``step > 0``; ``value`` is clamped to ``[min, max]``. Checked whenever they change:
        a bad number raises ``TypeError`` or ``ValueError`` and the slider keeps its old
        one. To move the range past its other end, set both at once in
        ``with slider.hold_trait_notifications():``.
    description
        The label shown before the track.
    readout_format
        How the readout shows the value: ``".Nf"`` (N decimals); otherwise as many decimals
        as ``step`` has.
    continuous_update
        While the pointer drags the thumb: send every value (True), or only the one where it
        lets go (False). Each key press is sent either way.
    **kwargs
        Passed to ``ipywidgets.DOMWidget`` (e.g. ``layout``).

    Examples
    --------
    >>> slider = Slider(30, -180, 180, description="angle °")
    >>> slider.value = 200.0
    >>> slider.value
    180.0
    """

    _esm = flow.JS + (_HERE / "slider.js").read_text(encoding="utf-8")  # uses flow's sender
    _css = (_HERE / "slider.css").read_text(encoding="utf-8")

    value = _Real(0.0).tag(sync=True, echo_update=False)
    min = _Real(0.0).tag(sync=True)
    max = _Real(100.0).tag(sync=True)
    step = _Real(1.0).tag(sync=True)
    description = traitlets.Unicode("").tag(sync=True)
    readout_format = traitlets.Unicode(".2f").tag(sync=True)
    continuous_update = traitlets.Bool(True).tag(sync=True)

    def __init__(
        self,
        value: float = 0.0,
        min: float = 0.0,
        max: float = 100.0,
        step: float = 1.0,
        description: str = "",
        readout_format: str = ".2f",
        continuous_update: bool = True,
        **kwargs: Any,
    ) -> None:
        super().__init__(min=min, max=max, step=step, description=description,
                         readout_format=readout_format, continuous_update=continuous_update,
                         **kwargs)
        self.value = value
        self.received = 0
        """The number of the last value the browser streamed (it numbers them 1, 2, …)."""
        self.acknowledge_on_receipt = True
        """Acknowledge each value when it arrives; an :class:`~qanim.viz.explorer.Explorer`
        turns this off and acknowledges once it has drawn (:meth:`acknowledge`)."""
        self.on_msg(self._receive)

    @traitlets.validate("value")
    def _clamp(self, proposal: Any) -> float:
        return type(proposal.value)(min(max(proposal.value, self.min), self.max))

    @traitlets.validate("min", "max")
    def _ordered(self, proposal: Any) -> float:
        low, high = (proposal.value, self.max) if proposal.trait.name == "min" else (
            self.min, proposal.value)
        if not low <= high:
            raise _BadNumber(
                f"a slider needs min ≤ max, got min={low!r}, max={high!r} (to move both, "
                "set them in `with slider.hold_trait_notifications():`)"
            )
        return proposal.value

    @traitlets.validate("step")
    def _positive(self, proposal: Any) -> float:
        if not proposal.value > 0:
            raise _BadNumber(f"a slider's step must be > 0, got {proposal.value!r}")
        return proposal.value

    @traitlets.observe("min", "max")
    def _keep_in_range(self, _change: Any) -> None:
        self.value = self.value  # validated again, so clamped to the new range

    def acknowledge(self, number: int) -> None:
        """Tell the browser that the values it numbered up to ``number`` are drawn
        (:mod:`qanim.viz.flow`: it then sends the newest value waiting there)."""
        flow.acknowledge(self, number)

    def _receive(self, _widget: Any, content: Any, _buffers: Any) -> None:
        """A value streamed by the browser: set as if the frontend had synced it."""
        if not isinstance(content, dict):
            return  # not a message of this widget's frontend
        value, number = content.get("value"), content.get("number")
        if isinstance(value, bool) or not isinstance(value, int | float):
            return
        if isinstance(number, int) and not isinstance(number, bool):
            self.received = number
        if math.isfinite(value):
            self.set_state({"value": self._number(value)})
        if self.acknowledge_on_receipt:
            self.acknowledge(self.received)

    @staticmethod
    def _number(value: float) -> float:
        return float(value)


class IntSlider(Slider):
    """An integer :class:`Slider` (``ipywidgets.IntSlider``'s counterpart): its numbers are
    integers, Python's or NumPy's.

    >>> IntSlider(3, 0, 10, description="frame").value
    3
    """

    value = _Integer(0).tag(sync=True, echo_update=False)
    min = _Integer(0).tag(sync=True)
    max = _Integer(100).tag(sync=True)
    step = _Integer(1).tag(sync=True)

    def __init__(self, value: int = 0, min: int = 0, max: int = 100,
                 step: int = 1, description: str = "", **kwargs: Any) -> None:
        super().__init__(value, min, max, step, description, readout_format="d", **kwargs)

    @staticmethod
    def _number(value: float) -> int:
        return round(value)
