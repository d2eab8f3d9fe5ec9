"""Exercises of chapter 06 (interpolation): slerp, and the speed of nlerp."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from qanim import interpolate
from qanim.exercises.framework import Verdict, check
from qanim.quaternion import Quaternion


def _about(axis: list[float], angle: float) -> np.ndarray:
    return Quaternion.from_axis_angle(axis, angle).array


_KEYS = [
    (_about([0, 0, 1], 0.0), _about([0, 0, 1], np.pi / 2), 0.25),
    (_about([1, 1, 0], 0.3), _about([0, 1, 2], 2.0), 0.6),
    (_about([1, 0, 0], 0.2), -_about([1, 0, 0], 1.0), 0.5),  # the long way round, as given
    (_about([0, 1, 0], 1.0), _about([0, 1, 0], 1.0 + 1e-9), 0.5),  # nearly equal keys
]


def _slerp(q0: np.ndarray, q1: np.ndarray, t: float) -> np.ndarray:
    return interpolate.slerp(Quaternion(q0), Quaternion(q1), t).array


def _slide_slerp(q0: np.ndarray, q1: np.ndarray, t: float) -> np.ndarray:
    return interpolate.lerp(Quaternion(q0), Quaternion(q1), t).array


def _long_way(q0: np.ndarray, q1: np.ndarray, t: float) -> np.ndarray:
    return interpolate.slerp(Quaternion(q0), Quaternion(q1), t, shortest=False).array


def check_slerp(student: Callable[[np.ndarray, np.ndarray, float], Any]) -> Verdict:
    """Exercise: ``slerp(q0, q1, t)`` for unit arrays ``(w, x, y, z)``, the short way."""
    return check(
        "Slerp",
        student,
        _slerp,
        _KEYS,
        hint="weights sin((1−t)θ)/sin θ and sin(tθ)/sin θ with cos θ = q0·q1; for θ → 0 the "
        "weights tend to 1−t and t.",
        diagnoses=[
            (_slide_slerp, "that is the slide's formula: sin θ cancels and it is a plain lerp."),
            (_long_way, "take the short way: if q0·q1 < 0, use −q1 (the same rotation)."),
        ],
    )


def _nlerp_speed(theta: float, t: float) -> np.ndarray:
    return np.sin(theta) / ((1 - t) ** 2 + t**2 + 2 * t * (1 - t) * np.cos(theta))


def check_nlerp_speed(student: Callable[[float, float], Any]) -> Verdict:
    """Exercise: ``nlerp_speed(theta, t)``: dφ/dt of nlerp between keys θ apart on S³."""
    return check(
        "Speed of nlerp",
        student,
        _nlerp_speed,
        [(0.5, 0.0), (0.5, 0.5), (1.2, 0.3), (1.2, 0.5), (1.5, 0.9)],
        hint="the nlerp point makes the angle φ(t) = atan2(t sin θ, 1 − t + t cos θ) with q0; "
        "differentiate it.",
        diagnoses=[(lambda theta, t: np.asarray(theta, float), "θ is slerp's speed, not nlerp's.")],
    )
