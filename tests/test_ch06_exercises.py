"""Chapter 06's checkers: right answers in the forms a student writes pass, typical mistakes
are named with a hint that is true for them, and near misses fail."""

from __future__ import annotations

import numpy as np
import pytest

from qanim import Quaternion
from qanim.exercises import ch06
from qanim.interpolate import SquadSpline

# ---- exercise 1: slerp by halving ---------------------------------------------------------------


def halving(q0, q1, t):
    if q0 @ q1 < 0:
        q1 = -q1
    if t in (0, 1):
        return q1 if t == 1 else q0
    m = (q0 + q1) / np.linalg.norm(q0 + q1)
    return halving(q0, m, 2 * t) if t < 0.5 else halving(m, q1, 2 * t - 1)


def halving_as_given(q0, q1, t):
    """Halving without the short-way flip."""
    if t in (0, 1):
        return q1 if t == 1 else q0
    m = (q0 + q1) / np.linalg.norm(q0 + q1)
    return halving_as_given(q0, m, 2 * t) if t < 0.5 else halving_as_given(m, q1, 2 * t - 1)


def bisect_loop(q0, q1, t):
    if q0 @ q1 < 0:
        q1 = -q1
    low, high = 0.0, 1.0
    while t not in (low, high):
        m, mid = (q0 + q1) / np.linalg.norm(q0 + q1), (low + high) / 2
        if t == mid:
            return m
        low, high, q0, q1 = (low, mid, q0, m) if t < mid else (mid, high, m, q1)
    return q0 if t == low else q1


def weights_atan2(q0, q1, t):
    if q0 @ q1 < 0:
        q1 = -q1
    theta = 2 * np.arctan2(np.linalg.norm(q1 - q0), np.linalg.norm(q1 + q0))
    if theta < 1e-8:
        return (1 - t) * q0 + t * q1
    return (np.sin((1 - t) * theta) * q0 + np.sin(t * theta) * q1) / np.sin(theta)


def weights_acos(q0, q1, t):
    d = q0 @ q1
    if d < 0:
        q1, d = -q1, -d
    theta = np.arccos(min(d, 1.0))
    if theta < 1e-6:
        v = (1 - t) * q0 + t * q1
        return v / np.linalg.norm(v)
    return (np.sin((1 - t) * theta) * q0 + np.sin(t * theta) * q1) / np.sin(theta)


def power(q0, q1, t):
    a, b = Quaternion(q0), Quaternion(q1)
    return a * (a.inverse() * (-b if a.dot(b) < 0 else b)) ** t


def w_rule(q0, q1, t):
    return halving_as_given(q0, -q1 if q1[0] < 0 else q1, t)


def nlerp(q0, q1, t):
    q1 = -q1 if q0 @ q1 < 0 else q1
    v = (1 - t) * q0 + t * q1
    return v / np.linalg.norm(v)


def lerp(q0, q1, t):
    return (1 - t) * q0 + t * (-q1 if q0 @ q1 < 0 else q1)


def flip_q0(q0, q1, t):
    return halving_as_given(-q0 if q0 @ q1 < 0 else q0, q1, t)


def whole_angle(q0, q1, t):
    q1 = -q1 if q0 @ q1 < 0 else q1
    theta = 2 * np.arccos(np.clip(q0 @ q1, -1, 1))
    if theta < 1e-8:
        return (1 - t) * q0 + t * q1
    return (np.sin((1 - t) * theta) * q0 + np.sin(t * theta) * q1) / np.sin(theta)


def one_halving_then_nlerp(q0, q1, t):
    q1 = -q1 if q0 @ q1 < 0 else q1
    m = (q0 + q1) / np.linalg.norm(q0 + q1)
    v = (1 - 2 * t) * q0 + 2 * t * m if t <= 0.5 else (2 - 2 * t) * m + (2 * t - 1) * q1
    return v / np.linalg.norm(v)


def no_limit_weights(q0, q1, t):
    q1 = -q1 if q0 @ q1 < 0 else q1
    theta = np.arccos(np.clip(q0 @ q1, -1, 1))
    with np.errstate(all="ignore"):
        return (np.sin((1 - t) * theta) * q0 + np.sin(t * theta) * q1) / np.sin(theta)


# ---- exercise 2: the speed of nlerp -------------------------------------------------------------


def _phi(theta, t):
    return np.arctan2(t * np.sin(theta), 1 - t + t * np.cos(theta))


def speed_exact(theta, t):
    return np.sin(theta) / (1 - 2 * t * (1 - t) * (1 - np.cos(theta)))


