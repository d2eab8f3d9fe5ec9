"""Typed joints with 0 to 3 rotational degrees of freedom, and their limits (chapters 02, 07).

One small frozen class per kind, all behind the :class:`Joint` interface (``dof``,
``rotation(angles, degrees=False)``, ``limit(q)``); make them with the constructors
:meth:`Joint.hinge`, :meth:`Joint.universal`, :meth:`Joint.ball`, :meth:`Joint.cone` and
:meth:`Joint.fixed`:

* :class:`Hinge` — 1 DOF (knee, elbow): ``R_axis(a)`` with ``a`` in a range;
* :class:`Universal` — 2 DOF (wrist): ``R_l0(a) R_l1(b)`` (intrinsic), each in a range;
* :class:`Ball` — 3 DOF (shoulder, hip) limited per Euler angle of an intrinsic order;
* :class:`ConeTwist` — 3 DOF: the bone stays in a cone and its twist in a range
  (quaternion constraints, :mod:`qanim.constraints`);
* :class:`Fixed` — no rotation.

**Units.** The classes store radians, like the rest of the library. The constructors take
angles as a person types them and *require* the keyword ``degrees``: ``Joint.hinge("Y", 0,
150, degrees=True)``. There is no default because there is no safe one: the constructors
worked in degrees before, and a silent switch to radians would turn 150° into 150 rad.
Limits are checked in the unit typed, and a ``ValueError`` shows them in it: finite, ``low ≤
high``, each within a turn of zero (a cone's twist within a half turn) and each range at
most one turn wide (a wider one would allow some rotations twice). Radians past those bounds
that would fit as degrees get the advice to pass ``degrees=True``.

**Limits.** For the hinge, universal and ball joints, :meth:`Joint.limit` returns the
**nearest** allowed rotation, by rotation angle: the ``R(a)``, ``a`` in the box of angle
ranges, that maximises ``|⟨q, q(a)⟩|`` (the angle between two rotations is
``2 acos |⟨q₁, q₂⟩|``). Clamping the angles of *one* Euler representative of ``q`` is not
enough: ``q`` has two (``(a, b, c)`` and ``(a + π, π − b, c + π)`` for Tait–Bryan orders,
``(a + π, −b, c + π)`` for proper Euler orders, each up to 2π), and even the better clamped
one is in general not the nearest, because the angle box is not a ball in rotation space.
The nearest point is found in closed form among a few candidates. Two facts make it
possible. (1) With all angles but one fixed, ``|⟨q, L q_k(φ) R⟩| = |p_w cos φ/2 + p_k sin φ/2|``
for ``p = L* q R*``: a hinge problem, whose best φ in a range is the twist ``2 atan2(p_k, p_w)``
clamped around the circle (:func:`qanim.constraints.clamp_angle`) — one local maximum per
turn. (2) With two angles free, the best inner one for each outer angle ``a`` gives
``max² = α + β cos a + γ sin a`` (``p`` is linear in ``cos a/2, sin a/2``), so the outer
angle's best is ``atan2(γ, β)``. A ``q`` outside a ball joint's box has its nearest point on
the box's boundary (a universal joint cannot reach most ``q``, and its nearest point may lie
inside): on a face, at the face's critical point (2), or on an edge, at a clamped twist (1).
The candidates are therefore every edge (all angles but one at a bound, that one by (1)) and
every face's critical point ((2), then (1); for a universal joint the whole box is the face)
— 18 for a ball joint, 5 for a universal joint, all allowed; the closest wins. No search,
no iteration: 1.3 ms CPU for one rotation, where the former multi-start coordinate ascent
took 5–15 ms, and never farther (by more than 3e-14°) than it or the dense search over
random rotations, all 12 orders and random ranges (``tests/test_joints.py``). For a hinge
(1) is the whole answer. A pose the joint allows (one of its two clamped Euler
representatives is itself) is returned as is.
:func:`nearest_by_search` is the brute-force reference the tests and chapter 07 compare with.

The cone+twist joint uses the animators' clamp instead (its docstring says exactly what it
does); chapter 07 measures how far it lands from the nearest allowed rotation.

**Inverse kinematics.** Each kind declares how :mod:`qanim.ik` moves it,
:attr:`Joint.ik_motions` (its default first): by a **rotation vector** (a step
``q ← q · exp(δ/2)``, then :meth:`Joint.limit`; :meth:`Joint.allows` is the quick test
that skips the limit, :meth:`Joint.limit_normals` the limits a step slides along) or through
its **own angles** about its ``axes`` (clamped to :meth:`Joint.box`;
:meth:`Hinge.allowed_angles` reads them off a rotation). A new kind is a class here: the
solvers use nothing else of it (chapter 10).
"""

from __future__ import annotations

import math
import warnings
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from qanim import _kernels as kernels
from qanim import constraints, euler
from qanim._validate import as_float_array
from qanim.quaternion import Quaternion

__all__ = ["Ball", "ConeTwist", "Fixed", "Hinge", "Joint", "Universal", "nearest_by_search"]

