"""What chapter 04 (quaternion algebra) shows. Its lecture figures: a rotation by a unit
quaternion, a strip of turns with their quaternions, and the half angle in
``q = (cos θ/2, sin θ/2 r)``.
Its explorer presets: the turned plane (also chapter 05's) and its axis-and-angle sliders."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from qanim._kernels import unit_vector
from qanim.book.registry import register
from qanim.quaternion import Quaternion
from qanim.viz.body_plot import BodyPlot
from qanim.viz.explorer import angle_slider
from qanim.viz.readouts import degrees_text, number_text
from qanim.viz.scene import Scene, SceneView
from qanim.viz.slider import Slider

__all__ = [
    "TurnedPlane",
    "axis_angle_controls",
    "axis_from",
    "half_angle_components",
    "quaternion_rotation_strip",
    "turned_plane",
]


def axis_from(azimuth: float, elevation: float) -> np.ndarray:
    """The unit axis with ``azimuth`` in the x–y plane and ``elevation`` above it (degrees)."""
    az, el = np.deg2rad(azimuth), np.deg2rad(elevation)
    return np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])


class TurnedPlane:
    """An airplane with body axes (and a rotation arc): the 3D view of one rotation ``q``.

    ``view`` is the explorer view (a :class:`~qanim.viz.scene.SceneView`).
    """

    def __init__(
        self, title: str = "rotation by q", size: tuple[int, int] = (600, 400), arc: bool = True
    ) -> None:
        self.scene = Scene(size, title=title)
        self.plane = self.scene.add_airplane()
        self.axes = self.scene.add_body_axes()
        self.arc = self.scene.add_rotation_arc() if arc else None
        self.view = SceneView(self.scene)

    def show(self, q: Quaternion, axis: ArrayLike | None = None, angle: float = 0.0) -> None:
        """Turn the plane by ``q``; draw the arc of ``angle`` (radians) about ``axis``."""
        self.plane.set_pose(q)
        self.axes.set_pose(q)
        if self.arc is not None and axis is not None:
            self.arc.set_rotation(axis, angle)


def axis_angle_controls(
    azimuth: float, elevation: float, angle: float
) -> dict[str, Slider]:
    """Sliders for an axis (azimuth, elevation) and an angle in [−360°, 360°]."""
    return {
        "azimuth": angle_slider("axis azimuth °", azimuth),
        "elevation": angle_slider("axis elevation °", elevation, -90, 90),
        "angle": angle_slider("angle θ °", angle, -360, 360),
    }


@register("axis-angle-turn", 4, "The rotation by q = (cos θ/2, sin θ/2 r): axis r and angle θ.")
def turned_plane(
    azimuth: float = 30, elevation: float = 40, angle: float = 90, title: str = "rotation by q"
) -> TurnedPlane:
    """The plane turned by ``angle`` about the axis at ``azimuth``, ``elevation`` (degrees),
    with the axis and the arc of the angle drawn."""
    plane = TurnedPlane(title)
    axis = axis_from(azimuth, elevation)
    plane.show(Quaternion.from_axis_angle(axis, angle, degrees=True), axis, np.deg2rad(angle))
    return plane


@register(
    "quaternion-rotation",
    4,
    "The paper plane turned about (1, 1, 1)/√3 by 0°, 60°, 120° and 180°, with each quaternion.",
)
def quaternion_rotation_strip(
    axis: ArrayLike = (1.0, 1.0, 1.0), degrees: Sequence[float] = (0, 60, 120, 180)
) -> Figure:
    """A strip of the paper plane turned about ``axis``, with each quaternion written under it."""
    fig = plt.figure(figsize=(3.0 * len(degrees), 3.4), layout="constrained")
    unit = unit_vector(axis)
    for k, angle in enumerate(degrees):
        q = Quaternion.from_axis_angle(unit, angle, degrees=True)
        ax = fig.add_subplot(1, len(degrees), k + 1, projection="3d")
        plot = BodyPlot(ax, title=f"θ = {degrees_text(angle)}")
        plot.set_rotation(q, axis=unit)
        plot.ax.text2D(
            0.5,
            0.02,
            f"q = ({', '.join(number_text(c, 3) for c in q.array)})",
            transform=plot.ax.transAxes,
            ha="center",
            fontsize="small",
        )
    r = ", ".join(number_text(c, 2) for c in unit)
    fig.suptitle(f"q = (cos θ/2, sin θ/2 · r),  r = ({r})")
    return fig


@register(
    "half-angle-components",
    4,
    "q = (cos θ/2, sin θ/2 r) over two full turns: q comes back to itself only after 720°.",
)
def half_angle_components(degrees: ArrayLike | None = None) -> Figure:
    """The scalar part ``cos θ/2`` and the length of the vector part ``sin θ/2`` of the unit
    quaternion of a turn by θ, for θ from 0° to 720° (or ``degrees``)."""
    theta = np.linspace(0, 720, 361) if degrees is None else np.asarray(degrees, float)
    q = Quaternion.from_axis_angle([0, 0, 1], theta, degrees=True)
    fig, ax = plt.subplots(figsize=(7, 3), layout="constrained")
    ax.plot(theta, q.w, label="w = cos θ/2")
    ax.plot(theta, q.z, label="z = sin θ/2 (axis z)")
    ax.axhline(0, color="0.85", lw=1)
    ax.set(xlabel="θ (degrees)", xticks=range(0, 721, 180), ylim=(-1.1, 1.1))
    ax.legend(loc="lower left")
    return fig
