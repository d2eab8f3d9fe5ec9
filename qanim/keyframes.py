"""Key-frame animation: tracks of keys per joint, clips, retiming, fitting to mocap (chapter 09).

The slide: "each joint specified at various key frames (not necessarily the same as other
joints); the system does interpolation or in-betweening". Here

* a **track** holds the keys of one channel at its own key times and in-betweens them:
  :class:`RotationTrack` (quaternion keys; ``step``, ``slerp``, ``squad``, ``bezier``; keys may
  be typed as Euler angles in degrees) and :class:`ValueTrack` (numbers or vectors: joint
  angles, a root position; ``step``, ``linear``, ``hermite``, ``catmull-rom``, ``bezier`` with
  editable tangents, ``tcb`` — Kochanek–Bartels tension, continuity, bias: the curves and
  tangent rules of :mod:`qanim.interpolate` and :mod:`qanim.channels`). Tracks are immutable:
  :meth:`~Track.set_key`, :meth:`~Track.move_key` and :meth:`~Track.remove_key` return new
  tracks.
* a :class:`Clip` is a skeleton plus tracks for some of its joints (the others keep their
  rest pose) and an optional root-translation track; ``sample(t)`` takes any array of times
  and returns local rotations ``t.shape + (J,)`` and root translations ``t.shape + (3,)``,
  ready for :meth:`qanim.skeleton.Skeleton.forward_kinematics`. The only Python loop is
  over tracks, never over frames.
* :meth:`Animation.retimed` (ease-in/out: a timing curve from playback time to clip time)
  makes a new animation of an old one, and :func:`fit` reduces a mocap
  :class:`qanim.motion.Motion` to a few keys per joint within a tolerance in degrees.

Continuity (what chapter 09 checks numerically): ``step`` jumps at the keys; ``slerp`` and
``linear`` are C⁰; ``squad``, rotation ``bezier``, ``hermite``, ``catmull-rom``, value
``bezier`` with equal in/out tangents and ``tcb`` with continuity 0 are C¹. Every kind passes
through every key exactly. Outside its key times a track holds its end keys.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from qanim import _kernels as kernels
from qanim._validate import as_float_array, as_tolerance, frozen_copy
from qanim.channels import (
    CatmullRomSpline,
    HermiteSpline,
    LinearSpline,
    Spline,
    catmull_rom_tangents,
    key_times,
    tcb_parameter,
    tcb_tangents,
)
from qanim.interpolate import BezierSpline, SlerpSpline, SquadSpline, bezier, slerp, squad
from qanim.joints import Fixed
from qanim.motion import Motion
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton

__all__ = [
    "MAX_FRAMES",
    "ROTATION_KINDS",
    "VALUE_KINDS",
    "Animation",
    "Clip",
    "Fit",
    "Retimed",
    "RotationTrack",
    "Track",
    "ValueTrack",
    "ease_in_out",
    "fit",
    "frame_times",
    "tcb_tangents",
]

ROTATION_KINDS = ("step", "slerp", "squad", "bezier")
VALUE_KINDS = ("step", "linear", "hermite", "catmull-rom", "bezier", "tcb")


# ---- key times ---------------------------------------------------------------------------------


def _number(value: object, name: str) -> float:
    """One finite number (a key time, a weight), or ``ValueError`` naming ``name``."""
    array = as_float_array(value, name)
    if array.ndim:
        raise ValueError(f"{name} must be one number, got shape {array.shape}")
    return float(array)


def _positive(value: object, name: str) -> float:
    """One finite number ``> 0`` (a frame rate, a duration), or ``ValueError``."""
    number = _number(value, name)
    if number <= 0:
        raise ValueError(f"{name} must be a positive number, got {number:g}")
    return number


def _check_nu(nu: object) -> None:
    if isinstance(nu, bool) or nu not in (0, 1):
        raise ValueError(f"nu must be 0 (value) or 1 (first derivative), got {nu!r}")


def _step_index(times: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Index of the last key at or before each time (the first key before it)."""
    return np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 1)


# ---- tracks ------------------------------------------------------------------------------------


