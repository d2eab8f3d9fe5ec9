"""Every checker of every chapter, by one generic test over the chapters' tables.

The rows of ``ANSWERS`` in each ``tests/test_chapterNN.py`` (found by a glob) plus a stub for
every checker (found by name in ``qanim.exercises.chNN``) each get the verdict their kind
says; every checker must have a right answer in another form, a typical mistake and a near
miss (made here from its reference when the checker compares the result itself). Then, for
every checker: its stated tolerance is the one used, its reference is accepted as lists, its
arguments arrive as natural Python/NumPy types, its words are sentences a student can read,
any junk or exception gets a one-line verdict, and the chapters' stubs are recognised.
"""

from __future__ import annotations

import ast
import importlib
import json
import re
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import array_shapes, arrays

import qanim.exercises
from qanim import euler as qeuler
from qanim.exercises import (
    ch01,
    ch03,
    ch05,
    check,
)
from tests.checkers import (
    CHECKERS,
    DIRECT,
    MISTAKE,
    NEAR_MISS,
    RIGHT,
    STUB,
    VERDICT,
    Answer,
    BrokenError,
    BrokenRepr,
    Unreadable,
    nudged,
    recorded,
    unsolved,
    with_library,
)

TESTS = Path(__file__).parent
TABLES = {
    path.stem[-2:]: importlib.import_module(f"tests.{path.stem}").ANSWERS
    for path in sorted(TESTS.glob("test_chapter[0-9][0-9].py"))
}
ANSWERS = [answer for table in TABLES.values() for answer in table] + [
    Answer(checker, "stub", unsolved, STUB, "NotImplementedError") for checker in CHECKERS
]
BY_NAME = {checker.__name__: checker for checker in CHECKERS}
_name = lambda checker: checker.__name__  # noqa: E731


def _generic_hint(checker) -> str:
    return checker(lambda *args: np.full(17, 7.0)).hint  # no reference or mistake has 17 numbers


@pytest.mark.parametrize(
    "answer", ANSWERS, ids=[f"{a.checker.__name__}-{a.what}" for a in ANSWERS]
)
def test_each_answer_gets_its_verdict(answer):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", qeuler.GimbalLockWarning)
        verdict = answer.checker(answer.answer)
    assert verdict.status == VERDICT[answer.kind], verdict
    assert answer.says in verdict.hint or answer.says in verdict.message, verdict
    if answer.own_hint:
        assert verdict.hint != _generic_hint(answer.checker), "a diagnosis, not the general hint"


def test_the_tables_are_the_chapters_and_name_only_their_own_checkers():
    notebooks = sorted(TESTS.parent.glob("chapters/[0-9][0-9]-*.ipynb"))
    assert set(TABLES) == {p.name[:2] for p in notebooks}
    for chapter, table in TABLES.items():
        assert {a.checker.__module__ for a in table} <= {f"qanim.exercises.ch{chapter}"}, chapter


@pytest.mark.parametrize("checker", CHECKERS, ids=_name)
def test_every_checker_has_a_right_answer_in_another_form_a_typical_mistake_and_a_near_miss(
    checker,
):
    kinds = [a.kind for a in ANSWERS if a.checker is checker]
    assert RIGHT in kinds and STUB in kinds, kinds
    assert any(a.kind == MISTAKE and a.says for a in ANSWERS if a.checker is checker), (
        "no typical mistake with the words of its hint"
    )
    assert NEAR_MISS in kinds or checker in DIRECT, "no near miss (the checker wraps the answer)"


def test_every_exported_checker_is_found():
    names = {checker.__name__ for checker in CHECKERS}
    assert names >= {name for name in qanim.exercises.__all__ if name.startswith("check_")}


@pytest.mark.parametrize("checker", CHECKERS, ids=_name)
def test_the_verdict_is_the_same_on_every_call(checker):
    """A checker's cases are fixed: the same answer gets the same verdict, word for word."""
    wrong = lambda *args: np.zeros(3)  # noqa: E731
    assert len({str(checker(wrong)) for _ in range(3)}) == 1


@pytest.mark.parametrize("checker", DIRECT, ids=_name)
def test_every_checker_rejects_a_near_miss(checker):
    spec = recorded(checker)
    reference = spec["reference"]
    verdict = with_library(checker, lambda *args: nudged(reference(*args), 1e-4))
    assert verdict.status == "wrong" and "expected" in verdict.message, verdict
    assert "off by 0.0001" in verdict.message
    if spec["up_to_sign"]:
        assert not with_library(checker, lambda *args: -nudged(reference(*args), 1e-4))


