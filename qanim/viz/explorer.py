"""The explorer: ipywidgets controls → one update function → views that redraw.

Every interactive figure of the book is an :class:`Explorer`. A chapter cell gives it

* ``controls``: named widgets (sliders, dropdowns), whose values are passed by name,
* ``update``: a function of those values that changes the figures and returns the text
  shown in text views, and
* ``views``: named views (a matplotlib figure, an HTML readout, …) that redraw after it.

Updates always run on the kernel's main thread. JupyterLab 4 runs widget callbacks after
the first one on a *subshell thread*, where VTK's offscreen renderer produces pixel noise;
the explorer captures the main thread's event loop when it is built and hands every redraw
back to it. Bursts of slider events collapse into one redraw of the latest values, so
dragging stays smooth even when an update takes longer than the events arrive. The book's
sliders (:mod:`qanim.viz.slider`) stream their values; after each redraw the explorer tells
them which value it drew, so that at most two wait in the kernel. A 3D view's redraw sends
only what moved (:mod:`qanim.viz.live_scene`): the page draws it.

Without a live frontend (nbval, nbconvert, a static HTML book) the explorer's output also
carries a static HTML rendering of its views, which is what such readers show.
"""

from __future__ import annotations

import asyncio
import base64
import html
import io
import threading
from collections.abc import Callable, Mapping, Sequence
from typing import Any, Protocol, runtime_checkable

import ipywidgets as widgets

from qanim.viz.slider import Slider

__all__ = ["PANEL_BASIS", "SETTLE_SECONDS", "VIEW_BASIS", "Explorer", "FigureView",
           "SettledText", "TextView", "View", "angle_slider", "arrange", "image_html", "wrapping"]

SETTLE_SECONDS = 0.15
"""How long after the last slider event a :class:`SettledText` readout gets its costly part."""


def angle_slider(
    description: str,
    value: float = 0.0,
    low: float = -180.0,
    high: float = 180.0,
    step: float = 1.0,
) -> Slider:
    """A slider for an angle in degrees (the library works in radians: convert in ``update``);
    a streaming :class:`qanim.viz.slider.Slider`."""
    return Slider(value, low, high, step, description, ".0f")


@runtime_checkable
class View(Protocol):
    """What an :class:`Explorer` needs of a view (:class:`FigureView`, :class:`TextView`,
    :class:`qanim.viz.scene.SceneView`, or any class with these members)."""

    widget: widgets.DOMWidget
    """The widget shown in the explorer."""

    def refresh(self, content: Any = None) -> None:
        """Show the state after an update; ``content`` is what ``update`` returned for it."""

    def static_html(self) -> str:
        """The current picture or text as HTML, for readers without a kernel."""


class FigureView:
    """A matplotlib figure shown as an image, re-rendered after each update.

    An image in an ``ipywidgets.Image`` updates without flicker in every frontend and needs
    no interactive matplotlib backend. A full redraw of a figure (text, ticks, the
    constrained layout) costs 100–300 ms on a 2-core machine; so with ``animated`` artists
    (the only ones the update function changes, in place) the rest of the figure is drawn
    once and kept as a background, and a refresh draws only the animated artists on it, in
    their order (blitting: a few ms); the background is redrawn when the figure's size or
    layout changes. Frames are JPEG (quality 90, no chroma subsampling: about 6 ms to encode,
    where a PNG takes about 25 ms).
    """

    def __init__(self, figure: Any, dpi: float = 100, animated: Sequence[Any] = ()) -> None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        self.figure = figure
        self.figure.set_dpi(dpi)
        self.dpi = dpi
        self.canvas = FigureCanvasAgg(figure)  # the figure draws here, whatever the backend
        self.animated: list[Any] = []
        self._background: Any = None
        self.animate(animated)
        width = round(figure.get_figwidth() * dpi)  # shrinks with the notebook, never grows
        self.widget = widgets.Image(
            format="jpeg", layout=widgets.Layout(max_width=f"min(100%, {width}px)")
        )

    def animate(self, artists: Sequence[Any]) -> None:
        """Make ``artists`` the animated ones (drawn on every refresh, on the background)."""
        self.animated = list(artists)
        self._background = None

    def draw(self) -> Any:
        """Draw the figure and return its pixels ``(height, width, 4)``, RGBA: in full, or
        (with animated artists) the animated artists on the cached background."""
        import numpy as np

        if not self.animated:
            self.canvas.draw()
        elif self._background is None or self._background[0] != self._layout():
            shown = [artist for artist in self.animated if artist.get_visible()]
            for artist in shown:  # hidden, not set_animated: savefig still draws them all
                artist.set_visible(False)
            try:
                self.canvas.draw()  # the background, laid out
            finally:
                for artist in shown:
                    artist.set_visible(True)
            self._background = (self._layout(), self.canvas.copy_from_bbox(self.figure.bbox))
        else:
            self.canvas.restore_region(self._background[1])
        for artist in self.animated:
            self.figure.draw_artist(artist)
        return np.asarray(self.canvas.buffer_rgba())

    def _layout(self) -> tuple:
        """The canvas size and the axes' places: the background is drawn again if they
        change (e.g. ``savefig`` ran the layout engine again)."""
        places = tuple(tuple(ax.get_position().bounds) for ax in self.figure.axes)
        return self.canvas.get_width_height(), places

    def png(self) -> bytes:
        """The figure as PNG bytes."""
        return self._encode(self.draw(), "png")

    def refresh(self, content: Any = None) -> None:
        """Re-render the figure (``content`` is unused: the update function drew already)."""
        self.widget.value = self._encode(self.draw(), "jpeg")

    @staticmethod
    def _encode(pixels: Any, kind: str) -> bytes:
        from PIL import Image

        buffer = io.BytesIO()
        image = Image.fromarray(pixels[..., :3])
        if kind == "jpeg":
            image.save(buffer, format="jpeg", quality=90, subsampling=0)
        else:
            image.save(buffer, format="png", compress_level=1)
        return buffer.getvalue()

    def static_html(self) -> str:
        """An ``<img>`` of the current figure (a PNG: lossless, for static pages)."""
        return image_html(self.png(), "image/png")


