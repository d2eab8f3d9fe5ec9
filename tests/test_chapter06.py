"""The sweeps behind chapter 06's sentences (each test quotes the sentence it checks).

``ANSWERS``: answers to the chapter's checkers, one :class:`tests.checkers.Answer` each, run by
``tests/test_checkers.py``; below the table, the checkers' own tests, and those of the
chapter's explorer presets (:mod:`qanim.figures.ch06`): the plane follows a path, the
projection of S³."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from qanim import Quaternion, interpolate, slerp, squad, squad_controls
from qanim.exercises import (
    ch06,
)
from qanim.figures.ch06 import PlaneOnPath, stereographic
from qanim.interpolate import SlerpSpline, SquadSpline
from tests.checkers import MISTAKE, NEAR_MISS, RIGHT, Answer

T = np.linspace(0, 1, 201)
EPS = np.finfo(float).eps


def turned(path: Quaternion) -> np.ndarray:
    """Total rotation along sampled paths (samples along axis 0), in degrees."""
    return np.rad2deg(np.sum(path[:-1].angle_to(path[1:]), axis=0))


def jumps(curve, at: np.ndarray, h: float = 1e-7) -> np.ndarray:
    """|ω just after − ω just before| at the times ``at``."""
    return np.linalg.norm(curve.evaluate(at + h, nu=1) - curve.evaluate(at - h, nu=1), axis=-1)


def test_only_slerp_turns_at_a_constant_speed():
    """Checks "of the three, only slerp turns at a constant speed" (100 random pairs of keys)."""
    pairs = Quaternion.random((2, 100), rng=np.random.default_rng(60))
    spread = {
        f.__name__: np.ptp(
            np.linalg.norm(interpolate.angular_velocity(f(*pairs, T[:, None]), T), axis=-1), axis=0
        )
        for f in (slerp, interpolate.nlerp)
    }
    assert spread["slerp"].max() < 1e-9 and spread["nlerp"].min() > 1e-3


def test_acos_loses_digits_and_atan2_keeps_them():
    """Checks "one rounding of q₀·q₁ … moves θ by up to about ε/(2θ) — a relative error up to
    ε/(2θ²): half the digits at θ ≈ 1e-4, the whole angle below θ ≈ 1e-8 … The library computes
    θ = 2 atan2(|q₁ − q₀|, |q₁ + q₀|), which keeps its digits." and "Both slerps are right to
    the last digit"."""
    separations = np.logspace(-15, -1, 57)
    axis = np.array([0.6, 0.0, 0.8])
    apart = Quaternion.from_rotvec(separations[:, None] * axis)
    theta = separations / 2
    acos_theta = np.arccos(np.clip(apart.w, -1, 1))
    atan2_theta = 2 * np.arctan2(
        np.linalg.norm(apart.array - [1, 0, 0, 0], axis=-1),
        np.linalg.norm(apart.array + [1, 0, 0, 0], axis=-1),
    )
    acos_error = np.abs(acos_theta - theta) / theta
    assert np.all(acos_error <= 2 * EPS / theta**2)  # the bound ε/(2θ²), with a margin of 4
    assert np.all(acos_error[theta < 1e-8] > 0.5)  # the whole angle lost
    half = np.argmin(np.abs(theta - 1e-4))
    assert 1e-9 < acos_error[half] < 1e-7  # about half of the 16 digits
    assert (np.abs(atan2_theta - theta) / theta).max() < 4e-16
    exact = Quaternion.from_rotvec(0.3 * separations[:, None] * axis)
    safe = np.where(acos_theta > 0, acos_theta, 1.0)[:, None]
    weights = [
        np.where(acos_theta[:, None] > 0, np.sin(w * safe) / np.sin(safe), w) for w in (0.7, 0.3)
    ]
    acos_slerp = weights[0] * np.array([1.0, 0, 0, 0]) + weights[1] * apart.array
    for q in (acos_slerp, slerp(Quaternion.identity(), apart, 0.3).array):
        step_error = np.linalg.norm(q[:, 1:] - exact.vector, axis=-1) / exact.angle()
        assert step_error.max() < 4e-16


