"""Exercises of chapter 05 (rotating with quaternions): the matrix of a quaternion of any
length, composition about rotating axes, the shortest rotation onto a direction, matrix →
quaternion through a half turn, log and exp off the unit sphere.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from qanim.exercises.framework import Verdict, check
from qanim.quaternion import Quaternion

_ROTATIONS = [  # unit and non-unit: the sandwich q p q⁻¹ rotates for any q ≠ 0
    Quaternion.from_axis_angle([0, 0, 1], np.pi / 2).array,
    2 * Quaternion.from_axis_angle([1, 0, 0], np.pi).array,
    0.5 * Quaternion.from_axis_angle([1, 1, 1], 2.0).array,
    np.array([2.0, -1.0, 0.5, 3.0]),
    Quaternion.from_axis_angle([0.2, -0.5, 0.9], -0.8).array,
]


def _matrix(q: np.ndarray) -> np.ndarray:
    return Quaternion(q).to_matrix()


def _slide_matrix(q: np.ndarray) -> np.ndarray:
    return _matrix(q).T


def _with_conjugate(q: np.ndarray) -> np.ndarray:
    """q e_k q* instead of q e_k q⁻¹: |q|² times the rotation."""
    return Quaternion(q).norm() ** 2 * _matrix(q)


def _unit_formula(q: np.ndarray) -> np.ndarray:
    """The unit formula 1 − 2y² − 2z², … applied to a q that is not a unit."""
    w, x, y, z = np.asarray(q, float)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def _scalar_last(q: np.ndarray) -> np.ndarray:
    """What scipy's ``Rotation.from_quat`` (scalar last) makes of a scalar-first ``q``."""
    w, x, y, z = np.asarray(q, float)
    return Quaternion(z, w, x, y).to_matrix()


def check_matrix(student: Callable[[np.ndarray], Any]) -> Verdict:
    """Exercise: ``matrix(q)`` → the 3×3 ``R`` with ``R @ p = q p q⁻¹``, for any ``q ≠ 0``.

    For a non-unit ``q`` the sandwich still rotates (by ``q/|q|``), but ``q⁻¹ = q*/|q|²``: the
    conjugate alone gives ``|q|² R``, and the unit formula is a rotation only for a real ``q``
    (``v = 0``, where it gives ``I``).
    """
    return check(
        "Rotation matrix of a quaternion of any length",
        student,
        _matrix,
        [(q,) for q in _ROTATIONS],
        hint="column k of R is q e_k q⁻¹; what is q⁻¹ when |q| ≠ 1?",
        diagnoses=[
            (_slide_matrix, "that is the slide's matrix, made for row vectors (p R): transpose "
             "it."),
            (_with_conjugate, "q* is the inverse only for |q| = 1: q e_k q* is |q|² times the "
             "rotated e_k. Use q⁻¹ = q*/|q|²."),
            (_unit_formula, "the unit formula (1 − 2y² − 2z², …) is q's rotation only for "
             "|q| = 1 (and for a real q): for other q divide by |q|² and put |q|² in place of "
             "the 1s."),
            (lambda q: _unit_formula(q).T, "that is the slide's row-vector matrix, and the "
             "unit formula needs |q| = 1."),
            (_scalar_last, "you read q as (x, y, z, w), scipy's scalar-last layout; qanim's "
             "quaternions are scalar first, (w, x, y, z)."),
        ],
        forbidden=[(Quaternion, "to_matrix"), (Quaternion, "rotate")],
    )


_ANGLE_PAIRS = [(np.pi / 2, np.pi / 2), (0.3, -1.2), (np.pi, 0.5), (-2.0, 2.5)]


def _about(axis: int, angle: float) -> Quaternion:
    return Quaternion.from_axis_angle(np.eye(3)[axis], angle)


def _x_then_body_z(a: float, b: float) -> np.ndarray:
    """``a`` about x, then ``b`` about the body's z (carried by the first turn): q_x q_z."""
    return (_about(0, a) * _about(2, b)).array


def _x_then_world_z(a: float, b: float) -> np.ndarray:
    return (_about(2, b) * _about(0, a)).array


def check_compose(student: Callable[[float, float], Any]) -> Verdict:
    """Exercise: ``compose(a, b)`` → the quaternion of "first ``a`` about x, then ``b`` about
    the body's own z axis, as the first turn left it".

    Turning about the carried axis ``q_x z`` is ``q_x q_z q_x⁻¹``; after ``q_x`` that gives
    ``(q_x q_z q_x⁻¹) q_x = q_x q_z``: with rotating axes the factors come in reading order.
    """
    return check(
        "Compose two rotations about rotating axes",
        student,
        _x_then_body_z,
        _ANGLE_PAIRS,
        hint="the body's z axis after the first turn is q_x z q_x⁻¹; the turn about it by b is "
        "q_x q_z q_x⁻¹. Apply it after q_x and simplify.",
        diagnoses=[
            (_x_then_world_z, "q_z q_x turns about the *world* z axis; the body's z axis has "
             "been carried by q_x."),
            (lambda a, b: _x_then_body_z(np.deg2rad(a), np.deg2rad(b)), "your turns read a and "
             "b as degrees: they are in radians."),
        ],
        up_to_sign=True,
    )


