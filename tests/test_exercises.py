"""Each checker accepts a correct answer and rejects the typical wrong ones, with a hint.

Then, for every checker (found by name, so new exercises are covered too): a near-miss wrong
answer is rejected, its stated tolerance is the one used, its reference in another form is
accepted, its arguments arrive as natural Python/NumPy types; and the framework's verdicts for
junk results, student exceptions, stubs in helpers and functions that never return.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import json
import math
import pkgutil
import re
import signal
import sys
import threading
import time
import warnings
from pathlib import Path
from unittest import mock

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import array_shapes, arrays

import qanim.exercises
from qanim import Quaternion
from qanim import euler as qeuler
from qanim.exercises import (
    Verdict,
    ch03,
    ch05,
    ch06,
    ch07,
    check,
    framework,
)
from qanim.exercises.time_limit import TimeUp, time_limit


def good_product(p, q):
    w1, v1, w2, v2 = p[0], p[1:], q[0], q[1:]
    return np.r_[w1 * w2 - v1 @ v2, w1 * v2 + w2 * v1 + np.cross(v1, v2)]


def unsolved(*args):
    raise NotImplementedError


def product_check(student, **options):
    """The Hamilton product, checked on the test's own cases (a chapter may change its own);
    ``options`` go to ``check`` (hint, diagnoses)."""
    cases = [([0, 1, 0, 0], [0, 0, 1, 0]), ([1, 2, 3, 4], [1, 0, 2, 0])]
    reference = lambda p, q: (Quaternion(p) * Quaternion(q)).array  # noqa: E731
    return check("product", student, reference, cases, **options)


def diagnosed_product_check(student):
    """``product_check`` with a hint and one diagnosed mistake, ``q p`` for ``p q``."""
    return product_check(
        student,
        hint="w = w₁w₂ − v₁·v₂ and v = w₁v₂ + w₂v₁ + v₁×v₂.",
        diagnoses=[(lambda p, q: good_product(q, p), "you computed q p instead of p q.")],
    )


def test_a_checker_accepts_a_correct_answer_and_reports_the_stub():
    verdict = diagnosed_product_check(good_product)
    assert verdict and verdict.status == "correct"
    stub = diagnosed_product_check(unsolved)
    assert not stub and stub.status == "unsolved"
    assert "NotImplementedError" in stub.message


@pytest.mark.parametrize(
    "wrong, explanation",
    [
        (lambda p, q: good_product(q, p), "you computed q p instead of p q."),
        (lambda p, q: p * q, "w = w₁w₂"),  # elementwise: no diagnosis, the general hint
    ],
)
def test_a_wrong_answer_names_the_input_and_gives_a_hint(wrong, explanation):
    verdict = diagnosed_product_check(wrong)
    assert not verdict and verdict.status == "wrong"
    assert "on input" in verdict.message
    assert verdict.hint.startswith(explanation)


def test_student_errors_become_one_line_verdicts():
    def crashes(p, q):
        return p[7]

    verdict = product_check(crashes)
    assert verdict.status == "wrong" and "IndexError" in verdict.message
    assert "Traceback" not in str(verdict)


def test_shape_and_none_are_explained():
    def forgets_return(p, q):
        good_product(p, q)

    assert "forget `return`" in product_check(forgets_return).message
    assert "shape (4,), got shape (3,)" in product_check(lambda p, q: p[1:]).message
    assert "text 'one'" in product_check(lambda p, q: "one").message


def test_student_cannot_corrupt_the_reference_inputs():
    def mutates(p, q):
        p[:] = 0.0
        q[:] = 0.0
        return good_product(p, q)

    product_check(mutates)
    assert product_check(good_product)


def test_verdict_display():
    verdict = check("demo", lambda x: x, lambda x: x, [(np.ones(2),)])
    assert isinstance(verdict, Verdict) and "✔ Correct" in str(verdict)
    assert "demo" in verdict._repr_html_() and "<div" in verdict._repr_html_()
    wrong = check("demo", lambda x: -x, lambda x: x, [(np.ones(2),)], hint="negate <it>")
    assert "Hint: negate <it>" in str(wrong) and "&lt;it&gt;" in wrong._repr_html_()


# ---- the other chapters' checkers: reference accepted, typical mistakes explained ----------


def _matrix_by_products(q):
    """Columns q e_k q⁻¹ as lists, from Quaternion products (not ``to_matrix``/``rotate``)."""
    q = Quaternion(q)
    columns = [(q * Quaternion(0, *e) * q.inverse()).vector for e in np.eye(3)]
    return [list(row) for row in zip(*columns)]


LATER = [
    (
        ch03.check_locked_angles,
        lambda r: [0.0, 90.0 if r[2, 0] < 0 else -90.0,
                   np.rad2deg(np.arctan2(-r[0, 1], r[1, 1]))],
        lambda r: np.array([0.0, 90.0, 0.0]),
        "",
    ),
    (ch05.check_matrix, _matrix_by_products, lambda q: np.transpose(_matrix_by_products(q)),
     "row vectors"),
    (ch05.check_compose, ch05._x_then_body_z, ch05._x_then_world_z, "world"),
    (ch06.check_slerp, ch06._slerp, ch06._slide_slerp, "slide's formula"),
    (
        ch06.check_nlerp_speed,
        ch06._nlerp_speed,
        lambda theta, t: np.asarray(theta, float),
        "slerp's speed",
    ),
    (ch07.check_other_representative, ch07._other, ch07._tait_bryan_rule, "Tait–Bryan"),
    (ch07.check_hinge_distance, ch07._hinge_distance, ch07._clipped, "around the circle"),
]


@pytest.mark.parametrize(
    "checker, right, wrong, explanation", LATER, ids=lambda x: getattr(x, "__name__", "")
)
def test_later_checkers(checker, right, wrong, explanation):

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", qeuler.GimbalLockWarning)
        assert checker(right)
        verdict = checker(wrong)
    assert verdict.status == "wrong" and explanation in verdict.hint
    assert checker(unsolved).status == "unsolved"


# ---- every checker, found by name: near misses, tolerance, other forms, argument types -----


def _chapter_checkers() -> list:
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


def _recorded(checker) -> dict:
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


def _with_library(checker, student) -> Verdict:
    """``checker``'s cases, tolerance and hints on ``student``, with the library calls it
    refuses allowed: these tests feed it its own reference, which may call them."""
    return framework.check(**{**_recorded(checker), "student": student, "forbidden": ()})


def _compares_the_result_itself(checker) -> bool:
    """The student's function goes to ``check`` unwrapped and no ``compare_as`` is used."""
    spec = _recorded(checker)
    return spec["student"] is unsolved and spec["compare_as"] is None


