"""Self-checking exercises: a checker runs the student's function and gives one verdict.

A checker tries the student's function on a few well-chosen inputs, compares each result with
a reference, and returns a :class:`Verdict` that the notebook displays: *correct*, *not yet
solved* (the untouched stub), or what went wrong on which input, with a hint. Known wrong
answers (e.g. the slide's row-vector matrix of a quaternion) are recognised and explained,
and a library call that would do the whole exercise (``Quaternion.to_matrix`` for "write the
matrix") is refused by name.
Whatever the student's function does — raise, loop forever, return ``None``, text, complex
numbers or an object NumPy cannot read — the verdict is one line, never a traceback, and the
notebook goes on.

Chapters call the ``check_...`` functions of :mod:`qanim.exercises`; :func:`check` is the
framework they share.
"""

from __future__ import annotations

import copy
import dis
import html
import inspect
import numbers
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np

from qanim.exercises.time_limit import TimeUp, time_limit

__all__ = ["TIME_LIMIT", "Verdict", "check"]

TIME_LIMIT = 10.0
"""Seconds the student's function may run on one input before it is stopped."""

_STYLE = {
    "correct": ("#1b7f3b", "#e8f5ec", "✔ Correct"),
    "unsolved": ("#555555", "#f2f2f2", "… Not yet solved"),
    "wrong": ("#b3261e", "#fbeaea", "✘ Not quite"),
}
_UNSOLVED = "replace `raise NotImplementedError` with your code."
_NONE_FOR_NAN = "your function returned None where the answer is NaN: return `np.nan` (a number) "
_NONE_FOR_NAN += "for \"no answer\"."
_CHECKERS = Path(__file__).resolve().parent  # frames of this package are not the student's


@dataclass(frozen=True)
class Verdict:
    """The outcome of a checker: ``status`` is "correct", "unsolved" or "wrong".

    ``bool(verdict)`` is true only when the answer is correct, so a solution cell can
    ``assert check_slerp(slerp)``.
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
Recognizer = tuple[Callable[..., bool], str]
Forbidden = tuple[Any, str]


class _Rejected(Exception):
    """The student's function failed on an input; ``args[0]`` says how, for the verdict."""


class _ReturnedNone(_Rejected):
    """The student's function returned ``None``."""


class _TimedOut(Exception):
    """The student's function did not return within ``args[0]`` seconds."""


class _Stub(Exception):
    """The student's function is the untouched stub."""


class _Forbidden(Exception):
    """The student's function called a library function the exercise asks them to write."""


