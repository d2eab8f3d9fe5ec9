"""The sweeps behind chapter 09's sentences (each test quotes the sentence it checks).

``ANSWERS``: answers to the chapter's checkers, one :class:`tests.checkers.Answer` each, run by
``tests/test_checkers.py``; below the table, the checkers' own tests."""

from __future__ import annotations

from itertools import pairwise

import numpy as np

from qanim import Quaternion
from qanim.exercises import ch09
from qanim.keyframes import RotationTrack
from tests.checkers import MISTAKE, NEAR_MISS, RIGHT, Answer

SHOULDER_TIMES = [0.0, 0.6, 1.4, 2.2, 3.0]


def test_a_quaternion_track_does_not_depend_on_how_its_angles_were_typed():
    """Checks "its in-between depends on the rotations only, not on how their angles were typed
    (`tests/test_chapter09.py` retypes 20 random key lists with ±360° and the other angle
    triple: the same squad, to 1e-6°)"."""
    rng = np.random.default_rng(9)
    t = np.linspace(0, 3, 301)
    typed = rng.uniform([-180, -90, -180], [180, 90, 180], (20, 5, 3))
    retyped = np.where(
        rng.random((20, 5, 1)) < 0.5,
        typed + 360 * rng.integers(-1, 2, (20, 5, 3)),
        typed * [1, -1, 1] + [180, 180, 180],
    )  # (a + 180, 180 − b, c + 180)
    for k1, k2 in zip(typed, retyped, strict=True):
        one = RotationTrack.from_euler(SHOULDER_TIMES, k1, "ZYX").evaluate(t)
        other = RotationTrack.from_euler(SHOULDER_TIMES, k2, "ZYX").evaluate(t)
        assert np.degrees(one.angle_to(other)).max() < 1e-6


def test_only_continuity_breaks_the_slope_on_uneven_key_times():
    """"Every setting passes every key; only continuity breaks the slope at the keys (C¹
    otherwise, … for 20 random tensions and biases on uneven key times)"."""
    from qanim.keyframes import ValueTrack

    rng, eps = np.random.default_rng(25), 1e-7
    uneven, values = np.array([0, 0.5, 1.7, 2.0, 3.1]), np.array([0.0, 60, 20, 80, 40])
    jumps = {}
    for corner in (False, True):  # C = 0, then C of 0.2 to 0.9 either sign
        knobs = [dict(tension=a, bias=b, continuity=corner * s * m) for a, b, s, m in
                 zip(*rng.uniform(-0.9, 0.9, (2, 20)), rng.choice([-1, 1], 20),
                     rng.uniform(0.2, 0.9, 20))]
        tracks = [ValueTrack(uneven, values, "tcb", **k) for k in knobs]
        for track in tracks:
            assert np.allclose(track.evaluate(uneven), values)
        inner = uneven[1:-1]
        jumps[corner] = [np.abs(track.evaluate(inner + eps, nu=1)
                                - track.evaluate(inner - eps, nu=1)).max() for track in tracks]
    assert max(jumps[False]) < 1e-2 and min(jumps[True]) > 1


# ---- the checkers: answers a student might write, and the verdict each gets ---------------


def hermite(p0, p1, m0, m1, t0, t1, t):
    h = t1 - t0
    u = (t - t0) / h
    return (
        (2 * u**3 - 3 * u**2 + 1) * p0
        + (3 * u**2 - 2 * u**3) * p1
        + h * ((u**3 - 2 * u**2 + u) * m0 + (u**3 - u**2) * m1)
    )


def hermite_unscaled(p0, p1, m0, m1, t0, t1, t):
    u = (t - t0) / (t1 - t0)
    return hermite(p0, p1, m0, m1, 0.0, 1.0, u)


def hermite_linear(p0, p1, m0, m1, t0, t1, t):
    return p0 + (p1 - p0) * (t - t0) / (t1 - t0)


def end_key(q_start, q_target, t_target, t_end):
    q0, qt = Quaternion(q_start), Quaternion(q_target)
    turn = (q0.inverse() * qt).to_rotvec() * (t_end / t_target)
    return -(q0 * Quaternion.from_rotvec(turn))  # a Quaternion, and the other sign


def end_key_is_target(q_start, q_target, t_target, t_end):
    return q_target


def end_key_short(q_start, q_target, t_target, t_end):
    q0, qt = Quaternion(q_start), Quaternion(q_target)
    return q0 * (q0.inverse() * qt) ** (t_target / t_end)