def test_the_weights_are_flat_in_theta():
    """Checks "sin(tθ)/sin θ = t (1 + (1 − t²) θ²/6 + …), so even a θ wrong by 100 % moves them by
    at most about θ²/5"."""
    t = np.linspace(0, 1, 101)[:, None]
    theta = np.logspace(-6, -1, 30)
    weight = np.sin(t * theta) / np.sin(theta)
    series = t * (1 + (1 - t**2) * theta**2 / 6)
    assert np.all(np.abs(weight - series) <= theta**4 / 50 + 4 * EPS)  # the next term is O(θ⁴)
    assert not np.allclose(weight, t * (1 - (1 - t**2) * theta**2 / 6), rtol=0, atol=1e-5)
    limit = t + 0 * theta  # the weights at θ = 0 (acos's θ wrong by −100 %)
    doubled = np.sin(2 * t * theta) / np.sin(2 * theta)  # θ wrong by +100 %
    for wrong in (limit, doubled):
        assert np.all(np.abs(wrong - weight) <= theta**2 / 5)


def test_short_and_long_way_add_up_to_a_full_turn():
    """Checks "one way turns by the angle between them, the other by 360° minus it" (200 random
    pairs)."""
    rng = np.random.default_rng(61)
    p0, p1 = Quaternion.random((2, 200), rng=rng)
    far = Quaternion(np.where(p0.dot(p1)[:, None] > 0, -p1.array, p1.array))
    short_ways = turned(slerp(p0, p1, T[:, None]))
    long_ways = turned(slerp(p0, far, T[:, None], shortest=False))
    assert np.allclose(short_ways + long_ways, 360)
    assert np.allclose(short_ways, np.rad2deg(p0.angle_to(p1)))


def test_a_tie_at_180_degrees_keeps_the_path_equivariant():
    """Checks "slerp keeps q₁ as given when the dot product is within rounding of 0, so rotating
    both keys rotates the path" (200 random pairs of keys 180° apart)."""
    rng = np.random.default_rng(62)
    p0 = Quaternion.random(200, rng=rng)
    half_turn = p0 * Quaternion(np.c_[np.zeros(200), rng.standard_normal((200, 3))]).normalized()
    r = Quaternion.random(200, rng=rng)
    rotated = slerp(r * p0, r * half_turn, T[:, None])
    assert np.abs(rotated.array - (r * slerp(p0, half_turn, T[:, None])).array).max() < 1e-12


def test_euler_lerp_never_turns_less_than_slerp():
    """Checks "A path that leaves the arc turns farther" and "nlerp … turns exactly as far" (300
    random pairs of Euler keys, three orders)."""
    angles = np.random.default_rng(63).uniform(-np.pi, np.pi, (2, 300, 3))
    for order in ("XYZ", "ZYX", "ZXZ"):
        ends = Quaternion.from_euler(angles, order)
        mixed = (1 - T)[:, None, None] * angles[0] + T[:, None, None] * angles[1]
        arc = slerp(ends[0], ends[1], T[:, None])
        assert np.all(turned(Quaternion.from_euler(mixed, order)) - turned(arc) > -1e-6)
        nlerped = turned(interpolate.nlerp(ends[0], ends[1], T[:, None]))
        assert np.abs(nlerped - turned(arc)).max() < 1e-9
        pace = ends[0].angle_to(arc) - T[:, None] * ends[0].angle_to(ends[1])
        assert np.abs(pace).max() < 1e-7


def _keys() -> Quaternion:
    angles = [[0, 0, 0], [40, 10, 60], [80, -30, 90], [60, -60, 170], [10, -20, 220]]
    return interpolate.sign_consistent(Quaternion.from_euler(np.deg2rad(angles), "ZYX"))