CHECKERS = _chapter_checkers()
DIRECT = [checker for checker in CHECKERS if _compares_the_result_itself(checker)]
_name = lambda checker: checker.__name__  # noqa: E731
# the checkers on main when issue 16 asked for a near miss and another form for each, and
# that chapters still use (the later ones have theirs in tests/test_exercises_chNN.py)
EXISTING = {
    "check_compose", "check_locked_angles", "check_matrix", "check_nlerp_speed", "check_slerp"
}


def _nudged(value, by: float) -> np.ndarray:
    """``value`` with its last entry moved by ``by``: a near miss."""
    array = np.array(value, dtype=float)
    array.reshape(-1)[-1] += by
    return array


def test_every_existing_checker_is_found():
    names = {checker.__name__ for checker in CHECKERS}
    assert names >= {name for name in qanim.exercises.__all__ if name.startswith("check_")}
    # only check_locked_angles compares through compare_as (its near miss is tested below)
    assert {c.__name__ for c in DIRECT} >= (names & EXISTING) - {"check_locked_angles"}


@pytest.mark.parametrize("checker", DIRECT, ids=_name)
def test_every_checker_rejects_a_near_miss(checker):
    spec = _recorded(checker)
    reference = spec["reference"]
    verdict = _with_library(checker, lambda *args: _nudged(reference(*args), 1e-4))
    assert verdict.status == "wrong" and "expected" in verdict.message, verdict
    assert "off by 0.0001" in verdict.message
    if spec["up_to_sign"]:
        assert not _with_library(checker, lambda *args: -_nudged(reference(*args), 1e-4))


