"""The registry of lecture figures: every figure a chapter shows that is worth a slide.

A figure is a function that takes no required argument and returns what to draw: a
matplotlib figure (2D or 3D axes), a :class:`~qanim.viz.scene.Scene`, or a chapter's view
object that holds one of those (``.scene`` or ``.figure``). The chapter calls the same
function with its own data, so the notebook and the lecture never drift apart.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

from qanim.notebooks import chapter_modules

__all__ = [
    "CHAPTER_MODULES",
    "FORMATS",
    "MAX_DPI",
    "MAX_PIXELS",
    "MAX_SIDE",
    "REGISTRY",
    "STYLES",
    "Entry",
    "check_size",
    "register",
    "select",
]

CHAPTER_MODULES = tuple(chapter_modules("qanim.figures").values())
"""The modules that register figures, ``qanim.figures.chNN`` (one per chapter, found by
name), imported on the first :func:`select` (they load matplotlib and pyvista, which the
rest of the command line does not need)."""

FORMATS = ("png", "svg", "pdf")
STYLES: dict[str, dict[str, Any]] = {
    "book": {},
    # for projectors: big type, thick lines, large markers
    "slides": {
        "font.size": 16,
        "axes.titlesize": 18,
        "axes.labelsize": 16,
        "legend.fontsize": 14,
        "xtick.labelsize": 14,
        "ytick.labelsize": 14,
        "lines.linewidth": 3.0,
        "lines.markersize": 9,
        "axes.linewidth": 1.5,
    },
}
"""Matplotlib settings per ``--style``."""

MAX_DPI = 600  # the widest figure, 12 in, is then 7200 pixels
MAX_SIDE = 8192  # pixels a side (VTK renders 8192 × 4096 off screen; 40000 aborts)
MAX_PIXELS = 8192 * 4096  # pixels in all: 100 MB of RGB


def check_size(dpi: int, size: tuple[int, int] | None, what: str = "size") -> None:
    """ValueError unless ``dpi`` is an integer from 1 to :data:`MAX_DPI` and ``size`` (if
    given) is ``(width, height)`` pixels, each from 1 to :data:`MAX_SIDE`, at most
    :data:`MAX_PIXELS` in all; ``what`` names the size in the message."""
    if isinstance(dpi, bool) or not isinstance(dpi, int | np.integer) or not 1 <= dpi <= MAX_DPI:
        raise ValueError(f"expected dpi to be an integer from 1 to {MAX_DPI}, got {dpi!r}")
    if size is None:
        return
    if len(size) != 2 or not all(1 <= side <= MAX_SIDE for side in size):
        raise ValueError(f"expected {what} from 1 to {MAX_SIDE} pixels a side, got {size}")
    if size[0] * size[1] > MAX_PIXELS:
        raise ValueError(
            f"expected {what} of at most {MAX_PIXELS:,} pixels ({MAX_SIDE} × "
            f"{MAX_PIXELS // MAX_SIDE}), got {size[0]} × {size[1]} = {size[0] * size[1]:,}"
        )


Maker = TypeVar("Maker", bound=Callable[..., Any])


@dataclass(frozen=True)
class Entry:
    """One registered figure: its file name, its chapter, its caption and its function."""

    name: str
    chapter: int
    caption: str
    make: Callable[[], Any]


REGISTRY: dict[str, Entry] = {}


def register(name: str, chapter: int, caption: str) -> Callable[[Maker], Maker]:
    """Decorator: add the function to :data:`REGISTRY` under ``name`` (unique) and return it."""

    def add(make: Maker) -> Maker:
        if name in REGISTRY:
            raise ValueError(f"figure {name!r} is registered twice")
        REGISTRY[name] = Entry(name, chapter, caption, make)
        return make

    return add


def select(chapters: Iterable[int] = (), names: Iterable[str] = ()) -> list[Entry]:
    """The figures of ``chapters`` and the figures called ``names`` (all if both are empty),
    in chapter order.

    Raises
    ------
    ValueError
        For a name or a chapter with no registered figure, naming the ones there are.
    """
    for module in CHAPTER_MODULES:
        importlib.import_module(module)
    chapters, names = list(chapters), list(names)
    unknown = [n for n in names if n not in REGISTRY]
    if unknown:
        raise ValueError(
            f"unknown figure {', '.join(map(repr, unknown))}: see --list for the names"
        )
    known = sorted({e.chapter for e in REGISTRY.values()})
    missing = [c for c in chapters if c not in known]
    if missing:
        raise ValueError(
            f"no figures for chapter {', '.join(map(str, missing))}: "
            f"expected one of {', '.join(map(str, known))}"
        )
    everything = not chapters and not names
    chosen = [
        e for e in REGISTRY.values() if everything or e.chapter in chapters or e.name in names
    ]
    return sorted(chosen, key=lambda e: e.chapter)
