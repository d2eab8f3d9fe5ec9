"""What chapter 11 (skinning) shows. Its lecture figures: a rigid motion's screw, ScLERP against
"slerp the rotation, lerp the translation", the candy wrapper, and the measures of both
skinnings.
Its explorer presets: the screw view and the arm skinned both ways, with their explorers."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from qanim.book.registry import register
from qanim.dualquat import DualQuaternion
from qanim.interpolate import slerp
from qanim.quaternion import Quaternion
from qanim.skinning import SkinnedMesh, arm_mesh, arm_pose, ring_areas, volume
from qanim.viz.explorer import Explorer, TextView, angle_slider
from qanim.viz.readouts import degrees_text
from qanim.viz.scene import Scene, SceneView
from qanim.viz.slider import Slider

__all__ = [
    "CORNER",
    "METHODS",
    "ScrewView",
    "SkinnedArms",
    "candy_wrapper",
    "sclerp_paths",
    "screw_explorer",
    "screw_motion",
    "skinning_explorer",
    "skinning_measures",
    "sweep",
]


Update = Callable[..., Mapping[str, Any] | None]


METHODS = {"lbs": "linear blend (LBS)", "dqs": "dual quaternion (DQS)"}
"""The two skinning methods, by the name of their view."""


class ScrewView:
    """A lettered block moved by a rigid motion, its screw axis (a long dark line) and the
    path a corner of the block takes along the screw (purple)."""

    def __init__(self, title: str = "", path_points: int = 64) -> None:
        self.scene = Scene(title=title, extent=2.0)
        self.scene.add_body_axes(0.6)  # where the block starts: the world frame
        self._block = (self.scene.add_lettered_block(0.6), self.scene.add_body_axes(0.8))
        self._axis = self.scene.add_trace(2, "#222222")
        self._path = self.scene.add_trace(path_points, "#7b3fa0")
        self.path_points = path_points

    def show(self, motion: DualQuaternion, axis_line: ArrayLike, path: ArrayLike) -> None:
        """Place the block at ``motion`` (one unit dual quaternion), draw the screw axis
        through the two points ``axis_line`` ``(2, 3)`` and the path ``(n, 3)``."""
        rotation, translation = motion.to_rotation_translation()
        for body in self._block:
            body.set_pose(rotation, translation)
        self._axis.set_points(axis_line)
        self._path.set_points(path)


def screw_explorer(update: Update, view: ScrewView) -> Explorer:
    """Sliders ``turn`` and ``tilt`` (the rotation's angle, and its axis tilted from z
    towards y, degrees) and ``tx``, ``ty``, ``tz`` (the translation, metres) driving
    ``update``, which poses ``view`` and returns the text of the view ``"numbers"``."""
    controls: dict[str, Slider] = {
        "turn": angle_slider("turn °", 120),
        "tilt": angle_slider("axis tilt °", 30, -90, 90),
        **{
            name: Slider(value, -1.5, 1.5, 0.05, f"{name} (m)", ".2f")
            for name, value in (("tx", 0.8), ("ty", 0.3), ("tz", 0.5))
        },
    }
    return Explorer(controls, update, {"screw": SceneView(view.scene), "numbers": TextView()})


class SkinnedArms:
    """The same skinned arm twice, side by side: linear blend skinning and dual-quaternion
    skinning, each with its skeleton (grey bones, red joints) inside the skin."""

    def __init__(self, mesh: SkinnedMesh, window_size: tuple[int, int] = (400, 300)) -> None:
        self.scenes = {}
        self._skins = {}
        self._bones = {}
        for name, title in METHODS.items():
            scene = Scene(window_size, title=title, world_axes=False, extent=0.45)
            scene.plotter.camera_position = [(0.6, -1.7, 1.95), (0.3, 0.0, 1.64), (0, 0, 1)]
            self._skins[name] = scene.add_skin(mesh.vertices, mesh.faces)
            self._bones[name] = scene.add_bones(mesh.skeleton.parents)
            self.scenes[name] = scene

    def show(self, method: str, points: ArrayLike, normals: ArrayLike, joints: ArrayLike) -> None:
        """Draw one method's skin: vertices ``points`` with ``normals`` ``(V, 3)``, and the
        joints at ``joints`` ``(J, 3)``."""
        if method not in METHODS:
            raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
        self._skins[method].set_points(points, normals)
        self._bones[method].set_positions(joints)


def skinning_explorer(update: Update, arms: SkinnedArms) -> Explorer:
    """Sliders ``twist`` (the wrist about the forearm, 0° to 180°) and ``bend`` (the elbow,
    0° to 150°) driving ``update``, which poses both arms of ``arms`` and returns the text
    of the view ``"numbers"``."""
    controls = {
        "twist": angle_slider("wrist twist °", 0, 0, 180),
        "bend": angle_slider("elbow bend °", 0, 0, 150),
    }
    views = {name: SceneView(scene) for name, scene in arms.scenes.items()}
    return Explorer(controls, update, {**views, "numbers": TextView()})

CORNER = np.array([0.3, 0.21, 0.15])
"""A corner of the chapter's lettered block (scaled 0.6): the point whose paths are drawn."""