def speed_quotient_rule(theta, t):
    y, x = t * np.sin(theta), 1 - t + t * np.cos(theta)
    return (x * np.sin(theta) - y * (np.cos(theta) - 1)) / (x * x + y * y)


def speed_central(theta, t, h=1e-4):
    return (_phi(theta, t + h) - _phi(theta, t - h)) / (2 * h)


def speed_forward(theta, t, h=1e-6):
    return (_phi(theta, t + h) - _phi(theta, t)) / h


# ---- exercise 3: squad's controls on uneven times -----------------------------------------------


def timed_loop(keys, times):
    q, out = Quaternion(keys), [keys[0]]
    for i in range(1, len(q) - 1):
        before, after = times[i] - times[i - 1], times[i + 1] - times[i]
        ahead, behind = (q[i].inverse() * q[i + 1]).log(), (q[i].inverse() * q[i - 1]).log()
        x = (ahead * before + behind * after) * (-1 / (2 * (before + after)))
        out.append((q[i] * x.exp()).array)
    return np.array([*out, keys[-1]])


def timed_rotvecs(keys, times):
    """The same with rotation vectors (twice the logs) and from_rotvec."""
    q, out = Quaternion(keys), [keys[0]]
    for i in range(1, len(q) - 1):
        before, after = times[i] - times[i - 1], times[i + 1] - times[i]
        ahead = (q[i].inverse() * q[i + 1]).to_rotvec()
        behind = (q[i].inverse() * q[i - 1]).to_rotvec()
        out.append(
            (
                q[i]
                * Quaternion.from_rotvec(
                    -(before * ahead + after * behind) / (2 * (before + after))
                )
            ).array
        )
    return np.array([*out, keys[-1]])


def timed_end_one_sided(keys, times):
    """Only the first end wrong: s_0 from its one neighbour."""
    q, out = Quaternion(keys), timed_loop(keys, times)
    out[0] = (q[0] * ((q[0].inverse() * q[1]).log() * -0.25).exp()).array
    return out


def rates_averaged(keys, times):
    """x = −(L₊/h_i + L₋/h_{i−1})/4: the uniform rule applied to rates per unit time."""
    q, out = Quaternion(keys), [keys[0]]
    for i in range(1, len(q) - 1):
        before, after = times[i] - times[i - 1], times[i + 1] - times[i]
        ahead, behind = (q[i].inverse() * q[i + 1]).log(), (q[i].inverse() * q[i - 1]).log()
        out.append((q[i] * ((ahead * (1 / after) + behind * (1 / before)) * -0.25).exp()).array)
    return np.array([*out, keys[-1]])


