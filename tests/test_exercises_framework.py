"""The checking framework (qanim.exercises.framework): verdicts, comparisons, diagnoses and what
a student reads, word for word, on made-up exercises."""

from __future__ import annotations

import math
import time
import warnings

import numpy as np
import pytest

from qanim import Quaternion
from qanim import euler as qeuler
from qanim.exercises import (
    Verdict,
    ch05,
    check,
)
from tests.checkers import BrokenError, BrokenRepr, Unreadable, unsolved


def good_product(p, q):
    w1, v1, w2, v2 = p[0], p[1:], q[0], q[1:]
    return np.r_[w1 * w2 - v1 @ v2, w1 * v2 + w2 * v1 + np.cross(v1, v2)]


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


def test_case_values_reach_the_student_as_the_types_a_student_writes_for():
    q = Quaternion.from_axis_angle([0, 0, 1], 0.5)
    case = (1, 0.5, np.float64(2.0), np.int64(2), [1, 2, 3], np.array(3.0), "XYZ", q, np.True_)
    received = []
    check("types", lambda *args: received.extend(args) or 0.0, lambda *args: 0.0, [case])
    types = [type(value) for value in received]
    assert types == [int, float, float, int, np.ndarray, float, str, Quaternion, bool]
    assert received[4].dtype == np.float64 and received[7] is not q and received[7] == q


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
    ([0, 0, BrokenRepr(), 1], "contains a BrokenRepr"),
    ([[0, 0], [0]], "NumPy cannot read"),
    (Unreadable(), "Unreadable that NumPy cannot read (RuntimeError: cannot be an array)"),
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
    broken = product_check(lambda p, q: (_ for _ in ()).throw(BrokenError()))
    assert broken.status == "wrong" and broken.message.endswith("raised BrokenError")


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


ONES = (np.ones(2),)


def _identity_check(student, cases=(ONES,), **options):
    return check("demo", student, lambda x: x, list(cases), **options)


def test_a_correct_verdict_counts_the_inputs_and_a_stub_says_what_to_do():
    right = _identity_check(lambda x: x, cases=[(np.ones(2),), (np.zeros(3),), (2.0,)])
    assert right.message == "all 3 test inputs agree with the reference."
    assert str(right) == "✔ Correct — demo: all 3 test inputs agree with the reference."
    stub = _identity_check(unsolved)
    assert stub.message == "replace `raise NotImplementedError` with your code."
    assert str(stub).startswith("… Not yet solved — demo: ")


def test_how_far_off_is_said_only_for_a_near_miss():
    near = _identity_check(lambda x: x + 1e-4)
    assert near.message.endswith("(off by 0.0001, more than the 1e-09 allowed)")
    assert str(near).startswith("✘ Not quite — demo: on input [1, 1]: ")
    assert "off by" not in _identity_check(lambda x: x + 0.5).message
    assert "off by 0.009" in _identity_check(lambda x: x + 0.009).message


def test_numbers_are_shown_with_four_digits_and_rounding_noise_as_zero():
    verdict = _identity_check(lambda x: np.r_[-1e-13, 1.23456], cases=[(np.r_[0.0, 2.0],)])
    assert verdict.message == "on input [0, 2]: expected [0, 2], got [0, 1.235]"


def test_a_long_result_is_shortened_to_one_line_of_120_characters():
    verdict = _identity_check(lambda x: -x, cases=[(np.arange(100.0),)])
    shown = verdict.message.split(": ", 1)[0]
    assert shown.endswith("…") and len(shown) == len("on input ") + 120


def test_a_function_that_takes_too_long_is_stopped_at_the_given_time_limit():
    def sleeps(x):
        time.sleep(5)

    started = time.perf_counter()
    verdict = _identity_check(sleeps, time_limit=0.05)
    assert time.perf_counter() - started < 2
    assert verdict.message == (
        "your function did not return within 0.05 s on input [1, 1]: an infinite loop?"
    )


def test_a_checker_with_no_arguments_says_so():
    verdict = check("constant", lambda: 2.0, lambda: 1.0, [()])
    assert verdict.message == "with no arguments: expected 1, got 2"


def test_the_html_of_a_verdict_without_a_hint_ends_with_its_message():
    html = _identity_check(lambda x: x)._repr_html_()
    assert "Hint" not in html and html.endswith("all 1 test inputs agree with the reference.</div>")


def test_references_and_compare_as_may_give_any_real_numbers():
    from fractions import Fraction

    assert check("fractions", lambda: 0.5, lambda: Fraction(1, 2), [()])
    assert check("compare", lambda: 0.5, lambda: 0.5, [()], compare_as=lambda r: Fraction(1, 2))
    assert check("empty", lambda: [], lambda: [], [()])  # no entries: nothing is off


def test_a_compare_as_that_fails_names_the_result_and_the_error():
    def refuse(result):
        raise ValueError("not a rotation")

    verdict = check("compare", lambda: [1, 2], lambda: 0.0, [()], compare_as=refuse)
    assert verdict.message == (
        "with no arguments: your result [1, 2] cannot be used: ValueError: not a rotation"
    )


