"""Interpolation: slerp invariants and edge cases, squad, spherical Bézier, channel splines."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from qanim import Quaternion
from qanim import interpolate as qi
from tests.conftest import rotations

unit_t = st.floats(0.0, 1.0)


def same_rotation(p: Quaternion, q: Quaternion, atol: float = 1e-12) -> None:
    sign = np.where(p.dot(q) < 0, -1.0, 1.0)[..., None]
    assert_allclose(p.array, sign * q.array, atol=atol)


def short(q0: Quaternion, q1: Quaternion) -> Quaternion:
    return q1 if q0.dot(q1) >= 0 else -q1


# ---- slerp ----------------------------------------------------------------------------------


@given(rotations(), rotations())
def test_slerp_hits_its_ends(q0, q1):
    assert_allclose(qi.slerp(q0, q1, 0.0).array, q0.array, atol=1e-15)
    assert_allclose(qi.slerp(q0, q1, 1.0).array, short(q0, q1).array, atol=1e-14)


@given(rotations(), rotations(), unit_t)
def test_slerp_is_a_geodesic_at_constant_speed(q0, q1, t):
    """angle(q0, slerp(t)) = t · angle(q0, q1): a great circle, traversed uniformly."""
    q = qi.slerp(q0, q1, t)
    assert_allclose(q.norm(), 1.0, rtol=1e-14)
    assert_allclose(q0.angle_to(q), t * q0.angle_to(q1), atol=1e-7)  # angle_to ~ sqrt(eps)
    assert_allclose(q.array, (q0 * (q0.inverse() * short(q0, q1)) ** t).array, atol=1e-12)


@given(rotations(), rotations(), rotations(), rotations(), unit_t)
def test_slerp_is_invariant_under_left_and_right_multiplication(q0, q1, p, r, t):
    assume(abs(q0.dot(q1)) > 1e-9)  # at q0·q1 = 0 both ways are equally short: a tie
    left = qi.slerp(p * q0 * r, p * q1 * r, t)
    same_rotation(left, p * qi.slerp(q0, q1, t) * r, atol=1e-12)


def test_slerp_constant_angular_velocity():
    q0, q1 = Quaternion.random(rng=1), Quaternion.random(rng=2)
    t = np.linspace(0, 1, 201)
    omega = qi.angular_velocity(qi.slerp(q0, q1, t), t)
    analytic = 2 * (short(q0, q1) * q0.inverse()).log().vector
    assert_allclose(omega, np.broadcast_to(analytic, omega.shape), atol=1e-9)


@pytest.mark.parametrize("separation", [1e-9, 1e-12, 0.0])
def test_slerp_of_nearly_equal_keys_is_exact(separation):
    q0 = Quaternion.random(rng=3)
    rotvec = separation * np.array([0.6, 0.0, 0.8])
    q1 = Quaternion.from_rotvec(rotvec) * q0
    t = np.linspace(-0.5, 1.5, 9)  # extrapolation included
    expected = Quaternion.from_rotvec(t[:, None] * rotvec) * q0
    assert_allclose(qi.slerp(q0, q1, t).array, expected.array, atol=1e-15)


def test_slerp_of_opposite_keys():
    q = Quaternion.random(rng=4)
    t = np.linspace(0, 1, 7)
    same_rotation(qi.slerp(q, -q, t), Quaternion(np.broadcast_to(q.array, (7, 4))))
    with pytest.raises(ValueError, match="no unique great circle"):
        qi.slerp(q, -q, 0.5, shortest=False)
    long_way = qi.slerp(q, -Quaternion.from_axis_angle([0, 0, 1], 0.5) * q, 0.5, shortest=False)
    assert long_way.angle_to(q) > 1.0  # shortest=False really goes the long way


def test_slide_slerp_formula_is_a_lerp():
    """The slide's weights sin(θ)(1−t)/sin θ cancel: at θ = 45°, t = ¼, |q| = 0.943, 21.6°."""
    q0, q1 = Quaternion.identity(), Quaternion.from_axis_angle([0, 0, 1], np.pi / 2)  # θ = 45°
    theta = np.arccos(q0.dot(q1))
    t = 0.25
    slide = q0 * (np.sin(theta) * (1 - t) / np.sin(theta)) + q1 * (
        np.sin(theta) * t / np.sin(theta)
    )
    assert_allclose(slide.array, qi.lerp(q0, q1, t).array)
    assert_allclose(slide.norm(), 0.943, atol=5e-4)
    assert_allclose(np.rad2deg(slide.angle()), 21.6, atol=0.05)
    assert_allclose(np.rad2deg(qi.slerp(q0, q1, t).angle()), 22.5)


