"""What chapter 02 (Euler angles) shows. Its lecture figures: what one, two and three rotations
reach, a plane in its gimbal, and the detour of an Euler-angle path.
Its explorer presets: one set of angles in two orders, the gimbal (also chapter 03's), and an
arm within its joint limits."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from qanim import euler
from qanim.book.registry import register
from qanim.quaternion import Quaternion
from qanim.viz.explorer import Explorer, TextView, angle_slider
from qanim.viz.scene import Body, Scene, SceneView

__all__ = [
    "ANGLE_NAMES",
    "LimitedArm",
    "PlaneInGimbal",
    "PosedPlane",
    "arm_explorer",
    "euler_path_detour",
    "gimbal_explorer",
    "joint_reach",
    "order_menu",
    "plane_in_gimbal",
    "two_orders_explorer",
]


Update = Callable[..., Mapping[str, Any] | None]


ANGLE_NAMES = ("first", "second", "third")
"""The three angles, named as their sliders name them."""


def order_menu(description: str = "order", value: str = "XYZ") -> widgets.Dropdown:
    """A menu of the twelve Euler orders (six Tait–Bryan, six proper Euler)."""
    return widgets.Dropdown(options=euler.ORDERS, value=value, description=description)


def _three_angles(values: Sequence[float], middle_range: tuple[float, float]) -> dict:
    ranges = [(-180, 180), middle_range, (-180, 180)]
    return {
        key: angle_slider(f"{name} °", value, *limits)
        for key, name, value, limits in zip("abc", ANGLE_NAMES, values, ranges)
    }


class PosedPlane:
    """A scene with an airplane and its body axes, posed together by :meth:`set_pose`."""

    def __init__(self, window_size: tuple[int, int] = (420, 340), title: str = "") -> None:
        self.scene = Scene(window_size, title=title)
        self._bodies = (self.scene.add_airplane(), self.scene.add_body_axes())

    def set_pose(self, q: Quaternion) -> None:
        """Turn the plane and its axes to the orientation ``q``."""
        for body in self._bodies:
            body.set_pose(q)


def two_orders_explorer(update: Update, left: PosedPlane, right: PosedPlane) -> Explorer:
    """Chapter 02: one set of angles, two orders. ``update(left_order, right_order, a, b, c)``
    (degrees) poses both planes and returns the text of the view ``"gap"``."""
    controls = {
        "left_order": order_menu("left", "XYZ"),
        "right_order": order_menu("right", "ZYX"),
        **_three_angles((30, -45, 60), (-90, 90)),
    }
    views = {"left": SceneView(left.scene), "right": SceneView(right.scene), "gap": TextView()}
    return Explorer(controls, update, views)


class PlaneInGimbal:
    """Three gimbal rings carrying an airplane (chapters 02 and 03)."""

    def __init__(self, title: str = "gimbal") -> None:
        self.scene = Scene(title=title)
        self._gimbal = self.scene.add_gimbal("XYZ")
        self._plane = self.scene.add_airplane(0.8)

    @property
    def plane(self) -> Body:
        """The airplane the rings carry: its actors' pose is the orientation drawn."""
        return self._plane

    def set_angles(self, angles: ArrayLike, order: str) -> Quaternion:
        """Turn the rings to intrinsic Euler angles (radians); return the plane's orientation."""
        q = self._gimbal.set_angles(angles, order)
        self._plane.set_pose(q)
        return q


def gimbal_explorer(
    update: Update,
    gimbal: PlaneInGimbal,
    angles: Sequence[float] = (20, 30, -40),
    order: str = "XYZ",
) -> Explorer:
    """An order menu (opening on ``order``) and three angle sliders (degrees) driving
    ``update(order, a, b, c)``, which turns ``gimbal`` and returns the text of the view
    ``"numbers"``."""
    controls = {"order": order_menu(value=order), **_three_angles(angles, (-180, 180))}
    return Explorer(controls, update, {"gimbal": SceneView(gimbal.scene), "numbers": TextView()})


class LimitedArm:
    """Chapter 02's arm: shoulder → elbow → wrist → fingertip, drawn as bones."""

    def __init__(self) -> None:
        self.scene = Scene(title="an arm within its joint limits", extent=0.8)
        self._bones = self.scene.add_bones([-1, 0, 1, 2])

    def set_positions(self, positions: ArrayLike) -> None:
        """Place the four joints ``(4, 3)``."""
        self._bones.set_positions(positions)


