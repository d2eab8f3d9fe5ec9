"""What chapter 10 (inverse kinematics) shows. Its lecture figures: FABRIK's two passes,
FABRIK's residual on a nearly straight reach with the Aitken steps marked, the Euler Jacobian
losing rank at gimbal lock, and the Euler-parameterised DLS stopped by the bound of its middle
angle at the lock while the rotation-vector one converges.
Its explorer presets: a solver's run played back step by step, and a live target the skeleton
follows.

Each figure takes the chapter's data (the chapter computes it where it teaches) and, when
called with no argument, computes the same data itself."""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
import pyvista as pv
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from qanim import characters, ik
from qanim.book.registry import register
from qanim.figures.curves import plot_curves
from qanim.joints import Joint
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton
from qanim.viz.explorer import Explorer, TextView
from qanim.viz.scene import Scene, SceneView
from qanim.viz.slider import IntSlider, Slider

__all__ = [
    "fabrik_aitken",
    "fabrik_figure",
    "fabrik_passes",
    "run_player",
    "sigma_at_the_lock",
    "solvers_at_the_lock",
    "target_explorer",
]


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


@register("fabrik-passes", 10, "FABRIK: the forward pass puts the end on the target, the "
          "backward pass puts the root back.")  # fmt: skip
def fabrik_passes(
    points: ArrayLike | None = None,
    forward: ArrayLike | None = None,
    backward: ArrayLike | None = None,
    target: ArrayLike | None = None,
) -> Figure:
    """The chain's joint ``points``, then both FABRIK passes towards ``target``
    (:func:`ik.fabrik_passes`); by default chapter 10's arm in its middle pose and target."""
    if points is None or forward is None or backward is None or target is None:
        arm = characters.arm()
        target = arm.forward_kinematics(ik.random_pose(arm, rng=0))[1][arm.index("fingertip")]
        points = arm.forward_kinematics(ik.middle_pose(arm))[1]
        forward, backward = ik.fabrik_passes(points, target)
    return fabrik_figure(points, forward, backward, target)


def _straight_reach() -> tuple[Skeleton, Quaternion, np.ndarray]:
    """Chapter 10's nearly straight reach: the humanoid, its middle pose, and a target of its
    left hand with the upper arm at random (seed 0) and the elbow bent 3°."""
    body = characters.humanoid()
    start = ik.middle_pose(body)
    pose = ik.random_pose(body, 0, start, ["left_upper_arm"]).array.copy()
    elbow = body.index("left_forearm")
    pose[elbow] = body.joints[elbow].rotation([3.0], degrees=True).array
    return body, start, body.forward_kinematics(Quaternion(pose))[1][body.index("left_hand")]


@register("fabrik-aitken", 10, "FABRIK on a nearly straight arm: each plain iteration "
          "shrinks the residual a little; every third, Aitken's extrapolation, a lot.")  # fmt: skip
def fabrik_aitken(run: ik.Result | None = None) -> Figure:
    """A FABRIK ``run``'s residual per iteration, the iterations that head for Aitken's
    extrapolation (every third) marked; by default the humanoid's left arm on
    :func:`_straight_reach`, from the shoulder, one run (``restarts=0``)."""
    if run is None:
        body, start, target = _straight_reach()
        run = ik.solve(body, start, "left_hand", target, "fabrik", "left_upper_arm", restarts=0)
    k = np.arange(len(run.history))
    jumps = k[(k % 3 == 0) & (k > 0)]
    fig, ax = plt.subplots(figsize=(6, 3), layout="constrained")
    ax.semilogy(k, run.history, "o-", color="0.5", label="residual")
    ax.semilogy(jumps, run.history[jumps], "o", color="C3", label="after an Aitken iteration")
    ax.set(xlabel="iteration", ylabel="residual (m)")
    ax.legend()
    return fig


def _free_shoulder() -> Skeleton:
    """Chapter 10's lone shoulder: a ball joint allowing every rotation, the hand 0.5 m out."""
    ball = Joint.ball("ZYX", (-180, -90, -180), (180, 90, 180), degrees=True)
    return Skeleton(["shoulder", "hand"], [-1, 0], [[0, 0, 0], [0.5, 0, 0]], [ball, Joint.fixed()])


def _sigma_sweep() -> tuple[np.ndarray, dict[str, list[float]]]:
    """The smallest singular value of the shoulder's 6 × 3 Jacobian (position and
    orientation) at ZYX (30°, b, −20°) for b from 0° to 90°, per parameterisation."""
    free, b = _free_shoulder(), np.linspace(0, 90, 91)
    angles = np.stack([np.full_like(b, 30), b, np.full_like(b, -20)], axis=-1)
    shoulder = Quaternion.from_euler(angles, "ZYX", degrees=True).array
    poses = [Quaternion(np.array([q, [1, 0, 0, 0]])) for q in shoulder]
    sigma: dict[str, list[float]] = {}
    for label, euler in (("Euler angles", True), ("rotation vector", False)):
        jacobians = [ik.chain_jacobian(free, p, "hand", euler=euler, orientation=True)
                     for p in poses]  # fmt: skip
        sigma[label] = [np.linalg.svd(j, compute_uv=False)[-1] for j in jacobians]
    return b, sigma


@register("sigma-at-the-lock", 10, "The shoulder's Jacobian in Euler angles loses rank at "
          "b = 90° (gimbal lock); with a rotation-vector update it never does.")  # fmt: skip
def sigma_at_the_lock(
    b: ArrayLike | None = None, sigma: Mapping[str, ArrayLike] | None = None
) -> Figure:
    """Per parameterisation ``label: σ_min``, the Jacobian's smallest singular value against
    the middle ZYX angle ``b`` (degrees)."""
    if b is None or sigma is None:
        b, sigma = _sigma_sweep()
    fig, ax = plt.subplots(figsize=(6, 3), layout="constrained")
    plot_curves(ax, b, sigma, "middle angle b (°)", "smallest singular value")
    return fig


@register("solvers-at-the-lock", 10, "Asked for a pose 10° past the pole, the Euler DLS "
          "stops where the bound of b (90°, the lock) blocks its step; the rotation-vector "
          "DLS converges.")  # fmt: skip
def solvers_at_the_lock(runs: Mapping[str, ik.Result] | None = None) -> Figure:
    """Per run ``method: result`` of a DLS solver, its residual and its Jacobian's smallest
    singular value per iteration; by default chapter 10's shoulder asked for ZYX
    (40°, 100°, −30°) from the identity, one run each (``restarts=0``)."""
    if runs is None:
        free = _free_shoulder()
        goal = Quaternion.from_euler([40, 100, -30], "ZYX", degrees=True)
        hand = goal.rotate([0.5, 0, 0])
        runs = {m: ik.solve(free, free.rest_pose(), "hand", hand, m, target_rotation=goal,
                            restarts=0)
                for m in ("dls", "dls-euler")}  # fmt: skip
    fig, (ax_r, ax_s) = plt.subplots(1, 2, figsize=(10, 3.2), layout="constrained")
    for method, run in runs.items():
        ax_r.semilogy(np.maximum(run.history, 1e-12), "o-", label=method)
        ax_s.plot(run.singular_values[:, -1], "o-", label=method)
    ax_r.set(xlabel="iteration", ylabel="residual")
    ax_s.set(xlabel="iteration", ylabel="σ_min of J")
    ax_r.legend()
    return fig