_COLORS = {"lbs": "#dd8452", "dqs": "#4c72b0"}


def example_motion() -> DualQuaternion:
    """The chapter's example: 150° about (0, 0.5, 1), then a move by (0.8, 0.3, 0.5)."""
    turn = Quaternion.from_axis_angle([0, 0.5, 1], np.deg2rad(150))
    return DualQuaternion.from_rotation_translation(turn, [0.8, 0.3, 0.5])


@register(
    "screw-axis",
    11,
    "Chasles: a rigid motion is a turn about one line and a slide along it (its screw axis).",
)
def screw_motion(
    motion: DualQuaternion | None = None, title: str = "the screw of a motion"
) -> ScrewView:
    """A block moved by ``motion`` (default: :func:`example_motion`), its screw axis, and the
    path of its corner :data:`CORNER` along the screw (``motion ** t``, t from 0 to 1)."""
    motion = example_motion() if motion is None else motion
    view = ScrewView(title=title)
    screw = motion.to_screw()
    axis_line = screw.point + np.outer([-2.0, 2.0], screw.axis)
    path = (motion ** np.linspace(0, 1, view.path_points)).transform_points(CORNER)
    view.show(motion, axis_line, path)
    return view


def _paths(start: DualQuaternion, end: DualQuaternion, t: np.ndarray) -> tuple[np.ndarray, ...]:
    """The corner's path under ScLERP and under slerp + lerp, ``(n, 3)`` each."""
    (r0, t0), (r1, t1) = start.to_rotation_translation(), end.to_rotation_translation()
    screw = start.sclerp(end, t).transform_points(CORNER)
    separate = slerp(r0, r1, t).rotate(CORNER) + (1 - t)[:, None] * t0 + t[:, None] * t1
    return screw, separate


@register(
    "sclerp-paths",
    11,
    "A corner's path under ScLERP (a helix about one axis) and under slerp + lerp.",
)
def sclerp_paths(start: DualQuaternion | None = None, end: DualQuaternion | None = None) -> Figure:
    """The paths of :data:`CORNER` from ``start`` (default: no motion) to ``end`` (default:
    :func:`example_motion`), and how far apart the two are along the way."""
    start = DualQuaternion.identity() if start is None else start
    end = example_motion() if end is None else end
    t = np.linspace(0, 1, 101)
    screw, separate = _paths(start, end, t)
    fig = plt.figure(figsize=(9, 4), layout="constrained")
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.plot(*screw.T, color="#7b3fa0", lw=2, label="ScLERP")
    ax.plot(*separate.T, color="#dd8452", lw=2, ls="--", label="slerp + lerp")
    relative = (start.inverse() * end).to_screw()
    line = start.transform_points(relative.point + np.outer([-0.6, 0.6], relative.axis))
    ax.plot(*line.T, color="k", lw=1, label="screw axis")
    ax.set(title="a corner of the block, t from 0 to 1", xlabel="x", ylabel="y", zlabel="z")
    both = np.concatenate([screw, separate])
    centre, half = (both.max(0) + both.min(0)) / 2, np.ptp(both, axis=0).max() / 2 + 0.05
    ax.set(**{f"{c}lim": (m - half, m + half) for c, m in zip("xyz", centre)})
    ax.set_box_aspect((1, 1, 1))  # equal scales: the helix looks like one
    ax.legend(loc="upper left", fontsize=8)
    right = fig.add_subplot(1, 2, 2)
    right.plot(t, np.linalg.norm(screw - separate, axis=1), color="k")
    right.set(xlabel="t", ylabel="distance between the paths (m)", title="apart mid-way")
    return fig


