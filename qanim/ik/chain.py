"""The chain a solver moves, its pose during a run, and the float math of the hot loops.

:class:`Chain` is the joints from the root joint to the end joint with what is fixed around
them; :class:`ChainPose` is one run's pose: the local rotations, each moving joint's
parameters (its own angles or a rotation vector, as the joint declares:
:attr:`qanim.joints.Joint.ik_motions`), world frames and positions, and the frames recorded.
Each solver subclasses it with its own records (:mod:`qanim.ik.ccd`, :mod:`qanim.ik.dls`,
:mod:`qanim.ik.fabrik`).

The solvers call a handful of quaternion and 3-vector operations on one item at a time,
hundreds of times per solve, where a kernel call (:mod:`qanim._kernels`) costs many times
its arithmetic: those few are written here in floats, each equal to the kernel its docstring
names (``tests/test_ik.py``). Chapter 10.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from qanim import _kernels as kernels
from qanim import euler
from qanim.joints import Joint
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton

__all__ = [
    "Chain",
    "ChainPose",
    "aitken_jump",
    "axes_quaternion",
    "axis_turn",
    "chain_of",
    "clamped",
    "cross",
    "hinge_step",
    "local_arc",
    "matrix",
    "product",
    "require_skeleton",
    "rotated",
    "toward",
]

LETTERS = "XYZ"
BASIS = np.eye(3)  # e_x, e_y, e_z as rows: BASIS[LETTERS.index(letter)]
_NUDGE = 0.01  # rad: the step off a start no iteration moves (ChainPose.nudge)
SEED = 0  # of the nudge's direction and of solve's restart poses: the same in every solve


# ---- the float math -----------------------------------------------------------------------


def matrix(q: np.ndarray) -> np.ndarray:
    """The rotation matrix of one unit quaternion ``(4,)`` (:func:`kernels.unit_matrices`)."""
    return kernels.unit_matrices(q[None])[0]


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a × b`` over the last axis (``np.cross``; two single vectors go through floats)."""
    if a.ndim == b.ndim == 1:
        (ax, ay, az), (bx, by, bz) = a.tolist(), b.tolist()
        return np.array([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx])
    i, j = [1, 2, 0], [2, 0, 1]
    return a[..., i] * b[..., j] - a[..., j] * b[..., i]