class Track(ABC):
    """Keys of one channel at their own times, in-betweened by ``kind``.

    Subclasses store per-key arrays (``_columns``) and build their curve once; a track is
    immutable and every edit returns a new one.
    """

    kinds: ClassVar[tuple[str, ...]]
    times: np.ndarray
    kind: str

    def _check_kind(self, kind: str) -> str:
        if kind not in self.kinds:
            raise ValueError(
                f"unknown {type(self).__name__} kind {kind!r}: expected one of "
                f"{', '.join(self.kinds)}"
            )
        return kind

    def __len__(self) -> int:
        return len(self.times)

    @property
    def span(self) -> tuple[float, float]:
        """First and last key time."""
        return float(self.times[0]), float(self.times[-1])

    @abstractmethod
    def evaluate(self, t: ArrayLike, nu: int = 0) -> Any:
        """The channel (``nu=0``) or its rate per unit time (``nu=1``) at times ``t``."""

    @abstractmethod
    def _columns(self) -> dict[str, np.ndarray]:
        """The per-key arrays ``(N, ...)`` (values first), by constructor keyword."""

    @abstractmethod
    def _rebuilt(self, times: np.ndarray, columns: dict[str, np.ndarray]) -> Track:
        """A track like this one with other keys."""

    def _new_row(self, name: str, value: Any, like: np.ndarray) -> np.ndarray:
        """The entry of column ``name`` for a key being added (values: ``value``)."""
        return np.zeros_like(like[0])

    def set_key(self, t: float, value: Any) -> Track:
        """A new track with a key ``value`` at time ``t`` (replacing a key already there)."""
        t = _number(t, "key time")
        times, columns = self.times, self._columns()
        at = np.flatnonzero(times == t)
        row = {name: self._new_row(name, value, col) for name, col in columns.items()}
        if len(at):
            i = int(at[0])
            columns = {
                n: np.concatenate([c[:i], row[n][None], c[i + 1 :]]) if n == "values" else c
                for n, c in columns.items()
            }
            return self._rebuilt(times, columns)
        i = int(np.searchsorted(times, t))
        new = {n: np.insert(c, i, row[n], axis=0) for n, c in columns.items()}
        return self._rebuilt(np.insert(times, i, t), new)

    def move_key(self, index: int, t: float) -> Track:
        """A new track with key ``index`` moved to time ``t`` (keys re-sorted by time)."""
        i = self._index(index)
        times = np.array(self.times)
        times[i] = _number(t, "key time")
        order = np.argsort(times, kind="stable")
        return self._rebuilt(times[order], {n: c[order] for n, c in self._columns().items()})

    def remove_key(self, index: int) -> Track:
        """A new track without key ``index`` (the last key cannot be removed)."""
        i = self._index(index)
        if len(self) == 1:
            raise ValueError("cannot remove the only key: the track would be empty")
        keep = np.arange(len(self)) != i
        return self._rebuilt(self.times[keep], {n: c[keep] for n, c in self._columns().items()})

    def _index(self, index: int) -> int:
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)):
            raise TypeError(f"a key index must be an integer, got {index!r}")
        if not -len(self) <= index < len(self):
            raise ValueError(f"key index {index} out of range for {len(self)} keys")
        return int(index) % len(self)


