"""What chapter 01 (articulated figures) shows. Its lecture figures: joint angles over time,
keyed channels, and a motion-capture clip."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from qanim import channels, data
from qanim.book.registry import register
from qanim.figures.curves import plot_curves
from qanim.quaternion import Quaternion
from qanim.viz.scene import Scene

__all__ = ["joint_angle_curves", "keyed_channels", "skeleton_frames"]

_T = np.linspace(0, 2, 201)
_ANGLES = {"shoulder (°)": 30 * np.sin(np.pi * _T), "elbow (°)": 60 + 40 * np.sin(2 * np.pi * _T)}
_KEYS = {
    "elbow": (np.array([0.0, 0.6, 1.3, 2.0]), np.array([20.0, 110.0, 40.0, 90.0])),
    "shoulder": (np.array([0.0, 1.0, 2.0]), np.array([-20.0, 35.0, 0.0])),
}


@register("joint-angle-curves", 1, "Joint angles as functions of time: a shoulder and an elbow.")
def joint_angle_curves(t: ArrayLike = _T, angles: Mapping[str, ArrayLike] = _ANGLES) -> Figure:
    """One curve per joint: ``angles[label]`` (degrees) against the times ``t`` (seconds)."""
    fig, ax = plt.subplots(figsize=(7, 3), layout="constrained")
    plot_curves(ax, t, angles, "time (s)", "angle (degrees)")
    return fig


@register(
    "keyed-channels", 1, "Key frames in-betweened by straight lines and by a Catmull–Rom spline."
)
def keyed_channels(
    t: ArrayLike = _T, keys: Mapping[str, tuple[ArrayLike, ArrayLike]] = _KEYS
) -> Figure:
    """Per channel ``name: (times, values)``: the linear and the Catmull–Rom in-between over
    ``t``, and the keys as dots (:mod:`qanim.channels`)."""
    fig, ax = plt.subplots(figsize=(7, 3), layout="constrained")
    for name, (times, values) in keys.items():
        ax.plot(t, channels.LinearSpline(values, times).evaluate(t), ":", label=f"{name}, linear")
        ax.plot(
            t, channels.CatmullRomSpline(values, times).evaluate(t), label=f"{name}, Catmull–Rom"
        )
        ax.plot(times, values, "ko")
    ax.set(xlabel="time (s)", ylabel="angle (degrees)")
    ax.legend(fontsize="small")
    return fig


def _cmu_positions() -> np.ndarray:
    """CMU 01_01's joint positions, z up, centred over the origin in x and y."""
    clip = data.cmu_01_01()
    positions = Quaternion.from_axis_angle([1, 0, 0], np.pi / 2).rotate(clip.world_positions())
    return positions - [positions[..., 0].mean(), positions[..., 1].mean(), 0]


@register("mocap-frames", 1, "Motion capture: CMU 01_01 drawn at 0, 4 and 7.97 seconds.")
def skeleton_frames(
    positions: ArrayLike | None = None,
    parents: Sequence[int] | None = None,
    frames: Sequence[int] = (0, 120, 239),
    title: str | None = None,
) -> Scene:
    """A 3D scene of a skeleton (``parents``) at several ``frames`` of ``positions``
    ``(F, J, 3)`` (default: the CMU clip of chapter 01, z up); the title (default) names the
    frames: their times in the CMU clip, else their numbers."""
    if positions is None:
        clip = data.cmu_01_01()
        positions, parents = _cmu_positions(), clip.skeleton.parents
        times = [f"{f * clip.frame_time:.2f}".rstrip("0").rstrip(".") for f in frames]
        default = f"CMU 01_01 at {_listed(times)} s"
    else:
        default = f"frames {_listed([str(f) for f in frames])}"
    positions = np.asarray(positions, float)
    extent = float(np.abs(positions[list(frames)]).max()) * 0.8
    scene = Scene(title=default if title is None else title, world_axes=False, extent=extent)
    for f in frames:
        scene.add_bones(parents).set_positions(positions[f])
    return scene


def _listed(items: Sequence[str]) -> str:
    """``a, b and c``."""
    return " and ".join([", ".join(items[:-1]), items[-1]] if len(items) > 1 else items)