def test_the_two_rates_at_a_key_for_any_trial_control():
    """Checks "leaving qᵢ … rate = L₊ + 2x; arriving at qᵢ … rate = −L₋ − 2x" (50 random trial
    controls at key 2, against difference quotients)."""
    keys, i, dt = _keys(), 2, 1e-7
    q_i = keys[i]
    ahead, behind = (q_i.inverse() * keys[i + 1]).log(), (q_i.inverse() * keys[i - 1]).log()
    shoemake = squad_controls(keys)
    rng = np.random.default_rng(64)
    for _ in range(50):
        x = Quaternion(np.r_[0.0, 0.3 * rng.standard_normal(3)])
        s_i = q_i * x.exp()
        leaving = (q_i.inverse() * squad(q_i, keys[i + 1], s_i, shoemake[i + 1], dt)).log()
        arriving = (squad(keys[i - 1], q_i, shoemake[i - 1], s_i, 1 - dt).inverse() * q_i).log()
        assert np.allclose(leaving.vector / dt, (ahead + 2 * x).vector, atol=1e-5)
        assert np.allclose(arriving.vector / dt, (-behind - 2 * x).vector, atol=1e-5)


def test_squad_is_c1_on_random_keys_with_steps_up_to_nearly_180_degrees():
    """Checks "`tests/test_chapter06.py` checks the C¹ claim over 100 random sets of six keys
    (steps up to 176.5°, median 55°), even and uneven times"."""
    rng = np.random.default_rng(26)
    steps = Quaternion.from_rotvec(
        rng.normal(size=(5, 100, 3)) * rng.uniform(0.2, 1.2, (1, 100, 1))
    )
    walk = [Quaternion.random(100, rng=rng)]
    for step in steps:
        walk.append(step * walk[-1])
    keys = interpolate.sign_consistent(Quaternion(np.stack([k.array for k in walk])))
    sizes = np.rad2deg(keys[:-1].angle_to(keys[1:]))
    assert round(float(sizes.max()), 1) == 176.5 and round(float(np.median(sizes))) == 55
    times = np.r_[0.0, np.cumsum(rng.uniform(0.3, 2.0, 5))]
    assert jumps(SlerpSpline(keys), np.arange(1.0, 5)).min() > 1e-2
    assert jumps(SquadSpline(keys), np.arange(1.0, 5)).max() < 1e-4
    assert jumps(SquadSpline(keys, times), times[1:-1]).max() < 1e-4


# ---- the checkers: answers a student might write, and the verdict each gets ---------------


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


def _slerp_by_hand(q0, q1, t):
    q1 = -q1 if q0 @ q1 < 0 else q1
    theta = 2 * math.atan2(np.linalg.norm(q1 - q0), np.linalg.norm(q1 + q0))
    if theta < 1e-8:
        return list((1 - t) * q0 + t * q1)
    return list((math.sin((1 - t) * theta) * q0 + math.sin(t * theta) * q1) / math.sin(theta))


def _slerp_as_given(q0, q1, t):  # the textbook formula without the short-way flip
    theta = np.arccos(np.clip(q0 @ q1, -1.0, 1.0))
    return (np.sin((1 - t) * theta) * q0 + np.sin(t * theta) * q1) / np.sin(theta)


