"""Interpolation: slerp invariants and edge cases, squad, spherical Bézier, the spline objects."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from qanim import Quaternion
from qanim import interpolate as qi
from qanim.interpolate import (
    _dexp,
    _dlog,
    angular_velocity,
    bezier,
    bezier_controls,
    lerp,
    nlerp,
    sign_consistent,
    slerp,
    squad,
)
from tests.conftest import rotations
from tests.hostile import anything, assert_keeps_copies, attempt, caller_arrays

unit_t = st.floats(0.0, 1.0)
SPLINES = [qi.SlerpSpline, qi.SquadSpline, qi.BezierSpline]
C1_SPLINES = [qi.SquadSpline, qi.BezierSpline]
UNEVEN = np.array([0.0, 0.4, 1.9, 2.2, 3.5, 5.0, 5.3])


def same_rotation(p: Quaternion, q: Quaternion, atol: float = 1e-12) -> None:
    sign = np.where(p.dot(q) < 0, -1.0, 1.0)[..., None]
    assert_allclose(p.array, sign * q.array, atol=atol)


def short(q0: Quaternion, q1: Quaternion) -> Quaternion:
    """The short way, with slerp's tie rule: keys 180° apart (dot within rounding of 0) stay."""
    return q1 if q0.dot(q1) >= -qi.TIE else -q1


def smooth_keys(
    n: int, seed: int = 0, step: float = 0.5, batch: tuple[int, ...] = ()
) -> Quaternion:
    """Keys a random walk apart (each step a rotation of about ``step`` rad)."""
    rng = np.random.default_rng(seed)
    steps = Quaternion.from_rotvec(step * rng.standard_normal((n - 1, *batch, 3)))
    keys = [Quaternion.random(batch, rng=rng)]
    for s in steps:
        keys.append(s * keys[-1])
    return Quaternion(np.stack([k.array for k in keys]))


def half_turns(q: Quaternion, rng: np.random.Generator) -> Quaternion:
    """``q`` turned by exactly 180° about random axes: ``q · (0, n)``, dot product 0 with q."""
    axes = rng.standard_normal(q.shape + (3,))
    return q * Quaternion(np.concatenate([np.zeros(q.shape + (1,)), axes], -1)).normalized()


