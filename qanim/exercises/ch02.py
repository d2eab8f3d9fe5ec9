"""Exercises of chapter 02 (Euler angles): the angles of a matrix, the axis each rate turns
about, interpolating an angle the short way."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from qanim import euler
from qanim.exercises.framework import Verdict, check
from qanim.quaternion import Quaternion

_ZYX_CASES = [(0.3, 0.2, 0.1), (2.5, -0.4, 1.0), (-2.0, 1.2, -2.8), (0.5, -1.3, 2.9)]


def _zyx_matrix(a: float, b: float, c: float) -> np.ndarray:
    return euler.to_matrix([a, b, c], "ZYX")


def _zyx_wrong_sign(matrix: np.ndarray) -> np.ndarray:
    return euler.from_matrix(matrix, "ZYX") * [1, -1, 1]


def _zyx_arctan(matrix: np.ndarray) -> np.ndarray:
    r = np.asarray(matrix, dtype=float)
    a, c = np.arctan(r[1, 0] / r[0, 0]), np.arctan(r[2, 1] / r[2, 2])
    return np.array([a, -np.arcsin(r[2, 0]), c])


def check_zyx_angles(student: Callable[[np.ndarray], Any]) -> Verdict:
    """Exercise: ``zyx_angles(R)`` → intrinsic ZYX angles (a, b, c), radians, of a rotation R.

    From R = R_Z(a) R_Y(b) R_X(c): R[2, 0] = −sin b, a = atan2(R[1, 0], R[0, 0]) and
    c = atan2(R[2, 1], R[2, 2]), with b in [−π/2, π/2] (unique away from the lock).
    """
    return check(
        "Angles of a matrix (intrinsic ZYX)",
        student,
        lambda matrix: euler.from_matrix(matrix, "ZYX"),
        [(_zyx_matrix(*angles),) for angles in _ZYX_CASES],
        hint="multiply out R_Z(a) R_Y(b) R_X(c) and look for entries that hold one angle alone: "
        "the bottom-left entry is −sin b.",
        diagnoses=[
            (_zyx_wrong_sign, "the middle angle has the wrong sign: R[2, 0] = −sin b."),
            (_zyx_arctan, "arctan of a ratio loses the quadrant when the cosine is negative: "
             "use np.arctan2(sine part, cosine part)."),
            (lambda m: euler.from_matrix(m, "ZYX", intrinsic=False), "those are fixed-axes "
             "(extrinsic) angles, R = R_X(c) R_Y(b) R_Z(a): the intrinsic product is "
             "R_Z(a) R_Y(b) R_X(c)."),
            (lambda m: euler.from_matrix(m, "ZYX", degrees=True), "radians, please."),
        ],
        forbidden=[(euler, "from_matrix"), (Quaternion, "to_euler")],
    )


def _rate_axes(a: float, b: float, c: float) -> np.ndarray:
    return euler.angular_velocity_jacobian([a, b, c], "ZYX")


def check_rate_axes(student: Callable[[float, float, float], Any]) -> Verdict:
    """Exercise: ``rate_axes(a, b, c)`` → 3×3, column n the world axis that the n-th rate of
    intrinsic ZYX(a, b, c) turns about: ``[e_z, R_Z(a) e_y, R_Z(a) R_Y(b) e_x]``."""
    return check(
        "Which axis does each angle turn about?",
        student,
        _rate_axes,
        [(0.4, 0.3, -0.5), (2.0, -1.0, 0.7), (-1.2, 0.9, 2.4)],
        hint="with rotating axes, the n-th axis has been carried by the rotations before it "
        "(not by itself, not by the ones after it).",
        diagnoses=[
            (lambda a, b, c: np.eye(3)[:, [2, 1, 0]], "those are the fixed world axes; rotating "
             "axes are carried along by the earlier rotations."),
            (lambda a, b, c: euler.angular_velocity_jacobian([a, b, c], "ZYX", frame="body"),
             "those are the axes in body coordinates; the exercise asks for world coordinates."),
            (lambda a, b, c: euler.angular_velocity_jacobian([a, b, c], "ZYX", intrinsic=False),
             "that is the fixed-axes reading (R = R_X(c) R_Y(b) R_Z(a)): with fixed axes the "
             "*later* rotations carry the earlier axes."),
            (lambda a, b, c: euler.angular_velocity_jacobian([a, b, c], "ZYX").T, "rows and "
             "columns are swapped: column n must be the n-th axis."),
        ],
        forbidden=[(euler, "angular_velocity_jacobian")],
    )


def _wrap_degrees(angle: np.ndarray) -> np.ndarray:
    """Angles in degrees moved by whole turns into [−180°, 180°)."""
    return (np.asarray(angle, dtype=float) + 180.0) % 360.0 - 180.0


def _short_way(a0: float, a1: float, t: float) -> np.ndarray:
    return np.asarray(a0 + t * _wrap_degrees(np.asarray(a1) - a0), dtype=float)


def _up_to_full_turns(function: Callable[..., Any]) -> Callable[..., Any]:
    """``function`` with its angle moved by whole turns to the one nearest the reference."""

    def nearest(a0: float, a1: float, t: float) -> Any:
        got = function(a0, a1, t)
        if got is None:  # let the framework say "did you forget `return`?"
            return None
        try:
            value = np.asarray(got, dtype=float)
        except (TypeError, ValueError):
            return got
        if value.shape != ():
            return got
        expected = _short_way(a0, a1, t)
        return expected + _wrap_degrees(value - expected)

    return nearest


def check_short_way(student: Callable[[float, float, float], Any]) -> Verdict:
    """Exercise: ``short_way(a0, a1, t)`` → the angle (degrees) a fraction t of the way from
    a0 to a1 the short way round; any angle plus whole turns is accepted."""
    return check(
        "Interpolating an angle the short way",
        _up_to_full_turns(student),
        _short_way,
        [(10.0, 50.0, 0.25), (170.0, -170.0, 0.5), (-170.0, 170.0, 0.25), (350.0, 10.0, 0.5),
         (-90.0, 120.0, 0.5)],
        hint="the difference a1 − a0 is only known up to whole turns (± 360°): which of its "
        "values is the short way, in [−180°, 180°)?",
        diagnoses=[
            (_up_to_full_turns(lambda a0, a1, t: a0 + t * (a1 - a0)), "that interpolates the "
             "numbers as typed: between two angles 20° apart (170° and −170°) it turns 340°, "
             "the long way."),
            (_up_to_full_turns(lambda a0, a1, t: a1 + t * _wrap_degrees(a0 - a1)),
             "at t = 0 the angle must be a0 and at t = 1 a1: you went from a1 to a0."),
        ],
        atol=1e-7,
    )
