"""Chapter 02 (Euler angles): ``ANSWERS``, answers to the chapter's checkers, one
:class:`tests.checkers.Answer` each, run by ``tests/test_checkers.py``; below the table, the
checkers' own tests and those of the chapter's explorer presets (:mod:`qanim.figures.ch02`):
the controls they promise, limits that hold, poses that match."""

from __future__ import annotations

import numpy as np

from qanim import Quaternion, euler
from qanim.euler import from_matrix
from qanim.exercises import ch02
from qanim.figures.ch02 import (
    LimitedArm,
    PlaneInGimbal,
    PosedPlane,
    arm_explorer,
    gimbal_explorer,
    two_orders_explorer,
)
from tests.checkers import MISTAKE, NEAR_MISS, RIGHT, Answer, near

# ---- the checkers: answers a student might write, and the verdict each gets ---------------


def _r(axis, angle):
    return Quaternion.from_axis_angle(np.eye(3)[axis], angle).to_matrix()


def zyx_angles(R):
    return [np.arctan2(R[1][0], R[0][0]), -np.arcsin(R[2][0]), np.arctan2(R[2][1], R[2][2])]


def rate_axes(a, b, c):
    ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
    return np.array([[0, -sa, ca * cb], [0, ca, sa * cb], [1, 0, -sb]])


def short_way(a0, a1, t):
    difference = (a1 - a0 + 180) % 360 - 180
    return a0 + t * difference + 720  # two extra turns: the same angle


def _extrinsic_zyx(R):  # R = R_X(c) R_Y(b) R_Z(a), written out
    R = np.asarray(R)
    return [np.arctan2(-R[0, 1], R[0, 0]), np.arcsin(R[0, 2]), np.arctan2(-R[1, 2], R[2, 2])]


def _zyx_hypot(R):
    R = np.asarray(R)
    return [np.arctan2(R[1, 0], R[0, 0]), np.arctan2(-R[2, 0], np.hypot(R[0, 0], R[1, 0])),
            np.arctan2(R[2, 1], R[2, 2])]


ANSWERS = [
    Answer(ch02.check_zyx_angles, "right, lists", zyx_angles, RIGHT),
    Answer(ch02.check_zyx_angles, "right, b by atan2", _zyx_hypot, RIGHT),
    Answer(ch02.check_zyx_angles, "from_matrix imported by name",
        lambda R: from_matrix(R, "ZYX"),
        MISTAKE, "from_matrix"),
    Answer(ch02.check_zyx_angles, "euler.from_matrix",
        lambda R: euler.from_matrix(R, "ZYX"),
        MISTAKE, "from_matrix"),
    Answer(ch02.check_zyx_angles, "to_euler",
        lambda R: Quaternion.from_matrix(R).to_euler("ZYX"),
        MISTAKE, "to_euler"),
    Answer(ch02.check_zyx_angles, "wrong sign",
        lambda R: np.asarray(zyx_angles(R)) * [1, -1, 1],
        MISTAKE, "wrong sign"),
    Answer(ch02.check_zyx_angles, "quadrant", ch02._zyx_arctan, MISTAKE, "quadrant"),
    Answer(ch02.check_zyx_angles, "extrinsic", _extrinsic_zyx, MISTAKE, "extrinsic"),
    Answer(ch02.check_zyx_angles, "degrees",
        lambda R: np.rad2deg(zyx_angles(R)),
        MISTAKE, "radians"),
    Answer(ch02.check_zyx_angles, "c from the wrong row",
        lambda R: [np.arctan2(R[1][0], R[0][0]), -np.arcsin(R[2][0]), np.arctan2(R[1][2], R[2][2])],
        MISTAKE, "entries"),
    Answer(ch02.check_zyx_angles, "a and c swapped",
        lambda R: zyx_angles(R)[::-1],
        MISTAKE, "entries"),
    Answer(ch02.check_rate_axes, "right", rate_axes, RIGHT),
    Answer(ch02.check_rate_axes, "right, by rotating the axes",
        lambda a, b, c: np.column_stack([[0, 0, 1], _r(2, a) @ [0, 1, 0],
                                         _r(2, a) @ _r(1, b) @ [1, 0, 0]]),
        RIGHT),
    Answer(ch02.check_rate_axes, "angular_velocity_jacobian",
        lambda a, b, c: euler.angular_velocity_jacobian([a, b, c], "ZYX"),
        MISTAKE, "angular_velocity_jacobian"),
    Answer(ch02.check_rate_axes, "fixed world axes",
        lambda a, b, c: np.eye(3)[:, [2, 1, 0]],
        MISTAKE, "fixed world axes"),
    Answer(ch02.check_rate_axes, "body coordinates",
        lambda a, b, c: (_r(2, a) @ _r(1, b) @ _r(0, c)).T @ rate_axes(a, b, c),
        MISTAKE, "body coordinates"),
    Answer(ch02.check_rate_axes, "fixed-axes reading",
        lambda a, b, c: np.column_stack([_r(0, c) @ _r(1, b) @ [0, 0, 1], _r(0, c) @ [0, 1, 0],
                                         [1, 0, 0]]),
        MISTAKE, "fixed-axes reading"),
    Answer(ch02.check_rate_axes, "transposed",
        lambda a, b, c: rate_axes(a, b, c).T,
        MISTAKE, "swapped"),
    Answer(ch02.check_rate_axes, "carried by all three",
        lambda a, b, c: np.column_stack(
            [_r(2, a) @ _r(1, b) @ _r(0, c) @ e for e in np.eye(3)[::-1]]),
        MISTAKE, "carried"),
    Answer(ch02.check_rate_axes, "columns in x, y, z order",
        lambda a, b, c: rate_axes(a, b, c)[:, ::-1],
        MISTAKE, "carried"),
    Answer(ch02.check_rate_axes, "a 3-vector", lambda a, b, c: [a, b, c], MISTAKE, "shape"),
    Answer(ch02.check_short_way, "right, plus two turns", short_way, RIGHT),
    Answer(ch02.check_short_way, "right, through atan2",
        lambda a0, a1, t: a0 + t * np.rad2deg(np.arctan2(np.sin(np.deg2rad(a1 - a0)),
                                                        np.cos(np.deg2rad(a1 - a0)))),
        RIGHT),
    Answer(ch02.check_short_way, "right, with complex numbers",
        lambda a0, a1, t: a0 + t * np.rad2deg(np.angle(np.exp(1j * np.deg2rad(a1 - a0)))),
        RIGHT),
    Answer(ch02.check_short_way, "right, by ifs",
        lambda a0, a1, t: a0 + t * next(d for d in (a1 - a0 - 360 * k for k in range(-3, 4))
                                        if -180 <= d < 180),
        RIGHT),
    Answer(ch02.check_short_way, "long way",
        lambda a0, a1, t: a0 + t * (a1 - a0),
        MISTAKE, "long way"),
    Answer(ch02.check_short_way, "from a1 to a0",
        lambda a0, a1, t: a1 + t * ((a0 - a1 + 180) % 360 - 180),
        MISTAKE, "a1 to a0"),
    Answer(ch02.check_short_way, "wrapped into [0, 360)",
        lambda a0, a1, t: a0 + t * ((a1 - a0) % 360),
        MISTAKE, "long way"),
    Answer(ch02.check_short_way, "radians",
        lambda a0, a1, t: a0 + t * ((a1 - a0 + np.pi) % (2 * np.pi) - np.pi),
        MISTAKE, "[−180°, 180°)"),
    Answer(ch02.check_short_way, "no return", lambda a0, a1, t: None, MISTAKE, "return"),
    Answer(ch02.check_short_way, "text", lambda a0, a1, t: "half", MISTAKE, "text"),
    Answer(ch02.check_zyx_angles, "near miss", near(zyx_angles), NEAR_MISS, "expected"),
    Answer(ch02.check_rate_axes, "near miss", near(rate_axes), NEAR_MISS, "expected"),
    Answer(ch02.check_short_way, "near miss", near(short_way), NEAR_MISS, "expected"),
    Answer(ch02.check_zyx_angles, "euler.from_matrix(r, \"ZYX\") * [1, -1, 1]",
        lambda r: euler.from_matrix(r, "ZYX") * [1, -1, 1],
        MISTAKE, own_hint=True),
]


