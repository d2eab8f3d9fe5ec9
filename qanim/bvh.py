"""BVH motion capture: read and write, with the semantics real files need (chapter 08).

A BVH file has a HIERARCHY (ROOT, JOINT, End Site blocks with OFFSET and CHANNELS) and a
MOTION section (``Frames:``, ``Frame Time:``, one line of channel values per frame).

* A joint's rotation channels, in file order, are intrinsic Euler angles in degrees:
  ``Zrotation Xrotation Yrotation`` means ``R = R_Z · R_X · R_Y`` on column vectors. Orders
  may differ from joint to joint; a joint may have 0, 1, 2 or 3 rotation channels.
* Position channels **replace** the joint's OFFSET (as Blender's importer does): files that
  give every joint six channels would otherwise double their bone lengths. They may come in
  any order, and any subset of X, Y, Z.
* An End Site has an OFFSET and no channels; it becomes a joint named ``<parent>_end``
  (``<parent>_end1``, … for a second one).
* Tokens are separated by any whitespace (tabs, runs of spaces: ``End  Site``,
  ``Frame  Time:``); a joint name is the rest of its line with each run of whitespace read as
  one space, so names may contain spaces, ``:`` or ``.``. A UTF-8 byte-order mark and CRLF
  (or CR) line ends are fine; the root OFFSET may be non-zero.

A file is read into a :class:`qanim.motion.Motion` (also importable as ``qanim.bvh.Motion``).
Malformed files raise :class:`BVHError` with the line number and what was expected; the
parser is iterative (no recursion limit), linear in the size of the file, and checks sizes
before allocating.

:func:`save` writes every file :func:`load` reads: ``load(save(m))`` gives back the same
skeleton, channels, End Sites and frame time, translations exactly and rotations to about
1e-15. It keeps each Euler channel continuous from frame to frame (no 360° jumps; a middle
angle may pass ±90°), and checks the motion first (nothing is written if it cannot be
saved).
"""

from __future__ import annotations

import re
import warnings
from numbers import Real
from pathlib import Path

import numpy as np

from qanim import _kernels as kernels
from qanim._validate import as_float_array
from qanim.euler import GimbalLockWarning
from qanim.motion import Motion
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton

__all__ = ["BVHError", "Motion", "dumps", "load", "loads", "save"]

_ROTATIONS = {"Xrotation": "X", "Yrotation": "Y", "Zrotation": "Z"}
_POSITIONS = {"Xposition": 0, "Yposition": 1, "Zposition": 2}
_TOLERANCE = 1e-8  # radians: a rotation the channels reproduce closer than this is written


class BVHError(ValueError):
    """A malformed BVH file; the message names the line and what was expected."""

    def __init__(self, line: int, message: str) -> None:
        super().__init__(f"line {line}: {message}")
        self.line = line


def _axes_rotation(letters: str, angles: np.ndarray) -> Quaternion:
    """``q_{l0}(a0) · q_{l1}(a1) · …`` for angles in degrees (the channels' unit).

    ``letters`` are axis names ("X", "Y", "Z"), ``angles`` ``(..., len(letters))``; the empty
    product (a joint without rotation channels) is the identity.
    """
    if not letters:
        return Quaternion.identity(angles.shape[:-1])
    return Quaternion.wrap(kernels.axes_rotation(letters, np.deg2rad(angles)))


class _Names:
    """Joint names seen so far, and the names of End Sites, in linear time."""

    def __init__(self) -> None:
        self.taken: set[str] = set()
        self.suffixes: dict[str, int] = {}  # the next number to try for each "<parent>_end"

    def end_site(self, parent: str) -> str:
        """``<parent>_end``, numbered (``_end1``, …) if taken; not yet added."""
        base = f"{parent}_end"
        k = self.suffixes.get(base, 0)
        while (name := base + (str(k) if k else "")) in self.taken:
            k += 1
        self.suffixes[base] = k
        return name

    def add(self, name: str) -> bool:
        """Add ``name``; false if it was already taken."""
        if name in self.taken:
            return False
        self.taken.add(name)
        return True