@pytest.mark.parametrize("checker", DIRECT, ids=_name)
def test_every_checker_uses_its_stated_tolerance(checker):
    """Half the tolerance passes everywhere, twice it fails somewhere (a per-case tolerance:
    half the tightest, twice the loosest)."""
    spec = _recorded(checker)
    reference, atol = spec["reference"], np.asarray(spec["atol"], float)
    assert _with_library(checker, lambda *args: _nudged(reference(*args), atol.min() / 2))
    assert not _with_library(checker, lambda *args: _nudged(reference(*args), 2 * atol.max()))


@pytest.mark.parametrize("checker", DIRECT, ids=_name)
def test_every_checker_accepts_its_reference_as_python_lists(checker):
    spec = _recorded(checker)
    reference = spec["reference"]
    as_lists = _with_library(checker, lambda *args: np.asarray(reference(*args), float).tolist())
    assert as_lists, as_lists
    if spec["up_to_sign"]:
        assert _with_library(checker, lambda *args: (-np.asarray(reference(*args), float)).tolist())


@pytest.mark.parametrize("checker", CHECKERS, ids=_name)
def test_every_checker_passes_natural_argument_types(checker):
    spec = _recorded(checker)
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


def test_case_values_reach_the_student_as_the_types_a_student_writes_for():
    q = Quaternion.from_axis_angle([0, 0, 1], 0.5)
    case = (1, 0.5, np.float64(2.0), np.int64(2), [1, 2, 3], np.array(3.0), "XYZ", q, np.True_)
    received = []
    check("types", lambda *args: received.extend(args) or 0.0, lambda *args: 0.0, [case])
    types = [type(value) for value in received]
    assert types == [int, float, float, int, np.ndarray, float, str, Quaternion, bool]
    assert received[4].dtype == np.float64 and received[7] is not q and received[7] == q


def _locked_angles_in_the_first_angle(R):
    """Another right answer at the lock: σ = 0, the turn in θ (the slide's fixed axes: at
    φ = ±90° R depends on σ ∓ θ)."""
    phi = 90 if R[2][0] < 0 else -90
    turn = math.degrees(math.atan2(-R[0][1], R[1][1]))
    return [-turn if phi > 0 else turn, phi, 0]


def _compose_quaternion(a, b):
    """A ``Quaternion`` (not its array), and the other sign: x, then the body's z."""
    qx = Quaternion.from_axis_angle([1, 0, 0], a)
    return -(qx * Quaternion.from_axis_angle([0, 0, 1], b))



def _slerp_by_hand(q0, q1, t):
    q1 = -q1 if q0 @ q1 < 0 else q1
    theta = 2 * math.atan2(np.linalg.norm(q1 - q0), np.linalg.norm(q1 + q0))
    if theta < 1e-8:
        return list((1 - t) * q0 + t * q1)
    return list((math.sin((1 - t) * theta) * q0 + math.sin(t * theta) * q1) / math.sin(theta))


# a right answer in another form for each checker of EXISTING
OTHER_FORMS = {
    "check_locked_angles": _locked_angles_in_the_first_angle,
    "check_matrix": _matrix_by_products,
    "check_compose": _compose_quaternion,
    "check_slerp": _slerp_by_hand,
    "check_nlerp_speed": lambda theta, t: (
        math.sin(theta) / (1 - 2 * t * (1 - t) * (1 - math.cos(theta)))
    ),
}
BY_NAME = {checker.__name__: checker for checker in CHECKERS}