ANSWERS = [
    Answer(ch06.check_slerp, "halving", halving, RIGHT),
    Answer(ch06.check_slerp, "bisect loop", bisect_loop, RIGHT),
    Answer(ch06.check_slerp, "weights atan2", weights_atan2, RIGHT),
    Answer(ch06.check_slerp, "weights acos", weights_acos, RIGHT),
    Answer(ch06.check_slerp, "power", power, RIGHT),
    Answer(ch06.check_slerp, "list(halving(q0, q1, t))",
        lambda q0, q1, t: list(halving(q0, q1, t)),
        RIGHT),
    Answer(ch06.check_slerp, "w rule", w_rule, MISTAKE, "flip q1 when q0·q1 < 0"),
    Answer(ch06.check_slerp, "halving as given", halving_as_given, MISTAKE, "take the short way"),
    Answer(ch06.check_slerp, "nlerp", nlerp, MISTAKE, "that is nlerp"),
    Answer(ch06.check_slerp, "lerp", lerp, MISTAKE, "slide's formula"),
    Answer(ch06.check_slerp, "flip q0", flip_q0, MISTAKE, "flip q1, not q0"),
    Answer(ch06.check_slerp, "whole angle", whole_angle, MISTAKE, "half the rotation angle"),
    Answer(ch06.check_slerp, "one halving then nlerp",
        one_halving_then_nlerp,
        MISTAKE, "halve again"),
    Answer(ch06.check_slerp, "no limit weights",
        no_limit_weights,
        MISTAKE, "equal keys must work too"),
    Answer(ch06.check_nlerp_speed, "speed exact", speed_exact, RIGHT),
    Answer(ch06.check_nlerp_speed, "speed quotient rule", speed_quotient_rule, RIGHT),
    Answer(ch06.check_nlerp_speed, "speed central", speed_central, RIGHT),
    Answer(ch06.check_nlerp_speed, "speed_central(th, t, 1e-5)",
        lambda th, t: speed_central(th, t, 1e-5),
        RIGHT),
    Answer(ch06.check_nlerp_speed, "speed_forward(th, t, 1e-8)",
        lambda th, t: speed_forward(th, t, 1e-8),
        RIGHT),
    Answer(ch06.check_nlerp_speed, "speed_forward(th, t, 1e-3)",
        lambda th, t: speed_forward(th, t, 1e-3),
        MISTAKE, "differentiate"),
    Answer(ch06.check_nlerp_speed, "th", lambda th, t: th, MISTAKE, "slerp's speed"),
    Answer(ch06.check_nlerp_speed, "2 * speed_exact(th, t)",
        lambda th, t: 2 * speed_exact(th, t),
        MISTAKE, "2 dφ/dt"),
    Answer(ch06.check_nlerp_speed, "np.rad2deg(speed_exact(th, t))",
        lambda th, t: np.rad2deg(speed_exact(th, t)),
        MISTAKE, "radians"),
    Answer(ch06.check_nlerp_speed, "np.sin(th)",
        lambda th, t: np.sin(th),
        MISTAKE, "differentiate"),
    Answer(ch06.check_nlerp_speed, "differentiate",
        lambda th, t: np.sin(th) / (1 - 2 * t * (1 - t) * (1 + np.cos(th))),
        MISTAKE, "differentiate"),
    Answer(ch06.check_squad_controls, "timed loop", timed_loop, RIGHT),
    Answer(ch06.check_squad_controls, "timed rotvecs", timed_rotvecs, RIGHT),
    Answer(ch06.check_squad_controls, "Quaternion(timed_loop(k, t))",
        lambda k, t: Quaternion(timed_loop(k, t)),
        RIGHT),
    Answer(ch06.check_squad_controls, "ch06._variant(k, t, timed=False)",
        lambda k, t: ch06._variant(k, t, timed=False),
        MISTAKE, "evenly spaced keys"),
    Answer(ch06.check_squad_controls, "ch06._variant(k, t, swapped=True)",
        lambda k, t: ch06._variant(k, t, swapped=True),
        MISTAKE, "durations are swapped"),
    Answer(ch06.check_squad_controls, "ch06._variant(k, t, factor=1.0)",
        lambda k, t: ch06._variant(k, t, factor=1.0),
        MISTAKE, "a factor 2"),
    Answer(ch06.check_squad_controls, "ch06._variant(k, t, factor=-2.0)",
        lambda k, t: ch06._variant(k, t, factor=-2.0),
        MISTAKE, "the sign"),
    Answer(ch06.check_squad_controls, "ch06._variant(k, t, world=True)",
        lambda k, t: ch06._variant(k, t, world=True),
        MISTAKE, "world frame; with q_i on the left"),
    Answer(ch06.check_squad_controls, "ch06._variant(k, t, exp_first=True)",
        lambda k, t: ch06._variant(k, t, exp_first=True),
        MISTAKE, "write q_i exp(x)"),
    Answer(ch06.check_squad_controls, "-timed_loop(k, t)",
        lambda k, t: -timed_loop(k, t),
        MISTAKE, "on q_i's side"),
    Answer(ch06.check_squad_controls, "one sided ends",
        ch06._one_sided_ends,
        MISTAKE, "one neighbour only"),
    Answer(ch06.check_squad_controls, "SquadSpline(Quaternion(k), t).controls.array",
        lambda k, t: SquadSpline(Quaternion(k), t).controls.array,
        MISTAKE, "SquadSpline.controls"),
    Answer(ch06.check_squad_controls, "timed end one sided",
        timed_end_one_sided,
        MISTAKE, "end controls are the end keys"),
    Answer(ch06.check_squad_controls, "rates averaged",
        rates_averaged,
        MISTAKE, "make them equal and solve for x"),
    Answer(ch06.check_slerp, "slerp", ch06._slerp, RIGHT),
    Answer(ch06.check_slerp, "slide slerp", ch06._slide_slerp, MISTAKE, "slide's formula"),
    Answer(ch06.check_nlerp_speed, "nlerp speed", ch06._nlerp_speed, RIGHT),
    Answer(ch06.check_nlerp_speed, "np.asarray(theta, float)",
        lambda theta, t: np.asarray(theta, float),
        MISTAKE, "slerp's speed"),
    Answer(ch06.check_slerp, "by hand, as a list", _slerp_by_hand, RIGHT),
    Answer(ch06.check_nlerp_speed, "the closed form with math",
        lambda theta, t: (
            math.sin(theta) / (1 - 2 * t * (1 - t) * (1 - math.cos(theta)))
        ),
        RIGHT),
    Answer(ch06.check_slerp, "_slerp_as_given(q0, q1, t)",
        lambda q0, q1, t: _slerp_as_given(q0, q1, t),
        MISTAKE, "take the short way", own_hint=True),
    Answer(ch06.check_squad_controls, "near miss",
        lambda k, t: timed_loop(k, t) + 1e-4, NEAR_MISS, "expected"),
    Answer(ch06.check_slerp, "near miss by 1e-6",
        lambda q0, q1, t: halving(q0, q1, t) + 1e-6, NEAR_MISS, "expected"),
]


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


