"""Properties of qanim.quaternion that mutation testing found untested (issue 16).

Each test states a documented property or a reference value; together they kill the mutmut
survivors listed in benchmarks/mutation-summary.md.
"""

from __future__ import annotations

import ast

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from qanim import Quaternion
from qanim.euler import wrap_angle
from qanim.testing import assert_same_rotation
from tests.conftest import rotations

angles = st.floats(-np.pi, np.pi)
AXES = {"X": [1.0, 0.0, 0.0], "Y": [0.0, 1.0, 0.0], "Z": [0.0, 0.0, 1.0]}


@given(st.sampled_from(["XYZ", "ZYX", "ZXZ", "YXZ"]), angles, angles, angles)
def test_extrinsic_euler_applies_the_first_angle_first_about_fixed_axes(order, a, b, c):
    rotations = [Quaternion.from_axis_angle(AXES[k], angle) for k, angle in zip(order, (a, b, c))]
    expected = rotations[2] * rotations[1] * rotations[0]  # fixed axes: later ones on the left
    assert_same_rotation(Quaternion.from_euler((a, b, c), order, intrinsic=False), expected)
    intrinsic = rotations[0] * rotations[1] * rotations[2]
    assert_same_rotation(Quaternion.from_euler((a, b, c), order), intrinsic)


def test_bad_euler_angles_are_named():
    with pytest.raises(ValueError, match=r"^Euler angles must"):
        Quaternion.from_euler([0.0, 1.0], "XYZ")


def test_from_scipy_reads_one_rotation_and_names_what_it_got():
    q = Quaternion.from_scipy(Rotation.from_rotvec([0.0, 0.0, 0.5]))
    np.testing.assert_allclose(q.array, [np.cos(0.25), 0.0, 0.0, np.sin(0.25)], atol=1e-15)
    with pytest.raises(TypeError, match=r"got list$"):
        Quaternion.from_scipy([0.0, 0.0, 0.0, 1.0])


def test_repr_rounds_to_four_digits_without_negative_zeros():
    assert repr(Quaternion([1.0, -1e-6, -0.0, 0.123456])) == (
        "Quaternion(w=1, x=0, y=0, z=0.1235)"
    )
    batch = repr(Quaternion([[1.0, 1e-9, 0.123456, 0.0], [0.0, 0.0, 0.0, 1.0]]))
    assert batch.startswith("Quaternion(shape=(2,), wxyz=\n")
    assert "0.1235" in batch and "0.123456" not in batch and "e-" not in batch


def test_an_overflowing_difference_is_named():
    big = Quaternion([1e308, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"^the difference overflows"):
        big - (-big)


def test_a_batch_repr_is_a_comma_separated_array_rounded_to_four_digits():
    q = Quaternion.random(3, rng=7)
    body = repr(q).split("wxyz=\n", 1)[1][:-1]
    np.testing.assert_array_equal(np.array(ast.literal_eval(body)), np.round(q.array, 4))


@pytest.mark.parametrize(
    ("call", "error", "message"),
    [
        (lambda q: len(q), TypeError, r"^a single quaternion has no len\(\)"),
        (lambda q: np.nan * q, ValueError, r"^a scalar factor must be finite"),
        (lambda q: 1e308 * (10 * q), ValueError, r"^the product overflows"),
        (lambda q: q / q, TypeError,
         r"^q / p is ambiguous for quaternions \(q p⁻¹ or p⁻¹ q\): write q \* p\.inverse\(\) or "
         r"p\.inverse\(\) \* q$"),
    ],
    ids=["len", "nan-factor", "overflow", "divide-by-quaternion"],
)
def test_misuse_of_a_quaternion_is_explained(call, error, message):
    with pytest.raises(error, match=message):
        call(Quaternion.identity())


def test_to_scipy_of_a_batch_of_any_shape_is_the_same_rotations():
    """scipy is scalar last: the roll is over the component axis, whatever the batch axes."""
    q = Quaternion.random((2, 3), rng=3)
    np.testing.assert_allclose(q.to_scipy().as_matrix(), q.to_matrix(), atol=1e-15)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: Quaternion([800.0, 0.0, 0.0, 0.0]).exp(), r"^exp overflows float64: .* e\^800"),
        (lambda: Quaternion([1e300, 0.0, 0.0, 0.0]) ** 3, r"^q \*\* t overflows float64: .*e\^2"),
        (lambda: Quaternion([0.0] * 4).log(), r"^cannot take the logarithm of a zero quaternion"),
        (lambda: Quaternion([0.0] * 4) ** 0.5, r"^cannot take a power of a zero quaternion"),
    ],
    ids=["exp", "power-overflow", "log-zero", "power-zero"],
)
def test_exp_log_and_power_say_what_failed(call, message):
    with pytest.raises(ValueError, match=message):
        call()


@given(st.floats(-1e3, 1e3))
def test_exp_of_a_pure_quaternion_is_a_unit_quaternion_however_long_its_vector(x):
    """``e^(0, v) = (cos|v|, sin|v| v̂)``: only the scalar part ``w`` can overflow ``e^w``."""
    q = Quaternion([0.0, x, 0.0, 0.0]).exp()
    np.testing.assert_allclose(q.array, [np.cos(x), np.sin(x), 0.0, 0.0], atol=1e-12)