@pytest.mark.parametrize("name, right", OTHER_FORMS.items())
def test_every_checker_accepts_a_right_answer_in_another_form(name, right):
    verdict = BY_NAME[name](right)
    assert verdict, verdict


def test_every_existing_checker_has_another_form():
    assert set(OTHER_FORMS) == EXISTING and EXISTING <= set(BY_NAME)


def _axis_rotation_by_list(axis, theta):
    """The issue's example: a correct solution that indexes a list with ``axis``."""
    c, s = math.cos(theta), math.sin(theta)
    matrices = [
        [[1, 0, 0], [0, c, -s], [0, s, c]],
        [[c, 0, s], [0, 1, 0], [-s, 0, c]],
        [[c, -s, 0], [s, c, 0], [0, 0, 1]],
    ]
    return matrices[axis]


def axis_rotation_check(student):
    """Issue 10's checker: the axis index of each case is an ``int`` (one a NumPy int)."""
    return check(
        "Single-axis rotation matrix",
        student,
        lambda axis, theta: Quaternion.from_axis_angle(np.eye(3)[axis], theta).to_matrix(),
        [(0, 0.5), (1, 0.5), (np.int64(2), 0.5), (1, -2.0), (0, np.pi)],
    )


def test_a_solution_that_indexes_a_list_with_an_int_argument_is_accepted():
    assert axis_rotation_check(_axis_rotation_by_list)
    xyz = check(
        "Intrinsic XYZ Euler matrix",
        lambda a, b, c: (
            np.array(_axis_rotation_by_list(0, a))
            @ _axis_rotation_by_list(1, b)
            @ _axis_rotation_by_list(2, c)
        ).tolist(),
        lambda a, b, c: qeuler.to_matrix([a, b, c], "XYZ"),
        [(0.3, 0.0, 0.0), (0.5, -0.7, 1.2), (2.0, 1.0, -2.5)],
    )
    assert xyz, xyz


def test_a_wrong_answer_where_either_sign_is_right_says_so():
    reference = _recorded(ch05.check_compose)["reference"]
    verdict = ch05.check_compose(lambda a, b: -_nudged(reference(a, b), 1e-4))
    assert "(or its negative), got" in verdict.message and "off by 0.0001" in verdict.message


def test_locked_angles_rejects_a_near_miss_and_a_forgotten_return():
    def chapter_solution(R):  # the slide's fixed axes: θ = 0, σ from column y
        phi = 90.0 if R[2, 0] < 0 else -90.0
        return np.array([0.0, phi, np.rad2deg(np.arctan2(-R[0, 1], R[1, 1]))])

    assert ch03.check_locked_angles(chapter_solution)
    verdict = ch03.check_locked_angles(lambda R: chapter_solution(R) + [0, 0, 1e-4])
    assert verdict.status == "wrong" and "expected" in verdict.message
    assert "returned None" in ch03.check_locked_angles(lambda R: None).message
    assert "cannot be used" in ch03.check_locked_angles(lambda R: [1.0, 2.0]).message


# ---- results that are not arrays of real numbers ------------------------------------------


class _Unreadable:
    """An object whose conversion to an array raises."""

    def __array__(self, dtype=None, copy=None):
        raise RuntimeError("cannot be an array")


class _BrokenRepr:
    def __repr__(self):
        raise RuntimeError("no repr")


class _BrokenError(Exception):
    def __str__(self):
        raise ValueError("no message either")


RIGHT_REAL_PART = np.r_[0.0, 0, 0, 1]  # i j = k: the first case of product_check

