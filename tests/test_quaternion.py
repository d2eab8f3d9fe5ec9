"""The Quaternion type: algebra, rotations, conversions, edge cases, bad and hostile input, and
cross-checks against scipy."""

from __future__ import annotations

import ast

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

from qanim import Quaternion
from qanim._kernels import _BLOCK, multiply, to_matrix
from qanim.euler import wrap_angle
from qanim.testing import assert_same_rotation
from tests.conftest import quaternions, rotations, vectors
from tests.hostile import finite, hostile, is_rotation, orders, quaternion_like, survive

I, J, K = Quaternion(0, 1, 0, 0), Quaternion(0, 0, 1, 0), Quaternion(0, 0, 0, 1)
ONE = Quaternion(1, 0, 0, 0)


# ---- algebra: properties ------------------------------------------------------------------------


@given(quaternions(), quaternions(), quaternions())
def test_product_is_associative(p, q, r):
    assert_allclose(((p * q) * r).array, (p * (q * r)).array, atol=1e-14)


@given(quaternions(), quaternions())
def test_norm_is_multiplicative(p, q):
    assert_allclose((p * q).norm(), p.norm() * q.norm(), rtol=1e-13, atol=1e-15)


@given(quaternions(), quaternions())
def test_conjugate_of_product_reverses_order(p, q):
    assert_allclose((p * q).conjugate().array, (q.conjugate() * p.conjugate()).array, atol=1e-15)


@given(quaternions(), quaternions())
def test_conjugate_properties(p, q):
    assert p.conjugate().conjugate() == p
    assert_allclose((p + q).conjugate().array, (p.conjugate() + q.conjugate()).array)


@given(quaternions())
def test_inverse_of_non_unit_quaternion(q):
    assert_allclose((q * q.inverse()).array, ONE.array, atol=1e-12)
    assert_allclose((q.inverse() * q).array, ONE.array, atol=1e-12)


@given(quaternions(min_norm=0.05))
def test_exp_inverts_log(q):
    assert_allclose(q.log().exp().array, q.array, atol=1e-13)


@given(rotations(), st.floats(-3, 3))
def test_power_scales_the_angle(q, t):
    q = q.canonical()
    expected = Quaternion.from_rotvec(t * q.to_rotvec())
    assert_allclose((q**t).array, expected.array, atol=1e-12)


def test_product_is_not_commutative():
    p, q = Quaternion.from_axis_angle([1, 0, 0], 1.0), Quaternion.from_axis_angle([0, 1, 0], 1.0)
    assert not np.allclose((p * q).array, (q * p).array)


# ---- rotations: properties ----------------------------------------------------------------------


@given(quaternions(min_norm=0.05), vectors)
def test_rotate_agrees_with_matrix(q, v):
    assert_allclose(q.rotate(v), q.to_matrix() @ v, atol=1e-12)


@given(rotations(), vectors)
def test_rotate_is_q_v_q_inverse(q, v):
    rotated = q * Quaternion(0, *v) * q.inverse()
    assert_allclose(rotated.w, 0.0, atol=1e-12)
    assert_allclose(q.rotate(v), rotated.vector, atol=1e-12)


@given(quaternions(min_norm=0.05))
def test_matrix_is_a_rotation_of_the_normalized_quaternion(q):
    r = q.to_matrix()
    assert_allclose(r.T @ r, np.eye(3), atol=1e-13)
    assert_allclose(np.linalg.det(r), 1.0, atol=1e-13)
    assert_allclose(r, q.normalized().to_matrix(), atol=1e-14)


@given(rotations(), rotations())
def test_product_composes_matrices(p, q):
    assert_allclose((p * q).to_matrix(), p.to_matrix() @ q.to_matrix(), atol=1e-13)


@given(rotations())
def test_matrix_round_trip(q):
    assert_same_rotation(Quaternion.from_matrix(q.to_matrix()), q)


@given(rotations())
def test_rotvec_and_axis_angle_round_trips(q):
    assert_same_rotation(Quaternion.from_rotvec(q.to_rotvec()), q)
    axis, angle = q.to_axis_angle()
    assert_allclose(np.linalg.norm(axis), 1.0)
    assert 0.0 <= angle <= np.pi
    assert_same_rotation(Quaternion.from_axis_angle(axis, angle), q)


