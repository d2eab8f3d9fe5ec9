"""Exercises of chapter 04 (quaternion algebra): product, inverse, axis–angle."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from qanim.exercises.framework import Verdict, check
from qanim.quaternion import Quaternion

_PAIRS = [
    ([0, 1, 0, 0], [0, 0, 1, 0]),  # i j = k
    ([0, 0, 1, 0], [0, 1, 0, 0]),  # j i = −k
    ([1, 2, 3, 4], [0.5, -1, 0.25, 2]),
    ([0.9, -0.3, 0.2, 0.1], [-0.2, 0.4, 0.8, -0.6]),
]
_SINGLES = [([1, 0, 0, 0],), ([0, 0, 1, 0],), ([1, 2, 3, 4],), ([0.5, -0.5, 0.5, 0.5],)]


def _product(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    return (Quaternion(p) * Quaternion(q)).array


def _reversed_product(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    return _product(q, p)


def _product_without_cross(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    p, q = np.asarray(p, float), np.asarray(q, float)
    return np.r_[p[0] * q[0] - p[1:] @ q[1:], p[0] * q[1:] + q[0] * p[1:]]


def check_product(student: Callable[[np.ndarray, np.ndarray], Any]) -> Verdict:
    """Exercise (chapter 04): ``product(p, q)`` → the Hamilton product of two ``(w, x, y, z)``."""
    return check(
        "Hamilton product",
        student,
        _product,
        _PAIRS,
        hint="w = w₁w₂ − v₁·v₂ and v = w₁v₂ + w₂v₁ + v₁×v₂ (np.dot and np.cross help).",
        diagnoses=[
            (_reversed_product, "you computed q p instead of p q: the sign of v₁×v₂ is flipped."),
            (_product_without_cross, "the cross-product term v₁×v₂ is missing."),
        ],
    )


def _inverse(q: np.ndarray) -> np.ndarray:
    return Quaternion(q).inverse().array


def _conjugate(q: np.ndarray) -> np.ndarray:
    return Quaternion(q).conjugate().array


def _slide_inverse(q: np.ndarray) -> np.ndarray:
    return _conjugate(q) / np.linalg.norm(q)


def check_inverse(student: Callable[[np.ndarray], Any]) -> Verdict:
    """Exercise (chapter 04): ``inverse(q)`` → ``q⁻¹`` for any non-zero ``(w, x, y, z)``."""
    return check(
        "Quaternion inverse",
        student,
        _inverse,
        _SINGLES,
        hint="q⁻¹ q must be 1: start from q q* = |q|².",
        diagnoses=[
            (_slide_inverse, "you divided by |q|, as the slide does; divide by |q|² = w² + v·v."),
            (_conjugate, "that is the conjugate: it is the inverse only when |q| = 1."),
        ],
    )


_AXIS_ANGLE_CASES = [
    ([1, 0, 0], np.pi / 2),
    ([0, 0, 1], np.pi),
    ([1, 1, 0], 2.0),
    ([0.3, -2.0, 1.0], -0.7),
]


def _axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    return Quaternion.from_axis_angle(axis, angle).array


def _full_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    return _axis_angle(axis, 2 * np.asarray(angle))


def _unnormalized_axis(axis: np.ndarray, angle: float) -> np.ndarray:
    half = np.asarray(angle) / 2
    return np.r_[np.cos(half), np.sin(half) * np.asarray(axis, float)]


def check_axis_angle(student: Callable[[np.ndarray, float], Any]) -> Verdict:
    """Exercise (chapter 04): ``axis_angle(axis, angle)`` → the unit quaternion of the rotation."""
    return check(
        "Axis–angle to quaternion",
        student,
        _axis_angle,
        _AXIS_ANGLE_CASES,
        hint="q = (cos(θ/2), sin(θ/2) r) with r the *unit* axis.",
        diagnoses=[
            (_full_angle, "you used θ where the formula has θ/2."),
            (_unnormalized_axis, "normalise the axis first: r must have length 1."),
        ],
    )