def end_key_turn_only(q_start, q_target, t_target, t_end):
    q0, qt = Quaternion(q_start), Quaternion(q_target)
    return (q0.inverse() * qt) ** (t_end / t_target)


def long_way(keys):
    segments = enumerate(pairwise(keys))
    return [
        i for i, (k0, k1) in segments if any(abs(b - a) > 180 for a, b in zip(k0, k1, strict=True))
    ]


def long_way_first_angle(keys):
    return np.flatnonzero(np.abs(np.diff(keys[:, 0])) > 180)


def long_way_signed(keys):
    return np.flatnonzero((np.diff(keys, axis=0) > 180).any(axis=1))


def long_way_wrapped(keys):
    return np.flatnonzero((np.abs(np.diff(keys % 360, axis=0)) > 180).any(axis=1))


def long_way_off_by_one(keys):
    return [i + 1 for i in long_way(keys)]


def hermite_bezier(p0, p1, m0, m1, t0, t1, t):
    """The same cubic as a Bézier with the handles p0 + h m0/3 and p1 − h m1/3."""
    h, u = t1 - t0, (t - t0) / (t1 - t0)
    c = [p0, p0 + h * m0 / 3, p1 - h * m1 / 3, p1]
    return (
        (1 - u) ** 3 * c[0] + 3 * (1 - u) ** 2 * u * c[1] + 3 * (1 - u) * u**2 * c[2] + u**3 * c[3]
    )


def hermite_solved(p0, p1, m0, m1, t0, t1, t):
    """The cubic in t from its four conditions, by a linear solve."""
    a = np.array(
        [
            [t0**3, t0**2, t0, 1],
            [t1**3, t1**2, t1, 1],
            [3 * t0**2, 2 * t0, 1, 0],
            [3 * t1**2, 2 * t1, 1, 0],
        ]
    )
    return np.polyval(np.linalg.solve(a, [p0, p1, m0, m1]), t)


def end_key_slerp_past_one(q_start, q_target, t_target, t_end):
    from qanim.interpolate import slerp

    return slerp(Quaternion(q_start), Quaternion(q_target), t_end / t_target)


def end_key_world(q_start, q_target, t_target, t_end):
    q0, qt = Quaternion(q_start), Quaternion(q_target)
    return (qt * q0.inverse()) ** (t_end / t_target) * q0


def end_key_by_log(q_start, q_target, t_target, t_end):
    q0 = Quaternion(q_start)
    return q0 * ((q0.inverse() * Quaternion(q_target)).log() * (t_end / t_target)).exp()


def end_key_wrong_side(q_start, q_target, t_target, t_end):
    q0 = Quaternion(q_start)
    return q0 * (Quaternion(q_target).inverse() * q0) ** (t_end / t_target)


def _hermite_at_raw_time(p0, p1, m0, m1, t):
    u = min(max(t, 0.0), 1.0)
    return (2 * u**3 - 3 * u**2 + 1) * p0 + (3 * u**2 - 2 * u**3) * p1 + (
        (u**3 - 2 * u**2 + u) * m0 + (u**3 - u**2) * m1
    )


