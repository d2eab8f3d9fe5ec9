"""What chapter 06 (interpolation) shows. Its lecture figures: lerp, nlerp and slerp compared,
the short and the long way, and squad against piecewise slerp on the spheres.
Its explorer presets: a plane following rotation paths, with its time slider and explorers, and
the stereographic projection of S³.

Each figure takes the chapter's data (the chapter computes it where it teaches) and, when
called with no argument, computes the same data itself."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from qanim import interpolate
from qanim.book.registry import register
from qanim.interpolate import SlerpSpline, SquadSpline, slerp
from qanim.quaternion import Quaternion
from qanim.viz.explorer import Explorer, TextView, angle_slider
from qanim.viz.scene import Scene, SceneView
from qanim.viz.slider import IntSlider

__all__ = [
    "FIN",
    "NOSE",
    "PlaneOnPath",
    "norm_and_speed",
    "paths_explorer",
    "plot_on_spheres",
    "short_and_long_way",
    "splines_on_spheres",
    "stereographic",
    "time_slider",
    "two_keys_explorer",
]


Update = Callable[..., Mapping[str, Any] | None]


NOSE, FIN = (1.4, 0.0, 0.0), (0.0, 0.0, 1.4)
"""Body points whose paths the traces show: the nose (body x) and the fin tip (body z)."""


class PlaneOnPath:
    """An airplane with its body axes, and traces of body points along rotation paths.

    Parameters
    ----------
    title
        Scene title.
    traces
        ``(body point, colour)`` per trace; :meth:`draw` gives each trace its path.
    keys
        Number of small axes frames that mark key orientations (:meth:`show_keys`).
    window_size, capacity
        Image size; the most points a trace holds.
    """

    def __init__(
        self,
        title: str = "",
        traces: Sequence[tuple[ArrayLike, str]] = ((NOSE, "#7b3fa0"),),
        keys: int = 0,
        window_size: tuple[int, int] = (600, 400),
        capacity: int = 201,
    ) -> None:
        self.scene = Scene(window_size, title=title)
        self._bodies = (self.scene.add_airplane(), self.scene.add_body_axes())
        self._traces = [
            (np.asarray(tip, float), self.scene.add_trace(capacity, c)) for tip, c in traces
        ]
        self._keys = [self.scene.add_body_axes(0.7) for _ in range(keys)]

    def draw(self, *paths: Quaternion) -> None:
        """Trace i follows ``paths[i]`` (one path: every trace follows it)."""
        for k, (tip, trace) in enumerate(self._traces):
            trace.set_points(paths[k if len(paths) > 1 else 0].rotate(tip))

    def set_pose(self, q: Quaternion) -> None:
        """Turn the plane and its axes to the orientation ``q``."""
        for body in self._bodies:
            body.set_pose(q)

    def show_keys(self, *keys: Quaternion) -> None:
        """Pose the small key frames at ``keys``."""
        for frame, key in zip(self._keys, keys):
            frame.set_pose(key)

    def follow(self, path: Quaternion, index: int, keys: Sequence[Quaternion] = ()) -> None:
        """Draw ``path``, pose the plane at ``path[index]`` and the key frames at ``keys``."""
        self.draw(path)
        self.set_pose(path[index])
        self.show_keys(*keys)

    def view(self) -> SceneView:
        """An explorer view of this scene."""
        return SceneView(self.scene)


def time_slider(value: int = 0) -> tuple[IntSlider, widgets.Play]:
    """A ``t (%)`` slider from 0 to 100 and a play button driving it."""
    slider = IntSlider(value, 0, 100, description="t (%)")
    play = widgets.Play(value=value, min=0, max=100, step=2, interval=100, description="play")
    widgets.jslink((play, "value"), (slider, "value"))
    return slider, play


def paths_explorer(
    update: Update, planes: Mapping[str, PlaneOnPath], text: str = "where"
) -> Explorer:
    """Planes side by side on their paths, one ``t (%)`` slider: ``update(percent)`` poses
    them and returns the text of the view ``text``."""
    slider, play = time_slider()
    views = {name: plane.view() for name, plane in planes.items()} | {text: TextView()}
    return Explorer({"percent": slider}, update, views, extras=[play])


def two_keys_explorer(update: Update, plane: PlaneOnPath, methods: Sequence[str]) -> Explorer:
    """Two key orientations as ZYX Euler angles (degrees), a method menu and ``t``:
    ``update(method, a1, a2, a3, b1, b2, b3, percent)`` returns the text of ``"info"``."""
    slider, play = time_slider(30)
    controls = {
        "method": widgets.Dropdown(options=list(methods), value=methods[0], description="method"),
        "a1": angle_slider("key A: Z °", 0),
        "a2": angle_slider("key A: Y °", 0, -90, 90),
        "a3": angle_slider("key A: X °", 0),
        "b1": angle_slider("key B: Z °", 150),
        "b2": angle_slider("key B: Y °", 40, -90, 90),
        "b3": angle_slider("key B: X °", 120),
        "percent": slider,
    }
    return Explorer(controls, update, {"scene": plane.view(), "info": TextView()}, extras=[play])


def stereographic(q: Quaternion) -> np.ndarray:
    """Stereographic projection of S³ from ``−1`` into 3D: ``(x, y, z) / (1 + w)``."""
    return q.vector / (1.0 + q.w[..., np.newaxis])


def plot_on_spheres(curves: Mapping[str, Quaternion], keys: Quaternion) -> plt.Figure:
    """Left: the rotated x axis on S² along each curve. Right: the curves' quaternions,
    projected stereographically from S³. The keys are black dots."""
    fig = plt.figure(figsize=(10, 4.4))
    ax_s2 = fig.add_subplot(1, 2, 1, projection="3d")
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 30), np.linspace(0, np.pi, 15))
    sphere = np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)
    ax_s2.plot_wireframe(*sphere, color="0.85", lw=0.5)
    ax_s3 = fig.add_subplot(1, 2, 2, projection="3d")
    for k, (name, curve) in enumerate(curves.items()):
        ax_s2.plot(*curve.rotate([1, 0, 0]).T, color=f"C{k}", label=name)
        ax_s3.plot(*stereographic(curve).T, color=f"C{k}", label=name)
    ax_s2.scatter(*keys.rotate([1, 0, 0]).T, color="k")
    ax_s3.scatter(*stereographic(keys).T, color="k")
    ax_s2.set(title="rotated x axis on S²")
    ax_s3.set(title="the quaternions, projected from S³")
    for ax in (ax_s2, ax_s3):
        ax.set_box_aspect((1, 1, 1))
    ax_s2.legend(loc="upper left")
    return fig


def _three_paths() -> tuple[np.ndarray, dict[str, Quaternion], dict[str, np.ndarray]]:
    """Chapter 06's lerp, nlerp and slerp from the identity to 150° about z, and their
    angular speeds about z (degrees per unit t, at the midpoints of the samples)."""
    q0, q1 = Quaternion.identity(), Quaternion.from_axis_angle([0, 0, 1], 150, degrees=True)
    t = np.linspace(0, 1, 201)
    paths = {"lerp": interpolate.lerp(q0, q1, t), "nlerp": interpolate.nlerp(q0, q1, t),
             "slerp": slerp(q0, q1, t)}  # fmt: skip
    speed = {n: np.rad2deg(interpolate.angular_velocity(p, t)[:, 2]) for n, p in paths.items()}
    return t, paths, speed


@register(
    "norm-and-speed",
    6,
    "Between two keys 150° apart: lerp leaves the unit sphere, nlerp speeds up mid-way, "
    "slerp turns at a constant rate.",
)
def norm_and_speed(
    t: ArrayLike | None = None,
    paths: Mapping[str, Quaternion] | None = None,
    speed: Mapping[str, ArrayLike] | None = None,
) -> Figure:
    """Per path ``name: q(t)`` sampled at ``t``: its norm ``|q(t)|``, and ``speed[name]``
    (degrees per unit t, at the midpoints of ``t``)."""
    if t is None or paths is None or speed is None:
        t, paths, speed = _three_paths()
    t = np.asarray(t, float)
    fig, (ax_norm, ax_speed) = plt.subplots(1, 2, figsize=(10, 3.4), layout="constrained")
    for name, path in paths.items():
        ax_norm.plot(t, path.norm(), label=name)
        ax_speed.plot(0.5 * (t[1:] + t[:-1]), speed[name], label=name)
    ax_norm.set(xlabel="t", ylabel="|q(t)|", title="norm")
    ax_speed.set(xlabel="t", ylabel="degrees per unit t", title="angular speed (lerp's = nlerp's)")
    ax_speed.legend()
    return fig


@register(
    "short-and-long-way",
    6,
    "q and −q are one rotation: slerp the short way (orange) or the long way (purple).",
)
def short_and_long_way(
    short_path: Quaternion | None = None,
    long_path: Quaternion | None = None,
    end: Quaternion | None = None,
) -> Scene:
    """The plane at ``end`` with its nose's path along ``short_path`` (orange) and
    ``long_path`` (purple); by default chapter 06's keys, XYZ (0°, 0°, 20°) to
    (40°, 30°, 140°)."""
    if short_path is None or long_path is None or end is None:
        start = Quaternion.from_euler([0, 0, 20], "XYZ", degrees=True)
        end = Quaternion.from_euler([40, 30, 140], "XYZ", degrees=True)
        t = np.linspace(0, 1, 201)
        short_path = slerp(start, end, t)
        long_path = slerp(start, -end if start.dot(end) > 0 else end, t, shortest=False)
    plane = PlaneOnPath(
        "orange: short way   purple: long way",
        traces=[(NOSE, "#ff7f0e"), (NOSE, "#7b3fa0")],
    )
    plane.draw(short_path, long_path)
    plane.set_pose(end)
    return plane.scene


@register(
    "splines-on-spheres",
    6,
    "Five keys joined by piecewise slerp and by squad: the rotated x axis on S², the "
    "quaternions projected from S³.",
)
def splines_on_spheres(
    curves: Mapping[str, Quaternion] | None = None, keys: Quaternion | None = None
) -> Figure:
    """The curves ``name: q(t)`` through ``keys`` on S² and S³
    (:func:`~plot_on_spheres`); by default piecewise slerp and
    squad through chapter 06's five ZYX keys."""
    if curves is None or keys is None:
        angles = [[0, 0, 0], [40, 10, 60], [80, -30, 90], [60, -60, 170], [10, -20, 220]]
        keys = interpolate.sign_consistent(Quaternion.from_euler(angles, "ZYX", degrees=True))
        times = np.linspace(0, len(keys) - 1, 40 * (len(keys) - 1) + 1)
        curves = {
            "piecewise slerp": SlerpSpline(keys).evaluate(times),
            "squad": SquadSpline(keys).evaluate(times),
        }
    return plot_on_spheres(curves, keys)
