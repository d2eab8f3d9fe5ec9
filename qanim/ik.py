"""Inverse kinematics: the local rotations that bring a chain's end joint to a target (chapter 10).

Forward kinematics maps local rotations to positions (:mod:`qanim.skeleton`); inverse
kinematics goes back: given a chain ``root_joint → … → end_joint`` of a skeleton and a
target point ``t`` (optionally a target orientation of the end joint), find local rotations
whose end position ``p_end`` is at ``t``. :func:`solve` is the one entry point; it offers
three textbook methods, each with qanim's additions (**Extensions**, below) switchable:

* ``"ccd"`` — cyclic coordinate descent (Wang & Chen 1991): from the joint nearest the end
  up to the root, turn one joint so that the end points at the target as seen from it. A
  1-DOF axis ``a`` turns by the signed angle between ``u = p_end − p_j`` and
  ``v = t − p_j`` projected on the plane ``⊥ a``; a ball (or cone) joint by the shortest arc
  from ``u`` to ``v``; a universal joint as two hinges (inner axis first).
* ``"dls"`` / ``"dls-euler"`` — damped least squares on the Jacobian
  ``J = ∂(p_end, θ_end)/∂δ`` (Wampler 1986; Nakamura & Hanafusa 1986; Buss 2004 is a
  tutorial). A joint turning about a world axis ``a`` at ``p_j``
  moves the end by ``a × (p_end − p_j)`` per radian (and turns it by ``a``): the columns, all
  at once. The step is ``δ = Jᵀ (J Jᵀ + λ² I)⁻¹ e = V diag(σ / (σ² + λ²)) Uᵀ e`` for
  ``J = U Σ Vᵀ``: along a direction of singular value ``σ`` it is ``σ/(σ² + λ²)`` times the
  error's component, at most ``1/(2λ)`` (at ``σ = λ``), so near a singularity the step stays
  bounded where the pseudo-inverse's ``1/σ`` would blow up. It is shortened to at most
  ``max_step`` radians; ``λ`` is ``damping`` scaled by ``min(1, |e| / 1 cm)``, so the last
  steps are nearly Gauss–Newton steps. A step that raises the residual is halved (at most 8
  times; then the run stops). The two methods differ only for ball joints: ``"dls"`` updates
  the current quaternion by a local rotation vector, ``q ← q · exp(δ/2)`` — the axes are the
  joint's three frame axes ``W e_k``, never parallel; ``"dls-euler"`` updates the joint's
  Euler angles ``(a, b, c)`` of its order, each held in its box, with axes ``P e₁``,
  ``P R₁(a) e₂`` and ``W e₃`` — at gimbal lock the first and the third are parallel and the
  Jacobian loses rank. What stalls that solver is the box: a run pushed against a wall of
  its angles stops there (at chapter 10's stall, b's bound blocks a well-conditioned step
  that asks b for 10° more); at the lock a wall is worst, since along it the first and the
  third angle do the same thing. Near the lock the cost of the singularity itself is
  ill-conditioning: large or damped steps, more iterations. Hinges and universal joints move
  through their own angles in both (their axes are never parallel within their limits),
  cone joints by a rotation vector (they have no Euler angles).
* ``"fabrik"`` — FABRIK (Aristidou & Lasenby 2011): positions first. A forward pass puts the
  end on the target and walks to the root keeping bone lengths; a backward pass puts the
  root back and walks to the end (:func:`fabrik_passes`). The paper constrains joint
  positions inside its passes in its own way (re-positioning each joint into the region its
  limit allows relative to the previous bone). qanim instead aims each joint in the backward
  pass, in its parent's frame, at the forward pass's next point within what the joint allows
  — a hinge turns its bone in its plane (the hinge step, clamped), a universal joint by its
  two angles, a cone or ball joint by the shortest arc and then its limit — and the next
  joint's position follows from that rotation, so every iterate is an allowed skeleton pose.

**Extensions** (:data:`EXTENSIONS`; ``solve(..., extensions=False)`` runs none):

* ``"aitken"`` — every third CCD sweep the joints' parameters jump to Aitken's Δ²
  extrapolation of the last three sweeps, kept when it brings the end nearer
  (:func:`_ccd_aitken`); every third FABRIK iteration the forward pass heads for the
  extrapolation of the last three positions (:func:`_aitken`). Near a nearly straight
  solution both shrink the error by a factor close to 1 per iteration; the jump goes to
  where that geometric sequence ends.
* ``"active-set"`` — in DLS, a limit the joint is on and the step would push beyond is taken
  out of ``J`` and the step solved again, ``J ← J P`` with ``P`` the projector onto the
  directions it leaves free: an angle at an end of its box loses its column; a cone joint on
  its cone's edge or at an end of its twist range (:func:`_cone_normals`), and in ``"dls"`` a
  ball joint with an Euler angle at an end of its box (:func:`_ball_normals`), loses the
  outward normal of that limit in its rotation vector, so the step slides along the limit
  instead of leaving the allowed set and being pulled back.
* ``"hinge-twist"`` — in FABRIK, a joint above a hinge also turns about its own bone so that
  the hinge's plane passes through the point after the hinge: the shortest arc never twists,
  and without this the elbow's plane stays where it started.
* ``"lay-blocked"`` — in FABRIK, a hinge or universal joint that could not aim its bone (a
  limit, or a plane the twist limit kept off the point) is placed, in the next forward pass,
  along the direction it allows, so that the joints above it move instead.

Restarts (below) are a fourth addition, set by ``restarts``.

**Limits.** Every iterate is a pose the joints allow. The start pose is first replaced by its
allowed one (``joint.limit``). Then a joint moved through its own angles (hinges and
universal joints, and ball joints in ``"dls-euler"``) keeps its angles in its box: CCD clamps
each angle around the circle (:func:`qanim.constraints.clamp_angle`; for a hinge that *is*
``joint.limit``, the nearest allowed rotation), DLS clips the angles of its step (a projected
gradient step), FABRIK clamps the angles that aim the bone. A joint moved by a rotation
vector (ball joints in ``"dls"`` and FABRIK, cone joints) is checked after each update and,
if it left its allowed set, replaced by ``joint.limit(q)``. Limits can make a reachable
target unreachable for a local method from a given start: a local minimum, where the run
stalls against a limit.

**Restarts.** So when a run on a reachable target stops short — stalled, stuck, or slow
(its residual fell by less than ×2 over the last 5 iterations) — :func:`solve` starts
again from another allowed pose: the chain's moving joints at angles drawn uniformly from
their boxes by a generator with a fixed seed (the same starts in every call, so results are
reproducible), at most ``restarts`` times, all within the one iteration budget; it returns
the attempt that ended nearest the target. A restart is a jump, not a step: the residual
can rise at it. With ``restarts=0`` a solve is the single run from the given pose (the
live target of chapter 10 uses that: a restart would jump the arm mid-drag).

**Symmetric starts.** A start on a stationary point of the residual that is not a minimum —
a straight chain with the target straight behind its root: every Jacobian column is ⊥ the
error, every shortest arc undefined — is left by no first-order step. A run whose first
iteration moved nothing is nudged off it (:func:`_nudge`, a small seeded turn within the
limits), with or without restarts.

**Unreachable targets** (farther from the root joint than the chain is long) are not an
error: the solvers stretch the chain toward the target and the result says so.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Collection
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from qanim import _kernels as kernels
from qanim import euler
from qanim._validate import as_float_array
from qanim.joints import Ball, ConeTwist, Hinge, Joint, Universal
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton

__all__ = [
    "BUDGETS",
    "EXTENSIONS",
    "METHODS",
    "Result",
    "chain_jacobian",
    "fabrik_passes",
    "hinge_angle",
    "middle_pose",
    "random_pose",
    "solve",
]

Method = Literal["ccd", "dls", "dls-euler", "fabrik"]
METHODS: tuple[str, ...] = ("ccd", "dls", "dls-euler", "fabrik")
BUDGETS = {"ccd": 200, "dls": 100, "dls-euler": 100, "fabrik": 100}
EXTENSIONS: tuple[str, ...] = ("aitken", "active-set", "hinge-twist", "lay-blocked")
"""qanim's additions to the textbook methods, each switched on or off by ``solve``'s
``extensions`` (module docstring, **Extensions**)."""
_STALL_WINDOW = 10  # stop when the residual fell by less than tolerance/100 over this many
_SLOW, _SLOW_WINDOW = 0.5, 5  # with a restart left: stop when less than ×2 over 5 iterations
_RESTARTS = 20  # solve's default number of restarts
_RESTART_SEED = 0  # the start poses of restarts: the same sequence in every solve
_NUDGE = 0.01  # rad: the step off a start no iteration moves (:func:`_nudge`)
_DAMPING_SCALE = 0.01  # below this residual (m) λ shrinks with it
_HALVINGS = 8  # a DLS step is halved at most this often before the run stalls
_ALLOWED = 1e-9  # angles within this of the box (rad) count as allowed
_EDGE = 1e-7  # a rotation-vector joint this near (rad) a limit of it is on that limit
_LETTERS = "XYZ"
_BASIS = np.eye(3)  # e_x, e_y, e_z as rows: _BASIS[_LETTERS.index(letter)]


@dataclass(frozen=True)
class Result:
    """The outcome of :func:`solve`.

    Attributes
    ----------
    rotations
        New local rotations ``(J,)`` of the whole skeleton (joints off the chain unchanged).
    iterations
        Iterations run (a CCD iteration is one sweep over the chain).
    residual
        Final distance ``|p_end − target|`` (plus the orientation error in radians when a
        target rotation was given, as the norm of both) of the returned pose, the best
        attempt's: ``history[-1]`` unless a later restart ended farther.
    converged
        ``residual ≤ tolerance``.
    reachable
        Whether the target lies within the chain's length of the root joint.
    message
        One line saying what happened.
    history
        Residual before each iteration and after the last, ``(iterations + 1,)``, over all
        attempts: after a restart the next entry is the residual after the new attempt's
        first iteration (its start pose has no entry of its own).
    singular_values
        For the DLS methods the Jacobian's singular values at each iteration,
        ``(iterations, min(rows, columns))``; ``None`` for the others.
    frames
        World positions of the chain's joints ``(F, n, 3)``: the start, then after every
        update (every joint step and every kept Aitken jump for CCD, every iteration
        otherwise); after a restart the next attempt's start, and so on. When the returned
        attempt is not the last one, its final positions are appended once more as the last
        frame, so that ``frames[-1]`` is always the returned pose.
    chain
        Skeleton indices of the chain, root joint to end joint.
    method
        The method used.
    restarts
        How many times the solve started again from another pose (``restarts`` of
        :func:`solve`); ``iterations``, ``history``, ``singular_values`` and ``frames`` cover
        every attempt, one after the other.
    """

    rotations: Quaternion
    iterations: int
    residual: float
    converged: bool
    reachable: bool
    message: str
    history: np.ndarray
    singular_values: np.ndarray | None
    frames: np.ndarray
    chain: tuple[int, ...]
    method: str
    restarts: int = 0


# ---- the chain ----------------------------------------------------------------------------


def _quadratic_form() -> np.ndarray:
    """``T`` ``(16, 9)`` with ``R(q) = (q ⊗ q) T`` for unit ``q``: :func:`kernels.to_matrix`
    written as the quadratic form it is, ``T_ij = (H(e_i + e_j) − H(e_i) − H(e_j)) / 2`` for
    ``H(x) = |x|² to_matrix(x)`` (polarisation), so that the formula lives in one place."""
    e = np.eye(4)
    pairs = (e[:, None] + e[None, :]).reshape(16, 4)
    homogeneous = 2.0 * kernels.to_matrix(pairs).reshape(4, 4, 9)
    homogeneous[np.arange(4), np.arange(4)] *= 2.0  # |e_i + e_i|² = 4, not 2
    single = kernels.to_matrix(e).reshape(4, 9)
    return ((homogeneous - single[:, None] - single[None, :]) / 2.0).reshape(16, 9)


_TO_MATRIX = _quadratic_form()


def _matrices(q: np.ndarray) -> np.ndarray:
    """Rotation matrices ``(n, 3, 3)`` of unit quaternions ``(n, 4)``: one outer product and
    one matrix product (a kernel call costs 50–150 µs on a chain's few rows, this 10 µs)."""
    n = len(q)
    return ((q[:, :, None] * q[:, None, :]).reshape(n, 16) @ _TO_MATRIX).reshape(n, 3, 3)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a × b`` over the last axis (``np.cross`` costs 45 µs of overhead on 3-vectors; two
    single vectors go through floats)."""
    if a.ndim == b.ndim == 1:
        (ax, ay, az), (bx, by, bz) = a.tolist(), b.tolist()
        return np.array([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx])
    i, j = [1, 2, 0], [2, 0, 1]
    return a[..., i] * b[..., j] - a[..., j] * b[..., i]


def _product(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The Hamilton product ``p q`` of two quaternions ``(4,)``, in floats: what
    :func:`qanim._kernels.multiply` computes (a kernel call costs ~50 µs on one pair)."""
    (pw, px, py, pz), (qw, qx, qy, qz) = p.tolist(), q.tolist()
    return np.array(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ]
    )


