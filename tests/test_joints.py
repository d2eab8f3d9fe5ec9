"""Joints with 1, 2, 3 degrees of freedom and the rotations their limits allow."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given
from numpy.testing import assert_allclose

from qanim import Quaternion, euler
from qanim.constraints import cone_angle, twist_angle
from qanim.joints import Joint
from tests.conftest import rotations

ELBOW = Joint.hinge("Y", 0, 150)
WRIST = Joint.universal("ZY", (-30, -70), (30, 70))
SHOULDER = Joint.ball("ZYX", (-90, -60, -80), (90, 170, 80))
HIP = Joint.cone([0, 0, -1], 60, -30, 30)


def test_hinge_keeps_only_its_axis_and_range():
    assert ELBOW.dof == 1
    assert_allclose(np.rad2deg(ELBOW.rotation([40]).angle()), 40)
    assert_allclose(
        ELBOW.limit(ELBOW.rotation([200])).array, ELBOW.rotation([150]).array, atol=1e-12
    )
    off_axis = Quaternion.from_axis_angle([1, 0, 0], 0.5) * ELBOW.rotation([30])
    limited = ELBOW.limit(off_axis)
    assert_allclose(np.cross(limited.vector, [0, 1, 0]), 0, atol=1e-15)  # about y only


@given(rotations())
def test_every_limit_returns_an_allowed_rotation(q):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", euler.GimbalLockWarning)
        shoulder = SHOULDER.limit(q).to_euler("ZYX", degrees=True)
        wrist = WRIST.limit(q).to_euler("ZYX", degrees=True)
    assert np.all(shoulder >= np.array(SHOULDER.low) - 1e-6) and np.all(
        shoulder <= np.array(SHOULDER.high) + 1e-6
    )
    assert abs(wrist[2]) < 1e-6 and np.all(np.abs(wrist[:2]) <= [30 + 1e-6, 70 + 1e-6])
    hip = HIP.limit(q)
    assert cone_angle(hip, [0, 0, -1]) <= np.deg2rad(60) + 1e-9
    assert abs(twist_angle(hip, [0, 0, -1])) <= np.deg2rad(30) + 1e-9
    assert 0 <= np.rad2deg(twist_angle(ELBOW.limit(q), [0, 1, 0])) <= 150 + 1e-9


def test_allowed_rotations_are_kept():
    inside = SHOULDER.rotation([20, 30, -10])
    assert_allclose(SHOULDER.limit(inside).array, inside.array, atol=1e-12)
    gentle = Quaternion.from_axis_angle([1, 0, 0], 0.3)
    assert_allclose(HIP.limit(gentle).array, gentle.array, atol=1e-12)
    assert Joint.fixed().limit(gentle) == Quaternion.identity()


@pytest.mark.parametrize(
    "build, message",
    [
        (lambda: Joint.hinge("W", 0, 1), "axis letters"),
        (lambda: Joint.hinge("X", 10, 0), "low ≤ high"),
        (lambda: Joint.universal("ZZ", (0, 0), (1, 1)), "two different axes"),
        (lambda: Joint.ball("XXY", (0, 0, 0), (1, 1, 1)), "unknown Euler order"),
        (lambda: Joint.cone([0, 0, 0], 30, -1, 1), "non-zero"),
        (lambda: Joint.cone([1, 0, 0], 200, -1, 1), r"\[0, 180\]"),
        (lambda: ELBOW.rotation([1, 2]), "takes 1 angles"),
        (lambda: HIP.rotation([1, 2, 3]), "no angle parametrisation"),
    ],
)
def test_bad_joints(build, message):
    with pytest.raises(ValueError, match=message):
        build()