@pytest.mark.parametrize("checker", DIRECT, ids=_name)
def test_every_checker_uses_its_stated_tolerance(checker):
    """Half the tolerance passes everywhere, twice it fails somewhere (a per-case tolerance:
    half the tightest, twice the loosest)."""
    spec = recorded(checker)
    reference, atol = spec["reference"], np.asarray(spec["atol"], float)
    assert with_library(checker, lambda *args: nudged(reference(*args), atol.min() / 2))
    assert not with_library(checker, lambda *args: nudged(reference(*args), 2 * atol.max()))


@pytest.mark.parametrize("checker", DIRECT, ids=_name)
def test_every_checker_accepts_its_reference_as_python_lists(checker):
    spec = recorded(checker)
    reference = spec["reference"]
    as_lists = with_library(checker, lambda *args: np.asarray(reference(*args), float).tolist())
    assert as_lists, as_lists
    if spec["up_to_sign"]:
        assert with_library(checker, lambda *args: (-np.asarray(reference(*args), float)).tolist())


@pytest.mark.parametrize("checker", CHECKERS, ids=_name)
def test_every_checker_passes_natural_argument_types(checker):
    spec = recorded(checker)
    seen = []

    def spy(*args):
        seen.append(args)
        raise RuntimeError("recorded")

    for case in spec["cases"]:
        check("spy", spy, spec["reference"], [case])
    assert len(seen) == len(spec["cases"])
    for value in (value for args in seen for value in args):
        assert not isinstance(value, np.generic), f"a NumPy scalar {value!r}"
        if isinstance(value, np.ndarray):
            assert value.ndim >= 1 and value.dtype == np.float64, repr(value)
        elif isinstance(value, (int, float)):
            assert not isinstance(value, bool)


CHAPTERS = sorted(Path(__file__).parents[1].glob("chapters/*.ipynb"))


def _stub_cells() -> list:
    """``(source, checker, function)`` of every exercise stub cell of the chapters."""
    stubs = []
    for path in CHAPTERS:
        for cell in json.loads(path.read_text(encoding="utf-8"))["cells"]:
            source = "".join(cell["source"])
            tags = cell.get("metadata", {}).get("tags", [])
            if "solution" not in tags and "raise NotImplementedError" in source:
                stubs += [
                    pytest.param(source, checker, function, id=f"{path.stem[:2]}-{checker}")
                    for checker, function in re.findall(r"(check_\w+)\((\w+)\)", source)
                ]
    return stubs


@pytest.mark.parametrize("source, checker, function", _stub_cells())
def test_every_chapter_stub_is_recognised_as_not_yet_solved(source, checker, function):
    kept = (ast.FunctionDef, ast.Import, ast.ImportFrom)  # not the cell's other statements
    cell = ast.Module([node for node in ast.parse(source).body if isinstance(node, kept)], [])
    namespace = {"np": np}
    exec(compile(cell, "<notebook cell>", "exec"), namespace)
    checker = namespace.get(checker) or BY_NAME[checker]
    verdict = checker(namespace[function])
    assert verdict.status == "unsolved", verdict


def test_every_chapter_has_stubs_to_recognise():
    assert {p.id[:2] for p in _stub_cells()} == {path.stem[:2] for path in CHAPTERS}


_NOT_FINITE = st.sampled_from([np.nan, np.inf, -np.inf, 1e300, -1e308])


_JUNK = st.one_of(
    st.none(),
    st.booleans(),
    st.text(max_size=6),
    st.binary(max_size=6),
    st.complex_numbers(allow_nan=True),
    st.integers(min_value=10**300, max_value=10**400),
    arrays(np.float64, array_shapes(min_dims=0, max_dims=3, min_side=0), elements=_NOT_FINITE),
    arrays(np.float64, array_shapes(min_dims=1, max_dims=3, min_side=0, max_side=0)),
    arrays(np.complex128, array_shapes(min_dims=0, max_dims=2, min_side=0)),
    arrays(np.bool_, array_shapes(min_dims=0, max_dims=2, min_side=0)),
    arrays("U3", array_shapes(min_dims=0, max_dims=2, min_side=0)),
    st.lists(st.one_of(st.none(), st.text(max_size=2), st.complex_numbers()), max_size=5),
    st.builds(Unreadable),
    st.lists(st.builds(BrokenRepr), min_size=1, max_size=3),
    st.builds(object),
    st.dictionaries(st.text(max_size=2), st.integers(), max_size=2),
)