def test_short_way_reports_a_missing_return_and_a_non_number():
    missing = ch02.check_short_way(lambda a0, a1, t: None)
    assert missing.status == "wrong" and "None" in missing.message  # not "expected 20, got nan"
    assert ch02.check_short_way(lambda a0, a1, t: "half").status == "wrong"


# ---- the explorer presets (qanim.figures.ch02) ---------------------------------------------------


def test_two_orders_explorer_passes_orders_and_angles_to_the_update():
    seen = {}

    def update(**values):
        seen.update(values)
        return {"gap": "ok"}

    left, right = PosedPlane(), PosedPlane()
    explorer = two_orders_explorer(update, left, right)
    assert seen == {"left_order": "XYZ", "right_order": "ZYX", "a": 30, "b": -45, "c": 60}
    explorer.controls["right_order"].value = "ZXZ"
    explorer.redraw()
    assert seen["right_order"] == "ZXZ" and set(explorer.controls["left_order"].options) == set(
        euler.ORDERS
    )


def test_plane_in_gimbal_returns_the_orientation_of_the_angles():
    gimbal = PlaneInGimbal()
    rng = np.random.default_rng(5)
    for order in ("XYZ", "ZXZ", "YZX"):
        angles = rng.uniform(-np.pi, np.pi, 3)
        q = gimbal.set_angles(angles, order)
        assert q.angle_to(Quaternion.from_euler(angles, order)) < 1e-12


def test_gimbal_explorer_opens_on_the_order_and_angles_it_is_given():
    seen = {}

    def update(**values):
        seen.update(values)
        return {"numbers": "ok"}

    explorer = gimbal_explorer(update, PlaneInGimbal(), (-20, 70, 30),
                                           order="ZYX")
    assert seen == {"order": "ZYX", "a": -20, "b": 70, "c": 30}
    assert set(explorer.controls["order"].options) == set(euler.ORDERS)


def test_arm_explorer_sliders_stop_at_the_limits():
    low, high = np.array([-90.0, -60.0, -80.0]), np.array([90.0, 80.0, 80.0])
    calls = []
    explorer = arm_explorer(
        lambda **v: calls.append(v), LimitedArm(), low, high, (0.0, 150.0)
    )
    sliders = explorer.controls
    assert [(sliders[n].min, sliders[n].max) for n in ("swing", "lift", "twist")] == list(
        zip(low, high)
    )
    sliders["lift"].value = 170  # beyond the limit: the slider holds it
    assert sliders["lift"].value == 80 and (sliders["elbow"].min, sliders["elbow"].max) == (0, 150)
    assert calls and set(calls[0]) == {"swing", "lift", "twist", "elbow"}
