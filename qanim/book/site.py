"""The book as an offline website (``python -m qanim book``): Sphinx + myst-nb + sphinx-book-theme.

Every chapter is executed (cached by jupyter-cache: a rebuild re-runs only the chapters that
changed) and rendered with its outputs; explorers show their static view (the HTML fallback
they carry, as no widget state is stored); formulas are typeset by a MathJax copy shipped
with the site (``sphinx-mathjax-offline``), so the pages need no network and no kernel. The
landing page shows each chapter's first lecture figure (:mod:`qanim.book.registry`) and the table
of contents; Sphinx adds navigation and search. Each chapter's main 3D scene (the first
registered :class:`~qanim.viz.scene.Scene` figure its notebook shows) also turns with the
mouse: an offline WebGL page (the live view's renderer) in an iframe below the cell that
shows it. A chapter that fails stops the build with a :class:`ChapterError` naming the
chapter and the cell.

The build state (sources, doctrees, execution cache) lives in ``OUT/.build``; the site is
copied to ``OUT``.
"""

from __future__ import annotations

import json
import re
import shutil
import sys
from collections.abc import Iterable
from pathlib import Path

from qanim.book.registry import Entry, select
from qanim.notebooks import (
    PATTERN,
    chapter_sources,
    choose,
    figure_calls,
    find_chapters,
    read_notebook,
    without_solutions,
)

__all__ = ["ChapterError", "build"]


class ChapterError(RuntimeError):
    """A chapter failed to execute; the message names the chapter and the cell."""


def _config(cache: Path, extra: Path) -> dict[str, object]:
    """Sphinx settings (there is no conf.py): the book theme, notebooks, offline math."""
    return {
        "project": "qanim",
        "author": "the qanim authors",
        "copyright": "the qanim authors",
        "extensions": ["myst_nb", "sphinx-mathjax-offline"],
        "html_theme": "sphinx_book_theme",
        "html_title": "qanim: rotations and articulated animation",
        "html_theme_options": {"show_toc_level": 2, "use_download_button": False},
        "html_context": {"default_mode": "light"},  # else the theme logs "invalid theme mode"
        "html_show_sourcelink": False,
        "html_copy_source": False,
        "myst_enable_extensions": ["dollarmath", "amsmath"],
        "nb_execution_mode": "cache",
        "nb_execution_cache_path": str(cache),
        "nb_execution_timeout": 900,
        "nb_execution_raise_on_error": True,
        "nb_execution_show_tb": True,
        # no widget state is stored: show each explorer's static HTML, and load no widget JS
        "nb_mime_priority_overrides": [("html", "application/vnd.jupyter.widget-view+json", None)],
        "nb_ipywidgets_js": {},
        "suppress_warnings": ["mystnb.unknown_mime_type", "myst.header"],
        "exclude_patterns": ["figures", extra.name],
        "html_extra_path": [str(extra)],  # scenes/NAME.html: the rotatable 3D scenes
    }


def _write_if_changed(path: Path, text: str) -> None:
    """Write ``text`` unless the file holds it already (Sphinx then skips the page)."""
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def _title(notebook: dict) -> str:
    """The first Markdown heading of a notebook."""
    for cell in notebook["cells"]:
        match = re.search(r"^#\s+(.+)$", "".join(cell["source"]), re.M)
        if cell["cell_type"] == "markdown" and match:
            return match.group(1).strip()
    return "untitled"


def _folded_solutions(notebook: dict) -> dict:
    """Solution cells tagged ``hide-input`` too: the book shows them folded."""
    for cell in notebook["cells"]:
        tags = cell.get("metadata", {}).get("tags", [])
        if "solution" in tags and "hide-input" not in tags:
            cell["metadata"]["tags"] = [*tags, "hide-input"]
    return notebook


def _shown(notebook: dict, chapter: int) -> list[tuple[Entry, int]]:
    """The chapter's registered figures that its notebook imports from their module and
    calls, each with the index of the first cell that calls it."""
    entries = [e for e in select() if e.chapter == chapter]
    calls = {m: figure_calls(notebook, m) for m in {e.make.__module__ for e in entries}}
    return [
        (e, calls[e.make.__module__][e.make.__name__])
        for e in entries
        if e.make.__name__ in calls[e.make.__module__]
    ]


def _scene_page(notebook: dict, chapter: int, scenes: Path) -> tuple[str, int] | None:
    """The chapter's first registered 3D scene that its notebook shows, exported once to
    ``scenes/NAME.html`` (WebGL, offline, as :meth:`~qanim.viz.scene.Scene.interactive`),
    and the index of the cell that shows it; ``None`` if the chapter shows no scene."""
    import matplotlib.pyplot as plt

    from qanim.book.rendering import drawable
    from qanim.viz.scene import Scene

    for entry, cell in _shown(notebook, chapter):
        page = scenes / f"{entry.name}.html"
        if page.exists():  # exported by an earlier build
            return entry.name, cell
        figure = drawable(entry.make())
        if isinstance(figure, Scene):
            page.write_text(figure.html_page(), encoding="utf-8")
            figure.close()
            return entry.name, cell
        plt.close(figure)
    return None