def finite_difference(spline, t: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """World angular velocity from two samples ``t ± h`` (second-order accurate)."""
    pair = Quaternion(np.stack([spline.evaluate(t - h).array, spline.evaluate(t + h).array]))
    return qi.angular_velocity(pair, [0.0, 2 * h])[0]


# ---- slerp --------------------------------------------------------------------------------------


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


@pytest.mark.parametrize("side", ["left", "right"])
def test_slerp_is_rotation_equivariant_even_for_keys_180_degrees_apart(side):
    """Rotating both keys by R rotates the path by R: 600 random pairs, half exactly 180° apart.

    At 180° the dot product is 0 and rounding gives it either sign; slerp keeps the key as
    given within rounding of 0, so the rotated keys make the same choice.
    """
    rng = np.random.default_rng(10)
    q0 = Quaternion.random(600, rng=rng)
    q1 = Quaternion(
        np.where(
            np.arange(600)[:, None] < 300,
            half_turns(q0, rng).array,
            Quaternion.random(600, rng=rng).array,
        )
    )
    r = Quaternion.random(600, rng=rng)
    t = np.linspace(0.0, 1.0, 7)[:, None]
    if side == "left":
        moved, expected = qi.slerp(r * q0, r * q1, t), r * qi.slerp(q0, q1, t)
    else:
        moved, expected = qi.slerp(q0 * r, q1 * r, t), qi.slerp(q0, q1, t) * r
    assert np.abs(q0.dot(q1)[:300]).max() < 1e-15  # the ties are real ties
    same_rotation(moved, expected, atol=1e-12)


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


@pytest.mark.parametrize("t", [1e300, -1e300, 1e17, 3.0])
def test_slerp_far_outside_the_keys_stays_unit(t):
    """Found by hypothesis: keys equal but for rounding (two non-unit inputs of one rotation),
    extrapolated to t = 1e300, gave length 1.22: sin(tθ)/sin θ magnified their rounding."""
    q0, q1 = np.array([2.5e-301, 5e-301, 5e-301, 5e-301]), np.array([0.25, 0.5, 0.5, 0.5])
    assert_allclose(np.linalg.norm(qi.slerp(q0, q1, t).array), 1.0, rtol=1e-14)
    a, b = Quaternion.random(rng=7), Quaternion.random(rng=8)
    assert_allclose(np.linalg.norm(qi.slerp(a, b, t).array), 1.0, rtol=1e-14)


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


# ---- squad controls -----------------------------------------------------------------------------


def test_squad_controls_match_shoemakes_formula_computed_with_scipy():
    """s_i = q_i exp(−(log(q_i⁻¹q_{i+1}) + log(q_i⁻¹q_{i−1}))/4), here through scipy's rotvecs.

    log(q⁻¹p) is half the rotation vector of R_q⁻¹ R_p, so the exponent is the rotation
    vector −(r₊ + r₋)/4. A factor /2 instead of /4 (or a missing neighbour) fails this.
    """
    rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    keys = qi.sign_consistent(smooth_keys(6, seed=11, step=0.7))
    r = keys.to_scipy()
    ahead = (r[1:-1].inv() * r[2:]).as_rotvec()
    behind = (r[1:-1].inv() * r[:-2]).as_rotvec()
    expected = Quaternion.from_scipy(r[1:-1] * rotation.from_rotvec(-(ahead + behind) / 4))
    same_rotation(qi.squad_controls(keys)[1:-1], expected, atol=1e-12)


def test_piecewise_squad_with_shoemakes_controls_is_c1():
    """The free functions, uniform times: squad(q_i, q_{i+1}, s_i, s_{i+1}) from squad_controls.

    One-sided angular velocities at each interior key agree to O(h); with the controls'
    factor ¼ replaced by ½ they differ by more than 0.1 rad per unit time.
    """
    keys = qi.sign_consistent(smooth_keys(5, seed=12, step=0.8))
    s = qi.squad_controls(keys)
    h = 1e-6
    for i in range(1, 4):
        before = qi.squad(keys[i - 1], keys[i], s[i - 1], s[i], [1 - 2 * h, 1 - h])
        after = qi.squad(keys[i], keys[i + 1], s[i], s[i + 1], [h, 2 * h])
        left = qi.angular_velocity(before, [0, h])[0]
        right = qi.angular_velocity(after, [0, h])[0]
        assert_allclose(left, right, atol=1e-4)


def test_squad_controls_are_the_spline_controls_for_even_times():
    keys = smooth_keys(6, seed=13)
    spline = qi.SquadSpline(keys, times=np.arange(6) * 0.5)
    for ends in ("reflect", "repeat"):
        spline = qi.SquadSpline(keys, np.arange(6) * 0.5, ends=ends)
        assert_allclose(spline.controls.array, qi.squad_controls(keys, ends=ends).array, atol=1e-14)
    same_rotation(qi.squad_controls(keys)[0], keys[0])  # 'reflect' pins the end controls
    same_rotation(qi.squad_controls(keys)[-1], keys[-1])
    assert keys[0].angle_to(qi.squad_controls(keys, ends="repeat")[0]) > 1e-3


# ---- the spline objects -------------------------------------------------------------------------


@pytest.mark.parametrize("times", [None, UNEVEN])
@pytest.mark.parametrize("cls", SPLINES)
def test_splines_pass_through_their_keys_and_hold_outside(cls, times):
    keys = smooth_keys(7, seed=1, batch=(2,))
    spline = cls(keys, times)
    same_rotation(spline.evaluate(spline.times), keys, atol=1e-14)
    ends = spline.evaluate([spline.times[0] - 3, spline.times[-1] + 1])
    same_rotation(ends, Quaternion(keys.array[[0, -1]]), atol=1e-14)
    assert_allclose(spline.evaluate([-10.0, 10.0], nu=1), 0.0)
    assert spline.evaluate(np.zeros((4, 5))).shape == (4, 5, 2)
    assert spline.evaluate(np.zeros((4, 5)), nu=1).shape == (4, 5, 2, 3)


@pytest.mark.parametrize("times", [None, UNEVEN])
@pytest.mark.parametrize("cls", SPLINES)
def test_angular_velocity_matches_finite_differences(cls, times):
    keys = smooth_keys(7, seed=2, step=0.9, batch=(3,))
    spline = cls(keys, times)
    knots = spline.times
    t = np.random.default_rng(3).uniform(knots[0], knots[-1], 200)
    t = t[np.min(np.abs(t[:, None] - knots), axis=1) > 1e-3]  # kinks of slerp at the keys
    assert_allclose(spline.evaluate(t, nu=1), finite_difference(spline, t), atol=1e-6)


@pytest.mark.parametrize("times", [None, UNEVEN])
@pytest.mark.parametrize("cls", C1_SPLINES)
def test_c1_splines_have_no_angular_velocity_jump_at_the_keys(cls, times):
    """The jump |ω(k + h) − ω(k − h)| at each interior key shrinks like h (no real jump).

    The keys turn up to 145° in one step (the last segment, 0.3 long); a squad control then
    lies more than 90° (on S³) from its key, where a short-way flip inside squad would
    break C¹ (it did, by 8.4 rad per unit time, before squad followed its arcs as given).
    """
    spline = cls(smooth_keys(7, seed=4, step=0.8), times)
    interior = spline.times[1:-1]

    def jump(h: float) -> np.ndarray:
        left, right = spline.evaluate(interior - h, nu=1), spline.evaluate(interior + h, nu=1)
        return np.linalg.norm(right - left, axis=-1)

    jumps = [jump(h) for h in (1e-3, 1e-5, 1e-7)]
    assert np.all(jumps[1] <= 0.02 * jumps[0] + 1e-9) and np.all(jumps[2] < 1e-4)


@st.composite
def uneven_keys(draw: st.DrawFn) -> tuple[Quaternion, np.ndarray]:
    """3–5 sign-consistent keys, each step a random rotation, a small turn or a half turn
    give or take up to 0.1 rad, at key times 0.01 to 10 apart (durations differ up to 10³)."""
    n = draw(st.integers(3, 5))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    kinds = draw(st.lists(st.sampled_from(["random", "small", "half"]), min_size=n, max_size=n))
    keys = [Quaternion.random(rng=rng)]
    for kind in kinds[1:]:
        if kind == "random":
            keys.append(Quaternion.random(rng=rng))
        else:
            base = half_turns(keys[-1], rng) if kind == "half" else keys[-1]
            nudge = rng.standard_normal(3) * (0.1 * rng.random() if kind == "half" else 0.5)
            keys.append(Quaternion.from_rotvec(nudge) * base)
    exponents = draw(st.lists(st.floats(-2.0, 1.0), min_size=n - 1, max_size=n - 1))
    times = np.r_[0.0, np.cumsum(10.0 ** np.array(exponents))]
    return qi.sign_consistent(Quaternion(np.stack([k.array for k in keys]))), times


def one_sided_velocity(spline, t: float, h: float) -> np.ndarray:
    """ω at ``t`` from one side (h > 0: after, h < 0: before), second-order in h: two
    difference quotients over ``[t + h, t + 2h]`` and ``[t + 2h, t + 4h]`` (midpoints 1.5h and
    3h away) combined to cancel the O(h) term."""

    def quotient(a: float, b: float) -> np.ndarray:
        a, b = min(a, b), max(a, b)
        pair = Quaternion(np.stack([spline.evaluate(a).array, spline.evaluate(b).array]))
        return qi.angular_velocity(pair, [a, b])[0]

    return 2.0 * quotient(t + h, t + 2 * h) - quotient(t + 2 * h, t + 4 * h)


def geodesic_distance(q: Quaternion, a: Quaternion, b: Quaternion) -> np.ndarray:
    """Rotation angle from each ``q`` to the nearest rotation on the slerp from ``a`` to ``b``
    (the arc sampled at 501 points: the distance is overestimated by at most 0.2°)."""
    arc = qi.slerp(a, b, np.linspace(0.0, 1.0, 501)[:, None])
    return arc.angle_to(Quaternion(q.array[None])).min(axis=0)


@pytest.mark.parametrize("cls", C1_SPLINES)
@given(uneven_keys())
def test_c1_for_any_keys_and_uneven_times_and_no_swing_far_outside(cls, keys_and_times):
    """At every interior key the one-sided angular velocities agree, with each other and
    with ``evaluate(t, nu=1)``; between two keys the rotation stays within half the largest
    of its segment's and its neighbours' turns of the segment's geodesic.

    C¹: the one-sided estimates step h = 10⁻⁴ of the shorter neighbouring segment d and are
    second order, so their error is O(h²) plus rounding; on 1500 random key sets it stayed
    below 10⁻⁶ of the speed scale π/d. The tolerance is 10⁻⁵ π/d. Before the
    Kochanek–Bartels tangents a control's exponent could pass π and wrap: jumps of the
    order of π/d itself.

    Swing: on one axis each segment is a cubic Hermite curve, at most ``u(1−u)`` (≤ ¼) times
    its tangents' departure from the chord away from it, and that departure is at most the
    largest neighbouring turn for these tangents; on S³ the arcs between controls bend it
    (measured up to 0.42 on 1900 random key sets with near half turns), so ½. Before, it
    reached 15.
    """
    keys, times = keys_and_times
    spline = cls(keys, times)
    durations = np.diff(times)
    for i in range(1, len(times) - 1):
        d = durations[i - 1 : i + 1].min()
        h = 1e-4 * d
        after = one_sided_velocity(spline, times[i], h)
        assert np.linalg.norm(after - one_sided_velocity(spline, times[i], -h)) <= 1e-5 * np.pi / d
        assert np.linalg.norm(after - spline.evaluate(times[i], nu=1)) <= 1e-5 * np.pi / d
    chords = keys[:-1].angle_to(keys[1:])
    u = np.linspace(0.0, 1.0, 41)
    for i in range(len(times) - 1):
        path = spline.evaluate(times[i] + u * durations[i])
        bound = 0.5 * chords[max(i - 1, 0) : i + 2].max()
        assert geodesic_distance(path, keys[i], keys[i + 1]).max() <= bound + np.radians(0.2)
    same_rotation(spline.evaluate(times), keys, atol=1e-12)


@pytest.mark.parametrize("cls", C1_SPLINES)
def test_the_short_segment_beside_a_long_one_of_the_issue(cls):
    """Keys 0°, 10°, 180° about z at t = 0, 1, 1.1 (issue 25). Before: squad's ω about z was
    −10.2 rad/s just before t = 1 and +14.9 just after, and the 10° segment swung out to 95°
    (Bézier: to −118°). Kochanek–Bartels' tangent at t = 1 is the chord from 0° to 180°
    over 1.1 s, 2.856 rad/s, on both sides; on one axis the 10° segment is then a Hermite
    cubic whose end slope departs from its chord by 153.6° per unit of the segment, so it
    swings (4/27)·153.6 = 22.8° at most from it: measured, 16.3° (to −16.3°)."""
    keys = Quaternion.from_axis_angle([0, 0, 1], np.radians([0.0, 10.0, 180.0]))
    spline = cls(keys, [0.0, 1.0, 1.1])
    expected = (np.radians(180.0) + 0.0) / 1.1
    for h in (1e-6, -1e-6):
        assert_allclose(one_sided_velocity(spline, 1.0, h), [0, 0, expected], atol=1e-6)
    assert_allclose(spline.evaluate(1.0, nu=1), [0, 0, expected], atol=1e-12)
    path = spline.evaluate(np.linspace(0.0, 1.0, 1001))
    turned = np.degrees(2 * np.unwrap(np.arctan2(path.z, path.w)))
    assert_allclose(path.vector[:, :2], 0.0, atol=1e-15)
    assert_allclose(turned.min(), -16.26, atol=0.01) and turned.max() <= 10.0 + 1e-9


def test_piecewise_slerp_jumps_at_the_keys():
    spline = qi.SlerpSpline(smooth_keys(5, seed=5, step=0.8))
    jumps = [
        np.linalg.norm(spline.evaluate(k + h, nu=1) - spline.evaluate(k - h, nu=1), axis=-1)
        for h in (1e-3, 1e-6)
        for k in (1.0, 2.0, 3.0)
    ]
    assert min(jumps) > 0.1  # a real jump: it does not shrink with h


def test_splines_equal_the_free_functions_where_they_overlap():
    keys = qi.sign_consistent(smooth_keys(5, seed=6))
    u = np.linspace(0, 1, 11)
    squad = qi.SquadSpline(keys)
    slerp = qi.SlerpSpline(keys)
    bezier = qi.BezierSpline(keys)
    s = qi.squad_controls(keys)
    a, b = qi.bezier_controls(keys)
    for i in range(4):
        assert_allclose(
            slerp.evaluate(i + u).array, qi.slerp(keys[i], keys[i + 1], u).array, atol=1e-14
        )
        free = qi.squad(keys[i], keys[i + 1], s[i], s[i + 1], u)
        assert_allclose(squad.evaluate(i + u).array, free.array, atol=1e-14)
        corners = Quaternion(
            np.stack([keys.array[i], a.array[i], b.array[i + 1], keys.array[i + 1]])
        )
        assert_allclose(bezier.evaluate(i + u).array, qi.bezier(corners, u).array, atol=1e-14)
    assert_allclose(bezier.controls[0].array, a.array)


def test_time_scaled_controls_reduce_to_shoemakes_for_even_times():
    keys = smooth_keys(6, seed=7)
    for scale in (1.0, 0.25, 3.0):
        times = scale * np.arange(6.0)
        a, b = qi.bezier_controls(keys, times)
        a1, b1 = qi.bezier_controls(keys)
        assert_allclose(a.array, a1.array, atol=1e-14)
        assert_allclose(b.array, b1.array, atol=1e-14)
        # Shoemake's b_n is a_n mirrored through q_n: q_n a_n⁻¹ q_n
        k = qi.sign_consistent(keys)
        assert_allclose(b1.array, (k * a1.inverse() * k).array, atol=1e-14)
        rescaled = qi.SquadSpline(keys, times).evaluate(scale * np.linspace(0, 5, 21))
        assert_allclose(
            rescaled.array, qi.SquadSpline(keys).evaluate(np.linspace(0, 5, 21)).array, atol=1e-14
        )


def test_batch_of_keys_is_a_batch_of_splines():
    keys = smooth_keys(5, seed=8, batch=(2, 3))
    t = np.linspace(-0.5, 4.5, 23)
    for cls in SPLINES:
        together = cls(keys, UNEVEN[:5])
        alone = cls(Quaternion(keys.array[:, 1, 2]), UNEVEN[:5])
        assert_allclose(together.evaluate(t)[:, 1, 2].array, alone.evaluate(t).array, atol=1e-15)
        assert_allclose(together.evaluate(t, 1)[:, 1, 2], alone.evaluate(t, 1), atol=1e-13)


def test_squad_reduces_to_slerp_on_one_geodesic():
    axis_keys = Quaternion.from_axis_angle([1, 2, 2], np.array([0.0, 0.3, 0.6, 0.9, 1.2]))
    t = np.linspace(0, 4, 41)
    expected = Quaternion.from_axis_angle([1, 2, 2], 0.3 * t)
    for cls in C1_SPLINES:
        same_rotation(cls(axis_keys).evaluate(t), expected, atol=1e-13)
        omega = cls(axis_keys).evaluate(t[1:-1], nu=1)
        assert_allclose(
            omega, np.broadcast_to(0.3 * np.array([1, 2, 2]) / 3, omega.shape), atol=1e-13
        )


def test_squad_matches_numpy_quaternion_on_uniform_keys():
    """numpy-quaternion's squad flips each inner slerp the short way; for keys whose
    controls are within 90° (on S³) of each other that is the same curve."""
    npq = pytest.importorskip("quaternion")
    for seed in range(3):
        keys = qi.sign_consistent(smooth_keys(9, seed=seed, step=0.4))
        t = np.linspace(0, 8, 161)
        theirs = npq.as_float_array(npq.squad(npq.as_quat_array(keys.array), np.arange(9.0), t))
        assert_allclose(qi.SquadSpline(keys).evaluate(t).array, theirs, atol=1e-13)


def test_squad_on_one_geodesic_with_uneven_times_stays_on_it_and_moves_forward():
    """Keys about one axis, turning 170° in the middle segment: its controls leave the keys
    along the same circle and end up more than 90° apart on S³. Squad follows their arc as
    given, so it stays on the axis and turns forward through the segment; a short-way flip
    between the controls would swing it backwards."""
    angles = np.deg2rad([-40.0, 0.0, 170.0, 180.0])
    keys = Quaternion.from_axis_angle([0, 0, 1], angles)
    spline = qi.SquadSpline(keys)
    c = spline.controls
    assert c[1].dot(c[2]) < 0  # the controls are more than 90° apart on S³
    path = spline.evaluate(np.linspace(0, 3, 301))
    assert_allclose(path.vector[:, :2], 0.0, atol=1e-15)  # rotations about z only
    turned = 2 * np.unwrap(np.arctan2(path.z, path.w))
    assert_allclose(turned[[0, 100, 200, 300]], angles, atol=1e-12)
    assert np.all(np.diff(turned[100:201]) > 0)


def test_a_flipped_key_does_not_make_a_loop():
    keys = smooth_keys(6, seed=3)
    flipped = Quaternion(keys.array * np.array([1, 1, -1, 1, 1, 1])[:, None])
    t = np.linspace(0, 5, 51)
    for cls in SPLINES:
        same_rotation(cls(flipped).evaluate(t), cls(keys).evaluate(t), atol=1e-14)
    assert np.all(qi.sign_consistent(flipped).dot(qi.sign_consistent(keys)) > 0)


# ---- spherical Bézier ---------------------------------------------------------------------------


def test_bezier_on_one_great_circle_is_slerp():
    q0, q1 = Quaternion.random(rng=8), Quaternion.random(rng=9)
    q1 = short(q0, q1)
    controls = qi.slerp(q0, q1, [0, 1 / 3, 2 / 3, 1])
    t = np.linspace(0, 1, 11)
    assert_allclose(qi.bezier(controls, t).array, qi.slerp(q0, q1, t).array, atol=1e-14)


def test_bezier_controls_of_a_there_and_back_half_turn_are_finite():
    """Keys A, B, A with B 180° from A: the mirrored key and the next are opposite on S³."""
    a = Quaternion.random(rng=10)
    b = half_turns(a, np.random.default_rng(0))
    keys = Quaternion(np.stack([a.array, b.array, a.array]))
    controls = qi.bezier_controls(keys)
    assert all(np.all(np.isfinite(c.array)) for c in controls)
    same_rotation(controls[0][1], b)  # zero tangent at the turning point
    path = qi.BezierSpline(keys).evaluate(np.linspace(0, 2, 41))
    assert np.all(np.isfinite(path.array)) and np.allclose(path.norm(), 1.0)


@st.composite
def key_sequences(draw: st.DrawFn) -> Quaternion:
    """2–6 keys, each random, a repeat, the negative or a half turn of the previous one."""
    n = draw(st.integers(2, 6))
    seeds = draw(st.lists(st.integers(0, 2**32 - 1), min_size=n, max_size=n))
    kinds = draw(
        st.lists(st.sampled_from(["random", "same", "negated", "half"]), min_size=n, max_size=n)
    )
    keys = [Quaternion.random(rng=seeds[0])]
    for seed, kind in zip(seeds[1:], kinds[1:]):
        rng, previous = np.random.default_rng(seed), keys[-1]
        if kind == "random":
            keys.append(Quaternion.random(rng=rng))
        elif kind == "half":
            keys.append(half_turns(previous, rng))
        else:
            keys.append(previous if kind == "same" else -previous)
    return Quaternion(np.stack([k.array for k in keys]))


@given(key_sequences())
def test_any_keys_without_nan_give_finite_controls_and_curves(keys):
    t = np.linspace(-0.5, len(keys) - 0.5, 31)
    for controls in (*qi.bezier_controls(keys), qi.squad_controls(keys)):
        assert np.all(np.isfinite(controls.array))
        assert_allclose(controls.norm(), 1.0)
    for cls in SPLINES:
        spline = cls(keys)
        assert_allclose(spline.evaluate(t).norm(), 1.0)
        assert np.all(np.isfinite(spline.evaluate(t, nu=1)))


# ---- bad input ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: qi.slerp(Quaternion(0, 0, 0, 0), Quaternion.identity(), 0.5), "zero quaternion"),
        (lambda: qi.slerp(Quaternion.identity(), Quaternion.identity(), np.nan), "finite"),
        (lambda: qi.squad_controls(Quaternion.random(1, rng=0)), "at least 2 keys"),
        (lambda: qi.squad_controls(Quaternion.random(rng=0)), r"shape \(N, ..., 4\)"),
        (lambda: qi.squad_controls(Quaternion.random(3, rng=0), ends="wrap"), "'reflect' or"),
        (lambda: qi.SquadSpline(Quaternion.random(3, rng=0), [0, 2, 1]), "increasing"),
        (lambda: qi.SquadSpline(Quaternion.random(3, rng=0), [0, 1]), "3 key times"),
        (lambda: qi.SlerpSpline(Quaternion.random(3, rng=0)).evaluate(0.5, nu=2), "nu must be"),
        (lambda: qi.BezierSpline(Quaternion.random(3, rng=0)).evaluate([np.inf]), "finite"),
        (lambda: qi.angular_velocity(Quaternion.random(3, rng=0), [0, 1, 1]), "increasing"),
        (lambda: qi.bezier(Quaternion.random(1, rng=0), 0.5), "at least 2 keys"),
        (lambda: qi.bezier(Quaternion([[1.0, 0, 0, 0], [-1, 0, 0, 0]]), 0.5), "opposite"),
        (lambda: qi.SquadSpline([[1, 0, 0, 0], [0, 1, 0]]), "quaternion"),
    ],
)
def test_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_non_unit_keys_are_normalised():
    q0, q1 = Quaternion(2, 0, 0, 0), Quaternion(0, 0, 0, 3)
    assert_allclose(qi.slerp(q0, q1, 0.5).norm(), 1.0)
    assert_allclose(qi.slerp(q0, q1, 0.5).angle(), np.pi / 2)
    spline = qi.SquadSpline(Quaternion(np.array([[2.0, 0, 0, 0], [0, 0, 0, 3], [0, 5, 0, 0]])))
    assert_allclose(spline.evaluate(np.linspace(0, 2, 9)).norm(), 1.0)