ANSWERS = [
    Answer(ch09.check_hermite_inbetween, "hermite", hermite, RIGHT),
    Answer(ch09.check_hermite_inbetween, "hermite unscaled",
        hermite_unscaled,
        MISTAKE, 'the slopes are per second, the basis', own_hint=True),
    Answer(ch09.check_hermite_inbetween, "hermite linear",
        hermite_linear,
        MISTAKE, 'that is a straight line between the', own_hint=True),
    Answer(ch09.check_end_key, "end key", end_key, RIGHT),
    Answer(ch09.check_end_key, "end key is target",
        end_key_is_target,
        MISTAKE, 'with the target as the end key', own_hint=True),
    Answer(ch09.check_end_key, "end key short",
        end_key_short,
        MISTAKE, 'that stops short of the target: to', own_hint=True),
    Answer(ch09.check_end_key, "end key turn only",
        end_key_turn_only,
        MISTAKE, 'that is only the turn from q_start:', own_hint=True),
    Answer(ch09.check_long_way_segments, "long way", long_way, RIGHT),
    Answer(ch09.check_long_way_segments, "long way first angle",
        long_way_first_angle,
        MISTAKE, 'you looked only at the first angle:', own_hint=True),
    Answer(ch09.check_long_way_segments, "long way signed",
        long_way_signed,
        MISTAKE, 'a change of −200° goes the long', own_hint=True),
    Answer(ch09.check_long_way_segments, "long way wrapped",
        long_way_wrapped,
        MISTAKE, 'the keys are in-betweened as typed: wrapping', own_hint=True),
    Answer(ch09.check_long_way_segments, "long way: nothing found", lambda keys: [],
        MISTAKE, "look at the change of each angle"),  # many mistakes give []: no named one
    Answer(ch09.check_long_way_segments, "long way off by one",
        long_way_off_by_one,
        MISTAKE, 'segment i runs from key i to', own_hint=True),
    Answer(ch09.check_hermite_inbetween, "hermite bezier", hermite_bezier, RIGHT),
    Answer(ch09.check_hermite_inbetween, "hermite solved", hermite_solved, RIGHT),
    Answer(ch09.check_hermite_inbetween, "hermite(p0, p1, m1, m0, t0, t1, t)",
        lambda p0, p1, m0, m1, t0, t1, t: hermite(p0, p1, m1, m0, t0, t1, t),
        MISTAKE, "swapped"),
    Answer(ch09.check_hermite_inbetween, "hermite(p0, p1, 0, 0, t0, t1, t)",
        lambda p0, p1, m0, m1, t0, t1, t: hermite(p0, p1, 0, 0, t0, t1, t),
        MISTAKE, "zero slope"),
    Answer(ch09.check_hermite_inbetween, "do not divide",
        lambda p0, p1, m0, m1, t0, t1, t: hermite(
            p0, p1, m0 / (t1 - t0) ** 2, m1 / (t1 - t0) ** 2, t0, t1, t
        ),
        MISTAKE, "do not divide"),
    Answer(ch09.check_hermite_inbetween, "hermite(*a) + 1e-6",
        lambda *a: hermite(*a) + 1e-6,
        MISTAKE, "check your curve"),
    Answer(ch09.check_end_key, "end key slerp past one", end_key_slerp_past_one, RIGHT),
    Answer(ch09.check_end_key, "end key world", end_key_world, RIGHT),
    Answer(ch09.check_end_key, "end key by log", end_key_by_log, RIGHT),
    Answer(ch09.check_end_key, "end key wrong side",
        end_key_wrong_side,
        MISTAKE, "Solve q(t_target)"),
    Answer(ch09.check_end_key, "q0 + (qt - q0) * te / tt",
        lambda q0, qt, tt, te: q0 + (qt - q0) * te / tt,
        MISTAKE, "Solve q(t_target)"),
    Answer(ch09.check_end_key, "Solve q(t_target)",
        lambda q0, qt, tt, te: end_key(q0, qt, tt, te) * Quaternion.from_rotvec([0, 0, 1e-3]),
        MISTAKE, "Solve q(t_target)"),
    Answer(ch09.check_long_way_segments, "right",
        lambda k: list(np.where((np.abs(np.diff(k, axis=0)) > 180).any(1))[0]),
        RIGHT),
    Answer(ch09.check_long_way_segments, "the change differs from its wrapped value",
        lambda k: np.flatnonzero(
            np.any(
                np.abs((np.diff(k, axis=0) + 180) % 360 - 180 - np.diff(k, axis=0)) > 1e-9, axis=1
            )
        ),
        RIGHT),
    Answer(ch09.check_long_way_segments, "len(long_way(k))",
        lambda k: len(long_way(k)),
        MISTAKE, "np.diff"),
    Answer(ch09.check_long_way_segments, "np.diff",
        lambda k: np.flatnonzero(np.any(np.abs(np.diff(k, axis=0)) > 90, axis=1)),
        MISTAKE, "np.diff"),
    Answer(ch09.check_hermite_inbetween, "_hermite_at_raw_time(p0, p1, m0, m1, t)",
        lambda p0, p1, m0, m1, t0, t1, t: _hermite_at_raw_time(p0, p1, m0, m1, t),
        MISTAKE, "not at the time t", own_hint=True),
    Answer(ch09.check_hermite_inbetween, "near miss",
        lambda *a: hermite(*a) + 1e-4, NEAR_MISS, "expected"),
    Answer(ch09.check_end_key, "near miss",
        lambda *a: end_key(*a) * Quaternion.from_rotvec([1e-4, 0, 0]), NEAR_MISS, "expected"),
    Answer(ch09.check_long_way_segments, "a mask, not indices",
        lambda k: np.any(np.abs(np.diff(k, axis=0)) > 180, axis=1), MISTAKE, "True/False"),
]


def test_the_fallback_hint_does_not_print_the_solution():
    hint = ch09.check_hermite_inbetween(lambda *a: hermite(*a) + 1e-3).hint
    assert "2u³" not in hint and "3u²" not in hint