@given(rotations(), rotations())
def test_angle_to_is_sign_invariant_and_symmetric(p, q):
    assert_allclose(p.angle_to(q), (-p).angle_to(q), atol=1e-12)
    assert_allclose(p.angle_to(q), q.angle_to(p), atol=1e-12)
    cos_half = np.clip(abs(p.dot(q)), 0, 1)
    assert_allclose(np.cos(p.angle_to(q) / 2), cos_half, atol=1e-12)


@given(quaternions())
def test_canonical_is_the_same_rotation_with_nonnegative_w(q):
    c = q.canonical()
    assert c.w >= 0
    assert c == q or c == -q


def test_random_rotations_are_uniform():
    """Haar measure: the angle has CDF (θ − sin θ)/π and the rotated x axis is uniform on S²."""
    stats = pytest.importorskip("scipy.stats")
    q = Quaternion.random(20_000, rng=12345)
    angle = q.angle()
    assert stats.kstest(angle, lambda t: (t - np.sin(t)) / np.pi).pvalue > 1e-3
    z = q.rotate([1.0, 0.0, 0.0])[:, 2]  # Archimedes: z of a uniform point on S² is U(-1, 1)
    assert stats.kstest(z, stats.uniform(-1, 2).cdf).pvalue > 1e-3
    # The same test rejects a classic wrong sampler: uniform Euler angles.
    bad = Quaternion.from_rotvec(np.random.default_rng(0).uniform(-np.pi, np.pi, (20_000, 3)))
    assert stats.kstest(bad.angle(), lambda t: (t - np.sin(t)) / np.pi).pvalue < 1e-3


def test_random_is_reproducible_with_a_seed():
    assert np.all(Quaternion.random(5, rng=7) == Quaternion.random(5, rng=7))


# ---- fixed cases: the edges ---------------------------------------------------------------------


def test_hamilton_rules():
    assert I * J == K and J * K == I and K * I == J
    assert J * I == -K
    for unit in (I, J, K):
        assert unit * unit == -ONE
    assert I * J * K == -ONE


@pytest.mark.parametrize(
    "axis", [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1], [1, -2, 0.5]], ids=str
)
def test_half_turns(axis):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    q = Quaternion.from_axis_angle(axis, np.pi)
    expected = 2 * np.outer(axis, axis) - np.eye(3)  # R(n, π) = 2nnᵀ − I
    assert_allclose(q.to_matrix(), expected, atol=1e-15)
    back = Quaternion.from_matrix(expected)
    assert_same_rotation(back, q, atol=1e-15)
    assert_allclose(back.angle(), np.pi, atol=1e-15)
    assert_allclose(np.abs(q.to_rotvec()), np.pi * np.abs(axis), atol=1e-15)


@pytest.mark.parametrize("theta", [1e-12, 1e-9, 1e-6, 1e-3])
def test_tiny_angles_keep_full_relative_accuracy(theta):
    rotvec = theta * np.array([0.6, 0.0, 0.8])
    q = Quaternion.from_rotvec(rotvec)
    assert_allclose(q.to_rotvec(), rotvec, rtol=1e-14)
    axis, angle = q.to_axis_angle()
    assert_allclose(angle, theta, rtol=1e-14)
    assert_allclose(axis, [0.6, 0.0, 0.8], rtol=1e-12)
    assert_allclose(q.log().vector, rotvec / 2, rtol=1e-14)
    assert_allclose(Quaternion(0, *rotvec / 2).exp().array, q.array, rtol=1e-15)
    assert_allclose(q.angle(), theta, rtol=1e-14)


def test_angles_up_to_pi():
    for theta in [np.pi - 1e-9, np.pi]:
        q = Quaternion.from_axis_angle([0, 0, 1], theta)
        assert_allclose(q.to_rotvec(), [0, 0, theta], rtol=1e-15)
        assert_allclose(q.angle(), theta, rtol=1e-15)


def test_identity_has_the_documented_axis():
    axis, angle = Quaternion.identity().to_axis_angle()
    assert_allclose(axis, [1, 0, 0])
    assert angle == 0
    assert_allclose(Quaternion.identity().to_rotvec(), 0.0)
    assert Quaternion.identity((2, 3)).shape == (2, 3)


def test_log_of_negative_real_uses_the_x_axis():
    assert_allclose(Quaternion(-2, 0, 0, 0).log().array, [np.log(2), np.pi, 0, 0])


