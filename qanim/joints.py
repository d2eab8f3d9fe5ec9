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
Limits outside [−2π, 2π] raise a ``ValueError`` that suggests ``degrees=True``.

**Limits.** For the hinge, universal and ball joints, :meth:`Joint.limit` returns the
**nearest** allowed rotation, by rotation angle: the ``R(a)``, ``a`` in the box of angle
ranges, that maximises ``|⟨q, q(a)⟩|`` (the angle between two rotations is
``2 acos |⟨q₁, q₂⟩|``). Clamping the angles of *one* Euler representative of ``q`` is not
enough: ``q`` has two (``(a, b, c)`` and ``(a + π, π − b, c + π)`` for Tait–Bryan orders,
``(a + π, −b, c + π)`` for proper Euler orders, each up to 2π), and even the better clamped
one is in general not the nearest, because the angle box is not a ball in rotation space.
The search: start from both clamped representatives and the best points of a coarse grid
over the box; then maximise one angle at a time, exactly, until nothing moves — with the
other two fixed, ``|⟨q, L q_k(φ) R⟩| = |⟨L* q R*, q_k(φ)⟩|`` is a hinge problem, solved in
closed form by the twist of ``L* q R*`` about axis ``k`` clamped to its range around the
circle (:func:`qanim.constraints.clamp_angle`); keep the best end point. For a hinge that
closed form is the whole answer. A pose the joint allows is returned as is.
:func:`nearest_by_search` is the brute-force reference the tests and chapter 07 compare with.

