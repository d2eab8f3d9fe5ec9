"""What chapter 07 (joint constraints) shows. Its lecture figures: a shoulder held by its cone
and twist limits, the bone's directions before and after the cone clamp, and the twist angle.
Its explorer presets: the held shoulder and its cone explorer."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from qanim import constraints
from qanim.book.registry import register
from qanim.constraints import clamp_cone, twist_angle
from qanim.joints import ConeTwist, Joint, nearest_by_search
from qanim.quaternion import Quaternion
from qanim.viz.explorer import Explorer, SettledText, TextView, angle_slider
from qanim.viz.readouts import degrees_text
from qanim.viz.scene import Scene, SceneView

__all__ = [
    "LEGEND",
    "HeldShoulder",
    "cone_clamp_directions",
    "cone_explorer",
    "held_shoulder",
    "limits_title",
    "twist_angle_sweep",
]


LEGEND = "thin axes: asked; plane, thick axes: allowed"
"""Which drawing of a :class:`HeldShoulder` is which."""


def limits_title(joint: ConeTwist) -> str:
    """``joint``'s limits as the text writes them: ``cone 50°, twist ±40°`` (or a range
    ``twist −30° to 40°`` when it is not symmetric)."""
    low, high = np.rad2deg([joint.twist_low, joint.twist_high])
    if np.isclose(low, -high):
        twist = "±" + degrees_text(high)
    else:
        twist = f"{degrees_text(low)} to {degrees_text(high)}"
    return f"cone {degrees_text(np.rad2deg(joint.cone_angle))}, twist {twist}"


class HeldShoulder:
    """A cone+twist joint's cone, the asked-for rotation (thin axes) and the rotation the
    joint allows (a plane with thick axes), for a bone along the plane's nose; the title
    (default: the joint's limits) is followed by :data:`LEGEND`."""

    def __init__(self, joint: ConeTwist, title: str | None = None) -> None:
        self.joint = joint
        title = limits_title(joint) if title is None else title
        self.scene = Scene(title=f"{title}\n{LEGEND}" if title else LEGEND)
        self.scene.add_cone(joint.bone, joint.cone_angle, length=1.6)
        self._allowed = (self.scene.add_airplane(0.9), self.scene.add_body_axes(1.3))
        self._asked = self.scene.add_body_axes(0.8)

    def show(self, asked: Quaternion, allowed: Quaternion) -> dict[str, SettledText]:
        """Pose both, and return the readout: swing and twist of each, how far the allowed
        rotation is from the asked one and, once the sliders rest, the nearest allowed
        rotation's distance (a brute-force search, tens of milliseconds: too slow for every
        frame)."""
        self._asked.set_pose(asked)
        for body in self._allowed:
            body.set_pose(allowed)
        parts = [
            f"{name}: swing {_degrees(constraints.cone_angle(q, self.joint.bone))}, "
            f"twist {_degrees(constraints.twist_angle(q, self.joint.bone))}"
            for name, q in (("asked (thin axes)", asked), ("allowed (plane)", allowed))
        ]
        clamp = (
            " — ".join(parts) + "<br>"
            f"the clamp is {_degrees(asked.angle_to(allowed))} from the asked rotation; "
        )

        def settled() -> str:
            nearest = _degrees(asked.angle_to(nearest_by_search(self.joint, asked)))
            return f"{clamp}the nearest allowed rotation is {nearest} from it"

        moving = f"{clamp}the nearest allowed rotation is … from it"
        return {"numbers": SettledText(moving, settled)}


def _degrees(value: np.ndarray) -> str:
    return degrees_text(float(np.rad2deg(value)))


def cone_explorer(update: Callable[..., Mapping[str, Any] | None], view: HeldShoulder) -> Explorer:
    """Sliders ``direction``, ``swing`` and ``twist`` (degrees) driving ``update``, which
    poses ``view`` and returns its readout (:meth:`HeldShoulder.show`)."""
    controls = {
        "direction": angle_slider("swing direction °", 30),
        "swing": angle_slider("swing °", 70, 0, 150),
        "twist": angle_slider("twist °", 60, -150, 150),
    }
    return Explorer(controls, update, {"shoulder": SceneView(view.scene), "numbers": TextView()})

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
    (default: the joint's limits, :func:`~limits_title`) is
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
