"""View presets of chapters 04 and 05: a turned plane, the half angle, the double cover.

The chapters keep the formula that drives each view in the cell; this module builds the
scenes, figures and controls around it, so a cell reads like the idea it teaches.

* :class:`TurnedPlane` — an airplane, its body axes and the rotation arc, turned by one ``q``.
* :class:`HalfAngleFigure` — ``q p`` against ``q p q⁻¹`` in the two planes that ``q`` turns.
* :class:`DoubleCoverFigure` — a rotation path on S³ (stereographically projected) against
  the rotation angle it gives, for two full turns.
* ``*_controls`` — the sliders and menus of those explorers.
"""

from __future__ import annotations

from collections.abc import Sequence

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
from numpy.typing import ArrayLike

from qanim.quaternion import Quaternion
from qanim.viz.explorer import FigureView, angle_slider
from qanim.viz.scene import Scene, SceneView
from qanim.viz.slider import Slider
from qanim.viz.theme import AXIS_COLORS

__all__ = [
    "AXES",
    "DoubleCoverFigure",
    "HalfAngleFigure",
    "TurnedPlane",
    "axis_angle_controls",
    "axis_from",
    "component_controls",
    "double_cover_controls",
    "order_controls",
]

AXES = {"x": [1, 0, 0], "y": [0, 1, 0], "z": [0, 0, 1], "(1,1,0)": [1, 1, 0]}
"""The axes offered by the composition explorer of chapter 05."""

_ARC_COLOR = "#7b3fa0"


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


def order_controls() -> dict[str, widgets.ValueWidget]:
    """Two rotations, each an axis from :data:`AXES` and an angle in [−360°, 360°]."""
    controls: dict[str, widgets.ValueWidget] = {}
    for k, (axis, angle) in enumerate([("x", 90.0), ("z", 90.0)], start=1):
        controls[f"angle{k}"] = angle_slider(f"q{k} angle °", angle, -360, 360)
        controls[f"axis{k}"] = widgets.Dropdown(
            options=list(AXES), value=axis, description=f"q{k} axis"
        )
    return controls


def component_controls(values: Sequence[float]) -> dict[str, Slider]:
    """Sliders for the four components ``w, x, y, z`` of a quaternion, in [−2, 2]."""
    return {
        name: Slider(v, -2, 2, 0.05, name)
        for name, v in zip("wxyz", values)
    }


class HalfAngleFigure:
    """``p``, ``q p`` and ``q p q⁻¹`` for ``q`` about z: the plane of 1 and k, and the x–y plane.

    Left multiplication by ``q = (cos θ/2, sin θ/2 k)`` turns *both* planes by θ/2, so ``q p``
    gets a scalar part; the sandwich turns the x–y plane by θ and the (1, k) plane back.
    """

    _STYLE = (("#9aa0a6", "p", 0.025), ("#d62728", "q p", 0.018), ("#1f77b4", "q p q⁻¹", 0.018))

    def __init__(self) -> None:
        self.figure, self.panels = plt.subplots(1, 2, figsize=(7.4, 3.6), constrained_layout=True)
        plt.close(self.figure)  # shown through the explorer's view, not by the backend
        titles = ("the plane of 1 and k:  (w, z)", "the x–y plane (perpendicular to k)")
        for ax, title, labels in zip(self.panels, titles, [("w", "z"), ("x", "y")]):
            circle = np.linspace(0, 2 * np.pi, 200)
            ax.plot(np.cos(circle), np.sin(circle), color="#dddddd", lw=1)
            ax.axhline(0, color="#eeeeee", lw=1)
            ax.axvline(0, color="#eeeeee", lw=1)
            ax.set(xlim=(-1.15, 1.15), ylim=(-1.15, 1.15), aspect="equal", title=title)
            ax.set_xlabel(labels[0])
            ax.set_ylabel(labels[1])
        self._arrows = [
            [ax.arrow(0, 0, 1, 0, color=color, width=width, length_includes_head=True, snap=False)
             for ax in self.panels]  # (snapped, an arrow along an axis looks hollow)
            for color, _, width in self._STYLE
        ]
        handles = [plt.Line2D([], [], color=color, lw=3) for color, _, _ in self._STYLE]
        legend = self.panels[1].legend(handles, [n for _, n, _ in self._STYLE], loc="lower left")
        moving = [arrow for pair in self._arrows for arrow in pair]
        self.view = FigureView(self.figure, animated=[*moving, legend])  # the legend on top

    def show(self, p: Quaternion, qp: Quaternion, qpq: Quaternion) -> None:
        """Draw the three quaternions' components in both planes (the arrows move in place)."""
        for arrows, value in zip(self._arrows, (p, qp, qpq)):
            w, x, y, z = value.array
            for arrow, (u, v) in zip(arrows, [(w, z), (x, y)]):
                arrow.set_data(dx=u, dy=v)


