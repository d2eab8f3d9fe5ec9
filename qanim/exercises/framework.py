"""Self-checking exercises: a checker runs the student's function and gives one verdict.

A checker tries the student's function on a few well-chosen inputs, compares each result with
a reference, and returns a :class:`Verdict` that the notebook displays: *correct*, *not yet
solved* (the stub still raises ``NotImplementedError``), or what went wrong on which input,
with a hint. Known wrong answers (e.g. the slide's ``q*/|q|`` for the inverse) are recognised
and explained. The student's exceptions are reported in one line, never as a traceback, and
never fail the notebook.

Chapters call the ``check_...`` functions of :mod:`qanim.exercises`; :func:`check` is the
framework they share.
"""

from __future__ import annotations

import html
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["Verdict", "check"]

_STYLE = {
    "correct": ("#1b7f3b", "#e8f5ec", "✔ Correct"),
    "unsolved": ("#555555", "#f2f2f2", "… Not yet solved"),
    "wrong": ("#b3261e", "#fbeaea", "✘ Not quite"),
}


@dataclass(frozen=True)
class Verdict:
    """The outcome of a checker: ``status`` is "correct", "unsolved" or "wrong".

    ``bool(verdict)`` is true only when the answer is correct, so a solution cell can
    ``assert check_product(product)``.
    """

    exercise: str
    status: str
    message: str
    hint: str = ""

    def __bool__(self) -> bool:
        return self.status == "correct"

    def __str__(self) -> str:
        label = _STYLE[self.status][2]
        hint = f"\nHint: {self.hint}" if self.hint else ""
        return f"{label} — {self.exercise}: {self.message}{hint}"

    __repr__ = __str__

    def _repr_html_(self) -> str:
        color, background, label = _STYLE[self.status]
        hint = f"<br><i>Hint:</i> {html.escape(self.hint)}" if self.hint else ""
        return (
            f'<div style="border-left:4px solid {color};background:{background};'
            f'padding:6px 10px;margin:4px 0"><b style="color:{color}">{label}</b> — '
            f"{html.escape(self.exercise)}: {html.escape(self.message)}{hint}</div>"
        )


Diagnosis = tuple[Callable[..., Any], str]


def check(
    exercise: str,
    student: Callable[..., Any],
    reference: Callable[..., Any],
    cases: Sequence[tuple[Any, ...]],
    *,
    hint: str = "",
    diagnoses: Sequence[Diagnosis] = (),
    atol: float = 1e-9,
    up_to_sign: bool = False,
) -> Verdict:
    """Run ``student`` on each case and compare with ``reference``.

    Parameters
    ----------
    exercise
        Name shown in the verdict.
    student, reference
        Functions of the same arguments returning array-likes.
    cases
        Argument tuples, tried in order; the first failing one is reported.
    hint
        General hint shown on a wrong answer no diagnosis recognises.
    diagnoses
        ``(wrong_function, explanation)`` pairs: typical mistakes. When the student's result
        matches a wrong function's on the failing case, its explanation is the hint.
    atol
        Absolute tolerance of the comparison.
    up_to_sign
        Accept ``−expected`` too (for quaternions of rotations: ``q`` and ``−q`` agree).
    """
    for args in cases:
        expected = np.asarray(reference(*args), dtype=float)
        try:
            got = student(*(_fresh(a) for a in args))
        except NotImplementedError:
            return Verdict(
                exercise, "unsolved", "replace `raise NotImplementedError` with your code."
            )
        except Exception as error:  # the student's bug, reported in one line
            message = f"on input {_show(args)} your function raised {type(error).__name__}: {error}"
            return Verdict(exercise, "wrong", message, hint)
        problem = _compare(got, expected, atol)
        if problem and up_to_sign and not _compare(got, -expected, atol):
            problem = ""
        if problem:
            message = f"on input {_show(args)} {problem}"
            return Verdict(
                exercise, "wrong", message, _diagnose(got, args, diagnoses, atol) or hint
            )
    return Verdict(exercise, "correct", f"all {len(cases)} test inputs agree with the reference.")


def _fresh(value: Any) -> Any:
    """A private copy of a numeric argument as a float array; other objects as they are."""
    if isinstance(value, (np.ndarray, list, tuple, float, int, np.floating, np.integer)):
        return np.array(value, dtype=float)
    return value


def _compare(got: Any, expected: np.ndarray, atol: float) -> str:
    """Empty string if ``got`` matches ``expected``, else what is wrong with it."""
    if got is None:
        return "your function returned None — did you forget `return`?"
    try:
        got = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        return f"expected an array of numbers, got {type(got).__name__}"
    if got.shape != expected.shape:
        return f"expected shape {expected.shape}, got shape {got.shape}"
    if not np.allclose(got, expected, atol=atol, rtol=0):
        return f"expected {_show(expected)}, got {_show(got)}"
    return ""


def _diagnose(got: Any, args: tuple[Any, ...], diagnoses: Sequence[Diagnosis], atol: float) -> str:
    for wrong, explanation in diagnoses:
        if not _compare(got, np.asarray(wrong(*args), dtype=float), atol):
            return explanation
    return ""


def _show(value: Any) -> str:
    if isinstance(value, tuple):
        return ", ".join(_show(v) for v in value)
    try:
        numbers = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return repr(value)  # a string, a skeleton, ...
    return np.array2string(numbers, precision=4, suppress_small=True)