_LETTERS = "XYZ"
_ALLOWED = 1e-10  # a pose within this angle (rad) of its clamped representative is allowed
_IN_BOX = 1e-9  # allows: angles within this (rad) past their box count as in it
_EDGE = 1e-7  # limit_normals: a rotation this near (rad) a limit of it is on that limit


def _degrees_flag(degrees: object) -> bool:
    if not isinstance(degrees, (bool, np.bool_)):
        raise TypeError(f"degrees must be True or False, got {degrees!r}")
    return bool(degrees)


def _flat(values: ArrayLike, name: str, finite: bool = True) -> np.ndarray:
    array = np.atleast_1d(as_float_array(values, name, finite=finite))
    if array.ndim != 1:
        raise ValueError(f"{name} must be a number or a flat sequence, got shape {array.shape}")
    return array


def _shown(values: np.ndarray, degrees: bool) -> str:
    """Angles as the user typed them: ``150.0°`` in degrees, ``2.6`` in radians."""
    text = [f"{float(v)!r}°" if degrees else repr(float(v)) for v in np.ravel(values)]
    return text[0] if len(text) == 1 else "(" + ", ".join(text) + ")"


def _limits(
    low: ArrayLike,
    high: ArrayLike,
    count: int,
    degrees: bool,
    *,
    bound: float = 2 * np.pi,
    names: tuple[str, str] = ("low", "high"),
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Limits typed by a person, checked in the unit they typed (:func:`_check_range`), as
    tuples of radians."""
    in_degrees = _degrees_flag(degrees)
    lo, hi = _flat(low, names[0]), _flat(high, names[1])
    _check_range(lo, hi, count, bound, names=names, degrees=in_degrees, advise=True)
    if in_degrees:
        lo, hi = np.deg2rad(lo), np.deg2rad(hi)
    return tuple(float(v) for v in lo), tuple(float(v) for v in hi)


def _check_range(
    low: ArrayLike,
    high: ArrayLike,
    count: int,
    bound: float,
    *,
    names: tuple[str, str] = ("low", "high"),
    degrees: bool = False,
    advise: bool = False,
) -> None:
    """``count`` finite ranges ``low ≤ high ≤ low + one turn`` within ``[−bound, bound]``
    (``bound`` in radians), or ``ValueError`` in the unit the user typed (degrees or
    radians). ``advise``: suggest ``degrees=True`` when radians were given that would be
    valid limits in degrees (the constructors; the classes themselves take radians)."""
    lo, hi = np.array(low, float), np.array(high, float)
    got = f"got {names[0]}={_shown(lo, degrees)} and {names[1]}={_shown(hi, degrees)}"
    if lo.shape != (count,) or hi.shape != (count,):
        raise ValueError(
            f"{names[0]} and {names[1]} must hold {count} angle(s) each: expected {count} "
            f"ranges low ≤ high, {got}"
        )
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        raise ValueError(f"joint limits must be finite numbers, {got}")
    if np.any(lo > hi):
        raise ValueError(f"expected ranges {names[0]} ≤ {names[1]}, {got} (inverted)")
    if degrees:  # compared as typed
        turn, limit, slack = 360.0, np.rad2deg(bound), 0.0
        interval, width = f"[−{limit:g}°, {limit:g}°]", "360°"
    else:
        turn, limit, slack = 2 * np.pi, bound, 1e-12
        interval, width = f"[−{limit:.4g}, {limit:.4g}] radians", "2π"
    if np.any(np.abs(lo) > limit + slack) or np.any(np.abs(hi) > limit + slack):
        as_degrees = np.all(np.abs(np.concatenate([lo, hi])) <= np.rad2deg(bound))
        hint = _degrees_hint(advise and not degrees and as_degrees)
        raise ValueError(f"joint limits must lie in {interval}, {got}{hint}")
    if np.any(hi - lo > turn + slack):
        raise ValueError(
            f"a joint range must be at most one turn ({width}) wide, {got}: a wider range "
            "would allow some rotations twice"
        )


def _check_cone(cone: np.ndarray, *, degrees: bool = False, advise: bool = False) -> None:
    """One ``cone_angle`` in ``[0, π]`` (``[0°, 180°]``), or ``ValueError`` in the user's unit."""
    if cone.shape != (1,):
        raise ValueError(f"cone_angle must be one angle, got {_shown(cone, degrees)}")
    angle = float(cone[0])
    if not 0 <= angle <= (180.0 if degrees else np.pi):
        expected = "[0°, 180°]" if degrees else "[0, π] radians"
        hint = _degrees_hint(advise and not degrees and 0 <= angle <= 180)
        raise ValueError(f"cone_angle must be in {expected}, got {_shown(cone, degrees)}{hint}")


def _degrees_hint(applies: bool) -> str:
    """The advice for radians that look like degrees, where it applies."""
    return ": angles typed in degrees need degrees=True" if applies else ""


def _angles(angles: ArrayLike, dof: int, kind: str, degrees: bool) -> np.ndarray:
    a = as_float_array(angles, f"{kind} joint angles")
    if a.shape[-1:] != (dof,):
        raise ValueError(f"a {kind} joint takes {dof} angles (..., {dof}), got shape {a.shape}")
    return np.deg2rad(a) if _degrees_flag(degrees) else a


class Joint(ABC):
    """The interface of every joint kind; build joints with the constructors below.

    ``dof`` counts the angles of :meth:`rotation`; :meth:`limit` maps rotations to allowed
    ones (the module docstring says how, per kind). Angles are radians unless
    ``degrees=True``; the constructors require ``degrees`` (module docstring: units).

    >>> elbow = Joint.hinge("Y", 0, 150, degrees=True)
    >>> bent = elbow.limit(elbow.rotation([200], degrees=True))  # 50° past its stop
    >>> round(float(np.rad2deg(bent.angle())), 9)
    150.0
    """

    kind: ClassVar[str]
    ik_motions: ClassVar[tuple[str, ...]] = ("rotation vector",)
    """How :mod:`qanim.ik` may move the joint, its default first: ``"rotation vector"``
    (``q ← q · exp(δ/2)``, then :meth:`limit`) or ``"angles"`` (its own angles about its
    ``axes``, clamped to :meth:`box`; the joint then has ``axes`` and ``allowed_angles``).
    ``"dls-euler"`` takes ``"angles"`` wherever a joint offers it."""

    @property
    @abstractmethod
    def dof(self) -> int:
        """Rotational degrees of freedom: 0, 1, 2 or 3."""

    @abstractmethod
    def rotation(self, angles: ArrayLike, degrees: bool = False) -> Quaternion:
        """The rotations ``(...)`` of joint angles ``(..., dof)`` (for sliders and poses)."""

    @abstractmethod
    def limit(self, q: Quaternion) -> Quaternion:
        """An allowed rotation for each of ``q`` (module docstring: which one, per kind)."""

    @abstractmethod
    def box(self) -> tuple[np.ndarray, np.ndarray]:
        """The box ``(low, high)`` of :meth:`rotation`'s angles that the joint allows."""

    def allows(self, q: np.ndarray) -> bool:
        """Whether the joint allows the unit rotation ``q`` ``(4,)``: :meth:`limit` keeps it
        (the kinds below answer without the limit, in floats, for the IK solvers)."""
        held = self.limit(Quaternion.wrap(q)).array
        return bool(_angle_between(q, held) <= _ALLOWED)

    def limit_normals(self, q: np.ndarray, delta: np.ndarray) -> list[np.ndarray]:
        """Outward normals, in rotation-vector space (``q ← q · exp(δ/2)``), of the limits
        unit ``q`` lies on and the step ``delta`` pushes beyond: the directions DLS's active
        set removes from the step (:mod:`qanim.ik`). None unless a kind says otherwise."""
        return []

    @staticmethod
    def hinge(axis: str, low: float, high: float, *, degrees: bool) -> Hinge:
        """1 DOF about ``axis`` ("X", "Y" or "Z") with the angle in ``[low, high]``."""
        return Hinge(axis, *_limits(low, high, 1, degrees))

    @staticmethod
    def universal(axes: str, low: ArrayLike, high: ArrayLike, *, degrees: bool) -> Universal:
        """2 DOF: ``R_axes[0](a) R_axes[1](b)`` (the second axis turned by the first)."""
        return Universal(axes, *_limits(low, high, 2, degrees))

    @staticmethod
    def ball(order: str, low: ArrayLike, high: ArrayLike, *, degrees: bool) -> Ball:
        """3 DOF limited per Euler angle of the intrinsic ``order`` (e.g. "ZYX")."""
        return Ball(order, *_limits(low, high, 3, degrees))

    @staticmethod
    def cone(
        bone: ArrayLike, cone_angle: float, twist_low: float, twist_high: float, *, degrees: bool
    ) -> ConeTwist:
        """3 DOF: the bone within ``cone_angle`` of its rest direction ``bone``, the twist
        about it in ``[twist_low, twist_high]``."""
        in_degrees = _degrees_flag(degrees)
        cone = _flat(cone_angle, "cone_angle")
        _check_cone(cone, degrees=in_degrees, advise=True)
        (low,), (high,) = _limits(
            twist_low, twist_high, 1, in_degrees, bound=np.pi, names=("twist_low", "twist_high")
        )
        cone_radians = float(np.deg2rad(cone[0]) if in_degrees else cone[0])
        return ConeTwist(tuple(as_float_array(bone, "bone", (3,))), cone_radians, low, high)

    @staticmethod
    def fixed() -> Fixed:
        """No rotation (an end effector, or a rigid attachment)."""
        return Fixed()


@dataclass(frozen=True)
class _AxesJoint(Joint):
    """A joint turning about named axes in order, ``R = R_l0(a0) R_l1(a1) …``, each angle in
    its range (radians); its :meth:`limit` is the nearest allowed rotation."""

    axes: str
    low: tuple[float, ...]
    high: tuple[float, ...]

    def __post_init__(self) -> None:
        if not isinstance(self.axes, str) or any(a not in _LETTERS for a in self.axes):
            raise ValueError(
                f"a {self.kind} joint needs axis letters from X, Y, Z, got {self.axes!r}"
            )
        self._check_axes()
        low, high = _flat(self.low, "low", False), _flat(self.high, "high", False)
        _check_range(low, high, len(self.axes), 2 * np.pi)
        object.__setattr__(self, "low", tuple(map(float, low)))
        object.__setattr__(self, "high", tuple(map(float, high)))

    @abstractmethod
    def _check_axes(self) -> None: ...

    ik_motions: ClassVar[tuple[str, ...]] = ("angles",)

    @property
    def dof(self) -> int:
        return len(self.axes)

    @property
    def euler_order(self) -> str:
        """The axes completed to an Euler order by the letters they miss (a ball's own order)."""
        return (
            self.axes
            if self.dof == 3
            else self.axes + "".join(a for a in _LETTERS if a not in self.axes)
        )

    def allows(self, q: np.ndarray) -> bool:
        return self.allowed_angles(q) is not None

    def allowed_angles(self, q: np.ndarray) -> np.ndarray | None:
        """The joint's angles ``(dof,)`` of unit ``q`` ``(4,)`` if they lie in its box, else
        ``None``.

        ``q`` is decomposed in the joint's order (completed with the missing axes for 1 and
        2 DOF, whose extra angles must vanish); both Euler representatives are tried. A
        hinge needs no decomposition: ``q = ±(cos θ/2, sin θ/2 e)`` exactly when it is
        allowed.
        """
        low, high = self.box()
        if self.dof == 1:
            k = 1 + _LETTERS.index(self.axes)
            if abs(q[1]) + abs(q[2]) + abs(q[3]) - abs(q[k]) > _IN_BOX:
                return None
            found = _on_circle(2 * math.atan2(q[k], q[0]), low[0], high[0])
            return None if found is None else np.array([found])
        order = self.euler_order
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", euler.GimbalLockWarning)
            a, b, c = euler.matrix_angles(kernels.unit_matrices(q[None])[0], order).tolist()
        middle = -b if order[0] == order[2] else math.pi - b
        for angles in ((a, b, c), (a + math.pi, middle, c + math.pi)):
            found = [_on_circle(x, lo, hi) for x, lo, hi in zip(angles, low, high)]
            extra = [_on_circle(x, 0.0, 0.0) for x in angles[self.dof :]]
            if None not in found and None not in extra:
                return np.array(found)
        return None

    def rotation(self, angles: ArrayLike, degrees: bool = False) -> Quaternion:
        """``q_l0(a0) q_l1(a1) …`` of angles ``(..., dof)``."""
        angles = _angles(angles, self.dof, self.kind, degrees)
        return Quaternion.wrap(kernels.axes_rotation(self.axes, angles))

    def box(self) -> tuple[np.ndarray, np.ndarray]:
        return np.array(self.low), np.array(self.high)

    def limit(self, q: Quaternion) -> Quaternion:
        """The nearest allowed rotation to each ``q`` (module docstring: the candidates).

        Allowed poses are returned unchanged (normalised); the result has ``⟨q, limit(q)⟩ ≥ 0``.
        """
        unit = Quaternion(q).normalized()
        flat = unit.array.reshape(-1, 4)
        low, high = self.box()
        clamped = constraints.clamp_angle(self._representatives(flat), low, high)
        distance = _angle_between(flat[:, None], kernels.axes_rotation(self.axes, clamped))
        outside = np.flatnonzero(np.all(distance > _ALLOWED, axis=-1))  # the others stay
        result = flat.copy()
        if outside.size:
            away = flat[outside]
            # a hinge's clamped twist is its nearest; the others compare their candidates
            candidates = clamped[outside, :1] if self.dof == 1 else self._candidates(away)
            turned = kernels.axes_rotation(self.axes, candidates)
            closeness = np.abs(np.sum(turned * away[:, None], axis=-1))
            held = turned[np.arange(len(away)), np.argmax(closeness, axis=-1)]
            flip = np.sum(held * away, axis=-1, keepdims=True) < 0
            result[outside] = np.where(flip, -held, held)
        return Quaternion.wrap(result.reshape(unit.shape + (4,)))

    def _representatives(self, q: np.ndarray) -> np.ndarray:
        """Euler angles ``(N, R, dof)`` of the ``R`` representatives of each rotation."""
        if self.dof == 1:
            index = 1 + _LETTERS.index(self.axes)
            return (2 * np.arctan2(q[:, index], q[:, 0]))[:, None, None]
        order = self.euler_order
        with warnings.catch_warnings():  # at a lock either representative serves
            warnings.simplefilter("ignore", euler.GimbalLockWarning)
            a, b, c = np.moveaxis(Quaternion.wrap(q).to_euler(order), -1, 0)
        middle = -b if order[0] == order[2] else np.pi - b
        both = np.stack([np.stack([a, b, c], -1), np.stack([a + np.pi, middle, c + np.pi], -1)], 1)
        return both[..., : self.dof]

    def _candidates(self, q: np.ndarray) -> np.ndarray:
        """Allowed angles ``(N, C, dof)`` of a 2- or 3-DOF joint among which the nearest to
        each ``q`` is (module docstring): every edge of the box (all angles but one at a
        bound, that one optimal), and for each face (one angle at a bound for a ball joint;
        the whole box for a universal joint) the critical point of its two free angles."""
        low, high = self.box()
        n, dof = len(q), self.dof
        rows, free = [], []  # angles with the free angle's entry to be solved; which it is
        for m in range(dof):  # edges: the others at every combination of their bounds
            others = [k for k in range(dof) if k != m]
            for corner in np.ndindex(*(2,) * len(others)):
                angles = np.zeros(dof)
                angles[others] = [(low, high)[side][k] for side, k in zip(corner, others)]
                rows.append(angles)
                free.append(m)
        faces = self._face_points(q)  # (N, F, dof), the inner angle to be solved
        inner = [m for _, _, m in self._faces()]
        angles = np.concatenate([np.broadcast_to(np.array(rows), (n, len(rows), dof)), faces], 1)
        m = np.array(free + inner)
        return self._optimal(q, angles, m)

    def _faces(self) -> list[tuple[dict[int, int], int, int]]:
        """Faces ``(fixed {angle: 0 low / 1 high}, outer angle, inner angle)``."""
        if self.dof == 2:
            return [({}, 0, 1)]
        faces = []
        for k in range(3):
            outer, inner = [j for j in range(3) if j != k]
            faces += [({k: 0}, outer, inner), ({k: 1}, outer, inner)]
        return faces

    def _face_points(self, q: np.ndarray) -> np.ndarray:
        """For each face, the outer angle ``a*`` (clamped) at which the best inner angle does
        best: with the inner angle free, ``max |⟨q, …⟩|² = α + β cos a + γ sin a`` (its
        quaternion is linear in ``cos a/2, sin a/2``), largest at ``a* = atan2(γ, β)``."""
        low, high = self.box()
        n, faces = len(q), self._faces()
        angles = np.zeros((n, len(faces), 2, self.dof))  # outer angle 0 and π
        for f, (fixed, outer, _) in enumerate(faces):
            for k, side in fixed.items():
                angles[:, f, :, k] = (low, high)[side][k]
            angles[:, f, 1, outer] = np.pi
        inner = np.tile(np.repeat([m for _, _, m in faces], 2), n)
        p = self._reduced(np.repeat(q, 2 * len(faces), 0), angles.reshape(-1, self.dof), inner)
        p = p.reshape(n, len(faces), 2, 2)  # (w, inner component) at outer 0 and π
        first, second = p[:, :, 0], p[:, :, 1]
        beta = 0.5 * (np.sum(first**2, -1) - np.sum(second**2, -1))
        gamma = np.sum(first * second, -1)
        outer = np.array([o for _, o, _ in faces])
        best = constraints.clamp_angle(np.arctan2(gamma, beta), low[outer], high[outer])
        points = angles[:, :, 0].copy()
        points[:, np.arange(len(faces)), outer] = best
        return points

    def _reduced(self, q: np.ndarray, angles: np.ndarray, m: np.ndarray) -> np.ndarray:
        """``(p_w, p_m)`` ``(M, 2)`` of ``p = L* q R*``, ``L``/``R`` the turns before/after
        angle ``m`` of each row: ``⟨q, L q_m(φ) R⟩ = p_w cos φ/2 + p_m sin φ/2``."""
        half = 0.5 * angles
        identity = np.array([1.0, 0.0, 0.0, 0.0])
        factors = []  # q_k(angle k) where it lies before (left) or after (right) angle m
        for k, letter in enumerate(self.axes):
            factor = np.zeros(q.shape)
            factor[:, 0] = np.cos(half[:, k])
            factor[:, 1 + _LETTERS.index(letter)] = np.sin(half[:, k])
            factors.append(factor)
        left = np.where((0 < m)[:, None], factors[0], identity)  # the last is never before
        for k in range(1, self.dof - 1):
            left = kernels.multiply(left, np.where((k < m)[:, None], factors[k], identity))
        right = np.where((self.dof - 1 > m)[:, None], factors[-1], identity)  # not the first
        for k in range(self.dof - 2, 0, -1):
            right = kernels.multiply(np.where((k > m)[:, None], factors[k], identity), right)
        p = kernels.multiply(kernels.multiply(kernels.conjugate(left), q), kernels.conjugate(right))
        component = 1 + np.array([_LETTERS.index(a) for a in self.axes])[m]
        return np.stack([p[:, 0], p[np.arange(len(p)), component]], -1)

    def _optimal(self, q: np.ndarray, angles: np.ndarray, m: np.ndarray) -> np.ndarray:
        """``angles`` ``(N, C, dof)`` with angle ``m[c]`` of candidate ``c`` replaced by its
        best value given the others: the clamped twist ``2 atan2(p_m, p_w)`` (a hinge)."""
        n, count, dof = angles.shape
        rows = np.tile(m, n)
        p = self._reduced(np.repeat(q, count, 0), angles.reshape(-1, dof), rows)
        low, high = self.box()
        twist = constraints.clamp_angle(2 * np.arctan2(p[:, 1], p[:, 0]), low[rows], high[rows])
        out = angles.reshape(-1, dof).copy()
        out[np.arange(len(out)), rows] = twist
        return out.reshape(n, count, dof)


def _on_circle(angle: float, low: float, high: float) -> float | None:
    """``angle`` or ``angle ± 2πk`` if it lies in ``[low, high]`` (within ``_IN_BOX``)."""
    for turns in (0, 1, -1, 2, -2):
        shifted = angle + 2 * math.pi * turns
        if low - _IN_BOX <= shifted <= high + _IN_BOX:
            return shifted
    return None


def _swing_twist(w: float, along: float) -> tuple[float, float, float]:
    """Swing and twist angles of a unit ``q = (w, v)`` with ``along = v·b`` for the unit bone
    ``b``, and the twist part's length ``c``: with ``q = s·t``
    (:func:`qanim.constraints.swing_twist`), ``t ∝ (w, (v·b) b)`` has length
    ``c = √(w² + (v·b)²)`` and the swing's half-angle cosine is ``c``: swing
    ``2 atan2(√(1 − c²), c)``; twist ``2 atan2(v·b, w)`` on the sign with ``w ≥ 0``."""
    if w < 0:
        w, along = -w, -along
    twist_part = math.hypot(w, along)
    swing = 2 * math.atan2(math.sqrt(max(0.0, 1.0 - twist_part**2)), twist_part)
    return swing, 2 * math.atan2(along, w), twist_part


def _angle_between(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Rotation angle of ``p* q`` (accurate for tiny angles), for unit ``p``, ``q``."""
    relative = kernels.multiply(kernels.conjugate(p), q)
    return 2 * np.arctan2(kernels.vector_norm(relative), np.abs(relative[..., 0]))


@dataclass(frozen=True)
class Hinge(_AxesJoint):
    """1 DOF: ``R_axis(a)``, ``a`` in ``[low, high]`` (radians). :meth:`limit` is the
    nearest allowed rotation: the twist of ``q`` about the axis, clamped around the circle
    (the distance to ``R_axis(φ)`` grows with how far φ is from the twist, on the circle)."""

    kind: ClassVar[str] = "hinge"

    def _check_axes(self) -> None:
        if len(self.axes) != 1:
            raise ValueError(f"a hinge joint needs 1 axis letter from X, Y, Z, got {self.axes!r}")


@dataclass(frozen=True)
class Universal(_AxesJoint):
    """2 DOF: ``R_l0(a) R_l1(b)`` about two different axes (intrinsic), each angle in its
    range (radians). :meth:`limit` is the nearest allowed rotation (module docstring)."""

    kind: ClassVar[str] = "universal"

    def _check_axes(self) -> None:
        if len(self.axes) != 2 or self.axes[0] == self.axes[1]:
            raise ValueError(f"a universal joint needs two different axes, got {self.axes!r}")


@dataclass(frozen=True)
class Ball(_AxesJoint):
    """3 DOF limited per intrinsic Euler angle of ``axes`` (an order such as "ZYX"), each in
    its range (radians). :meth:`limit` is the nearest allowed rotation (module docstring)."""

    kind: ClassVar[str] = "ball"
    ik_motions: ClassVar[tuple[str, ...]] = ("rotation vector", "angles")

    def _check_axes(self) -> None:
        if self.axes not in euler.ORDERS:
            raise ValueError(
                f"unknown Euler order {self.axes!r} for a ball joint: expected one of "
                f"{', '.join(euler.ORDERS)}"
            )

    def limit_normals(self, q: np.ndarray, delta: np.ndarray) -> list[np.ndarray]:
        """The box faces of the Euler angles (:meth:`Joint.limit_normals`).

        The angles ``θ`` turn about the axes ``e_l0``, ``R_l0(θ0) e_l1``, ``R_l0 R_l1 e_l2``
        (parent frame); in the joint's own frame they are the columns of
        ``A = R(q)ᵀ [axes]``, and a small ``δ`` changes the angles by ``A⁻¹ δ``: face ``k``'s
        normal is row ``k`` of ``A⁻¹`` (a pseudo-inverse at the lock, where no angle is well
        defined)."""
        angles = self.allowed_angles(q)
        if angles is None:  # rounding just outside: no face to slide along
            return []
        frame, axes = np.eye(3), []
        for letter, angle in zip(self.axes, angles.tolist()):
            axes.append(frame[:, _LETTERS.index(letter)])
            frame = frame @ kernels.axis_matrix(letter, angle)
        rows = np.linalg.pinv(kernels.unit_matrices(q[None])[0].T @ np.array(axes).T)
        low, high = self.box()
        change = rows @ delta
        held = ((angles >= high - _EDGE) & (change > 0)) | ((angles <= low + _EDGE) & (change < 0))
        return list(rows[held])


@dataclass(frozen=True)
class ConeTwist(Joint):
    """3 DOF: the bone within ``cone_angle`` of its rest direction, the twist in a range (radians).

    :meth:`rotation` takes ``(direction, swing, twist)``: a swing by ``swing`` about the axis
    perpendicular to the bone at angle ``direction`` around it, after a twist about the
    bone, ``q = swing · twist`` (:mod:`qanim.constraints`); the perpendicular at direction 0
    is ``bone × e`` for the coordinate axis ``e`` most perpendicular to the bone.

    :meth:`limit` is the animators' swing–twist clamp, **not** the nearest allowed rotation:
    it splits ``q = swing · twist``, shortens the swing to the cone along its own great
    circle (same swing axis), clamps the twist angle to its range around the circle, and
    multiplies them again. Allowed rotations are returned unchanged. Chapter 07 measures how
    far this lands from the nearest allowed rotation.
    """

    kind: ClassVar[str] = "cone"
    bone: tuple[float, float, float]
    cone_angle: float
    twist_low: float
    twist_high: float

    def __post_init__(self) -> None:
        if as_float_array(self.bone, "bone", (3,)).ndim != 1:
            raise ValueError(f"bone must be a non-zero 3-vector, got {self.bone!r}")
        object.__setattr__(self, "bone", tuple(map(float, kernels.unit_vector(self.bone, "bone"))))
        cone = _flat(self.cone_angle, "cone_angle", False)
        _check_cone(cone)
        names = ("twist_low", "twist_high")
        low, high = (_flat(getattr(self, name), name, False) for name in names)
        _check_range(low, high, 1, np.pi, names=names)
        for name, value in zip(("cone_angle", *names), (cone, low, high)):
            object.__setattr__(self, name, float(value[0]))

    @property
    def dof(self) -> int:
        return 3

    def allows(self, q: np.ndarray) -> bool:
        """The bone within the cone and the twist in its range, in floats (:func:`_swing_twist`)."""
        w, x, y, z = q.tolist()
        bx, by, bz = self.bone
        swing, twist, _ = _swing_twist(w, x * bx + y * by + z * bz)
        inside = _on_circle(twist, self.twist_low, self.twist_high) is not None
        return inside and swing <= self.cone_angle + _IN_BOX

    def limit_normals(self, q: np.ndarray, delta: np.ndarray) -> list[np.ndarray]:
        """The cone's edge and the ends of the twist range (:meth:`Joint.limit_normals`).

        With the bone ``b`` (the joint's frame) and ``R = R(q)``: the swing is the angle from
        ``b`` to ``R b``, and ``R(q exp(δ/2)) b ≈ R (b + δ × b)`` gives
        ``d cos(swing) = δ · (b × Rᵀ b)``, so the swing grows along ``(Rᵀ b) × b``. The twist
        ``τ = 2 atan2(v·b, w)`` (``q = (w, v)``, ``w ≥ 0``) changes by
        ``dτ = δ · (w (w b + b × v) + (v·b) v) / (w² + (v·b)²)``."""
        w, v = (q[0], q[1:]) if q[0] >= 0 else (-q[0], -q[1:])
        b = np.array(self.bone)
        along = v @ b
        swing, twist, twist_part = _swing_twist(w, along)
        high, low = twist >= self.twist_high - _EDGE, twist <= self.twist_low + _EDGE
        normals = []
        if swing >= self.cone_angle - _EDGE:
            grow = np.cross(kernels.unit_matrices(q[None])[0].T @ b, b)
            if grow @ delta > 0:
                normals.append(grow)
        if (high or low) and twist_part > 1e-12:  # at a swing of 180° no twist is defined
            turn = (w * (w * b + np.cross(b, v)) + along * v) / twist_part**2
            if (high and turn @ delta > 0) or (low and turn @ delta < 0):
                normals.append(turn)
        return normals

    def rotation(self, angles: ArrayLike, degrees: bool = False) -> Quaternion:
        """``swing(direction, swing) · twist(twist)`` of angles ``(..., 3)`` (class docstring)."""
        a = _angles(angles, 3, self.kind, degrees)
        bone = np.array(self.bone)
        side = kernels.unit_vector(np.cross(bone, np.eye(3)[np.argmin(np.abs(bone))]))
        around = kernels.rotate(kernels.axis_angle(bone, a[..., 0]), side)  # unit, ⟂ bone
        swing = kernels.axis_angle(around, a[..., 1])
        return Quaternion.wrap(kernels.multiply(swing, kernels.axis_angle(bone, a[..., 2])))

    def box(self) -> tuple[np.ndarray, np.ndarray]:
        return np.array([-np.pi, 0.0, self.twist_low]), np.array(
            [np.pi, self.cone_angle, self.twist_high]
        )

    def limit(self, q: Quaternion) -> Quaternion:
        """The swing–twist clamp (class docstring); allowed rotations are kept as they are.

        One decomposition for both clamps (what :func:`qanim.constraints.clamp_cone` then
        :func:`qanim.constraints.clamp_twist` compute, without splitting twice): twist
        ``t = (w, (v·b) b) / |·|`` with ``t_w ≥ 0`` (the identity at a half-turn swing),
        swing ``s = q t*`` with ``s_w ≥ 0``; the swing's angle ``θ = 2 atan2(|s_v|, s_w)``
        shortened to the cone, ``(cos(c/2), sin(c/2) s_v / |s_v|)``, times the twist rebuilt
        at its clamped angle.
        """
        unit = Quaternion(q).normalized()
        flat = unit.array.reshape(-1, 4)
        bone = np.array(self.bone)
        w, along = flat[:, 0], flat[:, 1:] @ bone
        length = np.hypot(w, along)
        degenerate = length < 1e-12  # a half-turn swing: the twist is the identity
        signed = np.where(degenerate, 1.0, np.where(w < 0, -length, length))
        twist_w = np.where(degenerate, 1.0, w / signed)
        twist_b = np.where(degenerate, 0.0, along / signed)
        twist = 2.0 * np.arctan2(twist_b, twist_w)
        swing = kernels.multiply(flat, kernels.join(twist_w[:, None], -twist_b[:, None] * bone))
        swing = np.where(swing[:, :1] < 0, -swing, swing)
        size = kernels.vector_norm(swing)
        cone = 2.0 * np.arctan2(size, swing[:, 0])
        clamped = constraints.clamp_angle(twist, self.twist_low, self.twist_high)
        allowed = (clamped == twist) & (cone <= self.cone_angle)
        half = 0.5 * np.minimum(cone, self.cone_angle)
        shorten = cone > self.cone_angle
        scale = np.where(shorten, np.sin(half) / np.where(size > 0, size, 1.0), 1.0)
        held_swing = kernels.join(
            np.where(shorten, np.cos(half), swing[:, 0])[:, None], scale[:, None] * swing[:, 1:]
        )
        held = kernels.multiply(held_swing, kernels.axis_angle(bone, clamped))
        result = np.where(allowed[:, None], flat, held)
        return Quaternion.wrap(result.reshape(unit.shape + (4,)))


@dataclass(frozen=True)
class Fixed(Joint):
    """No rotation: :meth:`limit` returns the identity, the only allowed rotation."""

    kind: ClassVar[str] = "fixed"

    @property
    def dof(self) -> int:
        return 0

    def allows(self, q: np.ndarray) -> bool:
        return bool(1.0 - abs(q[0]) <= 1e-15)

    def rotation(self, angles: ArrayLike, degrees: bool = False) -> Quaternion:
        """The identity, for angles of shape ``(..., 0)``."""
        return Quaternion.identity(_angles(angles, 0, self.kind, degrees).shape[:-1])

    def box(self) -> tuple[np.ndarray, np.ndarray]:
        return np.zeros(0), np.zeros(0)

    def limit(self, q: Quaternion) -> Quaternion:
        return Quaternion.identity(Quaternion(q).normalized().shape)


def nearest_by_search(
    joint: Joint, q: Quaternion, *, step: float = np.deg2rad(4), starts: int = 6
) -> Quaternion:
    """The allowed rotation nearest to each ``q``, by brute force: the reference for checking
    :meth:`Joint.limit` (slow: use it for tests and demonstrations).

    A grid with spacing ``step`` (radians) over the joint's angle box is compared with every
    ``q``; its ``starts`` best points are refined by a pattern search (each angle ± h and
    their combinations, ``h`` shrinking from ``step`` by 0.7 per round, 60 rounds), kept
    inside the box; the best refined point wins.
    """
    unit = Quaternion(q).normalized()
    flat = unit.array.reshape(-1, 4)
    low, high = joint.box()
    if low.size == 0:
        return Quaternion.identity(unit.shape)
    counts = np.maximum(2, np.ceil((high - low) / step).astype(int) + 1)
    grid = np.stack(np.meshgrid(*map(np.linspace, low, high, counts), indexing="ij"), -1)
    grid = grid.reshape(-1, low.size)
    grid_q = joint.rotation(grid).array
    best = np.concatenate(
        [
            np.argsort(-np.abs(chunk @ grid_q.T), axis=-1)[:, :starts]
            for chunk in np.split(flat, range(16, len(flat), 16))
        ]
    )
    points = grid[best]  # (N, starts, dof)
    moves = np.stack(np.meshgrid(*[[-1.0, 0.0, 1.0]] * low.size, indexing="ij"), -1)
    moves = moves.reshape(-1, low.size)
    h = step
    for _ in range(60):  # the angle itself, not |⟨q, p⟩| (flat to 1e-16 below 1e-8 rad)
        candidates = np.clip(points[:, :, None, :] + h * moves, low, high)
        distance = _angle_between(flat[:, None, None], joint.rotation(candidates).array)
        pick = np.argmin(distance, -1)[..., None, None]
        points = np.take_along_axis(candidates, pick, 2)[:, :, 0]
        h *= 0.7
    distance = _angle_between(flat[:, None], joint.rotation(points).array)
    found = joint.rotation(points[np.arange(len(flat)), np.argmin(distance, -1)]).array
    return Quaternion.wrap(found.reshape(unit.shape + (4,)))
