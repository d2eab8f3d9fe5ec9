"""The sweeps behind chapter 07's sentences (each test quotes the sentence it checks).

``ANSWERS``: answers to the chapter's checkers, one :class:`tests.checkers.Answer` each, run by
``tests/test_checkers.py``; below the table, the checkers' own tests, and that of the
chapter's explorer preset (:mod:`qanim.figures.ch07`): the held shoulder shows the asked and
the allowed rotation."""

from __future__ import annotations

import re

import numpy as np

from qanim import Quaternion, characters, constraints
from qanim.constraints import clamp_angle, twist_angle
from qanim.exercises import (
    ch07,
)
from qanim.figures.ch07 import HeldShoulder, cone_explorer
from qanim.joints import Joint
from tests.checkers import MISTAKE, NEAR_MISS, RIGHT, Answer


def _around(angle: np.ndarray) -> np.ndarray:
    """|angle| measured around the circle."""
    return np.abs(np.angle(np.exp(1j * angle)))


def test_every_limited_shoulder_rotation_has_an_angle_at_a_bound():
    """Checks "A rotation a ball joint does not allow has its nearest allowed one on the box's
    boundary" — `tests/test_chapter07.py` checks, on 300 random rotations, that every rotation
    the shoulder limits lands with an angle at a bound of its box."""
    shoulder = characters.arm().joints[0]
    many = Quaternion.random(300, rng=np.random.default_rng(70))
    held = shoulder.limit(many)
    outside = many.angle_to(held) > 1e-12
    assert outside.sum() > 100
    low, high = shoulder.box()
    a, b, c = np.moveaxis(held[outside].to_euler("ZYX"), -1, 0)
    from_bound = np.full(outside.sum(), np.inf)  # the representative in the box nearest a bound
    for triple in (np.stack([a, b, c], -1), np.stack([a + np.pi, np.pi - b, c + np.pi], -1)):
        inside = np.all(_around(triple - (low + high) / 2) <= (high - low) / 2 + 1e-9, -1)
        nearest = np.minimum(_around(triple - low), _around(triple - high)).min(-1)
        from_bound = np.minimum(from_bound, np.where(inside, nearest, np.inf))
    assert from_bound.max() < 1e-9  # near the lock, to_euler loses digits


# ---- the checkers: answers a student might write, and the verdict each gets ---------------


def _wrap(angle):
    return np.pi - np.mod(np.pi - np.asarray(angle, float), 2 * np.pi)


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


def far(shoulder):
    return shoulder.rotation([30, 100, 120], degrees=True)


def _twist_z(q):
    return 2 * np.arctan2(q[3], q[0])