# ---- hostile input ------------------------------------------------------------------------------

ORDERS = st.sampled_from([0, 1, 2, -1, True, 0.5, "1", None])


def _evaluate(cls):
    return lambda keys, times, t, nu: cls(keys, times).evaluate(t, nu)


# name, function, strategies of its arguments, whether the result is unit quaternions
FUZZED = [
    ("slerp", qi.slerp, (anything(4), anything(4), anything()), True),
    ("nlerp", qi.nlerp, (anything(4), anything(4), anything()), True),
    ("lerp", qi.lerp, (anything(4), anything(4), anything()), False),
    ("squad", qi.squad, (anything(4), anything(4), anything(4), anything(4), anything()), True),
    ("squad_controls", qi.squad_controls, (anything(4),), True),
    ("sign_consistent", qi.sign_consistent, (anything(4),), True),
    ("bezier", qi.bezier, (anything(4), anything()), True),
    ("bezier_controls", qi.bezier_controls, (anything(4), st.none() | anything()), True),
    ("angular_velocity", qi.angular_velocity, (anything(4), anything()), False),
] + [
    (cls.__name__, _evaluate(cls), (anything(4), st.none() | anything(), anything(), ORDERS), None)
    for cls in SPLINES
]


@pytest.mark.parametrize("name, function, arguments, unit", FUZZED, ids=[f[0] for f in FUZZED])
@given(data=st.data())
def test_public_functions_on_hostile_input_are_finite_or_a_clear_error(
    name, function, arguments, unit, data
):
    """Random shapes, dtypes, NaN, inf, 1e±300, empty, strings, complex: a clear
    ValueError/TypeError, or a finite result (unit quaternions where promised)."""
    args = [data.draw(strategy) for strategy in arguments]
    result = attempt(function, *args)
    if result is None:
        return
    for part in result if isinstance(result, tuple) else (result,):
        array = np.asarray(getattr(part, "array", part), dtype=float)
        if unit or (unit is None and args[-1] == 0 and isinstance(part, Quaternion)):
            assert_allclose(np.linalg.norm(array, axis=-1), 1.0, rtol=1e-12)