JUNK = [
    (RIGHT_REAL_PART + 5j, "complex numbers (like 5j); the answer is real"),  # the issue
    (RIGHT_REAL_PART + 0j, "the answer is real"),
    ([complex(c) for c in RIGHT_REAL_PART], "the answer is real"),
    (RIGHT_REAL_PART > 0.5, "True/False"),
    ("0, 0, 0, 1", "text"),
    (np.array(["0", "0", "0", "1"]), "array of numbers"),
    (b"0001", "text"),
    ({"w": 0}, "contains {'w': 0}"),
    ([0, 0, None, 1], "contains None"),
    ([0, 0, _BrokenRepr(), 1], "contains a _BrokenRepr"),
    ([[0, 0], [0]], "NumPy cannot read"),
    (_Unreadable(), "_Unreadable that NumPy cannot read (RuntimeError: cannot be an array)"),
    ([10**400, 0, 0, 1], "too large"),
    (np.r_[0.0, 0, 0, np.nan], "NaN or infinity"),
    (np.r_[0.0, np.inf, 0, 1], "NaN or infinity"),
    (np.r_[0.0, 0, 0, 1e300], "expected [0, 0, 0, 1], got"),
    (np.zeros(0), "shape (4,), got shape (0,)"),
    (np.zeros((4, 4)), "got shape (4, 4)"),
    (1.0, "got a single number"),
]


@pytest.mark.parametrize("junk, explanation", JUNK, ids=lambda x: type(x).__name__)
def test_results_that_are_not_real_numbers_get_a_verdict(junk, explanation):
    verdict = product_check(lambda p, q: junk)
    assert verdict.status == "wrong" and explanation in verdict.message, verdict
    assert verdict.message.startswith("on input [0, 1, 0, 0], [0, 0, 1, 0]: ")
    assert "\n" not in verdict.message


def test_a_quaternion_or_fractions_are_read_as_numbers():
    from fractions import Fraction

    assert product_check(lambda p, q: Quaternion(good_product(p, q)))
    exact = check("fractions", lambda: [Fraction(1, 2), Fraction(3, 4)], lambda: [0.5, 0.75], [()])
    assert exact


def test_student_exceptions_are_one_line_naming_input_and_exception():
    def multi_line(p, q):
        raise ValueError("first line\nsecond line")

    verdict = product_check(multi_line)
    assert verdict.message == (
        "on input [0, 1, 0, 0], [0, 0, 1, 0]: your function raised ValueError: first line"
    )
    broken = product_check(lambda p, q: (_ for _ in ()).throw(_BrokenError()))
    assert broken.status == "wrong" and broken.message.endswith("raised _BrokenError")


# ---- the untouched stub, and NotImplementedError anywhere else -----------------------------


def test_a_stub_left_in_a_helper_is_a_wrong_answer_naming_the_helper():
    def product(p, q):
        raise NotImplementedError

    def rotate(q, p):
        return product(product(q, np.r_[0.0, p]), np.r_[q[0], -q[1:]])[1:]

    def matrix(q):
        return np.column_stack([rotate(q, e) for e in np.eye(3)])

    assert product_check(product).status == "unsolved"
    verdict = ch05.check_matrix(matrix)
    assert verdict.status == "wrong"
    assert "raised NotImplementedError in `product` — is that one still a stub?" in verdict.message


def test_not_implemented_with_a_message_from_a_helper_shows_the_message():
    def helper(q):
        raise NotImplementedError("only unit quaternions")

    verdict = product_check(lambda p, q: helper(q))
    assert verdict.status == "wrong"
    assert "NotImplementedError: only unit quaternions in `helper`" in verdict.message


def test_not_implemented_on_a_later_input_is_a_wrong_answer():
    def elbow_angle(t):
        if t > 0:
            raise NotImplementedError
        return 10.0

    verdict = check("in-between", elbow_angle, lambda t: 10 + 80 * t, [(0.0,), (0.25,)])
    assert verdict.status == "wrong"
    assert verdict.message == "on input 0.25: your function raised NotImplementedError"


def test_a_stub_with_a_message_is_still_the_stub():
    def product(p, q):
        raise NotImplementedError("your code here")

    assert product_check(product).status == "unsolved"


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


