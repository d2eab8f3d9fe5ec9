"""Chapters 01–03's checkers: the reference passes, typical mistakes are named, near misses fail,
a right answer in another form (a list, another representative, a careful numerical one) is
accepted, and a one-call library solution is refused. The table ``ANSWERS`` holds at least ten
answers per checker, each with the verdict it must get and a word of what the verdict says."""

from __future__ import annotations

import bisect
import math

import numpy as np
import pytest
from numpy import interp

from qanim import Quaternion, channels, euler
from qanim.euler import from_matrix
from qanim.exercises import ch01, ch02, ch03

L1, L2 = 0.3, 0.25


def unsolved(*args):
    raise NotImplementedError


def _r(axis, angle):
    return Quaternion.from_axis_angle(np.eye(3)[axis], angle).to_matrix()


# ---- right answers, written as a student would (plain lists and floats) -------------------------


def elbow_for_reach(d):
    cos_bend = (d**2 - L1**2 - L2**2) / (2 * L1 * L2)
    if abs(cos_bend) > 1 + 1e-12:
        return math.nan
    return float(np.arccos(min(1.0, max(-1.0, cos_bend))))


def hand_position(theta1, theta2):
    return np.array([L1 * np.cos(theta1) + L2 * np.cos(theta1 + theta2),
                     L1 * np.sin(theta1) + L2 * np.sin(theta1 + theta2)])


def hand_velocity(theta1, theta2, rate1, rate2):
    s1, c1 = np.sin(theta1), np.cos(theta1)
    s12, c12 = np.sin(theta1 + theta2), np.cos(theta1 + theta2)
    return [
        -0.3 * s1 * rate1 - 0.25 * s12 * (rate1 + rate2),
        0.3 * c1 * rate1 + 0.25 * c12 * (rate1 + rate2),
    ]


def hand_velocity_by_differences(theta1, theta2, rate1, rate2, h=1e-5):
    ahead = hand_position(theta1 + h * rate1, theta2 + h * rate2)
    behind = hand_position(theta1 - h * rate1, theta2 - h * rate2)
    return (ahead - behind) / (2 * h)


def inbetween(times, keys, t):
    if t <= times[0]:
        return keys[0]
    for k in range(len(times) - 1):
        if t <= times[k + 1]:
            u = (t - times[k]) / (times[k + 1] - times[k])
            return keys[k] + u * (keys[k + 1] - keys[k])
    return keys[-1]


def zyx_angles(R):
    return [np.arctan2(R[1][0], R[0][0]), -np.arcsin(R[2][0]), np.arctan2(R[2][1], R[2][2])]


def rate_axes(a, b, c):
    ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
    return np.array([[0, -sa, ca * cb], [0, ca, sa * cb], [1, 0, -sb]])


def short_way(a0, a1, t):
    difference = (a1 - a0 + 180) % 360 - 180
    return a0 + t * difference + 720  # two extra turns: the same angle


def fixed_axes_jacobian(angles):
    """Columns R_Z(σ) R_Y(φ) x, R_Z(σ) y, z: with fixed axes, later turns carry earlier axes."""
    _, phi, sigma = angles
    return np.column_stack([_r(2, sigma) @ _r(1, phi) @ [1, 0, 0], _r(2, sigma) @ [0, 1, 0],
                            [0, 0, 1]])


def euler_rates(angles, omega):
    return list(np.linalg.solve(fixed_axes_jacobian(angles), omega))


def lost_direction(theta, sigma):
    return [-np.cos(sigma), -np.sin(sigma), 0.0]  # the other sign is as good


def locked_angles(R):  # the slide's fixed axes; θ = 0 and σ read off column y
    phi = 90.0 if R[2][0] < 0 else -90.0
    return [0.0, phi, np.rad2deg(np.arctan2(-R[0][1], R[1][1]))]


def locked_angles_on_theta(R):  # the whole combined angle on θ instead (σ = 0)
    phi = 90.0 if R[2][0] < 0 else -90.0
    sigma = np.rad2deg(np.arctan2(-R[0][1], R[1][1]))
    return [-sigma if phi > 0 else sigma, phi, 0.0]


# ---- the table: (checker, what the answer is, answer, verdict, a word the verdict says) ---------

