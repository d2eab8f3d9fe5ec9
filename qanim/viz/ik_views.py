"""Views of chapter 10 (inverse kinematics): a solver's run played back, a live target, FABRIK.

* :func:`run_player` — a :class:`~qanim.ik.Result`'s frames (every CCD joint step, every
  DLS/FABRIK iteration) on a step slider with a Play button;
* :func:`target_explorer` — x/y/z sliders move a target; the skeleton follows, solved live
  from the previous pose (warm start) with at most ``per_update`` iterations per slider
  event (the next event goes on from there), with the iteration count and solve time shown;
* :func:`fabrik_figure` — FABRIK's two passes drawn over the start (matplotlib).

Each explorer shows a static frame without a live kernel (:class:`qanim.viz.Explorer`).
"""

from __future__ import annotations

import time
from typing import Any

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
import pyvista as pv
from numpy.typing import ArrayLike

from qanim import ik
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton
from qanim.viz.explorer import Explorer, TextView
from qanim.viz.scene import Scene, SceneView
from qanim.viz.slider import IntSlider, Slider

__all__ = ["fabrik_figure", "run_player", "target_explorer"]

_TARGET_COLOR = "#2a9d8f"


def _scene_with_target(parents: list[int], title: str, extent: float) -> tuple[Scene, Any, Any]:
    """A scene with bones and a target ball; returns (scene, bones, target actor)."""
    scene = Scene(title=title, extent=extent)
    bones = scene.add_bones(parents)
    target = scene.plotter.add_mesh(pv.Sphere(radius=0.03 * extent), color=_TARGET_COLOR)
    return scene, bones, target


def run_player(result: ik.Result, target: ArrayLike, title: str = "") -> Explorer:
    """Play a solver's run: the chain at each recorded frame, the target as a green ball."""
    frames = np.asarray(result.frames)
    centre = frames[0, 0]
    extent = 1.2 * float(np.max(np.linalg.norm(frames - centre, axis=-1)))
    scene, bones, marker = _scene_with_target(list(range(-1, frames.shape[1] - 1)), title, extent)
    marker.position = np.asarray(target, float) - centre
    trace = scene.add_trace(len(frames))

    def show(step: int) -> dict[str, str]:
        bones.set_positions(frames[step] - centre)
        trace.set_points(frames[: step + 1, -1] - centre)
        gap = np.linalg.norm(frames[step, -1] - np.asarray(target, float))
        return {
            "readout": f"{result.method}: frame {step} of {len(frames) - 1}, "
            f"distance to the target {gap:.2e}"
        }

    slider = IntSlider(0, 0, len(frames) - 1, description="step")
    player = widgets.Play(value=0, min=0, max=len(frames) - 1, interval=150, description="play")
    widgets.jslink((player, "value"), (slider, "value"))
    views = {"chain": SceneView(scene), "readout": TextView()}
    return Explorer({"step": slider}, show, views, title=title, extras=[player])


def target_explorer(
    skeleton: Skeleton,
    end_joint: str,
    root_joint: str | None = None,
    start: Quaternion | None = None,
    target: ArrayLike | None = None,
    reach: float = 0.6,
    per_update: int = 12,
) -> Explorer:
    """Drag a target with x/y/z sliders (metres, around its first position); the skeleton
    follows, each solve starting from the last pose. A dropdown picks the method.

    Each update (a burst of slider events makes one) runs at most ``per_update`` iterations
    (a warm-started DLS needs 3, CCD about 9, FABRIK 3–4; CCD or FABRIK on a blocked target
    would run their budget of 100–200, tens of ms, and drop frames): the next update goes on
    from that pose. No restarts (``restarts=0``): a restart would jump the arm to another
    start pose in the middle of a drag, and its iterations would come out of the same 12.
    Once the sliders rest the views are only redrawn, so an unconverged solve
    waits for a slider to move."""
    pose = ik.middle_pose(skeleton) if start is None else Quaternion(start)
    end = skeleton.index(end_joint)
    first = skeleton.forward_kinematics(pose)[1]
    goal0 = first[end] if target is None else np.asarray(target, float)
    centre = first[0] if root_joint is None else first[skeleton.index(root_joint)]
    extent = 1.1 * float(np.max(np.linalg.norm(first - centre, axis=-1)) + reach)
    scene, bones, marker = _scene_with_target(list(skeleton.parents), "", extent)
    state = {"pose": pose}
    root = 0 if root_joint is None else skeleton.index(root_joint)
    chain = skeleton.chain(end)[skeleton.chain(end).index(root) :]
    below = {j for j in range(len(skeleton)) if root in skeleton.chain(j)}

    def points(result: ik.Result) -> np.ndarray:
        """The joints' positions: when the chain is all that hangs below its root joint, the
        solver's last frame on the start's positions (a 21-joint forward kinematics costs as
        much as a warm solve), else forward kinematics."""
        if below != set(chain):
            return skeleton.forward_kinematics(result.rotations)[1]
        moved = first.copy()
        moved[chain] = result.frames[-1]
        return moved

    def follow(x: float, y: float, z: float, method: str) -> dict[str, str]:
        goal = goal0 + [x, y, z]
        begin = time.perf_counter()
        result = ik.solve(
            skeleton, state["pose"], end_joint, goal, method, root_joint,
            max_iterations=per_update, restarts=0,
        )  # fmt: skip
        spent = 1e3 * (time.perf_counter() - begin)
        state["pose"] = result.rotations
        bones.set_positions(points(result) - centre)
        marker.position = goal - centre
        return {
            "readout": f"{method}: {result.iterations} iterations, residual "
            f"{result.residual:.1e} m, {spent:.1f} ms — {result.message}"
        }

    def axis(name: str) -> Slider:
        return Slider(0.0, -reach, reach, 0.01, name, ".2f")

    controls = {
        "x": axis("x (m)"),
        "y": axis("y (m)"),
        "z": axis("z (m)"),
        "method": widgets.Dropdown(options=list(ik.METHODS), value="dls", description="method"),
    }
    views = {"body": SceneView(scene), "readout": TextView()}
    return Explorer(controls, follow, views, title="drag the target")


def fabrik_figure(
    points: ArrayLike, forward: ArrayLike, backward: ArrayLike, target: ArrayLike
) -> Any:
    """The start chain, FABRIK's forward pass (end on the target) and backward pass (root
    back in place), in 3D; returns the matplotlib figure."""
    figure = plt.figure(figsize=(6, 4.5))
    ax = figure.add_subplot(projection="3d")
    for chain, label, style in (
        (points, "start", "o-"),
        (forward, "forward pass: end on the target", "s--"),
        (backward, "backward pass: root back in place", "^-"),
    ):
        c = np.asarray(chain, float)
        ax.plot(c[:, 0], c[:, 1], c[:, 2], style, label=label)
    t = np.asarray(target, float)
    ax.scatter(*t, color=_TARGET_COLOR, s=80, label="target")
    ax.set(xlabel="x", ylabel="y", zlabel="z")
    ax.legend(loc="upper left", fontsize=8)
    return figure
