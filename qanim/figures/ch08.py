"""What chapter 08 (skeletons and forward kinematics) shows. Its lecture figures: an arm with a
sensor, a motion-capture clip with the path of its head, and joint trajectories over time.
Its explorer presets: the arm view and its sliders, and the clip player."""

from __future__ import annotations

from collections.abc import Sequence

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
import pyvista as pv
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from qanim import data
from qanim.book.registry import register
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton
from qanim.viz.explorer import angle_slider
from qanim.viz.scene import Scene, SceneView
from qanim.viz.slider import IntSlider, Slider

__all__ = [
    "SENSOR_COLOR",
    "ArmView",
    "ClipPlayer",
    "arm_controls",
    "arm_with_sensor",
    "clip_player",
    "joint_trajectories",
]


SENSOR_COLOR = "#e6b800"
"""Gold: the sensor, apart from the joints (red balls)."""


class ArmView:
    """A chain of joints (red balls, grey bones) and one sensor (a larger gold ball) tied to
    its bone by a thin gold line. ``view`` is the explorer view.
    """

    def __init__(self, parents: Sequence[int], title: str = "", extent: float = 1.0) -> None:
        self.scene = Scene(title=title, extent=extent)
        self.bones = self.scene.add_bones(parents)
        self.sensor_point = pv.PolyData(np.zeros((1, 3)))
        self.tie = pv.Line((0, 0, 0), (0, 0, 0))
        add = self.scene.plotter.add_mesh
        add(self.sensor_point, color=SENSOR_COLOR, point_size=20, render_points_as_spheres=True)
        add(self.tie, color=SENSOR_COLOR, line_width=3)
        self.view = SceneView(self.scene)

    def show(self, positions: ArrayLike, sensor: ArrayLike, bone_start: ArrayLike) -> None:
        """Joints at ``positions`` ``(J, 3)``; the sensor at ``sensor``, tied to ``bone_start``."""
        self.bones.set_positions(positions)
        self.sensor_point.points = np.asarray(sensor, float).reshape(1, 3)
        self.tie.points = np.array([bone_start, sensor], float)


def arm_controls() -> dict[str, Slider]:
    """Sliders of chapter 08's arm: shoulder (swing, lift, twist), elbow and wrist, in degrees."""
    return {
        "swing": angle_slider("shoulder swing °", 30, -90, 90),
        "lift": angle_slider("shoulder lift °", -20, -90, 90),
        "twist": angle_slider("upper-arm twist °", 0, -80, 80),
        "elbow": angle_slider("elbow °", 60, 0, 150),
        "wrist": angle_slider("wrist °", -30, -70, 70),
    }


class ClipPlayer:
    """A skeleton playing precomputed world positions ``(F, J, 3)``, with a frame slider, a
    Play button, and the path of one joint drawn as a trace.
    """

    def __init__(
        self, positions: ArrayLike, parents: Sequence[int], traced: int, title: str = ""
    ) -> None:
        self.positions = np.asarray(positions, float)
        extent = float(np.abs(self.positions).max()) * 0.75
        self.scene = Scene(title=title, extent=extent, world_axes=False)
        self.figure = self.scene.add_bones(parents)
        trace = self.scene.add_trace(len(self.positions), "#7b3fa0")
        trace.set_points(self.positions[:, traced])
        self.view = SceneView(self.scene)
        last = len(self.positions) - 1
        self.slider = IntSlider(0, 0, last, description="frame")
        self.player = widgets.Play(value=0, min=0, max=last, interval=50, description="play")
        widgets.jslink((self.player, "value"), (self.slider, "value"))

    def show(self, frame: int) -> None:
        """Pose the skeleton as in ``frame`` (0 to the number of frames − 1)."""
        if not 0 <= frame < len(self.positions):
            raise ValueError(f"expected a frame from 0 to {len(self.positions) - 1}, got {frame}")
        self.figure.set_positions(self.positions[frame])


