"""Chapter 07's checkers: right answers in the forms a student writes pass, typical mistakes
are named with a hint that is true for them (the shared rules are in test_exercises.py)."""

from __future__ import annotations

import numpy as np
import pytest

from qanim import Quaternion
from qanim.constraints import clamp_angle, twist_angle
from qanim.exercises import ch07


def _wrap(angle):
    return np.pi - np.mod(np.pi - np.asarray(angle, float), 2 * np.pi)


# ---- exercise 1: the other ZXZ triple -----------------------------------------------------------


def other(angles):
    a, b, c = angles
    return _wrap([a + np.pi, -b, c + np.pi])


def other_minus(angles):
    a, b, c = angles
    return _wrap([a - np.pi, -b, c - np.pi])


def other_arctan2(angles):
    a, b, c = angles
    v = np.array([a + np.pi, -b, c + np.pi])
    return np.arctan2(np.sin(v), np.cos(v))


def other_middle_as_2pi(angles):
    a, b, c = angles
    return _wrap([a + np.pi, 2 * np.pi - b, c + np.pi])


# ---- exercise 2: how far from the nearest hinge angle -------------------------------------------


def hinge_by_hand(q, low, high):
    if q[0] < 0:
        q = -q
    tau, r = 2 * np.arctan2(q[3], q[0]), np.hypot(q[0], q[3])
    offset = np.mod(tau - low, 2 * np.pi)
    if offset <= high - low:
        phi = tau
    else:
        phi = low if 2 * np.pi - offset <= offset - (high - low) else high
    return 2 * np.arccos(min(1.0, r * abs(np.cos((phi - tau) / 2))))


def hinge_by_library(q, low, high):
    phi = clamp_angle(twist_angle(Quaternion(q), [0, 0, 1]), low, high)
    return Quaternion(q).angle_to(Quaternion.from_axis_angle([0, 0, 1], phi))


def hinge_by_acos(q, low, high):
    phi = clamp_angle(twist_angle(Quaternion(q), [0, 0, 1]), low, high)
    return 2 * np.arccos(min(1.0, abs(q @ Quaternion.from_axis_angle([0, 0, 1], phi).array)))


def hinge_by_search(q, low, high):
    phis = np.linspace(low, high, 200001)
    rotations = np.stack([np.cos(phis / 2), 0 * phis, 0 * phis, np.sin(phis / 2)], -1)
    return 2 * np.arccos(min(1.0, np.abs(rotations @ q).max()))


def hinge_degrees(q, low, high):
    return np.rad2deg(hinge_by_hand(q, low, high))


# ---- exercise 3: where the clamp is far from the nearest ----------------------------------------


def far(shoulder):
    return shoulder.rotation([30, 100, 120], degrees=True)