# ---- the explorer presets (qanim.figures.ch06) ---------------------------------------------------


def test_stereographic_projection_sends_great_circles_through_the_identity_to_lines():
    ends = Quaternion.random(10, rng=0)
    circles = slerp(Quaternion.identity(), ends, np.linspace(0, 1, 30)[:, None])
    projected = stereographic(circles)
    assert_allclose(np.cross(projected, projected[-1]), 0.0, atol=1e-12)
    angle = circles.angle()  # (cos s, sin s r) lands at tan(s/2) r, with 2s the rotation angle
    assert_allclose(np.linalg.norm(projected, axis=-1), np.tan(angle / 4), atol=1e-12)


@pytest.fixture(scope="module")
def plane():
    scene = PlaneOnPath("test", keys=2, window_size=(240, 180))
    yield scene
    scene.scene.close()


def test_following_a_path_changes_the_picture(plane):
    path = slerp(
        Quaternion.identity(), Quaternion.from_axis_angle([0, 0, 1], 2.0), np.linspace(0, 1, 50)
    )
    plane.follow(path, 0, keys=(path[0], path[-1]))
    start = plane.scene.image()
    plane.follow(path, 49, keys=(path[0], path[-1]))
    assert not np.array_equal(plane.scene.image(), start)
    with pytest.raises(ValueError, match="1 to 201 points"):
        plane.draw(Quaternion.identity(300))
