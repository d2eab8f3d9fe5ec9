"""Lecture figures of chapter 06 (interpolation): lerp, nlerp and slerp compared, the short
and the long way, and squad against piecewise slerp on the spheres.

Each function takes the chapter's data (the chapter computes it where it teaches) and, when
called with no argument, computes the same data itself."""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from qanim import interpolate
from qanim.book.registry import register
from qanim.interpolate import SlerpSpline, SquadSpline, slerp
from qanim.quaternion import Quaternion
from qanim.viz import interpolation_views as views
from qanim.viz.scene import Scene

__all__ = ["norm_and_speed", "short_and_long_way", "splines_on_spheres"]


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
    plane = views.PlaneOnPath(
        "orange: short way   purple: long way",
        traces=[(views.NOSE, "#ff7f0e"), (views.NOSE, "#7b3fa0")],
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
    (:func:`~qanim.viz.interpolation_views.plot_on_spheres`); by default piecewise slerp and
    squad through chapter 06's five ZYX keys."""
    if curves is None or keys is None:
        angles = [[0, 0, 0], [40, 10, 60], [80, -30, 90], [60, -60, 170], [10, -20, 220]]
        keys = interpolate.sign_consistent(Quaternion.from_euler(angles, "ZYX", degrees=True))
        times = np.linspace(0, len(keys) - 1, 40 * (len(keys) - 1) + 1)
        curves = {
            "piecewise slerp": SlerpSpline(keys).evaluate(times),
            "squad": SquadSpline(keys).evaluate(times),
        }
    return views.plot_on_spheres(curves, keys)
