"""Fuzzing the public modules quaternion and euler: hostile input gets a clear error or a
finite, correct result — never NaN, inf, an IndexError or a numpy warning.

Inputs are random shapes (including empty ones and wrong trailing axes), dtypes (float,
int, bool, complex, str, object) and values (NaN, ±inf, ±1e±300, 0, Python ints beyond
float64, numeric strings). The only exceptions allowed are ``ValueError`` and ``TypeError``
(as documented); a returned value must be finite and pass a check of what it means.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from qanim import Quaternion, euler
from tests.fuzzing import arrays_of, attempt

shapes = st.one_of(
    st.sampled_from([(), (4,), (3,), (3, 3), (0,), (0, 4), (2, 4), (2, 3), (2, 3, 3), (5,)]),
    st.lists(st.integers(0, 4), max_size=3).map(tuple),
)

EXTREME = [1e300, -1e300, 1e-300, 0.0, -0.0, 1e155, 1e-160, 709.0, 1e16]
finite_floats = st.one_of(st.sampled_from(EXTREME), st.floats(-10, 10), st.floats(-1e308, 1e308))
right_shapes = st.sampled_from([(), (4,), (3,), (3, 3), (2, 4), (2, 3), (2, 3, 3), (0, 4), (0, 3)])
hostile = st.one_of(
    right_shapes.flatmap(lambda shape: arrays(np.float64, shape, elements=finite_floats)),
    right_shapes.flatmap(lambda shape: arrays(np.float64, shape, elements=st.floats(-4, 4))),
    st.integers(1, 3).map(lambda n: Quaternion.random(n, rng=n).to_matrix()),
    arrays_of(shapes),
    arrays_of(shapes).map(lambda a: a.tolist()),
    shapes.flatmap(lambda shape: arrays(np.int64, shape)),  # up to ±9.2e18
    st.sampled_from(
        [None, "abc", "1.0", b"1", True, 1j, 10**400, [10**400, 0, 0, 0], [[1, 2], [3]],
         [1, "2", 3], object(), [None, 0, 0, 0], 7, -2.5, [0.1, 0.2, 0.3], [1, 0, 0, 0]]
    ),
)
quaternion_shapes = st.sampled_from([(4,), (2, 4), (0, 4), (3, 1, 4)])
quaternion_like = st.one_of(
    quaternion_shapes.flatmap(lambda shape: arrays(np.float64, shape, elements=finite_floats)),
    quaternion_shapes.flatmap(lambda shape: arrays(np.float64, shape, elements=st.floats(-2, 2))),
    hostile,
)
orders = st.one_of(st.sampled_from(euler.ORDERS), st.sampled_from(["xyz", "XXY", "XY", "", 3]))


def finite(value: object) -> None:
    """Every array in ``value`` (a Quaternion, an array or a tuple of them) is finite."""
    if isinstance(value, tuple):
        for v in value:
            finite(v)
        return
    array = value.array if isinstance(value, Quaternion) else np.asarray(value)
    assert array.dtype.kind in "fb", array.dtype
    assert np.isfinite(array).all(), array


def is_rotation(q: Quaternion) -> None:
    """Unit quaternions whose matrices are rotations."""
    finite(q)
    np.testing.assert_allclose(q.norm(), 1.0, atol=1e-12)
    r = q.to_matrix()
    identity = np.broadcast_to(np.eye(3), r.shape)
    np.testing.assert_allclose(np.swapaxes(r, -1, -2) @ r, identity, atol=1e-12)


def survive(call, check=finite) -> None:
    """``call()`` raises ValueError/TypeError (no other exception, no warning but the
    documented GimbalLockWarning: see ``attempt``), or returns something ``check`` accepts."""
    result = attempt(call)
    if result is not None:
        check(result)


QUATERNION_UNARY = {
    "inverse": (lambda q: q.inverse(), finite),
    "normalized": (lambda q: q.normalized(), is_rotation),
    "exp": (lambda q: q.exp(), finite),
    "log": (lambda q: q.log(), finite),
    "to_matrix": (lambda q: q.to_matrix(), finite),
    "angle": (lambda q: q.angle(), finite),
    "to_axis_angle": (lambda q: q.to_axis_angle(), finite),
    "to_rotvec": (lambda q: q.to_rotvec(), finite),
    "canonical": (lambda q: q.canonical(), finite),
    "norm": (lambda q: q.norm(), finite),
}
QUATERNION_BINARY = {
    "rotate": lambda q, x: q.rotate(x),
    "power": lambda q, x: q**x,
    "times": lambda q, x: q * x,
    "right times": lambda q, x: x * q,
    "divided": lambda q, x: q / x,
    "dot": lambda q, x: q.dot(x),
    "product": lambda q, x: q * Quaternion(x),
    "sum": lambda q, x: q + Quaternion(x),
}


@settings(max_examples=300)
@given(quaternion_like, st.sampled_from(sorted(QUATERNION_UNARY)))
def test_quaternion_unary_operations_survive_hostile_input(value, name):
    operation, check = QUATERNION_UNARY[name]
    survive(lambda: operation(Quaternion(value)), check)


@settings(max_examples=300)
@given(quaternion_like, hostile, st.sampled_from(sorted(QUATERNION_BINARY)))
def test_quaternion_binary_operations_survive_hostile_input(value, other, name):
    survive(lambda: QUATERNION_BINARY[name](Quaternion(value), other))


@settings(max_examples=300)
@given(hostile, hostile, orders, st.booleans())
def test_quaternion_constructors_give_rotations_or_errors(value, other, order, degrees):
    survive(lambda: Quaternion.from_axis_angle(value, other, degrees=degrees), is_rotation)
    survive(lambda: Quaternion.from_rotvec(value, degrees=degrees), is_rotation)
    survive(lambda: Quaternion.from_matrix(value), is_rotation)
    survive(lambda: Quaternion.from_matrix(value, orthogonalize=True, atol=other), is_rotation)
    survive(lambda: Quaternion.from_euler(value, order, degrees=degrees), is_rotation)
    survive(lambda: Quaternion(value).to_euler(order, intrinsic=degrees))


def reproduces(angles_and_matrix: tuple[np.ndarray, np.ndarray, str, bool]) -> None:
    angles, matrix, order, intrinsic = angles_and_matrix
    finite(angles)
    back = euler.to_matrix(angles, order, intrinsic=intrinsic)
    np.testing.assert_allclose(back, matrix, atol=1e-9)


@settings(max_examples=300)
@given(hostile, hostile, orders, st.booleans())
def test_euler_functions_survive_hostile_input(value, other, order, intrinsic):
    survive(lambda: Quaternion.from_euler(value, order, intrinsic=intrinsic), is_rotation)
    survive(lambda: euler.to_matrix(value, order, intrinsic=intrinsic), finite)

    def round_trip():
        matrix = euler.to_matrix(value, order, intrinsic=intrinsic)
        return euler.from_matrix(matrix, order, intrinsic=intrinsic), matrix, order, intrinsic

    survive(round_trip, reproduces)
    survive(lambda: euler.from_matrix(value, order, intrinsic=intrinsic), finite)
    survive(lambda: euler.is_gimbal_lock(value, order, tolerance=other), finite)
    survive(lambda: euler.angular_velocity_jacobian(value, order, intrinsic=intrinsic), finite)
    survive(lambda: euler.clamp(value, other, 1.0), finite)
    survive(lambda: euler.wrap_angle(value), wrapped)


def wrapped(angles: np.ndarray) -> None:
    finite(angles)
    assert np.all((angles > -np.pi) & (angles <= np.pi))


@pytest.mark.parametrize("value", [[np.nan] * 4, [np.inf, 0, 0, 0], [1e300] * 4, [1e-300] * 4])
def test_the_fuzzer_reaches_the_hostile_values(value):
    """A sanity check of the harness: these must raise or be handled, never leak NaN."""
    for operation, check in QUATERNION_UNARY.values():
        survive(lambda op=operation: op(Quaternion(value)), check)