def _axes_quaternion(letters: str, angles: np.ndarray) -> np.ndarray:
    """:func:`qanim._kernels.axes_rotation` of one joint's angles ``(k,)``, in floats: the
    product of the turns ``(cos θ/2, sin θ/2 e_l)`` about the axes in order."""
    q = np.array([1.0, 0.0, 0.0, 0.0])
    for letter, angle in zip(letters, angles.tolist()):
        turn = np.zeros(4)
        turn[0], turn[1 + _LETTERS.index(letter)] = math.cos(0.5 * angle), math.sin(0.5 * angle)
        q = _product(q, turn)
    return q


@dataclass
class _Chain:
    """The joints from the root joint to the end joint and what is fixed around them."""

    joints: list[Joint]
    offsets: np.ndarray  # (n, 3); row 0 unused (the root joint's position is fixed)
    base_matrix: np.ndarray  # world rotation matrix of the root joint's parent
    base_position: np.ndarray  # world position of the root joint

    def pose(self, local: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World rotation matrices ``(n, 3, 3)`` and positions ``(n, 3)`` of unit local
        rotations ``(n, 4)``: ``W_i = W_{i−1} L_i``, ``p_i = p_{i−1} + W_{i−1} t_i`` (matrices:
        a 3 × 3 product costs less than a kernel call on one quaternion)."""
        matrices = _matrices(local)
        world, positions = np.empty_like(matrices), np.empty((len(local), 3))
        world[0], positions[0] = self.base_matrix @ matrices[0], self.base_position
        for i in range(1, len(local)):
            positions[i] = positions[i - 1] + world[i - 1] @ self.offsets[i]
            world[i] = world[i - 1] @ matrices[i]
        return world, positions

    def parent_matrix(self, world: np.ndarray, i: int) -> np.ndarray:
        return self.base_matrix if i == 0 else world[i - 1]


def _on_circle(angle: float, low: float, high: float) -> float | None:
    """``angle`` or ``angle ± 2πk`` if it lies in ``[low, high]`` (within ``_ALLOWED``)."""
    for turns in (0, 1, -1, 2, -2):
        shifted = angle + 2 * math.pi * turns
        if low - _ALLOWED <= shifted <= high + _ALLOWED:
            return shifted
    return None


def _angles_in_box(joint: Hinge | Universal | Ball, q: np.ndarray) -> np.ndarray | None:
    """The joint's angles of unit ``q`` if they lie in its box, else ``None``.

    ``q`` is decomposed in the joint's order (completed with the missing axes for 1 and 2
    DOF, whose extra angles must vanish); both Euler representatives are tried. A hinge
    needs no decomposition: ``q = ±(cos θ/2, sin θ/2 e)`` exactly when it is allowed.
    """
    low, high = joint.box()
    if joint.dof == 1:
        k = 1 + _LETTERS.index(joint.axes)
        if abs(q[1]) + abs(q[2]) + abs(q[3]) - abs(q[k]) > _ALLOWED:
            return None
        found = _on_circle(2 * math.atan2(q[k], q[0]), low[0], high[0])
        return None if found is None else np.array([found])
    order = joint.axes + "".join(a for a in _LETTERS if a not in joint.axes)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", euler.GimbalLockWarning)
        a, b, c = euler.from_quaternion(q, order).tolist()
    middle = -b if order[0] == order[2] else math.pi - b
    for angles in ((a, b, c), (a + math.pi, middle, c + math.pi)):
        found = [_on_circle(x, lo, hi) for x, lo, hi in zip(angles, low, high)]
        extra = [_on_circle(x, 0.0, 0.0) for x in angles[joint.dof :]]
        if None not in found and None not in extra:
            return np.array(found)
    return None


def _allowed(joint: Joint, q: np.ndarray) -> bool:
    """Whether the joint allows unit rotation ``q`` (cheap: no search)."""
    if joint.dof == 0:
        return bool(1.0 - abs(q[0]) <= 1e-15)
    if isinstance(joint, ConeTwist):
        return _cone_allows(joint, q)
    return _angles_in_box(joint, q) is not None


def _cone_allows(joint: ConeTwist, q: np.ndarray) -> bool:
    """The bone within the cone and the twist in its range, in floats. With ``q = s·t``
    (:func:`qanim.constraints.swing_twist`), ``t ∝ (w, (v·b) b)`` has length
    ``c = √(w² + (v·b)²)`` and the swing's half-angle cosine is ``c``: cone angle
    ``2 atan2(√(1 − c²), c)``; twist ``2 atan2(v·b, w)`` on the sign with ``w ≥ 0``."""
    w, x, y, z = q.tolist()
    bx, by, bz = joint.bone
    along = x * bx + y * by + z * bz
    if w < 0:
        w, along = -w, -along
    twist_part = math.hypot(w, along)
    swing = 2 * math.atan2(math.sqrt(max(0.0, 1.0 - twist_part**2)), twist_part)
    inside = _on_circle(2 * math.atan2(along, w), joint.twist_low, joint.twist_high) is not None
    return inside and swing <= joint.cone_angle + _ALLOWED


def _start_angles(joint: Hinge | Universal | Ball, q: np.ndarray) -> np.ndarray:
    """The angles in the joint's box of unit ``q`` if it is allowed, else of ``joint.limit(q)``
    (on a lock, where the decomposition is ambiguous, its own angles clamped to the box)."""
    found = _angles_in_box(joint, q)
    if found is None:
        q = np.array(joint.limit(Quaternion.wrap(q)).array)
        found = _angles_in_box(joint, q)
    if found is not None:
        return found
    order = joint.axes + "".join(a for a in _LETTERS if a not in joint.axes)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", euler.GimbalLockWarning)
        angles = euler.from_quaternion(q, order)[: joint.dof]
    return np.clip(angles, *joint.box())


def _project(joint: Joint, q: np.ndarray) -> np.ndarray:
    """``q`` (normalised) if the joint allows it, else ``joint.limit(q)``."""
    q = q / math.sqrt(q @ q)  # q is a product of unit quaternions, never zero
    return q if _allowed(joint, q) else np.array(joint.limit(Quaternion.wrap(q)).array)


def _local_arc(frame: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The shortest arc from world ``u`` to ``v`` (about ``u × v``; identity if parallel), as
    a rotation in the joint's ``frame``: ``q_local · arc`` turns the joint's bones by it."""
    axis = _cross(u, v)
    length = math.sqrt(axis @ axis)
    if length < 1e-15:
        return np.array([1.0, 0.0, 0.0, 0.0])
    half = 0.5 * math.atan2(length, u @ v)
    return np.concatenate([[math.cos(half)], (math.sin(half) / length) * (frame.T @ axis)])