_OUT = "NaN"  # what a right answer to ex. 1 returns out of reach


def _reach_acos(d):  # math.acos raises for the cosine 1 + 4e-16 at d = 0.55: rounding ignored
    try:
        return math.acos((d * d - L1 * L1 - L2 * L2) / (2 * L1 * L2))
    except ValueError:
        return math.nan


def _reach_with_tolerance(tolerance):
    def reach(d):
        c = (d**2 - L1**2 - L2**2) / (2 * L1 * L2)
        return math.nan if abs(c) > 1 + tolerance else float(np.arccos(np.clip(c, -1, 1)))
    return reach


def _reach_atan2(d):
    c = (d**2 - L1**2 - L2**2) / (2 * L1 * L2)
    return np.nan if abs(c) > 1 + 1e-9 else np.arctan2(np.sqrt(max(0.0, 1 - c * c)), c)


def _interp_bisect(times, keys, t):
    k = min(max(bisect.bisect_left(list(times), t), 1), len(times) - 1)
    u = min(max((t - times[k - 1]) / (times[k] - times[k - 1]), 0.0), 1.0)
    return keys[k - 1] + u * (keys[k] - keys[k - 1])


def _extrapolated(times, keys, t):
    k = min(max(np.searchsorted(times, t), 1), len(times) - 1)
    u = (t - times[k - 1]) / (times[k] - times[k - 1])
    return keys[k - 1] + u * (keys[k] - keys[k - 1])


def _next_key(times, keys, t):
    return keys[min(int(np.searchsorted(times, t)), len(keys) - 1)]


def _rounded_fraction(times, keys, t):
    k = min(max(int(np.searchsorted(times, t)), 1), len(times) - 1)
    u = round(min(max((t - times[k - 1]) / (times[k] - times[k - 1]), 0.0), 1.0))
    return keys[k - 1] + u * (keys[k] - keys[k - 1])


def _rotating_axes_jacobian(angles):  # R = R_X(θ) R_Y(φ) R_Z(σ): earlier turns carry later axes
    theta, phi, _ = angles
    return np.column_stack([[1, 0, 0], _r(0, theta) @ [0, 1, 0],
                            _r(0, theta) @ _r(1, phi) @ [0, 0, 1]])


def _intrinsic_xyz_degrees(R):  # a general rotating-axes XYZ solver, written out
    R = np.asarray(R)
    b = np.arcsin(np.clip(R[0, 2], -1, 1))
    return np.rad2deg([np.arctan2(-R[1, 2], R[2, 2]), b, np.arctan2(-R[0, 1], R[0, 0])])


def _extrinsic_zyx(R):  # R = R_X(c) R_Y(b) R_Z(a), written out
    R = np.asarray(R)
    return [np.arctan2(-R[0, 1], R[0, 0]), np.arcsin(R[0, 2]), np.arctan2(-R[1, 2], R[2, 2])]


def _zyx_hypot(R):
    R = np.asarray(R)
    return [np.arctan2(R[1, 0], R[0, 0]), np.arctan2(-R[2, 0], np.hypot(R[0, 0], R[1, 0])),
            np.arctan2(R[2, 1], R[2, 2])]



def _by_interp(times, keys, t):
    """A helper of the student's that calls the library (the checker looks into it)."""
    return interp(t, times, keys)

