"""Sweeps behind sentences of chapter 01 (articulated figures), each quoted in its test.

``ANSWERS``: answers to the chapter's checkers, one :class:`tests.checkers.Answer` each, run by
``tests/test_checkers.py``; below the table, the checkers' own tests."""

from __future__ import annotations

import bisect
import math

import numpy as np
from numpy import interp

from qanim import Quaternion, channels, euler
from qanim.exercises import ch01, ch02, ch03
from tests.checkers import MISTAKE, NEAR_MISS, RIGHT, Answer, near
from tests.test_chapter02 import rate_axes, zyx_angles
from tests.test_chapter03 import fixed_axes_jacobian


def _monotone_tangents(times: np.ndarray, keys: np.ndarray) -> np.ndarray:
    """Catmull–Rom slopes made monotone: zero at a peak or a dip, else of the neighbouring
    lines' sign and at most three times the smaller of their slopes (Fritsch–Carlson)."""
    secants = np.diff(keys) / np.diff(times)
    slopes = np.r_[secants[0], (keys[2:] - keys[:-2]) / (times[2:] - times[:-2]), secants[-1]]
    for k in range(1, len(keys) - 1):
        left, right = secants[k - 1], secants[k]
        if left * right <= 0:
            slopes[k] = 0.0
        else:
            slopes[k] = np.sign(left) * min(abs(slopes[k]), 3 * abs(left), 3 * abs(right))
    slopes[0] = np.sign(secants[0]) * min(abs(slopes[0]), 3 * abs(secants[0]))
    slopes[-1] = np.sign(secants[-1]) * min(abs(slopes[-1]), 3 * abs(secants[-1]))
    return slopes


def test_monotone_tangents_never_leave_the_range_of_their_keys():
    """"A zero slope at that key is needed, but it is not enough … What suffices is *monotone*
    tangents — each key's slope of the sign of the straight lines to its neighbours and at most
    three times their slope, and zero at a peak or a dip (Fritsch and Carlson's rule)"."""
    rng = np.random.default_rng(101)
    for _ in range(500):
        times = np.cumsum(rng.uniform(0.2, 2.0, 6))
        keys = rng.uniform(-90, 150, 6)
        curve = channels.HermiteSpline(keys, times, _monotone_tangents(times, keys))
        for k in range(5):  # each segment stays between its two keys
            t = np.linspace(times[k], times[k + 1], 400)
            values = curve.evaluate(t)
            low, high = sorted(keys[k : k + 2])
            assert low - 1e-9 <= values.min() and values.max() <= high + 1e-9


def test_a_zero_slope_at_the_top_key_alone_overshoots():
    """"Keys 10, 9, 0 at times 0, 1, 2 with slope 0 at the 10 and Catmull–Rom's −5 at the 9
    peak at 10.13.\""""
    fine = np.linspace(0, 2, 200001)
    peak = channels.HermiteSpline([10.0, 9, 0], [0.0, 1, 2], [0, -5, -9]).evaluate(fine).max()
    assert round(peak, 2) == 10.13
    catmull_rom = channels.CatmullRomSpline(np.array([10.0, 9, 0]), np.array([0.0, 1, 2]))
    h = 1e-6
    assert np.isclose((catmull_rom.evaluate(1 + h) - catmull_rom.evaluate(1 - h)) / (2 * h), -5)


def test_the_chapter_splines_overshoot_by_a_fraction_of_a_degree_and_never_undershoot():
    """"The spline overshoots its highest key a little (a fraction of a degree here; with these
    keys it never dips below the lowest one)"."""
    fine = np.linspace(0, 2, 200001)
    for times, keys, over in [([0.0, 0.6, 1.3, 2.0], [20.0, 110.0, 40.0, 90.0], 0.133),
                              ([0.0, 1.0, 2.0], [-20.0, 35.0, 0.0], 0.286)]:
        smooth = channels.CatmullRomSpline(np.array(keys), np.array(times)).evaluate(fine)
        assert round(smooth.max() - max(keys), 3) == over
        assert smooth.min() >= min(keys) - 1e-12


# ---- the checkers: answers a student might write, and the verdict each gets ---------------


L1, L2 = 0.3, 0.25


def elbow_for_reach(d):
    cos_bend = (d**2 - L1**2 - L2**2) / (2 * L1 * L2)
    if abs(cos_bend) > 1 + 1e-12:
        return math.nan
    return float(np.arccos(min(1.0, max(-1.0, cos_bend))))


def hand_position(theta1, theta2):
    return np.array([L1 * np.cos(theta1) + L2 * np.cos(theta1 + theta2),
                     L1 * np.sin(theta1) + L2 * np.sin(theta1 + theta2)])