ANSWERS = [
    Answer(ch07.check_other_representative, "other (1)", other, RIGHT),
    Answer(ch07.check_other_representative, "other minus", other_minus, RIGHT),
    Answer(ch07.check_other_representative, "other arctan2", other_arctan2, RIGHT),
    Answer(ch07.check_other_representative, "other middle as 2pi", other_middle_as_2pi, RIGHT),
    Answer(ch07.check_other_representative, "tait bryan rule",
        ch07._tait_bryan_rule,
        MISTAKE, "Tait–Bryan"),
    Answer(ch07.check_other_representative, "first only",
        ch07._first_only,
        MISTAKE, "the last angle turns by π"),
    Answer(ch07.check_other_representative, "middle only",
        ch07._middle_only,
        MISTAKE, "both sides"),
    Answer(ch07.check_other_representative, "unwrapped",
        ch07._unwrapped,
        MISTAKE, "wrap each angle"),
    Answer(ch07.check_other_representative, "np.rad2deg(other(e))",
        lambda e: np.rad2deg(other(e)),
        MISTAKE, "radians"),
    Answer(ch07.check_other_representative, "Quaternion.from_euler(e, \"ZXZ\").to_euler(\"ZXZ\")",
        lambda e: Quaternion.from_euler(e, "ZXZ").to_euler("ZXZ"),
        MISTAKE, "R_Z(π) R_X(−b) R_Z(π)"),
    Answer(ch07.check_other_representative, "_wrap([e[2] + np.pi, -e[1], e[0] + np.pi])",
        lambda e: _wrap([e[2] + np.pi, -e[1], e[0] + np.pi]),
        MISTAKE, "R_Z(π) R_X(−b) R_Z(π)"),
    Answer(ch07.check_hinge_distance, "hinge by hand", hinge_by_hand, RIGHT),
    Answer(ch07.check_hinge_distance, "hinge by library", hinge_by_library, RIGHT),
    Answer(ch07.check_hinge_distance, "hinge by acos", hinge_by_acos, RIGHT),
    Answer(ch07.check_hinge_distance, "hinge by search", hinge_by_search, RIGHT),
    Answer(ch07.check_hinge_distance, "clipped", ch07._clipped, MISTAKE, "np.clip"),
    Answer(ch07.check_hinge_distance, "half twist", ch07._half_twist, MISTAKE, "half the twist"),
    Answer(ch07.check_hinge_distance, "signed dot",
        ch07._signed_dot,
        MISTAKE, "with the absolute value"),
    Answer(ch07.check_hinge_distance, "along the hinge",
        ch07._along_the_hinge,
        MISTAKE, "that part (r < 1) stays"),
    Answer(ch07.check_hinge_distance, "unclamped",
        ch07._unclamped,
        MISTAKE, "may only reach [low, high]"),
    Answer(ch07.check_hinge_distance, "hinge degrees", hinge_degrees, MISTAKE, "not degrees"),
    Answer(ch07.check_hinge_distance, "hinge_by_hand(q, lo, hi) / 2",
        lambda q, lo, hi: hinge_by_hand(q, lo, hi) / 2,
        MISTAKE, "twice it"),
    Answer(ch07.check_clamp_far, "far", far, RIGHT),
    Answer(ch07.check_clamp_far, "far(shoulder).array",
        lambda shoulder: far(shoulder).array,
        RIGHT),
    Answer(ch07.check_clamp_far, "either sign, any norm",
        lambda shoulder: -3 * far(shoulder).array,
        RIGHT),
    Answer(ch07.check_clamp_far, "right",
        lambda shoulder: list(shoulder.rotation([0, 130, 170], degrees=True).array),
        RIGHT),
    Answer(ch07.check_clamp_far, "swing past the cone alone: the clamp is the nearest",
        lambda shoulder: shoulder.rotation([30, 100, 0], degrees=True),
        MISTAKE, "capped at 10"),
    Answer(ch07.check_clamp_far, "twist alone: 5° farther",
        lambda shoulder: shoulder.rotation([30, 40, 120], degrees=True),
        NEAR_MISS, "capped at 10"),
    Answer(ch07.check_clamp_far, "allowed",
        lambda shoulder: shoulder.rotation([30, 40, 20], degrees=True),
        MISTAKE, "capped at 10"),
    Answer(ch07.check_clamp_far, "[1, 0, 0, 0]",
        lambda shoulder: [1, 0, 0, 0],
        MISTAKE, "capped at 10"),
    Answer(ch07.check_clamp_far, "[0, 0, 0, 0]",
        lambda shoulder: [0, 0, 0, 0],
        MISTAKE, "capped at 10"),
    Answer(ch07.check_clamp_far, "[1, 0, 0]", lambda shoulder: [1, 0, 0], MISTAKE, "capped at 10"),
    Answer(ch07.check_other_representative, "other (2)", ch07._other, RIGHT),
    Answer(ch07.check_hinge_distance, "hinge distance", ch07._hinge_distance, RIGHT),
    Answer(ch07.check_other_representative, "rule for Tait–Bryan orders",
        lambda e: _wrap([e[0] + np.pi, np.pi - e[1], e[2] + np.pi]),
        MISTAKE, "rule for Tait–Bryan orders", own_hint=True),
    Answer(ch07.check_other_representative, "_wrap([e[0] + np.pi, -e[1], e[2]])",
        lambda e: _wrap([e[0] + np.pi, -e[1], e[2]]),
        MISTAKE, "the last angle turns by π too", own_hint=True),
    Answer(ch07.check_other_representative, "np.array([e[0] + np.pi, -e[1], e[2] + np.pi])",
        lambda e: np.array([e[0] + np.pi, -e[1], e[2] + np.pi]),
        MISTAKE, "wrap each angle", own_hint=True),
    Answer(ch07.check_hinge_distance, "np.clip measures along a line",
        lambda q, low, high: Quaternion(q).angle_to(
            Quaternion.from_axis_angle([0, 0, 1], np.clip(_wrap(_twist_z(q)), low, high))
        ),
        MISTAKE, "np.clip measures along a line", own_hint=True),
    Answer(ch07.check_hinge_distance, "half the twist",
        lambda q, low, high: Quaternion(q).angle_to(Quaternion.from_axis_angle(
            [0, 0, 1], constraints.clamp_angle(np.arctan2(q[3], q[0]), low, high))),
        MISTAKE, "half the twist", own_hint=True),
    Answer(ch07.check_hinge_distance, "with the absolute value",
        lambda q, low, high: 2 * np.arccos(np.clip(
            q @ Quaternion.from_axis_angle(
                [0, 0, 1], constraints.clamp_angle(_twist_z(q), low, high)).array, -1, 1)),
        MISTAKE, "with the absolute value", own_hint=True),
    Answer(ch07.check_hinge_distance, "clipped: the hint says why", ch07._clipped, MISTAKE,
           "around the circle"),
]


def test_the_clamp_far_verdict_shows_the_extra_distance():
    verdict = ch07.check_clamp_far(lambda shoulder: shoulder.rotation([30, 40, 120], degrees=True))
    assert "expected 10, got 5.2" in verdict.message
    assert "cannot be used" in ch07.check_clamp_far(lambda shoulder: [0, 0, 0, 0]).message


def test_extra_distance_is_never_negative_on_random_rotations():
    """The dense search is never farther than the clamp (beyond its rounding): a rotation the
    clamp already holds at the nearest scores 0, not a negative that would hide a miss."""
    sample = Quaternion.random(20, rng=np.random.default_rng(71))
    assert min(ch07.extra_distance(q.array) for q in sample) > -1e-6


# ---- the explorer preset (qanim.figures.ch07) ----------------------------------------------------


def test_held_shoulder_readout_and_explorer():
    joint = Joint.cone([1, 0, 0], 50, -40, 40, degrees=True)
    view = HeldShoulder(joint)
    try:
        before = view.scene.image()
        asked = joint.rotation([30, 70, 60], degrees=True)
        readout = view.show(asked, joint.limit(asked))["numbers"]
        assert "nearest allowed rotation is … from it" in readout.moving
        text = readout.text()  # the nearest, searched once the sliders rest
        swings = [float(s) for s in re.findall(r"swing (−?\d+)°", text)]
        twists = [float(t) for t in re.findall(r"twist (−?\d+)°", text)]
        assert swings == [70, 50] and twists == [60, 40]  # asked, then held at the limits
        clamp, nearest = (float(d) for d in re.findall(r"is (\d+)° from", text))
        assert clamp >= nearest > 0
        assert not np.array_equal(view.scene.image(), before)  # the poses show
        explorer = cone_explorer(lambda **angles: view.show(asked, asked), view)
        assert set(explorer.controls) == {"direction", "swing", "twist"}
    finally:
        view.scene.close()
