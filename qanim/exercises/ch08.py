"""Exercises of chapter 08 (skeletons): the fingertip of an arm by concatenated transforms."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from qanim.exercises.framework import Verdict, check
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton

ARM = Skeleton(
    ["shoulder", "elbow", "wrist", "fingertip"],
    [-1, 0, 1, 2],
    [[0, 0, 1.4], [0.3, 0, 0], [0.25, 0, 0], [0.1, 0, 0]],
)

_POSES = [Quaternion.identity(4), Quaternion.random(4, rng=8), Quaternion.random(4, rng=9)]


def _fingertip(local: Quaternion) -> np.ndarray:
    return ARM.forward_kinematics(local)[1][3]


def _reversed_chain(local: Quaternion) -> np.ndarray:
    """A typical mistake: each offset turned by the joint's own rotation, not its parent's."""
    rotation, position = Quaternion.identity(), np.zeros(3)
    for j in range(4):
        rotation = rotation * local[j]
        position = position + rotation.rotate(ARM.offsets[j])
    return position


def check_fingertip(student: Callable[[Quaternion], Any]) -> Verdict:
    """Exercise: ``fingertip(local)`` → world position of the chapter-08 arm's fingertip."""
    return check(
        "Fingertip by forward kinematics",
        student,
        _fingertip,
        [(q,) for q in _POSES],
        hint="walk down the chain: p += R · offset[j], then R = R · R_local[j].",
        diagnoses=[
            (
                _reversed_chain,
                "a bone's offset is turned by its parent's rotation, "
                "not by its own joint's: add the offset before updating R.",
            )
        ],
    )