def test_squad_with_a_huge_parameter_is_a_clear_error_not_an_overflow():
    """Regression: 2t(1−t) overflowed for |t| ≈ 1e200."""
    q = Quaternion.random(4, rng=1)
    assert np.isfinite(qi.squad(q[0], q[1], q[2], q[3], 1e10).array).all()
    for t in (1e200, -1e300, [0.5, 1e160]):
        with pytest.raises(ValueError, match=r"t in \[0, 1\]"):
            qi.squad(q[0], q[1], q[2], q[3], t)


# ---- the caller's arrays ------------------------------------------------------------------------


@pytest.mark.parametrize("cls", SPLINES)
@given(caller_arrays(width=4))
def test_splines_keep_copies_of_the_callers_arrays(cls, arrays):
    """Issue 25: building a spline froze the caller's key times (their next assignment
    failed) and kept them. Any caller arrays of keys and times: they stay writable, and
    editing them changes nothing in the spline; the functions that take times leave them
    writable too."""
    times, keys = arrays
    t = np.linspace(times[0] - 1, times[-1] + 1, 17)
    for function in (qi.bezier_controls, qi.angular_velocity):
        assert_keeps_copies(function, lambda result: (), keys.copy(), times.copy())
    assert_keeps_copies(cls, lambda s: (s.times, s.evaluate(t), s.evaluate(t, nu=1)), keys, times)


