"""Scene presets for chapters 02 (Euler angles) and 03 (gimbal lock).

The chapters' cells keep the formula that drives a view (angles → rotation → pose); the
scenes, widgets and their layout are built here, so that an explorer cell reads like the idea.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import ipywidgets as widgets
import numpy as np
from numpy.typing import ArrayLike

from qanim import euler
from qanim.quaternion import Quaternion
from qanim.viz.explorer import Explorer, TextView, angle_slider
from qanim.viz.readouts import degrees_text, number_text
from qanim.viz.scene import Scene, SceneView

__all__ = [
    "ANGLE_NAMES",
    "LOCKED_DET",
    "LimitedArm",
    "PlaneInGimbal",
    "PosedPlane",
    "arm_explorer",
    "gimbal_caption",
    "gimbal_explorer",
    "order_menu",
    "two_orders_explorer",
]

Update = Callable[..., Mapping[str, Any] | None]

ANGLE_NAMES = ("first", "second", "third")
"""The three angles, named as their sliders name them."""

LOCKED_DET = 1e-3
"""``|det J|`` below which the gimbal explorer says the rings are locked."""


def order_menu(description: str = "order", value: str = "XYZ") -> widgets.Dropdown:
    """A menu of the twelve Euler orders (six Tait–Bryan, six proper Euler)."""
    return widgets.Dropdown(options=euler.ORDERS, value=value, description=description)


def _three_angles(values: Sequence[float], middle_range: tuple[float, float]) -> dict:
    ranges = [(-180, 180), middle_range, (-180, 180)]
    return {
        key: angle_slider(f"{name} °", value, *limits)
        for key, name, value, limits in zip("abc", ANGLE_NAMES, values, ranges)
    }


def gimbal_caption(order: str, angles: Sequence[float], det: float) -> str:
    """The gimbal explorer's readout: ``order``, the angles (degrees) by their sliders' names,
    ``det J`` and whether the rings are locked (``|det J| < LOCKED_DET``), and where this
    order locks: a Tait–Bryan order at second = ±90°, a proper Euler order at 0° and 180°
    (chapter 03)."""
    named = ", ".join(f"{name} {degrees_text(v)}" for name, v in zip(ANGLE_NAMES, angles))
    if abs(det) < LOCKED_DET:
        status = "<b style='color:#b3261e'>gimbal lock</b>"
    else:
        status = "three independent axes"
    proper = order[0] == order[2]
    family, lock = ("proper Euler", "0° or 180°") if proper else ("Tait–Bryan", "±90°")
    return (
        f"{order}, {named}: det J = {number_text(det, 3, signed=True)} — {status} "
        f"(a {family} order locks at second = {lock})"
    )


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