ANSWERS = [
    # exercise 1.1: the elbow for a reach
    (ch01.check_elbow_for_reach, "right", elbow_for_reach, "correct", ""),
    (ch01.check_elbow_for_reach, "right, atan2", _reach_atan2, "correct", ""),
    (ch01.check_elbow_for_reach, "links named the other way round (the same law)",
     lambda d: _reach_atan2(d) if abs(d * d - L2**2 - L1**2) <= 2 * L2 * L1 + 1e-12 else np.nan,
     "correct", ""),
    (ch01.check_elbow_for_reach, "math.acos without rounding", _reach_acos, "wrong", "round it"),
    (ch01.check_elbow_for_reach, "clipped everywhere",
     lambda d: np.arccos(np.clip((d**2 - L1**2 - L2**2) / (2 * L1 * L2), -1, 1)), "wrong",
     _OUT),
    (ch01.check_elbow_for_reach, "inner angle", lambda d: np.pi - elbow_for_reach(d), "wrong",
     "inner angle"),
    (ch01.check_elbow_for_reach, "other way", lambda d: -elbow_for_reach(d), "wrong", "[0, π]"),
    (ch01.check_elbow_for_reach, "degrees", lambda d: np.rad2deg(elbow_for_reach(d)), "wrong",
     "radians"),
    (ch01.check_elbow_for_reach, "d for d²",
     lambda d: np.arccos(np.clip((d - L1**2 - L2**2) / (2 * L1 * L2), -1, 1)), "wrong",
     "law of cosines"),
    (ch01.check_elbow_for_reach, "the cosine, not the angle",
     lambda d: (d**2 - L1**2 - L2**2) / (2 * L1 * L2), "wrong", "law of cosines"),
    (ch01.check_elbow_for_reach, "no return", lambda d: None, "wrong", "forget `return`"),
    (ch01.check_elbow_for_reach, "None out of reach (a reader's answer)",
     lambda d: None if np.isnan(elbow_for_reach(d)) else elbow_for_reach(d), "wrong",
     "return `np.nan`"),
    (ch01.check_elbow_for_reach, "a tolerance of 1e-2 on the cosine (a reader's answer)",
     _reach_with_tolerance(1e-2), "wrong", "cannot reach this d"),
    (ch01.check_elbow_for_reach, "a tolerance of 1e-4 on the cosine",
     _reach_with_tolerance(1e-4), "wrong", "cannot reach this d"),
    (ch01.check_elbow_for_reach, "a tolerance of 1e-6 on the cosine: still only rounding",
     _reach_with_tolerance(1e-6), "correct", ""),
    (ch01.check_elbow_for_reach, "any d in [0.04, 0.56] (a reader's answer)",
     lambda d: float(np.arccos(np.clip((d * d - L1**2 - L2**2) / (2 * L1 * L2), -1, 1)))
     if 0.04 <= d <= 0.56 else math.nan, "wrong", "cannot reach this d"),
    # exercise 1.2: the hand's velocity
    (ch01.check_hand_velocity, "right", hand_velocity, "correct", ""),
    (ch01.check_hand_velocity, "central difference, h = 1e-5", hand_velocity_by_differences,
     "correct", ""),
    (ch01.check_hand_velocity, "the Jacobian times the rates",
     lambda t1, t2, r1, r2: np.array([[-L1 * np.sin(t1) - L2 * np.sin(t1 + t2),
                                       -L2 * np.sin(t1 + t2)],
                                      [L1 * np.cos(t1) + L2 * np.cos(t1 + t2),
                                       L2 * np.cos(t1 + t2)]]) @ [r1, r2], "correct", ""),
    (ch01.check_hand_velocity, "central difference, h = 1e-3",
     lambda *a: hand_velocity_by_differences(*a, h=1e-3), "wrong", "allowed"),
    (ch01.check_hand_velocity, "forward difference",
     lambda t1, t2, r1, r2: (hand_position(t1 + 1e-6 * r1, t2 + 1e-6 * r2)
                             - hand_position(t1, t2)) / 1e-6, "wrong", "allowed"),
    (ch01.check_hand_velocity, "links independent", ch01._links_independent, "wrong",
     "also swings"),
    (ch01.check_hand_velocity, "absolute angles", ch01._absolute_angles, "wrong", "θ₁+θ₂"),
    (ch01.check_hand_velocity, "signs flipped", lambda *a: -np.asarray(hand_velocity(*a)),
     "wrong", "sign"),
    (ch01.check_hand_velocity, "lengths swapped",
     lambda t1, t2, r1, r2: [-0.25 * np.sin(t1) * r1 - 0.3 * np.sin(t1 + t2) * (r1 + r2),
                             0.25 * np.cos(t1) * r1 + 0.3 * np.cos(t1 + t2) * (r1 + r2)],
     "wrong", "chain rule"),
    (ch01.check_hand_velocity, "the speed only",
     lambda *a: float(np.linalg.norm(hand_velocity(*a))), "wrong", "single number"),
    # exercise 1.3: in-betweening
    (ch01.check_keyed_inbetween, "right", inbetween, "correct", ""),
    (ch01.check_keyed_inbetween, "right, bisect", _interp_bisect, "correct", ""),
    (ch01.check_keyed_inbetween, "a one-element list", lambda *a: [inbetween(*a)], "wrong",
     "single number"),
    (ch01.check_keyed_inbetween, "np.interp", lambda times, keys, t: np.interp(t, times, keys),
     "wrong", "numpy.interp"),
    (ch01.check_keyed_inbetween, "interp imported by name",
     lambda times, keys, t: interp(t, times, keys), "wrong", "numpy.interp"),
    (ch01.check_keyed_inbetween, "interp in a helper of the student's",
     lambda times, keys, t: _by_interp(times, keys, t), "wrong", "numpy.interp"),
    (ch01.check_keyed_inbetween, "equally spaced",
     lambda times, keys, t: inbetween(np.linspace(times[0], times[-1], len(times)), keys, t),
     "wrong", "equally spaced"),
    (ch01.check_keyed_inbetween, "held", ch01._held, "wrong", "step"),
    (ch01.check_keyed_inbetween, "extrapolated", _extrapolated, "wrong", "times[k]"),
    (ch01.check_keyed_inbetween, "the next key held", _next_key, "wrong", "times[k]"),
    (ch01.check_keyed_inbetween, "the fraction rounded", _rounded_fraction, "wrong", "step"),
    (ch01.check_keyed_inbetween, "text", lambda *a: "40°", "wrong", "text"),
    (ch01.check_keyed_inbetween, "the chapter's LinearSpline",
     lambda times, keys, t: channels.LinearSpline(keys, times).evaluate(t), "wrong",
     "LinearSpline.evaluate"),
    # exercise 2.1: the angles of a matrix
    (ch02.check_zyx_angles, "right, lists", zyx_angles, "correct", ""),
    (ch02.check_zyx_angles, "right, b by atan2", _zyx_hypot, "correct", ""),
    (ch02.check_zyx_angles, "from_matrix imported by name",
     lambda R: from_matrix(R, "ZYX"), "wrong", "from_matrix"),
    (ch02.check_zyx_angles, "euler.from_matrix", lambda R: euler.from_matrix(R, "ZYX"), "wrong",
     "from_matrix"),
    (ch02.check_zyx_angles, "to_euler",
     lambda R: Quaternion.from_matrix(R).to_euler("ZYX"), "wrong", "to_euler"),
    (ch02.check_zyx_angles, "wrong sign", lambda R: np.asarray(zyx_angles(R)) * [1, -1, 1],
     "wrong", "wrong sign"),
    (ch02.check_zyx_angles, "quadrant", ch02._zyx_arctan, "wrong", "quadrant"),
    (ch02.check_zyx_angles, "extrinsic", _extrinsic_zyx, "wrong", "extrinsic"),
    (ch02.check_zyx_angles, "degrees", lambda R: np.rad2deg(zyx_angles(R)), "wrong", "radians"),
    (ch02.check_zyx_angles, "c from the wrong row",
     lambda R: [np.arctan2(R[1][0], R[0][0]), -np.arcsin(R[2][0]), np.arctan2(R[1][2], R[2][2])],
     "wrong", "entries"),
    (ch02.check_zyx_angles, "a and c swapped", lambda R: zyx_angles(R)[::-1], "wrong",
     "entries"),
    # exercise 2.2: the rate axes
    (ch02.check_rate_axes, "right", rate_axes, "correct", ""),
    (ch02.check_rate_axes, "right, by rotating the axes",
     lambda a, b, c: np.column_stack([[0, 0, 1], _r(2, a) @ [0, 1, 0],
                                      _r(2, a) @ _r(1, b) @ [1, 0, 0]]), "correct", ""),
    (ch02.check_rate_axes, "angular_velocity_jacobian",
     lambda a, b, c: euler.angular_velocity_jacobian([a, b, c], "ZYX"), "wrong",
     "angular_velocity_jacobian"),
    (ch02.check_rate_axes, "fixed world axes", lambda a, b, c: np.eye(3)[:, [2, 1, 0]], "wrong",
     "fixed world axes"),
    (ch02.check_rate_axes, "body coordinates",
     lambda a, b, c: (_r(2, a) @ _r(1, b) @ _r(0, c)).T @ rate_axes(a, b, c), "wrong",
     "body coordinates"),
    (ch02.check_rate_axes, "fixed-axes reading",
     lambda a, b, c: np.column_stack([_r(0, c) @ _r(1, b) @ [0, 0, 1], _r(0, c) @ [0, 1, 0],
                                      [1, 0, 0]]), "wrong", "fixed-axes reading"),
    (ch02.check_rate_axes, "transposed", lambda a, b, c: rate_axes(a, b, c).T, "wrong",
     "swapped"),
    (ch02.check_rate_axes, "carried by all three",
     lambda a, b, c: np.column_stack([_r(2, a) @ _r(1, b) @ _r(0, c) @ e for e in np.eye(3)[::-1]]),
     "wrong", "carried"),
    (ch02.check_rate_axes, "columns in x, y, z order",
     lambda a, b, c: rate_axes(a, b, c)[:, ::-1], "wrong", "carried"),
    (ch02.check_rate_axes, "a 3-vector", lambda a, b, c: [a, b, c], "wrong", "shape"),
    # exercise 2.3: the short way
    (ch02.check_short_way, "right, plus two turns", short_way, "correct", ""),
    (ch02.check_short_way, "right, through atan2",
     lambda a0, a1, t: a0 + t * np.rad2deg(np.arctan2(np.sin(np.deg2rad(a1 - a0)),
                                                     np.cos(np.deg2rad(a1 - a0)))), "correct", ""),
    (ch02.check_short_way, "right, with complex numbers",
     lambda a0, a1, t: a0 + t * np.rad2deg(np.angle(np.exp(1j * np.deg2rad(a1 - a0)))),
     "correct", ""),
    (ch02.check_short_way, "right, by ifs",
     lambda a0, a1, t: a0 + t * next(d for d in (a1 - a0 - 360 * k for k in range(-3, 4))
                                     if -180 <= d < 180), "correct", ""),
    (ch02.check_short_way, "long way", lambda a0, a1, t: a0 + t * (a1 - a0), "wrong",
     "long way"),
    (ch02.check_short_way, "from a1 to a0",
     lambda a0, a1, t: a1 + t * ((a0 - a1 + 180) % 360 - 180), "wrong", "a1 to a0"),
    (ch02.check_short_way, "wrapped into [0, 360)",
     lambda a0, a1, t: a0 + t * ((a1 - a0) % 360), "wrong", "long way"),
    (ch02.check_short_way, "radians",
     lambda a0, a1, t: a0 + t * ((a1 - a0 + np.pi) % (2 * np.pi) - np.pi), "wrong",
     "[−180°, 180°)"),
    (ch02.check_short_way, "no return", lambda a0, a1, t: None, "wrong", "return"),
    (ch02.check_short_way, "text", lambda a0, a1, t: "half", "wrong", "text"),
    # exercise 3.1: the Euler rates
    (ch03.check_euler_rates, "right, hand-built J", euler_rates, "correct", ""),
    (ch03.check_euler_rates, "right, inverse",
     lambda angles, omega: np.linalg.inv(fixed_axes_jacobian(angles)) @ omega, "correct", ""),
    (ch03.check_euler_rates, "right, least squares",
     lambda angles, omega: np.linalg.lstsq(fixed_axes_jacobian(angles), omega, rcond=None)[0],
     "correct", ""),
    (ch03.check_euler_rates, "angular_velocity_jacobian",
     lambda angles, omega: np.linalg.solve(
         euler.angular_velocity_jacobian(angles, "XYZ", intrinsic=False), omega), "wrong",
     "angular_velocity_jacobian"),
    (ch03.check_euler_rates, "not the angular velocity", lambda angles, omega: omega, "wrong",
     "not the angular velocity"),
    (ch03.check_euler_rates, "Jᵀ", lambda angles, omega: fixed_axes_jacobian(angles).T @ omega,
     "wrong", "Jᵀ undoes J"),
    (ch03.check_euler_rates, "rotating-axes J",
     lambda angles, omega: np.linalg.solve(_rotating_axes_jacobian(angles), omega), "wrong",
     "rotating-axes"),
    (ch03.check_euler_rates, "J times ω", lambda angles, omega: fixed_axes_jacobian(angles) @ omega,
     "wrong", "build J"),
    (ch03.check_euler_rates, "columns reversed",
     lambda angles, omega: np.linalg.solve(fixed_axes_jacobian(angles)[:, ::-1], omega), "wrong",
     "build J"),
    (ch03.check_euler_rates, "degrees",
     lambda angles, omega: np.rad2deg(euler_rates(angles, omega)), "wrong", "build J"),
    # exercise 3.2: the lost direction
    (ch03.check_lost_direction, "right, negative", lost_direction, "correct", ""),
    (ch03.check_lost_direction, "right, positive",
     lambda theta, sigma: np.array([np.cos(sigma), np.sin(sigma), 0]), "correct", ""),
    (ch03.check_lost_direction, "right, a cross product",
     lambda theta, sigma: (lambda n: n / np.linalg.norm(n))(np.cross(
         fixed_axes_jacobian([theta, np.pi / 2, sigma])[:, 1], [0, 0, 1])), "correct", ""),
    (ch03.check_lost_direction, "rotating axes",
     lambda theta, sigma: [0.0, -np.sin(theta), np.cos(theta)], "wrong", "rotating-axes"),
    (ch03.check_lost_direction, "rotating axes, negative",
     lambda theta, sigma: [0.0, np.sin(theta), -np.cos(theta)], "wrong", "rotating-axes"),
    (ch03.check_lost_direction, "x", lambda theta, sigma: [1.0, 0.0, 0.0], "wrong", "world X"),
    (ch03.check_lost_direction, "θ and σ read as degrees (a reader's answer)",
     lambda theta, sigma: lost_direction(np.deg2rad(theta), np.deg2rad(sigma)), "wrong",
     "radians"),
    (ch03.check_lost_direction, "z", lambda theta, sigma: [0.0, 0.0, 1.0], "wrong",
     "reached twice"),
    (ch03.check_lost_direction, "−z", lambda theta, sigma: [0.0, 0.0, -1.0], "wrong",
     "reached twice"),
    (ch03.check_lost_direction, "θ instead of σ",
     lambda theta, sigma: [np.cos(theta), np.sin(theta), 0.0], "wrong", "the last turn"),
    (ch03.check_lost_direction, "not normalised",
     lambda theta, sigma: [2 * np.cos(sigma), 2 * np.sin(sigma), 0.0], "wrong", "normalise"),
    # exercise 3.3: the angles of a locked matrix
    (ch03.check_locked_angles, "right, θ = 0", locked_angles, "correct", ""),
    (ch03.check_locked_angles, "right, σ = 0", locked_angles_on_theta, "correct", ""),
    (ch03.check_locked_angles, "right, plus a turn",
     lambda R: np.asarray(locked_angles(R)) + [360, 0, -720], "correct", ""),
    (ch03.check_locked_angles, "radians", lambda R: np.deg2rad(locked_angles(R)), "wrong",
     "degrees"),
    (ch03.check_locked_angles, "from_matrix imported by name",
     lambda R: from_matrix(R, "XYZ", intrinsic=False, degrees=True), "wrong", "from_matrix"),
    (ch03.check_locked_angles, "euler.from_matrix",
     lambda R: euler.from_matrix(R, "XYZ", intrinsic=False, degrees=True), "wrong",
     "from_matrix"),
    (ch03.check_locked_angles, "to_euler",
     lambda R: Quaternion.from_matrix(R).to_euler("XYZ", intrinsic=False, degrees=True),
     "wrong", "to_euler"),
    (ch03.check_locked_angles, "rotating-axes angles", _intrinsic_xyz_degrees, "wrong",
     "rotating axes"),
    (ch03.check_locked_angles, "rotating-axes angles in radians",
     lambda R: np.deg2rad(_intrinsic_xyz_degrees(R)), "wrong", "radians"),
    (ch03.check_locked_angles, "φ with the wrong sign",
     lambda R: np.asarray(locked_angles(R)) * [1, -1, 1], "wrong", "φ has the wrong sign"),
    (ch03.check_locked_angles, "σ with the wrong sign (a reader's answer)",
     lambda R: np.asarray(locked_angles(R)) * [1, 1, -1], "wrong", "θ or σ has the wrong sign"),
    (ch03.check_locked_angles, "θ with the wrong sign",
     lambda R: np.asarray(locked_angles_on_theta(R)) * [-1, 1, 1], "wrong",
     "θ or σ has the wrong sign"),
    (ch03.check_locked_angles, "two numbers", lambda R: locked_angles(R)[1:], "wrong", "cannot"),
]
ANSWER_IDS = [f"{checker.__name__}-{what}" for checker, what, *_ in ANSWERS]