CASES = [
    (ch07.check_other_representative, other, "correct", None),
    (ch07.check_other_representative, other_minus, "correct", None),
    (ch07.check_other_representative, other_arctan2, "correct", None),
    (ch07.check_other_representative, other_middle_as_2pi, "correct", None),
    (ch07.check_other_representative, ch07._tait_bryan_rule, "wrong", "Tait–Bryan"),
    (ch07.check_other_representative, ch07._first_only, "wrong", "the last angle turns by π"),
    (ch07.check_other_representative, ch07._middle_only, "wrong", "both sides"),
    (ch07.check_other_representative, ch07._unwrapped, "wrong", "wrap each angle"),
    (ch07.check_other_representative, lambda e: np.rad2deg(other(e)), "wrong", "radians"),
    (
        ch07.check_other_representative,
        lambda e: Quaternion.from_euler(e, "ZXZ").to_euler("ZXZ"),
        "wrong",
        "R_Z(π) R_X(−b) R_Z(π)",
    ),
    (
        ch07.check_other_representative,
        lambda e: _wrap([e[2] + np.pi, -e[1], e[0] + np.pi]),
        "wrong",
        "R_Z(π) R_X(−b) R_Z(π)",
    ),
    (ch07.check_hinge_distance, hinge_by_hand, "correct", None),
    (ch07.check_hinge_distance, hinge_by_library, "correct", None),
    (ch07.check_hinge_distance, hinge_by_acos, "correct", None),
    (ch07.check_hinge_distance, hinge_by_search, "correct", None),
    (ch07.check_hinge_distance, ch07._clipped, "wrong", "np.clip"),
    (ch07.check_hinge_distance, ch07._half_twist, "wrong", "half the twist"),
    (ch07.check_hinge_distance, ch07._signed_dot, "wrong", "with the absolute value"),
    (ch07.check_hinge_distance, ch07._along_the_hinge, "wrong", "that part (r < 1) stays"),
    (ch07.check_hinge_distance, ch07._unclamped, "wrong", "may only reach [low, high]"),
    (ch07.check_hinge_distance, hinge_degrees, "wrong", "not degrees"),
    (
        ch07.check_hinge_distance,
        lambda q, lo, hi: hinge_by_hand(q, lo, hi) / 2,
        "wrong",
        "twice it",
    ),
    (ch07.check_clamp_far, far, "correct", None),
    (ch07.check_clamp_far, lambda shoulder: far(shoulder).array, "correct", None),
    (
        ch07.check_clamp_far,
        lambda shoulder: -3 * far(shoulder).array,
        "correct",
        None,
    ),  # either sign, any norm
    (
        ch07.check_clamp_far,
        lambda shoulder: list(shoulder.rotation([0, 130, 170], degrees=True).array),
        "correct",
        None,
    ),
    (
        ch07.check_clamp_far,
        lambda shoulder: shoulder.rotation([30, 100, 0], degrees=True),
        "wrong",
        "capped at 10",
    ),  # swing past the cone alone: the clamp is the nearest
    (
        ch07.check_clamp_far,
        lambda shoulder: shoulder.rotation([30, 40, 120], degrees=True),
        "wrong",
        "capped at 10",
    ),  # twist alone: 5° farther
    (
        ch07.check_clamp_far,
        lambda shoulder: shoulder.rotation([30, 40, 20], degrees=True),
        "wrong",
        "capped at 10",
    ),  # allowed
    (ch07.check_clamp_far, lambda shoulder: [1, 0, 0, 0], "wrong", "capped at 10"),
    (ch07.check_clamp_far, lambda shoulder: [0, 0, 0, 0], "wrong", "capped at 10"),
    (ch07.check_clamp_far, lambda shoulder: [1, 0, 0], "wrong", "capped at 10"),
]


@pytest.mark.parametrize("checker, answer, status, words", CASES)
def test_each_answer_gets_its_verdict_and_a_true_hint(checker, answer, status, words):
    verdict = checker(answer)
    assert verdict.status == status, verdict
    if words is not None:
        assert words in verdict.hint, verdict.hint


def test_the_clamp_far_verdict_shows_the_extra_distance():
    verdict = ch07.check_clamp_far(lambda shoulder: shoulder.rotation([30, 40, 120], degrees=True))
    assert "expected 10, got 5.2" in verdict.message
    assert "cannot be used" in ch07.check_clamp_far(lambda shoulder: [0, 0, 0, 0]).message


def test_extra_distance_is_never_negative_on_random_rotations():
    """The dense search is never farther than the clamp (beyond its rounding): a rotation the
    clamp already holds at the nearest scores 0, not a negative that would hide a miss."""
    sample = Quaternion.random(20, rng=np.random.default_rng(71))
    assert min(ch07.extra_distance(q.array) for q in sample) > -1e-6


@pytest.mark.parametrize(
    "checker", [ch07.check_other_representative, ch07.check_hinge_distance, ch07.check_clamp_far]
)
def test_stubs_are_unsolved(checker):
    def stub(*args):
        raise NotImplementedError

    assert checker(stub).status == "unsolved"
