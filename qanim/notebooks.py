"""The chapters: their notebook files (where they are, which cells are reference solutions)
and their modules, found by name, so that the number of chapters is written nowhere.

A wheel ships the chapters inside the package, as ``qanim/chapters`` (pyproject.toml maps
the package ``qanim.chapters`` to the clone's ``chapters/``: no symbolic link); in a clone
(a source or an editable install) they are the ``chapters/`` beside the package. So the book
and the handouts find them either way.
"""

from __future__ import annotations

import ast
import copy
import importlib.util
import json
import pkgutil
import re
from collections.abc import Iterable
from pathlib import Path

__all__ = [
    "CHAPTERS",
    "PATTERN",
    "chapter_modules",
    "chapter_sources",
    "choose",
    "figure_calls",
    "find_chapters",
    "is_solution",
    "read_notebook",
    "without_solutions",
]

PATTERN = "[0-9][0-9]-*.ipynb"


def chapter_sources(folder: str | Path) -> list[Path]:
    """The chapters ``NN-*.ipynb`` in ``folder``, in order (empty if there are none)."""
    return sorted(Path(folder).glob(PATTERN))


def chapter_modules(package: str) -> dict[int, str]:
    """The modules ``chNN`` of ``package`` (e.g. ``qanim.figures``: one per chapter), by
    chapter number, in order; found by name without importing them."""
    where = importlib.util.find_spec(package).submodule_search_locations
    names = sorted(info.name for info in pkgutil.iter_modules(where))
    return {int(n[2:]): f"{package}.{n}" for n in names if re.fullmatch(r"ch\d\d", n)}


def _shipped_chapters() -> Path:
    """The wheel's ``qanim/chapters`` if it holds chapters, else the clone's ``chapters/``
    beside the package if that does, else the wheel's path (where :func:`find_chapters`
    then says it found none)."""
    package = Path(__file__).resolve().parent
    wheel, clone = package / "chapters", package.parent / "chapters"
    return next((where for where in (wheel, clone) if chapter_sources(where)), wheel)


def find_chapters(folder: str | Path | None = None) -> Path:
    """``folder``, or the chapters shipped with qanim; ``FileNotFoundError`` if it holds none."""
    where = CHAPTERS if folder is None else Path(folder)
    if not chapter_sources(where):
        hint = "" if folder is not None else "; pass --chapters DIR (a folder of NN-*.ipynb)"
        raise FileNotFoundError(f"no chapters (NN-*.ipynb) found in {str(where)!r}{hint}")
    return where


def read_notebook(path: str | Path) -> dict:
    """The nbformat-4 notebook in ``path``, as a dict.

    Raises
    ------
    ValueError
        Naming the file and what is wrong: not UTF-8, not JSON (with the line and column),
        not a notebook, another nbformat than 4 (``jupyter nbconvert --to notebook`` converts
        one), or a cell without ``cell_type`` and ``source``.
    """
    path = Path(path)
    try:
        notebook = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as error:
        raise ValueError(f"{path}: not a notebook: not UTF-8 text ({error.reason})") from None
    except json.JSONDecodeError as error:
        raise ValueError(
            f"{path}: not a notebook: invalid JSON at line {error.lineno}, column "
            f"{error.colno} ({error.msg})"
        ) from None
    if not isinstance(notebook, dict) or "nbformat" not in notebook:
        raise ValueError(f"{path}: not a notebook: expected a JSON object with 'nbformat'")
    if notebook["nbformat"] != 4:
        raise ValueError(
            f"{path}: nbformat {notebook['nbformat']!r} notebook: expected nbformat 4 (convert "
            "it with jupyter nbconvert --to notebook)"
        )
    cells = notebook.get("cells")
    if not isinstance(cells, list) or not all(
        isinstance(c, dict) and isinstance(c.get("cell_type"), str) and "source" in c for c in cells
    ):
        raise ValueError(
            f"{path}: not a notebook: expected 'cells', each with a cell_type and a source"
        )
    return notebook


def is_solution(cell: dict) -> bool:
    """Whether a notebook cell is a reference solution (tagged ``solution``)."""
    return "solution" in cell.get("metadata", {}).get("tags", [])


def without_solutions(notebook: dict) -> dict:
    """A copy of ``notebook`` (nbformat JSON as a dict) with its solution cells left out."""
    student = copy.deepcopy(notebook)
    student["cells"] = [c for c in student["cells"] if not is_solution(c)]
    return student


def figure_calls(notebook: dict, module: str) -> dict[str, int]:
    """The names the notebook's code cells import from ``module`` and call, each with the
    index of the first cell that calls it (how a chapter shows a registered figure). Cells
    that are not Python (IPython magics) are skipped."""
    imported, called = set(), {}
    for k, cell in enumerate(notebook["cells"]):
        if cell["cell_type"] != "code":
            continue
        try:
            tree = ast.parse("".join(cell["source"]))
        except SyntaxError:
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module == module:
                imported |= {alias.name for alias in node.names}
            elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
                called.setdefault(node.func.id, k)
    return {name: k for name, k in called.items() if name in imported}


def choose(sources: list[Path], chapters: Iterable[int]) -> list[Path]:
    """The sources whose number (``NN-``) is in ``chapters`` (all if it is empty)."""
    wanted = set(chapters)
    if not wanted:
        return sources
    known = {int(p.name[:2]): p for p in sources}
    missing = sorted(wanted - set(known))
    if missing:
        raise ValueError(
            f"no chapter {', '.join(map(str, missing))}: expected one of "
            f"{', '.join(str(n) for n in sorted(known))}"
        )
    return [p for p in sources if int(p.name[:2]) in wanted]


CHAPTERS = _shipped_chapters()
"""The chapters that came with qanim: the wheel's copy, or the clone's ``chapters/``."""
