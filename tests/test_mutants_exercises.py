"""Tests that kill the mutation-testing survivors of the exercise checkers (issue 16).

Every checker of chapters 01–11 must reject a near miss and accept a right answer in another
form. ``tests/test_exercises.py`` does it by name for each checker that compares the student's
result itself; the few that wrap the student's function or compare through ``compare_as`` have
theirs in the chapter's test file, listed here so that a new one cannot slip through.
"""

from __future__ import annotations

import importlib
import re
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

from qanim import Quaternion, constraints, euler
from qanim.exercises import ch01, ch02, ch03, ch05, ch06, ch07, ch09, ch10, check
from tests.test_exercises import CHECKERS, DIRECT, unsolved

# checker -> the test file with its near miss and its right answer in another form
INDIRECT = {
    "check_short_way": "tests/test_exercises_ch01_03.py",
    "check_locked_angles": "tests/test_exercises.py",
    "check_hand_rotation": "tests/test_exercises_ch04_05_08.py",
    "check_local_from_world": "tests/test_exercises_ch04_05_08.py",
    "check_clamp_far": "tests/test_exercises_ch07.py",  # any rotation the clamp holds far off
    "check_elbow_singularities": "tests/test_exercises_ch10.py",  # any angles of the turns
    "check_null_direction": "tests/test_exercises_ch10.py",  # any multiple of the direction
    "check_blend_two": "tests/test_exercises_ch11.py",  # compared by the points it moves
}


def test_every_checker_of_every_chapter_has_a_near_miss_and_another_form():
    chapters = {checker.__module__.rsplit(".", 1)[-1] for checker in CHECKERS}
    notebooks = sorted(Path(__file__).parent.parent.glob("chapters/[0-9][0-9]-*.ipynb"))
    assert chapters == {f"ch{p.name[:2]}" for p in notebooks}
    indirect = {checker.__name__ for checker in CHECKERS if checker not in DIRECT}
    assert indirect == set(INDIRECT)


# ---- the framework's verdicts, word for word where a student reads them -------------------------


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


# ---- typical mistakes written as a student would, not taken from the checker --------------------
# (a test that feeds a checker its own diagnosis function cannot see a mutant in that function)

UPPER, FORE = ch01.UPPER, ch01.FORE


def _wrap(angle):
    return np.pi - np.mod(np.pi - np.asarray(angle, float), 2 * np.pi)


def _twist_z(q):
    return 2 * np.arctan2(q[3], q[0])


def _log_by_arcsin(q):
    v = np.asarray(q[1:], float)
    s = np.linalg.norm(v)
    return np.r_[0.0, np.arcsin(s) * v / s] if s else np.zeros(4)


def _slerp_as_given(q0, q1, t):  # the textbook formula without the short-way flip
    theta = np.arccos(np.clip(q0 @ q1, -1.0, 1.0))
    return (np.sin((1 - t) * theta) * q0 + np.sin(t * theta) * q1) / np.sin(theta)


def _hermite_at_raw_time(p0, p1, m0, m1, t):
    u = min(max(t, 0.0), 1.0)
    return (2 * u**3 - 3 * u**2 + 1) * p0 + (3 * u**2 - 2 * u**3) * p1 + (
        (u**3 - 2 * u**2 + u) * m0 + (u**3 - u**2) * m1
    )


def _by_hand(times, keys, t):
    """The linear in-between written out (``np.interp`` is refused by the checker)."""
    k = min(max(int(np.searchsorted(times, t)), 1), len(times) - 1)
    u = min(max((t - times[k - 1]) / (times[k] - times[k - 1]), 0.0), 1.0)
    return keys[k - 1] + u * (keys[k] - keys[k - 1])


