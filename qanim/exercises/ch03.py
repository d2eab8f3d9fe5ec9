"""Exercises of chapter 03 (gimbal lock): Euler rates for a requested ω near the lock, the
direction the lock takes away, angles of a locked matrix."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from qanim import euler
from qanim.exercises.framework import Verdict, check
from qanim.quaternion import Quaternion

_LOCKED = [(20.0, 90.0, 35.0), (-60.0, 90.0, 10.0), (45.0, -90.0, 45.0), (170.0, -90.0, -30.0)]
_ONE_CALL = [(euler, "from_matrix"), (Quaternion, "to_euler")]


def _fixed(angles: Any, degrees: bool = True) -> np.ndarray:
    """The slide's XYZ(θ, φ, σ) about fixed axes: R = R_Z(σ) R_Y(φ) R_X(θ)."""
    return euler.to_matrix(angles, "XYZ", intrinsic=False, degrees=degrees)


def _makes(reading: Callable[[np.ndarray], np.ndarray]) -> Callable[..., bool]:
    """A test: do the student's angles, read as ``reading`` reads them, give ``R``?"""
    return lambda angles, R: bool(np.allclose(reading(angles), R, rtol=0, atol=1e-7))


def check_locked_angles(student: Callable[[np.ndarray], Any]) -> Verdict:
    """Exercise: ``locked_angles(R)`` → the slide's fixed-axes XYZ angles (θ, φ, σ), degrees, of
    a locked matrix ``R = R_Z(σ) R_Y(±90°) R_X(θ)``.

    Any angles that reproduce ``R`` are right: at the lock there are infinitely many.
    """
    return check(
        "Angles of a locked matrix",
        student,
        lambda R: R,
        [(_fixed(angles),) for angles in _LOCKED],
        hint="at the lock two of the angles do one thing: fix one of them, then read the other "
        "off an entry or a column of R that it alone moves, and check your angles by "
        "rebuilding R from them.",
        atol=1e-7,  # arcsin near ±1 loses half the digits; that is not the student's fault
        compare_as=_fixed,
        recognizers=[
            (_makes(lambda a: _fixed(a, degrees=False)), "your angles give R in radians: the "
             "exercise asks for degrees."),
            (_makes(lambda a: euler.to_matrix(a, "XYZ", degrees=True)), "your angles give R "
             "with rotating axes, R_X(θ) R_Y(φ) R_Z(σ); the slide's XYZ(θ, φ, σ) turns about "
             "fixed axes, R = R_Z(σ) R_Y(φ) R_X(θ)."),
            (_makes(lambda a: euler.to_matrix(a, "XYZ")), "your angles give R with rotating "
             "axes and in radians: the slide's angles turn about fixed axes, in degrees."),
            (_makes(lambda a: _fixed(np.asarray(a) * [1, -1, 1])), "your φ has the wrong sign: "
             "R[2, 0] = −sin φ."),
            (lambda a, R: any(np.allclose(_fixed(np.asarray(a) * flip), R, rtol=0, atol=1e-7)
                              for flip in ([-1, 1, 1], [1, 1, -1])),
             "θ or σ has the wrong sign: at φ = 90° R depends on σ − θ only, at φ = −90° on "
             "σ + θ. With θ = 0, column y of R is R_Z(σ) e_y = (−sin σ, cos σ, 0)."),
        ],
        forbidden=_ONE_CALL,
    )


def _jacobian(angles: np.ndarray) -> np.ndarray:
    """The slide's reading: XYZ(θ, φ, σ) about fixed axes, R = R_Z(σ) R_Y(φ) R_X(θ)."""
    return euler.angular_velocity_jacobian(angles, "XYZ", intrinsic=False)


def _euler_rates(angles: np.ndarray, omega: np.ndarray) -> np.ndarray:
    return np.linalg.solve(_jacobian(angles), omega)


_RATE_CASES = [
    ([0.3, 0.6, 0.2], [0.2, -0.5, 1.0]),
    ([0.0, np.deg2rad(89.0), 0.0], [1.0, 0.0, 0.0]),
    ([0.5, np.deg2rad(89.9), -0.4], [0.3, 0.4, -0.2]),
    ([1.0, np.deg2rad(-88.0), 2.0], [0.0, 1.0, 0.0]),
]


