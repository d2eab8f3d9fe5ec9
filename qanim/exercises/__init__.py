"""Self-checking exercises, one module per chapter; the framework is in ``framework``.

Every checker takes the student's function and returns a :class:`Verdict` that the notebook
displays: correct, not yet solved, or what went wrong on which input, with a hint. Every
checker of a chapter module ``chNN`` (found by name, :func:`qanim.notebooks.chapter_modules`)
is re-exported here, so ``from qanim.exercises import check_x`` works for every chapter.

>>> from qanim.exercises import check_slerp
>>> check_slerp.__module__
'qanim.exercises.ch06'
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Callable

from qanim.exercises.framework import Verdict, check
from qanim.notebooks import chapter_modules


def _chapter_checkers() -> dict[str, Callable[..., Verdict]]:
    """Every ``check_*`` function that a chapter module defines, by name."""
    modules = [importlib.import_module(name) for name in chapter_modules(__name__).values()]
    return {
        name: function
        for module in modules
        for name, function in vars(module).items()
        if name.startswith("check_")
        and inspect.isfunction(function)
        and function.__module__ == module.__name__
    }


CHECKERS = _chapter_checkers()
"""Every chapter's checkers, by name (the names are unique across chapters:
``tests/test_exercises.py``)."""
globals().update(CHECKERS)

__all__ = ["CHECKERS", "Verdict", "check", *sorted(CHECKERS)]
