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
  (:meth:`qanim.ik.ccd.CCD.aitken`); every third FABRIK iteration the forward pass heads for the
  extrapolation of the last three positions (:func:`qanim.ik.fabrik.aitken`). Near a nearly straight
  solution both shrink the error by a factor close to 1 per iteration; the jump goes to
  where that geometric sequence ends.
* ``"active-set"`` — in DLS, a limit the joint is on and the step would push beyond is taken
  out of ``J`` and the step solved again, ``J ← J P`` with ``P`` the projector onto the
  directions it leaves free: an angle at an end of its box loses its column; a cone joint on
  its cone's edge or at an end of its twist range, and in ``"dls"`` a ball joint with an
  Euler angle at an end of its box (:meth:`qanim.joints.Joint.limit_normals`), loses the
  outward normal of that limit in its rotation vector, so the step slides along the limit
  instead of leaving the allowed set and being pulled back.
* ``"hinge-twist"`` — in FABRIK, a joint above a hinge also turns about its own bone so that
  the hinge's plane passes through the point after the hinge: the shortest arc never twists,
  and without this the elbow's plane stays where it started.
* ``"lay-blocked"`` — in FABRIK, a hinge or universal joint that could not aim its bone (a
  limit, or a plane the twist limit kept off the point) is placed, in the next forward pass,
  along the direction it allows, so that the joints above it move instead.

Restarts (below) are a fourth addition, set by ``restarts``.

**The package.** :mod:`qanim.ik.chain` holds the chain, one run's pose and the float math of
the hot loops; :mod:`qanim.ik.ccd`, :mod:`qanim.ik.dls` and :mod:`qanim.ik.fabrik` one solver
each, a subclass of that pose with its own records; this module is the entry point. A joint
says how the solvers move it (:attr:`qanim.joints.Joint.ik_motions`): no solver asks which
kind it is.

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
iteration moved nothing is nudged off it (:meth:`qanim.ik.chain.ChainPose.nudge`, a small
seeded turn within the limits), with or without restarts.

**Unreachable targets** (farther from the root joint than the chain is long) are not an
error: the solvers stretch the chain toward the target and the result says so.
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from qanim import _kernels as kernels
from qanim._validate import as_float_array
from qanim.ik.ccd import CCD
from qanim.ik.chain import SEED, Chain, ChainPose, chain_of, hinge_step, require_skeleton
from qanim.ik.dls import DLS, columns, jacobian
from qanim.ik.fabrik import FABRIK, fabrik_passes
from qanim.joints import Joint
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
    chain, indices, pose = chain_of(skeleton, local_rotations, end_joint, root_joint)
    identity = np.array([1.0, 0.0, 0.0, 0.0])
    turn = identity if orientation else None
    run = ChainPose(chain, pose[indices], np.zeros(3), turn, orientation, frozenset(), euler)
    return jacobian(run, columns(run))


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
    return hinge_step(a, u, v)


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
    chain, indices, pose = chain_of(skeleton, local_rotations, end_joint, root_joint)
    reachable = chain.reach(goal, tolerance)[0]
    starts = np.random.default_rng(SEED)  # the same start poses in every solve
    attempts: list[tuple[ChainPose, list[float]]] = []
    start, spent = pose[indices], 0
    while True:
        run = _run(method, chain, start, goal, turn, chosen, damping, max_step)
        may_restart = reachable and len(attempts) < restarts
        history = _attempt(run, tolerance, budget - spent, may_restart)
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


def _run(
    method: str,
    chain: Chain,
    start: np.ndarray,
    goal: np.ndarray,
    turn: np.ndarray | None,
    extensions: frozenset[str],
    damping: float,
    max_step: float,
) -> ChainPose:
    """A run of ``method`` from the local rotations ``start`` of the chain."""
    args = (chain, start, goal, turn, turn is not None, extensions)
    if method == "ccd":
        return CCD(*args)
    if method == "fabrik":
        return FABRIK(*args)
    return DLS(*args, euler=method == "dls-euler", damping=damping, max_step=max_step)


def _attempt(run: ChainPose, tolerance: float, budget: int, may_restart: bool) -> list[float]:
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
        run.iterate()
        if len(history) == 1 and run.unmoved() and not run.stuck:
            run.nudge()
        history.append(float(np.linalg.norm(run.error())))
    return history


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


def _random_start(chain: Chain, run: ChainPose, rng: np.random.Generator) -> np.ndarray:
    """``run``'s start with its moving joints at angles drawn uniformly from their boxes
    (as :func:`random_pose`): the next start pose of a restart."""
    start = run.local.copy()
    for i in run.moving:
        start[i] = _drawn(chain.joints[i], rng)
    return start


def _drawn(joint: Joint, rng: np.random.Generator) -> np.ndarray:
    """A rotation of ``joint`` at angles drawn uniformly from its box, as an array."""
    return joint.rotation(rng.uniform(*joint.box())).array


def _result(
    skeleton: Skeleton,
    attempts: list[tuple[ChainPose, list[float]]],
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
        _, distance, length = best.chain.reach(best.target, tolerance)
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
    if isinstance(best, DLS):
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
    require_skeleton(skeleton)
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
    require_skeleton(skeleton)
    rng = np.random.default_rng(rng)
    pose = np.array((skeleton.rest_pose() if start is None else Quaternion(start)).array)
    if pose.shape != (len(skeleton), 4):
        raise ValueError(f"expected a start pose ({len(skeleton)},), got {pose.shape[:-1]}")
    for j in range(len(skeleton)) if joints is None else map(skeleton.index, joints):
        pose[j] = _drawn(skeleton.joints[j], rng)
    return Quaternion(pose)
