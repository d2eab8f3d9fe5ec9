"""What a widget's page does, played in the kernel: the widgets it shows and the custom
messages its JavaScript sends (``model.send``), delivered as ipywidgets delivers them."""

from __future__ import annotations

import logging
from collections.abc import Iterator, Sequence

import ipywidgets as widgets
from traitlets.log import get_logger


def all_widgets(widget: widgets.Widget) -> Iterator[widgets.Widget]:
    """``widget`` and every widget inside it (a box's children, depth first)."""
    yield widget
    for child in getattr(widget, "children", ()):
        yield from all_widgets(child)


def shown_text(widget: widgets.Widget) -> str:
    """The text of every HTML widget shown in ``widget``, one per line."""
    texts = (w for w in all_widgets(widget) if isinstance(w, widgets.HTML | widgets.HTMLMath))
    return "\n".join(w.value for w in texts)


class _Raised(logging.Handler):
    """Keeps the exceptions ipywidgets logs from a widget's message handlers."""

    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.errors: list[BaseException] = []

    def emit(self, record: logging.LogRecord) -> None:
        if record.exc_info and record.exc_info[1] is not None:
            self.errors.append(record.exc_info[1])


def from_page(widget: widgets.Widget, content: object, buffers: Sequence[bytes] = ()) -> None:
    """A custom message from ``widget``'s page, through its comm: the widget's own handlers
    (registered with ``on_msg``) receive it, and what one raises is raised here (outside a
    kernel, ipywidgets only logs it)."""
    raised, log = _Raised(), get_logger()
    log.addHandler(raised)
    try:
        widget.comm.handle_msg(
            {"content": {"data": {"method": "custom", "content": content}},
             "buffers": list(buffers)}
        )
    finally:
        log.removeHandler(raised)
    if raised.errors:
        raise raised.errors[0]
