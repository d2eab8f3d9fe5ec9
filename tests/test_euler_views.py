"""Chapters 02–03's scene presets: the controls they promise, limits that hold, poses that match
(the gimbal's ``_plane``, read once: the pose drawn is what the test is about)."""

from __future__ import annotations

import numpy as np

from qanim import Quaternion, euler
from qanim.viz import euler_views


def test_two_orders_explorer_passes_orders_and_angles_to_the_update():
    seen = {}

    def update(**values):
        seen.update(values)
        return {"gap": "ok"}

    left, right = euler_views.PosedPlane(), euler_views.PosedPlane()
    explorer = euler_views.two_orders_explorer(update, left, right)
    assert seen == {"left_order": "XYZ", "right_order": "ZYX", "a": 30, "b": -45, "c": 60}
    explorer.controls["right_order"].value = "ZXZ"
    explorer.redraw()
    assert seen["right_order"] == "ZXZ" and set(explorer.controls["left_order"].options) == set(
        euler.ORDERS
    )


def test_plane_in_gimbal_returns_the_orientation_of_the_angles():
    gimbal = euler_views.PlaneInGimbal()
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

    explorer = euler_views.gimbal_explorer(update, euler_views.PlaneInGimbal(), (-20, 70, 30),
                                           order="ZYX")
    assert seen == {"order": "ZYX", "a": -20, "b": 70, "c": 30}
    assert set(explorer.controls["order"].options) == set(euler.ORDERS)


def test_the_locked_gimbal_figure_is_the_slides_fixed_axes_pose():
    """The figure "gimbal-lock" draws the slide's XYZ(30°, 90°, −20°) about fixed axes, which
    the rings read as ZYX (−20°, 90°, 30°)."""
    from scipy.spatial.transform import Rotation

    from qanim.figures.ch03 import gimbal_at_lock

    slide = Rotation.from_euler("xyz", [30, 90, -20], degrees=True).as_matrix()
    gimbal = gimbal_at_lock()
    plane_pose = np.array(gimbal._plane.actors[0].user_matrix)[:3, :3]  # the plane as drawn
    assert np.allclose(plane_pose, slide)
    assert "XYZ(30°, 90°, −20°)" in gimbal.scene.title and "rings ZYX" in gimbal.scene.title


def test_arm_explorer_sliders_stop_at_the_limits():
    low, high = np.array([-90.0, -60.0, -80.0]), np.array([90.0, 80.0, 80.0])
    calls = []
    explorer = euler_views.arm_explorer(
        lambda **v: calls.append(v), euler_views.LimitedArm(), low, high, (0.0, 150.0)
    )
    sliders = explorer.controls
    assert [(sliders[n].min, sliders[n].max) for n in ("swing", "lift", "twist")] == list(
        zip(low, high)
    )
    sliders["lift"].value = 170  # beyond the limit: the slider holds it
    assert sliders["lift"].value == 80 and (sliders["elbow"].min, sliders["elbow"].max) == (0, 150)
    assert calls and set(calls[0]) == {"swing", "lift", "twist", "elbow"}