def test_nlerp_is_on_the_same_arc_but_faster_in_the_middle():
    q0, q1 = Quaternion.identity(), Quaternion.from_axis_angle([1, 0, 0], 2.5)
    t = np.linspace(0, 1, 101)
    n = qi.nlerp(q0, q1, t)
    assert_allclose(n.norm(), 1.0)
    assert_allclose(n.vector[:, 1:], 0, atol=1e-15)  # same great circle (rotations about x)
    speed = np.diff(n.angle())
    assert speed[50] > 1.2 * speed[0]


def test_slerp_broadcasts_and_matches_scipy():
    spatial = pytest.importorskip("scipy.spatial.transform")
    keys = Quaternion.random(2, rng=5)
    t = np.linspace(0, 1, 50)
    theirs = spatial.Slerp([0, 1], keys.to_scipy())(t)
    same_rotation(qi.slerp(keys[0], keys[1], t), Quaternion.from_scipy(theirs), atol=1e-12)
    batch = Quaternion.random((3, 1), rng=6), Quaternion.random((1, 4), rng=7)
    assert qi.slerp(*batch, np.full((3, 4), 0.5)).shape == (3, 4)


# ---- squad ----------------------------------------------------------------------------------


def smooth_keys(n: int, seed: int = 0, step: float = 0.5) -> Quaternion:
    steps = Quaternion.from_rotvec(step * np.random.default_rng(seed).standard_normal((n - 1, 3)))
    keys = [Quaternion.identity()]
    for s in steps:
        keys.append(s * keys[-1])
    return Quaternion(np.array([k.array for k in keys]))


def test_squad_interpolates_its_keys():
    keys = smooth_keys(7)
    at_keys = qi.squad_spline(keys, np.arange(7.0))
    same_rotation(at_keys, keys, atol=1e-14)
    controls = qi.squad_controls(keys)
    same_rotation(controls[0], keys[0])
    same_rotation(controls[-1], keys[-1])


@pytest.mark.parametrize("times", [None, [0.0, 0.4, 1.9, 2.2, 3.5, 5.0, 5.3]])
def test_squad_is_c1_at_interior_keys(times):
    keys = smooth_keys(7, seed=1)
    knots = np.arange(7.0) if times is None else np.asarray(times)
    h = 1e-5
    for k in knots[1:-1]:
        before = qi.squad_spline(keys, [k - 2 * h, k - h], times)
        after = qi.squad_spline(keys, [k + h, k + 2 * h], times)
        left = qi.angular_velocity(before, [k - 2 * h, k - h])[0]
        right = qi.angular_velocity(after, [k + h, k + 2 * h])[0]
        assert_allclose(left, right, atol=5e-4 * max(1, np.linalg.norm(left)))


def test_piecewise_slerp_is_not_c1_but_squad_is():
    keys = smooth_keys(3, seed=2, step=0.8)
    h = 1e-5
    pieces = [
        qi.slerp(keys[0], keys[1], [1 - 2 * h, 1 - h]),
        qi.slerp(keys[1], keys[2], [h, 2 * h]),
    ]
    jump = qi.angular_velocity(pieces[0], [0, h])[0] - qi.angular_velocity(pieces[1], [0, h])[0]
    assert np.linalg.norm(jump) > 0.1


def test_squad_reduces_to_slerp_on_one_geodesic():
    axis_keys = Quaternion.from_axis_angle([1, 2, 2], np.array([0.0, 0.3, 0.6, 0.9, 1.2]))
    t = np.linspace(0, 4, 41)
    expected = Quaternion.from_axis_angle([1, 2, 2], 0.3 * t)
    same_rotation(qi.squad_spline(axis_keys, t), expected, atol=1e-13)


def test_squad_matches_numpy_quaternion_on_uniform_keys():
    npq = pytest.importorskip("quaternion")
    for seed in range(3):
        keys = qi.sign_consistent(Quaternion.random(9, rng=seed))
        t = np.linspace(0, 8, 161)
        theirs = npq.as_float_array(npq.squad(npq.as_quat_array(keys.array), np.arange(9.0), t))
        assert_allclose(qi.squad_spline(keys, t).array, theirs, atol=1e-13)


def test_a_flipped_key_does_not_make_a_loop():
    keys = smooth_keys(6, seed=3)
    flipped = Quaternion(keys.array * np.array([1, 1, -1, 1, 1, 1])[:, None])
    t = np.linspace(0, 5, 51)
    same_rotation(qi.squad_spline(flipped, t), qi.squad_spline(keys, t), atol=1e-14)
    assert np.all(qi.sign_consistent(flipped).dot(keys) > 0)


def test_squad_end_rules_and_clamping():
    keys = smooth_keys(4, seed=4)
    repeat = qi.squad_controls(keys, ends="repeat")
    assert keys[0].angle_to(repeat[0]) > 1e-3  # 'repeat' does not pin the control to the key
    same_rotation(qi.squad_spline(keys, [-1.0, 10.0]), Quaternion(keys.array[[0, -1]]))


# ---- spherical Bézier -----------------------------------------------------------------------


