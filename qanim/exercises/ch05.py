"""Exercises of chapter 05 (rotating with quaternions): q p q*, the matrix, composition."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from qanim.exercises.framework import Verdict, check
from qanim.quaternion import Quaternion

_ROTATIONS = [
    Quaternion.from_axis_angle([0, 0, 1], np.pi / 2).array,
    Quaternion.from_axis_angle([1, 0, 0], np.pi).array,
    Quaternion.from_axis_angle([1, 1, 1], 2.0).array,
    Quaternion.from_axis_angle([0.2, -0.5, 0.9], -0.8).array,
]
_VECTORS = [[1, 0, 0], [0, 1, 0], [1, 2, 3], [-0.5, 0.25, 2.0]]


def _rotate(q: np.ndarray, p: np.ndarray) -> np.ndarray:
    return Quaternion(q).rotate(p)


def _rotate_inverse(q: np.ndarray, p: np.ndarray) -> np.ndarray:
    return Quaternion(q).conjugate().rotate(p)


def check_rotate(student: Callable[[np.ndarray, np.ndarray], Any]) -> Verdict:
    """Exercise: ``rotate(q, p)`` → the vector part of ``q (0, p) q*`` for a unit ``q``."""
    return check(
        "Rotate a vector with q p q*",
        student,
        _rotate,
        list(zip(_ROTATIONS, _VECTORS)),
        hint="make p a pure quaternion (0, p), multiply q · p · q*, return the vector part.",
        diagnoses=[(_rotate_inverse, "you computed q* p q: that rotates the other way.")],
    )


def _matrix(q: np.ndarray) -> np.ndarray:
    return Quaternion(q).to_matrix()


def _slide_matrix(q: np.ndarray) -> np.ndarray:
    return _matrix(q).T


def check_matrix(student: Callable[[np.ndarray], Any]) -> Verdict:
    """Exercise: ``matrix(q)`` → the 3×3 matrix ``R`` of a unit ``q`` with ``R @ p = q p q*``."""
    return check(
        "Rotation matrix of a quaternion",
        student,
        _matrix,
        [(q,) for q in _ROTATIONS],
        hint="column k of R is the image of the k-th basis vector: rotate e_k by q.",
        diagnoses=[
            (_slide_matrix, "that is the slide's matrix, made for row vectors (p R): transpose it.")
        ],
    )


_ANGLE_PAIRS = [(np.pi / 2, np.pi / 2), (0.3, -1.2), (np.pi, 0.5), (-2.0, 2.5)]


def _about(axis: int, angle: float) -> Quaternion:
    return Quaternion.from_axis_angle(np.eye(3)[axis], angle)


def _x_then_z(a: float, b: float) -> np.ndarray:
    return (_about(2, b) * _about(0, a)).array


def _z_then_x(a: float, b: float) -> np.ndarray:
    return (_about(0, a) * _about(2, b)).array


def check_compose(student: Callable[[float, float], Any]) -> Verdict:
    """Exercise: ``compose(a, b)`` → the quaternion of "first ``a`` about x, then ``b`` about z"."""
    return check(
        "Compose two rotations",
        student,
        _x_then_z,
        _ANGLE_PAIRS,
        hint="q1 * q2 applies q2 first.",
        diagnoses=[(_z_then_x, "your product applies the z rotation first: swap the factors.")],
        up_to_sign=True,
    )