@pytest.mark.parametrize("checker, what, answer, status, says", ANSWERS, ids=ANSWER_IDS)
def test_each_answer_gets_its_verdict(checker, what, answer, status, says):
    verdict = checker(answer)
    assert verdict.status == status, verdict
    assert says in verdict.hint or says in verdict.message, verdict


CHECKERS = sorted({checker for checker, *_ in ANSWERS}, key=lambda c: c.__name__)
RIGHT = {checker: answer for checker, _, answer, status, _ in reversed(ANSWERS)
         if status == "correct"}


@pytest.mark.parametrize("checker", CHECKERS, ids=lambda c: c.__name__)
def test_every_checker_has_ten_answers_and_a_stub(checker):
    assert sum(c is checker for c, *_ in ANSWERS) >= 10
    assert checker(unsolved).status == "unsolved"


@pytest.mark.parametrize("checker", CHECKERS, ids=lambda c: c.__name__)
def test_a_near_miss_is_rejected(checker):
    right = RIGHT[checker]

    def off_by_a_little(*args):
        return np.asarray(right(*args), dtype=float) + 1e-4

    verdict = checker(off_by_a_little)
    assert verdict.status == "wrong" and "expected" in verdict.message


@pytest.mark.parametrize("checker", CHECKERS, ids=lambda c: c.__name__)
def test_the_verdict_is_the_same_on_every_call(checker):
    """A checker's cases are fixed: the same answer gets the same verdict, word for word."""
    wrong = next(a for c, _, a, status, _ in ANSWERS if c is checker and status == "wrong")
    assert str(checker(wrong)) == str(checker(wrong))