def test_a_number_too_large_for_a_float_is_said_in_words():
    verdict = check("huge", lambda: [10**400], lambda: [1.0], [()])
    assert verdict.message == "with no arguments: your result has a number too large for a float"


def test_infinite_references_give_a_verdict_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        verdict = check("inf", lambda: [np.inf, 1.0], lambda: [np.inf, 1.0], [()])
    assert verdict.status in ("correct", "wrong")


def test_a_diagnosis_is_recognised_within_the_tolerance_inclusive_like_a_right_answer():
    # 0.5 and 1.5 are exact in binary: the result is exactly atol away from the mistake
    verdict = check(
        "demo", lambda x: x + 1.5, lambda x: x, [(1.0,)], atol=0.5,
        diagnoses=[(lambda x: x + 1.0, "added one")],
    )
    assert verdict.hint == "added one"
    assert check("demo", lambda x: x + 0.5, lambda x: x, [(1.0,)], atol=0.5)


@pytest.mark.parametrize(
    ("result", "sentence"),
    [
        (None, "your function returned None — did you forget `return`?"),
        (5j, "your result has complex numbers (like 5j); the answer is real."),
        (True, "your result is True/False; expected numbers."),
        (np.array(["1", "2"]), "expected an array of numbers, got ndarray of <U1"),
        ([np.nan, 1.0], "your result contains NaN or infinity: [nan, 1]"),
    ],
    ids=["None", "complex", "bool", "text array", "NaN"],
)
def test_a_result_that_is_not_real_numbers_gets_one_whole_sentence(result, sentence):
    verdict = check("demo", lambda: result, lambda: [1.0, 1.0], [()])
    assert verdict.message == f"with no arguments: {sentence}"


def test_each_case_can_have_its_own_tolerance():
    """A tolerance per case: 1e-6 off passes where 1e-5 is allowed, not where 1e-9 is."""
    cases = [(1.0,), (2.0,)]
    loose_second = check("demo", lambda x: x + (1e-6 if x == 2.0 else 0.0), lambda x: x, cases,
                         atol=[1e-9, 1e-5])
    assert loose_second.status == "correct"
    tight_second = check("demo", lambda x: x + 1e-6, lambda x: x, cases, atol=[1e-5, 1e-9])
    assert tight_second.status == "wrong" and "on input 2" in tight_second.message
    assert "1e-09 allowed" in tight_second.message
    with pytest.raises(ValueError, match="atol: expected one tolerance per case"):
        check("demo", lambda x: x, lambda x: x, cases, atol=[1e-9])


def test_none_where_the_answer_is_nan_is_told_to_return_nan():
    """A function that returns None for "no answer" did return: it is asked for NaN instead."""
    verdict = check("demo", lambda: None, lambda: np.nan, [()])
    assert verdict.message == ('with no arguments: your function returned None where the answer '
                               'is NaN: return `np.nan` (a number) for "no answer".')
    assert "forget" not in verdict.message


def test_a_wrong_answer_without_a_hint_or_diagnosis_shows_no_hint():
    verdict = _identity_check(lambda x: -x)
    assert verdict.hint == "" and "Hint" not in str(verdict)


def test_a_reference_of_fractions_is_compared_as_numbers():
    from fractions import Fraction

    nan = check("demo", lambda: [np.nan], lambda: [Fraction(1, 2)], [()])
    assert nan.message == "with no arguments: your result contains NaN or infinity: [nan]"
    assert check("demo", lambda: [-0.5], lambda: [Fraction(1, 2)], [()], up_to_sign=True)


def test_each_call_gets_its_own_deep_copy_of_an_input():
    def changes_its_input(table):  # a student's function that appends to its argument
        total = sum(table["x"])
        table["x"].append(100.0)
        return total

    case = ({"x": [1.0, 2.0]},)
    assert check("copy", changes_its_input, lambda table: sum(table["x"]), [case])
    assert case == ({"x": [1.0, 2.0]},)


def test_booleans_reach_the_functions_as_booleans():
    seen = []
    check("flag", lambda b: seen.append(b) or 1.0, lambda b: 1.0, [(True,), (np.bool_(False),)])
    assert seen == [True, False] and all(type(flag) is bool for flag in seen)


def test_inputs_that_are_not_numbers_are_shown_as_python_writes_them():
    text = check("text", lambda s: 0.0, lambda s: 1.0, [("ZY",)])
    assert text.message == "on input 'ZY': expected 1, got 0"
    mixed = check("mixed", lambda v: 0.0, lambda v: 1.0, [(["x", 1],)])
    assert mixed.message == "on input ['x', 1]: expected 1, got 0"


def test_the_thresholds_of_what_is_shown_are_exclusive():
    # rounding noise is below 1e-12; "off by" is said below 1e-2; a line of 120 fits
    shown = _identity_check(lambda x: np.r_[1e-12, 9.9e-13], cases=[(np.r_[1.0, 1.0],)])
    assert shown.message.endswith("got [1e-12, 0]")
    assert "off by" not in _identity_check(lambda x: x + 0.01, cases=[(0.0,)]).message
    forty = _identity_check(lambda x: -x, cases=[(np.ones(40),)])  # "[1, 1, …, 1]": 120
    assert forty.message.startswith("on input [" + ", ".join(["1"] * 40) + "]: ")
