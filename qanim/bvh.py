"""BVH motion capture: read and write, with the semantics real files need (chapter 08).

A BVH file has a HIERARCHY (ROOT, JOINT, End Site blocks with OFFSET and CHANNELS) and a
MOTION section (``Frames:``, ``Frame Time:``, one line of channel values per frame).

* A joint's rotation channels, in file order, are intrinsic Euler angles in degrees:
  ``Zrotation Xrotation Yrotation`` means ``R = R_Z · R_X · R_Y`` on column vectors. Orders
  may differ from joint to joint.
* Position channels **replace** the joint's OFFSET (as Blender's importer does): files that
  give every joint six channels would otherwise double their bone lengths.
* An End Site has an OFFSET and no channels; it becomes a joint named ``<parent>_end``.
* Names may contain spaces, ``:`` or ``.``; CRLF line ends are fine; the root OFFSET may be
  non-zero.

Malformed files raise :class:`BVHError` with the line number and what was expected; the
parser is iterative (no recursion limit) and checks sizes before allocating.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from qanim.interpolate import slerp
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton

__all__ = ["BVHError", "Motion", "load", "save"]

_ROTATIONS = {"Xrotation": "X", "Yrotation": "Y", "Zrotation": "Z"}
_POSITIONS = {"Xposition": 0, "Yposition": 1, "Zposition": 2}


class BVHError(ValueError):
    """A malformed BVH file; the message names the line and what was expected."""

    def __init__(self, line: int, message: str) -> None:
        super().__init__(f"line {line}: {message}")
        self.line = line


@dataclass
class Motion:
    """A skeleton and its animation: local rotations ``(F, J)``, translations ``(F, J, 3)``.

    ``channels[j]`` are joint j's channel names (empty for End Sites); ``end_sites[j]``
    tells which joints were End Sites. ``frame_time`` is in seconds.
    """

    skeleton: Skeleton
    rotations: Quaternion
    translations: np.ndarray
    frame_time: float
    channels: list[tuple[str, ...]]
    end_sites: list[bool]

    @property
    def n_frames(self) -> int:
        """Number of frames."""
        return self.rotations.shape[0]

    def world_positions(self) -> np.ndarray:
        """World positions ``(F, J, 3)`` of every joint in every frame, in file units."""
        return self.skeleton.forward_kinematics(self.rotations, self.translations)[1]

    def sample(self, times: np.ndarray) -> tuple[Quaternion, np.ndarray]:
        """Local rotations ``(T, J)`` and translations ``(T, J, 3)`` at ``times`` (seconds).

        Between frames: slerp for rotations, linear for translations; times outside the clip
        are clamped to its first or last frame.
        """
        position = np.clip(np.asarray(times, float) / self.frame_time, 0, self.n_frames - 1)
        i = np.minimum(position.astype(int), max(self.n_frames - 2, 0))
        u = (position - i)[..., None]
        j = np.minimum(i + 1, self.n_frames - 1)
        rotations = slerp(self.rotations[i], self.rotations[j], u)
        translations = (1 - u[..., None]) * self.translations[i] + u[..., None] * self.translations[
            j
        ]
        return rotations, translations


# ---- reading ----------------------------------------------------------------------------------


class _Reader:
    """Numbered, stripped, non-empty lines of a file, read one at a time."""

    def __init__(self, text: str) -> None:
        self.lines = [(n + 1, line.strip()) for n, line in enumerate(text.splitlines())]
        self.lines = [(n, line) for n, line in self.lines if line]
        self.position = 0

    def next(self, expected: str) -> tuple[int, str]:
        if self.position >= len(self.lines):
            last = self.lines[-1][0] if self.lines else 0
            raise BVHError(last, f"the file ends early: expected {expected}")
        self.position += 1
        return self.lines[self.position - 1]

    def remaining(self) -> list[tuple[int, str]]:
        return self.lines[self.position :]


def _floats(line: int, words: list[str], count: int, what: str) -> np.ndarray:
    if len(words) != count:
        raise BVHError(line, f"expected {count} numbers for {what}, got {len(words)}")
    try:
        values = np.array(words, dtype=float)
    except ValueError:
        raise BVHError(line, f"expected numbers for {what}, got {' '.join(words)!r}") from None
    if not np.isfinite(values).all():
        raise BVHError(line, f"expected finite numbers for {what}, got {' '.join(words)!r}")
    return values


def _parse_hierarchy(reader: _Reader):
    """Joints (name, parent, offset, channels, end site) from HIERARCHY to MOTION."""
    n, line = reader.next("HIERARCHY")
    if line != "HIERARCHY":
        raise BVHError(n, f"expected HIERARCHY, got {line!r}")
    joints: list[dict] = []
    stack: list[int] = []  # indices of the open blocks
    pending: dict | None = None  # a joint whose "{" has not been read yet
    while True:
        n, line = reader.next("a joint, '}' or MOTION")
        word, _, rest = line.partition(" ")
        rest = rest.strip()
        if word in ("ROOT", "JOINT") or line.startswith("End Site"):
            if pending is not None:
                raise BVHError(n, f"expected '{{' after {pending['name']!r}")
            if word == "ROOT" and (joints or stack):
                raise BVHError(n, "only one ROOT is supported")
            if word != "ROOT" and not stack:
                raise BVHError(n, f"expected ROOT before {word}")
            end = line.startswith("End Site")
            parent = stack[-1] if stack else -1
            name = _end_site_name(joints, parent) if end else rest
            if not name:
                raise BVHError(n, f"expected a name after {word}")
            if any(j["name"] == name for j in joints):
                raise BVHError(n, f"a second joint named {name!r}: names must be unique")
            pending = {
                "name": name,
                "parent": parent,
                "offset": None,
                "channels": (),
                "end": end,
                "line": n,
            }
        elif line == "{":
            if pending is None:
                raise BVHError(n, "unexpected '{'")
            joints.append(pending)
            stack.append(len(joints) - 1)
            pending = None
        elif line == "}":
            if not stack:
                raise BVHError(n, "unbalanced '}'")
            if joints[stack[-1]]["offset"] is None:
                raise BVHError(n, f"expected an OFFSET for {joints[stack[-1]]['name']!r}")
            stack.pop()
        elif word == "OFFSET":
            if not stack or pending is not None:
                raise BVHError(n, "OFFSET outside a joint block")
            joints[stack[-1]]["offset"] = _floats(n, rest.split(), 3, "OFFSET")
        elif word == "CHANNELS":
            if not stack or pending is not None:
                raise BVHError(n, "CHANNELS outside a joint block")
            joints[stack[-1]]["channels"] = _channels(n, rest.split(), joints[stack[-1]])
        elif line == "MOTION":
            if stack or pending is not None:
                raise BVHError(n, "expected '}' to close every joint before MOTION")
            if not joints:
                raise BVHError(n, "expected a ROOT before MOTION")
            return joints
        else:
            raise BVHError(
                n,
                "expected ROOT, JOINT, End Site, OFFSET, CHANNELS, '{', '}' or MOTION, "
                f"got {line!r}",
            )


def _end_site_name(joints: list[dict], parent: int) -> str:
    """``<parent>_end``, numbered if the parent has several End Sites."""
    base = f"{joints[parent]['name']}_end"
    taken = {j["name"] for j in joints}
    return next(
        name for k in range(len(joints) + 1) if (name := base + (str(k) if k else "")) not in taken
    )


def _channels(n: int, words: list[str], joint: dict) -> tuple[str, ...]:
    if joint["end"]:
        raise BVHError(n, "an End Site has no CHANNELS")
    try:
        count = int(words[0])
    except (IndexError, ValueError):
        raise BVHError(n, "expected the number of channels after CHANNELS") from None
    names = tuple(words[1:])
    if count != len(names):
        raise BVHError(n, f"CHANNELS says {count} but lists {len(names)} channel names")
    unknown = [c for c in names if c not in _ROTATIONS and c not in _POSITIONS]
    if unknown:
        raise BVHError(n, f"unknown channel {unknown[0]!r}: expected X/Y/Z position or rotation")
    if len(set(names)) != len(names):
        raise BVHError(n, "a channel is listed twice")
    return names


def _parse_motion(reader: _Reader, n_channels: int) -> tuple[np.ndarray, float]:
    n, line = reader.next("Frames:")
    if not line.startswith("Frames:"):
        raise BVHError(n, f"expected 'Frames: <count>', got {line!r}")
    try:
        frames = int(line.split(":", 1)[1])
    except ValueError:
        raise BVHError(n, f"expected an integer frame count, got {line!r}") from None
    n, line = reader.next("Frame Time:")
    if not line.startswith("Frame Time:"):
        raise BVHError(n, f"expected 'Frame Time: <seconds>', got {line!r}")
    frame_time = _floats(n, line.split(":", 1)[1].split(), 1, "Frame Time")[0]
    if frame_time <= 0:
        raise BVHError(n, f"expected a positive frame time, got {frame_time}")
    data = reader.remaining()
    if frames < 0 or frames != len(data):  # checked before anything is allocated
        last = data[-1][0] if data else n
        raise BVHError(last, f"'Frames: {frames}' but the file has {len(data)} frame lines")
    try:  # the fast path: numpy parses every frame line at once
        values = np.loadtxt([text for _, text in data], ndmin=2, comments=None)
        fine = values.shape == (frames, n_channels) and bool(np.isfinite(values).all())
    except ValueError:
        fine = False
    if not fine:  # find the first bad line, to say which and why
        for k, (line_number, text) in enumerate(data):
            _floats(line_number, text.split(), n_channels, f"frame {k}")
        values = np.empty((0, n_channels))  # only when there are no frames
    return values, frame_time


def loads(text: str) -> Motion:
    """Parse BVH text (see :func:`load`)."""
    reader = _Reader(text)
    joints = _parse_hierarchy(reader)
    n_channels = sum(len(j["channels"]) for j in joints)
    values, frame_time = _parse_motion(reader, n_channels)
    try:
        names, parents = [j["name"] for j in joints], [j["parent"] for j in joints]
        skeleton = Skeleton(names, parents, np.array([j["offset"] for j in joints]))
    except ValueError as error:
        raise BVHError(joints[0]["line"], f"not a valid skeleton: {error}") from None
    frames = len(values)
    rotations = np.zeros((frames, len(joints), 4))
    rotations[..., 0] = 1.0
    translations = np.broadcast_to(skeleton.offsets, (frames, len(joints), 3)).copy()
    column = 0
    for j, joint in enumerate(joints):
        block = values[:, column : column + len(joint["channels"])]
        column += len(joint["channels"])
        rotation = Quaternion.identity(frames)
        for k, channel in enumerate(joint["channels"]):
            if channel in _POSITIONS:
                translations[:, j, _POSITIONS[channel]] = block[:, k]
            else:
                axis = np.eye(3)["XYZ".index(_ROTATIONS[channel])]
                rotation = rotation * Quaternion.from_axis_angle(axis, block[:, k], degrees=True)
        rotations[:, j] = rotation.array
    return Motion(
        skeleton,
        Quaternion._wrap(rotations),
        translations,
        float(frame_time),
        [j["channels"] for j in joints],
        [j["end"] for j in joints],
    )


def load(path: str | Path) -> Motion:
    """Read a BVH file into a :class:`Motion` (see the module docstring for the semantics)."""
    return loads(Path(path).read_text(encoding="utf-8", errors="replace"))


# ---- writing ----------------------------------------------------------------------------------


def _channel_values(motion: Motion, j: int) -> np.ndarray:
    """The channel values ``(F, n)`` of joint ``j``, in its channel order."""
    channels = motion.channels[j]
    order = "".join(_ROTATIONS[c] for c in channels if c in _ROTATIONS)
    if order and len(order) != 3:
        raise ValueError(
            f"cannot write joint {motion.skeleton.names[j]!r}: {len(order)} rotation "
            "channels (qanim writes 0 or 3)"
        )
    angles = motion.rotations[:, j].to_euler(order, degrees=True) if order else None
    columns, k = [], 0
    for channel in channels:
        if channel in _POSITIONS:
            columns.append(motion.translations[:, j, _POSITIONS[channel]])
        else:
            columns.append(angles[:, k])
            k += 1
    return np.column_stack(columns) if columns else np.zeros((motion.n_frames, 0))


def dumps(motion: Motion) -> str:
    """BVH text of a motion (see :func:`save`)."""
    skeleton, out, open_blocks = motion.skeleton, ["HIERARCHY"], []
    for j, name in enumerate(skeleton.names):
        while open_blocks and open_blocks[-1] != skeleton.parents[j]:
            open_blocks.pop()
            out.append("  " * len(open_blocks) + "}")
        pad = "  " * len(open_blocks)
        head = "End Site" if motion.end_sites[j] else ("ROOT " if j == 0 else "JOINT ") + name
        out += [
            pad + head,
            pad + "{",
            pad + "  OFFSET " + " ".join(f"{v:.15g}" for v in skeleton.offsets[j]),
        ]
        if motion.channels[j]:
            out.append(
                pad + f"  CHANNELS {len(motion.channels[j])} " + " ".join(motion.channels[j])
            )
        open_blocks.append(j)
    out += ["  " * k + "}" for k in range(len(open_blocks) - 1, -1, -1)]
    values = np.column_stack([_channel_values(motion, j) for j in range(len(skeleton))])
    out += ["MOTION", f"Frames: {motion.n_frames}", f"Frame Time: {motion.frame_time:.10g}"]
    out += [" ".join(f"{v:.15g}" for v in row) for row in values]
    return "\n".join(out) + "\n"


def save(path: str | Path, motion: Motion) -> None:
    """Write a motion as BVH; ``load(save(m))`` reproduces it (angles to 15 digits)."""
    Path(path).write_text(dumps(motion), encoding="utf-8")