def test_library_references_agree_with_the_hand_written_ones():
    """The checkers' private references are the formulas the chapters derive."""
    rng = np.random.default_rng(0)
    for a, b, c in rng.uniform(-1.5, 1.5, (20, 3)):
        R = euler.to_matrix([a, b, c], "ZYX")
        assert np.allclose(zyx_angles(R), [a, b, c])
        assert np.allclose(rate_axes(a, b, c), ch02._rate_axes(a, b, c))
        assert np.allclose(hand_velocity(a, b, c, 0.5), ch01._hand_velocity(a, b, c, 0.5))
        assert np.allclose(fixed_axes_jacobian([a, b, c]), ch03._jacobian([a, b, c]))
        # the lost direction is perpendicular to every angular velocity the rates can give
        J = ch03._jacobian([a, np.pi / 2, c])
        assert np.allclose(ch03._lost_direction(a, c) @ J, 0, atol=1e-12)


def test_the_library_is_usable_again_after_a_refused_call():
    ch02.check_zyx_angles(lambda R: euler.from_matrix(R, "ZYX"))
    assert np.allclose(euler.from_matrix(np.eye(3), "ZYX"), 0)
    ch01.check_keyed_inbetween(lambda ts, keys, t: channels.LinearSpline(keys, ts).evaluate(t))
    assert "evaluate" not in vars(channels.LinearSpline)  # the inherited method is back
    assert channels.LinearSpline([0.0, 2.0], [0.0, 1.0]).evaluate(0.5) == 1.0
    assert np.allclose(Quaternion(1.0, 0, 0, 0).to_euler("ZYX"), 0)


def test_short_way_reports_a_missing_return_and_a_non_number():
    missing = ch02.check_short_way(lambda a0, a1, t: None)
    assert missing.status == "wrong" and "None" in missing.message  # not "expected 20, got nan"
    assert ch02.check_short_way(lambda a0, a1, t: "half").status == "wrong"