# ---- functions that never return ----------------------------------------------------------


def spin(*args):
    while True:
        pass


def spin_on_one_line(*args):
    while True: pass  # noqa: E701  (no line events: only opcode tracing sees it)


def stubborn(*args):
    """A loop that swallows every ``Exception`` (the time limit is not one)."""
    while True:
        try:
            time.sleep(0.01)
        except Exception:
            pass


def test_the_default_time_limit_is_ten_seconds():
    assert framework.TIME_LIMIT == 10.0
    assert inspect.signature(framework.check).parameters["time_limit"].default is None


def test_a_function_that_never_returns_is_stopped_with_a_verdict_naming_the_input(monkeypatch):
    monkeypatch.setattr(framework, "TIME_LIMIT", 0.2)
    start = time.monotonic()
    verdict = product_check(spin)
    elapsed = time.monotonic() - start
    assert verdict.status == "wrong" and verdict.message == (
        "your function did not return within 0.2 s on input [0, 1, 0, 0], [0, 0, 1, 0]: "
        "an infinite loop?"
    )
    assert 0.2 <= elapsed < 2
    assert product_check(good_product)  # and the notebook goes on
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)  # no alarm left behind


def test_on_the_main_thread_even_a_long_sleep_is_stopped():
    start = time.monotonic()
    verdict = check("sleepy", lambda: time.sleep(30), lambda: 0.0, [()], time_limit=0.2)
    assert "did not return within 0.2 s" in verdict.message
    assert time.monotonic() - start < 2  # only the alarm can stop a call into C


def test_a_loop_that_catches_exceptions_is_stopped_too():
    verdict = check("stubborn", stubborn, lambda: 0.0, [()], time_limit=0.2)
    assert verdict.message == (
        "your function did not return within 0.2 s with no arguments: an infinite loop?"
    )


def test_the_time_limit_restores_the_previous_alarm_handler_and_timer():
    rang = []
    previous = signal.signal(signal.SIGALRM, lambda signum, frame: rang.append(signum))
    try:
        handler = signal.getsignal(signal.SIGALRM)
        signal.setitimer(signal.ITIMER_REAL, 5.0)
        assert not check("spin", spin, lambda: 0.0, [()], time_limit=0.1)
        assert check("quick", lambda: 0.0, lambda: 0.0, [()], time_limit=0.1)
        assert signal.getsignal(signal.SIGALRM) is handler
        remaining, interval = signal.getitimer(signal.ITIMER_REAL)
        assert 4.0 < remaining < 5.0 and interval == 0.0
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    assert not rang


def test_off_the_main_thread_a_trace_function_stops_pure_python_loops():
    outcome = {}

    def tracer(frame, event, arg):  # a debugger's or coverage's trace function
        return None

    def run():
        sys.settrace(tracer)
        before = sys.gettrace()
        outcome["spin"] = check("spin", spin, lambda: 0.0, [()], time_limit=0.2)
        outcome["one line"] = check("one", spin_on_one_line, lambda: 0.0, [()], time_limit=0.2)
        outcome["stubborn"] = check("stubborn", stubborn, lambda: 0.0, [()], time_limit=0.2)
        outcome["quick"] = check("quick", lambda: 0.0, lambda: 0.0, [()], time_limit=0.2)
        outcome["trace restored"] = before is tracer and sys.gettrace() is tracer
        sys.settrace(None)

    thread = threading.Thread(target=run, daemon=True)  # a daemon: a failure cannot hang pytest
    thread.start()
    thread.join(10)
    assert not thread.is_alive()
    assert "did not return within 0.2 s" in outcome["spin"].message
    assert "did not return within 0.2 s" in outcome["one line"].message
    assert "did not return within 0.2 s" in outcome["stubborn"].message
    assert outcome["quick"] and outcome["trace restored"]


def test_an_infinite_time_limit_is_no_limit():
    assert check("slow", lambda: time.sleep(0.05) or 1.0, lambda: 1.0, [()], time_limit=math.inf)