def sweep(
    twists: ArrayLike = (0.0,), bends: ArrayLike = (0.0,), mesh: SkinnedMesh | None = None
) -> dict[str, dict[str, np.ndarray]]:
    """Per method (``"lbs"``, ``"dqs"``) over the arm's poses (``twists`` × ``bends`` in
    degrees, broadcast together): the volume and the smallest cross-section as fractions of
    the bind pose's, and the nearest and farthest a vertex gets from the bones
    (:meth:`SkinnedMesh.bone_distance_ratio`)."""
    mesh = arm_mesh() if mesh is None else mesh
    twists, bends = np.broadcast_arrays(np.asarray(twists, float), np.asarray(bends, float))
    poses = arm_pose(twists, bends, degrees=True)
    rest_volume = volume(mesh.vertices, mesh.faces)
    rest_areas = ring_areas(mesh.vertices, mesh.rings)
    out = {}
    for method in METHODS:
        points = getattr(mesh, method)(poses)
        ratios = np.array([mesh.bone_distance_ratio(p, q) for p, q in zip(points, poses)])
        out[method] = {
            "volume": volume(points, mesh.faces) / rest_volume,
            "section": (ring_areas(points, mesh.rings) / rest_areas).min(axis=-1),
            "nearest": np.nanmin(ratios, axis=-1),
            "farthest": np.nanmax(ratios, axis=-1),
        }
    return out


@register(
    "skinning-measures",
    11,
    "LBS against DQS on the arm: volume and narrowest cross-section as the wrist twists; "
    "volume and the farthest the skin gets from the bones as the elbow bends.",
)
def skinning_measures() -> Figure:
    """Two panels: the wrist twisted 0°–180° (elbow straight), the elbow bent 0°–150°."""
    angles = np.linspace(0, 180, 37)
    bends = np.linspace(0, 150, 31)
    twisted, bent = sweep(twists=angles), sweep(bends=bends)
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.8), layout="constrained")
    for method, label in METHODS.items():
        c = _COLORS[method]
        left.plot(angles, 100 * twisted[method]["section"], color=c, label=f"{label}: narrowest")
        left.plot(angles, 100 * twisted[method]["volume"], color=c, ls=":", label="volume")
        right.plot(bends, 100 * bent[method]["farthest"], color=c, label=f"{label}: farthest")
        right.plot(bends, 100 * bent[method]["volume"], color=c, ls=":", label="volume")
    left.set(xlabel="wrist twist (degrees)", ylabel="% of the bind pose", xticks=range(0, 181, 45))
    right.set(xlabel="elbow bend (degrees)", ylabel="% of the bind pose")
    left.set_title("twist: cross-section and volume")
    right.set_title("bend: skin's distance from the bones, volume")
    for ax in (left, right):
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    return fig


@register(
    "candy-wrapper",
    11,
    "The wrist twisted 180°: linear blend skinning collapses the forearm (back), "
    "dual-quaternion skinning keeps it round (front).",
)
def candy_wrapper(twist: float = 180.0, bend: float = 0.0) -> Scene:
    """The arm skinned both ways in one pose (degrees), the LBS arm behind the DQS one."""
    mesh = arm_mesh()
    pose = arm_pose(twist, bend, degrees=True)
    title = f"wrist twist {degrees_text(twist)}, elbow bend {degrees_text(bend)}"
    scene = Scene((600, 400), title=title, world_axes=False, extent=0.45)
    scene.plotter.camera_position = [(0.45, -1.3, 1.95), (0.32, 0.12, 1.45), (0, 0, 1)]
    for method, shift in (("lbs", 0.3), ("dqs", 0.0)):
        points, normals = getattr(mesh, method)(pose, normals=True)
        skin = scene.add_skin(mesh.vertices, mesh.faces, color=_COLORS[method])
        skin.set_points(points + [0, shift, 0], normals)
    scene.plotter.add_point_labels(
        [[0.0, 0.3, 1.52], [0.0, 0.0, 1.52]], ["LBS", "DQS"], font_size=14, shape=None,
        show_points=False, text_color="#333333",
    )  # fmt: skip
    return scene