# ---- reading ----------------------------------------------------------------------------------


class _Reader:
    """Numbered, stripped, non-empty lines of a file, read one at a time."""

    def __init__(self, text: str) -> None:
        text = text.removeprefix("\ufeff").replace("\r\n", "\n").replace("\r", "\n")
        lines = text.split("\n")  # line numbers as an editor counts them
        self.lines = [(n + 1, s) for n, line in enumerate(lines) if (s := line.strip())]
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


def _open_joint(n: int, words: list[str], joints: list[dict], stack: list[int], names: _Names):
    """A new joint (not yet opened by ``{``) from a ROOT, JOINT or End Site line."""
    word, end = words[0], words[0] == "End"
    if end and words != ["End", "Site"]:
        raise BVHError(n, f"expected 'End Site', got {' '.join(words)!r}")
    if word == "ROOT" and (joints or stack):
        raise BVHError(n, "only one ROOT is supported")
    if word != "ROOT" and not stack:
        raise BVHError(n, f"expected ROOT before {word}")
    parent = stack[-1] if stack else -1
    if parent >= 0 and joints[parent]["end"]:
        raise BVHError(n, "an End Site has no children: expected OFFSET or '}'")
    name = names.end_site(joints[parent]["name"]) if end else " ".join(words[1:])
    if not name:
        raise BVHError(n, f"expected a name after {word}")
    if not names.add(name):
        raise BVHError(n, f"a second joint named {name!r}: names must be unique")
    return {"name": name, "parent": parent, "offset": None, "channels": (), "end": end}


def _parse_hierarchy(reader: _Reader) -> list[dict]:
    """Joints (name, parent, offset, channels, end site) from HIERARCHY to MOTION."""
    n, line = reader.next("HIERARCHY")
    if line.split() != ["HIERARCHY"]:
        raise BVHError(n, f"expected HIERARCHY, got {line!r}")
    joints: list[dict] = []
    stack: list[int] = []  # indices of the open blocks
    pending: dict | None = None  # a joint whose "{" has not been read yet
    names = _Names()
    while True:
        n, line = reader.next("a joint, '}' or MOTION")
        words = line.split()
        if words[0] in ("ROOT", "JOINT", "End"):
            if pending is not None:
                raise BVHError(n, f"expected '{{' after {pending['name']!r}")
            pending = _open_joint(n, words, joints, stack, names)
        elif words == ["{"]:
            if pending is None:
                raise BVHError(n, "unexpected '{'")
            joints.append(pending)
            stack.append(len(joints) - 1)
            pending = None
        elif words == ["}"]:
            if not stack or pending is not None:
                raise BVHError(n, "unbalanced '}'" if not stack else "expected '{', got '}'")
            if joints[stack[-1]]["offset"] is None:
                raise BVHError(n, f"expected an OFFSET for {joints[stack[-1]]['name']!r}")
            stack.pop()
        elif words[0] in ("OFFSET", "CHANNELS"):
            if not stack or pending is not None:
                raise BVHError(n, f"{words[0]} outside a joint block")
            joint = joints[stack[-1]]
            if words[0] == "OFFSET":
                joint["offset"] = _floats(n, words[1:], 3, "OFFSET")
            elif stack[-1] != len(joints) - 1:  # the frame columns follow the joint order
                raise BVHError(n, f"expected the CHANNELS of {joint['name']!r} before its joints")
            else:
                joint["channels"] = _channels(n, words[1:], joint)
        elif words == ["MOTION"]:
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


def _header_value(reader: _Reader, pattern: str, what: str) -> tuple[int, str]:
    """The line number and the text after the colon of a ``Frames:``/``Frame Time:`` line."""
    n, line = reader.next(what)
    match = re.fullmatch(pattern + r"\s*:(.*)", line)
    if match is None:
        raise BVHError(n, f"expected '{what} <value>', got {line!r}")
    return n, match[1].strip()


