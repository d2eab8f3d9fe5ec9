"""Euler angles: 12 orders × intrinsic/extrinsic, gimbal lock, the rate Jacobian, limits, bad and
hostile input."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import qanim
from qanim import Quaternion, euler
from qanim.euler import GimbalLockWarning
from qanim.testing import assert_same_rotation
from tests.conftest import rotations
from tests.hostile import finite, hostile, is_rotation, orders, survive

ORDERS = st.sampled_from(euler.ORDERS)
KINDS = st.booleans()
angle = st.floats(-np.pi, np.pi)


def singular_middle(order: str) -> list[float]:
    return [-np.pi / 2, np.pi / 2] if order[0] != order[2] else [0.0, np.pi]


@st.composite
def euler_angles(draw, order: str, near_lock: bool = False):
    """Angles in the documented ranges; optionally at or within 1e-9 of a lock."""
    a, c = draw(angle), draw(angle)
    if near_lock:
        lock = draw(st.sampled_from(singular_middle(order)))
        offset = draw(st.sampled_from([0.0, 1e-12, 1e-10, 1e-9]))
        b = lock - np.sign(lock) * offset if lock else offset  # step into the allowed range
    elif order[0] != order[2]:
        b = draw(st.floats(-np.pi / 2, np.pi / 2))
    else:
        b = draw(st.floats(0, np.pi))
    return np.array([a, b, c])


def quiet_from_matrix(*args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GimbalLockWarning)
        return euler.from_matrix(*args, **kwargs)


@given(st.data(), ORDERS, KINDS, st.booleans())
def test_angles_matrix_angles_matrix(data, order, intrinsic, near_lock):
    angles = data.draw(euler_angles(order, near_lock))
    r = euler.to_matrix(angles, order, intrinsic=intrinsic)
    back = quiet_from_matrix(r, order, intrinsic=intrinsic)
    assert_allclose(euler.to_matrix(back, order, intrinsic=intrinsic), r, atol=1e-12)
    assert -np.pi < back[0] <= np.pi and -np.pi < back[2] <= np.pi
    if order[0] != order[2]:
        assert -np.pi / 2 <= back[1] <= np.pi / 2
    else:
        assert 0 <= back[1] <= np.pi


@given(rotations(), ORDERS, KINDS)
def test_quaternion_euler_quaternion(q, order, intrinsic):
    angles = quiet_from_matrix(q.to_matrix(), order, intrinsic=intrinsic)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GimbalLockWarning)
        assert_allclose(q.to_euler(order, intrinsic=intrinsic), angles, atol=1e-12)
    back = Quaternion.from_euler(angles, order, intrinsic=intrinsic)
    assert back.angle_to(q) < 1e-7  # angle_to: 2·asin(|Δ|/2), so 1e-7 rad ≈ 1e-15 in q
    assert_allclose(back.to_matrix(), q.to_matrix(), atol=1e-12)


@given(st.data(), ORDERS)
def test_intrinsic_equals_reversed_extrinsic(data, order):
    angles = data.draw(euler_angles(order))
    intrinsic = euler.to_matrix(angles, order, intrinsic=True)
    assert_allclose(
        euler.to_matrix(angles[::-1], order[::-1], intrinsic=False), intrinsic, atol=1e-14
    )


@given(st.data(), ORDERS)
def test_definition_as_a_product_of_axis_rotations(data, order):
    angles = data.draw(euler_angles(order))
    single = [
        Quaternion.from_axis_angle(np.eye(3)["XYZ".index(a)], t).to_matrix()
        for a, t in zip(order, angles)
    ]
    assert_allclose(euler.to_matrix(angles, order), single[0] @ single[1] @ single[2], atol=1e-14)
    assert_allclose(
        euler.to_matrix(angles, order, intrinsic=False),
        single[2] @ single[1] @ single[0],
        atol=1e-14,
    )


def test_against_scipy():
    """scipy: upper-case order = intrinsic, lower-case = extrinsic (same angle order)."""
    rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    rng = np.random.default_rng(11)
    for order in euler.ORDERS:
        for intrinsic in (True, False):
            name = order if intrinsic else order.lower()
            angles = rng.uniform(-np.pi, np.pi, (500, 3))
            theirs = rotation.from_euler(name, angles)
            assert_allclose(
                euler.to_matrix(angles, order, intrinsic=intrinsic), theirs.as_matrix(), atol=1e-14
            )
            ours = euler.from_matrix(theirs.as_matrix(), order, intrinsic=intrinsic)
            assert_allclose(ours, theirs.as_euler(name), atol=1e-10)


# ---- gimbal lock --------------------------------------------------------------------------------


@pytest.mark.parametrize("order", euler.ORDERS)
@pytest.mark.parametrize("intrinsic", [True, False])
def test_lock_sets_the_third_angle_to_zero_and_warns(order, intrinsic):
    for middle in singular_middle(order):
        angles = np.array([0.7, middle, -0.4])
        assert euler.is_gimbal_lock(angles, order)
        r = euler.to_matrix(angles, order, intrinsic=intrinsic)
        with pytest.warns(GimbalLockWarning, match="third angle was set to 0"):
            back = euler.from_matrix(r, order, intrinsic=intrinsic)
        assert back[2] == 0.0
        assert_allclose(euler.to_matrix(back, order, intrinsic=intrinsic), r, atol=1e-12)


@pytest.mark.parametrize("order", ["XYZ", "ZYX", "ZXZ", "YZY"])
def test_warning_fires_exactly_at_the_documented_tolerance(order):
    lock = singular_middle(order)[1]
    tol = euler.LOCK_TOLERANCE
    for offset, expected in [(0, True), (tol / 2, True), (10 * tol, False), (1e-9, False)]:
        angles = np.array([0.2, lock - offset, 0.1])
        assert bool(euler.is_gimbal_lock(angles, order)) is expected
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            euler.from_matrix(euler.to_matrix(angles, order), order)
        assert any(issubclass(w.category, GimbalLockWarning) for w in caught) is expected


def test_the_slides_example_xyz_at_plus_minus_90():
    """XYZ(θ, ±90°, σ): only θ ± σ matters — a one-parameter family gives one matrix."""
    for sign in (1, -1):
        family = [
            euler.to_matrix([t, sign * 90, t * -sign + 30], "XYZ", degrees=True)
            for t in (-50, 0, 20, 75)
        ]  # θ + sign·σ = const
        for r in family[1:]:
            assert_allclose(r, family[0], atol=1e-14)


def test_gimbal_lock_warning_is_a_user_warning():
    assert issubclass(GimbalLockWarning, UserWarning)


# ---- the Jacobian -------------------------------------------------------------------------------


@given(st.data(), ORDERS, KINDS, st.sampled_from(["world", "body"]))
def test_jacobian_matches_finite_differences(data, order, intrinsic, frame):
    angles = data.draw(euler_angles(order))
    rates = np.array([0.3, -0.7, 1.1])
    h = 1e-6
    r = euler.to_matrix(angles, order, intrinsic=intrinsic)
    dr = (
        euler.to_matrix(angles + h * rates, order, intrinsic=intrinsic)
        - euler.to_matrix(angles - h * rates, order, intrinsic=intrinsic)
    ) / (2 * h)
    skew = dr @ r.T if frame == "world" else r.T @ dr  # [ω]× in that frame
    omega = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
    jacobian = euler.angular_velocity_jacobian(angles, order, intrinsic=intrinsic, frame=frame)
    assert_allclose(jacobian @ rates, omega, atol=1e-7)


@given(st.data(), ORDERS, KINDS)
def test_jacobian_determinant_formula(data, order, intrinsic):
    angles = data.draw(euler_angles(order))
    det = np.linalg.det(euler.angular_velocity_jacobian(angles, order, intrinsic=intrinsic))
    expected = np.cos(angles[1]) if order[0] != order[2] else np.sin(angles[1])
    assert_allclose(abs(det), abs(expected), atol=1e-12)


def test_jacobian_rank_drops_at_the_lock():
    j = euler.angular_velocity_jacobian([0.3, np.pi / 2, -0.2], "XYZ")
    assert np.linalg.matrix_rank(j, tol=1e-10) == 2
    assert abs(np.linalg.det(j)) < 1e-15


# ---- limits, vectorisation, bad input -----------------------------------------------------------


def test_clamp_to_joint_limits():
    low, high = np.array([-10, 0, -45]), np.array([10, 120, 45])
    assert_allclose(euler.clamp([[30, -5, 0], [5, 50, 90]], low, high), [[10, 0, 0], [5, 50, 45]])
    with pytest.raises(ValueError, match="lower limit"):
        euler.clamp([0, 0, 0], [1, 0, 0], [0, 0, 0])


def test_vectorised_and_degrees():
    angles = np.random.default_rng(2).uniform(-80, 80, (4, 5, 3))
    r = euler.to_matrix(angles, "ZYX", degrees=True)
    assert r.shape == (4, 5, 3, 3)
    assert_allclose(euler.from_matrix(r, "ZYX", degrees=True), angles, atol=1e-10)
    assert Quaternion.from_euler(angles, "ZYX", degrees=True).shape == (4, 5)
    assert euler.angular_velocity_jacobian(angles, "ZYX", degrees=True).shape == (4, 5, 3, 3)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: euler.to_matrix([0, 0, 0], "XXY"), "unknown Euler order 'XXY'"),
        (lambda: euler.to_matrix([0, 0, 0], "XY"), "unknown Euler order 'XY'"),
        (lambda: euler.to_matrix([0, 0, 0], "xYz"), "upper case only"),
        (lambda: euler.to_matrix([0, 0, 0], "xyz"), "intrinsic=False"),
        (lambda: euler.to_matrix([0, 0, 0], "ABC"), "unknown Euler order"),
        (lambda: euler.to_matrix([0, 0], "XYZ"), r"shape \(\.\.\., 3\)"),
        (lambda: euler.to_matrix([0, np.nan, 0], "XYZ"), "finite"),
        (lambda: euler.from_matrix(np.eye(3) * 2, "XYZ"), "rotation"),
        (lambda: euler.from_matrix(np.eye(4), "XYZ"), r"shape \(\.\.\., 3, 3\)"),
        (lambda: euler.is_gimbal_lock([0, 0, 0], "XYXY"), "unknown Euler order"),
        (
            lambda: euler.angular_velocity_jacobian([0, 0, 0], "XYZ", frame="space"),
            "'world' or 'body'",
        ),
        (lambda: euler.to_matrix(["0", 0, 0], "XYZ"), "strings"),
        (lambda: euler.to_matrix([1j, 0, 0], "XYZ"), "complex"),
        (lambda: euler.to_matrix([10**400, 0, 0], "XYZ"), "fit in float64"),
        (lambda: euler.is_gimbal_lock([0, 0, 0], "XYZ", tolerance="a"), "tolerance"),
        (lambda: euler.is_gimbal_lock([0, 0, 0], "XYZ", tolerance=-1), "tolerance"),
        (lambda: euler.clamp([0, 0, 0], [True] * 3, 1), "booleans"),
    ],
)
def test_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_wrap_angle_wraps_any_finite_angle():
    """main returned 3.717 for 10.0: it only handled [−2π, 2π]."""
    angles = np.array([10.0, -10.0, 1e6, -7 * np.pi, 3 * np.pi, np.pi, -np.pi, 0.5])
    wrapped = euler.wrap_angle(angles)
    assert np.all((wrapped > -np.pi) & (wrapped <= np.pi))
    assert_allclose(np.exp(1j * wrapped), np.exp(1j * angles), atol=1e-9)
    assert wrapped[-1] == 0.5


def relative_errors(order: str, intrinsic: bool, rng: np.random.Generator) -> np.ndarray:
    """|angles back − angles| / |angles| for random angles away from 0 and from the lock."""
    n = 20000
    angles = rng.uniform(-np.pi, np.pi, (n, 3))
    proper = order[0] == order[2]
    angles[:, 1] = rng.uniform(0.1, np.pi - 0.1, n) if proper else rng.uniform(-1.4, 1.4, n)
    angles = angles[np.all(np.abs(angles) > 0.1, axis=1)]
    matrices = euler.to_matrix(angles, order, intrinsic=intrinsic)
    back = euler.from_matrix(matrices, order, intrinsic=intrinsic)
    return np.abs(back - angles) / np.abs(angles)


def test_extrinsic_proper_euler_orders_are_as_accurate_as_intrinsic_ones():
    """main added π after rounding for these (2.9e-15 at the 99th percentile, 8.8e-15 max)."""
    rng = np.random.default_rng(21)
    for order in euler.PROPER_EULER:
        intrinsic = relative_errors(order, True, rng)
        extrinsic = relative_errors(order, False, rng)
        assert extrinsic.max() <= 2e-14
        assert np.percentile(extrinsic, 99) <= 1.5 * np.percentile(intrinsic, 99) + 1e-16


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


# ---- hostile input: a clear error, or a finite and correct result -------------------------------


def reproduces(angles_and_matrix: tuple[np.ndarray, np.ndarray, str, bool]) -> None:
    angles, matrix, order, intrinsic = angles_and_matrix
    finite(angles)
    back = euler.to_matrix(angles, order, intrinsic=intrinsic)
    np.testing.assert_allclose(back, matrix, atol=1e-9)


@settings(max_examples=300)
@given(hostile, hostile, orders, st.booleans())
def test_euler_functions_on_hostile_input_raise_clearly_or_are_right(
    value, other, order, intrinsic
):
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