def _axis_matrix(letter: str, angle: float) -> np.ndarray:
    """The 3 × 3 rotation by ``angle`` about the coordinate axis ``letter``."""
    k = _LETTERS.index(letter)
    i, j = (k + 1) % 3, (k + 2) % 3
    c, s = math.cos(angle), math.sin(angle)
    m = np.eye(3)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


# ---- the solvers --------------------------------------------------------------------------


class _Run:
    """One solve: the chain, the current local rotations, the records kept along the way."""

    def __init__(
        self,
        chain: _Chain,
        local: np.ndarray,
        target: np.ndarray,
        target_rotation: np.ndarray | None,
        rotate_end: bool,
        euler: bool = False,
        extensions: frozenset[str] = frozenset(EXTENSIONS),
    ) -> None:
        self.chain, self.target, self.target_rotation = chain, target, target_rotation
        self.extensions = extensions  # qanim's additions to the textbook methods (solve)
        last = len(local) if rotate_end else len(local) - 1
        self.moving = [i for i in range(last) if chain.joints[i].dof > 0]
        kinds = (Hinge, Universal, Ball) if euler else (Hinge, Universal)
        self.local = np.empty_like(local)
        self.angles: dict[int, np.ndarray] = {}  # joints moved through their own angles
        for i, (joint, q) in enumerate(zip(chain.joints, local)):
            if i in self.moving and isinstance(joint, kinds):
                self.angles[i] = _start_angles(joint, q / math.sqrt(q @ q))
                self.local[i] = _axes_quaternion(joint.axes, self.angles[i])
            else:
                self.local[i] = _project(joint, q)
        self.world, self.positions = chain.pose(self.local)
        self.frames = [self.positions.copy()]
        self.singular_values: list[np.ndarray] = []
        self.stuck = False  # no step lowers the residual any more
        self.missed: set[int] = set()  # FABRIK: angle joints that could not aim their bone
        self.sweeps: list[tuple[np.ndarray, dict[int, np.ndarray]]] = []  # CCD, per sweep

    def refresh(self, record: bool = True) -> None:
        self.world, self.positions = self.chain.pose(self.local)
        if record:
            self.frames.append(self.positions.copy())

    def turn(self, i: int, turn: np.ndarray) -> None:
        """Turn joint ``i`` and everything below it by the world rotation matrix ``turn``
        about ``p_i``, in place: ``W_k ← T W_k``, ``p_k ← p_i + T (p_k − p_i)`` (cheaper
        than forward kinematics of the whole chain; CCD and FABRIK turn one joint at a
        time). The caller keeps ``local`` in step, and refreshes exactly once per sweep:
        rounding feeds back through ``T = W_new W_iᵀ`` and, never refreshed, grew ×2.6 per
        CCD sweep (1e-6 m after 38 sweeps)."""
        p = self.positions[i]
        self.positions[i + 1 :] = p + (self.positions[i + 1 :] - p) @ turn.T
        self.world[i:] = turn @ self.world[i:]

    def set_local(self, i: int, q: np.ndarray) -> None:
        """Joint ``i``'s local rotation becomes unit ``q``; the chain below turns with it."""
        new = self.chain.parent_matrix(self.world, i) @ _matrices(q[None])[0]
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


def _ccd_iteration(run: _Run) -> None:
    """One CCD sweep, from the joint nearest the end to the root joint (module docstring)."""
    run.refresh(record=False)  # exact positions once per sweep; the steps update them
    for i in reversed(run.moving):
        joint = run.chain.joints[i]
        if i in run.angles:  # hinge or universal: one hinge step per axis, inner axis first
            axes = _parameter_axes(run, i)
            low, high = joint.box()
            for k in reversed(range(joint.dof)):
                u, v = run.positions[-1] - run.positions[i], run.target - run.positions[i]
                before = run.angles[i][k]
                turned = before + _hinge_angle(axes[k], u, v)
                turned = _clamped(turned, low[k], high[k])
                run.angles[i][k] = turned
                run.turn(i, _axis_turn(axes[k], turned - before))
            run.local[i] = _axes_quaternion(joint.axes, run.angles[i])
        else:
            u, v = run.positions[-1] - run.positions[i], run.target - run.positions[i]
            arc = _local_arc(run.world[i], u, v)
            run.set_local(i, _project(joint, _product(run.local[i], arc)))
        run.frames.append(run.positions.copy())
    if "aitken" in run.extensions:
        _ccd_aitken(run)