@register("arm-with-sensor", 8, "Forward kinematics of an arm, with a sensor on the hand (gold).")
def arm_with_sensor(
    shoulder: Sequence[float] = (30, -20, 0), elbow: float = 60, wrist: float = -30
) -> ArmView:
    """Chapter 08's arm (shoulder ZYX angles, elbow and wrist hinges about y, degrees), its
    sensor 5 cm along the hand, drawn with the shoulder at the origin."""
    arm = Skeleton(
        ["shoulder", "elbow", "wrist", "fingertip"],
        [-1, 0, 1, 2],
        [[0, 0, 0], [0.3, 0, 0], [0.25, 0, 0], [0.1, 0, 0]],
    )
    local = Quaternion(
        np.array(
            [
                Quaternion.from_euler(shoulder, "ZYX", degrees=True).array,
                Quaternion.from_axis_angle([0, 1, 0], -elbow, degrees=True).array,
                Quaternion.from_axis_angle([0, 1, 0], -wrist, degrees=True).array,
                [1.0, 0, 0, 0],
            ]
        )
    )
    positions = arm.forward_kinematics(local)[1]
    sensor = arm.sensor_position("wrist", [0.05, 0.02, 0.0], local)
    view = ArmView(
        arm.parents, title="shoulder – elbow – wrist – fingertip; gold: sensor", extent=0.75
    )
    view.show(positions, sensor, positions[2])
    return view


def _z_up_clip() -> tuple[np.ndarray, list[int], int]:
    """CMU 01_01 z up and centred in x, y; its parents and the index of its head."""
    clip = data.cmu_01_01()
    shown = Quaternion.from_axis_angle([1, 0, 0], np.pi / 2).rotate(clip.world_positions())
    centre = shown[..., :2].reshape(-1, 2).mean(axis=0)
    parents = list(clip.skeleton.parents)
    return shown - [centre[0], centre[1], 0], parents, clip.skeleton.index("Head")


@register("clip-player", 8, "A motion-capture clip played by forward kinematics; purple: the head.")
def clip_player(
    positions: ArrayLike | None = None,
    parents: Sequence[int] | None = None,
    traced: int | None = None,
    frame: int = 120,
    title: str | None = None,
) -> ClipPlayer:
    """A :class:`ClipPlayer` of world ``positions`` ``(F, J, 3)`` at ``frame``, with the path
    of joint ``traced`` (default: CMU 01_01, z up, and its head, titled with its name)."""
    default = ""
    if positions is None or parents is None or traced is None:
        positions, parents, traced = _z_up_clip()
        default = "CMU 01_01"
    player = ClipPlayer(positions, parents, traced, title=default if title is None else title)
    player.show(min(frame, len(player.positions) - 1))
    return player


@register(
    "joint-trajectories", 8, "CMU 01_01: height and forward position of four joints over time."
)
def joint_trajectories(
    t: ArrayLike | None = None,
    positions: ArrayLike | None = None,
    joints: dict[str, int] | None = None,
) -> Figure:
    """Per joint ``name: index``, its ``y`` (height) and ``z`` world coordinates of
    ``positions`` ``(F, J, 3)`` against the times ``t``."""
    if t is None or positions is None or joints is None:
        clip = data.cmu_01_01()
        t, positions = np.arange(clip.n_frames) * clip.frame_time, clip.world_positions()
        names = ("Hips", "Head", "LeftHand", "RightFoot")
        joints = {name: clip.skeleton.index(name) for name in names}
    positions = np.asarray(positions, float)
    fig, (ax_h, ax_z) = plt.subplots(1, 2, figsize=(10, 3.2), layout="constrained")
    for name, k in joints.items():
        ax_h.plot(t, positions[:, k, 1], label=name)
        ax_z.plot(t, positions[:, k, 2], label=name)
    ax_h.set(xlabel="time (s)", ylabel="height y")
    ax_z.set(xlabel="time (s)", ylabel="z")
    ax_z.legend()
    return fig
