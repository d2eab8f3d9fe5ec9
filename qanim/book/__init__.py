"""The book's tooling: what turns the chapters into lecture figures, a website, handouts and
animations.

- :mod:`~qanim.book.registry`: the lecture figures that each chapter's module
  ``qanim.figures.chNN`` registers (the modules found by name), picked by chapter or name;
- :mod:`~qanim.book.rendering`: writing them as PNG, SVG or PDF with an index
  (``python -m qanim figures``);
- :mod:`~qanim.book.site`: the book as an offline website (``python -m qanim book``);
- :mod:`~qanim.book.handout`: student and instructor notebooks (``python -m qanim handout``);
- :mod:`~qanim.book.animations`: GIF and MP4 animations (``python -m qanim animation``).

>>> from qanim.book import select
>>> [entry.chapter for entry in select(names=["quaternion-rotation"])]
[4]
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from qanim.book.handout import write_handouts
from qanim.book.registry import FORMATS, REGISTRY, STYLES, Entry, register, select
from qanim.book.site import ChapterError, build

__all__ = [
    "FORMATS",
    "REGISTRY",
    "STYLES",
    "ChapterError",
    "Entry",
    "build",
    "register",
    "render",
    "select",
    "write_handouts",
]


def render(
    entries: Sequence[Entry], out_dir: str | Path, formats: Sequence[str] = ("png",), **options
) -> list[Path]:
    """Write ``entries`` into ``out_dir`` with an index (:func:`qanim.book.rendering.render`;
    imported here on first use: it loads matplotlib and pyvista)."""
    from qanim.book import rendering

    return rendering.render(entries, out_dir, formats, **options)