_ERRORS = st.sampled_from(
    [ValueError("bad\nvalue"), ZeroDivisionError(), KeyError(3), RecursionError(), BrokenError()]
)


@given(checker=st.sampled_from(CHECKERS), junk=_JUNK)
def test_junk_results_always_get_a_wrong_verdict(checker, junk):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # and nothing leaks a warning into the notebook
        verdict = checker(lambda *args: junk)
    assert verdict.status == "wrong", verdict
    assert verdict.message.startswith("on input") and "\n" not in verdict.message
    assert str(verdict) and verdict._repr_html_()


@given(checker=st.sampled_from(CHECKERS), error=_ERRORS)
def test_student_exceptions_always_get_a_one_line_verdict(checker, error):
    def raises(*args):
        raise error

    verdict = checker(raises)
    assert verdict.status == "wrong" and f"raised {type(error).__name__}" in verdict.message
    assert "\n" not in verdict.message


@pytest.mark.parametrize("checker", CHECKERS, ids=lambda checker: checker.__name__)
def test_every_checker_titles_its_verdict_and_hints_at_an_undiagnosed_wrong_answer(checker):
    verdict = checker(lambda *args: np.full(17, 7.0))  # no reference or mistake has 17 numbers
    assert verdict.status == "wrong"
    title = verdict.exercise
    assert isinstance(title, str) and title[:1].isupper() and title != title.upper(), title
    assert isinstance(verdict.hint, str) and len(verdict.hint) > 20, verdict.hint


def _checker_call(checker, monkeypatch):
    """The arguments a checker hands to :func:`check` (recorded when it is called)."""
    module = importlib.import_module(checker.__module__)
    calls = []

    def recording(exercise, student, reference, cases, **options):
        calls.append((exercise, options))
        return check(exercise, student, reference, cases, **options)

    monkeypatch.setattr(module, "check", recording)
    checker(lambda *args: 0.0)
    assert len(calls) == 1
    return calls[0]


_UPPER, _LOWER = "A-ZΑ-Ω", "a-zα-ω"


_SHOUTED = re.compile(rf"[{_UPPER}]{{4,}}")  # a word in capitals (acronyms here are ≤ 3)


_GLUED = re.compile(rf"[{_UPPER}]{{2,}}[{_LOWER}]|[{_LOWER}][{_UPPER}]{{2,}}")  # "XXthe", "theXX"


@pytest.mark.parametrize("checker", CHECKERS, ids=lambda checker: checker.__name__)
def test_every_checkers_words_are_sentences_a_student_can_read(checker, monkeypatch):
    # the title is capitalised like a heading; a hint follows "Hint:" in the verdict, so it
    # starts in lower case or with a symbol and ends with a full stop or a question
    title, options = _checker_call(checker, monkeypatch)
    assert title[:1].isupper() and not _GLUED.search(title) and not _SHOUTED.search(title), title
    texts = [options["hint"], *(explanation for _, explanation in options.get("diagnoses", ()))]
    for text in texts:
        assert text[-1] in ".?", text
        assert not re.match(rf"[{_UPPER}]{{2}}", text), text
        assert not _SHOUTED.search(text) and not _GLUED.search(text), text


# a capital names a matrix (R, J) or a world axis (X) in these hints: "column k of r" is not it
NAMES = [
    (ch05.check_matrix, "column k of R", "(p R)"),
    (ch03.check_lost_direction, "every column of J", "world X is lost"),
    (ch01.check_hand_velocity, "−sin(θ₁+θ₂)(θ̇₁+θ̇₂)", None),
]


@pytest.mark.parametrize(("checker", "in_the_hint", "in_a_diagnosis"), NAMES)
def test_hints_name_matrices_and_axes_as_the_chapter_writes_them(
    checker, in_the_hint, in_a_diagnosis, monkeypatch
):
    _, options = _checker_call(checker, monkeypatch)
    assert in_the_hint in options["hint"]
    if in_a_diagnosis:
        assert any(in_a_diagnosis in text for _, text in options["diagnoses"])