def test_bezier_on_one_great_circle_is_slerp():
    q0, q1 = Quaternion.random(rng=8), Quaternion.random(rng=9)
    q1 = short(q0, q1)
    controls = Quaternion(np.array([qi.slerp(q0, q1, s).array for s in (0, 1 / 3, 2 / 3, 1)]))
    t = np.linspace(0, 1, 11)
    assert_allclose(qi.bezier(controls, t).array, qi.slerp(q0, q1, t).array, atol=1e-14)


def test_shoemake_bezier_spline_passes_through_its_keys_smoothly():
    keys = qi.sign_consistent(smooth_keys(5, seed=5))
    a, b = qi.bezier_controls(keys)
    segment = [
        Quaternion(np.array([keys.array[n], a.array[n], b.array[n + 1], keys.array[n + 1]]))
        for n in range(4)
    ]
    h = 1e-5
    for n in range(3):
        same_rotation(qi.bezier(segment[n], 1.0), keys[n + 1], atol=1e-14)
        left = qi.angular_velocity(qi.bezier(segment[n], [1 - 2 * h, 1 - h]), [0, h])[0]
        right = qi.angular_velocity(qi.bezier(segment[n + 1], [h, 2 * h]), [0, h])[0]
        assert_allclose(left, right, atol=1e-3)


# ---- channel splines ------------------------------------------------------------------------


def test_euclidean_splines():
    times = np.array([0.0, 1.0, 3.0, 4.0])
    values = np.array([[0.0, 1.0], [2.0, 0.0], [1.0, 5.0], [4.0, 4.0]])
    t = np.linspace(0, 4, 81)
    for kind in ("linear", "catmull-rom", "hermite"):
        assert_allclose(qi.spline(values, times, times, kind=kind), values, atol=1e-14)
        inside = np.array([0.3, 0.8, 1.5, 2.9, 3.2, 3.95])  # not at a knot, where kinks are
        h = 1e-6
        numeric = (
            qi.spline(values, inside + h, times, kind=kind)
            - qi.spline(values, inside - h, times, kind=kind)
        ) / (2 * h)
        assert_allclose(qi.spline(values, inside, times, kind=kind, nu=1), numeric, atol=1e-7)
    line = 3.0 * times - 1.0  # Catmull–Rom reproduces straight lines, even on uneven knots
    assert_allclose(qi.spline(line, t, times), 3.0 * t - 1.0, atol=1e-12)
    assert_allclose(qi.spline(line, t, times, nu=1), 3.0, atol=1e-12)
    assert_allclose(qi.spline(values, times, times, kind="hermite", nu=1), 0.0, atol=1e-12)
    assert_allclose(qi.spline([0, 1, 3], [0, 1, 2], kind="bezier"), [0, 1.25, 3])
    assert_allclose(qi.spline([0, 1, 3], [0, 1, 2], kind="bezier", nu=1), [1, 1.5, 2])


def test_catmull_rom_is_c1_at_the_keys():
    times = np.array([0.0, 0.5, 2.0, 2.5])
    values = np.array([0.0, 1.0, -1.0, 2.0])
    h = 1e-7
    for k in times[1:-1]:
        left, right = qi.spline(values, [k - h, k + h], times, nu=1)
        assert_allclose(left, right, atol=1e-5)


# ---- bad input ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: qi.slerp(Quaternion(0, 0, 0, 0), Quaternion.identity(), 0.5), "zero quaternion"),
        (lambda: qi.slerp(Quaternion.identity(), Quaternion.identity(), np.nan), "finite"),
        (lambda: qi.squad_controls(Quaternion.random(1, rng=0)), "at least 2 keys"),
        (lambda: qi.squad_controls(Quaternion.random((2, 2), rng=0)), "one-dimensional"),
        (lambda: qi.squad_controls(Quaternion.random(3, rng=0), ends="wrap"), "'reflect' or"),
        (lambda: qi.squad_spline(Quaternion.random(3, rng=0), 0.5, [0, 2, 1]), "increasing"),
        (lambda: qi.squad_spline(Quaternion.random(3, rng=0), 0.5, [0, 1]), "3 key times"),
        (lambda: qi.spline([1.0], 0.5), "N ≥ 2"),
        (lambda: qi.spline([0, 1], 0.5, kind="cubic"), "kind must be"),
        (lambda: qi.spline([0, 1], 0.5, nu=2), "nu must be"),
        (lambda: qi.angular_velocity(Quaternion.random(3, rng=0), [0, 1, 1]), "increasing"),
        (lambda: qi.bezier(Quaternion.random(1, rng=0), 0.5), "at least 2 keys"),
    ],
)
def test_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_non_unit_keys_are_normalised():
    q0, q1 = Quaternion(2, 0, 0, 0), Quaternion(0, 0, 0, 3)
    assert_allclose(qi.slerp(q0, q1, 0.5).norm(), 1.0)
    assert_allclose(qi.slerp(q0, q1, 0.5).angle(), np.pi / 2)