def _with_rotatable_scene(notebook: dict, chapter: int, scenes: Path) -> dict:
    """A copy of ``notebook`` with, after the cell that shows the chapter's main 3D scene, a
    Markdown cell holding that scene in an iframe that turns with the mouse (the static view
    stays above it)."""
    found = _scene_page(notebook, chapter, scenes)
    if found is None:
        return notebook
    name, cell = found
    frame = (
        f'<iframe src="{scenes.name}/{name}.html" title="{name}: drag to turn it" '
        'loading="lazy" style="width:100%;height:420px;border:0"></iframe>\n\n'
        "*The same scene in 3D: drag to turn it, scroll to zoom (WebGL, offline).*\n"
    )
    below = {"cell_type": "markdown", "id": f"rotatable-{name}", "metadata": {}, "source": frame}
    cells = notebook["cells"]
    return {**notebook, "cells": [*cells[: cell + 1], below, *cells[cell + 1 :]]}


def _landing_page(source: Path, titles: dict[str, str]) -> str:
    """The front page: per chapter its title, its first lecture figure, and the TOC."""
    from qanim.book.rendering import render_one

    (source / "figures").mkdir(exist_ok=True)
    entries = select()
    lines = [
        "# qanim: rotations and articulated animation\n",
        "A Jupyter textbook on rotations and articulated animation. Each chapter runs in "
        "JupyterLab with live explorers; this site shows every chapter executed, with the "
        "explorers' static views.\n",
    ]
    for stem, title in titles.items():
        lines.append(f"## [{title}]({stem}.ipynb)\n")
        chapter = int(stem[:2])
        entry = next((e for e in entries if e.chapter == chapter), None)
        if entry is not None:
            picture = source / "figures" / f"{entry.name}.png"
            if not picture.exists():
                render_one(entry, picture.parent, ["png"], dpi=80)
            lines.append(f"![{entry.caption}](figures/{entry.name}.png)\n\n*{entry.caption}*\n")
    lines.append(
        "```{toctree}\n:maxdepth: 1\n:caption: Chapters\n\n" + "\n".join(titles) + "\n```\n"
    )
    return "\n".join(lines)


def _failed_cell(error: BaseException, notebooks: dict[str, dict]) -> str | None:
    """``"NN-name.ipynb, cell K: message"`` for a cell execution error in the cause chain."""
    while error is not None:
        text = str(error)
        if "An error occurred while executing the following cell" in text:
            code = text.split("-" * 18 + "\n", 2)[1].rsplit("\n" + "-" * 18, 1)[0].strip()
            last = [line for line in text.strip().splitlines() if line.strip()][-1]
            for name, notebook in notebooks.items():
                for k, cell in enumerate(notebook["cells"], 1):
                    if cell["cell_type"] == "code" and "".join(cell["source"]).strip() == code:
                        first = code.splitlines()[0] if code else ""
                        return f"{name}, cell {k} ({first!r}): {last.strip()}"
        error = error.__cause__ or error.__context__
    return None


def build(
    out_dir: str | Path,
    chapters: str | Path | None = None,
    solutions: bool = True,
    numbers: Iterable[int] = (),
) -> list[Path]:
    """Build the website into ``out_dir`` from ``chapters`` (default: the shipped ones).

    ``solutions=False`` leaves out the cells tagged ``solution`` (the checkers then report
    "not yet solved"); ``numbers`` picks chapters (all if empty). Returns the HTML pages of
    the chapters, index first.

    Raises
    ------
    FileNotFoundError
        If there are no chapters.
    ValueError
        For a chapter number with no notebook, or a chosen chapter that is not an
        nbformat-4 notebook (:func:`qanim.notebooks.read_notebook`).
    ChapterError
        If a chapter fails to execute, naming the chapter and the cell.
    RuntimeError
        If Sphinx or myst-nb is not installed (the ``[book]`` extra).
    """
    try:
        import myst_nb  # noqa: F401 (checked here: a missing extra is one clear line)
        from sphinx.application import Sphinx
    except ImportError as error:
        raise RuntimeError(
            f"the book needs the [book] extra: pip install 'qanim[book]' ({error})"
        ) from None

    sources = choose(chapter_sources(find_chapters(chapters)), numbers)
    stored = [read_notebook(path) for path in sources]  # every one readable, before any work
    out = Path(out_dir).resolve()
    state = out / ".build"
    kind = "instructor" if solutions else "student"
    source = state / kind / "source"
    source.mkdir(parents=True, exist_ok=True)
    for old in set(source.glob(PATTERN)) - {source / s.name for s in sources}:
        old.unlink()  # a chapter no longer asked for
    notebooks, titles = {}, {}
    extra = state / kind / "extra"
    (extra / "scenes").mkdir(parents=True, exist_ok=True)
    for path, notebook in zip(sources, stored):
        notebook = _folded_solutions(notebook) if solutions else without_solutions(notebook)
        notebooks[path.name], titles[path.stem] = notebook, _title(notebook)  # cells as numbered
        notebook = _with_rotatable_scene(notebook, int(path.name[:2]), extra / "scenes")
        _write_if_changed(
            source / path.name, json.dumps(notebook, indent=1, ensure_ascii=False) + "\n"
        )
    _write_if_changed(source / "index.md", _landing_page(source, titles))
    app = Sphinx(
        str(source),
        None,
        str(state / kind / "html"),  # myst-nb writes outputs beside it, in jupyter_execute
        str(state / kind / "doctrees"),
        "html",
        confoverrides=_config(state / "jupyter_cache", extra),
        status=sys.stderr,
        warning=sys.stderr,
        freshenv=False,
    )
    try:
        app.build()
    except Exception as error:
        where = _failed_cell(error, notebooks)
        if where is None:
            raise
        raise ChapterError(f"chapter failed: {where}") from error
    if app.statuscode:
        raise ChapterError(f"the book build failed (status {app.statuscode}); see the log above")
    shutil.copytree(state / kind / "html", out, dirs_exist_ok=True)
    return [out / "index.html", *(out / f"{p.stem}.html" for p in sources)]
