"""Handouts for a course (``python -m qanim handout``): student notebooks without the hidden
reference solutions, and the matching instructor notebooks with them.

A solution is a cell tagged ``solution`` (stored hidden). Without it, the exercise cells
still run: each checker reports "not yet solved" until the student fills in the function.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

from qanim.notebooks import (
    chapter_sources,
    choose,
    find_chapters,
    read_notebook,
    without_solutions,
)

__all__ = ["write_handouts"]


def write_handouts(
    chapters_dir: str | Path, out_dir: str | Path, chapters: Iterable[int] = ()
) -> list[Path]:
    """Write ``out_dir/student/NN-*.ipynb`` (no solutions) and ``out_dir/instructor/NN-*.ipynb``
    (as stored) for the chosen chapters (numbers; all if empty); return the paths.

    Raises
    ------
    ValueError
        For a chapter number with no notebook in ``chapters_dir``, or a chosen chapter that
        is not an nbformat-4 notebook (:func:`qanim.notebooks.read_notebook`), before
        anything is written.
    """
    sources = choose(chapter_sources(find_chapters(chapters_dir)), chapters)
    notebooks = [read_notebook(source) for source in sources]
    out = Path(out_dir)
    written = []
    for kind in ("student", "instructor"):
        (out / kind).mkdir(parents=True, exist_ok=True)
    for source, notebook in zip(sources, notebooks):
        for kind, version in (("student", without_solutions(notebook)), ("instructor", notebook)):
            path = out / kind / source.name
            path.write_text(json.dumps(version, indent=1, ensure_ascii=False) + "\n", "utf-8")
            written.append(path)
    return written
