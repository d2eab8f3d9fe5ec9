"""Scene presets for chapter 07 (joint constraints).

The chapter's cells keep the formula that drives a view (angles → asked rotation → allowed
rotation); the scene, the widgets and their layout are built here.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from qanim import constraints
from qanim.joints import ConeTwist, nearest_by_search
from qanim.quaternion import Quaternion
from qanim.viz.explorer import Explorer, SettledText, TextView, angle_slider
from qanim.viz.readouts import degrees_text
from qanim.viz.scene import Scene, SceneView

__all__ = ["LEGEND", "HeldShoulder", "cone_explorer", "limits_title"]

LEGEND = "thin axes: asked · plane, thick axes: allowed"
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
