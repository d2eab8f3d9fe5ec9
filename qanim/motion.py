"""A motion: a skeleton and its local rotations and translations, frame by frame (chapter 08).

What :func:`qanim.bvh.load` reads and :func:`qanim.bvh.save` writes, what
:func:`qanim.keyframes.fit` reduces to key frames and what :class:`qanim.viz.player.Player`
plays; it knows nothing of the file format.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from qanim._validate import as_float_array
from qanim.interpolate import slerp
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton

__all__ = ["Motion"]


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

    def sample(self, times: ArrayLike) -> tuple[Quaternion, np.ndarray]:
        """Local rotations ``(..., J)`` and translations ``(..., J, 3)`` at ``times`` (seconds).

        Between frames: slerp for rotations, linear for translations; times outside the clip
        are clamped to its first or last frame.

        Raises
        ------
        ValueError
            If ``times`` are not finite real numbers, or the motion has no frames.
        """
        times = as_float_array(times, "times")
        if self.n_frames == 0:
            raise ValueError("cannot sample a motion with no frames")
        with np.errstate(over="ignore"):  # times beyond float64 / frame_time: the last frame
            position = np.clip(times / self.frame_time, 0, self.n_frames - 1)
        i = np.minimum(position.astype(int), max(self.n_frames - 2, 0))
        j = np.minimum(i + 1, self.n_frames - 1)
        u = (position - i)[..., None]
        rotations = slerp(self.rotations[i], self.rotations[j], u)
        u = u[..., None]
        return rotations, (1 - u) * self.translations[i] + u * self.translations[j]