@pytest.mark.parametrize("seconds", [0.0, -1.0, float("nan")])
def test_a_time_limit_must_be_positive(seconds):
    with pytest.raises(ValueError, match="positive number of seconds"), time_limit(seconds):
        pass


def test_time_up_is_not_an_exception_a_student_catches():
    assert issubclass(TimeUp, BaseException) and not issubclass(TimeUp, Exception)


# ---- fuzz: whatever the student's function returns or raises, a verdict --------------------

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
    st.builds(_Unreadable),
    st.lists(st.builds(_BrokenRepr), min_size=1, max_size=3),
    st.builds(object),
    st.dictionaries(st.text(max_size=2), st.integers(), max_size=2),
)
_ERRORS = st.sampled_from(
    [ValueError("bad\nvalue"), ZeroDivisionError(), KeyError(3), RecursionError(), _BrokenError()]
)


@given(checker=st.sampled_from(CHECKERS), junk=_JUNK)
def test_fuzz_junk_results_always_get_a_wrong_verdict(checker, junk):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # and nothing leaks a warning into the notebook
        verdict = checker(lambda *args: junk)
    assert verdict.status == "wrong", verdict
    assert verdict.message.startswith("on input") and "\n" not in verdict.message
    assert str(verdict) and verdict._repr_html_()


@given(checker=st.sampled_from(CHECKERS), error=_ERRORS)
def test_fuzz_student_exceptions_always_get_a_one_line_verdict(checker, error):
    def raises(*args):
        raise error

    verdict = checker(raises)
    assert verdict.status == "wrong" and f"raised {type(error).__name__}" in verdict.message
    assert "\n" not in verdict.message


# ---- refused library calls, recognised mistakes, answers that say "no such angle" ----------


class _Library:
    @staticmethod
    def solve(x):
        return 2 * x

    @classmethod
    def make(cls, x):
        return 3 * x


def test_a_forbidden_call_is_a_wrong_answer_naming_it_and_the_library_comes_back():
    for name in ("solve", "make"):
        verdict = check("twice", lambda x, n=name: getattr(_Library, n)(x) * 0 + 2 * x,
                        lambda x: 2 * x, [(1.0,)], forbidden=[(_Library, name)])
        assert verdict.status == "wrong" and f"_Library.{name}" in verdict.message, verdict
        assert not verdict.hint  # the message says it all
    assert _Library.solve(2.0) == 4.0 and _Library.make(2.0) == 6.0  # restored
    assert check("twice", lambda x: 2 * x, lambda x: 2 * x, [(1.0,)],
                 forbidden=[(_Library, "solve")])


def test_a_recognizer_sees_the_raw_answer_and_a_broken_test_is_no_match():
    recognizers = [(lambda got, x: 1 / 0, "never"), (lambda got, x: got[0] == -x, "negated")]
    verdict = check("echo", lambda x: [-x], lambda x: [x], [(2.0,)], recognizers=recognizers,
                    hint="general")
    assert verdict.hint == "negated"
    assert check("echo", lambda x: [5.0], lambda x: [x], [(2.0,)], recognizers=recognizers,
                 hint="general").hint == "general"


def test_a_diagnosis_matches_either_sign_when_the_answer_may_have_either():
    verdict = check("sign", lambda x: [-x, 1.0], lambda x: [x, x], [(2.0,)], up_to_sign=True,
                    diagnoses=[(lambda x: [x, -1.0], "mirrored")])
    assert verdict.hint == "mirrored"


def test_nan_agrees_with_nan_and_only_with_nan():
    reference = lambda x: np.nan if x > 1 else x  # noqa: E731
    assert check("nan", reference, reference, [(0.5,), (2.0,)])
    assert not check("nan", lambda x: x, reference, [(0.5,), (2.0,)])
    assert not check("nan", lambda x: np.nan, reference, [(0.5,), (2.0,)])