# ---- the shortest rotation taking one direction onto another -------------------------------

_DIRECTION_PAIRS = [  # a general pair first: from x onto y several mistakes agree
    ([1, 2, 3], [-0.5, 0.25, 2.0]),
    ([1, 0, 0], [0, 1, 0]),  # i onto j
    ([0, 0, 2], [1, 0, 1]),  # lengths need not be 1
    ([0.2, -1.0, 0.3], [0.9, 0.1, -0.4]),
]


def _unit(v: np.ndarray) -> np.ndarray:
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def _turn_onto(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    a, b = _unit(a), _unit(b)
    return Quaternion.from_axis_angle(np.cross(a, b), np.arccos(np.clip(a @ b, -1, 1))).array


def _turn_onto_backwards(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return _turn_onto(b, a)


def _turn_onto_full_angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    a, b = _unit(a), _unit(b)
    angle = np.arccos(np.clip(a @ b, -1, 1))
    return np.r_[np.cos(angle), np.sin(angle) * _unit(np.cross(a, b))]


def _turn_onto_unnormalized_axis(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    a, b = _unit(a), _unit(b)
    half = np.arccos(np.clip(a @ b, -1, 1)) / 2
    return np.r_[np.cos(half), np.sin(half) * np.cross(a, b)]


def check_turn_onto(student: Callable[[np.ndarray, np.ndarray], Any]) -> Verdict:
    """Exercise (chapter 05): ``turn_onto(a, b)`` → the unit ``q`` of the *shortest* rotation
    with ``q â q⁻¹ = b̂`` (directions ``a``, ``b`` of any length, not opposite).

    Many rotations take ``â`` to ``b̂``; the shortest turns about ``a × b`` by the angle
    between them. Both signs of ``q`` are accepted.
    """
    return check(
        "The shortest rotation taking a onto b",
        student,
        _turn_onto,
        _DIRECTION_PAIRS,
        hint="which axis is perpendicular to both a and b, and by which angle must the "
        "shortest turn go? Normalise a and b first, and mind the half angle in q.",
        diagnoses=[
            (_turn_onto_backwards, "your q takes b onto a: swap the cross product."),
            (_turn_onto_full_angle, "you used the angle where q has half of it."),
            (_turn_onto_unnormalized_axis, "|a × b| = sin(angle), not 1: normalise the axis."
            ),
        ],
        up_to_sign=True,
    )


# ---- a matrix → quaternion conversion that survives a half turn ----------------------------

def _exact_half_turn(axis: list[int]) -> np.ndarray:
    """``2 a aᵀ/|a|² − I``: the half turn about the integer ``axis``, its zeros exact."""
    a = np.asarray(axis, float)
    return 2 * np.outer(a, a) / (a @ a) - np.eye(3)


_HALF_TURN_CASES = [
    (Quaternion.from_axis_angle([1, 2, 2], 0.5).to_matrix(),),
    (_exact_half_turn([1, -2, 2]),),  # a general axis first: about x, 1 is i rolled
    (_exact_half_turn([1, 0, 0]),),
    (_exact_half_turn([0, 1, 0]),),
    (_exact_half_turn([0, 0, 1]),),
    (_exact_half_turn([1, 1, 0]),),
    (_exact_half_turn([1, -1, 0]),),  # mixed signs: x y < 0
    (_exact_half_turn([0, 1, -1]),),
    (_exact_half_turn([-1, 0, 1]),),
    (Quaternion.from_axis_angle([0.2, -0.3, 0.9], np.pi - 1e-9).to_matrix(),),
    (np.eye(3),),
    (Quaternion.from_axis_angle([0.5, 0.5, -1], 2.5).to_matrix(),),
    (Quaternion.from_axis_angle([-0.7, 0.1, -0.2], 3.0).to_matrix(),),
    (Quaternion.from_axis_angle([0.1, 1, 0.2], 2.6).to_matrix(),),  # y largest, w ≠ 0
    (Quaternion.from_axis_angle([0.2, -0.3, 0.9], np.pi - 1e-6).to_matrix(),),  # w = 5e-7
    (Quaternion.from_axis_angle([-3, -3, -2], np.pi).to_matrix(),),  # differences are rounding
]
# arccos of the trace loses half the digits at a half turn (√eps ≈ 1.5e-8): a right route
_HALF_TURN_ATOL = [1e-9] * (len(_HALF_TURN_CASES) - 1) + [1e-7]


def _from_matrix(r: np.ndarray) -> np.ndarray:
    return Quaternion.from_matrix(r).array


def _from_row_vector_matrix(r: np.ndarray) -> np.ndarray:
    return _from_matrix(np.asarray(r).T)


def _copysign_from_matrix(r: np.ndarray) -> np.ndarray:
    """The common shortcut: |w|, |x|, |y|, |z| from the diagonal, the signs of x, y, z from
    R₃₂ − R₂₃, R₁₃ − R₃₁, R₂₁ − R₁₂ — which are all 0 at a half turn."""
    r = np.asarray(r, float)
    t = np.diag(r)
    size = np.sqrt(np.maximum(0.0, 1 + np.array([t.sum(), *(2 * t - t.sum())]))) / 2
    signs = [r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]]
    return np.r_[size[0], np.copysign(size[1:], signs)]


def _scalar_last_from_matrix(r: np.ndarray) -> np.ndarray:
    return np.roll(_from_matrix(r), -1)


def check_from_matrix(student: Callable[[np.ndarray], Any]) -> Verdict:
    """Exercise (chapter 05): ``from_matrix(R)`` → a unit ``q`` with ``q.to_matrix() == R``,
    also for half turns (``w = 0``) and next to them. Both signs of ``q`` are accepted.

    The cases include exact half turns ``2 r rᵀ − I`` about x, y, z and axes with mixed
    signs, where the differences R₃₂ − R₂₃ … are exactly 0 and carry no sign.
    """
    return check(
        "Matrix to quaternion, half turns included",
        student,
        _from_matrix,
        _HALF_TURN_CASES,
        hint="at a half turn w = 0: start from whichever of 4w², 4x², 4y², 4z² is largest "
        "(all four are on the diagonal side of R) — which of them can you always divide by?",
        diagnoses=[
            (_from_row_vector_matrix,
                "your q is the inverse rotation (q* up to sign): did you read R as the slide's "
                "row-vector matrix Rᵀ, or give w (or x, y, z) the wrong sign in one branch?",
            ),
            (_copysign_from_matrix,
                "the signs of x, y, z taken from R₃₂ − R₂₃, R₁₃ − R₃₁, R₂₁ − R₁₂ are lost at a "
                "half turn, where those differences are 0 (or rounding noise): take the largest "
                "component and get the others, with their signs, from the sums R₁₂ + R₂₁, "
                "R₁₃ + R₃₁, R₂₃ + R₃₂.",
            ),
            (_scalar_last_from_matrix,
                "that is (x, y, z, w), scipy's scalar-last layout; return (w, x, y, z).",
            ),
        ],
        atol=_HALF_TURN_ATOL,
        up_to_sign=True,
        forbidden=[(Quaternion, "from_matrix")],
    )


# ---- the calculus: log and exp, also off the unit sphere ------------------------------------

_LOG_CASES = [
    ([1.0, 0, 0, 0],),  # the identity: no axis, log = 0
    (Quaternion.from_axis_angle([0, 0, 1], np.pi / 2).array,),
    (Quaternion.from_axis_angle([1, 2, 2], np.deg2rad(300)).array,),  # w < 0
    (Quaternion.from_axis_angle([0.3, -0.5, 0.8], 1.1).array,),
    (2 * Quaternion.from_axis_angle([1, 0, 0], 1.0).array,),  # before a real: ln|q|² ≠ 2 log q
    ([0.5, 0, 0, 0],),  # a positive real: log = (ln 0.5, 0, 0, 0)
    ([0.0, 3.0, 0, 4.0],),  # |q| = 5, w = 0
    ([-1.5, 0.2, -0.4, 0.1],),  # w < 0, not unit
]


def _log(q: np.ndarray) -> np.ndarray:
    return Quaternion(q).log().array


def _log_full_angle(q: np.ndarray) -> np.ndarray:
    return 2 * _log(q)


def _log_squared_length(q: np.ndarray) -> np.ndarray:
    return _log(q) + [np.log(np.linalg.norm(q)), 0.0, 0.0, 0.0]


def _log_unnormalized(q: np.ndarray) -> np.ndarray:
    q = np.asarray(q, float)
    return np.r_[0.0, np.arccos(np.clip(q[0], -1, 1)) * q[1:]]


def _log_arcsin(q: np.ndarray) -> np.ndarray:
    q = np.asarray(q, float)
    s = np.linalg.norm(q[1:])
    return np.r_[0.0, np.arcsin(min(s, 1.0)) * q[1:] / s] if s else np.zeros(4)


def _log_without_length(q: np.ndarray) -> np.ndarray:
    """The unit formula applied to ``q/|q|``: ``ln|q|`` is missing."""
    return _log(np.asarray(q, float) / np.linalg.norm(q))


def check_log(student: Callable[[np.ndarray], Any]) -> Verdict:
    """Exercise (chapter 05): ``log(q)`` for any ``q ≠ 0`` that is not a negative real.

    ``q = |q| q̂`` with ``q̂ = (cos θ/2, sin θ/2 r)``, and the real ``|q|`` commutes with ``q̂``,
    so ``log q = ln|q| + log q̂ = (ln|q|, θ/2 · r)``: the principal value, ``θ/2 ∈ [0, π)``,
    ``θ/2 = atan2(|v|, w)``; a positive real has ``r`` undefined and ``log q = (ln q, 0)``.
    """
    return check(
        "Logarithm of a quaternion",
        student,
        _log,
        _LOG_CASES,
        hint="write q = |q| q̂ with q̂ a unit quaternion: what is the log of a product of two "
        "quaternions that commute? At a positive real there is no axis.",
        diagnoses=[
            (_log_without_length, "that is log(q/|q|): q = |q| q̂, so log q = ln|q| + log q̂ — "
             "the scalar part is ln|q|."),
            (lambda q: -_log(q), "that is −log q: its vector part points against q's own "
             "vector part v (for a unit q it is log q⁻¹); and the real part of log q is ln|q|."),
            (_log_squared_length, "the real part is ln|q|, not ln|q|² = 2 ln|q|."),
            (_log_full_angle, "that is 2 log q = (2 ln|q|, θ r): the logarithm carries the "
             "half angle θ/2, and ln|q| once."),
            (_log_unnormalized, "v has length sin(θ/2): divide by |v| to get the unit axis r."),
            (_log_arcsin, "arcsin(|v|) cannot tell θ/2 from π − θ/2 (w < 0): use atan2(|v|, w)."),
            (lambda q: _log(-np.asarray(q, float)), "that is log(−q): −q is the same rotation but "
             "another quaternion, and exp must give back this q. Take θ/2 = atan2(|v|, w) of q "
             "as it is."),
        ],
        forbidden=[(Quaternion, "log"), (Quaternion, "__pow__"), (Quaternion, "to_axis_angle"),
                   (Quaternion, "to_rotvec")],
    )


_EXP_CASES = [
    ([0.0, 0, 0, 0],),
    ([0.0, 0, 0, np.pi / 4],),
    ([0.0, 0.5, -1.0, 2.0],),
    ([0.0, -0.1, 0.2, 0.05],),
    ([1.0, 0, 0, 0],),  # a real: exp = (e, 0, 0, 0)
    ([-0.5, 0.3, 0.4, 0.0],),
    ([2.0, 0, 0, np.pi / 4],),
]


def _exp(u: np.ndarray) -> np.ndarray:
    return Quaternion(u).exp().array


def _exp_double(u: np.ndarray) -> np.ndarray:
    u = np.asarray(u, float)
    return _exp(np.r_[u[0], 2 * u[1:]])


def _exp_unnormalized(u: np.ndarray) -> np.ndarray:
    u = np.asarray(u, float)
    angle = np.linalg.norm(u[1:])
    return np.exp(u[0]) * np.r_[np.cos(angle), np.sin(angle) * u[1:]]


def _exp_without_scalar(u: np.ndarray) -> np.ndarray:
    return _exp(np.r_[0.0, np.asarray(u, float)[1:]])


def check_exp(student: Callable[[np.ndarray], Any]) -> Verdict:
    """Exercise (chapter 05): ``exp(u)`` for any ``u = (a, u⃗)``: the real ``a`` commutes with
    ``u⃗``, so ``exp u = eᵃ exp(0, u⃗) = eᵃ (cos|u⃗|, sin|u⃗| û)``, the inverse of
    :func:`check_log`'s ``log`` (``exp 0 = 1``).
    """
    return check(
        "Exponential of a quaternion",
        student,
        _exp,
        _EXP_CASES,
        hint="split u into its real part and its pure part: they commute, so the exponential "
        "of the sum is the product of the two exponentials. exp(0) = 1.",
        diagnoses=[
            (_exp_without_scalar, "that is exp(0, u⃗), without the real part: u = a + (0, u⃗) and "
             "the two commute, so exp u = eᵃ exp(0, u⃗)."),
            (_exp_double, "|u⃗| is already the half angle: do not double it."),
            (_exp_unnormalized, "multiply sin|u⃗| by the unit vector u⃗/|u⃗|, not by u⃗."),
            (lambda u: -_exp(u), "that is −exp(u): the same rotation, but exp(u) is one "
             "quaternion, the one whose log is u: exp(0) = 1, not −1."),
        ],
        forbidden=[(Quaternion, "exp"), (Quaternion, "from_axis_angle"),
                   (Quaternion, "from_rotvec")],
    )
