"""Exercises of chapter 07 (joint constraints): the twist angle and the cone angle."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from qanim import constraints
from qanim.exercises.framework import Verdict, check
from qanim.quaternion import Quaternion

_X = np.array([1.0, 0, 0])
_CASES = [
    Quaternion.from_axis_angle([1, 0, 0], 0.7).array,
    Quaternion.from_axis_angle([1, 0, 0], 2.8).array,  # a large twist: w < cos 80°
    (
        Quaternion.from_axis_angle([0, 0, 1], 0.5) * Quaternion.from_axis_angle([1, 0, 0], -1.2)
    ).array,
    -Quaternion.from_axis_angle([1, 0, 0], 0.4).array,  # the same rotation with w < 0
]


def _twist_x(q: np.ndarray) -> np.ndarray:
    return constraints.twist_angle(Quaternion(q), _X)


def _half_twist(q: np.ndarray) -> np.ndarray:
    return np.arctan2(q[1], q[0])


def _any_sign(q: np.ndarray) -> np.ndarray:
    return 2 * np.arctan2(q[1], q[0])


def check_twist_angle(student: Callable[[np.ndarray], Any]) -> Verdict:
    """Exercise: ``twist_x(q)`` → the twist about x of a unit ``(w, x, y, z)``, in (−π, π]."""
    return check(
        "Twist about the x axis",
        student,
        _twist_x,
        [(q,) for q in _CASES],
        hint="tan(θ/2) = q_x / q_w: take θ = 2 atan2(q_x, q_w) on the representative with w ≥ 0.",
        diagnoses=[
            (_half_twist, "that is θ/2: the formula is tan(θ/2) = q_x / q_w."),
            (_any_sign, "with w < 0 that leaves (−π, π]: use the representative −q (w ≥ 0) first."),
        ],
    )


def _cone_x(q: np.ndarray) -> np.ndarray:
    return np.arccos(np.clip(1 - 2 * (q[2] ** 2 + q[3] ** 2), -1, 1))


def _half(q: np.ndarray) -> np.ndarray:
    return np.arccos(np.clip(1 - (q[2] ** 2 + q[3] ** 2), -1, 1))


def check_cone_angle(student: Callable[[np.ndarray], Any]) -> Verdict:
    """Exercise: ``cone_x(q)`` → angle between x and R x, via ``(1 − cos θ)/2 = q_y² + q_z²``."""
    return check(
        "Cone angle of a bone along x",
        student,
        _cone_x,
        [(q,) for q in _CASES],
        hint="solve the slide's formula for θ: cos θ = 1 − 2 (q_y² + q_z²).",
        diagnoses=[(_half, "the formula has (1 − cos θ)/2: the factor 2 is missing.")],
        atol=1e-7,
    )
