"""Cyclic coordinate descent (Wang & Chen 1991), with Aitken's jumps on its parameters.

From the joint nearest the end up to the root, turn one joint so that the end points at the
target as seen from it: a joint moved through its angles as one hinge per axis (inner axis
first), a rotation-vector joint by the shortest arc from ``u = p_end − p_j`` to
``v = t − p_j``, then its limit (:mod:`qanim.ik`, chapter 10).
"""

from __future__ import annotations

import math

import numpy as np

from qanim.ik.chain import (
    ChainPose,
    aitken_jump,
    axes_quaternion,
    axis_turn,
    clamped,
    hinge_step,
    local_arc,
    product,
    project,
)

__all__ = ["CCD", "Parameters"]

Parameters = tuple[np.ndarray, dict[int, np.ndarray]]  # local rotations and angles


class CCD(ChainPose):
    """A CCD run: the pose, and the parameters after each sweep (for Aitken's jumps)."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.sweeps: list[Parameters] = []

    def iterate(self) -> None:
        """One sweep, from the joint nearest the end to the root joint."""
        self.refresh(record=False)  # exact positions once per sweep; the steps update them
        for i in reversed(self.moving):
            joint = self.chain.joints[i]
            if i in self.angles:  # one hinge step per axis, inner axis first
                axes = self.parameter_axes(i)
                low, high = joint.box()
                for k in reversed(range(joint.dof)):
                    u, v = self.positions[-1] - self.positions[i], self.target - self.positions[i]
                    before = self.angles[i][k]
                    turned = clamped(before + hinge_step(axes[k], u, v), low[k], high[k])
                    self.angles[i][k] = turned
                    self.turn(i, axis_turn(axes[k], turned - before))
                self.local[i] = axes_quaternion(joint.axes, self.angles[i])
            else:
                u, v = self.positions[-1] - self.positions[i], self.target - self.positions[i]
                arc = local_arc(self.world[i], u, v)
                self.set_local(i, project(joint, product(self.local[i], arc)))
            self.frames.append(self.positions.copy())
        if "aitken" in self.extensions:
            self.aitken()

    def nudge(self) -> None:
        super().nudge()
        self.sweeps.clear()  # the jumps extrapolate the sweeps after the nudge only

    def aitken(self) -> None:
        """Every third sweep, Aitken's Δ² on the joints' parameters (as FABRIK's on its
        points), kept only if it brings the end nearer the target.

        The parameters after a sweep, ``x``: each angle joint's angles, each rotation-vector
        joint's local rotation. Steps ``Δ₁ = x₁ − x₀``, ``Δ₂ = x₂ − x₁`` (for a rotation the
        rotation vector ``2 log(q₁⁻¹ q₂)``), ``ρ = Δ₁·Δ₂ / Δ₁·Δ₁``; when ``0 < ρ < 1`` the
        parameters jump by ``ρ/(1 − ρ) Δ₂`` — angles clipped to their box, rotations
        ``q ← q exp(·/2)`` and then their limit, so the pose stays allowed. Near a nearly
        straight solution CCD's error shrinks by a factor close to 1 per sweep; the jump
        goes to where that geometric sequence ends."""
        self.sweeps.append(self.parameters())
        if len(self.sweeps) < 3 or len(self.sweeps) % 3:
            return
        d1, d2 = (self.parameter_step(a, b) for a, b in zip(self.sweeps[-3:], self.sweeps[-2:]))
        jump = aitken_jump(d1, d2)
        if jump is None:
            return
        before, local, angles = np.linalg.norm(self.error()), self.local, self.angles
        self.local, self.angles = self.stepped(local, angles, self.sizes(), jump)
        self.refresh(record=False)
        if np.linalg.norm(self.error()) < before:
            self.frames.append(self.positions.copy())
            self.sweeps[-1] = self.parameters()
        else:
            self.local, self.angles = local, angles
            self.refresh(record=False)

    def parameters(self) -> Parameters:
        """A copy of the run's local rotations and angles."""
        return self.local.copy(), {i: a.copy() for i, a in self.angles.items()}

    def parameter_step(self, before: Parameters, after: Parameters) -> np.ndarray:
        """The parameter step from ``before`` to ``after`` over the moving joints: angle
        differences, and for a rotation-vector joint the local rotation vector ``δ`` with
        ``q_after = q_before · exp(δ/2)`` (the update :meth:`ChainPose.stepped` applies)."""
        parts = []
        for i in self.moving:
            if i in after[1]:
                parts.append(after[1][i] - before[1][i])
                continue
            q = product(before[0][i] * [1.0, -1.0, -1.0, -1.0], after[0][i])
            q = q if q[0] >= 0 else -q
            size = math.sqrt(q[1:] @ q[1:])
            angle = 2 * math.atan2(size, q[0])
            parts.append(q[1:] * (angle / size) if size > 1e-300 else np.zeros(3))
        return np.concatenate(parts)