CASES = [
    # checker, answer, status, words the hint must contain ("" for the general hint)
    (ch06.check_slerp, halving, "correct", None),
    (ch06.check_slerp, bisect_loop, "correct", None),
    (ch06.check_slerp, weights_atan2, "correct", None),
    (ch06.check_slerp, weights_acos, "correct", None),
    (ch06.check_slerp, power, "correct", None),
    (ch06.check_slerp, lambda q0, q1, t: list(halving(q0, q1, t)), "correct", None),
    (ch06.check_slerp, w_rule, "wrong", "flip q1 when q0·q1 < 0"),
    (ch06.check_slerp, halving_as_given, "wrong", "take the short way"),
    (ch06.check_slerp, nlerp, "wrong", "that is nlerp"),
    (ch06.check_slerp, lerp, "wrong", "slide's formula"),
    (ch06.check_slerp, flip_q0, "wrong", "flip q1, not q0"),
    (ch06.check_slerp, whole_angle, "wrong", "half the rotation angle"),
    (ch06.check_slerp, one_halving_then_nlerp, "wrong", "halve again"),
    (ch06.check_slerp, no_limit_weights, "wrong", "equal keys must work too"),
    (ch06.check_nlerp_speed, speed_exact, "correct", None),
    (ch06.check_nlerp_speed, speed_quotient_rule, "correct", None),
    (ch06.check_nlerp_speed, speed_central, "correct", None),
    (ch06.check_nlerp_speed, lambda th, t: speed_central(th, t, 1e-5), "correct", None),
    (ch06.check_nlerp_speed, lambda th, t: speed_forward(th, t, 1e-8), "correct", None),
    (ch06.check_nlerp_speed, lambda th, t: speed_forward(th, t, 1e-3), "wrong", "differentiate"),
    (ch06.check_nlerp_speed, lambda th, t: th, "wrong", "slerp's speed"),
    (ch06.check_nlerp_speed, lambda th, t: 2 * speed_exact(th, t), "wrong", "2 dφ/dt"),
    (ch06.check_nlerp_speed, lambda th, t: np.rad2deg(speed_exact(th, t)), "wrong", "radians"),
    (ch06.check_nlerp_speed, lambda th, t: np.sin(th), "wrong", "differentiate"),
    (
        ch06.check_nlerp_speed,
        lambda th, t: np.sin(th) / (1 - 2 * t * (1 - t) * (1 + np.cos(th))),
        "wrong",
        "differentiate",
    ),
    (ch06.check_squad_controls, timed_loop, "correct", None),
    (ch06.check_squad_controls, timed_rotvecs, "correct", None),
    (ch06.check_squad_controls, lambda k, t: Quaternion(timed_loop(k, t)), "correct", None),
    (
        ch06.check_squad_controls,
        lambda k, t: ch06._variant(k, t, timed=False),
        "wrong",
        "evenly spaced keys",
    ),
    (
        ch06.check_squad_controls,
        lambda k, t: ch06._variant(k, t, swapped=True),
        "wrong",
        "durations are swapped",
    ),
    (
        ch06.check_squad_controls,
        lambda k, t: ch06._variant(k, t, factor=1.0),
        "wrong",
        "a factor 2",
    ),
    (ch06.check_squad_controls, lambda k, t: ch06._variant(k, t, factor=-2.0), "wrong", "the sign"),
    (
        ch06.check_squad_controls,
        lambda k, t: ch06._variant(k, t, world=True),
        "wrong",
        "world frame; with q_i on the left",
    ),
    (
        ch06.check_squad_controls,
        lambda k, t: ch06._variant(k, t, exp_first=True),
        "wrong",
        "write q_i exp(x)",
    ),
    (ch06.check_squad_controls, lambda k, t: -timed_loop(k, t), "wrong", "on q_i's side"),
    (ch06.check_squad_controls, ch06._one_sided_ends, "wrong", "one neighbour only"),
    (
        ch06.check_squad_controls,
        lambda k, t: SquadSpline(Quaternion(k), t).controls.array,
        "wrong",
        "SquadSpline.controls",
    ),
    (ch06.check_squad_controls, timed_end_one_sided, "wrong", "end controls are the end keys"),
    (ch06.check_squad_controls, rates_averaged, "wrong", "make them equal and solve for x"),
]


@pytest.mark.parametrize("checker, answer, status, words", CASES)
def test_each_answer_gets_its_verdict_and_a_true_hint(checker, answer, status, words):
    verdict = checker(answer)
    assert verdict.status == status, verdict
    if words is not None:
        assert words in verdict.hint + verdict.message, verdict


def test_the_w_rule_and_the_dot_rule_disagree_on_some_case():
    """The short way is flip-when-q0·q1 < 0; flip-when-w < 0 must fail on some case."""
    disagree = [(q0, q1) for q0, q1, _ in ch06._KEYS if (q0 @ q1 < 0) != (q1[0] < 0)]
    assert len(disagree) >= 2


def test_the_one_control_answer_makes_squad_c1_in_time():
    """The reference of exercise 3: ω per unit time equal on both sides of each inner key."""
    from qanim import squad

    for keys, times in ch06._SQUAD_KEYS:
        times = np.asarray(times)
        q, s, h, dt = (
            Quaternion(keys),
            Quaternion(ch06._timed_controls(keys, times)),
            np.diff(times),
            1e-7,
        )
        for i in range(1, len(keys) - 1):
            leaving = (
                squad(q[i], q[i + 1], s[i], s[i + 1], dt / h[i]) * q[i].inverse()
            ).to_rotvec() / dt
            arriving = (
                q[i] * squad(q[i - 1], q[i], s[i - 1], s[i], 1 - dt / h[i - 1]).inverse()
            ).to_rotvec() / dt
            assert np.allclose(leaving, arriving, atol=1e-4)


def test_stubs_are_unsolved_and_near_misses_fail():
    def stub(*args):
        raise NotImplementedError

    for checker in (ch06.check_slerp, ch06.check_nlerp_speed, ch06.check_squad_controls):
        assert checker(stub).status == "unsolved"
    assert not ch06.check_squad_controls(lambda k, t: timed_loop(k, t) + 1e-4)
    assert not ch06.check_slerp(lambda q0, q1, t: halving(q0, q1, t) + 1e-6)
