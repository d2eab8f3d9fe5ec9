"""Scene presets and figures for chapter 06 (interpolating rotations).

The chapter's cells keep the formula that drives a view (keys → interpolated path → pose);
the scenes, widgets and plots are built here, so that an explorer cell reads like the idea.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
from numpy.typing import ArrayLike

from qanim.quaternion import Quaternion
from qanim.viz.explorer import Explorer, TextView, angle_slider
from qanim.viz.scene import Scene, SceneView
from qanim.viz.slider import IntSlider

__all__ = [
    "FIN",
    "NOSE",
    "PlaneOnPath",
    "paths_explorer",
    "plot_on_spheres",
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