def product(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The Hamilton product ``p q`` of two quaternions ``(4,)`` (:func:`kernels.multiply`)."""
    (pw, px, py, pz), (qw, qx, qy, qz) = p.tolist(), q.tolist()
    return np.array(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ]
    )


def axes_quaternion(letters: str, angles: np.ndarray) -> np.ndarray:
    """One joint's rotation of angles ``(k,)`` about ``letters`` (:func:`kernels.axes_rotation`):
    the product of the turns ``(cos θ/2, sin θ/2 e_l)`` in order."""
    q = np.array([1.0, 0.0, 0.0, 0.0])
    for letter, angle in zip(letters, angles.tolist()):
        turn = np.zeros(4)
        turn[0], turn[1 + LETTERS.index(letter)] = math.cos(0.5 * angle), math.sin(0.5 * angle)
        q = product(q, turn)
    return q


def axis_turn(axis: np.ndarray, angle: float) -> np.ndarray:
    """The rotation matrix by ``angle`` about the unit ``axis`` ``a`` (:func:`kernels.to_matrix`
    of :func:`kernels.axis_angle`): Rodrigues' ``R = cos θ I + sin θ [a]× + (1 − cos θ) a aᵀ``."""
    c, s, (x, y, z) = math.cos(angle), math.sin(angle), axis.tolist()
    t = 1.0 - c
    return np.array(
        [
            [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
        ]
    )


def rotated(axis: np.ndarray, angle: float, v: np.ndarray) -> np.ndarray:
    """``v`` turned by ``angle`` about the unit ``axis`` (Rodrigues; :func:`kernels.rotate`)."""
    c, s = math.cos(angle), math.sin(angle)
    return c * v + s * cross(axis, v) + ((1 - c) * (axis @ v)) * axis


def clamped(angle: float, low: float, high: float) -> float:
    """:func:`qanim.constraints.clamp_angle` on floats: ``angle`` if in ``[low, high]``, else
    its representative there, else the end nearer around the circle (a tie to ``low``)."""
    if low <= angle <= high:
        return angle
    offset = (angle - low) % math.tau
    width = high - low
    if offset <= width:
        return low + offset
    return low if math.tau - offset <= offset - width else high


def hinge_step(axis: np.ndarray, u: np.ndarray, v: np.ndarray) -> float:
    """The angle about unit ``axis`` that turns ``u`` closest to ``v``
    (:func:`qanim.ik.hinge_angle` on arrays): ``a·(u⊥ × v⊥) = a·(u × v)`` and
    ``u⊥·v⊥ = u·v − (u·a)(v·a)`` (the parts along ``a`` drop out), so no projection is formed."""
    (ax, ay, az), (ux, uy, uz), (vx, vy, vz) = axis.tolist(), u.tolist(), v.tolist()
    triple = ax * (uy * vz - uz * vy) + ay * (uz * vx - ux * vz) + az * (ux * vy - uy * vx)
    along = (ux * ax + uy * ay + uz * az) * (vx * ax + vy * ay + vz * az)
    return math.atan2(triple, ux * vx + uy * vy + uz * vz - along)


def local_arc(frame: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The shortest arc from world ``u`` to ``v`` (about ``u × v``; identity if parallel), as
    a rotation in the joint's ``frame``: ``q_local · arc`` turns the joint's bones by it."""
    axis = cross(u, v)
    length = math.sqrt(axis @ axis)
    if length < 1e-15:
        return np.array([1.0, 0.0, 0.0, 0.0])
    half = 0.5 * math.atan2(length, u @ v)
    return np.concatenate([[math.cos(half)], (math.sin(half) / length) * (frame.T @ axis)])


def toward(anchor: np.ndarray, point: np.ndarray, length: float) -> np.ndarray:
    """The point at ``length`` from ``anchor`` toward ``point`` (kept if they coincide)."""
    d = point - anchor
    norm = math.sqrt(d @ d)
    return point if norm < 1e-15 else anchor + d * (length / norm)


def aitken_jump(d1: np.ndarray, d2: np.ndarray) -> np.ndarray | None:
    """Aitken's Δ² jump past the last of three iterates whose steps are ``d1`` and ``d2``:
    ``ρ/(1 − ρ) d2`` with ``ρ = d1·d2 / d1·d1`` (all components), the rest of a geometric
    sequence of ratio ``ρ``; ``None`` unless ``0 < ρ < 1``."""
    ratio = np.sum(d1 * d2) / max(np.sum(d1 * d1), 1e-300)
    return ratio / (1 - ratio) * d2 if 0 < ratio < 1 else None


# ---- the chain ----------------------------------------------------------------------------


@dataclass
class Chain:
    """The joints from the root joint to the end joint and what is fixed around them."""

    joints: list[Joint]
    offsets: np.ndarray  # (n, 3); row 0 unused (the root joint's position is fixed)
    base_matrix: np.ndarray  # world rotation matrix of the root joint's parent
    base_position: np.ndarray  # world position of the root joint

    def pose(self, local: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World rotation matrices ``(n, 3, 3)`` and positions ``(n, 3)`` of unit local
        rotations ``(n, 4)``: ``W_i = W_{i−1} L_i``, ``p_i = p_{i−1} + W_{i−1} t_i`` (matrices:
        a 3 × 3 product costs less than a kernel call on one quaternion)."""
        frames = kernels.unit_matrices(local)
        world, positions = np.empty_like(frames), np.empty((len(local), 3))
        world[0], positions[0] = self.base_matrix @ frames[0], self.base_position
        for i in range(1, len(local)):
            positions[i] = positions[i - 1] + world[i - 1] @ self.offsets[i]
            world[i] = world[i - 1] @ frames[i]
        return world, positions

    def parent_matrix(self, world: np.ndarray, i: int) -> np.ndarray:
        return self.base_matrix if i == 0 else world[i - 1]

    def reach(self, goal: np.ndarray, tolerance: float) -> tuple[bool, float, float]:
        """Whether ``goal`` is within the chain's length of the root joint; distance, length."""
        length = float(np.sum(np.linalg.norm(self.offsets[1:], axis=-1)))
        distance = float(np.linalg.norm(goal - self.base_position))
        return distance <= length + tolerance, distance, length


def require_skeleton(skeleton: object) -> None:
    if not isinstance(skeleton, Skeleton):
        raise TypeError(
            f"skeleton must be a qanim.skeleton.Skeleton, got {type(skeleton).__name__}"
        )


def chain_of(
    skeleton: Skeleton,
    local_rotations: Quaternion,
    end_joint: str | int,
    root_joint: str | int | None,
) -> tuple[Chain, list[int], np.ndarray]:
    """The chain, its skeleton indices and the whole pose ``(J, 4)`` (unit, validated)."""
    require_skeleton(skeleton)
    rotations = Quaternion(local_rotations)
    if rotations.shape != (len(skeleton),):
        raise ValueError(
            f"expected local_rotations of shape ({len(skeleton)},), one per joint, got "
            f"{rotations.shape}"
        )
    pose = rotations.normalized().array.copy()
    end = skeleton.index(end_joint)
    root = 0 if root_joint is None else skeleton.index(root_joint)
    path = skeleton.chain(end)
    if root not in path or root == end:
        raise ValueError(
            f"end joint {skeleton.names[end]!r} is not below root joint {skeleton.names[root]!r}"
        )
    k = path.index(root)
    above = Chain([], skeleton.offsets[path], np.eye(3), skeleton.offsets[path[0]])
    world, positions = above.pose(pose[path[: k + 1]])  # forward kinematics down to the root
    base = world[k - 1] if k > 0 else np.eye(3)
    indices = path[k:]
    chain = Chain(
        [skeleton.joints[i] for i in indices], skeleton.offsets[indices], base, positions[k]
    )
    return chain, indices, pose


# ---- one run's pose -----------------------------------------------------------------------


def _by_angles(joint: Joint, euler: bool) -> bool:
    """Whether the joint moves through its own angles: its default motion, or with ``euler``
    (``"dls-euler"``) whenever it offers them (:attr:`qanim.joints.Joint.ik_motions`)."""
    return joint.ik_motions[0] == "angles" or (euler and "angles" in joint.ik_motions)


def _start_angles(joint: Joint, q: np.ndarray) -> np.ndarray:
    """The angles in the joint's box of unit ``q`` if it is allowed, else of ``joint.limit(q)``
    (on a lock, where the decomposition is ambiguous, its own angles clamped to the box)."""
    found = joint.allowed_angles(q)
    if found is None:
        q = np.array(joint.limit(Quaternion.wrap(q)).array)
        found = joint.allowed_angles(q)
    if found is not None:
        return found
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", euler.GimbalLockWarning)
        angles = euler.matrix_angles(matrix(q), joint.euler_order)[: joint.dof]
    return np.clip(angles, *joint.box())


def project(joint: Joint, q: np.ndarray) -> np.ndarray:
    """``q`` (normalised) if the joint allows it, else ``joint.limit(q)``."""
    q = q / math.sqrt(q @ q)  # q is a product of unit quaternions, never zero
    return q if joint.allows(q) else np.array(joint.limit(Quaternion.wrap(q)).array)


class ChainPose:
    """One run's pose of a chain: local rotations, each moving joint's parameters, world
    frames and positions, the frames recorded. A solver subclasses it with its ``iterate``.

    A joint moved through its own angles keeps them in :attr:`angles` (its local rotation
    follows from them); one moved by a rotation vector keeps only its local rotation.
    """

    stuck = False  # no step lowers the residual any more (DLS sets it)

    def __init__(
        self,
        chain: Chain,
        local: np.ndarray,
        target: np.ndarray,
        target_rotation: np.ndarray | None,
        rotate_end: bool,
        extensions: frozenset[str],
        euler: bool = False,
    ) -> None:
        self.chain, self.target, self.target_rotation = chain, target, target_rotation
        self.extensions = extensions  # qanim's additions to the textbook methods (solve)
        last = len(local) if rotate_end else len(local) - 1
        self.moving = [i for i in range(last) if chain.joints[i].dof > 0]
        self.local = np.empty_like(local)
        self.angles: dict[int, np.ndarray] = {}  # joints moved through their own angles
        for i, (joint, q) in enumerate(zip(chain.joints, local)):
            if i in self.moving and _by_angles(joint, euler):
                self.angles[i] = _start_angles(joint, q / math.sqrt(q @ q))
                self.local[i] = axes_quaternion(joint.axes, self.angles[i])
            else:
                self.local[i] = project(joint, q)
        self.world, self.positions = chain.pose(self.local)
        self.frames = [self.positions.copy()]

    def iterate(self) -> None:
        """One iteration of the solver."""
        raise NotImplementedError

    def refresh(self, record: bool = True) -> None:
        self.world, self.positions = self.chain.pose(self.local)
        if record:
            self.frames.append(self.positions.copy())

    def turn(self, i: int, turn: np.ndarray) -> None:
        """Turn joint ``i`` and everything below it by the world rotation matrix ``turn``
        about ``p_i``, in place: ``W_k ← T W_k``, ``p_k ← p_i + T (p_k − p_i)`` (cheaper
        than forward kinematics of the whole chain; CCD and FABRIK turn one joint at a
        time). The caller keeps ``local`` in step, and refreshes exactly once per sweep:
        rounding feeds back through ``T = W_new W_iᵀ`` and, never refreshed, grows."""
        p = self.positions[i]
        self.positions[i + 1 :] = p + (self.positions[i + 1 :] - p) @ turn.T
        self.world[i:] = turn @ self.world[i:]

    def set_local(self, i: int, q: np.ndarray) -> None:
        """Joint ``i``'s local rotation becomes unit ``q``; the chain below turns with it."""
        new = self.chain.parent_matrix(self.world, i) @ matrix(q)
        self.turn(i, new @ self.world[i].T)
        self.local[i] = q

    def error(self) -> np.ndarray:
        """Position error ``t − p_end`` (and the world rotation vector to the target rotation)."""
        e = self.target - self.positions[-1]
        if self.target_rotation is None:
            return e
        end = kernels.from_matrix(self.world[-1])
        turn = kernels.multiply(self.target_rotation, kernels.conjugate(end))
        turn = turn if turn[0] >= 0 else -turn
        return np.concatenate([e, 2 * kernels.log(turn)[1:]])

    def sizes(self) -> list[int]:
        """How many parameters each moving joint has: its angles, or 3 (a rotation vector)."""
        return [len(self.angles[i]) if i in self.angles else 3 for i in self.moving]

    def parameter_axes(self, i: int) -> np.ndarray:
        """World axes ``(dof, 3)`` of an angle-moved joint ``R = R_l0(θ0) R_l1(θ1) …``:
        axis ``k`` is ``e_lk`` turned by the parent and by the turns before it."""
        joint, frame = self.chain.joints[i], self.chain.parent_matrix(self.world, i)
        axes = []
        for k, letter in enumerate(joint.axes):
            axes.append(frame[:, LETTERS.index(letter)])
            if k + 1 < joint.dof:
                frame = frame @ kernels.axis_matrix(letter, self.angles[i][k])
        return np.array(axes)

    def stepped(
        self,
        local: np.ndarray,
        angles: dict[int, np.ndarray],
        sizes: list[int],
        step: np.ndarray,
    ) -> tuple[np.ndarray, dict[int, np.ndarray]]:
        """New local rotations and angles after the parameter step ``step``: angles move and
        are clamped to the joint's box; rotation vectors turn the quaternion, then its limit."""
        local, angles, start, turned = local.copy(), dict(angles), 0, []
        for i, size in zip(self.moving, sizes):
            joint, delta = self.chain.joints[i], step[start : start + size]
            start += size
            if i in angles:
                angles[i] = np.clip(angles[i] + delta, *joint.box())
                local[i] = axes_quaternion(joint.axes, angles[i])
            else:
                turned.append((i, delta))
        if turned:  # the rotation-vector joints all at once: q ← q · exp(δ/2), then the limit
            rows = [i for i, _ in turned]
            deltas = np.array([delta for _, delta in turned])
            updated = kernels.multiply(local[rows], kernels.rotvec_to_quaternion(deltas))
            for i, q in zip(rows, updated):
                local[i] = project(self.chain.joints[i], q)
        return local, angles

    def unmoved(self) -> bool:
        """Whether the first iteration left every joint where it started: a start on a
        stationary point of the residual that is not a minimum — a straight chain with the
        target straight behind its root (every column of ``J`` ⊥ the error, every shortest
        arc undefined), which no first-order step leaves."""
        return bool(np.max(np.abs(self.positions - self.frames[0])) < 1e-12)

    def nudge(self) -> None:
        """Turn the moving joints by a small seeded parameter step (``_NUDGE`` rad, the same
        in every solve) within their limits: off a symmetric start, the residual has a slope."""
        sizes = self.sizes()
        step = _NUDGE * np.random.default_rng(SEED).normal(size=sum(sizes))
        self.local, self.angles = self.stepped(self.local, self.angles, sizes, step)
        self.refresh(record=False)
        self.frames[-1] = self.positions.copy()  # the iteration's frame is where it left it
