"""Exercises of chapter 01 (articulated figures): degrees of freedom, in-betweening."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from qanim import characters
from qanim.exercises.framework import Verdict, check
from qanim.skeleton import Skeleton


def _dof(skeleton: Skeleton) -> int:
    return 6 + sum(joint.dof for joint in skeleton.joints[1:])


def _joints_only(skeleton: Skeleton) -> int:
    return sum(joint.dof for joint in skeleton.joints)


def check_total_dof(student: Callable[[Skeleton], Any]) -> Verdict:
    """Exercise: ``total_dof(skeleton)`` → 6 for the free root plus every other joint's DOF."""
    return check(
        "Degrees of freedom of a character",
        student,
        _dof,
        [(characters.arm(),), (characters.humanoid(),)],
        hint="the root moves freely (3 translations, 3 rotations); every other joint adds .dof.",
        diagnoses=[(_joints_only, "the root is free: 3 translations and 3 rotations, not 3.")],
    )


KEY_TIMES = np.array([0.0, 1.0, 2.0])
KEY_ANGLES = np.array([10.0, 90.0, 30.0])


def _elbow(t: float) -> np.ndarray:
    return np.interp(t, KEY_TIMES, KEY_ANGLES)


def check_inbetween(student: Callable[[float], Any]) -> Verdict:
    """Exercise: ``elbow_angle(t)`` → linear in-between of keys 10° (0 s), 90° (1 s), 30° (2 s)."""
    return check(
        "Linear in-betweening",
        student,
        _elbow,
        [(0.0,), (0.25,), (1.0,), (1.5,), (2.0,)],
        hint="find the two keys around t, then angle = a0 + (t − t0)/(t1 − t0) · (a1 − a0).",
        diagnoses=[
            (lambda t: np.interp(t, [0.0, 2.0], [10.0, 30.0]), "the middle key at 1 s is missing.")
        ],
    )
