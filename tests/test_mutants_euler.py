"""Properties of qanim.euler that mutation testing found untested (issue 16).

Each test states a documented property or a reference value; together they kill the mutmut
survivors of ``benchmarks/mutation.sh euler`` (benchmarks/mutation-summary.md).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import qanim
from qanim import Quaternion, euler
from qanim.testing import assert_same_rotation

TAIT_BRYAN = list(euler.TAIT_BRYAN)
PROPER = list(euler.PROPER_EULER)
degrees = st.floats(-180.0, 180.0)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: euler.wrap_angle([0.0, np.nan]), "angle"),
        (lambda: euler.clamp([0.0, np.inf, 0.0], -1.0, 1.0), "Euler angles"),
        (lambda: euler.clamp([0.0, 0.0, 0.0], [np.nan, 0.0, 0.0], 1.0), "low"),
        (lambda: euler.clamp([0.0, 0.0, 0.0], -1.0, [1.0, np.nan, 1.0]), "high"),
        (lambda: euler.is_gimbal_lock([0.0, 0.0, 0.0], "XYZ", tolerance=-1e-3), "tolerance"),
        (lambda: euler.is_gimbal_lock([0.0, np.nan, 0.0], "XYZ"), "Euler angles"),
        (lambda: euler.from_matrix(np.full((3, 3), np.nan), "XYZ"), "matrix"),
    ],
    ids=["wrap_angle", "clamp-angles", "clamp-low", "clamp-high", "tolerance", "lock", "matrix"],
)
def test_bad_input_is_named_as_the_student_typed_it(call, name):
    with pytest.raises(ValueError, match=rf"^{name} must"):
        call()


@pytest.mark.parametrize(
    "call",
    [
        lambda: euler.clamp([0.1, 0.2], -1.0, 1.0),  # scalar limits would broadcast to two
        lambda: euler.is_gimbal_lock([0.1, 0.2], "XYZ"),  # a middle angle, but no third
        lambda: euler.angular_velocity_jacobian([0.1, 0.2, 0.3, 0.4], "XYZ"),
    ],
    ids=["clamp", "is_gimbal_lock", "jacobian"],
)
def test_euler_angles_come_in_threes(call):
    with pytest.raises(ValueError, match=r"^Euler angles must have shape \(\.\.\., 3\)"):
        call()


def test_from_euler_defaults_to_intrinsic_radians():
    """Module docstring: intrinsic ZYX(a, b, c) is R_Z(a) R_Y(b) R_X(c), angles in radians."""
    a, b, c = 1.2, -0.4, 0.7
    turns = [Quaternion.from_axis_angle(axis, t) for axis, t in zip(np.eye(3)[::-1], (a, b, c))]
    assert_same_rotation(Quaternion.from_euler([a, b, c], "ZYX"), turns[0] * turns[1] * turns[2])


@given(st.lists(degrees, min_size=3, max_size=3), degrees)
def test_equal_limits_fix_the_joint_at_that_angle(angles, fixed):
    """``low == high`` is a fixed joint (``low ≤ high`` is the rule, not ``low < high``)."""
    np.testing.assert_array_equal(euler.clamp(angles, fixed, fixed), [fixed] * 3)


@pytest.mark.parametrize("order", TAIT_BRYAN + PROPER)
def test_a_lock_in_degrees_is_found_at_90_degrees_or_0_and_180(order):
    """The middle angle typed in degrees: ±90° locks Tait–Bryan orders, 0°/180° proper ones."""
    locked = [90.0, -90.0] if order in TAIT_BRYAN else [0.0, 180.0]
    free = [0.0, 45.0] if order in TAIT_BRYAN else [90.0, 45.0]
    angles = [[30.0, middle, -20.0] for middle in locked + free]
    found = euler.is_gimbal_lock(angles, order, degrees=True)
    np.testing.assert_array_equal(found, [True, True, False, False])


@given(st.sampled_from(TAIT_BRYAN + PROPER), st.floats(-np.pi, np.pi))
def test_the_lock_tolerance_is_inclusive(order, middle):
    """Locked when ``|cos β|`` (Tait–Bryan) or ``|sin β|`` (proper) is *at most* the tolerance."""
    measure = abs(np.cos(middle)) if order in TAIT_BRYAN else abs(np.sin(middle))
    assert euler.is_gimbal_lock([0.0, middle, 0.0], order, tolerance=measure)
    assert euler.is_gimbal_lock([0.0, 0.0, 0.0], PROPER[0], tolerance=0.0)  # sin 0 is exactly 0


@given(
    st.sampled_from(TAIT_BRYAN + PROPER),
    st.booleans(),
    st.sampled_from(["world", "body"]),
    st.lists(degrees, min_size=3, max_size=3),
)
def test_the_jacobian_of_angles_in_degrees_is_that_of_the_same_angles_in_radians(
    order, intrinsic, frame, angles
):
    """``degrees=True`` changes how the angles are read, not the rates (per radian)."""
    in_degrees = euler.angular_velocity_jacobian(
        angles, order, intrinsic=intrinsic, frame=frame, degrees=True
    )
    in_radians = euler.angular_velocity_jacobian(
        np.deg2rad(angles), order, intrinsic=intrinsic, frame=frame
    )
    np.testing.assert_allclose(in_degrees, in_radians, atol=1e-12)


@given(st.sampled_from(TAIT_BRYAN + PROPER), st.booleans())
def test_the_body_jacobian_of_a_batch_is_the_world_one_seen_from_the_body(order, intrinsic):
    """``J_body = Rᵀ J_world`` for every frame of a batch ``(F, 3)`` (not only one triple)."""
    angles = np.array([[0.3, -1.1, 2.0], [-2.5, 0.4, 0.9], [1.0, 2.0, -0.5]])
    world = euler.angular_velocity_jacobian(angles, order, intrinsic=intrinsic)
    body = euler.angular_velocity_jacobian(angles, order, intrinsic=intrinsic, frame="body")
    rotations = euler.to_matrix(angles, order, intrinsic=intrinsic)
    np.testing.assert_allclose(body, np.swapaxes(rotations, -1, -2) @ world, atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(body), np.linalg.det(world), atol=1e-12)


def _turn(axis: int, cosine: float, sine: float) -> np.ndarray:
    """The rotation matrix about ``axis`` with exactly these entries (``c² + s² = 1`` in float)."""
    i, j = sorted({0, 1, 2} - {axis})
    r = np.eye(3)
    r[i, i] = r[j, j] = cosine
    r[j, i], r[i, j] = (sine, -sine) if axis != 1 else (-sine, sine)
    return r


@pytest.mark.parametrize(
    ("order", "matrix"),
    [
        ("XYZ", _turn(1, euler.LOCK_TOLERANCE, 1.0)),  # |cos β| is exactly the tolerance
        ("XYX", _turn(1, 1.0, euler.LOCK_TOLERANCE)),  # |sin β| is
    ],
    ids=["tait-bryan", "proper"],
)
def test_from_matrix_treats_a_measure_equal_to_the_tolerance_as_locked(order, matrix):
    """Module docstring: locked when ``|cos β|`` (or ``|sin β|``) is *at most* the tolerance."""
    with pytest.warns(euler.GimbalLockWarning):
        angles = euler.from_matrix(matrix, order)
    assert angles[2] == 0.0  # the third angle is set to 0 at a lock
    np.testing.assert_allclose(euler.to_matrix(angles, order), matrix, atol=1e-12)


def test_the_gimbal_lock_warning_points_at_the_callers_line():
    """``stacklevel``: the warning names the student's cell, not a line inside qanim."""
    with pytest.warns(euler.GimbalLockWarning) as caught:
        euler.from_matrix(_turn(1, 0.0, 1.0), "XYZ")
    with pytest.warns(euler.GimbalLockWarning) as too:
        Quaternion.from_axis_angle([0.0, 1.0, 0.0], np.pi / 2).to_euler("XYZ")
    package = Path(qanim.__file__).parent  # under mutmut the caller's frame is its trampoline
    assert package not in Path(caught[0].filename).parents, caught[0].filename
    assert package not in Path(too[0].filename).parents, too[0].filename