def arm_explorer(
    update: Update,
    arm: LimitedArm,
    low: Sequence[float],
    high: Sequence[float],
    elbow: tuple[float, float],
) -> Explorer:
    """Sliders that stop at the limits: shoulder ZYX angles in ``[low, high]`` and the elbow in
    ``elbow`` (degrees) drive ``update(swing, lift, twist, elbow)``."""
    names = ("swing", "lift", "twist")
    labels = ("shoulder swing °", "shoulder lift °", "upper-arm twist °")
    start = np.clip([20.0, -30.0, 0.0], low, high)
    controls = {
        name: angle_slider(label, value, lo, hi)
        for name, label, value, lo, hi in zip(names, labels, start, low, high)
    }
    controls["elbow"] = angle_slider("elbow °", 40, *elbow)
    return Explorer(controls, update, {"arm": SceneView(arm.scene), "angles": TextView()})


def _default_poses() -> dict[str, np.ndarray]:
    """Chapter 02's sweeps: a knee (about y), a wrist (z then y), a shoulder (z, y, x)."""
    side, up_down = np.linspace(-30, 30, 5), np.linspace(-60, 60, 5)
    knee = np.c_[np.zeros(30), np.linspace(0, 140, 30), np.zeros(30)]
    wrist = np.array([[a, b, 0] for a in side for b in up_down])
    shoulder = np.array([[a, b, c] for a in side for b in up_down for c in (-60, 0, 60)])
    return {
        f"{name}: {dof} DOF": euler.to_matrix(angles, "ZYX", degrees=True)
        for name, dof, angles in (("knee", 1, knee), ("wrist", 2, wrist), ("shoulder", 3, shoulder))
    }


@register("joint-reach", 2, "Where a bone can point with one, two and three joint rotations.")
def joint_reach(
    poses: Mapping[str, ArrayLike] | None = None,
    bone: ArrayLike = (1.0, 0, 0),
    up: ArrayLike = (0, 0, 0.25),
) -> Figure:
    """Per joint ``name: matrices (n, 3, 3)``: the bone's tips ``R @ bone`` as dots, one bone,
    and for the last joint the bone's ``up`` marker, which shows the twist."""
    poses = _default_poses() if poses is None else poses
    bone, up = np.asarray(bone, float), np.asarray(up, float)
    fig = plt.figure(figsize=(11, 3.6))
    for n, (name, rotations) in enumerate(poses.items()):
        rotations = np.asarray(rotations, float)
        ax = fig.add_subplot(1, len(poses), n + 1, projection="3d")
        ax.scatter(*(rotations @ bone).T, s=8, color="C0")
        if n == len(poses) - 1:
            for R in rotations:
                ax.plot(*np.c_[R @ bone, R @ (bone + up)], color="C3", lw=0.8)
        ax.plot(*np.c_[np.zeros(3), rotations[len(rotations) // 2] @ bone], color="k", lw=3)
        ax.plot([0], [0], [0], "ko")
        limits = (-1.1, 1.1)
        ax.set(title=name, xlim=limits, ylim=limits, zlim=limits, xlabel="x", ylabel="y")
        ax.set_zlabel("z")
        ax.set_box_aspect((1, 1, 1))
    return fig


@register("gimbal", 2, "Euler angles as a gimbal: three nested rings carrying the plane.")
def plane_in_gimbal(
    angles: ArrayLike = (20, 30, -40),
    order: str = "XYZ",
    title: str = "Euler angles and their gimbal",
) -> PlaneInGimbal:
    """The plane in its gimbal, turned to intrinsic Euler ``angles`` (degrees) in ``order``."""
    gimbal = PlaneInGimbal(title)
    gimbal.set_angles(np.deg2rad(angles), order)
    return gimbal


def _default_paths() -> tuple[Quaternion, Quaternion]:
    """Chapter 02's Euler-angle path and the shortest path between the same two poses."""
    t = np.linspace(0, 1, 101)[:, None]
    start, end = np.deg2rad([10, 20, 30]), np.deg2rad([160, 60, -150])
    q0, q1 = Quaternion.from_euler(start, "XYZ"), Quaternion.from_euler(end, "XYZ")
    return Quaternion.from_euler((1 - t) * start + t * end, "XYZ"), q0 * (q0.inverse() * q1) ** t[
        :, 0
    ]


@register(
    "euler-path-detour",
    2,
    "Interpolating Euler angles tumbles: its path (purple) against the shortest one (orange).",
)
def euler_path_detour(
    euler_path: Quaternion | None = None, shortest: Quaternion | None = None
) -> Scene:
    """The plane at the end of both paths, with the traces of its nose and its fin tip."""
    if euler_path is None or shortest is None:
        euler_path, shortest = _default_paths()
    scene = Scene(title="purple: Euler-angle path   orange: shortest path")
    plane, axes = scene.add_airplane(), scene.add_body_axes()
    for path, color in [(euler_path, "#7b3fa0"), (shortest, "#ff7f0e")]:
        for tip in ([1.4, 0, 0], [0, 0, 1.4]):
            scene.add_trace(len(path), color).set_points(path.rotate(tip))
    plane.set_pose(shortest[-1])
    axes.set_pose(shortest[-1])
    return scene