class RotationTrack(Track):
    r"""Quaternion keys ``(N,)`` at ``times`` (seconds), in-betweened on the sphere.

    ``kind``: ``"step"`` (hold each key until the next), ``"slerp"`` (great arcs, C⁰),
    ``"squad"`` (Shoemake's squad, Kochanek–Bartels tangents for uneven times, C¹) or
    ``"bezier"`` (spherical Bézier, C¹); see :mod:`qanim.interpolate`. One key is a constant
    rotation. ``evaluate(t, nu=1)`` is the world angular velocity ``(..., 3)`` in rad/s.

    >>> track = RotationTrack.from_euler([0, 1], [[0, 0, 0], [90, 0, 0]], "ZYX", kind="slerp")
    >>> float(np.degrees(track.evaluate(0.5).angle()))
    45.0
    """

    kinds = ROTATION_KINDS

    def __init__(self, times: ArrayLike, keys: Quaternion | ArrayLike, kind: str = "squad") -> None:
        self.kind = self._check_kind(kind)
        self.times = key_times(times, "the rotation track")
        q = kernels.normalize(Quaternion(keys).array)
        if q.shape != (len(self.times), 4):
            raise ValueError(
                f"expected one quaternion key per key time, shape ({len(self.times)}, 4), "
                f"got {q.shape}"
            )
        q.flags.writeable = False
        self._keys = q
        self._curve = self._build()

    @classmethod
    def from_euler(
        cls,
        times: ArrayLike,
        angles: ArrayLike,
        order: str = "ZYX",
        *,
        intrinsic: bool = True,
        degrees: bool = True,
        kind: str = "squad",
    ) -> RotationTrack:
        """Keys typed as Euler angles ``(N, 3)`` (degrees by default, as a person types)."""
        keys = Quaternion.from_euler(angles, order, intrinsic=intrinsic, degrees=degrees)
        return cls(times, keys, kind)

    @property
    def keys(self) -> Quaternion:
        """The unit keys ``(N,)``, as given (not sign-flipped)."""
        return Quaternion.wrap(self._keys)

    def _build(self) -> Spline | None:
        if len(self.times) < 2 or self.kind == "step":
            return None
        spline = {"slerp": SlerpSpline, "squad": SquadSpline, "bezier": BezierSpline}[self.kind]
        return spline(Quaternion.wrap(self._keys), self.times)

    def evaluate(self, t: ArrayLike, nu: int = 0) -> Quaternion | np.ndarray:
        if self._curve is not None:
            return self._curve.evaluate(t, nu)
        _check_nu(nu)
        t = as_float_array(t, "t")
        if nu == 1:
            return np.zeros(t.shape + (3,))
        return Quaternion.wrap(self._keys[_step_index(self.times, t)])

    def _segments(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """The corners ``(M,) + t.shape + (4,)`` of each time's segment and its parameter
        (``t.shape``), so that a clip evaluates all tracks of one kind in one call; ``None``
        for a step track or a single key."""
        curve = self._curve
        if curve is None:
            return None
        where = curve.knots.locate(t)
        i, q = where.index, curve.keys.array
        if self.kind == "slerp":
            corners = [q[i], q[i + 1]]
        elif self.kind == "squad":
            s = curve.controls.array
            corners = [q[i], q[i + 1], s[i], s[i + 1]]
        else:
            a, b = curve.controls
            corners = [q[i], a.array[i], b.array[i + 1], q[i + 1]]
        return np.stack(corners), where.local

    def _columns(self) -> dict[str, np.ndarray]:
        return {"values": self._keys}

    def _new_row(self, name: str, value: Any, like: np.ndarray) -> np.ndarray:
        return kernels.normalize(Quaternion(value).array)

    def _rebuilt(self, times: np.ndarray, columns: dict[str, np.ndarray]) -> RotationTrack:
        return RotationTrack(times, columns["values"], self.kind)

    def __repr__(self) -> str:
        return f"RotationTrack({len(self)} keys, {self.kind}, t = {self.span})"


class ValueTrack(Track):
    """Keys ``(N, ...)`` of numbers or vectors at ``times``: joint angles, a position, a weight.

    ``kind``:

    * ``"step"`` — hold each key; ``"linear"`` — straight lines (C⁰);
    * ``"hermite"`` — cubic Hermite with ``tangents`` (slopes per unit time; default 0:
      ease in and out of every key), C¹;
    * ``"catmull-rom"`` — Hermite with slopes from the neighbours, C¹;
    * ``"bezier"`` — cubic Bézier segments with editable handles, given as slopes:
      ``tangents`` (incoming) and ``out_tangents`` (outgoing; default = incoming, which is
      C¹; different ones make a corner). Default tangents are Catmull–Rom's;
    * ``"tcb"`` — Kochanek–Bartels: ``tension``, ``continuity``, ``bias`` (one number or one
      per key, in [−1, 1]); C¹ when continuity is 0 (:func:`tcb_tangents`).

    One key is a constant. Values are used as given (angles in radians).
    """

    kinds = VALUE_KINDS

    def __init__(
        self,
        times: ArrayLike,
        values: ArrayLike,
        kind: str = "catmull-rom",
        *,
        tangents: ArrayLike | None = None,
        out_tangents: ArrayLike | None = None,
        tension: ArrayLike = 0.0,
        continuity: ArrayLike = 0.0,
        bias: ArrayLike = 0.0,
    ) -> None:
        self.kind = self._check_kind(kind)
        self.times = key_times(times, "the value track")
        n = len(self.times)
        v = as_float_array(values, "track values")
        if v.ndim == 0 or len(v) != n:
            raise ValueError(f"expected {n} values (one per key time), got shape {v.shape}")
        self.values = frozen_copy(v)
        self.tangents = self._slopes(tangents, "tangents")
        self.out_tangents = self._slopes(out_tangents, "out_tangents")
        self.tension, self.continuity, self.bias = (
            frozen_copy(tcb_parameter(x, n, name))
            for x, name in ((tension, "tension"), (continuity, "continuity"), (bias, "bias"))
        )
        self._curve = self._build()

    def _slopes(self, given: ArrayLike | None, name: str) -> np.ndarray | None:
        if given is None:
            return None
        s = as_float_array(given, name)
        if s.shape != self.values.shape:
            raise ValueError(
                f"{name} must have the shape of the values {self.values.shape}, got {s.shape}"
            )
        return frozen_copy(s)

    def _build(self) -> Spline | None:
        p, t = self.values, self.times
        if len(t) < 2 or self.kind == "step":
            return None
        if self.kind == "linear":
            return LinearSpline(p, t)
        if self.kind == "catmull-rom":
            return CatmullRomSpline(p, t)
        if self.kind == "hermite":
            return HermiteSpline(p, t, self.tangents)
        if self.kind == "tcb":
            slopes = tcb_tangents(p, t, self.tension, self.continuity, self.bias)
            return HermiteSpline(p, t, *slopes)
        incoming = catmull_rom_tangents(p, t) if self.tangents is None else self.tangents
        return HermiteSpline(p, t, incoming, self.out_tangents)  # bezier

    def evaluate(self, t: ArrayLike, nu: int = 0) -> np.ndarray:
        if self._curve is not None:
            return self._curve.evaluate(t, nu)
        _check_nu(nu)
        t = as_float_array(t, "t")
        if nu == 1:
            return np.zeros(t.shape + self.values.shape[1:])
        return self.values[_step_index(self.times, t)]

    def handles(self) -> tuple[np.ndarray, np.ndarray]:
        """Bézier control points after and before each key of a ``bezier`` or ``tcb`` track:
        ``p_i ± h m / 3`` (:meth:`qanim.channels.HermiteSpline.handles`)."""
        if self.kind not in ("bezier", "tcb") or self._curve is None:
            raise ValueError(f"a {self.kind!r} track has no Bézier handles: use kind='bezier'")
        return self._curve.handles()

    def _columns(self) -> dict[str, np.ndarray]:
        columns = {"values": self.values}
        for name in ("tangents", "out_tangents"):
            if getattr(self, name) is not None:
                columns[name] = getattr(self, name)
        for name in ("tension", "continuity", "bias"):
            columns[name] = getattr(self, name)
        return columns

    def _new_row(self, name: str, value: Any, like: np.ndarray) -> np.ndarray:
        if name != "values":
            return np.zeros_like(like[0])
        row = as_float_array(value, "key value")
        if row.shape != like.shape[1:]:
            raise ValueError(f"a key value must have shape {like.shape[1:]}, got {row.shape}")
        return row

    def _rebuilt(self, times: np.ndarray, columns: dict[str, np.ndarray]) -> ValueTrack:
        return ValueTrack(times, kind=self.kind, **columns)

    def __repr__(self) -> str:
        return f"ValueTrack({len(self)} keys of shape {self.values.shape[1:]}, {self.kind})"


def ease_in_out(duration: float, clip_duration: float | None = None) -> ValueTrack:
    """A timing curve for :meth:`Animation.retimed`: clip time from playback time.

    A Hermite curve from ``(0, 0)`` to ``(duration, clip_duration)`` with zero slope at both
    ends, ``s(t) = D (3u² − 2u³)``, ``u = t / duration``: the motion starts slowly, is
    fastest in the middle (1.5 × the average speed) and stops gently. ``duration`` must be
    a positive number and ``clip_duration`` (default ``duration``) a number ≥ 0.
    """
    duration = _positive(duration, "duration")
    end = duration if clip_duration is None else as_tolerance(clip_duration, "clip_duration")
    return ValueTrack([0.0, duration], [0.0, end], "hermite")


MAX_FRAMES = 10_000_000
"""The most frames :func:`frame_times` makes (80 MB of times; 93 hours at 30 fps)."""


def frame_times(duration: float, fps: float) -> np.ndarray:
    """``0, 1/fps, 2/fps, …``: every frame at or before ``duration`` (within rounding).

    ``duration`` is a number ≥ 0 (0: the one frame of a still pose), ``fps`` a positive
    number; anything else (NaN, inf, a negative number, a boolean, text) is a
    ``ValueError`` naming the argument, and so is more than :data:`MAX_FRAMES` frames.
    """
    duration = as_tolerance(duration, "duration")
    fps = _positive(fps, "fps")
    frames = duration * fps
    if not frames < MAX_FRAMES:
        raise ValueError(
            f"duration × fps is {frames:g} frames (duration {duration:g} s at {fps:g} fps): "
            f"expected at most {MAX_FRAMES:,} (a shorter duration or a lower fps)"
        )
    return np.arange(int(np.floor(frames + 1e-6)) + 1) / fps


_INBETWEEN: dict[str, Callable[[np.ndarray, np.ndarray], Quaternion]] = {
    "slerp": lambda c, u: slerp(c[0], c[1], u, shortest=False),  # keys are sign-consistent
    "squad": lambda c, u: squad(c[0], c[1], c[2], c[3], u),
    "bezier": lambda c, u: bezier(c, u),
}
"""The rotation in-betweens of :mod:`qanim.interpolate` on stacked segment corners."""


# ---- animations --------------------------------------------------------------------------------


class Animation(ABC):
    """Anything that gives a skeleton's local rotations and root translation over time.

    ``sample(t)`` → (rotations ``t.shape + (J,)``, root translations ``t.shape + (3,)``);
    time is clamped to ``[0, duration]``, or wraps around it when ``loop`` is true.
    """

    skeleton: Skeleton
    duration: float
    loop: bool

    def sample(self, t: ArrayLike) -> tuple[Quaternion, np.ndarray]:
        """Local rotations ``(..., J)`` and root translations ``(..., 3)`` at times ``t``."""
        t = as_float_array(t, "t")
        clock = np.mod(t, self.duration) if self.loop and self.duration > 0 else t
        rotations, root = self._sample(np.clip(clock, 0.0, self.duration))
        return Quaternion.wrap(rotations), root

    @abstractmethod
    def _sample(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Unit arrays ``t.shape + (J, 4)`` and ``t.shape + (3,)`` at clamped times."""

    def translations(self, root: np.ndarray) -> np.ndarray:
        """Per-joint translations ``(..., J, 3)`` for FK: the offsets, with the root's replaced."""
        t = np.broadcast_to(self.skeleton.offsets, root.shape[:-1] + self.skeleton.offsets.shape)
        t = t.copy()
        t[..., 0, :] = root
        return t

    def world_positions(self, t: ArrayLike) -> np.ndarray:
        """World positions ``(..., J, 3)`` of every joint at times ``t`` (forward kinematics)."""
        rotations, root = self.sample(t)
        return self.skeleton.forward_kinematics(rotations, self.translations(root))[1]

    def frame_times(self, fps: float) -> np.ndarray:
        """``0, 1/fps, …`` up to the duration (:func:`frame_times`)."""
        return frame_times(self.duration, fps)

    def retimed(self, timing: ValueTrack | Callable[[np.ndarray], np.ndarray]) -> Retimed:
        """This animation played through a timing curve: clip time ``= timing(t)``."""
        return Retimed(self, timing)


class Clip(Animation):
    """A skeleton and key-frame tracks for some of its joints.

    Parameters
    ----------
    skeleton
        The skeleton; untracked joints keep their rest pose (the identity).
    tracks
        Joint name → :class:`RotationTrack`, or :class:`ValueTrack` of the joint's own
        angles ``(N, dof)`` (``Joint.rotation``; e.g. a hinge's one angle, a ball joint's
        Euler angles in its order), radians. The clip keeps a copy, read-only as
        ``clip.tracks``: :meth:`with_track` makes a clip with other tracks.
    root
        Optional :class:`ValueTrack` of root positions ``(N, 3)``; default the root offset.
    duration
        Default: the last key time of any track.
    loop
        Wrap time around the duration when sampling.

    Raises
    ------
    ValueError
        An unknown joint name; a track that does not fit its joint's degrees of freedom
        (a rotation track on a fixed joint; an angle track whose width is not ``dof``); a
        root track that is not ``(N, 3)``; no duration. A rotation track on a 1- or 2-DOF
        joint is used as given: its keys are not projected onto the joint's axes
        (``joint.limit`` does that, and limits too).
    """

    def __init__(
        self,
        skeleton: Skeleton,
        tracks: Mapping[str, Track],
        root: ValueTrack | None = None,
        *,
        duration: float | None = None,
        loop: bool = False,
    ) -> None:
        self.skeleton = skeleton
        self.tracks: Mapping[str, Track] = MappingProxyType(dict(tracks))
        self._joints = {name: self._check_track(name, track) for name, track in self.tracks.items()}
        if root is not None and (not isinstance(root, ValueTrack) or root.values.shape[1:] != (3,)):
            raise ValueError(
                f"the root track must be a ValueTrack of positions (N, 3), got {root!r}"
            )
        self.root = root
        ends = [track.times[-1] for track in (*self.tracks.values(), *([root] if root else []))]
        if duration is None:
            if not ends:
                raise ValueError("a clip without tracks needs a duration")
            duration = max(ends)
        self.duration = as_tolerance(duration, "duration")
        self.loop = bool(loop)

    def _check_track(self, name: str, track: Track) -> int:
        j = self.skeleton.index(name)  # ValueError naming an unknown joint
        joint = self.skeleton.joints[j]
        if isinstance(track, RotationTrack):
            if isinstance(joint, Fixed) or joint.dof == 0:
                raise ValueError(
                    f"joint {name!r} is fixed (0 DOF): it cannot take a rotation track"
                )
        elif isinstance(track, ValueTrack):
            if track.values.shape[1:] != (joint.dof,):
                raise ValueError(
                    f"joint {name!r} is a {joint.kind} joint with {joint.dof} DOF: an angle "
                    f"track needs values (N, {joint.dof}), got {track.values.shape}"
                )
        else:
            raise TypeError(f"the track of {name!r} must be a RotationTrack or ValueTrack")
        return j

    def _sample(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        rotations = np.zeros(t.shape + (len(self.skeleton), 4))
        rotations[..., 0] = 1.0
        batches: dict[str, list[tuple[int, tuple[np.ndarray, np.ndarray]]]] = {}
        for name, track in self.tracks.items():
            j = self._joints[name]
            if isinstance(track, ValueTrack):
                rotations[..., j, :] = self.skeleton.joints[j].rotation(track.evaluate(t)).array
            elif (segments := track._segments(t)) is not None:
                batches.setdefault(track.kind, []).append((j, segments))
            else:
                rotations[..., j, :] = track.evaluate(t).array
        for kind, members in batches.items():  # one in-between call per kind, all joints
            corners = np.stack([c for _, (c, _) in members], axis=1)  # (M, n) + t.shape + (4,)
            local = np.stack([u for _, (_, u) in members])
            result = _INBETWEEN[kind](corners, local).array
            rotations[..., [j for j, _ in members], :] = np.moveaxis(result, 0, -2)
        if self.root is None:
            root = np.broadcast_to(self.skeleton.offsets[0], t.shape + (3,))
        else:
            root = self.root.evaluate(t)
        return rotations, root

    def with_track(self, name: str, track: Track | None) -> Clip:
        """A new clip with joint ``name``'s track replaced (``None`` removes it)."""
        tracks = {n: tr for n, tr in self.tracks.items() if n != name}
        if track is not None:
            tracks[name] = track
        return Clip(self.skeleton, tracks, self.root, duration=self.duration, loop=self.loop)

    def key_times(self) -> dict[str, np.ndarray]:
        """Each tracked joint's key times (they need not agree)."""
        return {name: track.times for name, track in self.tracks.items()}

    def __repr__(self) -> str:
        keys = sum(len(t) for t in self.tracks.values())
        return f"Clip({len(self.tracks)} tracks, {keys} keys, {self.duration:g} s)"


class Retimed(Animation):
    """An animation played through a timing curve ``s(t)`` (playback time → its time).

    Duration: the timing track's last key time (or the base's for a function). A function
    gets the array of playback times and returns one clip time per playback time (an
    array of the same shape), or one number for all of them (a held pose, broadcast to
    the input's shape); any other shape is a ``ValueError``: ``sample`` of n times is
    always n poses.
    """

    def __init__(self, base: Animation, timing: ValueTrack | Callable[[np.ndarray], np.ndarray]):
        if isinstance(timing, ValueTrack):
            if timing.values.shape[1:] != ():
                raise ValueError(f"a timing track holds one number per key, got {timing!r}")
            self.duration = float(timing.times[-1])
            self._timing = timing.evaluate
        elif callable(timing):
            self.duration = base.duration
            self._timing = timing
        else:
            raise TypeError(f"timing must be a ValueTrack or a function of time, got {timing!r}")
        self.base, self.skeleton, self.loop = base, base.skeleton, False

    def _sample(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        clock = as_float_array(self._timing(t), "the timing's clip times")
        if clock.ndim == 0:
            clock = np.broadcast_to(clock, t.shape)
        elif clock.shape != t.shape:
            raise ValueError(
                f"the timing must return one clip time per playback time, shape {t.shape}, "
                f"or one number; got shape {clock.shape}"
            )
        rotations, root = self.base.sample(clock)
        return rotations.array, root


# ---- fitting a clip to motion capture ----------------------------------------------------------


@dataclass(frozen=True)
class Fit:
    """A clip reduced from a motion, and what it kept: keys per joint and the worst error.

    ``errors`` are the largest angles (degrees) between the clip and the motion over the
    motion's frames, per joint; ``keys`` the number of keys per joint (0: rest pose). Both
    are read-only copies of the mappings given.
    """

    clip: Clip
    keys: Mapping[str, int]
    errors: Mapping[str, float]
    frames: int
    root_error: float

    def __post_init__(self) -> None:
        for name in ("keys", "errors"):
            object.__setattr__(self, name, MappingProxyType(dict(getattr(self, name))))

    @property
    def keys_kept(self) -> int:
        """Rotation keys over all joints."""
        return sum(self.keys.values())

    @property
    def max_error(self) -> float:
        """The largest rotation error of any joint (degrees)."""
        return max(self.errors.values(), default=0.0)

    def __str__(self) -> str:
        total = self.frames * len(self.keys)
        return (
            f"{self.keys_kept} of {total} rotation keys kept "
            f"({100 * self.keys_kept / max(total, 1):.1f} %), largest error "
            f"{self.max_error:.3f}°, root within {self.root_error:.3g}"
        )


def _greedy(error: Callable[[list[int]], np.ndarray], tolerance: float) -> tuple[list[int], float]:
    """Keys (frame indices) added where the error is largest, until it is within tolerance.

    ``error(keys)`` is the error at every frame of the curve through ``keys`` (``[]``: the
    rest pose). Each round adds, in every gap between neighbouring keys (and before the
    first, after the last) whose error exceeds the tolerance, the frame where it is
    largest: a few rounds instead of one per key. A key has error 0 at its own frame, so
    this stops after at most F keys.
    """
    keys: list[int] = []
    while True:
        e = error(keys)
        if e.max() <= tolerance:
            return keys, float(e.max())
        gaps = np.searchsorted(keys, np.arange(len(e)))  # gap index of every frame
        over = np.where(e > tolerance, e, -1.0)
        added = {
            int(np.flatnonzero(gaps == g)[np.argmax(over[gaps == g])])
            for g in set(gaps[e > tolerance])
        }
        if added <= set(keys):  # no progress possible (rounding): stop here
            return keys, float(e.max())
        keys = sorted(set(keys) | added)


def fit(
    motion: Motion,
    tolerance: float = 1.0,
    *,
    kind: str = "squad",
    position_tolerance: float | None = None,
    skeleton: Skeleton | None = None,
) -> Fit:
    """A clip with few keys per joint that stays within ``tolerance`` degrees of ``motion``.

    Error-driven key reduction, per joint: start from the rest pose; while the largest
    angle between the clip's rotation and the motion's over all frames exceeds the
    tolerance, put a key (the motion's rotation) at the frame where it is largest in every
    stretch between kept keys that is still out of tolerance (several keys a round). Joints
    the rest pose already fits get no track. The root translation is reduced the same way
    (Catmull–Rom, ``position_tolerance`` in file units). Its default is 1 % of the
    skeleton's longest bone (its largest offset length), so that it scales with the file's
    units as the skeleton does: the same capture in centimetres or in metres keeps the same
    root keys. A skeleton without bones (one joint, or offsets all zero) uses 1 % of the
    farthest the root gets from its first position instead.

    Raises
    ------
    ValueError
        A motion without frames; a negative, NaN or infinite tolerance; an unknown kind; a
        skeleton whose joints are not the motion's.
    """
    if kind not in ROTATION_KINDS:
        raise ValueError(
            f"unknown rotation kind {kind!r}: expected one of {', '.join(ROTATION_KINDS)}"
        )
    if not isinstance(motion, Motion):
        raise TypeError(f"motion must be a qanim.bvh.Motion, got {type(motion).__name__}")
    if motion.n_frames == 0:
        raise ValueError("the motion has no frames: fit needs a motion of at least one frame")
    tol = np.radians(as_tolerance(tolerance, "tolerance"))
    if position_tolerance is not None:
        position_tolerance = as_tolerance(position_tolerance, "position_tolerance")
    skeleton = skeleton or motion.skeleton
    if skeleton.names != motion.skeleton.names:
        raise ValueError("the skeleton must have the motion's joints, in the motion's order")
    times = np.arange(motion.n_frames) * motion.frame_time
    tracks, keys, errors = {}, {}, {}
    q = motion.rotations
    for j, name in enumerate(skeleton.names):
        target = q[:, j]

        def error(k: list[int], target: Quaternion = target) -> np.ndarray:
            if not k:
                return target.angle()
            return RotationTrack(times[k], target[k], kind).evaluate(times).angle_to(target)

        chosen, worst = _greedy(error, tol)
        keys[name], errors[name] = len(chosen), float(np.degrees(worst))
        if chosen:
            tracks[name] = RotationTrack(times[chosen], target[chosen], kind)
    root = motion.translations[:, 0]
    scale = float(np.linalg.norm(skeleton.offsets[1:], axis=-1).max(initial=0.0))
    if scale == 0.0:
        scale = float(np.linalg.norm(root - root[0], axis=-1).max())
    ptol = 0.01 * scale if position_tolerance is None else position_tolerance

    def root_error(k: list[int]) -> np.ndarray:
        curve = (
            ValueTrack(times[k], root[k], "catmull-rom").evaluate(times)
            if k
            else skeleton.offsets[0]
        )
        return np.linalg.norm(curve - root, axis=-1)

    root_keys, root_worst = _greedy(root_error, ptol)
    root_track = ValueTrack(times[root_keys], root[root_keys], "catmull-rom") if root_keys else None
    clip = Clip(skeleton, tracks, root_track, duration=float(times[-1]))
    return Fit(clip, keys, errors, motion.n_frames, root_worst)
