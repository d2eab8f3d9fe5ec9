"""Exercises of chapter 09 (key-frame animation): an in-between by hand, a key that makes
the motion pass a pose on time, and where Euler-angle in-betweens go the long way."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from qanim.exercises.framework import Verdict, check
from qanim.interpolate import slerp
from qanim.keyframes import ValueTrack
from qanim.quaternion import Quaternion

__all__ = ["check_end_key", "check_hermite_inbetween", "check_long_way_segments"]


# ---- 1. an in-between by hand ------------------------------------------------------------------


def _hermite(p0, p1, m0, m1, t0, t1, t) -> np.ndarray:
    track = ValueTrack([t0, t1], [p0, p1], "hermite", tangents=[m0, m1])
    return track.evaluate(t)


def _basis(t0, t1, t):
    u = (t - t0) / (t1 - t0)
    return u, (2 * u**3 - 3 * u**2 + 1), (3 * u**2 - 2 * u**3), (u**3 - 2 * u**2 + u), (u**3 - u**2)


def _unscaled(p0, p1, m0, m1, t0, t1, t):
    """The slopes used per unit u, not per second: the factor h = t1 − t0 forgotten."""
    _, a, b, c, d = _basis(t0, t1, t)
    return a * p0 + b * p1 + c * m0 + d * m1


def _raw_time(p0, p1, m0, m1, t0, t1, t):
    """The basis evaluated at the time itself instead of the segment parameter u."""
    return _hermite(p0, p1, m0, m1, 0.0, 1.0, np.clip(t, 0.0, 1.0))


_HERMITE_CASES = [
    (10.0, 70.0, 0.0, 0.0, 1.0, 3.0, 1.5),
    (10.0, 70.0, 40.0, -20.0, 1.0, 3.0, 2.5),
    (-30.0, 45.0, 100.0, 100.0, 0.5, 1.0, 0.6),
    (0.0, 90.0, 0.0, 360.0, 2.0, 2.5, 2.4),
]


def check_hermite_inbetween(student: Callable[..., Any]) -> Verdict:
    """Exercise: ``inbetween(p0, p1, m0, m1, t0, t1, t)``: a channel keyed ``p0`` at ``t0``
    and ``p1`` at ``t1`` with slopes ``m0``, ``m1`` per second; its cubic Hermite value at ``t``."""
    return check(
        "An in-between by hand",
        student,
        _hermite,
        _HERMITE_CASES,
        hint="write the cubic in u = (t − t0)/(t1 − t0) as a sum of four cubics, one for each "
        "of p0, p1, m0, m1 (each has value or slope 1 at one end and 0 elsewhere), and check "
        "your curve at the keys: value p0 and slope m0 at t0, p1 and m1 at t1 (per second).",
        diagnoses=[
            (
                _unscaled,
                "the slopes are per second, the basis per unit of u: multiply m0 and m1 by "
                "h = t1 − t0 (dp/du = h dp/dt).",
            ),
            (
                lambda p0, p1, m0, m1, t0, t1, t: p0 + (t - t0) / (t1 - t0) * (p1 - p0),
                "that is a straight line between the keys; the slopes must shape the curve.",
            ),
            (_raw_time, "evaluate the basis at u = (t − t0)/(t1 − t0), not at the time t."),
            (
                lambda p0, p1, m0, m1, t0, t1, t: _hermite(p0, p1, m1, m0, t0, t1, t),
                "the slopes are swapped: m0 belongs to the key at t0, m1 to the key at t1.",
            ),
            (
                lambda p0, p1, m0, m1, t0, t1, t: _hermite(p0, p1, 0.0, 0.0, t0, t1, t),
                "that curve has zero slope at both keys: m0 and m1 must enter it.",
            ),
            (
                lambda p0, p1, m0, m1, t0, t1, t: _unscaled(
                    p0, p1, m0 / (t1 - t0), m1 / (t1 - t0), t0, t1, t
                ),
                "dp/du = h dp/dt: multiply the slopes by h = t1 − t0, do not divide.",
            ),
        ],
        atol=1e-9,
    )


# ---- 2. a key that makes the motion pass a pose on time ----------------------------------------


def _about(axis: list[float], degrees: float) -> np.ndarray:
    return Quaternion.from_axis_angle(axis, degrees, degrees=True).array


def _end_key(q_start, q_target, t_target, t_end) -> np.ndarray:
    q0, target = Quaternion(q_start), Quaternion(q_target)
    return (q0 * (q0.inverse() * target) ** (t_end / t_target)).array


_END_CASES = [
    (_about([0, 0, 1], 0.0), _about([0, 0, 1], 30.0), 1.0, 2.5),
    (_about([1, 0, 0], 20.0), _about([1, 1, 0], 50.0), 0.8, 2.0),
    (_about([0, 1, 0], -40.0), _about([1, 2, 3], 25.0), 1.5, 2.5),
]


def check_end_key(student: Callable[..., Any]) -> Verdict:
    """Exercise: ``end_key(q_start, q_target, t_target, t_end)``: the key at ``t_end`` that
    makes a slerp track keyed ``q_start`` at 0 pass ``q_target`` at ``t_target``."""
    return check(
        "A key that passes a pose on time",
        student,
        _end_key,
        _END_CASES,
        hint="slerp turns at constant speed about one axis: q(t) = q0 (q0⁻¹ q_end)^(t/t_end). "
        "Solve q(t_target) = q_target for q_end.",
        diagnoses=[
            (
                lambda q0, qt, t_target, t_end: np.asarray(qt),
                "with the target as the end key the joint reaches it at t_end, not at t_target: "
                "the key must lie beyond it, on the same arc.",
            ),
            (
                lambda q0, qt, t_target, t_end: (
                    slerp(Quaternion(q0), Quaternion(qt), t_target / t_end).array
                ),
                "that stops short of the target: to pass it at t_target the track must turn "
                "t_end/t_target times as far, not t_target/t_end.",
            ),
            (
                lambda q0, qt, t_target, t_end: (
                    ((Quaternion(q0).inverse() * Quaternion(qt)) ** (t_end / t_target)).array
                ),
                "that is only the turn from q_start: multiply it onto q_start, "
                "q_start (q_start⁻¹ q_target)^(t_end/t_target).",
            ),
        ],
        atol=1e-9,
        up_to_sign=True,
    )


# ---- 3. where an Euler-angle in-between goes the long way --------------------------------------


def _segments(long: np.ndarray) -> np.ndarray:
    """Indices of the segments marked ``long`` (segment i: key i to key i + 1)."""
    return np.flatnonzero(long)


def _long_way(keys: np.ndarray) -> np.ndarray:
    return _segments(np.any(np.abs(np.diff(keys, axis=0)) > 180.0, axis=1))


_LONG_CASES = [  # first a case where each typical mistake gives an answer of its own
    (np.array([[0, 0, 0], [200, 0, 0], [210, 0, 350], [220, 0, 10]], float),),
    (np.array([[10, 0, 0], [20, 0, 350], [30, 0, 10], [40, 0, -5]], float),),
    (np.array([[0, 10, 0], [170, 20, 5], [-170, 25, 5], [-100, 30, 0], [170, 30, 0]], float),),
    (np.array([[0, 0, 0], [90, 45, 90], [-45, -30, 80], [200, 0, -100], [150, 10, 100]], float),),
]


def check_long_way_segments(student: Callable[[np.ndarray], Any]) -> Verdict:
    """Exercise: ``long_way_segments(keys)``: for Euler-angle keys ``(N, 3)`` in degrees,
    in-betweened angle by angle, the indices i of the segments (key i to key i + 1) where
    some angle turns more than 180° (where the same key, shifted by 360°, is nearer)."""
    return check(
        "Where Euler in-betweens go the long way",
        student,
        _long_way,
        _LONG_CASES,
        hint="look at the change of each angle between consecutive keys, np.diff(keys, "
        "axis=0): a change of more than 180° either way is the long way round.",
        diagnoses=[
            (
                lambda k: _segments(np.abs(np.diff(k, axis=0))[:, 0] > 180.0),
                "you looked only at the first angle: any of the three can go the long way.",
            ),
            (
                lambda k: _segments(np.any(np.diff(k, axis=0) > 180.0, axis=1)),
                "a change of −200° goes the long way too: compare the absolute change.",
            ),
            (
                lambda k: _segments(
                    np.any(np.abs(np.diff(np.mod(k, 360.0), axis=0)) > 180.0, axis=1)
                ),
                "the keys are in-betweened as typed: wrapping them into [0, 360) first "
                "moves the jump elsewhere instead of finding it.",
            ),
            (
                lambda k: _long_way(k) + 1,
                "segment i runs from key i to key i + 1: number it by its first key.",
            ),
        ],
        atol=1e-9,  # indices: any tolerance below 1 will do
    )
