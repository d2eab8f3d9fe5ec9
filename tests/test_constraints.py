"""Swing–twist decomposition and the quaternion joint limits (cone and twist)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from qanim import Quaternion
from qanim.constraints import (
    clamp_angle,
    clamp_cone,
    clamp_twist,
    cone_angle,
    swing_twist,
    twist_angle,
)
from tests.conftest import rotations, vectors
from tests.hostile import anything, attempt, has_imaginary

axes = vectors.filter(lambda v: np.linalg.norm(v) > 0.1)


@given(rotations(), axes)
def test_swing_times_twist_is_q(q, axis):
    a = axis / np.linalg.norm(axis)
    # next to a 180° swing (w and v·a both ~0) the twist is arbitrary: the fixed test below
    assume(np.hypot(q.w, q.vector @ a) > 1e-9)
    swing, twist = swing_twist(q, axis)
    assert_allclose((swing * twist).array, q.array, atol=1e-14)
    assert_allclose(np.cross(twist.vector, a), 0, atol=1e-14)  # twist turns about the axis
    assert_allclose(swing.vector @ a, 0, atol=1e-14)  # swing turns about a perpendicular axis


@given(rotations())
def test_the_slides_cone_formula(q):
    """(1 − cos θ)/2 = q_y² + q_z² for a bone along x, θ the angle between x and R x."""
    x = np.array([1.0, 0, 0])
    cos_theta = np.clip(q.rotate(x) @ x, -1, 1)
    assert_allclose((1 - cos_theta) / 2, q.y**2 + q.z**2, atol=1e-14)
    assert_allclose(np.cos(cone_angle(q, x)), cos_theta, atol=1e-12)


@given(st.floats(-np.pi + 1e-6, np.pi), axes, rotations())
def test_twist_angle_is_the_slides_atan_form(angle, axis, swing_source):
    swing, _ = swing_twist(swing_source, axis)
    assume(swing.canonical().angle() < np.pi - 1e-6)  # at a 180° swing every twist is the same
    q = swing * Quaternion.from_axis_angle(axis, angle)
    assert_allclose(twist_angle(q, axis), angle, atol=1e-9)
    assert_allclose(twist_angle(-q, axis), angle, atol=1e-9)  # sign-invariant


def test_singular_180_degree_swing():
    q = Quaternion.from_axis_angle([0, 1, 0], np.pi)  # turns the x bone to −x
    swing, twist = swing_twist(q, [1, 0, 0])
    assert twist == Quaternion.identity()
    assert_allclose(swing.array, q.array)
    assert_allclose(cone_angle(q, [1, 0, 0]), np.pi)


def test_clamp_cone_keeps_the_twist_and_stops_at_the_edge():
    axis = np.array([1.0, 0, 0])
    swing = Quaternion.from_axis_angle([0, 0, 1], np.deg2rad(70))
    twist = Quaternion.from_axis_angle(axis, np.deg2rad(25))
    clamped = clamp_cone(swing * twist, axis, np.deg2rad(40))
    assert_allclose(np.rad2deg(cone_angle(clamped, axis)), 40)
    assert_allclose(np.rad2deg(twist_angle(clamped, axis)), 25)
    assert_allclose(
        clamped.rotate(axis), [np.cos(np.deg2rad(40)), np.sin(np.deg2rad(40)), 0], atol=1e-14
    )
    inside = Quaternion.from_axis_angle([0, 1, 1], 0.2)
    assert_allclose(clamp_cone(inside, axis, 1.0).array, inside.array, atol=1e-15)


def test_clamp_twist():
    axis = [0, 0, 1]
    swing = Quaternion.from_axis_angle([1, 0, 0], 0.5)
    q = swing * Quaternion.from_axis_angle(axis, 2.0)
    clamped = clamp_twist(q, axis, -1.0, 1.0)
    assert_allclose(twist_angle(clamped, axis), 1.0)
    assert_allclose(swing_twist(clamped, axis)[0].array, swing.array, atol=1e-14)


def test_vectorised():
    q = Quaternion.random((5, 3), rng=0)
    swing, twist = swing_twist(q, [0, 1, 0])
    assert swing.shape == twist.shape == (5, 3)
    assert clamp_cone(q, [0, 1, 0], 0.5).shape == (5, 3)
    assert np.all(cone_angle(clamp_cone(q, [0, 1, 0], 0.5), [0, 1, 0]) <= 0.5 + 1e-12)


I, X = Quaternion.identity(), [1.0, 0.0, 0.0]
BAD = {  # id: (call, the message it must match: a ValueError)
    "bone-axis-zero": (lambda: swing_twist(I, [0.0, 0.0, 0.0]),
                       r"^bone axis must be a finite non-zero 3-vector"),
    "twist-bone-axis-zero": (lambda: twist_angle(I, [0.0, 0.0, 0.0]), r"^bone axis must"),
    "cone-past-pi": (lambda: clamp_cone(I, [1, 0, 0], 4.0), r"\[0, π\]"),
    "cone-angle-str": (lambda: clamp_cone(I, X, "wide"), r"^max_angle must"),
    "twist-reversed": (lambda: clamp_twist(I, [1, 0, 0], 1.0, -1.0), "low ≤ high"),
    "twist-low-str": (lambda: clamp_twist(I, X, "a", 1.0), r"^low must"),
    "twist-high-str": (lambda: clamp_twist(I, X, 0.0, "b"), r"^high must"),
    "zero-quaternion": (lambda: swing_twist(Quaternion(0, 0, 0, 0), [1, 0, 0]), "zero quaternion"),
    "angle-low-nan": (lambda: clamp_angle(0.5, np.nan, 1.0), "finite"),
    "angle-high-inf": (lambda: clamp_angle(0.5, 0.0, np.inf), "finite"),
    "angle-nan": (lambda: clamp_angle(np.nan, 0.0, 1.0), "finite"),
    "angle-reversed": (lambda: clamp_angle(0.5, 1.0, -1.0), "low ≤ high"),
    "angle-range-past-2pi": (lambda: clamp_angle(0.5, -4.0, 4.0), "low ≤ high ≤ low \\+ 2π"),
    "angle-str": (lambda: clamp_angle("a", 0.0, 1.0), "real numbers"),
    "angle-str-named": (lambda: clamp_angle("c", 0.0, 1.0), r"^angle must"),
    "angle-low-str": (lambda: clamp_angle(0.5, "a", 1.0), r"^low must"),
    "angle-high-str": (lambda: clamp_angle(0.5, 0.0, "b"), r"^high must"),
}


@pytest.mark.parametrize("call, message", BAD.values(), ids=BAD.keys())
def test_bad_input_says_what_was_expected_naming_the_argument(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# ---- clamp_angle: on the circle, for any range, and bad limits are errors -----------------------


@given(
    st.floats(-50.0, 50.0),
    st.floats(-2 * np.pi, 2 * np.pi),
    st.floats(0.0, 2 * np.pi),
)
def test_clamp_angle_is_the_nearest_angle_of_the_range_on_the_circle(angle, low, width):
    high = low + width
    got = clamp_angle(angle, low, high)
    assert low <= got <= high

    def around(a):
        return np.abs(np.angle(np.exp(1j * (a - angle))))  # distance on the circle

    sweep = np.linspace(low, high, 2001)
    assert around(got) <= around(sweep).min() + 1e-9
    if low <= angle <= high:
        assert got == angle  # unchanged, not rounded


def test_clamp_angle_examples():
    d = np.deg2rad
    assert_allclose(clamp_angle(d(200), 0, d(150)), d(150))  # 50° past 150°, 160° before 0°
    assert_allclose(clamp_angle(d(-120), d(100), d(250)), d(240))  # −120° is 240°: inside
    assert_allclose(clamp_angle(d([300, 90]), d(100), d(250)), d([250, 100]))


# ---- the singular place of swing–twist, as the module docstring states it -----------------------


@given(st.floats(0, 2 * np.pi), st.floats(-np.pi, np.pi))
def test_a_half_turn_perpendicular_to_the_bone_is_a_180_swing_after_any_twist(direction, t):
    bone = np.array([1.0, 0, 0])
    perpendicular = [0, np.cos(direction), np.sin(direction)]
    half_turn = Quaternion.from_axis_angle(perpendicular, np.pi)
    swing = half_turn * Quaternion.from_axis_angle(bone, -t)  # so half_turn = swing · twist(t)
    assert_allclose([swing.w, swing.vector @ bone], 0, atol=1e-15)  # again a 180° swing
    assert_allclose(np.rad2deg(swing.angle()), 180)


def test_twist_extraction_is_ill_conditioned_next_to_the_half_turn():
    x = [1, 0, 0]
    q = Quaternion.from_axis_angle([0, 0, 1], np.pi - 1e-6) * Quaternion.from_axis_angle(x, 0.5)
    nudged = Quaternion.from_axis_angle([0, 1, 0], 2e-6) * q
    assert_allclose(np.rad2deg(q.angle_to(nudged)), np.rad2deg(2e-6))
    assert_allclose(twist_angle(q, x), 0.5)
    assert_allclose(twist_angle(nudged, x), 2.71, atol=0.01)
    # the rotations themselves: a 180° swing after twist 0 and after twist 1.1 rad differ by 63°
    after = [
        Quaternion.from_axis_angle([0, 0, 1], np.pi) * Quaternion.from_axis_angle(x, t)
        for t in (0.0, 1.1)
    ]
    assert_allclose(np.rad2deg(after[0].angle_to(after[1])), 63.03, atol=0.01)


# ---- hostile input: odd values allowed only ValueError/TypeError, or a finite, right answer -----


@settings(max_examples=300)
@given(anything(), anything())
def test_swing_twist_and_angles_on_hostile_input(q, axis):
    split = attempt(swing_twist, q, axis)
    if split is not None:
        assert not (has_imaginary(q) or has_imaginary(axis))
        swing, twist = split
        unit = Quaternion(q).normalized()
        assert_allclose(np.abs((swing * twist).dot(unit)), 1, atol=1e-9)
    for measure in (twist_angle, cone_angle):
        angle = attempt(measure, q, axis)
        if angle is not None:
            assert np.all(np.isfinite(angle)) and np.all(np.abs(angle) <= np.pi)


@settings(max_examples=300)
@given(anything(), anything(), anything())
def test_clamps_on_hostile_input_stay_in_range_or_raise(value, low, high):
    clamped = attempt(clamp_angle, value, low, high)
    if clamped is not None:
        assert not any(has_imaginary(v) for v in (value, low, high))
        assert np.all(np.isfinite(clamped))
        assert np.all((np.asarray(low) <= clamped) & (clamped <= np.asarray(high)))
    for clamp, args in (
        (clamp_cone, (value, [1, 0, 0], low)),
        (clamp_twist, (value, [0, 1, 0], low, high)),
    ):
        held = attempt(clamp, *args)
        if held is not None:
            assert np.all(np.isfinite(held.array))
            assert_allclose(np.linalg.norm(held.array, axis=-1), 1, atol=1e-9)


@given(rotations())
def test_twist_has_nonnegative_w(q):
    _, twist = swing_twist(q, X)
    _, twist_of_minus = swing_twist(-q, X)
    assert twist.w >= 0.0
    if abs(q.w) > 1e-9:  # at w = 0 both signs have w ≥ 0
        np.testing.assert_allclose(twist_of_minus.array, twist.array, atol=1e-9)


def test_half_turn_about_the_bone_is_all_twist():
    half_turn = Quaternion([0.0, 1.0, 0.0, 0.0])  # 180° about x, the bone axis
    swing, twist = swing_twist(half_turn, X)
    np.testing.assert_array_equal(twist.array, half_turn.array)
    np.testing.assert_array_equal(swing.array, [1.0, 0.0, 0.0, 0.0])


def test_batches_decompose_like_their_elements():
    qs = Quaternion.random(5, rng=np.random.default_rng(16))
    swings, twists = swing_twist(qs, X)
    angles = twist_angle(qs, X)
    assert angles.shape == (5,)
    for i, q in enumerate(qs):
        swing, twist = swing_twist(q, X)
        np.testing.assert_allclose(swings.array[i], swing.array, atol=1e-15)
        np.testing.assert_allclose(twists.array[i], twist.array, atol=1e-15)
        np.testing.assert_allclose(angles[i], twist_angle(q, X), atol=1e-15)


@given(st.floats(0.05, 3.0), st.floats(0.01, 1.0), st.floats(-np.pi, np.pi))
def test_a_swing_beyond_the_cone_ends_on_its_edge(angle, fraction, direction):
    limit = angle * fraction
    swing_axis = [0.0, np.cos(direction), np.sin(direction)]
    q = Quaternion.from_axis_angle(swing_axis, angle)
    clamped = clamp_cone(q, X, limit)
    swing, _ = swing_twist(clamped, X)
    np.testing.assert_allclose(swing.canonical().angle(), min(angle, limit), atol=1e-9)


def test_the_identity_is_inside_every_cone_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for limit in (0.0, 0.5, np.pi):
            clamped = clamp_cone(Quaternion.identity(), X, limit)
            np.testing.assert_array_equal(clamped.array, [1.0, 0.0, 0.0, 0.0])


def test_cone_limits_zero_and_pi_are_allowed():
    q = Quaternion.from_axis_angle([0.0, 1.0, 1.0], 2.0) * Quaternion.from_axis_angle(X, 0.4)
    np.testing.assert_allclose(twist_angle(clamp_cone(q, X, 0.0), X), 0.4, atol=1e-12)
    np.testing.assert_allclose(swing_twist(clamp_cone(q, X, 0.0), X)[0].angle(), 0.0, atol=1e-7)
    np.testing.assert_allclose(clamp_cone(q, X, np.pi).array, q.array, atol=1e-15)


@pytest.mark.parametrize(("low", "high"), [(-4.0, 0.0), (0.0, 4.0), (1.0, 0.0)])
def test_twist_ranges_outside_minus_pi_pi_or_reversed_are_refused(low, high):
    with pytest.raises(ValueError, match="−π ≤ low ≤ high ≤ π"):
        clamp_twist(Quaternion.identity(), X, low, high)


def test_twist_range_ends_are_allowed():
    q = Quaternion.from_axis_angle(X, 1.0)
    np.testing.assert_allclose(twist_angle(clamp_twist(q, X, 0.3, 0.3), X), 0.3, atol=1e-12)
    np.testing.assert_allclose(clamp_twist(q, X, -np.pi, np.pi).array, q.array, atol=1e-15)


def test_a_full_circle_range_is_allowed():
    assert clamp_angle(1.0, -np.pi, np.pi) == 1.0


@pytest.mark.parametrize(("low", "high"), [(-1.0, 1.0), (0.0, 1.0), (-0.5, 0.5)])
def test_an_angle_opposite_the_range_middle_is_a_tie_that_goes_to_low(low, high):
    opposite = (low + high) / 2 + np.pi  # as far past high as before low
    assert clamp_angle(opposite, low, high) == low


def test_angles_in_the_range_are_returned_unchanged():
    # −1.1 + (−0.3 + 1.1) is −0.30000000000000004: the representative low + offset would not do
    assert clamp_angle(-0.3, -1.1, -0.3) == -0.3
    assert clamp_angle(-0.3, -1.1, 0.5) == -0.3


@given(st.floats(-3.0, 3.0), st.floats(0.0, 3.0))
def test_the_range_ends_are_returned_unchanged(low, width):
    high = low + width
    assert clamp_angle(high, low, high) == high
    assert clamp_angle(low, low, high) == low