def _ccd_aitken(run: _Run) -> None:
    """Every third CCD sweep, Aitken's Δ² on the joints' parameters (as FABRIK's
    :func:`_aitken` on its points), kept only if it brings the end nearer the target.

    The parameters after a sweep, ``x``: each angle joint's angles, each rotation-vector
    joint's local rotation. Steps ``Δ₁ = x₁ − x₀``, ``Δ₂ = x₂ − x₁`` (for a rotation the
    rotation vector ``2 log(q₁⁻¹ q₂)``), ``ρ = Δ₁·Δ₂ / Δ₁·Δ₁``; when ``0 < ρ < 1`` the
    parameters jump by ``ρ/(1 − ρ) Δ₂`` — angles clipped to their box, rotations
    ``q ← q exp(·/2)`` and then their limit, so the pose stays allowed. Near a nearly
    straight solution CCD's error shrinks by a factor close to 1 per sweep (0.95–0.99
    measured on the humanoid's arm: hundreds of sweeps to 1e-6); the jump goes to where
    that geometric sequence ends."""
    run.sweeps.append(_parameters(run))
    if len(run.sweeps) < 3 or len(run.sweeps) % 3:
        return
    d1, d2 = (_parameter_step(run, a, b) for a, b in zip(run.sweeps[-3:], run.sweeps[-2:]))
    jump = _aitken_jump(d1, d2)
    if jump is None:
        return
    before, local, angles = np.linalg.norm(run.error()), run.local, run.angles
    sizes = [len(angles[i]) if i in angles else 3 for i in run.moving]
    run.local, run.angles = _stepped(run, local, angles, sizes, jump)
    run.refresh(record=False)
    if np.linalg.norm(run.error()) < before:
        run.frames.append(run.positions.copy())
        run.sweeps[-1] = _parameters(run)
    else:
        run.local, run.angles = local, angles
        run.refresh(record=False)


def _parameters(run: _Run) -> tuple[np.ndarray, dict[int, np.ndarray]]:
    """A copy of the run's local rotations and angles."""
    return run.local.copy(), {i: a.copy() for i, a in run.angles.items()}


def _parameter_step(
    run: _Run,
    before: tuple[np.ndarray, dict[int, np.ndarray]],
    after: tuple[np.ndarray, dict[int, np.ndarray]],
) -> np.ndarray:
    """The parameter step from ``before`` to ``after`` over the moving joints: angle
    differences, and for a rotation-vector joint the local rotation vector ``δ`` with
    ``q_after = q_before · exp(δ/2)`` (the update :func:`_stepped` applies)."""
    parts = []
    for i in run.moving:
        if i in after[1]:
            parts.append(after[1][i] - before[1][i])
            continue
        q = _product(before[0][i] * [1.0, -1.0, -1.0, -1.0], after[0][i])
        q = q if q[0] >= 0 else -q
        size = math.sqrt(q[1:] @ q[1:])
        angle = 2 * math.atan2(size, q[0])
        parts.append(q[1:] * (angle / size) if size > 1e-300 else np.zeros(3))
    return np.concatenate(parts)


