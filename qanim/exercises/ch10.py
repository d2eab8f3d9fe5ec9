"""Exercises of chapter 10 (inverse kinematics): one CCD step of a hinge, the Jacobian column
of a hinge, and the Euler-angle axes of a ball joint that align at gimbal lock."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from qanim import ik
from qanim.exercises.framework import Verdict, check
from qanim.quaternion import Quaternion

_RNG = np.random.default_rng(10)
_AXES = [np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0])] + [
    a / np.linalg.norm(a) for a in _RNG.normal(size=(2, 3))
]
_STEP_CASES = [
    (_AXES[0], np.array([1.0, 0.0, 0.0]), np.array([0.0, 2.0, 0.0])),  # a quarter turn
    (_AXES[1], np.array([1.0, 0.0, 0.3]), np.array([0.0, 0.5, -1.0])),  # v leaves the plane
    (_AXES[2], *_RNG.normal(size=(2, 3))),
    (_AXES[3], *_RNG.normal(size=(2, 3))),
]


def _unprojected(axis: np.ndarray, u: np.ndarray, v: np.ndarray) -> float:
    """A typical mistake: the angle between u and v themselves, signed about the axis."""
    sign = np.sign(np.dot(axis, np.cross(u, v)))
    return float(sign * np.arctan2(np.linalg.norm(np.cross(u, v)), np.dot(u, v)))


def _unsigned(axis: np.ndarray, u: np.ndarray, v: np.ndarray) -> float:
    """A typical mistake: arccos of the projections, which has no sign."""
    return abs(ik.hinge_angle(axis, u, v))


def _one_turn(angle: np.ndarray) -> np.ndarray:
    """A student's angle as the same turn in ``(−π, π]``, where :func:`ik.hinge_angle` gives
    it: a turn by ``φ + 2πk`` is the turn by ``φ`` (an answer in ``[0, 2π)`` is right too)."""
    return np.pi - np.remainder(np.pi - angle, 2 * np.pi)


def check_ccd_hinge_step(student: Callable[..., Any]) -> Verdict:
    """Exercise: ``ccd_hinge_step(axis, u, v)`` → the hinge angle taking ``u`` to ``v`` (any
    angle of that turn: compared in ``(−π, π]``)."""
    return check(
        "One CCD step of a hinge",
        student,
        ik.hinge_angle,
        _STEP_CASES,
        compare_as=_one_turn,
        hint="project u and v on the plane ⊥ axis, then atan2(axis · (u⊥ × v⊥), u⊥ · v⊥).",
        diagnoses=[
            (
                _unprojected,
                "project u and v on the plane perpendicular to the axis first: "
                "the hinge can only turn within that plane.",
            ),
            (
                _unsigned,
                "the angle needs a sign: which way round the axis is v from u? "
                "atan2 with axis · (u⊥ × v⊥) gives it.",
            ),
        ],
    )


def _column(axis: np.ndarray, joint: np.ndarray, end: np.ndarray) -> np.ndarray:
    return np.cross(axis, end - joint)


def _reversed_cross(axis: np.ndarray, joint: np.ndarray, end: np.ndarray) -> np.ndarray:
    """A typical mistake: r × a instead of a × r."""
    return np.cross(end - joint, axis)


def _from_origin(axis: np.ndarray, joint: np.ndarray, end: np.ndarray) -> np.ndarray:
    """A typical mistake: r measured from the origin instead of from the joint."""
    return np.cross(axis, end)


def check_hinge_column(student: Callable[..., Any]) -> Verdict:
    """Exercise: ``hinge_column(axis, joint, end)`` → ``∂p_end/∂θ`` of a hinge at ``joint``."""
    cases = [
        (_AXES[0], np.zeros(3), np.array([1.0, 0.0, 0.0])),
        (_AXES[2], np.array([0.0, 0.0, 1.4]), np.array([0.3, 0.2, 1.1])),
        (_AXES[3], *_RNG.normal(size=(2, 3))),
    ]
    return check(
        "The Jacobian column of a hinge",
        student,
        _column,
        cases,
        hint="a point at r from the axis moves with velocity ω × r, with ω the unit axis.",
        diagnoses=[
            (_reversed_cross, "r × a points the other way: the velocity is a × r."),
            (_from_origin, "measure r from the joint to the end: p_end − p_joint."),
        ],
    )


def _unturned(a: float, b: float) -> np.ndarray:
    """A typical mistake: the fixed axes z, y, x, as if nothing turned them."""
    return np.eye(3)[[2, 1, 0]]


def _as_columns(a: float, b: float) -> np.ndarray:
    """A typical mistake: the axes as the columns of the array (as in the Jacobian)."""
    return _zyx_axes(a, b).T


def _zyx_axes(a: float, b: float) -> np.ndarray:
    z, y, x = np.eye(3)[2], np.eye(3)[1], np.eye(3)[0]
    turn_a = Quaternion.from_axis_angle(z, a)
    turn_ab = turn_a * Quaternion.from_axis_angle(y, b)
    return np.stack([z, turn_a.rotate(y), turn_ab.rotate(x)])


def check_euler_axes(student: Callable[..., Any]) -> Verdict:
    """Exercise: ``euler_axes(a, b)`` → the world axes ``(3, 3)`` of intrinsic ZYX angles."""
    cases = [(0.0, 0.0), (0.7, -0.4), (-2.0, np.pi / 2), (1.2, 1.1)]
    return check(
        "The Euler-angle axes of a ZYX ball joint",
        student,
        _zyx_axes,
        cases,
        hint="R = R_Z(a) R_Y(b) R_X(c): y is turned by R_Z(a), x by R_Z(a) R_Y(b).",
        diagnoses=[
            (
                _unturned,
                "each axis is carried by the turns before it (intrinsic): turn y by "
                "R_Z(a), and x by R_Z(a) R_Y(b).",
            ),
            (
                _as_columns,
                "the axes are the rows of the array (np.stack([z, y, x])), not its columns.",
            ),
        ],
    )