@given(rotations(), rotations(), st.floats(0.0, 1.0))
def test_nlerp_is_the_normalised_chord_the_short_way_unless_told(q0, q1, t):
    far = q1 if q0.dot(q1) < 0 else -q1  # the sign representative on the far side of q0
    near = -far
    chord = (1 - t) * q0.array + t * far.array
    if np.linalg.norm(chord) > 1e-3:
        np.testing.assert_allclose(
            nlerp(q0, far, t, shortest=False).array, chord / np.linalg.norm(chord), atol=1e-12
        )
    short = (1 - t) * q0.array + t * near.array
    if abs(q0.dot(q1)) > 1e-9:  # at q0 · q1 = 0 neither way is shorter
        short /= np.linalg.norm(short)
        np.testing.assert_allclose(nlerp(q0, far, t).array, short, atol=1e-12)


def test_opposite_bezier_controls_are_named_and_the_way_out_given():
    q = Quaternion.from_axis_angle([0.0, 0.0, 1.0], 0.5)
    with pytest.raises(ValueError, match=r"^a Bézier level between opposite.*pass shortest=True"):
        bezier(Quaternion(np.stack([q.array, -q.array])), 0.5)


@given(st.lists(rotations(), min_size=3, max_size=5))
def test_world_angular_velocity_is_the_body_one_turned_by_the_rotation(keys):
    q = Quaternion(np.stack([k.array for k in keys]))
    times = np.arange(len(keys), dtype=float)
    world = angular_velocity(q, times)
    body = angular_velocity(q, times, frame="body")
    consistent = angular_velocity(q, times, frame="world")  # the same sign choice as q
    np.testing.assert_allclose(world, consistent)
    # ω_world = R(q_i) ω_body, with the keys made sign-consistent as angular_velocity does
    signs = np.cumprod(np.r_[1.0, np.sign(np.sum(q.array[1:] * q.array[:-1], axis=-1))])
    signs[signs == 0] = 1.0
    turned = Quaternion(q.array[:-1] * signs[:-1, None]).rotate(body)
    np.testing.assert_allclose(world, turned, atol=1e-9)