The cone+twist joint uses the animators' clamp instead (its docstring says exactly what it
does); chapter 07 measures how far it lands from the nearest allowed rotation.
"""

from __future__ import annotations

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
_GRID, _GRID_STARTS = 5, 3  # coarse grid per angle, and how many of its best points start
_MAX_SWEEPS, _STILL = 100, 1e-13  # coordinate ascent stops when no angle moves more (rad)


def _about(letters: str, angles: np.ndarray) -> np.ndarray:
    """``q_l0(a0) q_l1(a1) …`` of angles ``(..., len(letters))``; the identity for no letters."""
    if not letters:
        return np.broadcast_to([1.0, 0.0, 0.0, 0.0], angles.shape[:-1] + (4,))
    return kernels.axes_rotation(letters, angles)


def _degrees_flag(degrees: object) -> bool:
    if not isinstance(degrees, (bool, np.bool_)):
        raise TypeError(f"degrees must be True or False, got {degrees!r}")
    return bool(degrees)


def _radians(values: ArrayLike, name: str, degrees: bool) -> tuple[float, ...]:
    """Limits typed by a person, as a tuple of radians."""
    array = np.atleast_1d(as_float_array(values, name))
    if array.ndim != 1:
        raise ValueError(f"{name} must be a number or a flat sequence, got shape {array.shape}")
    return tuple(float(v) for v in (np.deg2rad(array) if _degrees_flag(degrees) else array))


def _check_range(low: tuple[float, ...], high: tuple[float, ...], count: int, bound: float):
    """Finite ranges ``low ≤ high`` within ``[−bound, bound]`` radians, ``count`` of them."""
    lo, hi = np.array(low, float), np.array(high, float)
    if lo.shape != (count,) or hi.shape != (count,):
        raise ValueError(f"expected {count} ranges low ≤ high, got {low} and {high}")
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        raise ValueError(f"joint limits must be finite numbers, got {low} and {high}")
    if np.any(lo > hi):
        raise ValueError(f"expected ranges low ≤ high, got {low} and {high} (inverted)")
    if np.any(np.abs(lo) > bound + 1e-12) or np.any(np.abs(hi) > bound + 1e-12):
        raise ValueError(
            f"joint limits must lie in [−{bound:.4g}, {bound:.4g}] radians, got {low} and "
            f"{high}: angles typed in degrees need degrees=True"
        )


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

    @staticmethod
    def hinge(axis: str, low: float, high: float, *, degrees: bool) -> Hinge:
        """1 DOF about ``axis`` ("X", "Y" or "Z") with the angle in ``[low, high]``."""
        return Hinge(axis, _radians(low, "low", degrees), _radians(high, "high", degrees))

    @staticmethod
    def universal(axes: str, low: ArrayLike, high: ArrayLike, *, degrees: bool) -> Universal:
        """2 DOF: ``R_axes[0](a) R_axes[1](b)`` (the second axis turned by the first)."""
        return Universal(axes, _radians(low, "low", degrees), _radians(high, "high", degrees))

    @staticmethod
    def ball(order: str, low: ArrayLike, high: ArrayLike, *, degrees: bool) -> Ball:
        """3 DOF limited per Euler angle of the intrinsic ``order`` (e.g. "ZYX")."""
        return Ball(order, _radians(low, "low", degrees), _radians(high, "high", degrees))

    @staticmethod
    def cone(
        bone: ArrayLike, cone_angle: float, twist_low: float, twist_high: float, *, degrees: bool
    ) -> ConeTwist:
        """3 DOF: the bone within ``cone_angle`` of its rest direction ``bone``, the twist
        about it in ``[twist_low, twist_high]``."""
        (cone,) = _radians(cone_angle, "cone_angle", degrees)
        (low,), (high,) = (
            _radians(twist_low, "twist_low", degrees),
            _radians(twist_high, "twist_high", degrees),
        )
        return ConeTwist(tuple(as_float_array(bone, "bone", (3,))), cone, low, high)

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
        _check_range(self.low, self.high, len(self.axes), 2 * np.pi)

    @abstractmethod
    def _check_axes(self) -> None: ...

    @property
    def dof(self) -> int:
        return len(self.axes)

    def rotation(self, angles: ArrayLike, degrees: bool = False) -> Quaternion:
        """``q_l0(a0) q_l1(a1) …`` of angles ``(..., dof)``."""
        return Quaternion.wrap(_about(self.axes, _angles(angles, self.dof, self.kind, degrees)))

    def box(self) -> tuple[np.ndarray, np.ndarray]:
        return np.array(self.low), np.array(self.high)

    def limit(self, q: Quaternion) -> Quaternion:
        """The nearest allowed rotation to each ``q`` (module docstring: the search).

        Allowed poses are returned unchanged (normalised); the result has ``⟨q, limit(q)⟩ ≥ 0``.
        """
        unit = Quaternion(q).normalized()
        flat = unit.array.reshape(-1, 4)
        low, high = self.box()
        starts = constraints.clamp_angle(self._representatives(flat), low, high)
        distance = _angle_between(flat[:, None], _about(self.axes, starts))
        outside = np.flatnonzero(np.all(distance > _ALLOWED, axis=-1))  # the others stay
        result = flat.copy()
        if outside.size:
            starts, away = starts[outside], flat[outside]
            if self.dof > 1:
                starts = np.concatenate([starts, self._grid_starts(away)], axis=1)
            held = _about(self.axes, self._ascend(away, starts))
            flip = np.sum(held * away, axis=-1, keepdims=True) < 0
            result[outside] = np.where(flip, -held, held)
        return Quaternion.wrap(result.reshape(unit.shape + (4,)))

    def _representatives(self, q: np.ndarray) -> np.ndarray:
        """Euler angles ``(N, R, dof)`` of the ``R`` representatives of each rotation."""
        if self.dof == 1:
            index = 1 + _LETTERS.index(self.axes)
            return (2 * np.arctan2(q[:, index], q[:, 0]))[:, None, None]
        order = (
            self.axes
            if self.dof == 3
            else self.axes + next(a for a in _LETTERS if a not in self.axes)
        )
        with warnings.catch_warnings():  # at a lock either representative serves as a start
            warnings.simplefilter("ignore", euler.GimbalLockWarning)
            a, b, c = np.moveaxis(Quaternion.wrap(q).to_euler(order), -1, 0)
        middle = -b if order[0] == order[2] else np.pi - b
        both = np.stack([np.stack([a, b, c], -1), np.stack([a + np.pi, middle, c + np.pi], -1)], 1)
        return both[..., : self.dof]

    def _grid_starts(self, q: np.ndarray) -> np.ndarray:
        """The ``_GRID_STARTS`` best points ``(N, S, dof)`` of a coarse grid over the box."""
        low, high = self.box()
        axes = np.meshgrid(*np.linspace(low, high, _GRID).T, indexing="ij")
        grid = np.stack(axes, axis=-1).reshape(-1, self.dof)
        closeness = np.abs(q @ _about(self.axes, grid).T)
        return grid[np.argsort(-closeness, axis=-1)[:, :_GRID_STARTS]]

    def _ascend(self, q: np.ndarray, starts: np.ndarray) -> np.ndarray:
        """Coordinate ascent from every start; the best end point ``(N, dof)`` per rotation."""
        n, count = starts.shape[:2]
        angles = starts.reshape(n * count, self.dof).copy()
        target = np.repeat(q, count, axis=0)
        active = np.arange(n * count)
        for _ in range(_MAX_SWEEPS):
            before = angles[active]
            after = self._sweep(target[active], before.copy())
            angles[active] = after
            active = active[np.max(np.abs(after - before), axis=-1) > _STILL]
            if active.size == 0:
                break
        closeness = np.abs(np.sum(_about(self.axes, angles) * target, axis=-1))
        pick = np.argmax(closeness.reshape(n, count), axis=-1)
        return angles.reshape(n, count, self.dof)[np.arange(n), pick]

    def _sweep(self, q: np.ndarray, angles: np.ndarray) -> np.ndarray:
        """Maximise ``|⟨q, q(angles)⟩|`` over each angle in turn, exactly (a hinge problem)."""
        low, high = self.box()
        for k, letter in enumerate(self.axes):
            left = _about(self.axes[:k], angles[:, :k])
            right = _about(self.axes[k + 1 :], angles[:, k + 1 :])
            p = kernels.multiply(
                kernels.multiply(kernels.conjugate(left), q), kernels.conjugate(right)
            )
            twist = 2 * np.arctan2(p[:, 1 + _LETTERS.index(letter)], p[:, 0])
            angles[:, k] = constraints.clamp_angle(twist, low[k], high[k])
        return angles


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

    def _check_axes(self) -> None:
        if self.axes not in euler.ORDERS:
            raise ValueError(
                f"unknown Euler order {self.axes!r} for a ball joint: expected one of "
                f"{', '.join(euler.ORDERS)}"
            )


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
        b = as_float_array(self.bone, "bone", (3,))
        if b.ndim != 1 or not np.linalg.norm(b) > 0:
            raise ValueError(f"bone must be a non-zero 3-vector, got {self.bone!r}")
        object.__setattr__(self, "bone", tuple(float(v) for v in b / np.linalg.norm(b)))
        if not (np.isfinite(self.cone_angle) and 0 <= self.cone_angle <= np.pi):
            raise ValueError(
                f"cone_angle must be in [0, π] radians, got {self.cone_angle}: angles typed in "
                "degrees need degrees=True"
            )
        _check_range((self.twist_low,), (self.twist_high,), 1, np.pi)

    @property
    def dof(self) -> int:
        return 3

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