def _parse_motion(reader: _Reader, n_channels: int) -> tuple[np.ndarray, float]:
    n, text = _header_value(reader, "Frames", "Frames:")
    try:
        frames = int(text)
    except ValueError:
        raise BVHError(n, f"expected an integer frame count, got {text!r}") from None
    n, text = _header_value(reader, r"Frame\s+Time", "Frame Time:")
    frame_time = _floats(n, text.split(), 1, "Frame Time")[0]
    if frame_time <= 0:
        raise BVHError(n, f"expected a positive frame time, got {frame_time}")
    data = reader.remaining()
    if frames < 0 or frames != len(data):  # checked before anything is allocated
        last = data[-1][0] if data else n
        raise BVHError(last, f"'Frames: {frames}' but the file has {len(data)} frame lines")
    if frames == 0:
        return np.empty((0, n_channels)), frame_time
    try:  # the fast path: numpy parses every frame line at once
        values = np.loadtxt([text for _, text in data], ndmin=2, comments=None)
        fine = values.shape == (frames, n_channels) and bool(np.isfinite(values).all())
    except ValueError:
        fine = False
    if not fine:  # line by line: names the first bad line, and reads any whitespace
        values = np.array(
            [_floats(k, text.split(), n_channels, f"frame {f}") for f, (k, text) in enumerate(data)]
        )
    return values, frame_time


def loads(text: str) -> Motion:
    """Parse BVH text (see :func:`load`)."""
    if not isinstance(text, str):
        raise TypeError(f"expected the BVH text as a str, got {type(text).__name__}")
    reader = _Reader(text)
    joints = _parse_hierarchy(reader)
    n_channels = sum(len(j["channels"]) for j in joints)
    values, frame_time = _parse_motion(reader, n_channels)
    names, parents = [j["name"] for j in joints], [j["parent"] for j in joints]
    skeleton = Skeleton(names, parents, np.array([j["offset"] for j in joints]))
    frames = len(values)
    rotations = np.empty((frames, len(joints), 4))
    translations = np.broadcast_to(skeleton.offsets, (frames, len(joints), 3)).copy()
    column = 0
    for j, joint in enumerate(joints):
        block = values[:, column : column + len(joint["channels"])]
        column += len(joint["channels"])
        turns = [k for k, c in enumerate(joint["channels"]) if c in _ROTATIONS]
        for k, channel in enumerate(joint["channels"]):
            if channel in _POSITIONS:
                translations[:, j, _POSITIONS[channel]] = block[:, k]
        letters = "".join(_ROTATIONS[joint["channels"][k]] for k in turns)
        rotations[:, j] = _axes_rotation(letters, block[:, turns]).array
    return Motion(
        skeleton,
        Quaternion.wrap(rotations),
        translations,
        float(frame_time),
        [j["channels"] for j in joints],
        [j["end"] for j in joints],
    )


def load(path: str | Path) -> Motion:
    """Read a BVH file into a :class:`Motion` (see the module docstring for the semantics)."""
    return loads(Path(path).read_text(encoding="utf-8", errors="replace"))


# ---- writing ----------------------------------------------------------------------------------


def _check_structure(motion: Motion) -> None:
    """ValueError/TypeError unless the skeleton, channels and End Sites can be written."""
    skeleton = motion.skeleton
    if not isinstance(skeleton, Skeleton):
        raise TypeError(f"expected motion.skeleton to be a Skeleton, got {skeleton!r}")
    count = len(skeleton)
    if len(motion.channels) != count or len(motion.end_sites) != count:
        raise ValueError(
            f"expected channels and end_sites for each of the {count} joints, got "
            f"{len(motion.channels)} and {len(motion.end_sites)}"
        )
    names, has_children = _Names(), np.zeros(count, bool)
    has_children[skeleton.parents[1:]] = True
    for j, name in enumerate(skeleton.names):
        parent, channels, end = skeleton.parents[j], tuple(motion.channels[j]), motion.end_sites[j]
        if name != " ".join(name.split()) or not name:
            raise ValueError(
                f"cannot write joint {name!r}: a BVH name is non-empty, with single spaces "
                "between words (no tabs, newlines, or spaces at either end)"
            )
        unknown = [c for c in channels if c not in _ROTATIONS and c not in _POSITIONS]
        if unknown or len(set(channels)) != len(channels):
            raise ValueError(
                f"cannot write joint {name!r}: expected distinct channels among "
                f"{', '.join([*_POSITIONS, *_ROTATIONS])}, got {channels}"
            )
        if end is not False and end is not True and not isinstance(end, np.bool_):
            raise TypeError(f"expected end_sites[{j}] to be True or False, got {end!r}")
        if end and (j == 0 or channels or has_children[j]):
            raise ValueError(f"joint {name!r} is an End Site: expected no channels or children")
        if end and name != (expected := names.end_site(skeleton.names[parent])):
            raise ValueError(
                f"End Site {name!r} would be read back as {expected!r}: rename it, or make it "
                "a joint with no channels (end_sites[j] = False)"
            )
        names.add(name)