def test_an_unknown_frame_is_refused_by_name():
    with pytest.raises(ValueError, match=r"^frame must be 'world' or 'body', got 'space'"):
        angular_velocity(Quaternion.identity(2), [0.0, 1.0], frame="space")


def test_a_single_key_is_its_own_sign_consistent_sequence():
    # one key has no neighbour to agree with: it is returned as it is (normalised)
    keys = sign_consistent([[-2.0, 0.0, 0.0, 0.0]])
    assert keys.shape == (1,)
    np.testing.assert_array_equal(keys.array, [[-1.0, 0.0, 0.0, 0.0]])
    batch = sign_consistent(np.array([[[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0]]]))
    assert batch.shape == (1, 2)


@given(rotations(), rotations(), st.floats(0.0, 1.0))
def test_lerp_goes_the_short_way_by_default(q0, q1, t):
    near = q1 if q0.dot(q1) >= 0 else -q1
    if abs(q0.dot(q1)) > 1e-9:  # at q0 · q1 = 0 neither way is shorter
        expected = (1 - t) * q0.array + t * near.array
        np.testing.assert_allclose(lerp(q0, -near, t).array, expected, atol=1e-12)


def test_squad_refuses_only_parameters_beyond_its_stated_bound():
    q = [Quaternion.from_axis_angle([0.0, 0.0, 1.0], a) for a in (0.1, 0.5, 0.3, 0.9)]
    at_the_bound = squad(*q, 1e150)  # "overflows for |t| > 1e150": the bound itself is fine
    assert np.isclose(at_the_bound.norm(), 1.0)
    with pytest.raises(ValueError, match=r"overflows for \|t\| > 1e\+150.*got 1e\+150"):
        squad(*q, np.nextafter(1e150, np.inf))
    with pytest.raises(ValueError, match=r"got 2e\+150$"):  # the value past the bound
        squad(*q, [0.5, 1e150, 2e150])


