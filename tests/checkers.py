"""The one table format of the checkers' tests, and what the generic tests know of a checker.

Each chapter's test file (``tests/test_chapterNN.py``) lists answers to its checkers in
``ANSWERS``: one :class:`Answer` per answer a student might write — right in another form
than the reference (a list, the other sign, a numerical derivative), a typical mistake, a near
miss. ``tests/test_checkers.py`` runs every row, adds a stub for every checker (found by name)
and fails when a checker has no right answer, no typical mistake or no near miss.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
import sys
from collections.abc import Callable
from typing import Any, NamedTuple
from unittest import mock

import numpy as np

import qanim.exercises
from qanim.exercises import Verdict, framework

RIGHT, MISTAKE, NEAR_MISS, STUB = "right", "mistake", "near miss", "stub"
VERDICT = {RIGHT: "correct", MISTAKE: "wrong", NEAR_MISS: "wrong", STUB: "unsolved"}


class Answer(NamedTuple):
    """One answer to a checker and the verdict it must get."""

    checker: Callable[[Callable[..., Any]], Verdict]
    what: str
    """How the answer is written ("degrees", "central difference, h = 1e-5"): its test id."""
    answer: Callable[..., Any]
    kind: str
    """``RIGHT``, ``MISTAKE``, ``NEAR_MISS`` or ``STUB``: the verdict is ``VERDICT[kind]``."""
    says: str = ""
    """Words the verdict's hint or message must contain."""
    own_hint: bool = False
    """The hint is this mistake's own diagnosis, not the checker's general hint."""


def unsolved(*args: Any) -> Any:
    """A student's function not yet written."""
    raise NotImplementedError


def near(right: Callable[..., Any], by: float = 1e-4, first_entry_only: bool = False):
    """``right``'s answer moved by ``by`` in every entry (or in the first only): a near miss."""

    def moved(*args: Any) -> np.ndarray:
        answer = np.array(right(*args), dtype=float)
        if first_entry_only:
            answer.flat[0] += by
        else:
            answer += by
        return answer

    return moved


def nudged(value: Any, by: float) -> np.ndarray:
    """``value`` with its last entry moved by ``by``."""
    array = np.array(value, dtype=float)
    array.reshape(-1)[-1] += by
    return array


def chapter_checkers() -> list[Callable[..., Verdict]]:
    """Every ``check_*`` function of the modules ``qanim.exercises.chNN``."""
    names = sorted(
        info.name
        for info in pkgutil.iter_modules(qanim.exercises.__path__)
        if re.fullmatch(r"ch\d\d", info.name)
    )
    modules = [importlib.import_module(f"qanim.exercises.{name}") for name in names]
    return [
        function
        for module in modules
        for name, function in sorted(vars(module).items())
        if name.startswith("check_")
        and inspect.isfunction(function)
        and function.__module__ == module.__name__
    ]


_CHECK = inspect.signature(framework.check)
_DEFAULTS = {
    name: p.default for name, p in _CHECK.parameters.items() if p.default is not p.empty
}


def recorded(checker: Callable[..., Verdict]) -> dict[str, Any]:
    """The arguments ``checker`` passes to ``framework.check``: reference, cases, atol, ..."""
    calls = []

    def record(*args, **kwargs):
        calls.append(_CHECK.bind(*args, **kwargs).arguments)
        return Verdict("recorded", "correct", "")

    module = sys.modules[checker.__module__]
    with (
        mock.patch.object(module, "check", record, create=True),
        mock.patch.object(framework, "check", record),
    ):
        checker(unsolved)
    assert len(calls) == 1, f"{checker.__name__} should call check once"
    return {**_DEFAULTS, **calls[0]}


def with_library(checker: Callable[..., Verdict], student: Callable[..., Any]) -> Verdict:
    """``checker``'s cases, tolerance and hints on ``student``, with the library calls it
    refuses allowed: the generic tests feed it its own reference, which may call them."""
    return framework.check(**{**recorded(checker), "student": student, "forbidden": ()})


def compares_the_result_itself(checker: Callable[..., Verdict]) -> bool:
    """The student's function goes to ``check`` unwrapped and no ``compare_as`` is used."""
    spec = recorded(checker)
    return spec["student"] is unsolved and spec["compare_as"] is None


CHECKERS = chapter_checkers()
DIRECT = [checker for checker in CHECKERS if compares_the_result_itself(checker)]
"""The checkers whose reference the generic tests can nudge into a near miss themselves."""


# ---- results a student's function might give that are not numbers -----------------------------


class Unreadable:
    """An object whose conversion to an array raises."""

    def __array__(self, dtype=None, copy=None):
        raise RuntimeError("cannot be an array")


class BrokenRepr:
    def __repr__(self):
        raise RuntimeError("no repr")


class BrokenError(Exception):
    def __str__(self):
        raise ValueError("no message either")