def check_euler_rates(student: Callable[[np.ndarray, np.ndarray], Any]) -> Verdict:
    """Exercise: ``euler_rates(angles, omega)`` → the rates (θ̇, φ̇, σ̇) of the slide's fixed-axes
    XYZ(θ, φ, σ) that produce the world angular velocity ω, also close to the lock.

    ``ω = J (θ̇, φ̇, σ̇)`` with J's columns ``R_Z(σ) R_Y(φ) x``, ``R_Z(σ) y``, ``z`` (with fixed
    axes the later turns carry the earlier axes), so the rates are ``J⁻¹ ω``; near φ = ±90°
    they grow like 1/cos φ. The student builds J: ``euler.angular_velocity_jacobian`` is
    refused. Tolerance 1e-7 rad/s, as the chapter says.
    """
    return check(
        "Euler rates for a requested angular velocity",
        student,
        _euler_rates,
        _RATE_CASES,
        hint="ω = J · rates, with J's columns the world axes the three angles turn about (with "
        "fixed axes, each axis is carried by the turns after it): build J, then solve J x = ω.",
        diagnoses=[
            (lambda angles, omega: np.asarray(omega, dtype=float), "angle rates are not the "
             "angular velocity: each rate turns about its own (moving) axis, ω = J · rates."),
            (lambda angles, omega: _jacobian(angles).T @ omega, "Jᵀ undoes J only when J's "
             "columns are perpendicular; near the lock two of them almost align: solve J x = ω."),
            (lambda angles, omega: np.linalg.solve(
                euler.angular_velocity_jacobian(angles, "XYZ"), omega),
             "that is the rotating-axes J (R = R_X(θ) R_Y(φ) R_Z(σ)), where each axis is carried "
             "by the turns before it; the slide's angles turn about fixed axes, where the turns "
             "after an angle carry its axis."),
        ],
        atol=1e-7,
        forbidden=[(euler, "angular_velocity_jacobian")],
    )


def _lost_direction(theta: float, sigma: float) -> np.ndarray:
    return np.array([np.cos(sigma), np.sin(sigma), 0.0])


def check_lost_direction(student: Callable[[float, float], Any]) -> Verdict:
    """Exercise: ``lost_direction(theta, sigma)`` (radians) → the unit world axis (either sign)
    about which no rates can turn the slide's XYZ(θ, 90°, σ): ``±(cos σ, sin σ, 0)``, whatever
    θ."""
    return check(
        "The direction the lock takes away",
        student,
        _lost_direction,
        [(0.3, 0.7), (0.0, 0.0), (0.4, 0.0), (-1.0, 2.5), (2.0, -1.2)],
        hint="the lost direction is perpendicular to every column of J at φ = 90°: which "
        "vector is perpendicular to two given ones?",
        recognizers=[(lambda got, theta, sigma: abs(abs(got @ _lost_direction(theta, sigma))
                                                    - np.linalg.norm(got)) < 1e-9
                      and abs(np.linalg.norm(got) - 1) > 1e-9,
                      "your vector points along the lost axis but its length is not 1: "
                      "normalise it.")],
        diagnoses=[
            (lambda theta, sigma: np.array([0.0, -np.sin(theta), np.cos(theta)]), "that is the "
             "lost direction of the rotating-axes reading, R_X(θ) R_Y(90°) R_Z(σ) (there θ and σ "
             "both turn about x, and R_X(θ) z is lost); the slide's angles turn about fixed "
             "axes, R = R_Z(σ) R_Y(90°) R_X(θ)."),
            (lambda theta, sigma: np.array([1.0, 0.0, 0.0]), "world X is lost at the slide's "
             "(0, ±90°, 0); with σ ≠ 0 the last turn about z carries the lost axis round."),
            (lambda theta, sigma: np.array([0.0, 0.0, 1.0]), "with fixed axes, z (up to sign) is "
             "the axis θ and σ both turn about at φ = 90° — that one is reached twice; the lost "
             "one is perpendicular to it."),
            (lambda theta, sigma: _lost_direction(np.deg2rad(theta), np.deg2rad(sigma)),
             "you read θ and σ as degrees: they are radians, as in exercise 1."),
            (lambda theta, sigma: np.array([np.cos(theta), np.sin(theta), 0.0]), "θ is the first "
             "turn, about x: it cannot move the lost axis; the last turn, σ about z, does."),
        ],
        up_to_sign=True,
    )