def test_an_angular_velocity_that_overflows_is_named():
    keys = Quaternion.from_axis_angle([0.0, 0.0, 1.0], np.array([0.0, 1.0]))
    with np.errstate(over="ignore"), pytest.raises(ValueError, match=r"^the angular velocity"):
        angular_velocity(keys, [0.0, 1e-310])  # 1 rad in 1e-310 s: beyond float64


def test_a_half_turn_key_between_equal_keys_has_the_key_as_its_bezier_controls():
    # the mirrored previous key is opposite the next one: no arc midpoint, no tangent
    a, b = bezier_controls([[1.0, 0, 0, 0], [0.0, 0, 0, 1], [1.0, 0, 0, 0]])
    np.testing.assert_array_equal(a.array[1], [0.0, 0, 0, 1])
    np.testing.assert_array_equal(b.array[1], [0.0, 0, 0, 1])


def _long_cross(a, b):
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def _closed_forms(phi, rate):
    """The left Jacobian of SO(3) and its inverse applied to ``rate``, in 80-bit floats (where
    the closed forms' cancellation costs about 1e-14 relative at θ = 1e-3)."""
    phi, rate = np.asarray(phi, np.longdouble), np.asarray(rate, np.longdouble)
    theta = np.sqrt(np.sum(phi * phi))
    cross = _long_cross(phi, rate)
    twice = _long_cross(phi, cross)
    c1 = (1 - np.cos(theta)) / theta**2
    c2 = (theta - np.sin(theta)) / theta**3
    c3 = 1 / theta**2 - np.cos(theta / 2) / (2 * theta * np.sin(theta / 2))
    return rate + c1 * cross + c2 * twice, rate - cross / 2 + c3 * twice


