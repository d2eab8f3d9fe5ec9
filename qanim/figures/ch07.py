"""Lecture figures of chapter 07 (joint constraints): a shoulder held by its cone and twist
limits, the bone's directions before and after the cone clamp, and the twist angle."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from qanim.book.registry import register
from qanim.constraints import clamp_cone, twist_angle
from qanim.joints import ConeTwist, Joint
from qanim.quaternion import Quaternion
from qanim.viz.constraint_views import HeldShoulder

__all__ = ["cone_clamp_directions", "held_shoulder", "twist_angle_sweep"]

_BONE = np.array([1.0, 0, 0])


@register(
    "held-shoulder",
    7,
    "A cone-and-twist shoulder: the asked-for rotation (thin axes) and the one the joint allows.",
)
def held_shoulder(
    joint: ConeTwist | None = None,
    asked: tuple[float, float, float] = (30, 70, 60),
    title: str | None = None,
) -> HeldShoulder:
    """``joint`` (default: a 50° cone about x, twist within ±40°) asked for the swing
    direction, swing and twist ``asked`` (degrees), and what its limits allow; the title
    (default: the joint's limits, :func:`~qanim.viz.constraint_views.limits_title`) is
    followed by the legend of the drawings."""
    joint = Joint.cone(_BONE, 50, -40, 40, degrees=True) if joint is None else joint
    view = HeldShoulder(joint, title=title)
    rotation = joint.rotation(list(asked), degrees=True)
    view.show(rotation, joint.limit(rotation))
    return view


@register(
    "cone-clamp-directions",
    7,
    "Where 400 random rotations point the bone (grey), and where the 50° cone clamp moves them.",
)
def cone_clamp_directions(cone_degrees: float = 50, samples: int = 400) -> Figure:
    """The bone's tip ``q x`` for random rotations, before and after :func:`clamp_cone`."""
    q = Quaternion.random(samples, rng=np.random.default_rng(7))
    clamped = clamp_cone(q, _BONE, np.deg2rad(cone_degrees))
    fig = plt.figure(figsize=(6, 5), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    ax.scatter(*q.rotate(_BONE).T, s=6, color="0.7", label="asked")
    ax.scatter(*clamped.rotate(_BONE).T, s=8, color="#7b3fa0", label="after the clamp")
    ax.plot(*np.c_[np.zeros(3), 1.2 * _BONE], color="k", lw=2)
    ax.set(title=f"cone of {cone_degrees:g}° about the bone (x)", xlabel="x", ylabel="y")
    ax.set_box_aspect((1, 1, 1))
    ax.legend(loc="upper left")
    return fig


@register(
    "twist-angle-sweep", 7, "The twist angle of a turn about the bone, read back by atan2: ±180°."
)
def twist_angle_sweep() -> Figure:
    """:func:`twist_angle` of turns by θ about the bone, θ from −360° to 360°: θ wrapped."""
    theta = np.linspace(-360, 360, 721)
    turns = Quaternion.from_axis_angle(_BONE, theta, degrees=True)
    fig, ax = plt.subplots(figsize=(7, 3), layout="constrained")
    ax.plot(theta, np.rad2deg(twist_angle(turns, _BONE)), label="twist_angle")
    ax.plot(theta, theta, ":", color="0.6", label="θ")
    ax.set(xlabel="θ (degrees)", ylabel="degrees", xticks=range(-360, 361, 180), ylim=(-200, 200))
    ax.legend()
    return fig
