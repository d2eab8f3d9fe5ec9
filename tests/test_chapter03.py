"""Sweeps behind sentences of chapter 03 (gimbal lock), each quoted in its test. The slide's
XYZ(θ, φ, σ) is read with fixed axes, R = R_Z(σ) R_Y(φ) R_X(θ): scipy's lower-case "xyz".

``ANSWERS``: answers to the chapter's checkers, one :class:`tests.checkers.Answer` each, run by
``tests/test_checkers.py``; below the table, the checkers' own tests, and the figure of the
gimbal at the lock (:mod:`qanim.figures.ch03`)."""

from __future__ import annotations

import math
import warnings

import numpy as np
from scipy.spatial.transform import Rotation

from qanim import Quaternion, euler
from qanim.euler import from_matrix
from qanim.exercises import (
    ch03,
)
from tests.checkers import MISTAKE, NEAR_MISS, RIGHT, Answer, near
from tests.test_chapter02 import _r


def _slide(theta, phi, sigma):
    theta, phi, sigma = np.broadcast_arrays(theta, phi, sigma)
    return Rotation.from_euler("xyz", np.c_[theta, phi, sigma], degrees=True).as_matrix()


def test_the_locked_families_are_the_diagonals_of_the_fixed_axes_reading():
    """"So every line `σ − θ = const` in the `(θ, σ)` plane is one rotation. (At `φ = −90°`, y
    takes x to +z instead, and the lines are `σ + θ = const`.)\""""
    rng = np.random.default_rng(31)
    theta, sigma, d = rng.uniform(-180, 180, (3, 1000))
    for phi, sign in [(90, 1), (-90, -1)]:  # θ + d and σ ± d: one rotation
        assert np.allclose(_slide(theta + d, phi, sigma + sign * d), _slide(theta, phi, sigma))
        assert not np.allclose(_slide(theta + 40, phi, sigma - sign * 40),
                               _slide(theta, phi, sigma))
    ours = euler.to_matrix(np.c_[theta, np.full(1000, 90.0), sigma], "XYZ", intrinsic=False,
                           degrees=True)
    assert np.allclose(ours, _slide(theta, 90, sigma))


def test_the_tait_bryan_determinant_is_cos_phi_in_both_readings():
    """"For Tait–Bryan orders it is `±cos φ`, in either reading and whatever θ and σ"."""
    rng = np.random.default_rng(32)
    phis = rng.uniform(-np.pi / 2, np.pi / 2, 500)
    for order in euler.TAIT_BRYAN:
        for intrinsic in (True, False):
            angles = np.c_[rng.uniform(-np.pi, np.pi, 500), phis, rng.uniform(-np.pi, np.pi, 500)]
            det = np.linalg.det(euler.angular_velocity_jacobian(angles, order, intrinsic=intrinsic))
            assert np.allclose(np.abs(det), np.cos(phis)), order


def test_every_proper_euler_order_is_locked_at_level_flight():
    """"a proper Euler order locks at a middle angle of 0°, and level flight, the identity, has
    middle angle 0° in every proper order (`ZXZ(0, 0, 0)` is the identity)\""""
    rng = np.random.default_rng(33)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", euler.GimbalLockWarning)
        for order in (o for o in euler.ORDERS if o[0] == o[2]):
            for intrinsic in (True, False):
                level = euler.from_matrix(np.eye(3), order, intrinsic=intrinsic)
                assert abs(level[1]) < 1e-12
                first_third = rng.uniform(-np.pi, np.pi, (100, 2))
                angles = np.c_[first_third[:, 0], np.zeros(100), first_third[:, 1]]
                det = np.linalg.det(euler.angular_velocity_jacobian(angles, order,
                                                                   intrinsic=intrinsic))
                assert np.allclose(det, 0, atol=1e-12), order


def test_only_the_tait_bryan_orders_without_y_in_the_middle_fly_a_loop():
    """"a flight simulator whose plane loops (a full turn about its pitch axis, y here) must not
    have y as the middle axis — and no proper Euler order will do either\""""
    loop = Quaternion.from_axis_angle([0, 1, 0], np.deg2rad(np.linspace(0, 360, 3601)))
    safe = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", euler.GimbalLockWarning)
        for order in euler.ORDERS:
            angles = loop.to_euler(order)
            dets = np.abs(np.linalg.det(euler.angular_velocity_jacobian(angles, order)))
            if dets.min() > 0.99:
                safe.append(order)
    assert safe == [o for o in euler.TAIT_BRYAN if o[1] != "Y"]