@pytest.mark.parametrize("theta", [1e-3, 5e-3, 9.9e-3, 1.1e-2, 0.5, 3.0])
def test_the_series_and_the_closed_forms_of_the_so3_jacobians_agree(theta):
    # the small-angle branches (θ < 1e-2) are Taylor series: they must match the closed forms
    axis = np.array([2.0, -1.0, 2.0]) / 3.0
    phi, rate = theta * axis, np.array([0.3, 1.0, -0.7])
    dexp, dlog = _closed_forms(phi, rate)
    np.testing.assert_allclose(_dexp(phi, rate), dexp.astype(float), rtol=0, atol=2e-15)
    np.testing.assert_allclose(_dlog(phi, rate), dlog.astype(float), rtol=0, atol=2e-15)
    np.testing.assert_allclose(_dlog(phi, _dexp(phi, rate)), rate, rtol=0, atol=4e-15)


def test_the_so3_jacobians_are_the_identity_at_no_rotation():
    rate = np.array([0.3, 1.0, -0.7])
    np.testing.assert_array_equal(_dexp(np.zeros(3), rate), rate)
    np.testing.assert_array_equal(_dlog(np.zeros(3), rate), rate)


def test_opposite_slerp_keys_are_refused_with_the_way_out():
    q = Quaternion.from_axis_angle([0.0, 0.0, 1.0], 0.5)
    with pytest.raises(ValueError, match=r"^slerp between opposite quaternions .* or other keys$"):
        slerp(q, -q, 0.5, shortest=False)
