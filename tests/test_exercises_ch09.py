"""Chapter 09's checkers accept answers written as a student would, name each typical mistake,
reject a near miss, and call a stub unsolved."""

from __future__ import annotations

from itertools import pairwise

import numpy as np
import pytest

from qanim import Quaternion
from qanim.exercises import ch09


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


CASES = [
    (ch09.check_hermite_inbetween, hermite, [hermite_unscaled, hermite_linear]),
    (ch09.check_end_key, end_key, [end_key_is_target, end_key_short, end_key_turn_only]),
    (
        ch09.check_long_way_segments,
        long_way,
        [long_way_first_angle, long_way_signed, long_way_wrapped, long_way_off_by_one],
    ),
]


@pytest.mark.parametrize("checker, right, wrongs", CASES, ids=["hermite", "end key", "long way"])
def test_right_answers_pass_and_each_typical_mistake_is_named(checker, right, wrongs):
    verdict = checker(right)
    assert verdict, verdict
    generic = checker(lambda *args: np.zeros(3)).hint
    hints = []
    for wrong in wrongs:
        verdict = checker(wrong)
        assert verdict.status == "wrong", wrong.__name__
        hints.append(verdict.hint)
    assert len(set(hints)) == len(wrongs)  # each mistake gets its own explanation
    assert generic not in hints


def test_near_misses_are_rejected():
    assert not ch09.check_hermite_inbetween(lambda *a: hermite(*a) + 1e-4)
    assert not ch09.check_end_key(lambda *a: end_key(*a) * Quaternion.from_rotvec([1e-4, 0, 0]))
    mask = ch09.check_long_way_segments(lambda k: np.any(np.abs(np.diff(k, axis=0)) > 180, axis=1))
    assert mask.status == "wrong" and "True/False" in mask.message  # indices, not a mask


@pytest.mark.parametrize("checker", [c for c, _, _ in CASES])
def test_stubs_are_unsolved(checker):
    def stub(*args):
        raise NotImplementedError

    assert checker(stub).status == "unsolved"


# ---- more answers, in the forms a student writes, each with its verdict and hint ----------------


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


MORE = [
    (ch09.check_hermite_inbetween, hermite_bezier, "correct", None),
    (ch09.check_hermite_inbetween, hermite_solved, "correct", None),
    (
        ch09.check_hermite_inbetween,
        lambda p0, p1, m0, m1, t0, t1, t: hermite(p0, p1, m1, m0, t0, t1, t),
        "wrong",
        "swapped",
    ),
    (
        ch09.check_hermite_inbetween,
        lambda p0, p1, m0, m1, t0, t1, t: hermite(p0, p1, 0, 0, t0, t1, t),
        "wrong",
        "zero slope",
    ),
    (
        ch09.check_hermite_inbetween,
        lambda p0, p1, m0, m1, t0, t1, t: hermite(
            p0, p1, m0 / (t1 - t0) ** 2, m1 / (t1 - t0) ** 2, t0, t1, t
        ),
        "wrong",
        "do not divide",
    ),
    (ch09.check_hermite_inbetween, lambda *a: hermite(*a) + 1e-6, "wrong", "check your curve"),
    (ch09.check_end_key, end_key_slerp_past_one, "correct", None),
    (ch09.check_end_key, end_key_world, "correct", None),
    (ch09.check_end_key, end_key_by_log, "correct", None),
    (ch09.check_end_key, end_key_wrong_side, "wrong", "Solve q(t_target)"),
    (
        ch09.check_end_key,
        lambda q0, qt, tt, te: q0 + (qt - q0) * te / tt,
        "wrong",
        "Solve q(t_target)",
    ),
    (
        ch09.check_end_key,
        lambda q0, qt, tt, te: end_key(q0, qt, tt, te) * Quaternion.from_rotvec([0, 0, 1e-3]),
        "wrong",
        "Solve q(t_target)",
    ),
    (
        ch09.check_long_way_segments,
        lambda k: list(np.where((np.abs(np.diff(k, axis=0)) > 180).any(1))[0]),
        "correct",
        None,
    ),
    (
        ch09.check_long_way_segments,
        lambda k: np.flatnonzero(
            np.any(
                np.abs((np.diff(k, axis=0) + 180) % 360 - 180 - np.diff(k, axis=0)) > 1e-9, axis=1
            )
        ),
        "correct",
        None,
    ),  # the change differs from its wrapped value
    (ch09.check_long_way_segments, lambda k: len(long_way(k)), "wrong", "np.diff"),
    (
        ch09.check_long_way_segments,
        lambda k: np.flatnonzero(np.any(np.abs(np.diff(k, axis=0)) > 90, axis=1)),
        "wrong",
        "np.diff",
    ),
]


@pytest.mark.parametrize("checker, answer, status, words", MORE)
def test_more_answers_get_their_verdict_and_a_true_hint(checker, answer, status, words):
    verdict = checker(answer)
    assert verdict.status == status, verdict
    if words is not None:
        assert words in verdict.hint, verdict.hint


def test_the_fallback_hint_does_not_print_the_solution():
    hint = ch09.check_hermite_inbetween(lambda *a: hermite(*a) + 1e-3).hint
    assert "2u³" not in hint and "3u²" not in hint
