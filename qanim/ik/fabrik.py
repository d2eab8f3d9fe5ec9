"""FABRIK (Aristidou & Lasenby 2011) with every iterate an allowed pose.

A forward pass puts the end on the target and walks to the root keeping bone lengths; a
backward pass from the root aims each joint, in its parent's frame and within what it
allows, at the forward pass's next point, the next position following by forward kinematics
(:mod:`qanim.ik`, chapter 10). The extensions ``"aitken"``, ``"hinge-twist"`` and
``"lay-blocked"`` act here.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from qanim._validate import as_float_array
from qanim.ik.chain import (
    BASIS,
    LETTERS,
    Chain,
    ChainPose,
    aitken_jump,
    axes_quaternion,
    clamped,
    cross,
    hinge_step,
    local_arc,
    matrix,
    product,
    project,
    rotated,
    toward,
)
from qanim.joints import Joint

__all__ = ["FABRIK", "aim_angles", "aitken", "circle_solutions", "fabrik_passes"]


def fabrik_passes(points: ArrayLike, target: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """One FABRIK iteration on joint positions ``(n, 3)``: the forward and the backward pass.

    Bone lengths ``d_i = |p_{i+1} − p_i|`` are kept. Forward (end to root): ``p'_{n-1} = t``,
    then ``p'_i = p'_{i+1} + d_i (p_i − p'_{i+1}) / |p_i − p'_{i+1}|``. Backward (root to
    end): ``p''_0 = p_0``, then ``p''_{i+1} = p''_i + d_i (p'_{i+1} − p''_i) / |…|``.
    Aristidou & Lasenby (2011); chapter 10.

    Returns
    -------
    forward, backward
        The positions after each pass, ``(n, 3)`` each.
    """
    p = as_float_array(points, "points", (3,))
    t = as_float_array(target, "target", (3,))
    if p.ndim != 2 or len(p) < 2 or t.shape != (3,):
        raise ValueError(f"expected points (n ≥ 2, 3) and a target (3,), got {p.shape}, {t.shape}")
    return _passes(p, t)


def _passes(p: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`fabrik_passes` on validated arrays."""
    lengths = np.sqrt(np.sum(np.diff(p, axis=0) ** 2, axis=-1))
    forward = p.copy()
    forward[-1] = t
    for i in range(len(p) - 2, -1, -1):
        forward[i] = toward(forward[i + 1], p[i], lengths[i])
    backward = forward.copy()
    backward[0] = p[0]
    for i in range(len(p) - 1):
        backward[i + 1] = toward(backward[i], forward[i + 1], lengths[i])
    return forward, backward


class FABRIK(ChainPose):
    """A FABRIK run: the pose, and the angle joints that could not aim their bone."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.missed: set[int] = set()

    def iterate(self) -> None:
        """The forward pass on the positions (:meth:`forward_pass`, toward :func:`aitken`'s
        points), then the backward pass from the root joint, each joint turned within its
        limits to aim its bone at the forward pass's next point (:meth:`aim`)."""
        heading = aitken(self.frames) if "aitken" in self.extensions else self.frames[-1]
        forward = self.forward_pass(heading)
        self.missed = set()
        chain, world, positions = self.chain, self.world, self.positions
        for i in range(len(self.local)):
            parent = chain.parent_matrix(world, i)
            if i > 0:
                positions[i] = positions[i - 1] + parent @ chain.offsets[i]
            if i in self.moving:
                self.local[i] = self.aim(i, parent, forward)
            world[i] = parent @ matrix(self.local[i])
        self.frames.append(positions.copy())

    def forward_pass(self, p: np.ndarray) -> np.ndarray:
        """The end on the target, then each joint toward its old position ``p`` at its bone's
        length. An angle joint that could not aim its bone in the last backward pass
        (``missed``) is placed along the bone direction :func:`aim_angles` gives for the
        wanted one, in its parent's current frame (``"lay-blocked"``), so that the joints
        above it move instead."""
        chain = self.chain
        forward = p.copy()
        forward[-1] = self.target
        for i in range(len(p) - 2, -1, -1):
            d, bone = p[i] - forward[i + 1], chain.offsets[i + 1]
            if i in self.missed:
                parent, joint = chain.parent_matrix(self.world, i), chain.joints[i]
                angles = aim_angles(joint, bone, parent.T @ -d)
                d = -(parent @ (matrix(axes_quaternion(joint.axes, angles)) @ bone))
            forward[i] = toward(forward[i + 1], forward[i + 1] + d, math.sqrt(bone @ bone))
        return forward

    def aim(self, i: int, parent: np.ndarray, forward: np.ndarray) -> np.ndarray:
        """Joint ``i``'s allowed local rotation aiming its bone at ``forward[i + 1]``: an angle
        joint by :func:`aim_angles`; a rotation-vector joint by the shortest arc from its
        bone to the wanted direction, then, when its child is a one-angle joint, a turn about
        its own bone that puts the child's plane through the point after
        (:func:`_twist_for_hinge`, ``"hinge-twist"``), then its limit."""
        joint, bone = self.chain.joints[i], self.chain.offsets[i + 1]
        wanted = parent.T @ (forward[i + 1] - self.positions[i])  # in the parent's frame
        if i in self.angles:
            self.angles[i] = aim_angles(joint, bone, wanted)
            q = axes_quaternion(joint.axes, self.angles[i])
            aimed = matrix(q) @ bone
            if "lay-blocked" in self.extensions and not _same_way(aimed, wanted):
                self.missed.add(i)
            return q
        q = self.local[i]
        frame = matrix(q)
        q = product(q, local_arc(frame, frame @ bone, wanted))
        child = i + 1
        hinge_child = child in self.angles and self.chain.joints[child].dof == 1
        if "hinge-twist" in self.extensions and hinge_child and child + 1 < len(self.local):
            frame = parent @ matrix(q)
            reach = frame.T @ (forward[child + 1] - self.positions[i]) - bone
            q = product(q, _twist_for_hinge(self.chain, child, reach))
        return project(joint, q)


def aitken(frames: list[np.ndarray]) -> np.ndarray:
    """The points the next forward pass heads for: the last positions, but every third
    iteration Aitken's Δ² extrapolation of the last three, ``x₂ + ρ/(1 − ρ) Δ₂`` with
    ``ρ = Δ₁·Δ₂ / Δ₁·Δ₁`` (``Δ₁ = x₁ − x₀``, ``Δ₂ = x₂ − x₁``), when ``0 < ρ < 1``.

    Near a solution FABRIK's iterates approach it along one direction, by a nearly constant
    factor ``ρ`` per iteration that tends to 1 as the chain straightens; the extrapolation
    jumps to the limit of that geometric sequence. The points only guide the forward pass;
    the backward pass still builds an allowed pose."""
    last = frames[-1]
    if len(frames) < 3 or len(frames) % 3:
        return last
    jump = aitken_jump(frames[-2] - frames[-3], last - frames[-2])
    return last if jump is None else last + jump


def _same_way(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether ``a`` and ``b`` point the same way, within 1e-9 rad."""
    across = cross(a, b)
    return a @ b > 0 and math.sqrt(across @ across) <= 1e-9 * math.sqrt((a @ a) * (b @ b))


def _twist_for_hinge(chain: Chain, child: int, reach: np.ndarray) -> np.ndarray:
    """The local turn ``(cos φ/2, sin φ/2 b̂)`` of a joint about its bone ``b̂`` that puts its
    one-angle child's plane through ``reach`` (from the child's joint, in the joint's frame).

    The child's bone ``c`` sweeps the cone ``h·x = h·ĉ`` about the child's axis ``h``, so the
    turn must bring ``h`` to ``R_b(φ) h`` with ``(R_b(φ) h)·d = h·ĉ``, ``d = reach/|reach|``
    (:func:`circle_solutions`). Of the two solutions, the one whose child angle (the bend
    ``c → R_b(−φ) d`` about ``h``) lies in the child's box, then the smaller turn."""
    length = math.sqrt(reach @ reach)
    if length < 1e-15:
        return np.array([1.0, 0.0, 0.0, 0.0])
    joint, d = chain.joints[child], reach / length
    b, c = (v / math.sqrt(v @ v) for v in (chain.offsets[child], chain.offsets[child + 1]))
    h = BASIS[LETTERS.index(joint.axes)]
    low, high = joint.box()

    def key(phi: float) -> tuple[bool, float]:
        bend = hinge_step(h, c, rotated(b, -phi, d))
        return not _on_circle(bend, low[0], high[0]), abs(phi)

    phi = min(circle_solutions(b, h, d, h @ c), key=key)
    return np.concatenate([[math.cos(0.5 * phi)], math.sin(0.5 * phi) * b])


def _on_circle(angle: float, low: float, high: float) -> bool:
    """Whether ``angle`` (up to turns) lies in ``[low, high]``, within 1e-9 rad: its clamp
    around the circle (:func:`qanim.ik.chain.clamped`) is the angle itself."""
    return abs(math.remainder(clamped(angle, low, high) - angle, math.tau)) <= 1e-9


def circle_solutions(axis: np.ndarray, g: np.ndarray, d: np.ndarray, value: float) -> list[float]:
    """The angles ``φ`` with ``(R_axis(φ) g)·d = value`` (or nearest to it), ``axis`` unit.

    ``R(φ) g = g_∥ + cos φ g_⊥ + sin φ (axis × g_⊥)`` (Rodrigues), so the condition is
    ``A cos φ + B sin φ = value − C`` with ``C = g_∥·d``, ``A = g_⊥·d``,
    ``B = (axis × g_⊥)·d``: ``φ = atan2(B, A) ± acos((value − C)/√(A² + B²))``, the cosine
    clipped to ``[−1, 1]`` when no angle reaches ``value``."""
    along = (g @ axis) * axis
    across = g - along
    a, b = across @ d, cross(axis, across) @ d
    size = math.hypot(a, b)
    if size < 1e-12:
        return [0.0]
    centre = math.atan2(b, a)
    spread = math.acos(min(1.0, max(-1.0, (value - along @ d) / size)))
    return [math.remainder(centre + spread, math.tau), math.remainder(centre - spread, math.tau)]


def aim_angles(joint: Joint, bone: np.ndarray, wanted: np.ndarray) -> np.ndarray:
    """Angles in the box of a one- or two-angle joint that turn its ``bone`` toward
    ``wanted`` (both in the parent's frame): exactly onto ``wanted`` when the box allows that
    direction; else, for one angle, the nearest direction it allows; for two the clamped
    angles below, which can be tens of degrees farther from ``wanted`` than the nearest
    allowed direction (each angle is clamped on its own).

    One angle: the hinge step :func:`qanim.ik.hinge_angle` from the rest bone, clamped. Two,
    ``R = R_e0(θ0) R_e1(θ1)``: ``R_e0`` keeps the component along ``e0``, so ``θ1`` solves
    ``(R_e1(θ1) bone)·e0 = |bone| ŵ·e0`` (:func:`circle_solutions`, two solutions), is
    clamped, and ``θ0`` is the clamped hinge step about ``e0`` from ``R_e1(θ1) bone``; of
    the two, the one whose bone ends nearer ``ŵ``."""
    low, high = joint.box()
    first = BASIS[LETTERS.index(joint.axes[0])]
    if joint.dof == 1:
        return np.array([clamped(hinge_step(first, bone, wanted), low[0], high[0])])
    second = BASIS[LETTERS.index(joint.axes[1])]
    unit = wanted / max(math.sqrt(wanted @ wanted), 1e-300)
    candidates = []
    for angle in circle_solutions(second, bone, first, math.sqrt(bone @ bone) * (unit @ first)):
        inner = clamped(angle, low[1], high[1])
        turned = rotated(second, inner, bone)
        outer = clamped(hinge_step(first, turned, unit), low[0], high[0])
        candidates.append((-(rotated(first, outer, turned) @ unit), outer, inner))
    _, outer, inner = min(candidates)
    return np.array([outer, inner])