def hand_velocity(theta1, theta2, rate1, rate2):
    s1, c1 = np.sin(theta1), np.cos(theta1)
    s12, c12 = np.sin(theta1 + theta2), np.cos(theta1 + theta2)
    return [
        -0.3 * s1 * rate1 - 0.25 * s12 * (rate1 + rate2),
        0.3 * c1 * rate1 + 0.25 * c12 * (rate1 + rate2),
    ]


def hand_velocity_by_differences(theta1, theta2, rate1, rate2, h=1e-5):
    ahead = hand_position(theta1 + h * rate1, theta2 + h * rate2)
    behind = hand_position(theta1 - h * rate1, theta2 - h * rate2)
    return (ahead - behind) / (2 * h)


def inbetween(times, keys, t):
    if t <= times[0]:
        return keys[0]
    for k in range(len(times) - 1):
        if t <= times[k + 1]:
            u = (t - times[k]) / (times[k + 1] - times[k])
            return keys[k] + u * (keys[k + 1] - keys[k])
    return keys[-1]


_OUT = "NaN"  # what a right answer to ex. 1 returns out of reach


def _reach_acos(d):  # math.acos raises for the cosine 1 + 4e-16 at d = 0.55: rounding ignored
    try:
        return math.acos((d * d - L1 * L1 - L2 * L2) / (2 * L1 * L2))
    except ValueError:
        return math.nan


def _reach_with_tolerance(tolerance):
    def reach(d):
        c = (d**2 - L1**2 - L2**2) / (2 * L1 * L2)
        return math.nan if abs(c) > 1 + tolerance else float(np.arccos(np.clip(c, -1, 1)))
    return reach


def _reach_atan2(d):
    c = (d**2 - L1**2 - L2**2) / (2 * L1 * L2)
    return np.nan if abs(c) > 1 + 1e-9 else np.arctan2(np.sqrt(max(0.0, 1 - c * c)), c)


def _interp_bisect(times, keys, t):
    k = min(max(bisect.bisect_left(list(times), t), 1), len(times) - 1)
    u = min(max((t - times[k - 1]) / (times[k] - times[k - 1]), 0.0), 1.0)
    return keys[k - 1] + u * (keys[k] - keys[k - 1])


def _extrapolated(times, keys, t):
    k = min(max(np.searchsorted(times, t), 1), len(times) - 1)
    u = (t - times[k - 1]) / (times[k] - times[k - 1])
    return keys[k - 1] + u * (keys[k] - keys[k - 1])


def _next_key(times, keys, t):
    return keys[min(int(np.searchsorted(times, t)), len(keys) - 1)]


def _rounded_fraction(times, keys, t):
    k = min(max(int(np.searchsorted(times, t)), 1), len(times) - 1)
    u = round(min(max((t - times[k - 1]) / (times[k] - times[k - 1]), 0.0), 1.0))
    return keys[k - 1] + u * (keys[k] - keys[k - 1])


def _by_interp(times, keys, t):
    """A helper of the student's that calls the library (the checker looks into it)."""
    return interp(t, times, keys)


UPPER, FORE = ch01.UPPER, ch01.FORE


def _by_hand(times, keys, t):
    """The linear in-between written out (``np.interp`` is refused by the checker)."""
    k = min(max(int(np.searchsorted(times, t)), 1), len(times) - 1)
    u = min(max((t - times[k - 1]) / (times[k] - times[k - 1]), 0.0), 1.0)
    return keys[k - 1] + u * (keys[k] - keys[k - 1])