def _axis_turn(axis: np.ndarray, angle: float) -> np.ndarray:
    """The rotation matrix by ``angle`` about the unit world ``axis`` ``a``, Rodrigues'
    ``R = cos θ I + sin θ [a]× + (1 − cos θ) a aᵀ`` in floats (what :func:`_matrices` gives
    for the quaternion ``(cos θ/2, sin θ/2 a)``, at a third of the cost)."""
    c, s, (x, y, z) = math.cos(angle), math.sin(angle), axis.tolist()
    t = 1.0 - c
    return np.array(
        [
            [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
        ]
    )


def hinge_angle(axis: ArrayLike, u: ArrayLike, v: ArrayLike) -> float:
    r"""The CCD step of a hinge: the angle about ``axis`` that turns ``u`` closest to ``v``.

    Both are projected on the plane ``⊥ a`` (``a`` the unit axis); the angle is
    :math:`\operatorname{atan2}(a\cdot(u_\perp\times v_\perp),\ u_\perp\cdot v_\perp)`
    (0 when either projection vanishes). Chapter 10, exercise 1.
    """
    a = kernels.unit_vector(axis)
    u, v = (as_float_array(x, name, (3,)) for x, name in ((u, "u"), (v, "v")))
    if a.shape != (3,) or u.shape != (3,) or v.shape != (3,):
        raise ValueError(f"expected three 3-vectors, got {a.shape}, {u.shape}, {v.shape}")
    return _hinge_angle(a, u, v)


def _hinge_angle(axis: np.ndarray, u: np.ndarray, v: np.ndarray) -> float:
    """``a·(u⊥ × v⊥) = a·(u × v)`` and ``u⊥·v⊥ = u·v − (u·a)(v·a)`` (the parts along ``a``
    drop out), so no projection is formed; in floats (numpy calls on 3-vectors cost more)."""
    (ax, ay, az), (ux, uy, uz), (vx, vy, vz) = axis.tolist(), u.tolist(), v.tolist()
    triple = ax * (uy * vz - uz * vy) + ay * (uz * vx - ux * vz) + az * (ux * vy - uy * vx)
    along = (ux * ax + uy * ay + uz * az) * (vx * ax + vy * ay + vz * az)
    return math.atan2(triple, ux * vx + uy * vy + uz * vz - along)


def _parameter_axes(run: _Run, i: int) -> np.ndarray:
    """World axes ``(dof, 3)`` of an angle-parameterised joint ``R = R_l0(θ0) R_l1(θ1) …``:
    axis ``k`` is ``e_lk`` turned by the parent and by the turns before it."""
    joint, frame = run.chain.joints[i], run.chain.parent_matrix(run.world, i)
    axes = []
    for k, letter in enumerate(joint.axes):
        axes.append(frame[:, _LETTERS.index(letter)])
        if k + 1 < joint.dof:
            frame = frame @ _axis_matrix(letter, run.angles[i][k])
    return np.array(axes)


def _columns(run: _Run) -> list[np.ndarray]:
    """World axes ``(k, 3)`` of each moving joint's parameters (module docstring)."""
    frames = run.world[run.moving]
    return [
        _parameter_axes(run, i) if i in run.angles else frame.T  # rotation vector: W e_k
        for i, frame in zip(run.moving, frames)
    ]


def _jacobian(run: _Run, axes: list[np.ndarray]) -> np.ndarray:
    """Columns ``a × (p_end − p_j)`` (and ``a`` for an orientation target), all at once."""
    a = np.concatenate(axes)
    owner = np.repeat([run.positions[i] for i in run.moving], [len(x) for x in axes], axis=0)
    rows = _cross(a, run.positions[-1] - owner).T
    return rows if run.target_rotation is None else np.vstack([rows, a.T])


def _dls_iteration(run: _Run, damping: float, max_step: float) -> None:
    """One damped-least-squares step, halved until the residual does not grow (at most
    ``_HALVINGS`` times; then the pose stays and the run stalls). Module docstring: the step."""
    axes = _columns(run)
    jacobian = _jacobian(run, axes)
    u, s, vt = np.linalg.svd(jacobian, full_matrices=False)
    run.singular_values.append(s)
    error = run.error()
    before = np.linalg.norm(error)
    damping = damping * min(1.0, before / _DAMPING_SCALE)
    step = vt.T @ ((s / (s**2 + damping**2)) * (u.T @ error))
    free = _free_directions(run, axes, step) if "active-set" in run.extensions else None
    if free is not None:  # limits the step pushes against leave it to the other parameters
        jacobian = jacobian @ free
        u, s_free, vt = np.linalg.svd(jacobian, full_matrices=False)
        step = vt.T @ ((s_free / (s_free**2 + damping**2)) * (u.T @ error))
    step *= min(1.0, max_step / max(np.max(np.abs(step)), 1e-300))
    local, angles = run.local, run.angles
    for _ in range(_HALVINGS):
        run.local, run.angles = _stepped(run, local, angles, [len(a) for a in axes], step)
        run.refresh(record=False)
        if np.linalg.norm(run.error()) <= before:
            break
        step = 0.5 * step
    else:
        run.local, run.angles, run.stuck = local, angles, True
        run.refresh(record=False)
    run.frames.append(run.positions.copy())


def _free_directions(run: _Run, axes: list[np.ndarray], step: np.ndarray) -> np.ndarray | None:
    """The projector onto the parameter directions no active limit blocks, or ``None``.

    A limit is active when the joint is on it and ``step`` pushes beyond it: an angle at an
    end of its box (its direction is dropped); a rotation-vector joint on a limit — a cone
    joint on its cone's edge or at an end of its twist range (:func:`_cone_normals`), a
    ball joint with an Euler angle at an end of its box (:func:`_ball_normals`) — loses that
    limit's outward normal from its rotation vector. Projecting the Jacobian's columns,
    ``J P``, makes the next damped step slide along the limit instead of into it (an
    active-set step): without it the step left the allowed set, the limit pulled it back,
    and DLS crept along the edge (×0.92 per iteration: 2.9e-6 m after 100 iterations on a
    humanoid-arm target with the upper arm on its cone's edge)."""
    blocks, start = [], 0
    for i, joint_axes in zip(run.moving, axes):
        block = slice(start, start + len(joint_axes))
        start += len(joint_axes)
        joint, delta = run.chain.joints[i], step[block]
        if i in run.angles:
            low, high = joint.box()
            angle = run.angles[i]
            held = ((angle <= low) & (delta < 0)) | ((angle >= high) & (delta > 0))
            if held.any():
                blocks.append((block, np.diag((~held).astype(float))))
        else:
            limits = _cone_normals if isinstance(joint, ConeTwist) else _ball_normals
            normals = limits(joint, run.local[i], delta)
            if normals:
                n = np.array(normals).T  # (3, k), k ≤ 3 normals
                blocks.append((block, np.eye(3) - n @ np.linalg.pinv(n)))
    if not blocks:
        return None
    free = np.eye(len(step))
    for block, projector in blocks:
        free[block, block] = projector
    return free


def _ball_normals(joint: Joint, q: np.ndarray, delta: np.ndarray) -> list[np.ndarray]:
    """Outward normals, in rotation-vector space (``q ← q · exp(δ/2)``), of the box faces of
    a ball joint's Euler angles that unit ``q`` lies on and ``delta`` pushes beyond.

    The angles ``θ`` turn about the axes ``e_l0``, ``R_l0(θ0) e_l1``, ``R_l0 R_l1 e_l2``
    (parent frame); in the joint's own frame they are the columns of ``A = R(q)ᵀ [axes]``,
    and a small ``δ`` changes the angles by ``A⁻¹ δ``: face ``k``'s normal is row ``k`` of
    ``A⁻¹`` (a pseudo-inverse at the lock, where no angle is well defined)."""
    angles = _angles_in_box(joint, q)
    if angles is None:  # rounding just outside: no face to slide along
        return []
    frame, axes = np.eye(3), []
    for letter, angle in zip(joint.axes, angles.tolist()):
        axes.append(frame[:, _LETTERS.index(letter)])
        frame = frame @ _axis_matrix(letter, angle)
    rows = np.linalg.pinv(_matrices(q[None])[0].T @ np.array(axes).T)
    low, high = joint.box()
    change = rows @ delta
    held = ((angles >= high - _EDGE) & (change > 0)) | ((angles <= low + _EDGE) & (change < 0))
    return list(rows[held])


def _cone_normals(joint: ConeTwist, q: np.ndarray, delta: np.ndarray) -> list[np.ndarray]:
    """Outward normals, in rotation-vector space (``q ← q · exp(δ/2)``), of the cone joint's
    limits that unit ``q`` lies on and ``delta`` pushes beyond.

    With the bone ``b`` (the joint's frame) and ``R = R(q)``: the swing is the angle from
    ``b`` to ``R b``, and ``R(q exp(δ/2)) b ≈ R (b + δ × b)`` gives
    ``d cos(swing) = δ · (b × Rᵀ b)``, so the swing grows along ``(Rᵀ b) × b``. The twist
    ``τ = 2 atan2(v·b, w)`` (``q = (w, v)``, ``w ≥ 0``) changes by
    ``dτ = δ · (w (w b + b × v) + (v·b) v) / (w² + (v·b)²)``."""
    w, v = (q[0], q[1:]) if q[0] >= 0 else (-q[0], -q[1:])
    b = np.array(joint.bone)
    along = v @ b
    twist_part = math.hypot(w, along)
    swing = 2 * math.atan2(math.sqrt(max(0.0, 1.0 - twist_part**2)), twist_part)
    twist = 2 * math.atan2(along, w)
    high, low = twist >= joint.twist_high - _EDGE, twist <= joint.twist_low + _EDGE
    normals = []
    if swing >= joint.cone_angle - _EDGE:
        grow = _cross(_matrices(q[None])[0].T @ b, b)
        if grow @ delta > 0:
            normals.append(grow)
    if (high or low) and twist_part > 1e-12:  # at a swing of 180° no twist is defined
        turn = (w * (w * b + _cross(b, v)) + along * v) / twist_part**2
        if (high and turn @ delta > 0) or (low and turn @ delta < 0):
            normals.append(turn)
    return normals


def _stepped(
    run: _Run,
    local: np.ndarray,
    angles: dict[int, np.ndarray],
    sizes: list[int],
    step: np.ndarray,
) -> tuple[np.ndarray, dict[int, np.ndarray]]:
    """New local rotations and angles after the parameter step ``step``: angles move and are
    clamped to the joint's box; rotation vectors turn the quaternion, then its limit."""
    local, angles, start, turned = local.copy(), dict(angles), 0, []
    for i, size in zip(run.moving, sizes):
        joint, delta = run.chain.joints[i], step[start : start + size]
        start += size
        if i in angles:
            angles[i] = np.clip(angles[i] + delta, *joint.box())
            local[i] = _axes_quaternion(joint.axes, angles[i])
        else:
            turned.append((i, delta))
    if turned:  # the rotation-vector joints all at once: q ← q · exp(δ/2), then the limit
        rows = [i for i, _ in turned]
        deltas = np.array([delta for _, delta in turned])
        updated = kernels.multiply(local[rows], kernels.rotvec_to_quaternion(deltas))
        for i, q in zip(rows, updated):
            local[i] = _project(run.chain.joints[i], q)
    return local, angles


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
        forward[i] = _toward(forward[i + 1], p[i], lengths[i])
    backward = forward.copy()
    backward[0] = p[0]
    for i in range(len(p) - 1):
        backward[i + 1] = _toward(backward[i], forward[i + 1], lengths[i])
    return forward, backward


def _toward(anchor: np.ndarray, point: np.ndarray, length: float) -> np.ndarray:
    """The point at ``length`` from ``anchor`` toward ``point`` (kept if they coincide)."""
    d = point - anchor
    norm = math.sqrt(d @ d)
    return point if norm < 1e-15 else anchor + d * (length / norm)


def _fabrik_iteration(run: _Run) -> None:
    """One FABRIK iteration with the joints' limits (module docstring): the forward pass on
    the positions (:func:`_forward_pass`, toward :func:`_aitken`'s points), then the backward
    pass from the root joint, each joint turned within its limits to aim its bone at the
    forward pass's next point (:func:`_aim`), the positions following by forward kinematics.
    """
    heading = _aitken(run.frames) if "aitken" in run.extensions else run.frames[-1]
    forward = _forward_pass(run, heading)
    run.missed = set()
    chain, world, positions = run.chain, run.world, run.positions
    for i in range(len(run.local)):
        parent = chain.parent_matrix(world, i)
        if i > 0:
            positions[i] = positions[i - 1] + parent @ chain.offsets[i]
        if i in run.moving:
            run.local[i] = _aim(run, i, parent, forward)
        world[i] = parent @ _matrices(run.local[i][None])[0]
    run.frames.append(positions.copy())


def _aitken(frames: list[np.ndarray]) -> np.ndarray:
    """The points the next forward pass heads for: the last positions, but every third
    iteration Aitken's Δ² extrapolation of the last three, ``x₂ + ρ/(1 − ρ) Δ₂`` with
    ``ρ = Δ₁·Δ₂ / Δ₁·Δ₁`` (``Δ₁ = x₁ − x₀``, ``Δ₂ = x₂ − x₁``), when ``0 < ρ < 1``.

    Near a solution FABRIK's iterates approach it along one direction, by a nearly constant
    factor ``ρ`` per iteration that tends to 1 as the chain straightens (measured from the
    shoulder on the humanoid's left arm, without the extrapolation: 0.92 for an elbow bent 16°
    at the solution, about 110 iterations to 1e-6; 0.98 and about 360 at 8°; more than 1000
    at 3°, which takes 27 with it); the extrapolation jumps to the limit of that geometric
    sequence. The points only guide the forward pass; the backward pass still builds an
    allowed pose."""
    last = frames[-1]
    if len(frames) < 3 or len(frames) % 3:
        return last
    jump = _aitken_jump(frames[-2] - frames[-3], last - frames[-2])
    return last if jump is None else last + jump


def _aitken_jump(d1: np.ndarray, d2: np.ndarray) -> np.ndarray | None:
    """Aitken's Δ² jump past the last of three iterates whose steps are ``d1`` and ``d2``:
    ``ρ/(1 − ρ) d2`` with ``ρ = d1·d2 / d1·d1`` (all components), the rest of a geometric
    sequence of ratio ``ρ``; ``None`` unless ``0 < ρ < 1``."""
    ratio = np.sum(d1 * d2) / max(np.sum(d1 * d1), 1e-300)
    return ratio / (1 - ratio) * d2 if 0 < ratio < 1 else None


def _forward_pass(run: _Run, p: np.ndarray) -> np.ndarray:
    """FABRIK's forward pass: the end on the target, then each joint toward its old position
    ``p`` at its bone's length. A hinge or universal joint that could not aim its bone in
    the last backward pass (``run.missed``, set by :func:`_aim`) is placed along the bone
    direction :func:`_aim_angles` gives for the wanted one, in its parent's current frame
    (the ``"lay-blocked"`` extension), so that the joints above it move instead."""
    chain = run.chain
    forward = p.copy()
    forward[-1] = run.target
    for i in range(len(p) - 2, -1, -1):
        d, bone = p[i] - forward[i + 1], chain.offsets[i + 1]
        if i in run.missed:
            parent, joint = chain.parent_matrix(run.world, i), chain.joints[i]
            angles = _aim_angles(joint, bone, parent.T @ -d)
            d = -(parent @ (_matrices(_axes_quaternion(joint.axes, angles)[None])[0] @ bone))
        forward[i] = _toward(forward[i + 1], forward[i + 1] + d, math.sqrt(bone @ bone))
    return forward


def _aim(run: _Run, i: int, parent: np.ndarray, forward: np.ndarray) -> np.ndarray:
    """Joint ``i``'s allowed local rotation aiming its bone at ``forward[i + 1]``: a hinge or
    universal joint by :func:`_aim_angles`; a rotation-vector joint by the shortest arc from
    its bone to the wanted direction, then, when its child is a hinge, a turn about its own
    bone that puts the hinge's plane through the point after (:func:`_twist_for_hinge`), then
    its limit."""
    joint, bone = run.chain.joints[i], run.chain.offsets[i + 1]
    wanted = parent.T @ (forward[i + 1] - run.positions[i])  # in the parent's frame
    if i in run.angles:
        run.angles[i] = _aim_angles(joint, bone, wanted)
        q = _axes_quaternion(joint.axes, run.angles[i])
        if "lay-blocked" in run.extensions and not _same_way(_matrices(q[None])[0] @ bone, wanted):
            run.missed.add(i)
        return q
    q = run.local[i]
    matrix = _matrices(q[None])[0]
    q = _product(q, _local_arc(matrix, matrix @ bone, wanted))
    child = i + 1
    hinge_child = child in run.angles and run.chain.joints[child].dof == 1
    if "hinge-twist" in run.extensions and hinge_child and child + 1 < len(run.local):
        frame = parent @ _matrices(q[None])[0]
        reach = frame.T @ (forward[child + 1] - run.positions[i]) - bone
        q = _product(q, _twist_for_hinge(run.chain, child, reach))
    return _project(joint, q)


def _same_way(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether ``a`` and ``b`` point the same way, within 1e-9 rad."""
    across = _cross(a, b)
    return a @ b > 0 and math.sqrt(across @ across) <= 1e-9 * math.sqrt((a @ a) * (b @ b))


def _twist_for_hinge(chain: _Chain, child: int, reach: np.ndarray) -> np.ndarray:
    """The local turn ``(cos φ/2, sin φ/2 b̂)`` of a joint about its bone ``b̂`` that puts its
    hinge child's plane through ``reach`` (from the child's joint, in the joint's frame).

    The child's bone ``c`` sweeps the cone ``h·x = h·ĉ`` about the hinge axis ``h``, so the
    turn must bring ``h`` to ``R_b(φ) h`` with ``(R_b(φ) h)·d = h·ĉ``, ``d = reach/|reach|``
    (:func:`_circle_solutions`). Of the two solutions, the one whose hinge angle (the bend
    ``c → R_b(−φ) d`` about ``h``) lies in the child's box, then the smaller turn."""
    length = math.sqrt(reach @ reach)
    if length < 1e-15:
        return np.array([1.0, 0.0, 0.0, 0.0])
    joint, d = chain.joints[child], reach / length
    b, c = (v / math.sqrt(v @ v) for v in (chain.offsets[child], chain.offsets[child + 1]))
    h = _BASIS[_LETTERS.index(joint.axes)]
    low, high = joint.box()

    def key(phi: float) -> tuple[bool, float]:
        bend = _hinge_angle(h, c, _rotated(b, -phi, d))
        return _on_circle(bend, low[0], high[0]) is None, abs(phi)

    phi = min(_circle_solutions(b, h, d, h @ c), key=key)
    return np.concatenate([[math.cos(0.5 * phi)], math.sin(0.5 * phi) * b])


def _circle_solutions(axis: np.ndarray, g: np.ndarray, d: np.ndarray, value: float) -> list[float]:
    """The angles ``φ`` with ``(R_axis(φ) g)·d = value`` (or nearest to it), ``axis`` unit.

    ``R(φ) g = g_∥ + cos φ g_⊥ + sin φ (axis × g_⊥)`` (Rodrigues), so the condition is
    ``A cos φ + B sin φ = value − C`` with ``C = g_∥·d``, ``A = g_⊥·d``,
    ``B = (axis × g_⊥)·d``: ``φ = atan2(B, A) ± acos((value − C)/√(A² + B²))``, the cosine
    clipped to ``[−1, 1]`` when no angle reaches ``value``."""
    along = (g @ axis) * axis
    across = g - along
    a, b = across @ d, _cross(axis, across) @ d
    size = math.hypot(a, b)
    if size < 1e-12:
        return [0.0]
    centre = math.atan2(b, a)
    spread = math.acos(min(1.0, max(-1.0, (value - along @ d) / size)))
    return [math.remainder(centre + spread, math.tau), math.remainder(centre - spread, math.tau)]


def _rotated(axis: np.ndarray, angle: float, v: np.ndarray) -> np.ndarray:
    """``v`` turned by ``angle`` about the unit ``axis`` (Rodrigues)."""
    c, s = math.cos(angle), math.sin(angle)
    return c * v + s * _cross(axis, v) + ((1 - c) * (axis @ v)) * axis


def _aim_angles(joint: Hinge | Universal, bone: np.ndarray, wanted: np.ndarray) -> np.ndarray:
    """Angles in the box of a hinge or universal joint that turn its ``bone`` toward
    ``wanted`` (both in the parent's frame): exactly onto ``wanted`` when the box allows that
    direction; else, for a hinge, the nearest direction it allows; for a universal joint the
    clamped angles below, which can be tens of degrees farther from ``wanted`` than the
    nearest allowed direction (each angle is clamped on its own).

    A hinge: the hinge step :func:`hinge_angle` from the rest bone, clamped. A universal
    joint ``R = R_e0(θ0) R_e1(θ1)``: ``R_e0`` keeps the component along ``e0``, so ``θ1``
    solves ``(R_e1(θ1) bone)·e0 = |bone| ŵ·e0`` (:func:`_circle_solutions`, two solutions),
    is clamped, and ``θ0`` is the clamped hinge step about ``e0`` from ``R_e1(θ1) bone``; of
    the two, the one whose bone ends nearer ``ŵ``."""
    low, high = joint.box()
    first = _BASIS[_LETTERS.index(joint.axes[0])]
    if joint.dof == 1:
        return np.array([_clamped(_hinge_angle(first, bone, wanted), low[0], high[0])])
    second = _BASIS[_LETTERS.index(joint.axes[1])]
    unit = wanted / max(math.sqrt(wanted @ wanted), 1e-300)
    candidates = []
    for angle in _circle_solutions(second, bone, first, math.sqrt(bone @ bone) * (unit @ first)):
        inner = _clamped(angle, low[1], high[1])
        turned = _rotated(second, inner, bone)
        outer = _clamped(_hinge_angle(first, turned, unit), low[0], high[0])
        candidates.append((-(_rotated(first, outer, turned) @ unit), outer, inner))
    _, outer, inner = min(candidates)
    return np.array([outer, inner])


def _clamped(angle: float, low: float, high: float) -> float:
    """:func:`qanim.constraints.clamp_angle` on floats (a call costs ~40 µs): ``angle`` if in
    ``[low, high]``, else its representative there, else the end nearer around the circle
    (a tie to ``low``)."""
    if low <= angle <= high:
        return angle
    offset = (angle - low) % math.tau
    width = high - low
    if offset <= width:
        return low + offset
    return low if math.tau - offset <= offset - width else high


# ---- the entry points ---------------------------------------------------------------------


def _require_skeleton(skeleton: object) -> None:
    if not isinstance(skeleton, Skeleton):
        raise TypeError(
            f"skeleton must be a qanim.skeleton.Skeleton, got {type(skeleton).__name__}"
        )


def _setup(
    skeleton: Skeleton,
    local_rotations: Quaternion,
    end_joint: str | int,
    root_joint: str | int | None,
) -> tuple[_Chain, list[int], np.ndarray]:
    """The chain, its skeleton indices and the whole pose ``(J, 4)`` (unit, validated)."""
    _require_skeleton(skeleton)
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
    above = _Chain([], skeleton.offsets[path], np.eye(3), skeleton.offsets[path[0]])
    world, positions = above.pose(pose[path[: k + 1]])  # forward kinematics down to the root
    base = world[k - 1] if k > 0 else np.eye(3)
    indices = path[k:]
    chain = _Chain(
        [skeleton.joints[i] for i in indices], skeleton.offsets[indices], base, positions[k]
    )
    return chain, indices, pose


def chain_jacobian(
    skeleton: Skeleton,
    local_rotations: Quaternion,
    end_joint: str | int,
    root_joint: str | int | None = None,
    *,
    euler: bool = False,
    orientation: bool = False,
) -> np.ndarray:
    r"""The Jacobian of the end joint's position (and orientation) w.r.t. the chain's parameters.

    Columns ``a × (p_end − p_j)`` for each parameter axis ``a`` of each moving joint ``j``
    (rows 0–2), and ``a`` itself (rows 3–5, with ``orientation=True``, when the end joint's
    own rotation moves too). Ball joints use the rotation-vector axes ``W e_k``, or with
    ``euler=True`` their Euler-angle axes ``P e₁``, ``P R₁(a) e₂``, ``W e₃``, which are
    parallel at gimbal lock (module docstring). The pose is first made allowed, as in
    :func:`solve`. Chapter 10.
    """
    chain, indices, pose = _setup(skeleton, local_rotations, end_joint, root_joint)
    identity = np.array([1.0, 0.0, 0.0, 0.0])
    run = _Run(
        chain, pose[indices], np.zeros(3), identity if orientation else None, orientation, euler
    )
    return _jacobian(run, _columns(run))


def solve(
    skeleton: Skeleton,
    local_rotations: Quaternion,
    end_joint: str | int,
    target: ArrayLike,
    method: Method = "ccd",
    root_joint: str | int | None = None,
    tolerance: float = 1e-6,
    max_iterations: int | None = None,
    *,
    target_rotation: Quaternion | None = None,
    damping: float = 0.02,
    max_step: float = 0.5,
    restarts: int = _RESTARTS,
    extensions: bool | Collection[str] = True,
) -> Result:
    """Local rotations that bring ``end_joint`` to ``target`` (module docstring: the methods).

    Parameters
    ----------
    skeleton, local_rotations
        The skeleton and its current pose ``(J,)`` (the start; any sign of each quaternion).
    end_joint, root_joint
        The chain: the joints from ``root_joint`` (default: the skeleton's root) down to
        ``end_joint`` turn; the root joint's position stays.
    target
        World position ``(3,)`` for the end joint.
    method
        ``"ccd"``, ``"dls"``, ``"dls-euler"`` or ``"fabrik"``.
    tolerance
        Stop when the residual is at most this (metres, and radians for an orientation).
    max_iterations
        The iteration budget (default 200 for CCD, 100 for the others).
    target_rotation
        Optional world rotation of the end joint (the DLS methods only: CCD and FABRIK as
        implemented here reach positions).
    damping, max_step
        DLS's λ (metres; scaled down below a residual of 1 cm) and the largest parameter
        change per step (radians).
    restarts
        How often a run that stops short of a reachable target may start again from
        another allowed pose (seeded, the same sequence every call; module docstring,
        chapter 10); the iterations of all attempts share ``max_iterations``. ``0``: one run
        from ``local_rotations``.
    extensions
        Which of qanim's additions to the textbook methods run (:data:`EXTENSIONS`, module
        docstring **Extensions**): ``True`` all, ``False`` none, or a collection of their
        names. ``"aitken"``: CCD's and FABRIK's Aitken jumps; ``"active-set"``: DLS's;
        ``"hinge-twist"`` and ``"lay-blocked"``: FABRIK's. ``extensions=False, restarts=0``
        is the textbook method: CCD of Wang & Chen (1991), DLS of Buss (2004), FABRIK's
        passes of Aristidou & Lasenby (2011) with qanim's per-joint aim (limits hold at every
        iterate; a start that no step can leave is still nudged).

    Returns
    -------
    Result
        Never raises for an unreachable target: the chain is stretched toward it.

    Raises
    ------
    ValueError
        For an unknown method or joint, an end joint not below the root joint, a target
        that is not a finite 3-vector, a wrong number of rotations, a non-positive tolerance,
        a negative or non-integer ``restarts``.
    TypeError
        For a skeleton that is not a :class:`qanim.skeleton.Skeleton`, ``extensions`` that
        is neither a bool nor a collection of strings.

    Examples
    --------
    The humanoid's hand to where a random allowed pose of its arm puts it:

    >>> from qanim import characters, ik
    >>> body = characters.humanoid()
    >>> start = ik.middle_pose(body)
    >>> pose = ik.random_pose(body, 0, start, ["left_upper_arm", "left_forearm"])
    >>> goal = body.forward_kinematics(pose)[1][body.index("left_hand")]
    >>> run = ik.solve(body, start, "left_hand", goal, "ccd", "left_upper_arm")
    >>> run.converged, run.residual <= 1e-6, run.iterations <= ik.BUDGETS["ccd"]
    (True, True, True)
    >>> ik.solve(body, start, "left_hand", goal, restarts=-1)
    Traceback (most recent call last):
    ...
    ValueError: restarts must be a non-negative integer, got -1
    """
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}: expected one of {', '.join(METHODS)}")
    goal = as_float_array(target, "target", (3,))
    if goal.shape != (3,):
        raise ValueError(f"target must be one point (3,), got shape {goal.shape}")
    budget = BUDGETS[method] if max_iterations is None else max_iterations
    for name, count in (("max_iterations", budget), ("restarts", restarts)):
        if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 0:
            raise ValueError(f"{name} must be a non-negative integer, got {count!r}")
    for name, value in (("tolerance", tolerance), ("damping", damping), ("max_step", max_step)):
        number = isinstance(value, (int, float, np.number)) and not isinstance(value, bool)
        if not (number and np.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    chosen = _extensions(extensions)
    turn = None
    if target_rotation is not None:
        if method not in ("dls", "dls-euler"):
            raise ValueError(f"target_rotation needs method 'dls' or 'dls-euler', not {method!r}")
        turn = Quaternion(target_rotation)
        if turn.shape != ():
            raise ValueError(f"target_rotation must be one rotation, got shape {turn.shape}")
        turn = turn.normalized().array
    chain, indices, pose = _setup(skeleton, local_rotations, end_joint, root_joint)
    reachable = _reach(chain, goal, tolerance)[0]
    starts = np.random.default_rng(_RESTART_SEED)
    attempts: list[tuple[_Run, list[float]]] = []
    start, spent = pose[indices], 0
    while True:
        run = _Run(chain, start, goal, turn, turn is not None, method == "dls-euler", chosen)
        may_restart = reachable and len(attempts) < restarts
        history = _attempt(run, _stepper(method, run, damping, max_step), tolerance,
                           budget - spent, may_restart)
        attempts.append((run, history))
        spent += len(history) - 1
        if history[-1] <= tolerance or spent >= budget or not may_restart:
            break
        start = _random_start(chain, run, starts)
    return _result(skeleton, attempts, indices, pose, tolerance, method, reachable)


def _extensions(extensions: object) -> frozenset[str]:
    """``solve``'s ``extensions`` as a set of names of :data:`EXTENSIONS`."""
    if isinstance(extensions, (bool, np.bool_)):
        return frozenset(EXTENSIONS) if extensions else frozenset()
    if isinstance(extensions, str) or not isinstance(extensions, Collection):
        raise TypeError(
            f"extensions must be True, False or a collection of names, got {extensions!r}"
        )
    unknown = [name for name in extensions if name not in EXTENSIONS]
    if unknown:
        raise ValueError(
            f"unknown extensions {unknown!r}: expected names from {', '.join(EXTENSIONS)}"
        )
    return frozenset(extensions)


def _stepper(method: str, run: _Run, damping: float, max_step: float) -> Callable[[], None]:
    """One iteration of ``method`` on ``run``."""
    if method == "ccd":
        return lambda: _ccd_iteration(run)
    if method == "fabrik":
        return lambda: _fabrik_iteration(run)
    return lambda: _dls_iteration(run, damping, max_step)


def _attempt(
    run: _Run, step: Callable[[], None], tolerance: float, budget: int, may_restart: bool
) -> list[float]:
    """Iterate from ``run``'s start; the residual before each iteration and after the last.

    Stops at the tolerance, at the budget, when no step lowers the residual (DLS), when it
    stalled (:func:`_stalled`), and — when a restart may follow — when it is slow
    (:func:`_slow`)."""
    history = [float(np.linalg.norm(run.error()))]
    while (
        history[-1] > tolerance
        and len(history) <= budget
        and not (run.stuck or _stalled(history, tolerance) or (may_restart and _slow(history)))
    ):
        step()
        if len(history) == 1 and _unmoved(run) and not run.stuck:
            _nudge(run)
        history.append(float(np.linalg.norm(run.error())))
    return history


def _unmoved(run: _Run) -> bool:
    """Whether the first iteration left every joint where it started: a start on a
    stationary point of the residual that is not a minimum — a straight chain with the target
    straight behind its root (every column of ``J`` ⊥ the error, every shortest arc
    undefined), which no first-order step leaves."""
    return bool(np.max(np.abs(run.positions - run.frames[0])) < 1e-12)


def _nudge(run: _Run) -> None:
    """Turn the moving joints by a small seeded parameter step (``_NUDGE`` rad, the same in
    every solve) within their limits: off a symmetric start, the residual has a slope."""
    sizes = [len(run.angles[i]) if i in run.angles else 3 for i in run.moving]
    step = _NUDGE * np.random.default_rng(_RESTART_SEED).normal(size=sum(sizes))
    run.local, run.angles = _stepped(run, run.local, run.angles, sizes, step)
    run.sweeps.clear()  # CCD's Aitken jumps extrapolate the sweeps after the nudge only
    run.refresh(record=False)
    run.frames[-1] = run.positions.copy()  # the iteration's frame is where the nudge left it


def _stalled(history: list[float], tolerance: float) -> bool:
    """No real progress over the last ``_STALL_WINDOW`` iterations."""
    return len(history) > _STALL_WINDOW and (
        history[-_STALL_WINDOW - 1] - history[-1] < 1e-2 * tolerance
    )


def _slow(history: list[float]) -> bool:
    """The residual fell by less than the factor ``1 / _SLOW`` (2) over the last
    ``_SLOW_WINDOW`` (5) iterations. Single runs that converge shrink it faster almost
    everywhere: of 60 random targets of the humanoid's arm per chain (shoulder, clavicle;
    ``random_pose`` seeds 0 and 1), some five iterations fell short of ×2 in 6 of the 229
    converging CCD runs, 8 of 239 DLS, 3 of 222 FABRIK; runs that miss stall or creep.
    Cutting a converging run costs a restart, not the convergence (with restarts every one
    of those targets converges)."""
    return len(history) > _SLOW_WINDOW and history[-1] > _SLOW * history[-_SLOW_WINDOW - 1]


def _random_start(chain: _Chain, run: _Run, rng: np.random.Generator) -> np.ndarray:
    """``run``'s start with its moving joints at angles drawn uniformly from their boxes
    (as :func:`random_pose`): the next start pose of a restart."""
    start = run.local.copy()
    for i in run.moving:
        start[i] = _drawn(chain.joints[i], rng)
    return start


def _drawn(joint: Joint, rng: np.random.Generator) -> np.ndarray:
    """A rotation of ``joint`` at angles drawn uniformly from its box, as an array."""
    return joint.rotation(rng.uniform(*joint.box())).array


def _reach(chain: _Chain, goal: np.ndarray, tolerance: float) -> tuple[bool, float, float]:
    """Whether ``goal`` is within the chain's length of the root joint; distance, length."""
    length = float(np.sum(np.linalg.norm(chain.offsets[1:], axis=-1)))
    distance = float(np.linalg.norm(goal - chain.base_position))
    return distance <= length + tolerance, distance, length


def _result(
    skeleton: Skeleton,
    attempts: list[tuple[_Run, list[float]]],
    indices: list[int],
    pose: np.ndarray,
    tolerance: float,
    method: str,
    reachable: bool,
) -> Result:
    """The best attempt's pose (the lowest final residual, the first of equals), with the
    history, singular values and frames of all attempts one after the other."""
    best, best_history = min(attempts, key=lambda attempt: attempt[1][-1])
    pose[indices] = best.local
    history = attempts[0][1] + [r for _, later in attempts[1:] for r in later[1:]]
    frames = [frame for run, _ in attempts for frame in run.frames]
    if best is not attempts[-1][0]:
        frames.append(best.positions.copy())  # the best pose again: the last frame
    residual, iterations = best_history[-1], len(history) - 1
    converged = residual <= tolerance
    restarts = len(attempts) - 1
    after = f" ({restarts} restart{'s' * (restarts > 1)})" if restarts else ""
    if not reachable:
        _, distance, length = _reach(best.chain, best.target, tolerance)
        message = (
            f"target out of reach: {distance:.4g} from the root joint, chain length "
            f"{length:.4g}; the chain is stretched toward it (residual {residual:.3g})"
        )
    elif converged:
        message = f"converged to {residual:.3g} in {iterations} iterations{after}"
    else:
        message = (
            f"not converged: residual {residual:.3g} after {iterations} iterations{after} "
            "(joint limits, a singularity or a local minimum)"
        )
    singular = None
    if method.startswith("dls"):
        singular = np.array([s for run, _ in attempts for s in run.singular_values])
    residuals, frames = np.array(history), np.array(frames)
    for array in (residuals, singular, frames):  # a frozen result: its arrays read-only too
        if array is not None:
            array.flags.writeable = False
    return Result(
        rotations=Quaternion.wrap(pose),
        iterations=iterations,
        residual=residual,
        converged=converged,
        reachable=reachable,
        message=message,
        history=residuals,
        singular_values=singular,
        frames=frames,
        chain=tuple(indices),
        method=method,
        restarts=restarts,
    )


# ---- poses to start from and to aim at ----------------------------------------------------


def middle_pose(skeleton: Skeleton) -> Quaternion:
    """Every joint at the middle of its angle box: a bent, allowed pose to start from."""
    _require_skeleton(skeleton)
    return Quaternion(
        np.stack([j.rotation(np.mean(j.box(), axis=0)).array for j in skeleton.joints])
    )


def random_pose(
    skeleton: Skeleton,
    rng: np.random.Generator | int,
    start: Quaternion | None = None,
    joints: list[str | int] | None = None,
) -> Quaternion:
    """``start`` (default: the rest pose) with ``joints`` (names or indices; default: all) at
    angles drawn uniformly from their boxes: an allowed pose, whose forward kinematics gives
    reachable targets (tests, benchmark, chapter 10)."""
    _require_skeleton(skeleton)
    rng = np.random.default_rng(rng)
    pose = np.array((skeleton.rest_pose() if start is None else Quaternion(start)).array)
    if pose.shape != (len(skeleton), 4):
        raise ValueError(f"expected a start pose ({len(skeleton)},), got {pose.shape[:-1]}")
    for j in range(len(skeleton)) if joints is None else map(skeleton.index, joints):
        pose[j] = _drawn(skeleton.joints[j], rng)
    return Quaternion(pose)
