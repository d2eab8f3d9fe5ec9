"""View presets of chapter 08: an arm with a sensor on its hand, and a motion-capture player.

The chapter computes the positions (forward kinematics) in its cells; these presets draw them.
"""

from __future__ import annotations

from collections.abc import Sequence

import ipywidgets as widgets
import numpy as np
import pyvista as pv
from numpy.typing import ArrayLike

from qanim.viz.explorer import angle_slider
from qanim.viz.scene import Scene, SceneView
from qanim.viz.slider import IntSlider, Slider

__all__ = ["ArmView", "ClipPlayer", "arm_controls"]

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