ANSWERS = [
    Answer(ch01.check_elbow_for_reach, "right", elbow_for_reach, RIGHT),
    Answer(ch01.check_elbow_for_reach, "right, atan2", _reach_atan2, RIGHT),
    Answer(ch01.check_elbow_for_reach, "links named the other way round (the same law)",
        lambda d: _reach_atan2(d) if abs(d * d - L2**2 - L1**2) <= 2 * L2 * L1 + 1e-12 else np.nan,
        RIGHT),
    Answer(ch01.check_elbow_for_reach, "math.acos without rounding",
        _reach_acos,
        MISTAKE, "round it"),
    Answer(ch01.check_elbow_for_reach, "clipped everywhere",
        lambda d: np.arccos(np.clip((d**2 - L1**2 - L2**2) / (2 * L1 * L2), -1, 1)),
        MISTAKE, _OUT),
    Answer(ch01.check_elbow_for_reach, "inner angle",
        lambda d: np.pi - elbow_for_reach(d),
        MISTAKE, "inner angle"),
    Answer(ch01.check_elbow_for_reach, "other way",
        lambda d: -elbow_for_reach(d),
        MISTAKE, "[0, π]"),
    Answer(ch01.check_elbow_for_reach, "degrees",
        lambda d: np.rad2deg(elbow_for_reach(d)),
        MISTAKE, "radians"),
    Answer(ch01.check_elbow_for_reach, "d for d²",
        lambda d: np.arccos(np.clip((d - L1**2 - L2**2) / (2 * L1 * L2), -1, 1)),
        MISTAKE, "law of cosines"),
    Answer(ch01.check_elbow_for_reach, "the cosine, not the angle",
        lambda d: (d**2 - L1**2 - L2**2) / (2 * L1 * L2),
        MISTAKE, "law of cosines"),
    Answer(ch01.check_elbow_for_reach, "no return", lambda d: None, MISTAKE, "forget `return`"),
    Answer(ch01.check_elbow_for_reach, "None out of reach (a reader's answer)",
        lambda d: None if np.isnan(elbow_for_reach(d)) else elbow_for_reach(d),
        MISTAKE, "return `np.nan`"),
    Answer(ch01.check_elbow_for_reach, "a tolerance of 1e-2 on the cosine (a reader's answer)",
        _reach_with_tolerance(1e-2),
        MISTAKE, "cannot reach this d"),
    Answer(ch01.check_elbow_for_reach, "a tolerance of 1e-4 on the cosine",
        _reach_with_tolerance(1e-4),
        MISTAKE, "cannot reach this d"),
    Answer(ch01.check_elbow_for_reach, "a tolerance of 1e-6 on the cosine: still only rounding",
        _reach_with_tolerance(1e-6),
        RIGHT),
    Answer(ch01.check_elbow_for_reach, "any d in [0.04, 0.56] (a reader's answer)",
        lambda d: float(np.arccos(np.clip((d * d - L1**2 - L2**2) / (2 * L1 * L2), -1, 1)))
        if 0.04 <= d <= 0.56 else math.nan,
        MISTAKE, "cannot reach this d"),
    Answer(ch01.check_hand_velocity, "right", hand_velocity, RIGHT),
    Answer(ch01.check_hand_velocity, "central difference, h = 1e-5",
        hand_velocity_by_differences,
        RIGHT),
    Answer(ch01.check_hand_velocity, "the Jacobian times the rates",
        lambda t1, t2, r1, r2: np.array([[-L1 * np.sin(t1) - L2 * np.sin(t1 + t2),
                                          -L2 * np.sin(t1 + t2)],
                                         [L1 * np.cos(t1) + L2 * np.cos(t1 + t2),
                                          L2 * np.cos(t1 + t2)]]) @ [r1, r2],
        RIGHT),
    Answer(ch01.check_hand_velocity, "central difference, h = 1e-3",
        lambda *a: hand_velocity_by_differences(*a, h=1e-3),
        MISTAKE, "allowed"),
    Answer(ch01.check_hand_velocity, "forward difference",
        lambda t1, t2, r1, r2: (hand_position(t1 + 1e-6 * r1, t2 + 1e-6 * r2)
                                - hand_position(t1, t2)) / 1e-6,
        MISTAKE, "allowed"),
    Answer(ch01.check_hand_velocity, "links independent",
        ch01._links_independent,
        MISTAKE, "also swings"),
    Answer(ch01.check_hand_velocity, "absolute angles", ch01._absolute_angles, MISTAKE, "θ₁+θ₂"),
    Answer(ch01.check_hand_velocity, "signs flipped",
        lambda *a: -np.asarray(hand_velocity(*a)),
        MISTAKE, "sign"),
    Answer(ch01.check_hand_velocity, "lengths swapped",
        lambda t1, t2, r1, r2: [-0.25 * np.sin(t1) * r1 - 0.3 * np.sin(t1 + t2) * (r1 + r2),
                                0.25 * np.cos(t1) * r1 + 0.3 * np.cos(t1 + t2) * (r1 + r2)],
        MISTAKE, "chain rule"),
    Answer(ch01.check_hand_velocity, "the speed only",
        lambda *a: float(np.linalg.norm(hand_velocity(*a))),
        MISTAKE, "single number"),
    Answer(ch01.check_keyed_inbetween, "right", inbetween, RIGHT),
    Answer(ch01.check_keyed_inbetween, "right, bisect", _interp_bisect, RIGHT),
    Answer(ch01.check_keyed_inbetween, "a one-element list",
        lambda *a: [inbetween(*a)],
        MISTAKE, "single number"),
    Answer(ch01.check_keyed_inbetween, "np.interp",
        lambda times, keys, t: np.interp(t, times, keys),
        MISTAKE, "numpy.interp"),
    Answer(ch01.check_keyed_inbetween, "interp imported by name",
        lambda times, keys, t: interp(t, times, keys),
        MISTAKE, "numpy.interp"),
    Answer(ch01.check_keyed_inbetween, "interp in a helper of the student's",
        lambda times, keys, t: _by_interp(times, keys, t),
        MISTAKE, "numpy.interp"),
    Answer(ch01.check_keyed_inbetween, "equally spaced",
        lambda times, keys, t: inbetween(np.linspace(times[0], times[-1], len(times)), keys, t),
        MISTAKE, "equally spaced"),
    Answer(ch01.check_keyed_inbetween, "held", ch01._held, MISTAKE, "step"),
    Answer(ch01.check_keyed_inbetween, "extrapolated", _extrapolated, MISTAKE, "times[k]"),
    Answer(ch01.check_keyed_inbetween, "the next key held", _next_key, MISTAKE, "times[k]"),
    Answer(ch01.check_keyed_inbetween, "the fraction rounded", _rounded_fraction, MISTAKE, "step"),
    Answer(ch01.check_keyed_inbetween, "text", lambda *a: "40°", MISTAKE, "text"),
    Answer(ch01.check_keyed_inbetween, "the chapter's LinearSpline",
        lambda times, keys, t: channels.LinearSpline(keys, times).evaluate(t),
        MISTAKE, "LinearSpline.evaluate"),
    Answer(ch01.check_elbow_for_reach, "near miss", near(elbow_for_reach), NEAR_MISS, "expected"),
    Answer(ch01.check_hand_velocity, "near miss", near(hand_velocity), NEAR_MISS, "expected"),
    Answer(ch01.check_keyed_inbetween, "near miss", near(inbetween), NEAR_MISS, "expected"),
    Answer(ch01.check_hand_velocity, "also swings the forearm",
        lambda a, b, ra, rb: ra * UPPER * np.array([-np.sin(a), np.cos(a)])
        + rb * FORE * np.array([-np.sin(a + b), np.cos(a + b)]),
        MISTAKE, "also swings the forearm", own_hint=True),
    Answer(ch01.check_hand_velocity, "points at θ₁+θ₂, not at θ₂",
        lambda a, b, ra, rb: ra * UPPER * np.array([-np.sin(a), np.cos(a)])
        + rb * FORE * np.array([-np.sin(b), np.cos(b)]),
        MISTAKE, "points at θ₁+θ₂, not at θ₂", own_hint=True),
    Answer(ch01.check_keyed_inbetween, "not equally spaced",
        lambda times, keys, t: _by_hand(np.linspace(times[0], times[-1], len(keys)), keys, t),
        MISTAKE, "not equally spaced", own_hint=True),
    Answer(ch01.check_keyed_inbetween, "holds the previous key",
        lambda times, keys, t: keys[max(0, int(np.searchsorted(times, t, side="right")) - 1)],
        MISTAKE, "holds the previous key", own_hint=True),
]


