"""Skeletons: a hierarchy of joints, each bone relative to its parent, and forward kinematics.

A skeleton lists its joints with parents before children (index −1 for the root). Each
joint has a rest **offset**: the bone vector from its parent joint to it, in the parent's
frame. A pose gives every joint a **local rotation** (relative to its parent); forward
kinematics concatenates them down each chain (chapter 08, slide "Computing a Sensor
Position"):

    R_world[j] = R_world[parent] · R_local[j]
    p_world[j] = p_world[parent] + R_world[parent] · t[j]

where ``t[j]`` is the offset (or a per-frame translation, e.g. a BVH root's position).
Everything is vectorised over leading frame axes; the only Python loop is over joints.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from qanim import _kernels as kernels
from qanim._validate import as_float_array
from qanim.joints import Joint
from qanim.quaternion import Quaternion

__all__ = ["Skeleton"]

_TREE_KEYS = ("name", "offset", "joint", "children")


def _indices(parents: Sequence[int]) -> np.ndarray:
    """Parent indices as an int array; ``ValueError`` unless they are integers."""
    try:
        array = np.asarray(parents)
    except ValueError:
        raise ValueError(
            f"expected a list of integer parent indices, got {parents!r:.80}"
        ) from None
    if array.dtype.kind not in "iu" and (array.size or array.dtype.kind != "f"):  # [] is float
        raise ValueError(f"expected integer parent indices, got {parents!r:.80}")
    return array.astype(int)


def _tree_node(node: Any, where: str, seen: set[int]) -> str:
    """The name of a ``from_tree`` node, after checking its keys and that it is new."""
    if not isinstance(node, Mapping):
        raise TypeError(
            f"{where}: expected a dict with keys {', '.join(_TREE_KEYS)}, got {node!r:.80}"
        )
    name = node.get("name")
    if not isinstance(name, str) or not name:
        raise ValueError(
            f'{where}: expected a non-empty str under "name", got {name!r:.80} (keys: '
            f"{', '.join(map(repr, node))})"
        )
    if id(node) in seen:
        raise ValueError(
            f"node {name!r} ({where}) is reached twice: a cycle, or a subtree shared by two "
            "parents; a tree holds each node once"
        )
    seen.add(id(node))
    unknown = [key for key in node if key not in _TREE_KEYS]
    if unknown:
        raise ValueError(
            f"node {name!r}: unknown key {unknown[0]!r}; the allowed keys are "
            f"{', '.join(_TREE_KEYS)}"
        )
    return name


def _rotations(value: Quaternion | ArrayLike) -> Quaternion:
    """Quaternions from ``value`` without rejecting NaN yet (the caller names the joint)."""
    if isinstance(value, Quaternion):
        return value
    raw = np.asarray(value)
    if raw.dtype.kind in "fiu" and raw.shape[-1:] == (4,):
        return Quaternion.wrap(raw.astype(float))  # a copy: the caller's array stays writable
    return Quaternion(value)  # its checks and messages for everything else


class Skeleton:
    """Joint names, parent indices and rest offsets.

    Parameters
    ----------
    names
        Unique joint names, in order (parents before children).
    parents
        Parent index of each joint; −1 for the root (only the first joint).
    offsets
        ``(J, 3)`` bone vectors from the parent joint, in the parent's frame (for the
        root: its position at rest).
    joints
        Optional :class:`qanim.joints.Joint` per joint (kind and limits); default: ball
        joints without limits.
    """

    def __init__(
        self,
        names: Sequence[str],
        parents: Sequence[int],
        offsets: ArrayLike,
        joints: Sequence[Joint | None] | None = None,
    ) -> None:
        if isinstance(names, str) or not all(isinstance(n, str) and n for n in names):
            raise ValueError(f"expected a list of non-empty joint names (str), got {names!r}")
        self.names = list(names)
        self.parents = _indices(parents)
        self.offsets = as_float_array(offsets, "offsets", (3,))
        j = len(self.names)
        if j == 0:
            raise ValueError("a skeleton needs at least one joint")
        if self.parents.shape != (j,) or self.offsets.shape != (j, 3):
            raise ValueError(
                f"expected {j} parents and offsets (J, 3) for {j} names, got "
                f"{self.parents.shape} and {self.offsets.shape}"
            )
        if len(set(self.names)) != j:
            raise ValueError("joint names must be unique")
        if self.parents[0] != -1 or np.any(self.parents[1:] < 0):
            raise ValueError("the first joint must be the only root (parent −1)")
        if np.any(self.parents[1:] >= np.arange(1, j)):
            raise ValueError("every parent must come before its children")
        free = Joint.ball("ZYX", (-180, -90, -180), (180, 90, 180), degrees=True)
        joints = list(joints) if joints is not None else [None] * j
        if len(joints) != j:
            raise ValueError(f"expected {j} joints, got {len(joints)}")
        for name, joint in zip(self.names, joints):
            if joint is not None and not (hasattr(joint, "limit") and hasattr(joint, "dof")):
                raise TypeError(f"expected a qanim.joints.Joint for {name!r}, got {joint!r}")
        self.joints = [free if joint is None else joint for joint in joints]

    @classmethod
    def from_tree(cls, tree: Mapping[str, Any]) -> Skeleton:
        """Build from a nested description ``{"name", "offset", "joint", "children": [...]}``.

        ``offset`` (default ``(0, 0, 0)``), ``joint`` (default: a ball joint without limits)
        and ``children`` are optional. The tree is walked without recursion, so any depth
        works; joints are numbered in depth-first order (parents first).

        Raises
        ------
        ValueError
            Naming the node: a missing or empty ``"name"``, a key other than the four above
            (e.g. a misspelled ``"childs"``), a bad offset, or a node reached twice (a cycle,
            or a subtree shared by two parents).
        TypeError
            If a node is not a dict or ``children`` is not a list of them.
        """
        names, parents, offsets, joints = [], [], [], []
        seen: set[int] = set()
        stack = [(tree, -1, "the root node")]
        while stack:
            node, parent, where = stack.pop()
            name = _tree_node(node, where, seen)
            names.append(name)
            parents.append(parent)
            offsets.append(as_float_array(node.get("offset", (0.0, 0.0, 0.0)), f"{name!r} offset"))
            if offsets[-1].shape != (3,):
                raise ValueError(f"node {name!r}: expected an offset of 3 numbers")
            joints.append(node.get("joint"))
            children = node.get("children", [])
            if not isinstance(children, (list, tuple)):
                raise TypeError(f"node {name!r}: expected a list of children, got {children!r}")
            index = len(names) - 1
            stack.extend(
                (child, index, f"child {k} of {name!r}")
                for k, child in reversed(list(enumerate(children)))
            )
        return cls(names, parents, np.array(offsets), joints)

    def rest_pose(self, shape: int | tuple[int, ...] = ()) -> Quaternion:
        """Local rotations of the rest pose: the identity for every joint, ``shape + (J,)``."""
        shape = (shape,) if isinstance(shape, (int, np.integer)) else tuple(shape)
        return Quaternion.identity(shape + (len(self),))

    def pose(self, rotations: Mapping[str | int, Any]) -> Quaternion:
        """Local rotations ``(J,)``: the rest pose with the given joints (by name) turned.

        Each rotation is normalised (see :meth:`unit_rotations`).
        """
        if not isinstance(rotations, Mapping):
            raise TypeError(f"expected a dict {{joint name: quaternion}}, got {rotations!r:.80}")
        array = self.rest_pose().array.copy()
        for name, q in rotations.items():
            q = _rotations(q)
            if q.shape != ():
                raise ValueError(f"expected one quaternion for {name!r}, got shape {q.shape}")
            array[self.index(name)] = q.array
        return self.unit_rotations(array)

    def unit_rotations(self, local_rotations: Quaternion | ArrayLike) -> Quaternion:
        """Local rotations ``(..., J)`` as unit quaternions ``q / |q|``.

        A non-unit quaternion stands for the rotation of ``q / |q|`` (as in
        :meth:`Quaternion.rotate`), so it is normalised; a zero one is no rotation at all.

        Raises
        ------
        ValueError
            For the wrong shape, or a zero, NaN or infinite quaternion: the message names
            the joint and, for a batch, the frame index.
        """
        q = _rotations(local_rotations)
        if q.shape[-1:] != (len(self),):
            raise ValueError(
                f"expected local rotations of shape (..., {len(self)}) (one per joint), got "
                f"{q.shape}"
            )
        a = q.array
        with np.errstate(over="ignore"):  # components near 1e308: not unit, normalised below
            square = np.einsum("...i,...i->...", a, a)
        if np.all(np.abs(square - 1.0) <= 1e-15):
            return q  # unit already (the common case; 6 ms less for a 2752-frame clip)
        bad = ~(np.isfinite(a).all(axis=-1) & np.any(a != 0, axis=-1))
        if bad.any():
            index = tuple(int(i) for i in np.argwhere(bad)[0])
            frame = f" in frame {index[:-1] if len(index) > 2 else index[0]}" if index[:-1] else ""
            raise ValueError(
                f"the local rotation of joint {self.names[index[-1]]!r}{frame} is "
                f"{a[index].tolist()}: expected a non-zero, finite quaternion"
            )
        return Quaternion.wrap(kernels.normalize(a))  # scaled: tiny and huge ones exactly

    def __len__(self) -> int:
        return len(self.names)

    def index(self, joint: str | int) -> int:
        """The index of a joint given by name or index."""
        if isinstance(joint, (int, np.integer)):
            if not 0 <= joint < len(self):
                raise ValueError(f"joint index {joint} out of range 0..{len(self) - 1}")
            return int(joint)
        try:
            return self.names.index(joint)
        except ValueError:
            raise ValueError(f"no joint named {joint!r}; joints: {', '.join(self.names)}") from None

    def children(self, joint: str | int) -> list[int]:
        """Indices of the joints whose parent is ``joint``."""
        return np.flatnonzero(self.parents == self.index(joint)).tolist()

    def chain(self, joint: str | int) -> list[int]:
        """Indices from the root down to ``joint``."""
        j, path = self.index(joint), []
        while j >= 0:
            path.append(j)
            j = int(self.parents[j])
        return path[::-1]

    def depth(self, joint: str | int) -> int:
        """Number of bones between the root and ``joint``."""
        return len(self.chain(joint)) - 1

    def __str__(self) -> str:
        lines = []
        for j, name in enumerate(self.names):
            offset = ", ".join(f"{v:g}" for v in self.offsets[j])
            kind = self.joints[j].kind
            lines.append(f"{'  ' * self.depth(j)}{name}  ({offset})  {kind}")
        return "\n".join(lines)

    def __repr__(self) -> str:
        return f"Skeleton({len(self)} joints, root {self.names[0]!r})"

    def forward_kinematics(
        self, local_rotations: Quaternion, translations: ArrayLike | None = None
    ) -> tuple[Quaternion, np.ndarray]:
        """World rotations ``(..., J)`` and world positions ``(..., J, 3)`` of every joint.

        ``local_rotations`` ``(..., J)`` rotate each joint relative to its parent; a
        non-unit quaternion is normalised (it stands for the rotation of ``q / |q|``, see
        :meth:`unit_rotations`), so the world rotations are unit quaternions.
        ``translations`` ``(..., J, 3)`` replace the offsets where given (default: the
        offsets, for every frame); they broadcast against the rotations' frame axes.

        Raises
        ------
        ValueError
            For a zero, NaN or infinite rotation (naming the joint and the frame), shapes
            that do not fit the skeleton, or positions too large for floating point.
        """
        local = self.unit_rotations(local_rotations)
        frames = local.shape[:-1]
        t = (
            self.offsets
            if translations is None
            else as_float_array(translations, "translations", (3,))
        )
        try:
            t = np.broadcast_to(t, frames + (len(self), 3))
        except ValueError:
            raise ValueError(
                f"expected translations that broadcast to {frames + (len(self), 3)} (frames, "
                f"joints, 3), got shape {t.shape}"
            ) from None
        # joint-major, contiguous working copies: each step below reads whole rows
        local_rows = np.ascontiguousarray(np.moveaxis(local.array, -2, 0))
        t_rows = np.ascontiguousarray(np.moveaxis(t, -2, 0))
        rotations, positions = np.empty_like(local_rows), np.empty_like(t_rows)
        with np.errstate(over="ignore", invalid="ignore"):  # overflow is reported below
            for j, parent in enumerate(self.parents):
                if parent < 0:
                    rotations[j], positions[j] = local_rows[j], t_rows[j]
                else:
                    rotations[j] = kernels.multiply(rotations[parent], local_rows[j])
                    turned = kernels.rotate(rotations[parent], t_rows[j])
                    positions[j] = positions[parent] + turned
        if not np.isfinite(positions).all():
            raise ValueError(
                "the world positions overflow (beyond ±1.8e308): expected smaller translations"
            )
        return Quaternion.wrap(np.moveaxis(rotations, 0, -2)), np.moveaxis(positions, 0, -2)

    def sensor_position(
        self,
        joint: str | int,
        point: ArrayLike,
        local_rotations: Quaternion,
        translations: ArrayLike | None = None,
    ) -> np.ndarray:
        """World position ``(..., 3)`` of a point fixed in a joint's frame (a "sensor").

        The point rides on the bone that starts at ``joint``: ``p_joint + R_joint · point``.
        """
        j = self.index(joint)
        rotations, positions = self.forward_kinematics(local_rotations, translations)
        return positions[..., j, :] + rotations[..., j].rotate(as_float_array(point, "point", (3,)))