def check(
    exercise: str,
    student: Callable[..., Any],
    reference: Callable[..., Any],
    cases: Sequence[tuple[Any, ...]],
    *,
    hint: str = "",
    diagnoses: Sequence[Diagnosis] = (),
    atol: float | Sequence[float] = 1e-9,
    up_to_sign: bool = False,
    compare_as: Callable[[np.ndarray], Any] | None = None,
    recognizers: Sequence[Recognizer] = (),
    forbidden: Sequence[Forbidden] = (),
    time_limit: float | None = None,
) -> Verdict:
    """Run ``student`` on each case and compare with ``reference``.

    Parameters
    ----------
    exercise
        Name shown in the verdict.
    student, reference
        Functions of the same arguments returning array-likes of real numbers.
    cases
        Argument tuples, tried in order; the first failing one is reported. Each argument
        reaches the functions (a fresh copy per call) as the type a student writes code for:
        a Python ``int`` stays an ``int`` (an index: write ``0``, not ``0.0``), a ``float`` or
        NumPy scalar becomes a Python ``float``, a list, tuple or array of numbers a float
        ``ndarray``, a ``str`` stays a ``str``; anything else (a ``Quaternion``, a
        ``Skeleton``) is deep-copied.
    hint
        General hint shown on a wrong answer no diagnosis recognises.
    diagnoses
        ``(wrong_function, explanation)`` pairs: typical mistakes. When the student's result
        matches a wrong function's (or its negative, with ``up_to_sign``) on the failing case,
        its explanation is the hint.
    atol
        Absolute tolerance of the comparison: every entry within ``atol``; a sequence gives
        one tolerance per case (a case where a right numerical route loses digits).
    up_to_sign
        Accept ``−expected`` too (for quaternions of rotations: ``q`` and ``−q`` agree).
    compare_as
        For answers that are right in many forms: the student's result ``r`` is compared as
        ``compare_as(r)`` with ``reference(*case)`` (Euler angles at gimbal lock compare as
        the matrix they make).
    recognizers
        ``(test, explanation)`` pairs for mistakes a wrong function cannot reproduce (any of
        infinitely many answers): ``test(result, *case)`` sees the student's result before
        ``compare_as`` and is true when the result shows that mistake.
    forbidden
        ``(owner, name)`` pairs: library functions that would solve the exercise in one call
        (``(Quaternion, "to_matrix")``). While the student's function runs, calling one is
        reported as a wrong answer that names it.
    time_limit
        Seconds the student's function may take per case (default :data:`TIME_LIMIT`).

    Returns
    -------
    Verdict
        "unsolved" when the first case raises ``NotImplementedError`` directly in the
        student's own function (the untouched stub, not a helper it calls), "wrong" with the
        input on the first failing case, else "correct".
    """
    seconds = TIME_LIMIT if time_limit is None else time_limit
    if np.ndim(atol) and np.size(atol) != len(cases):
        raise ValueError(f"atol: expected one tolerance per case ({len(cases)}), got "
                         f"{np.size(atol)}")
    tolerances = np.broadcast_to(np.asarray(atol, dtype=float), (len(cases),))
    imported = _imported_forbidden(student, forbidden)
    if imported:
        message = f"your function calls `{imported}`, which does the whole exercise in one "
        message += "call; the exercise asks you to work it out yourself."
        return Verdict(exercise, "wrong", message)
    for number, case in enumerate(cases):
        shown = f"on input {_show(case)}" if case else "with no arguments"
        try:
            with _refusing(forbidden):
                raw = _answer(student, case, seconds, first=number == 0)
            result = raw if compare_as is None else _compared_as(compare_as, raw)
        except _Stub:
            return Verdict(exercise, "unsolved", _UNSOLVED)
        except _TimedOut:
            message = f"your function did not return within {seconds:g} s {shown}: "
            message += "an infinite loop?"
            return Verdict(exercise, "wrong", message, hint)
        except _ReturnedNone as problem:  # "no answer" written as None where NaN is asked for
            nan = np.isnan(_expected(reference, case)).all()
            return Verdict(exercise, "wrong", f"{shown}: {_NONE_FOR_NAN if nan else problem}", hint)
        except _Rejected as problem:
            return Verdict(exercise, "wrong", f"{shown}: {problem}", hint)
        except _Forbidden as called:
            message = f"{shown}: your function calls `{called.args[0]}`, which does the whole "
            message += "exercise in one call; the exercise asks you to work it out yourself."
            return Verdict(exercise, "wrong", message)
        tolerance = float(tolerances[number])
        problem = _mismatch(result, _expected(reference, case), tolerance, up_to_sign)
        if problem:
            explained = _diagnose(result, case, diagnoses, tolerance, up_to_sign)
            explained = explained or _recognize(raw, case, recognizers)
            return Verdict(exercise, "wrong", f"{shown}: {problem}", explained or hint)
    return Verdict(exercise, "correct", f"all {len(cases)} test inputs agree with the reference.")


def _imported_forbidden(student: Callable[..., Any], forbidden: Sequence[Forbidden]) -> str:
    """The label of a forbidden function the student's code names directly (``from numpy
    import interp``: a name bound before :func:`_refusing` can patch it), or ""; functions
    of the student's own that it calls are searched too."""
    originals = {}
    for owner, name in forbidden:
        value = vars(owner).get(name) if isinstance(owner, type) else getattr(owner, name, None)
        if callable(value) and not isinstance(value, property):
            originals[id(value)] = f"{getattr(owner, '__name__', type(owner).__name__)}.{name}"
    seen, todo = set(), [student]
    while todo and originals:
        function = todo.pop()
        if id(function) in seen or not inspect.isfunction(function):
            continue
        seen.add(id(function))
        for value in _loaded_names(function):
            if id(value) in originals:
                return originals[id(value)]
            if inspect.isfunction(value) and value.__globals__ is function.__globals__:
                todo.append(value)  # the student's own helper
    return ""


def _loaded_names(function: Any) -> list[Any]:
    """The values of the global and free names ``function``'s code loads (not attribute
    names: ``Quaternion.from_matrix`` loads ``Quaternion`` only), nested code included."""
    cells = dict(zip(function.__code__.co_freevars, function.__closure__ or ()))
    values, codes = [], [function.__code__]
    while codes:
        code = codes.pop()
        codes.extend(c for c in code.co_consts if inspect.iscode(c))
        for instruction in dis.get_instructions(code):
            name = instruction.argval
            if instruction.opname in ("LOAD_GLOBAL", "LOAD_NAME") and name in function.__globals__:
                values.append(function.__globals__[name])
            elif instruction.opname == "LOAD_DEREF" and name in cells:
                try:
                    values.append(cells[name].cell_contents)
                except ValueError:  # an empty cell
                    pass
    return values


