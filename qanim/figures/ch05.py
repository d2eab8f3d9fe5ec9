"""Lecture figures of chapter 05 (rotating with quaternions): the half angle of ``q p``, a
rotation by ``q p q⁻¹``, and the double cover."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from qanim.book.registry import register
from qanim.figures.ch04 import turned_plane
from qanim.quaternion import Quaternion
from qanim.viz.quaternion_views import DoubleCoverFigure, HalfAngleFigure, TurnedPlane

__all__ = ["double_cover", "half_angle_planes"]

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