def test_library_references_agree_with_the_hand_written_ones():
    """The checkers' private references are the formulas the chapters derive."""
    rng = np.random.default_rng(0)
    for a, b, c in rng.uniform(-1.5, 1.5, (20, 3)):
        R = euler.to_matrix([a, b, c], "ZYX")
        assert np.allclose(zyx_angles(R), [a, b, c])
        assert np.allclose(rate_axes(a, b, c), ch02._rate_axes(a, b, c))
        assert np.allclose(hand_velocity(a, b, c, 0.5), ch01._hand_velocity(a, b, c, 0.5))
        assert np.allclose(fixed_axes_jacobian([a, b, c]), ch03._jacobian([a, b, c]))
        # the lost direction is perpendicular to every angular velocity the rates can give
        J = ch03._jacobian([a, np.pi / 2, c])
        assert np.allclose(ch03._lost_direction(a, c) @ J, 0, atol=1e-12)


def test_the_library_is_usable_again_after_a_refused_call():
    ch02.check_zyx_angles(lambda R: euler.from_matrix(R, "ZYX"))
    assert np.allclose(euler.from_matrix(np.eye(3), "ZYX"), 0)
    ch01.check_keyed_inbetween(lambda ts, keys, t: channels.LinearSpline(keys, ts).evaluate(t))
    assert "evaluate" not in vars(channels.LinearSpline)  # the inherited method is back
    assert channels.LinearSpline([0.0, 2.0], [0.0, 1.0]).evaluate(0.5) == 1.0
    assert np.allclose(Quaternion(1.0, 0, 0, 0).to_euler("ZYX"), 0)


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