def double_cover_controls(step: float = 5.0) -> tuple[dict[str, widgets.ValueWidget], widgets.Box]:
    """A θ slider over two full turns, its play row and an axis tilt slider.

    Play moves θ from the kernel (:class:`qanim.viz.player.Playback`, about 8 steps a second
    at 1×), so the slider and the figure and readout it drives change together: driven by
    ``ipywidgets.Play`` through a frontend link, the slider moved in the page first and the
    readout came a kernel round trip later (a step behind during play).
    """
    from qanim.viz.player import Playback  # (the player module loads the key-frame code)

    theta = angle_slider("θ °", 0, 0, 720, step=step)
    playback = Playback(theta, fps=8)
    tilt = angle_slider("axis tilt from x toward z °", 60, 0, 90)
    return {"theta": theta, "tilt": tilt}, playback.widget


class DoubleCoverFigure:
    """Left: a path on S³ in stereographic projection, the current point on it. Right: the
    scalar part ``w`` of ``q(θ)`` and the angle of the rotation it gives, against θ.
    """

    def __init__(self) -> None:
        self.figure = plt.figure(figsize=(8.4, 3.8), constrained_layout=True)
        plt.close(self.figure)
        self.space = self.figure.add_subplot(1, 2, 1, projection="3d")
        self.graph = self.figure.add_subplot(1, 2, 2)
        self.space.set(xlim=(-1.1, 1.1), ylim=(-1.1, 1.1), zlim=(-1.1, 1.1))
        self.space.set_box_aspect((1, 1, 1))
        self.space.set_title("q(θ) on S³, stereographic projection", fontsize=10)
        for k, color in enumerate(AXIS_COLORS):
            end = np.eye(3)[k] * 1.1
            self.space.plot(*np.c_[-end, end], color=color, lw=0.6, alpha=0.5)
        self.path = self.space.plot([], [], [], color="#bbbbbb", lw=1.5)[0]
        self.done = self.space.plot([], [], [], color=_ARC_COLOR, lw=3)[0]
        self.point = self.space.plot([], [], [], "o", color="#d62728", ms=8)[0]
        self.labels: list = []
        thetas = np.linspace(0, 720, 361)
        self.graph.plot(thetas, np.cos(np.deg2rad(thetas) / 2), color=_ARC_COLOR, label="w of q(θ)")
        angle = np.rad2deg(Quaternion.from_axis_angle([0, 0, 1], np.deg2rad(thetas)).angle())
        self.graph.plot(thetas, angle / 180, color="#2ca02c", label="angle of R(θ) / 180°")
        self.graph.axhline(0, color="#eeeeee", lw=1)
        self.cursor = self.graph.axvline(0, color="#d62728", lw=1.5)
        self.graph.set(xlabel="θ (degrees)", xticks=range(0, 721, 180), ylim=(-1.1, 1.1))
        self.graph.legend(loc="lower left", fontsize=8)
        self._moving = [self.path, self.done, self.point, self.cursor]
        self.view = FigureView(self.figure, animated=self._moving)

    def show(self, path: np.ndarray, theta: float, landmarks: dict[str, np.ndarray]) -> None:
        """``path``: projected points ``(n, 3)`` for θ = 0…720° evenly; ``theta``: the current
        θ in degrees; ``landmarks``: labelled projected points (e.g. of ``1`` and ``−1``)."""
        path = np.asarray(path, float)
        now = round(theta / 720 * (len(path) - 1))
        self.path.set_data_3d(*path.T)
        self.done.set_data_3d(*path[: now + 1].T)
        self.point.set_data_3d(*path[now : now + 1].T)
        if [label.get_text() for label in self.labels] == [f" {name}" for name in landmarks]:
            for label, point in zip(self.labels, landmarks.values()):
                label.set_position_3d(point)
        else:
            for label in self.labels:
                label.remove()
            self.labels = [
                self.space.text(*point, f" {name}", fontsize=10)
                for name, point in landmarks.items()
            ]
            self.view.animate([*self._moving, *self.labels])
        self.cursor.set_xdata([theta, theta])