def test_non_unit_input():
    q = Quaternion(2, 0, 0, 2)  # 90° about z, norm 2√2
    assert_allclose(q.to_matrix(), [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-15)
    assert_allclose(q.rotate([1, 0, 0]), [0, 1, 0], atol=1e-15)
    assert_allclose(q.inverse().array, [0.25, 0, 0, -0.25])
    assert_allclose(q.angle(), np.pi / 2)
    assert_allclose(q.norm(), np.sqrt(8))
    assert_allclose((q**2).norm(), 8.0)


def test_slide_inverse_erratum():
    """The slide's q*/|q| is not the inverse unless |q| = 1; q*/|q|² is."""
    q = Quaternion(1, 2, 3, 4)
    slide = q.conjugate() / q.norm()
    assert not np.allclose((q * slide).array, ONE.array)
    assert_allclose((q * q.inverse()).array, ONE.array, atol=1e-15)


def test_from_matrix_projects_when_asked():
    r = Quaternion.from_axis_angle([1, 2, 3], 0.7).to_matrix()
    noisy = np.round(r, 3)
    with pytest.raises(ValueError, match="orthogonalize=True"):
        Quaternion.from_matrix(noisy, atol=1e-9)
    q = Quaternion.from_matrix(noisy, orthogonalize=True)
    assert q.angle_to(Quaternion.from_matrix(r)) < 2e-3


# ---- vectorisation ------------------------------------------------------------------------------


def test_batches_broadcast():
    q = Quaternion.random((4, 1), rng=1)
    p = Quaternion.random((1, 5), rng=2)
    v = np.random.default_rng(3).standard_normal((4, 5, 3))
    assert (q * p).shape == (4, 5)
    assert_allclose((q * p)[2, 3].array, (q[2, 0] * p[0, 3]).array)
    assert q.rotate(v).shape == (4, 5, 3)
    assert_allclose(q.rotate(v)[1, 2], q[1, 0].to_matrix() @ v[1, 2])
    assert q.to_matrix().shape == (4, 1, 3, 3)
    angles = np.linspace(0, 1, 5)
    assert Quaternion.from_axis_angle([0, 0, 1], angles).shape == (5,)
    assert (q**angles).shape == (4, 5)


def test_blocked_kernels_match_the_plain_formulas():
    n = 3 * _BLOCK + 17  # several blocks and a partial one
    q, p = Quaternion.random(n, rng=4), Quaternion.random(n, rng=5)
    assert_allclose((q * p).array, multiply(q.array, p.array), atol=0)
    assert_allclose(q.to_matrix(), to_matrix(q.array), atol=0)
    assert_same_rotation(Quaternion.from_matrix(q.to_matrix()), q)
    v = np.random.default_rng(6).standard_normal((n, 3))
    assert_allclose(q.rotate(v), np.einsum("nij,nj->ni", q.to_matrix(), v), atol=1e-13)


def test_indexing_len_iteration_and_repr():
    q = Quaternion.random((3, 2), rng=0)
    assert len(q) == 3 and q[1].shape == (2,) and q[1, 0].shape == ()
    assert q[..., 0].shape == (3,)
    assert [p.shape for p in q] == [(2,)] * 3
    assert repr(Quaternion.from_axis_angle([1, 0, 0], np.pi / 2)) == (
        "Quaternion(w=0.7071, x=0.7071, y=0, z=0)"
    )
    assert repr(q).startswith("Quaternion(shape=(3, 2), wxyz=")
    assert np.asarray(q).shape == (3, 2, 4)


def test_quaternions_are_immutable():
    source = np.array([1.0, 0, 0, 0])
    q = Quaternion(source)
    source[0] = 5.0
    assert q.w == 1.0
    with pytest.raises(ValueError):
        q.array[0] = 2.0


def test_scalar_arithmetic():
    q = Quaternion(1, 2, 3, 4)
    assert 2 * q == q * 2 == Quaternion(2, 4, 6, 8)
    assert q / 2 == Quaternion(0.5, 1, 1.5, 2)
    assert q - q == Quaternion(0, 0, 0, 0)
    assert np.float64(2) * q == q * 2
    assert (np.arange(3) * Quaternion.identity(3)).w.tolist() == [0, 1, 2]


# ---- bad input ----------------------------------------------------------------------------------

ZERO = Quaternion(0, 0, 0, 0)
BIG = Quaternion([1e300, 0.0, 0.0, 0.0])


BAD = {  # id: (call, error, the message it must match)
    "index": (lambda: ONE[0], TypeError, r"^a single quaternion cannot be indexed"),
    "factor": (lambda: ONE * np.nan, ValueError, r"^a scalar factor must be finite"),
    "divisor": (lambda: ONE / np.nan, ValueError, r"^a scalar divisor must be finite"),
    "exponent": (lambda: ONE ** np.nan, ValueError, r"^exponent must be finite"),
    "scale": (lambda: BIG * 1e10, ValueError, r"^the product overflows"),
    "product": (lambda: BIG * BIG, ValueError, r"^the product overflows"),
    "quotient": (lambda: BIG / 1e-10, ValueError, r"^the quotient overflows"),
    "sum": (lambda: BIG * 1e8 + BIG * 1e8, ValueError, r"^the sum overflows"),
    "dot": (lambda: BIG.dot(BIG), ValueError, r"^the dot product overflows.*too large$"),
    "matrix": (
        lambda: Quaternion.from_matrix(np.full((3, 3), np.nan)),
        ValueError,
        r"^matrix must be finite",
    ),
    "angle-zero": (
        lambda: ZERO.angle(),
        ValueError,
        r"^cannot take the rotation angle of a zero quat",
    ),
    "rotate-zero": (
        lambda: ZERO.rotate([1.0, 0.0, 0.0]),
        ValueError,
        r"^cannot rotate by a zero quat",
    ),
    "matrix-zero": (
        lambda: ZERO.to_matrix(),
        ValueError,
        r"^cannot build a rotation matrix from a zero q",
    ),
    "array-of-4": (
        lambda: ONE * np.ones(4),
        TypeError,
        r"^q \* array multiplies by scale factors.*For the quaternion product wrap it: "
            r"q \* Quaternion\(array\); for scale factors of a batch whose last axis is 4, "
            r"write Quaternion\(factors\[\.\.\., None\] \* q\.array\)$",
    ),
    "len": (lambda: len(ONE), TypeError, r"^a single quaternion has no len\(\)"),
    "nan-factor": (lambda: np.nan * ONE, ValueError, r"^a scalar factor must be finite"),
    "overflow": (lambda: 1e308 * (10 * ONE), ValueError, r"^the product overflows"),
    "divide-by-quaternion": (
        lambda: ONE / ONE,
        TypeError,
        r"^q / p is ambiguous for quaternions \(q p⁻¹ or p⁻¹ q\): write q \* p\.inverse\(\) or "
         r"p\.inverse\(\) \* q$",
    ),
    "ZERO.inverse()": (lambda: ZERO.inverse(), ValueError, "invert a zero quaternion"),
    "ZERO.normalized()": (lambda: ZERO.normalized(), ValueError, "normalize a zero quaternion"),
    "ZERO.log()": (lambda: ZERO.log(), ValueError, "zero quaternion"),
    "ZERO.to_axis_angle()": (lambda: ZERO.to_axis_angle(), ValueError, "zero quaternion"),
    "Quaternion([1, np.nan, 0, 0])": (lambda: Quaternion([1, np.nan, 0, 0]), ValueError, "finite"),
    "Quaternion(1, 0, np.inf, 0)": (lambda: Quaternion(1, 0, np.inf, 0), ValueError, "finite"),
    "Quaternion([1, 2, 3])": (
        lambda: Quaternion([1, 2, 3]),
        ValueError,
        r"shape \(\.\.\., 4\), got shape \(3,\)",
    ),
    "Quaternion(1, 2)": (lambda: Quaternion(1, 2), ValueError, "all four components"),
    "Quaternion(\"abc\")": (lambda: Quaternion("abc"), ValueError, "real numbers"),
    "Quaternion.from_axis_angle([0, 0, 0], 1.": (
        lambda: Quaternion.from_axis_angle([0, 0, 0], 1.0),
        ValueError,
        "finite non-zero 3-vector",
    ),
    "Quaternion.from_axis_angle([1, 0], 1.0)": (
        lambda: Quaternion.from_axis_angle([1, 0], 1.0),
        ValueError,
        r"axis must have shape \(\.\.\., 3\)",
    ),
    "Quaternion.from_axis_angle([1, 0, 0], np": (
        lambda: Quaternion.from_axis_angle([1, 0, 0], np.nan),
        ValueError,
        "angle must be finite",
    ),
    "Quaternion.from_rotvec([1, 0, 0, 0])": (
        lambda: Quaternion.from_rotvec([1, 0, 0, 0]),
        ValueError,
        "rotvec must have shape",
    ),
    "Quaternion.from_matrix(np.eye(4))": (
        lambda: Quaternion.from_matrix(np.eye(4)),
        ValueError,
        r"shape \(\.\.\., 3, 3\)",
    ),
    "Quaternion.from_matrix(np.diag([1.0, 1, ": (
        lambda: Quaternion.from_matrix(np.diag([1.0, 1, -1])),
        ValueError,
        "determinant",
    ),
    "Quaternion.from_matrix(np.zeros((3, 3)))": (
        lambda: Quaternion.from_matrix(np.zeros((3, 3))),
        ValueError,
        "determinant",
    ),
    "Quaternion.from_matrix(2 * np.eye(3))": (
        lambda: Quaternion.from_matrix(2 * np.eye(3)),
        ValueError,
        "orthogonal",
    ),
    "Quaternion(1, 0, 0, 0).rotate([1, 2])": (
        lambda: Quaternion(1, 0, 0, 0).rotate([1, 2]),
        ValueError,
        r"vectors must have shape",
    ),
    "Quaternion(1, 0, 0, 0) * np.nan": (
        lambda: Quaternion(1, 0, 0, 0) * np.nan,
        ValueError,
        "finite",
    ),
    "Quaternion(1, 0, 0, 0) / 0": (
        lambda: Quaternion(1, 0, 0, 0) / 0,
        ValueError,
        "divide by a zero divisor",
    ),
    "Quaternion.from_axis_angle([0, 0, 1], \"a": (
        lambda: Quaternion.from_axis_angle([0, 0, 1], "abc", degrees=True),
        ValueError,
        "angle must be real",
    ),
    "Quaternion([10**400, 0, 0, 0])": (
        lambda: Quaternion([10**400, 0, 0, 0]),
        ValueError,
        "fit in float64",
    ),
    "Quaternion(10**400, 0, 0, 0)": (
        lambda: Quaternion(10**400, 0, 0, 0),
        ValueError,
        "fit in float64",
    ),
    "ONE.dot([1, 0, 0])": (
        lambda: ONE.dot([1, 0, 0]),
        ValueError,
        r"dot must have shape \(\.\.\., 4\)",
    ),
    "ONE.dot(\"abc\")": (lambda: ONE.dot("abc"), ValueError, "real numbers"),
    "Quaternion.from_matrix(np.eye(3), atol=\"": (
        lambda: Quaternion.from_matrix(np.eye(3), atol="a"),
        ValueError,
        "atol must be real numbers",
    ),
    "Quaternion.from_matrix(np.eye(3), atol=-": (
        lambda: Quaternion.from_matrix(np.eye(3), atol=-1),
        ValueError,
        "atol must be one number ≥ 0",
    ),
    "Quaternion([1 + 0j, 0, 0, 0])": (lambda: Quaternion([1 + 0j, 0, 0, 0]), ValueError, "complex"),
    "Quaternion(np.array([1, 0, 0, 0], dtype=": (
        lambda: Quaternion(np.array([1, 0, 0, 0], dtype=complex)),
        ValueError,
        "complex",
    ),
    "Quaternion([\"1\", \"0\", \"0\", \"0\"])": (
        lambda: Quaternion(["1", "0", "0", "0"]),
        ValueError,
        "strings",
    ),
    "Quaternion(\"1\", 0, 0, 0)": (lambda: Quaternion("1", 0, 0, 0), ValueError, "strings"),
    "Quaternion([True, False, False, False])": (
        lambda: Quaternion([True, False, False, False]),
        ValueError,
        "booleans",
    ),
    "Quaternion(True, 0, 0, 0)": (lambda: Quaternion(True, 0, 0, 0), ValueError, "booleans"),
    "ONE * True": (lambda: ONE * True, ValueError, "booleans"),
    "ONE ** \"2\"": (lambda: ONE ** "2", ValueError, "strings"),
    "ONE.rotate([b\"1\", b\"2\", b\"3\"])": (
        lambda: ONE.rotate([b"1", b"2", b"3"]),
        ValueError,
        "bytes",
    ),
    "Quaternion([None, 0, 0, 0])": (
        lambda: Quaternion([None, 0, 0, 0]),
        ValueError,
        "real numbers",
    ),
    "Quaternion.from_rotvec([[1, 0, 0], [1, 0": (
        lambda: Quaternion.from_rotvec([[1, 0, 0], [1, 0]]),
        ValueError,
        "real numbers",
    ),
}


@pytest.mark.parametrize(("call", "error", "message"), BAD.values(), ids=BAD.keys())
def test_bad_input_and_misuse_say_what_was_expected(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_type_errors_explain_themselves():
    with pytest.raises(TypeError, match="ambiguous"):
        ONE / ONE
    with pytest.raises(TypeError, match="no len"):
        len(ONE)
    with pytest.raises(TypeError, match="cannot be indexed"):
        ONE[0]
    with pytest.raises(TypeError, match="scipy"):
        Quaternion.from_scipy(np.eye(3))


def test_tiny_and_huge_components_do_not_underflow_or_overflow():
    """Found by hypothesis: squares of 3e-159 are subnormal, and the log lost 8 digits."""
    q = Quaternion(-1, 3.3e-159, 3.3e-159, 3.3e-159)
    assert_allclose(q.log().exp().array, q.array, atol=1e-15)
    assert_allclose(Quaternion(0, 3e-170, 4e-170, 0).norm(), 5e-170, rtol=1e-15)
    assert_allclose(Quaternion(0, 3e170, 4e170, 0).norm(), 5e170, rtol=1e-15)


@pytest.mark.filterwarnings("error")
def test_a_power_with_a_finite_result_does_not_overflow_on_the_way():
    """Regression: q = 1e-100 (1, 1e-10, 0, 0) has q⁻³ ≈ (1e300, −3e290, 0, 0),
    finite, but the factor |q|⁻³ sin(3α)/|v| ≈ 3e400 overflowed and raised."""
    q = Quaternion(1e-100, 1e-110, 0, 0)
    inverse = q.inverse()
    assert_allclose((q**-3).array, (inverse * inverse * inverse).array, rtol=1e-14)
    assert_allclose((q**-3).array, [1e300, -3e290, 0, 0], rtol=1e-14)


@pytest.mark.filterwarnings("error")
def test_normalizing_a_quaternion_whose_length_overflows_is_exact():
    """Found by hypothesis (joint limits of (9e307,)*4): |q| = 1.8e308 is above the largest
    float, yet q/|q| is representable: (1, 1, 1, 1)/2, in a batch beside ordinary rows too."""
    huge = np.full(4, 8.98846567e307)
    assert_allclose(Quaternion(huge).normalized().array, np.full(4, 0.5), rtol=1e-15)
    batch = Quaternion(np.array([[2.0, 0, 0, 0], [-1.5e308, 1.5e308, 0, 0]]))
    expected = np.array([[1.0, 0, 0, 0], [-(0.5**0.5), 0.5**0.5, 0, 0]])
    assert_allclose(batch.normalized().array, expected, rtol=1e-15)


# ---- robustness (issue 10) ----------------------------------------------------------------------


def test_q_times_an_array_is_scaling_only_when_it_cannot_be_a_quaternion():
    q = Quaternion.from_axis_angle([0, 0, 1], 0.3)
    for pure in (np.array([0, 1, 0, 0]), [0.0, 1, 0, 0], np.ones((2, 4))):
        with pytest.raises(TypeError, match=r"q \* Quaternion\(array\)"):
            q * pure
        with pytest.raises(TypeError, match=r"q \* Quaternion\(array\)"):
            pure * q
        with pytest.raises(TypeError, match=r"q \* Quaternion\(array\)"):
            q / pure
    assert_allclose((q * Quaternion([0, 1, 0, 0])).array, (q * I).array)  # the wrapped way
    batch = Quaternion.random((2, 3), rng=0)
    assert_allclose((batch * [1.0, 2.0, 3.0]).array, batch.array * [[1], [2], [3]])
    assert_allclose((2 * batch).array, 2 * batch.array)
    assert (q * np.arange(5.0)).shape == (5,)  # a single q broadcasts against 5 factors
    with pytest.raises(TypeError, match=r"batch shape \(2, 3\)"):
        batch * [1.0, 2.0]  # does not broadcast against (2, 3)
    with pytest.raises(TypeError, match=r"factors\[\.\.\., None\] \* q\.array"):
        Quaternion.random(4, rng=0) * np.ones(4)  # a batch of 4: documented as refused


@pytest.mark.parametrize("scale", [1e-162, 1e-158, 1e-154, 1e-300, 1e154, 1e300])
def test_extreme_magnitudes_rotate_like_their_unit_quaternion(scale):
    unit = Quaternion.from_axis_angle([1, 2, 3], 0.7)
    q = Quaternion(scale * unit.array)
    assert_allclose(q.to_matrix(), unit.to_matrix(), atol=1e-15)
    v = np.array([0.3, -1.0, 2.0])
    assert_allclose(q.rotate(v), unit.rotate(v), atol=1e-14)


def test_inverse_of_huge_and_tiny_quaternions():
    assert_allclose(Quaternion(1e155, 0, 0, 0).inverse().array, [1e-155, 0, 0, 0], rtol=1e-15)
    assert_allclose(Quaternion(0, 1e-155, 0, 0).inverse().array, [0, -1e155, 0, 0], rtol=1e-15)
    with pytest.raises(ValueError, match="inverse overflows"):
        Quaternion(5e-324, 0, 0, 0).inverse()


def test_huge_rotation_vectors_give_the_rotation_by_that_float_angle():
    q = Quaternion.from_rotvec([1e200, 0, 0])
    assert np.isfinite(q.array).all()
    assert_allclose(q.norm(), 1.0, atol=1e-15)
    assert_allclose(q.array, [np.cos(5e199), np.sin(5e199), 0, 0], atol=1e-15)


@pytest.mark.parametrize(
    "call",
    [
        lambda: Quaternion(800, 0, 0, 0).exp(),
        lambda: Quaternion(2, 0, 0, 0) ** 2000,
        lambda: Quaternion(1e-300, 0, 0, 0) ** -5,
        lambda: Quaternion(1e300, 0, 0, 0) * Quaternion(1e300, 0, 0, 0),
        lambda: Quaternion(1e300, 0, 0, 0) * 1e300,
        lambda: Quaternion(1e300, 0, 0, 0) / 1e-300,
        lambda: Quaternion(1.7e308, 0, 0, 0) + Quaternion(1.7e308, 0, 0, 0),
        lambda: Quaternion(1e300, 0, 0, 0).dot(Quaternion(1e300, 0, 0, 0)),
        lambda: Quaternion.from_axis_angle([0, 0, 1], 0.5).rotate([1.7e308, 1.7e308, 0]),
    ],
)
def test_overflow_is_a_value_error_never_inf_or_nan(call):
    with pytest.raises(ValueError, match="overflows"):
        call()


def test_dot_accepts_arrays_of_quaternions():
    q = Quaternion.random(3, rng=2)
    assert_allclose(q.dot(q.array), 1.0)
    assert_allclose(ONE.dot([[1, 0, 0, 0], [0, 1, 0, 0]]), [1.0, 0.0])


def ulps(actual: np.ndarray, exact: np.ndarray) -> np.ndarray:
    """Error in units of the last place of each exact component (exact in long double)."""
    return np.abs(actual - exact) / np.spacing(np.abs(exact).astype(np.float64))


needs_long_double = pytest.mark.skipif(
    np.finfo(np.longdouble).nmant <= 52, reason="the exact reference needs a long double"
)


@needs_long_double
def test_exp_is_within_3_ulp_of_the_exact_result():
    rng = np.random.default_rng(5)
    v = rng.standard_normal((20000, 3))
    v *= (10.0 ** rng.uniform(-9, 0.8, 20000) / np.linalg.norm(v, axis=1))[:, None]  # |v| ≤ 6.3
    a = np.column_stack([rng.uniform(-3, 3, 20000), v])
    x = a.astype(np.longdouble)
    theta = np.sqrt(np.sum(x[:, 1:] ** 2, axis=1))
    vector = (np.sin(theta) / theta)[:, None] * x[:, 1:]
    exact = np.exp(x[:, :1]) * np.column_stack([np.cos(theta), vector])
    assert ulps(Quaternion(a).exp().array, exact).max() <= 3.0


@needs_long_double
def test_powers_are_within_3_ulp_of_the_exact_result():
    rng = np.random.default_rng(6)
    q = Quaternion.random(20000, rng=rng) * rng.uniform(0.5, 2.0, 20000)
    t = rng.uniform(-3, 3, 20000)
    x = q.array.astype(np.longdouble)
    s = np.sqrt(np.sum(x[:, 1:] ** 2, axis=1))
    alpha = np.arctan2(s, x[:, 0])
    r = np.sqrt(np.sum(x**2, axis=1)) ** t
    vector = (r * np.sin(t * alpha) / s)[:, None] * x[:, 1:]
    exact = np.column_stack([r * np.cos(t * alpha), vector])
    assert ulps((q**t).array, exact).max() <= 3.0
    assert_allclose((Quaternion(-4.0, 0, 0, 0) ** 0.5).array, [0, 2, 0, 0], atol=1e-15)


@pytest.mark.parametrize("value", [[True, 0, 0, 0], [[1, 0, 0, 0], (0, 1, False, 0)]])
def test_booleans_inside_a_list_are_refused_like_booleans(value):
    """numpy turns ``[True, 0, 0, 0]`` into integers; the bool must still be refused."""
    with pytest.raises(ValueError, match="got booleans"):
        Quaternion(value)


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


# ---- hostile input: a clear error, or a finite and correct result -------------------------------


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


@pytest.mark.parametrize("value", [[np.nan] * 4, [np.inf, 0, 0, 0], [1e300] * 4, [1e-300] * 4])
def test_hostile_values_raise_or_are_handled_never_leak_nan(value):
    """These must raise or be handled, never leak NaN."""
    for operation, check in QUATERNION_UNARY.values():
        survive(lambda op=operation: op(Quaternion(value)), check)


# ---- cross-checks against scipy.spatial.transform.Rotation --------------------------------------
#
# Convention differences, spelled out:
# * scipy stores quaternions scalar **last**, ``(x, y, z, w)``; qanim scalar first. The test
#   converts with an explicit column permutation, independent of qanim's own converters.
# * Both use active rotations of column vectors, so matrices and rotated vectors must agree
#   directly, and ``r1 * r2`` in scipy also applies ``r2`` first.
# * Quaternions are compared up to sign (scipy's ``as_quat`` does not always pick ``w ≥ 0``).

WXYZ_FROM_XYZW = [3, 0, 1, 2]
XYZW_FROM_WXYZ = [1, 2, 3, 0]
N = 2000


@pytest.fixture
def scipy_batch():
    q = Quaternion.random(N, rng=2024)
    return q, Rotation.from_quat(q.array[:, XYZW_FROM_WXYZ])


def test_matrices_agree_with_scipy(scipy_batch):
    q, r = scipy_batch
    assert_allclose(q.to_matrix(), r.as_matrix(), atol=1e-14)


def test_from_matrix_agrees_with_scipy(scipy_batch):
    _, r = scipy_batch
    ours = Quaternion.from_matrix(r.as_matrix()).array
    theirs = Rotation.from_matrix(r.as_matrix()).as_quat()[:, WXYZ_FROM_XYZW]
    assert_same_rotation(ours, theirs, atol=1e-14)


def test_products_agree_with_scipy(scipy_batch):
    q, r = scipy_batch
    p = Quaternion.random(N, rng=7)
    rp = Rotation.from_quat(p.array[:, XYZW_FROM_WXYZ])
    ours = (q * p).array
    theirs = (r * rp).as_quat()[:, WXYZ_FROM_XYZW]
    assert_same_rotation(ours, theirs, atol=1e-14)


def test_rotation_of_vectors_agrees_with_scipy(scipy_batch):
    q, r = scipy_batch
    v = np.random.default_rng(1).standard_normal((N, 3))
    assert_allclose(q.rotate(v), r.apply(v), atol=1e-13)


def test_rotvec_and_magnitude_agree_with_scipy(scipy_batch):
    q, r = scipy_batch
    assert_allclose(q.to_rotvec(), r.as_rotvec(), atol=1e-13)
    assert_allclose(q.angle(), r.magnitude(), atol=1e-13)
    back = Quaternion.from_rotvec(r.as_rotvec()).array
    assert_same_rotation(back, q.array, atol=1e-14)


def test_scipy_interop_round_trip(scipy_batch):
    q, r = scipy_batch
    assert_allclose(q.to_scipy().as_matrix(), r.as_matrix(), atol=1e-15)
    assert_same_rotation(Quaternion.from_scipy(r), q, atol=1e-15)
