"""What chapter 05 (rotating with quaternions) shows. Its lecture figures: the half angle of
``q p``, a rotation by ``q p q⁻¹``, and the double cover.
Its explorer presets: the half-angle planes, the double cover on S³, and the controls of its
composition and component explorers."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
from numpy.typing import ArrayLike

from qanim.book.registry import register
from qanim.figures.ch04 import TurnedPlane, turned_plane
from qanim.quaternion import Quaternion
from qanim.viz.explorer import FigureView, angle_slider
from qanim.viz.slider import Slider
from qanim.viz.theme import AXIS_COLORS

__all__ = [
    "AXES",
    "DoubleCoverFigure",
    "HalfAngleFigure",
    "component_controls",
    "double_cover",
    "double_cover_controls",
    "half_angle_planes",
    "order_controls",
]


AXES = {"x": [1, 0, 0], "y": [0, 1, 0], "z": [0, 0, 1], "(1,1,0)": [1, 1, 0]}
"""The axes offered by the composition explorer of chapter 05."""


_ARC_COLOR = "#7b3fa0"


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
                arrow.set_visible(bool(np.hypot(u, v) > 1e-9))  # no head where nothing is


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

Projection = Callable[[ArrayLike], np.ndarray]


@register(
    "half-angle-planes",
    5,
    "q p turns both the (1, k) plane and the x–y plane by θ/2; q p q⁻¹ turns only x–y, by θ.",
)
def half_angle_planes(angle: float = 90, elevation: float = 35) -> HalfAngleFigure:
    """``p``, ``q p`` and ``q p q⁻¹`` for ``q`` a turn by ``angle`` about z and ``p`` the unit
    vector at ``elevation`` above x (degrees)."""
    figure = HalfAngleFigure()
    q = Quaternion.from_axis_angle([0, 0, 1], angle, degrees=True)
    e = np.deg2rad(elevation)
    p = Quaternion(0, np.cos(e), 0, np.sin(e))
    figure.show(p, q * p, q * p * q.inverse())
    return figure


@register("rotation-by-q", 5, "p ↦ q p q⁻¹: the plane turned by 120° about a tilted axis.")
def rotation_by_q() -> TurnedPlane:
    """Chapter 05's rotation: 120° about the axis at azimuth 20°, elevation 35°."""
    return turned_plane(20, 35, 120)


@register(
    "double-cover", 5, "The double cover: q(θ) needs 720° to come back; R(θ) comes back at 360°."
)
def double_cover(
    theta: float = 300, tilt: float = 30, project: Projection | None = None
) -> DoubleCoverFigure:
    """The path of ``q(θ)``, θ = 0…720°, about the axis ``tilt`` degrees above x, projected
    from S³ by ``project`` (arrays ``(..., 4)`` to ``(..., 3)``; default: stereographic
    from ``j``, as in chapter 05), at ``theta`` (degrees), beside the graphs of ``w`` and of
    the rotation angle."""
    project = _from_j if project is None else project
    figure = DoubleCoverFigure()
    axis = np.array([np.cos(np.deg2rad(tilt)), 0, np.sin(np.deg2rad(tilt))])
    path = Quaternion.from_axis_angle(axis, np.deg2rad(np.arange(0, 721, 5)))
    landmarks = {"1": project([1.0, 0, 0, 0]), "−1": project([-1.0, 0, 0, 0])}
    figure.show(project(path.array), theta, landmarks)
    return figure


def _from_j(q: ArrayLike) -> np.ndarray:
    """Stereographic projection of S³ from ``j``: ``(w, x, z) / (1 − y)``."""
    w, x, y, z = np.moveaxis(np.asarray(q, float), -1, 0)
    return np.stack([w, x, z], axis=-1) / (1 - y)[..., None]
