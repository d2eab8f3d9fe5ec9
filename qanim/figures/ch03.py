"""What chapter 03 (gimbal lock) shows. Its lecture figures: the distance maps that collapse at
the lock, the determinant of the rate Jacobian, and the gimbal at the lock.
Its explorer presets: the gimbal explorer's readout, which names the lock (the explorer is
chapter 02's)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from qanim.book.registry import register
from qanim.figures.ch02 import ANGLE_NAMES, PlaneInGimbal, plane_in_gimbal
from qanim.quaternion import Quaternion
from qanim.viz.readouts import degrees_text, number_text

__all__ = [
    "LOCKED_DET",
    "gimbal_caption",
    "jacobian_determinant",
    "lock_distance_maps",
]


LOCKED_DET = 1e-3
"""``|det J|`` below which the gimbal explorer says the rings are locked."""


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


def _default_maps() -> dict[int, np.ndarray]:
    """Chapter 03's maps: angle (degrees) from the slide's fixed-axes XYZ (θ, φ, σ),
    ``R = R_Z(σ) R_Y(φ) R_X(θ)``, to (0, φ, 0), for φ = 30° and 90°."""
    grid = np.deg2rad(np.linspace(-180, 180, 121))
    theta, sigma = np.meshgrid(grid, grid)
    maps = {}
    for phi in (30, 90):
        angles = np.stack([theta, np.full_like(theta, np.deg2rad(phi)), sigma], -1)
        q = Quaternion.from_euler(angles, "XYZ", intrinsic=False)
        centre = Quaternion.from_euler([0, np.deg2rad(phi), 0], "XYZ", intrinsic=False)
        maps[phi] = np.rad2deg(q.angle_to(centre))
    return maps


@register(
    "lock-distance-maps",
    3,
    "Away from the lock one angle triple gives the rotation; at φ = 90° a whole line σ − θ = "
    "const does (fixed axes).",
)
def lock_distance_maps(maps: Mapping[int, ArrayLike] | None = None) -> Figure:
    """Per middle angle φ (degrees), an image over θ, σ ∈ [−180°, 180°] of the angle to the
    rotation at θ = σ = 0."""
    maps = _default_maps() if maps is None else maps
    fig, axes = plt.subplots(1, len(maps), figsize=(10, 4.2), layout="constrained")
    for ax, (phi, distance) in zip(np.atleast_1d(axes), maps.items()):
        image = ax.imshow(distance, extent=[-180, 180, -180, 180], origin="lower", cmap="viridis")
        title = f"XYZ(θ, {degrees_text(phi)}, σ), fixed axes"
        ax.set(title=title, xlabel="θ (degrees)", ylabel="σ (degrees)")
    fig.colorbar(image, ax=axes, label="angle to the rotation at θ = σ = 0 (degrees)")
    return fig


def _default_sweep() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    phis = np.deg2rad(np.linspace(0, 89.5, 200))
    dets = np.abs(np.cos(phis))
    needed = np.sqrt(1 / np.cos(phis) ** 2 + np.tan(phis) ** 2)
    return phis, dets, needed


@register(
    "jacobian-determinant",
    3,
    "|det J| = cos φ falls to 0 at the lock, and the rates needed for one turn about X blow up.",
)
def jacobian_determinant(
    phis: ArrayLike | None = None, dets: ArrayLike | None = None, needed: ArrayLike | None = None
) -> Figure:
    """``|det J|`` and the (scaled) size of the angle rates for 1 rad/s about X, against the
    middle angle ``phis`` (radians)."""
    if phis is None or dets is None or needed is None:
        phis, dets, needed = _default_sweep()
    needed = np.asarray(needed, float)
    fig, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")
    ax.plot(np.rad2deg(phis), dets, label="|det J| = cos φ")
    ax.plot(
        np.rad2deg(phis), needed / needed.max(), label="angle rates for 1 rad/s about X (scaled)"
    )
    ax.set(xlabel="middle angle φ (degrees)", ylim=(0, 1.05))
    ax.legend()
    return fig


_SLIDE_LOCKED = (30, 90, -20)  # the slide's fixed-axes XYZ(θ, φ, σ), degrees


@register(
    "gimbal-lock",
    3,
    "Gimbal lock: with the middle ring at 90° the outer and inner rings turn about one axis.",
)
def gimbal_at_lock() -> PlaneInGimbal:
    """The gimbal of chapter 02 at the slide's fixed-axes ``XYZ(30°, 90°, −20°)``.

    ``R_Z(σ) R_Y(φ) R_X(θ)`` read with rotating axes is the order ZYX with angles (σ, φ, θ):
    the rings are ZYX, outer σ = −20°, middle φ = 90° (locked), inner θ = 30°.
    """
    theta, phi, sigma = _SLIDE_LOCKED
    slide = ", ".join(degrees_text(v) for v in _SLIDE_LOCKED)
    title = f"gimbal lock: the slide's XYZ({slide}), fixed axes = rings ZYX"
    return plane_in_gimbal((sigma, phi, theta), "ZYX", title=title)
