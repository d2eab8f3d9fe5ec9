"""Exercises of chapter 02 (Euler angles): single-axis matrices, an intrinsic XYZ product."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from qanim import euler
from qanim.exercises.framework import Verdict, check
from qanim.quaternion import Quaternion

_AXIS_CASES = [(0, 0.5), (1, 0.5), (2, 0.5), (1, -2.0), (0, np.pi), (2, 1.2)]


def _axis_rotation(axis: int, theta: float) -> np.ndarray:
    return Quaternion.from_axis_angle(np.eye(3)[int(axis)], theta).to_matrix()


def _transposed(axis: int, theta: float) -> np.ndarray:
    return _axis_rotation(axis, theta).T


def check_axis_rotation(student: Callable[[int, float], Any]) -> Verdict:
    """Exercise: ``axis_rotation(axis, theta)`` → R_X, R_Y or R_Z (axis 0, 1, 2) for angle θ."""
    return check(
        "Single-axis rotation matrix",
        student,
        _axis_rotation,
        _AXIS_CASES,
        hint="R_Z(θ) = [[cos, −sin, 0], [sin, cos, 0], [0, 0, 1]]; the others by cycling x→y→z.",
        diagnoses=[(_transposed, "you built the transpose, which rotates by −θ: swap the sines.")],
    )


_EULER_CASES = [(0.3, 0.0, 0.0), (0.0, 0.4, 0.0), (0.5, -0.7, 1.2), (2.0, 1.0, -2.5)]


def _xyz(a: float, b: float, c: float) -> np.ndarray:
    return euler.to_matrix([a, b, c], "XYZ")


def _xyz_extrinsic(a: float, b: float, c: float) -> np.ndarray:
    return euler.to_matrix([a, b, c], "XYZ", intrinsic=False)


def check_euler_xyz(student: Callable[[float, float, float], Any]) -> Verdict:
    """Exercise: ``euler_xyz(a, b, c)`` → the matrix of intrinsic XYZ(a, b, c)."""
    return check(
        "Intrinsic XYZ Euler matrix",
        student,
        _xyz,
        _EULER_CASES,
        hint="intrinsic: R = R_X(a) @ R_Y(b) @ R_Z(c).",
        diagnoses=[
            (_xyz_extrinsic, "that is R_Z(c) R_Y(b) R_X(a), the extrinsic (fixed-axes) one.")
        ],
    )
