"""Lecture figures of chapter 10 (inverse kinematics): FABRIK's two passes, FABRIK's residual
on a nearly straight reach with the Aitken steps marked, the Euler Jacobian losing rank at
gimbal lock, and the Euler-parameterised DLS stopped by the bound of its middle angle at the
lock while the rotation-vector one converges.

Each function takes the chapter's data (the chapter computes it where it teaches) and, when
called with no argument, computes the same data itself."""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from qanim import characters, ik
from qanim.book.registry import register
from qanim.figures.curves import plot_curves
from qanim.joints import Joint
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton
from qanim.viz import ik_views

__all__ = ["fabrik_aitken", "fabrik_passes", "sigma_at_the_lock", "solvers_at_the_lock"]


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
    return ik_views.fabrik_figure(points, forward, backward, target)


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