class SettledText:
    """A readout whose costly part is computed only once the sliders rest.

    ``moving`` is shown while a slider moves; ``text()`` — computed at most once, when no
    slider event has come for :data:`SETTLE_SECONDS` (at once without a running event loop)
    — gives the whole text. A readout that costs more than a frame (a brute-force search)
    then does not slow the drag down.
    """

    def __init__(self, moving: str, settled: Callable[[], str]) -> None:
        self.moving = moving
        self._settled = settled
        self._text: str | None = None

    def text(self) -> str:
        """The whole text (computed on the first call)."""
        if self._text is None:
            self._text = self._settled()
        return self._text

    def __str__(self) -> str:
        return self.text()


class TextView:
    """A live readout in HTML, e.g. of quaternion components (:mod:`qanim.viz.readouts`).

    ``math=True``: an ``HTMLMath`` widget, with LaTeX between ``$...$``; MathJax then
    re-typesets it on every change (8–35 ms in the browser per frame of a drag), so readouts
    that change per frame are plain HTML and Unicode. A :class:`SettledText` shows its
    ``moving`` text until the explorer gives its whole text.
    """

    def __init__(self, math: bool = False) -> None:
        self.widget = widgets.HTMLMath() if math else widgets.HTML()

    def refresh(self, content: Any = None) -> None:
        """Show ``content`` (a string of HTML, or a :class:`SettledText`) if given."""
        if isinstance(content, SettledText):
            self.widget.value = content.moving
        elif content is not None:
            self.widget.value = str(content)

    def static_html(self) -> str:
        """The current text."""
        return f"<div>{self.widget.value}</div>"


