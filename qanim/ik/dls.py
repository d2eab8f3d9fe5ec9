"""Damped least squares on the chain's Jacobian (Wampler 1986; Buss 2004), with an active set.

``δ = Jᵀ (J Jᵀ + λ² I)⁻¹ e``, shortened to ``max_step`` and halved while it raises the
residual; a limit the joint is on and the step pushes beyond leaves ``J`` (the
``"active-set"`` extension). :mod:`qanim.ik` says the rest (chapter 10).
"""

from __future__ import annotations

import numpy as np

from qanim.ik.chain import ChainPose, cross

__all__ = ["DLS", "columns", "jacobian"]

_DAMPING_SCALE = 0.01  # below this residual (m) λ shrinks with it
_HALVINGS = 8  # a step is halved at most this often before the run stalls


def columns(run: ChainPose) -> list[np.ndarray]:
    """World axes ``(k, 3)`` of each moving joint's parameters: an angle joint's axes
    (:meth:`ChainPose.parameter_axes`), a rotation-vector joint's frame axes ``W e_k``."""
    frames = run.world[run.moving]
    return [
        run.parameter_axes(i) if i in run.angles else frame.T
        for i, frame in zip(run.moving, frames)
    ]


def jacobian(run: ChainPose, axes: list[np.ndarray]) -> np.ndarray:
    """Columns ``a × (p_end − p_j)`` (and ``a`` for an orientation target), all at once."""
    a = np.concatenate(axes)
    owner = np.repeat([run.positions[i] for i in run.moving], [len(x) for x in axes], axis=0)
    rows = cross(a, run.positions[-1] - owner).T
    return rows if run.target_rotation is None else np.vstack([rows, a.T])


class DLS(ChainPose):
    """A DLS run: the pose, its damping and step size, the singular values of each step."""

    def __init__(self, *args, damping: float, max_step: float, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.damping, self.max_step = damping, max_step
        self.singular_values: list[np.ndarray] = []

    def iterate(self) -> None:
        """One damped-least-squares step, halved until the residual does not grow (at most
        ``_HALVINGS`` times; then the pose stays and the run stalls)."""
        axes = columns(self)
        matrix = jacobian(self, axes)
        u, s, vt = np.linalg.svd(matrix, full_matrices=False)
        self.singular_values.append(s)
        error = self.error()
        before = np.linalg.norm(error)
        damping = self.damping * min(1.0, before / _DAMPING_SCALE)
        step = vt.T @ ((s / (s**2 + damping**2)) * (u.T @ error))
        free = self.free_directions(axes, step) if "active-set" in self.extensions else None
        if free is not None:  # limits the step pushes against leave it to the others
            matrix = matrix @ free
            u, s_free, vt = np.linalg.svd(matrix, full_matrices=False)
            step = vt.T @ ((s_free / (s_free**2 + damping**2)) * (u.T @ error))
        step *= min(1.0, self.max_step / max(np.max(np.abs(step)), 1e-300))
        local, angles = self.local, self.angles
        for _ in range(_HALVINGS):
            self.local, self.angles = self.stepped(local, angles, [len(a) for a in axes], step)
            self.refresh(record=False)
            if np.linalg.norm(self.error()) <= before:
                break
            step = 0.5 * step
        else:
            self.local, self.angles, self.stuck = local, angles, True
            self.refresh(record=False)
        self.frames.append(self.positions.copy())

    def free_directions(self, axes: list[np.ndarray], step: np.ndarray) -> np.ndarray | None:
        """The projector onto the parameter directions no active limit blocks, or ``None``.

        A limit is active when the joint is on it and ``step`` pushes beyond it: an angle at
        an end of its box (its direction is dropped); a rotation-vector joint on a limit
        loses that limit's outward normal from its rotation vector
        (:meth:`qanim.joints.Joint.limit_normals`: a cone's edge or twist range, a ball's
        Euler-angle box). Projecting the Jacobian's columns, ``J P``, makes the next damped
        step slide along the limit instead of into it (an active-set step): without it the
        step leaves the allowed set, the limit pulls it back, and DLS creeps along the edge."""
        blocks, start = [], 0
        for i, joint_axes in zip(self.moving, axes):
            block = slice(start, start + len(joint_axes))
            start += len(joint_axes)
            joint, delta = self.chain.joints[i], step[block]
            if i in self.angles:
                low, high = joint.box()
                angle = self.angles[i]
                held = ((angle <= low) & (delta < 0)) | ((angle >= high) & (delta > 0))
                if held.any():
                    blocks.append((block, np.diag((~held).astype(float))))
            else:
                normals = joint.limit_normals(self.local[i], delta)
                if normals:
                    n = np.array(normals).T  # (3, k), k ≤ 3 normals
                    blocks.append((block, np.eye(3) - n @ np.linalg.pinv(n)))
        if not blocks:
            return None
        free = np.eye(len(step))
        for block, projector in blocks:
            free[block, block] = projector
        return free