def _check_motion(motion: Motion) -> tuple[Quaternion, np.ndarray]:
    """The unit rotations and the translations of a motion that can be written."""
    _check_structure(motion)
    time = motion.frame_time
    if not isinstance(time, Real) or isinstance(time, bool) or not 0 < time < np.inf:
        raise ValueError(f"expected a positive finite frame_time in seconds, got {time!r}")
    rotations = motion.skeleton.unit_rotations(motion.rotations)
    translations = as_float_array(motion.translations, "translations", (3,))
    expected = (rotations.shape[0], len(motion.skeleton), 3)
    if rotations.ndim != 2 or translations.shape != expected:
        raise ValueError(
            f"expected rotations (F, J) and translations {expected}, got rotations "
            f"{rotations.shape} and translations {translations.shape}"
        )
    if rotations.shape[0] and not any(motion.channels):
        raise ValueError(
            f"cannot write {rotations.shape[0]} frames but no channels: the frame lines would "
            "be blank, and a reader skips blank lines"
        )
    return rotations, translations


def _circle_distance(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Sum over the last axis of the angle differences in degrees, each wrapped to ±180°."""
    return np.abs((x - y + 180.0) % 360.0 - 180.0).sum(axis=-1)


def _joint_angles(name: str, letters: str, rotations: Quaternion) -> np.ndarray:
    """Angles ``(F, k)`` in degrees about ``letters`` (k ≤ 3) that give ``rotations`` ``(F,)``.

    Every rotation has two Tait–Bryan angle triples for the order ``letters`` + the missing
    axes: ``(a, b, c)`` with ``|b| ≤ 90°`` and ``(a + 180°, 180° − b, c + 180°)``. With fewer
    than three channels, each frame takes the one whose first k angles reproduce it. With
    three, a frame switches solution where that is the nearer step from the previous frame
    (the map between them is an isometry, so the rule does not depend on the current
    solution: a cumulative parity), so a middle angle may pass ±90°. Then each channel is
    unwrapped frame to frame: no step jumps by 360°. ``ValueError`` if no k angles
    reproduce a frame.
    """
    k = len(letters)
    order = letters + "".join(a for a in "XYZ" if a not in letters)
    with warnings.catch_warnings():  # at a lock any split is as good: the rotation is kept
        warnings.simplefilter("ignore", GimbalLockWarning)
        first = rotations.to_euler(order, degrees=True)
    a, b, c = np.moveaxis(first, -1, 0)
    second = np.stack([a + 180, 180 - b, c + 180], axis=-1)
    if k == 3:
        switch = _circle_distance(second[1:], first[:-1]) < _circle_distance(first[1:], first[:-1])
        use_second = np.concatenate([[False], np.cumsum(switch) % 2 == 1])[: len(first)]
    else:
        errors = [rotations.angle_to(_axes_rotation(letters, x[:, :k])) for x in (first, second)]
        use_second = errors[1] < errors[0]
        worst = np.minimum(*errors)
        if np.any(worst > _TOLERANCE):
            f = int(np.argmax(worst))
            raise ValueError(
                f"cannot write joint {name!r}: its rotation in frame {f} is "
                f"{np.rad2deg(worst[f]):.3g}° away from any rotation about its "
                f"{k} rotation channel(s) {' '.join(letters) or '(none)'}"
            )
    angles = np.where(use_second[:, None], second, first)[:, :k]
    return np.unwrap(angles, period=360.0, axis=0)


def _joint_columns(motion: Motion, j: int, rotations: Quaternion, t: np.ndarray) -> np.ndarray:
    """The channel values ``(F, n)`` of joint ``j``, in its channel order.

    Translations without a position channel must be the OFFSET (the file cannot hold them).
    """
    channels, name = tuple(motion.channels[j]), motion.skeleton.names[j]
    offset = motion.skeleton.offsets[j]
    for axis in set(range(3)) - {_POSITIONS[c] for c in channels if c in _POSITIONS}:
        lost = ~np.isclose(t[:, axis], offset[axis], rtol=1e-12, atol=1e-12)
        if lost.any():
            f = int(np.argmax(lost))
            raise ValueError(
                f"cannot write joint {name!r}: its translation along {'XYZ'[axis]} in frame {f} "
                f"is {t[f, axis]} but it has no {'XYZ'[axis]}position channel, so the file "
                f"would give its OFFSET {offset[axis]}"
            )
    letters = "".join(_ROTATIONS[c] for c in channels if c in _ROTATIONS)
    angles = iter(_joint_angles(name, letters, rotations).T)
    columns = [t[:, _POSITIONS[c]] if c in _POSITIONS else next(angles) for c in channels]
    return np.stack(columns, axis=-1) if columns else np.empty((len(t), 0))


def _numbers(values: np.ndarray) -> str:
    """Numbers separated by spaces, each in the shortest form that reads back exactly."""
    return " ".join(map(repr, values.tolist()))


def dumps(motion: Motion) -> str:
    """BVH text of a motion (see :func:`save`)."""
    rotations, translations = _check_motion(motion)
    skeleton, out, open_blocks = motion.skeleton, ["HIERARCHY"], []
    for j, name in enumerate(skeleton.names):
        while open_blocks and open_blocks[-1] != skeleton.parents[j]:
            open_blocks.pop()
            out.append("  " * len(open_blocks) + "}")
        if j and not open_blocks:
            raise ValueError(
                f"cannot write joint {name!r}: BVH lists joints depth first, so its parent "
                "must be the joint before it or one of that joint's ancestors"
            )
        pad, channels = "  " * len(open_blocks), tuple(motion.channels[j])
        head = "End Site" if motion.end_sites[j] else ("ROOT " if j == 0 else "JOINT ") + name
        out += [pad + head, pad + "{", pad + "  OFFSET " + _numbers(skeleton.offsets[j])]
        if not motion.end_sites[j]:
            out.append(pad + "  " + " ".join(["CHANNELS", str(len(channels)), *channels]))
        open_blocks.append(j)
    out += ["  " * k + "}" for k in range(len(open_blocks) - 1, -1, -1)]
    values = np.concatenate(
        [
            _joint_columns(motion, j, rotations[:, j], translations[:, j])
            for j in range(len(skeleton))
        ],
        axis=1,
    )
    out += ["MOTION", f"Frames: {len(values)}", f"Frame Time: {float(motion.frame_time)!r}"]
    out += [_numbers(row) for row in values]
    return "\n".join(out) + "\n"


def save(path: str | Path, motion: Motion) -> None:
    """Write a motion as BVH, so that ``load`` gives it back (module docstring).

    Euler channels are unwrapped frame to frame (a channel that turns steadily goes past
    180° instead of jumping by 360°); position channels are written as given.

    Raises
    ------
    ValueError, TypeError
        Before anything is written, if the motion cannot be saved: names that a BVH file
        cannot hold, a non-positive or non-finite frame time, non-finite translations, zero
        rotations, rotations or translations the joint's channels cannot express, joints
        not in depth-first order.
    """
    text = dumps(motion)
    Path(path).write_text(text, encoding="utf-8")
