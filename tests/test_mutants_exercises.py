"""Tests that kill the mutation-testing survivors of the exercise checkers (issue 16).

Every checker of chapters 01–10 must reject a near miss and accept a right answer in another
form. ``tests/test_exercises.py`` does it by name for each checker that compares the student's
result itself; the few that wrap the student's function or compare through ``compare_as`` have
theirs in the chapter's test file, listed here so that a new one cannot slip through.
"""

from __future__ import annotations

from tests.test_exercises import CHECKERS, DIRECT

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