def test_every_horizontal_axis_is_lost_at_some_triple_of_one_rotation():
    """"`(0°, 90°, 0°)` and `(30°, 90°, 30°)` are one rotation (`σ − θ = 0`), but the first
    loses world X and the second `(cos 30°, sin 30°, 0) ≈ (0.866, 0.5, 0)` — along
    `σ − θ = 0` every horizontal axis is lost at some triple\""""
    rng = np.random.default_rng(34)
    for alpha in [0.0, 30.0, *rng.uniform(-180, 180, 200)]:  # the horizontal axis at angle α
        assert np.allclose(_slide(alpha, 90, alpha), _slide(0, 90, 0))
        J = euler.angular_velocity_jacobian([alpha, 90, alpha], "XYZ", intrinsic=False,
                                            degrees=True)
        axis = np.array([np.cos(np.deg2rad(alpha)), np.sin(np.deg2rad(alpha)), 0.0])
        assert np.allclose(axis @ J, 0, atol=1e-12) and np.linalg.matrix_rank(J) == 2


def test_where_each_order_locks_is_the_same_in_both_readings():
    """"so do the sweeps over all twelve orders, which use qanim's default, rotating axes —
    where each order locks is the same in both readings\""""
    middles = np.arange(-180, 180.5, 0.5)
    rng = np.random.default_rng(35)
    first, third = rng.uniform(-180, 180, (2, len(middles)))
    loop = Quaternion.from_axis_angle([0, 1, 0], np.deg2rad(np.linspace(0, 360, 721)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", euler.GimbalLockWarning)
        for order in euler.ORDERS:
            locked, near_loop = [], []
            for intrinsic in (True, False):
                dets = np.abs(np.linalg.det(euler.angular_velocity_jacobian(
                    np.c_[first, middles, third], order, intrinsic=intrinsic, degrees=True)))
                locked.append(middles[dets < 1e-9].tolist())
                angles = loop.to_euler(order, intrinsic=intrinsic)
                near_loop.append(np.abs(np.linalg.det(euler.angular_velocity_jacobian(
                    angles, order, intrinsic=intrinsic))).min() > 0.99)
            assert locked[0] == locked[1], order
            assert near_loop[0] == near_loop[1], order


# ---- the checkers: answers a student might write, and the verdict each gets ---------------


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


def _rotating_axes_jacobian(angles):  # R = R_X(θ) R_Y(φ) R_Z(σ): earlier turns carry later axes
    theta, phi, _ = angles
    return np.column_stack([[1, 0, 0], _r(0, theta) @ [0, 1, 0],
                            _r(0, theta) @ _r(1, phi) @ [0, 0, 1]])


def _intrinsic_xyz_degrees(R):  # a general rotating-axes XYZ solver, written out
    R = np.asarray(R)
    b = np.arcsin(np.clip(R[0, 2], -1, 1))
    return np.rad2deg([np.arctan2(-R[1, 2], R[2, 2]), b, np.arctan2(-R[0, 1], R[0, 0])])


def _locked_angles_in_the_first_angle(R):
    """Another right answer at the lock: σ = 0, the turn in θ (the slide's fixed axes: at
    φ = ±90° R depends on σ ∓ θ)."""
    phi = 90 if R[2][0] < 0 else -90
    turn = math.degrees(math.atan2(-R[0][1], R[1][1]))
    return [-turn if phi > 0 else turn, phi, 0]


ANSWERS = [
    Answer(ch03.check_euler_rates, "right, hand-built J", euler_rates, RIGHT),
    Answer(ch03.check_euler_rates, "right, inverse",
        lambda angles, omega: np.linalg.inv(fixed_axes_jacobian(angles)) @ omega,
        RIGHT),
    Answer(ch03.check_euler_rates, "right, least squares",
        lambda angles, omega: np.linalg.lstsq(fixed_axes_jacobian(angles), omega, rcond=None)[0],
        RIGHT),
    Answer(ch03.check_euler_rates, "angular_velocity_jacobian",
        lambda angles, omega: np.linalg.solve(
            euler.angular_velocity_jacobian(angles, "XYZ", intrinsic=False), omega),
        MISTAKE, "angular_velocity_jacobian"),
    Answer(ch03.check_euler_rates, "not the angular velocity",
        lambda angles, omega: omega,
        MISTAKE, "not the angular velocity"),
    Answer(ch03.check_euler_rates, "Jᵀ",
        lambda angles, omega: fixed_axes_jacobian(angles).T @ omega,
        MISTAKE, "Jᵀ undoes J"),
    Answer(ch03.check_euler_rates, "rotating-axes J",
        lambda angles, omega: np.linalg.solve(_rotating_axes_jacobian(angles), omega),
        MISTAKE, "rotating-axes"),
    Answer(ch03.check_euler_rates, "J times ω",
        lambda angles, omega: fixed_axes_jacobian(angles) @ omega,
        MISTAKE, "build J"),
    Answer(ch03.check_euler_rates, "columns reversed",
        lambda angles, omega: np.linalg.solve(fixed_axes_jacobian(angles)[:, ::-1], omega),
        MISTAKE, "build J"),
    Answer(ch03.check_euler_rates, "degrees",
        lambda angles, omega: np.rad2deg(euler_rates(angles, omega)),
        MISTAKE, "build J"),
    Answer(ch03.check_lost_direction, "right, negative", lost_direction, RIGHT),
    Answer(ch03.check_lost_direction, "right, positive",
        lambda theta, sigma: np.array([np.cos(sigma), np.sin(sigma), 0]),
        RIGHT),
    Answer(ch03.check_lost_direction, "right, a cross product",
        lambda theta, sigma: (lambda n: n / np.linalg.norm(n))(np.cross(
            fixed_axes_jacobian([theta, np.pi / 2, sigma])[:, 1], [0, 0, 1])),
        RIGHT),
    Answer(ch03.check_lost_direction, "rotating axes",
        lambda theta, sigma: [0.0, -np.sin(theta), np.cos(theta)],
        MISTAKE, "rotating-axes"),
    Answer(ch03.check_lost_direction, "rotating axes, negative",
        lambda theta, sigma: [0.0, np.sin(theta), -np.cos(theta)],
        MISTAKE, "rotating-axes"),
    Answer(ch03.check_lost_direction, "x",
        lambda theta, sigma: [1.0, 0.0, 0.0],
        MISTAKE, "world X"),
    Answer(ch03.check_lost_direction, "θ and σ read as degrees (a reader's answer)",
        lambda theta, sigma: lost_direction(np.deg2rad(theta), np.deg2rad(sigma)),
        MISTAKE, "radians"),
    Answer(ch03.check_lost_direction, "z",
        lambda theta, sigma: [0.0, 0.0, 1.0],
        MISTAKE, "reached twice"),
    Answer(ch03.check_lost_direction, "−z",
        lambda theta, sigma: [0.0, 0.0, -1.0],
        MISTAKE, "reached twice"),
    Answer(ch03.check_lost_direction, "θ instead of σ",
        lambda theta, sigma: [np.cos(theta), np.sin(theta), 0.0],
        MISTAKE, "the last turn"),
    Answer(ch03.check_lost_direction, "not normalised",
        lambda theta, sigma: [2 * np.cos(sigma), 2 * np.sin(sigma), 0.0],
        MISTAKE, "normalise"),
    Answer(ch03.check_locked_angles, "right, θ = 0", locked_angles, RIGHT),
    Answer(ch03.check_locked_angles, "right, σ = 0", locked_angles_on_theta, RIGHT),
    Answer(ch03.check_locked_angles, "right, plus a turn",
        lambda R: np.asarray(locked_angles(R)) + [360, 0, -720],
        RIGHT),
    Answer(ch03.check_locked_angles, "σ off by 1e-5°",
        lambda R: np.asarray(locked_angles(R)) + [0, 0, 1e-5],
        NEAR_MISS, "two of the angles do one thing"),  # not "θ or σ has the wrong sign"
    Answer(ch03.check_locked_angles, "radians",
        lambda R: np.deg2rad(locked_angles(R)),
        MISTAKE, "degrees"),
    Answer(ch03.check_locked_angles, "from_matrix imported by name",
        lambda R: from_matrix(R, "XYZ", intrinsic=False, degrees=True),
        MISTAKE, "from_matrix"),
    Answer(ch03.check_locked_angles, "euler.from_matrix",
        lambda R: euler.from_matrix(R, "XYZ", intrinsic=False, degrees=True),
        MISTAKE, "from_matrix"),
    Answer(ch03.check_locked_angles, "to_euler",
        lambda R: Quaternion.from_matrix(R).to_euler("XYZ", intrinsic=False, degrees=True),
        MISTAKE, "to_euler"),
    Answer(ch03.check_locked_angles, "rotating-axes angles",
        _intrinsic_xyz_degrees,
        MISTAKE, "rotating axes"),
    Answer(ch03.check_locked_angles, "rotating-axes angles in radians",
        lambda R: np.deg2rad(_intrinsic_xyz_degrees(R)),
        MISTAKE, "radians"),
    Answer(ch03.check_locked_angles, "φ with the wrong sign",
        lambda R: np.asarray(locked_angles(R)) * [1, -1, 1],
        MISTAKE, "φ has the wrong sign"),
    Answer(ch03.check_locked_angles, "σ with the wrong sign (a reader's answer)",
        lambda R: np.asarray(locked_angles(R)) * [1, 1, -1],
        MISTAKE, "θ or σ has the wrong sign"),
    Answer(ch03.check_locked_angles, "θ with the wrong sign",
        lambda R: np.asarray(locked_angles_on_theta(R)) * [-1, 1, 1],
        MISTAKE, "θ or σ has the wrong sign"),
    Answer(ch03.check_locked_angles, "two numbers",
        lambda R: locked_angles(R)[1:],
        MISTAKE, "cannot"),
    Answer(ch03.check_euler_rates, "near miss", near(euler_rates), NEAR_MISS, "expected"),
    Answer(ch03.check_lost_direction, "near miss", near(lost_direction), NEAR_MISS, "expected"),
    Answer(ch03.check_locked_angles, "near miss", near(locked_angles), NEAR_MISS, "expected"),
    Answer(ch03.check_locked_angles, "right",
        lambda r: [0.0, 90.0 if r[2, 0] < 0 else -90.0,
                   np.rad2deg(np.arctan2(-r[0, 1], r[1, 1]))],
        RIGHT),
    Answer(ch03.check_locked_angles, "np.array([0.0, 90.0, 0.0])",
        lambda r: np.array([0.0, 90.0, 0.0]),
        MISTAKE),
    Answer(ch03.check_locked_angles, "σ = 0, the turn in θ",
        _locked_angles_in_the_first_angle,
        RIGHT),
]


def test_locked_angles_rejects_a_near_miss_and_a_forgotten_return():
    def chapter_solution(R):  # the slide's fixed axes: θ = 0, σ from column y
        phi = 90.0 if R[2, 0] < 0 else -90.0
        return np.array([0.0, phi, np.rad2deg(np.arctan2(-R[0, 1], R[1, 1]))])

    assert ch03.check_locked_angles(chapter_solution)
    verdict = ch03.check_locked_angles(lambda R: chapter_solution(R) + [0, 0, 1e-4])
    assert verdict.status == "wrong" and "expected" in verdict.message
    assert "returned None" in ch03.check_locked_angles(lambda R: None).message
    assert "cannot be used" in ch03.check_locked_angles(lambda R: [1.0, 2.0]).message


# ---- the figure of the gimbal at the lock (qanim.figures.ch03) -----------------------------------


def test_the_locked_gimbal_figure_is_the_slides_fixed_axes_pose():
    """The figure "gimbal-lock" draws the slide's XYZ(30°, 90°, −20°) about fixed axes, which
    the rings read as ZYX (−20°, 90°, 30°)."""
    from scipy.spatial.transform import Rotation

    from qanim.figures.ch03 import gimbal_at_lock

    slide = Rotation.from_euler("xyz", [30, 90, -20], degrees=True).as_matrix()
    gimbal = gimbal_at_lock()
    plane_pose = np.array(gimbal.plane.actors[0].user_matrix)[:3, :3]  # the plane as drawn
    assert np.allclose(plane_pose, slide)
    assert "XYZ(30°, 90°, −20°)" in gimbal.scene.title and "rings ZYX" in gimbal.scene.title
