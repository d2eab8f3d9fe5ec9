"""How ``python -m pytest`` splits the suite over its workers (pytest-xdist, ``--dist
loadgroup`` in pyproject.toml): at the repository root, so that it applies to every path given.

A test's group is its file — a notebook's cells run in order in one kernel (nbval), a
module's fixtures are built once — except that the browser tests of one chapter, wherever
they are, form a group of their own: they share the chapter's Run All (``tests/conftest.py``).
Items are reordered so that each group is contiguous (the same sharing without workers,
``-n 0``) and the groups of browser tests, the longest, come first: the workers take the groups
in this order (``--no-loadscope-reorder``), so the short ones fill the end.
"""

from __future__ import annotations

import pytest


def _group(item: pytest.Item) -> str:
    callspec = getattr(item, "callspec", None)
    chapter = callspec.params.get("chapter") if callspec else None
    if chapter is not None and item.get_closest_marker("browser"):
        return f"browser:{chapter.stem}"
    return item.nodeid.split("::", 1)[0]


def pytest_make_parametrize_id(val: object) -> str | None:
    """A function's id is its name, not its address: every worker must collect the same ids."""
    return getattr(val, "__name__", None) if callable(val) else None


@pytest.hookimpl(tryfirst=True)  # before xdist reads the groups
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    groups: dict[str, list[pytest.Item]] = {}
    for item in items:
        name = _group(item)
        item.add_marker(pytest.mark.xdist_group(name))
        groups.setdefault(name, []).append(item)
    ordered = sorted(
        groups.values(), key=lambda group: not any(i.get_closest_marker("browser") for i in group)
    )
    items[:] = [item for group in ordered for item in group]