@contextmanager
def _refusing(forbidden: Sequence[Forbidden]) -> Iterator[None]:
    """Within the block, each ``owner.name`` of ``forbidden`` raises :class:`_Forbidden`."""
    absent = object()  # an inherited method: patched on ``owner``, deleted again afterwards
    saved = [(owner, name, vars(owner).get(name, absent) if isinstance(owner, type)
              else getattr(owner, name)) for owner, name in forbidden]

    def refuse(label: str) -> Callable[..., Any]:
        def refused(*args: Any, **kwargs: Any) -> Any:
            raise _Forbidden(label)

        return refused

    try:
        for owner, name, original in saved:
            label = f"{getattr(owner, '__name__', type(owner).__name__)}.{name}"
            if isinstance(original, property):  # read as an attribute: refused when read
                setattr(owner, name, property(refuse(label)))
            else:
                setattr(owner, name, staticmethod(refuse(label)) if isinstance(owner, type)
                        else refuse(label))
        yield
    finally:
        for owner, name, original in saved:
            if original is absent:
                delattr(owner, name)
            else:
                setattr(owner, name, original)


def _answer(
    student: Callable[..., Any], case: tuple[Any, ...], seconds: float, first: bool
) -> np.ndarray:
    """The student's result on ``case`` as a float array, or :class:`_Rejected` saying why."""
    args = [_natural(value) for value in case]
    try:
        with time_limit(seconds):
            got = student(*args)
    except TimeUp:
        raise _TimedOut from None
    except _Forbidden:
        raise
    except Exception as error:  # the student's bug, reported in one line
        helper = _raised_in_helper(error)
        if first and isinstance(error, NotImplementedError) and not helper:
            raise _Stub from None
        note = f" in `{helper}` — is that one still a stub?" if helper else ""
        raise _Rejected(f"your function raised {_raised(error)}{note}") from None
    return _numbers(got)


def _natural(value: Any) -> Any:
    """A private copy of one argument as the type a student writes for (see :func:`check`)."""
    if isinstance(value, (bool, np.bool_, str)):
        return value if isinstance(value, str) else bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    if isinstance(value, (list, tuple, np.ndarray)):
        array = np.array(value)
        if array.dtype.kind in "biuf":
            return float(array) if array.ndim == 0 else array.astype(float)
    return copy.deepcopy(value)


def _expected(function: Callable[..., Any], case: tuple[Any, ...]) -> np.ndarray:
    return np.asarray(function(*(_natural(value) for value in case)), dtype=float)


def _raised_in_helper(error: Exception) -> str:
    """For a ``NotImplementedError``: the helper that raised it, "" if the student's own body.

    The stub is ``raise NotImplementedError`` in the student's own function, which is the
    first frame of the traceback outside this package (a chapter's checker may wrap it). The
    same error from a helper it calls — an earlier exercise left unsolved — is a wrong
    answer, not the stub.
    """
    if not isinstance(error, NotImplementedError):
        return ""
    frames = [tb for tb in _walk(error.__traceback__) if not _is_ours(tb)]
    return frames[-1].tb_frame.f_code.co_name if len(frames) > 1 else ""


def _walk(tb: TracebackType | None) -> list[TracebackType]:
    entries = []
    while tb is not None:
        entries.append(tb)
        tb = tb.tb_next
    return entries


def _is_ours(tb: TracebackType) -> bool:
    return Path(tb.tb_frame.f_code.co_filename).resolve().parent == _CHECKERS


def _raised(error: Exception) -> str:
    """``"Name: first line of the message"`` of an exception."""
    return f"{type(error).__name__}{_message(error)}"


def _message(error: Exception) -> str:
    try:
        lines = str(error).strip().splitlines()
    except Exception:  # an exception whose __str__ fails is still reported by its name
        return ""
    return f": {_shorten(lines[0])}" if lines else ""