MISTAKES = [
    (  # the forearm's angle taken as θ₂ alone / as changing at θ̇₂ only
        ch01.check_hand_velocity,
        lambda a, b, ra, rb: ra * UPPER * np.array([-np.sin(a), np.cos(a)])
        + rb * FORE * np.array([-np.sin(a + b), np.cos(a + b)]),
        "also swings the forearm",
    ),
    (
        ch01.check_hand_velocity,
        lambda a, b, ra, rb: ra * UPPER * np.array([-np.sin(a), np.cos(a)])
        + rb * FORE * np.array([-np.sin(b), np.cos(b)]),
        "points at θ₁+θ₂, not at θ₂",
    ),
    (
        ch01.check_keyed_inbetween,
        lambda times, keys, t: _by_hand(np.linspace(times[0], times[-1], len(keys)), keys, t),
        "not equally spaced",
    ),
    (
        ch01.check_keyed_inbetween,
        lambda times, keys, t: keys[max(0, int(np.searchsorted(times, t, side="right")) - 1)],
        "holds the previous key",
    ),
    (
        ch02.check_zyx_angles,
        lambda r: euler.from_matrix(r, "ZYX") * [1, -1, 1],
        None,
    ),
    (
        ch07.check_other_representative,
        lambda e: _wrap([e[0] + np.pi, np.pi - e[1], e[2] + np.pi]),
        "rule for Tait–Bryan orders",
    ),
    (
        ch07.check_other_representative,
        lambda e: _wrap([e[0] + np.pi, -e[1], e[2]]),
        "the last angle turns by π too",
    ),
    (
        ch07.check_other_representative,
        lambda e: np.array([e[0] + np.pi, -e[1], e[2] + np.pi]),
        "wrap each angle",
    ),
    (
        ch07.check_hinge_distance,
        lambda q, low, high: Quaternion(q).angle_to(
            Quaternion.from_axis_angle([0, 0, 1], np.clip(_wrap(_twist_z(q)), low, high))
        ),
        "np.clip measures along a line",
    ),
    (
        ch07.check_hinge_distance,
        lambda q, low, high: Quaternion(q).angle_to(Quaternion.from_axis_angle(
            [0, 0, 1], constraints.clamp_angle(np.arctan2(q[3], q[0]), low, high))),
        "half the twist",
    ),
    (
        ch07.check_hinge_distance,
        lambda q, low, high: 2 * np.arccos(np.clip(
            q @ Quaternion.from_axis_angle(
                [0, 0, 1], constraints.clamp_angle(_twist_z(q), low, high)).array, -1, 1)),
        "with the absolute value",
    ),
    (  # about the world's z instead of the body's: "first x, then z" as z · x
        ch05.check_compose,
        lambda a, b: (Quaternion.from_axis_angle([0, 0, 1], b)
                      * Quaternion.from_axis_angle([1, 0, 0], a)).array,
        "world",
    ),
    (ch05.check_log, lambda q: _log_by_arcsin(q), "use atan2(|v|, w)"),
    (ch06.check_slerp, lambda q0, q1, t: _slerp_as_given(q0, q1, t), "take the short way"),
    (  # the basis at the time itself, clamped to the unit interval like a segment parameter
        ch09.check_hermite_inbetween,
        lambda p0, p1, m0, m1, t0, t1, t: _hermite_at_raw_time(p0, p1, m0, m1, t),
        "not at the time t",
    ),
    (ch10.check_elbow_singularities, lambda l1, l2: [0], "folded back"),
    (ch10.check_damped_steps, lambda s, lam, shrink: (lam**2 / (s**2 + lam**2), 61), "short"),
    (ch10.check_null_direction, lambda b: [1, 0, 1], "at b = −90°"),
]


@pytest.mark.parametrize(("checker", "wrong", "words"), MISTAKES)
def test_a_typical_mistake_written_by_hand_gets_its_own_hint(checker, wrong, words):
    verdict = checker(wrong)
    assert verdict.status == "wrong", verdict
    generic = checker(lambda *args: np.full(17, 7.0)).hint  # no diagnosis has 17 numbers
    assert verdict.hint != generic  # a diagnosis, not the general hint
    if words:
        assert words in verdict.hint, verdict.hint


# ---- the framework: references, comparisons and diagnoses in every form they come ---------------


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


@pytest.mark.parametrize("checker", CHECKERS, ids=lambda checker: checker.__name__)
def test_every_checker_titles_its_verdict_and_hints_at_an_undiagnosed_wrong_answer(checker):
    verdict = checker(lambda *args: np.full(17, 7.0))  # no reference or mistake has 17 numbers
    assert verdict.status == "wrong"
    title = verdict.exercise
    assert isinstance(title, str) and title[:1].isupper() and title != title.upper(), title
    assert isinstance(verdict.hint, str) and len(verdict.hint) > 20, verdict.hint


# ---- the framework: what a student reads, sentence by sentence ----------------------------------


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


# ---- every checker's words: a title, a general hint, the diagnoses' explanations ----------------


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


def test_a_hand_velocity_with_both_signs_flipped_gets_its_own_hint():
    # not the forearm mistake's explanation: at the first input only the elbow turns, and
    # there the flipped answer is the derivative with its signs flipped
    def right(a, b, ra, rb):
        return ra * UPPER * np.array([-np.sin(a), np.cos(a)]) + (ra + rb) * FORE * np.array(
            [-np.sin(a + b), np.cos(a + b)]
        )

    assert ch01.check_hand_velocity(right)
    flipped = ch01.check_hand_velocity(lambda *args: -right(*args))
    generic = ch01.check_hand_velocity(lambda *args: np.full(17, 7.0)).hint
    assert flipped.status == "wrong" and "every sign is flipped" in flipped.hint, flipped
    assert "also swings" not in flipped.hint and generic != flipped.hint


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
