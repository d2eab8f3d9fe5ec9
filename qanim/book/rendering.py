"""Writing registered figures to files (``python -m qanim figures``), with an index.

Matplotlib figures are saved as vectors (SVG, PDF) or PNG; pyvista scenes are rendered to a
PNG, which an SVG or PDF embeds. Files are deterministic: no dates in SVG/PDF metadata, a
fixed SVG hash salt, and every figure drawn from fixed data or a seeded generator.
"""

from __future__ import annotations

import html
import io
import sys
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from qanim.book.registry import FORMATS, STYLES, Entry, check_size
from qanim.viz.scene import Scene

__all__ = ["drawable", "render", "render_one", "write_index"]

_METADATA = {"svg": {"Date": None}, "pdf": {"CreationDate": None, "ModDate": None}, "png": {}}


def drawable(thing: Any) -> Figure | Scene:
    """The matplotlib figure or scene a figure function returned (or its view holds)."""
    for candidate in (thing, getattr(thing, "scene", None), getattr(thing, "figure", None)):
        if isinstance(candidate, (Figure, Scene)):
            return candidate
    raise TypeError(f"expected a matplotlib Figure or a Scene, got {type(thing).__name__}")


def _scene_png(scene: Scene, size: tuple[int, int] | None) -> np.ndarray:
    if size is not None:
        scene.plotter.window_size = list(size)
    image = scene.image()
    scene.close()
    return image


def _embedded(image: np.ndarray, dpi: int) -> Figure:
    """A figure exactly the size of ``image`` showing it: how a scene goes into SVG or PDF."""
    height, width = image.shape[:2]
    fig = Figure(figsize=(width / dpi, height / dpi))
    ax = fig.add_axes((0, 0, 1, 1))
    ax.imshow(image, interpolation="none")
    ax.set_axis_off()
    return fig


def _save(fig: Figure, path: Path, dpi: int) -> None:
    width, height = (fig.get_size_inches() * dpi).round().astype(int)
    check_size(dpi, (width, height), f"{path.name} at {dpi} dpi")
    fmt = path.suffix[1:]
    fig.savefig(path, dpi=dpi, metadata=_METADATA[fmt])


def render_one(
    entry: Entry,
    out: Path,
    formats: Sequence[str],
    dpi: int = 110,
    size: tuple[int, int] | None = None,
    style: str = "book",
) -> list[Path]:
    """Draw ``entry`` in ``style`` and write ``out/NAME.FMT`` for each format; return the paths.

    ``size`` is in pixels ``(width, height)``; a matplotlib figure gets ``size / dpi`` inches.
    """
    with matplotlib.rc_context({"svg.hashsalt": "qanim", **STYLES[style]}):
        shown = drawable(entry.make())
        paths = [out / f"{entry.name}.{fmt}" for fmt in formats]
        if isinstance(shown, Scene):
            from PIL import Image

            image = _scene_png(shown, size)
            for path in paths:
                if path.suffix == ".png":
                    Image.fromarray(image).save(path)
                else:
                    _save(_embedded(image, dpi), path, dpi)
        else:
            if size is not None:
                shown.set_size_inches(size[0] / dpi, size[1] / dpi)
            for path in paths:
                _save(shown, path, dpi)
            plt.close(shown)
    return paths


def render(
    entries: Iterable[Entry],
    out_dir: str | Path,
    formats: Sequence[str] = ("png",),
    *,
    dpi: int = 110,
    size: tuple[int, int] | None = None,
    style: str = "book",
    progress: bool = True,
) -> list[Path]:
    """Write each figure of ``entries`` in each of ``formats`` into ``out_dir`` and an index
    (``index.md``, ``index.html``) of what was written; return the figure paths.

    Raises
    ------
    ValueError
        For a format not in :data:`FORMATS`, a style not in :data:`STYLES`, or a ``dpi`` or
        ``size`` past the limits of :func:`check_size`; a figure whose own size at ``dpi``
        is past them when it is saved.
    """
    from tqdm import tqdm

    bad = [f for f in formats if f not in FORMATS]
    if bad or not formats:
        raise ValueError(f"expected formats from {', '.join(FORMATS)}, got {list(formats)}")
    if style not in STYLES:
        raise ValueError(f"expected a style from {', '.join(STYLES)}, got {style!r}")
    check_size(dpi, size)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    entries = list(entries)
    written: dict[str, list[Path]] = {}
    bar = tqdm(entries, unit="figure", disable=not progress, file=sys.stderr)
    for entry in bar:
        bar.set_postfix_str(entry.name)
        written[entry.name] = render_one(entry, out, formats, dpi, size, style)
    write_index(entries, written, out)
    return [p for paths in written.values() for p in paths]


def write_index(entries: Sequence[Entry], written: dict[str, list[Path]], out: Path) -> None:
    """``index.md`` and ``index.html``: per chapter, each figure's caption and its files."""
    md, body = io.StringIO(), io.StringIO()
    md.write("# Lecture figures\n")
    chapter = None
    for entry in entries:
        files = [p.name for p in written[entry.name]]
        if entry.chapter != chapter:
            chapter = entry.chapter
            md.write(f"\n## Chapter {chapter:02d}\n\n")
            body.write(f"<h2>Chapter {chapter:02d}</h2>\n")
        links = ", ".join(f"[{f}]({f})" for f in files)
        md.write(f"- **{entry.name}**: {entry.caption} ({links})\n")
        shown = next((f for f in files if not f.endswith(".pdf")), None)
        picture = f'<img src="{html.escape(shown)}" alt="" loading="lazy">' if shown else ""
        anchors = " ".join(f'<a href="{html.escape(f)}">{html.escape(f)}</a>' for f in files)
        body.write(
            f"<figure>{picture}<figcaption><b>{html.escape(entry.name)}</b>: "
            f"{html.escape(entry.caption)} ({anchors})</figcaption></figure>\n"
        )
    (out / "index.md").write_text(md.getvalue(), encoding="utf-8")
    style = "img{max-width:48em;display:block}figure{margin:1.5em 0}body{font-family:sans-serif}"
    (out / "index.html").write_text(
        f'<!doctype html><html lang="en"><meta charset="utf-8"><title>Lecture figures</title>'
        f"<style>{style}</style><h1>Lecture figures</h1>\n{body.getvalue()}</html>\n",
        encoding="utf-8",
    )