@given(st.floats(1e-3, 1e3))
def test_the_logarithm_of_a_positive_real_is_real(w):
    """``log(w, 0) = (ln w, 0)`` for ``w > 0``; only a negative real takes the x axis (π)."""
    np.testing.assert_array_equal(Quaternion([w, 0.0, 0.0, 0.0]).log().array, [np.log(w), 0, 0, 0])
    negative = Quaternion([-w, 0.0, 0.0, 0.0]).log().array
    np.testing.assert_allclose(negative, [np.log(w), np.pi, 0.0, 0.0], rtol=1e-15)


def test_degrees_are_read_and_written_where_a_person_types_angles():
    """``degrees=True``: 90° about z is ``(cos 45°, 0, 0, sin 45°)``, and comes back as 90."""
    q = Quaternion.from_axis_angle([0.0, 0.0, 2.0], 90.0, degrees=True)
    np.testing.assert_allclose(q.array, [np.sqrt(0.5), 0.0, 0.0, np.sqrt(0.5)], atol=1e-15)
    axis, angle = q.to_axis_angle(degrees=True)
    np.testing.assert_allclose(axis, [0.0, 0.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(angle, 90.0, atol=1e-12)
    np.testing.assert_allclose(q.to_rotvec(degrees=True), [0.0, 0.0, 90.0], atol=1e-12)
    assert_same_rotation(Quaternion.from_rotvec([0.0, 0.0, 90.0], degrees=True), q)
    np.testing.assert_allclose(q.to_euler("ZYX", degrees=True), [90.0, 0.0, 0.0], atol=1e-12)


def test_to_euler_defaults_to_intrinsic_angles():
    """``R_Z(a) R_Y(b) R_X(c)`` read back as intrinsic ZYX is ``(a, b, c)`` (radians)."""
    angles = (1.2, -0.4, 0.7)
    turns = [Quaternion.from_axis_angle(axis, t) for axis, t in zip(np.eye(3)[::-1], angles)]
    q = turns[0] * turns[1] * turns[2]
    np.testing.assert_allclose(q.to_euler("ZYX"), angles, atol=1e-12)


def test_from_matrix_refuses_a_matrix_off_by_1e_3_by_default():
    """The default ``atol`` is 1e-6: a rounded matrix needs ``orthogonalize=True``."""
    r = Quaternion.from_axis_angle([1.0, 2.0, 3.0], 0.5).to_matrix() + 1e-3
    with pytest.raises(ValueError, match=r"within atol=1e-06.* orthogonalize=True"):
        Quaternion.from_matrix(r)
    assert_same_rotation(
        Quaternion.from_matrix(r, orthogonalize=True),
        Quaternion.from_axis_angle([1.0, 2.0, 3.0], 0.5),
        atol=1e-2,
    )


def test_a_batch_indexed_with_an_ellipsis_is_the_whole_batch():
    q = Quaternion.random((2, 3), rng=4)
    assert (q[...] == q).all() and q[..., 1].shape == (2,) and q[0, ...].shape == (3,)


def test_equality_is_per_quaternion_in_a_batch():
    q = Quaternion.random(3, rng=5)
    p = Quaternion(np.stack([q.array[0], -q.array[1], q.array[2]]))
    np.testing.assert_array_equal(q == p, [True, False, True])


def test_converting_to_numpy_gives_a_copy_the_caller_may_change():
    q = Quaternion.random(2, rng=6)
    a = np.asarray(q)
    assert a.flags.writeable and not np.shares_memory(a, q.array)
    a[0, 0] = 7.0
    assert q.array[0, 0] != 7.0


def test_canonical_leaves_the_zero_quaternion_alone():
    """No first non-zero component, nothing to flip: not even to −0.0."""
    assert not np.signbit(Quaternion([0.0] * 4).canonical().array).any()


BIG = Quaternion([1e300, 0.0, 0.0, 0.0])
ZERO = Quaternion([0.0] * 4)


@pytest.mark.parametrize(
    ("call", "error", "message"),
    [
        (lambda q: q[0], TypeError, r"^a single quaternion cannot be indexed"),
        (lambda q: q * np.nan, ValueError, r"^a scalar factor must be finite"),
        (lambda q: q / np.nan, ValueError, r"^a scalar divisor must be finite"),
        (lambda q: q ** np.nan, ValueError, r"^exponent must be finite"),
        (lambda q: BIG * 1e10, ValueError, r"^the product overflows"),
        (lambda q: BIG * BIG, ValueError, r"^the product overflows"),
        (lambda q: BIG / 1e-10, ValueError, r"^the quotient overflows"),
        (lambda q: BIG * 1e8 + BIG * 1e8, ValueError, r"^the sum overflows"),
        (lambda q: BIG.dot(BIG), ValueError, r"^the dot product overflows.*too large$"),
        (lambda q: Quaternion.from_matrix(np.full((3, 3), np.nan)), ValueError,
         r"^matrix must be finite"),
        (lambda q: ZERO.angle(), ValueError, r"^cannot take the rotation angle of a zero quat"),
        (lambda q: ZERO.rotate([1.0, 0.0, 0.0]), ValueError, r"^cannot rotate by a zero quat"),
        (lambda q: ZERO.to_matrix(), ValueError, r"^cannot build a rotation matrix from a zero q"),
        (
            lambda q: q * np.ones(4),
            TypeError,
            r"^q \* array multiplies by scale factors.*For the quaternion product wrap it: "
            r"q \* Quaternion\(array\); for scale factors of a batch whose last axis is 4, "
            r"write Quaternion\(factors\[\.\.\., None\] \* q\.array\)$",
        ),
    ],
    ids=["index", "factor", "divisor", "exponent", "scale", "product", "quotient", "sum", "dot",
         "matrix", "angle-zero", "rotate-zero", "matrix-zero", "array-of-4"],
)
def test_a_failed_operation_names_itself(call, error, message):
    with pytest.raises(error, match=message):
        call(Quaternion.identity())


@given(rotations(), st.floats(0.8 * np.pi, np.pi))
def test_from_matrix_returns_w_at_least_0_also_near_a_half_turn(q, angle):
    """Shepperd's x/y/z branches build w from differences, which may be negative: flipped."""
    axis, _ = q.to_axis_angle()
    for sign in (1.0, -1.0):
        expected = Quaternion.from_axis_angle(sign * axis, angle)
        p = Quaternion.from_matrix(expected.to_matrix())
        assert p.w >= 0.0
        assert_same_rotation(p, expected, atol=1e-12)


@pytest.mark.parametrize("k", [0, 1, 2])
def test_from_matrix_of_a_half_turn_about_an_axis_is_that_unit_quaternion(k):
    """``R = 2 e eᵀ − I`` has ``w = 0``: the largest component, ``e_k``'s, comes out positive."""
    e = np.eye(3)[k]
    np.testing.assert_allclose(
        Quaternion.from_matrix(2.0 * np.outer(e, e) - np.eye(3)).array, np.r_[0.0, e], atol=0
    )


@pytest.mark.parametrize("shape", [(), (5,), (2, 3)])
def test_from_matrix_keeps_the_batch_shape(shape):
    q = Quaternion.random(shape, rng=8)
    assert Quaternion.from_matrix(q.to_matrix()).shape == shape


EDGES = [np.nextafter(np.pi, 4.0), np.nextafter(-np.pi, -4.0), -np.pi, np.pi, 3 * np.pi,
         -3 * np.pi, np.nextafter(3 * np.pi, 10.0), 1e10, -1e10]


def test_wrap_angle_keeps_the_edges_of_the_half_open_interval():
    """Just above π the formula gives −π (mod rounds up to 2π): it must end at π instead."""
    wrapped = wrap_angle(np.array(EDGES))
    assert np.all((wrapped > -np.pi) & (wrapped <= np.pi)), wrapped
    turns = (wrapped - np.array(EDGES)) / (2 * np.pi)  # a whole number of turns
    np.testing.assert_allclose(turns, np.round(turns), atol=1e-6)


def test_the_largest_float_to_the_first_power_is_itself():
    # the exponent bound is log(float64 max) in the precision of the exponents (it was the
    # float64 log, rounded down, which refused this finite result)
    biggest = np.finfo(np.float64).max
    assert np.array_equal((Quaternion([biggest, 0.0, 0.0, 0.0]) ** 1.0).array, [biggest, 0, 0, 0])
    with pytest.raises(ValueError, match=r"^q \*\* t overflows float64"):
        Quaternion([biggest, 0.0, 0.0, 0.0]) ** 1.0000001


@pytest.mark.parametrize("batch", [(), (2,)])
def test_without_extended_precision_exp_and_powers_take_float64_lengths(monkeypatch, batch):
    # where long double is float64 (ARM, Windows) the kernels measure lengths in float64 with
    # hypot: |q| and |v| of components near 1e200, whose squares overflow, are still exact
    from qanim import _kernels

    monkeypatch.setattr(_kernels, "_EXTENDED", np.float64)
    q = np.broadcast_to(np.array([0.6, 0.48, 0.64, 0.0]) * 1e200, batch + (4,))  # |q| = 1e200
    half = np.arctan2(0.8, 0.6) / 2  # |v| = 0.8 |q|: the angle of q is 2 atan2(0.8, 0.6)
    axis = np.array([0.6, 0.8, 0.0])
    root = _kernels.power(q, 0.5)
    assert np.allclose(root / 1e100, np.r_[np.cos(half), np.sin(half) * axis], rtol=1e-12)
    v = np.broadcast_to(np.array([0.0, 3e-200, 4e-200, 0.0]), batch + (4,))  # |v| = 5e-200
    assert np.allclose(_kernels.exp(v), [1.0, 3e-200, 4e-200, 0.0], rtol=1e-12, atol=0)
