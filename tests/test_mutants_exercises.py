"""Tests that kill the mutation-testing survivors of the exercise checkers (issue 16).

Every checker of chapters 01–10 must reject a near miss and accept a right answer in another
form. ``tests/test_exercises.py`` does it by name for each checker that compares the student's
result itself; the few that wrap the student's function or compare through ``compare_as`` have
theirs in the chapter's test file, listed here so that a new one cannot slip through.
"""

from __future__ import annotations

import time

import numpy as np

from qanim.exercises import check
from tests.test_exercises import CHECKERS, DIRECT, unsolved

# checker -> the test file with its near miss and its right answer in another form
INDIRECT = {
    "check_short_way": "tests/test_exercises_ch01_03.py",
    "check_locked_angles": "tests/test_exercises.py",
    "check_hand_rotation": "tests/test_exercises_ch04_05_08.py",
    "check_local_from_world": "tests/test_exercises_ch04_05_08.py",
}


def test_every_checker_of_every_chapter_has_a_near_miss_and_another_form():
    chapters = {checker.__module__.rsplit(".", 1)[-1] for checker in CHECKERS}
    assert chapters == {f"ch{n:02d}" for n in range(1, 11)}
    indirect = {checker.__name__ for checker in CHECKERS if checker not in DIRECT}
    assert indirect == set(INDIRECT)


# ---- the framework's verdicts, word for word where a student reads them --------------------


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