def _numbers(got: Any) -> np.ndarray:
    """``got`` as a float array; :class:`_Rejected` if it is not an array of real numbers."""
    if got is None:
        raise _ReturnedNone("your function returned None — did you forget `return`?")
    if isinstance(got, (str, bytes)):
        raise _Rejected(f"expected numbers, your function returned the text {_repr(got)}")
    try:
        array = np.asarray(got)
    except Exception as error:
        raise _Rejected(
            f"expected an array of numbers, your function returned a {type(got).__name__} "
            f"that NumPy cannot read ({_raised(error)})"
        ) from None
    kind = array.dtype.kind
    if kind == "c":
        raise _Rejected("your result has complex numbers (like 5j); the answer is real.")
    if kind == "b":
        raise _Rejected("your result is True/False; expected numbers.")
    if kind == "O":
        return _real_objects(array)
    if kind not in "iuf":
        raise _Rejected(f"expected an array of numbers, got {type(got).__name__} of {array.dtype}")
    return array.astype(float)


def _real_objects(array: np.ndarray) -> np.ndarray:
    """An object array whose entries are all real numbers (huge ints, fractions) as floats."""
    for entry in array.flat:
        if not isinstance(entry, numbers.Real) or isinstance(entry, bool):
            raise _Rejected(
                f"expected an array of numbers, your result contains {_repr(entry)}"
            )
    try:
        return array.astype(float)
    except OverflowError:
        raise _Rejected("your result has a number too large for a float") from None


def _compared_as(compare_as: Callable[[np.ndarray], Any], result: np.ndarray) -> np.ndarray:
    try:
        return np.asarray(compare_as(result), dtype=float)
    except Exception as error:
        raise _Rejected(f"your result {_show(result)} cannot be used: {_raised(error)}") from None


def _mismatch(got: np.ndarray, expected: np.ndarray, atol: float, up_to_sign: bool) -> str:
    """Empty string if ``got`` matches ``expected`` (or ``−expected``), else what is wrong."""
    if got.shape != expected.shape:
        return f"expected {_shape(expected)}, got {_shape(got)}"
    if not np.isfinite(got).all() and np.isfinite(expected).all():
        return f"your result contains NaN or infinity: {_show(got)}"
    off = min(_off(got, target) for target in ([expected, -expected] if up_to_sign else [expected]))
    if off <= atol:
        return ""
    either = " (or its negative)" if up_to_sign else ""
    close = f" (off by {off:.1g}, more than the {atol:g} allowed)" if off < 1e-2 else ""
    return f"expected {_show(expected)}{either}, got {_show(got)}{close}"


def _off(got: np.ndarray, expected: np.ndarray) -> float:
    """The largest difference of two arrays of one shape; a NaN where the other array has a
    NaN too agrees (an answer "no such angle"), a NaN against a number makes the result NaN."""
    with np.errstate(all="ignore"):
        difference = np.where(np.isnan(got) & np.isnan(expected), 0.0, np.abs(got - expected))
        return float(np.max(difference, initial=0.0))


def _shape(array: np.ndarray) -> str:
    return "a single number" if array.ndim == 0 else f"shape {array.shape}"


def _diagnose(
    got: np.ndarray,
    case: tuple[Any, ...],
    diagnoses: Sequence[Diagnosis],
    atol: float,
    up_to_sign: bool = False,
) -> str:
    for wrong, explanation in diagnoses:
        expected = _expected(wrong, case)
        if expected.size == 0:
            continue  # an empty result is what many mistakes give: it names none of them
        signs = (expected, -expected) if up_to_sign else (expected,)
        if got.shape == expected.shape and min(_off(got, e) for e in signs) <= atol:
            return explanation
    return ""


def _recognize(raw: np.ndarray, case: tuple[Any, ...], recognizers: Sequence[Recognizer]) -> str:
    """The explanation of the first recognizer that sees its mistake in ``raw``, else ""."""
    args = [_natural(value) for value in case]
    for test, explanation in recognizers:
        try:
            if test(raw, *args):
                return explanation
        except Exception:  # a result the test cannot read is simply not that mistake
            continue
    return ""


def _show(value: Any) -> str:
    """One short line showing an input or a result."""
    if isinstance(value, tuple):
        return ", ".join(_show(v) for v in value)
    try:
        array = np.asarray(value, dtype=float)
    except Exception:
        return _repr(value)  # a string, a skeleton, ...
    text = np.array2string(array, separator=", ", formatter={"float_kind": _number})
    return _shorten(" ".join(text.split()))


def _number(x: float) -> str:
    return f"{0.0 if abs(x) < 1e-12 else x:.4g}"  # 4 digits, and no "-0" for rounding noise


def _repr(value: Any) -> str:
    try:
        return _shorten(repr(value))
    except Exception:  # the student's object cannot even show itself
        return f"a {type(value).__name__}"


def _shorten(text: str, limit: int = 120) -> str:
    return text if len(text) <= limit else text[: limit - 1] + "…"