class Explorer:
    """Controls bound to an update function and the views it redraws.

    Parameters
    ----------
    controls
        Named widgets; ``update`` receives their values as keyword arguments.
    update
        ``update(**values)`` changes the figures and may return a mapping from view names to
        content (the text of a :class:`TextView`).
    views
        Named views, laid out beside the controls.
    title
        Optional heading shown above the explorer.
    extras
        Widgets shown with the controls but not passed to ``update``, e.g. an
        ``ipywidgets.Play`` linked to a slider (which is then the control).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> line, = ax.plot([0, 1], [0, 0])
    >>> def update(slope):
    ...     line.set_ydata([0, slope])
    ...     return {"readout": f"slope = {slope:.1f}"}
    >>> explorer = Explorer({"slope": Slider(0, -1, 1, 0.1)}, update,
    ...                     {"figure": FigureView(fig), "readout": TextView()})
    """

    def __init__(
        self,
        controls: Mapping[str, widgets.ValueWidget],
        update: Callable[..., Mapping[str, Any] | None],
        views: Mapping[str, View],
        title: str = "",
        extras: Sequence[widgets.Widget] = (),
    ) -> None:
        self.controls = dict(controls)
        self.views = dict(views)
        self._update = update
        self._loop = _main_loop()
        self._pending = threading.Lock()
        self._settle: asyncio.TimerHandle | None = None
        self._settled: dict[str, SettledText] = {}
        self.redraw()
        for control in self.controls.values():
            control.observe(self._on_change, names="value")
            if isinstance(control, Slider):
                control.acknowledge_on_receipt = False  # acknowledged once drawn
        texts = [v.widget for v in self.views.values() if isinstance(v, TextView)]
        figures = [v.widget for v in self.views.values() if not isinstance(v, TextView)]
        self.error_line = widgets.HTML()
        """Where a failed update is reported (a layout that shows the panel shows it too)."""
        self.panel = widgets.VBox([*extras, *self.controls.values(), *texts, self.error_line])
        """The controls and readouts (shown under or beside the views: :func:`arrange`)."""
        header = [widgets.HTML(f"<b>{html.escape(title)}</b>")] if title else []
        self.widget = widgets.VBox([*header, arrange(figures, self.panel)])

    def values(self) -> dict[str, Any]:
        """The current value of every control, by name."""
        return {name: control.value for name, control in self.controls.items()}

    def redraw(self, settle: bool = True) -> None:
        """Run the update function on the current values and refresh every view.

        ``settle``: give :class:`SettledText` readouts their whole text now (else
        :meth:`_run_pending` does, once the sliders rest).
        """
        content = self._update(**self.values()) or {}
        for name, view in self.views.items():
            view.refresh(content.get(name))
        self._settled = {n: c for n, c in content.items() if isinstance(c, SettledText)}
        if settle:
            self._finish()

    def _finish(self) -> None:
        self._settle = None
        for name, text in self._settled.items():
            self.views[name].refresh(text.text())

    def _on_change(self, change: Any) -> None:
        # Called on whichever thread the frontend's message arrived on. Schedule one redraw
        # on the main thread; events arriving before it runs are covered by it.
        if not self._pending.acquire(blocking=False):
            return
        if self._loop is None or not self._loop.is_running():
            self._run_pending()
        else:
            self._loop.call_soon_threadsafe(self._run_pending)

    def _run_pending(self) -> None:
        self._pending.release()  # later events schedule a new redraw; this one reads values now
        looping = self._loop is not None and self._loop.is_running()  # more events may follow
        if self._settle is not None:
            self._settle.cancel()
            self._settle = None
        sliders = [c for c in self.controls.values() if isinstance(c, Slider)]
        numbers = [slider.received for slider in sliders]  # the values this redraw reads
        try:
            self.redraw(settle=not looping)
        except Exception as error:  # shown in the explorer: a callback's traceback is invisible
            message = f"the update failed for {self.values()}: {type(error).__name__}: {error}"
            self.error_line.value = f"<span style='color:#b3261e'>⚠ {html.escape(message)}</span>"
            return
        finally:
            for slider, number in zip(sliders, numbers):
                slider.acknowledge(number)  # the browser may send the next value
        self.error_line.value = ""
        if looping and self._settled:
            self._settle = self._loop.call_later(SETTLE_SECONDS, self._finish)

    def _repr_mimebundle_(self, **kwargs: Any) -> dict[str, Any]:
        bundle = self.widget._repr_mimebundle_(**kwargs)
        bundle["text/html"] = self.static_html()
        bundle["text/plain"] = f"Explorer({', '.join(self.controls)}): run in Jupyter to interact"
        return bundle

    def static_html(self) -> str:
        """The views as static HTML, for readers without a live kernel."""
        parts = [view.static_html() for view in self.views.values()]
        settings = ", ".join(f"{name} = {_format(value)}" for name, value in self.values().items())
        note = f"<p><i>Static view at {html.escape(settings)}; run the notebook to explore.</i></p>"
        return "".join(parts) + note


VIEW_BASIS = 300
"""The narrowest a view is drawn beside another (px): views sit side by side where each gets
this much, and share the row equally (up to their own size); else they stack."""
PANEL_BASIS = 320
"""The controls' column (px): beside the views (at their own size) where this much is left,
else under them."""


def arrange(views: Sequence[widgets.Widget], panel: widgets.Box) -> widgets.Box:
    """The book's layout rule for an explorer: ``views`` in a row that wraps, ``panel`` (the
    controls and readouts) beside them when there is room, else under them.

    Everything is flex boxes that wrap, with no fixed width: in a 1024-px window (a notebook
    about 575 px wide) the views stack, as wide as the notebook, and the controls come
    underneath; views side by side have the same basis and grow alike, so they share one
    size. Views shrink (keeping their aspect) but never grow past their own size (each view
    caps its widget's ``max_width``). Sliders fill the panel, so their tracks line up.
    """
    for view in views:
        view.layout.flex = "1 1 0px"
        view.layout.min_width = f"min({VIEW_BASIS}px, 100%)"
        view.layout.margin = "0 8px 8px 0"
    for child in panel.children:
        child.layout.max_width = "100%"
    shown = widgets.Box(list(views), layout=wrapping("0 1 auto"))  # as wide as the views
    panel.layout.flex = f"1 1 {PANEL_BASIS}px"
    panel.layout.min_width = f"min({PANEL_BASIS}px, 100%)"
    return widgets.Box([shown, panel] if views else [panel], layout=wrapping("1 1 auto"))


def wrapping(flex: str = "0 1 auto") -> widgets.Layout:
    """A row that wraps onto more lines when its items do not fit (and may shrink to 0)."""
    return widgets.Layout(display="flex", flex_flow="row wrap", align_items="flex-start",
                          flex=flex, min_width="0", max_width="100%")


def image_html(data: bytes, mime: str) -> str:
    """An ``<img>`` element with the image embedded (works in any static HTML reader)."""
    return f'<img src="data:{mime};base64,{base64.b64encode(data).decode()}" alt="view"/>'


def _format(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def _main_loop() -> asyncio.AbstractEventLoop | None:
    """The event loop of the calling (main) thread, if one is running (it is in a kernel)."""
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None
