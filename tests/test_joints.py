"""Typed joints: radians with a required ``degrees`` keyword, and ``limit`` = the nearest.

A test of a constructor builds its joints inside the test: ``benchmarks/mutation.sh`` switches a
mutant on only inside a call, so a joint built at import time would not see it.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

from qanim import Quaternion, euler
from qanim.constraints import clamp_angle, cone_angle, twist_angle
from qanim.joints import Ball, ConeTwist, Fixed, Hinge, Joint, Universal, nearest_by_search
from tests.conftest import rotations
from tests.hostile import anything, attempt, has_imaginary

ELBOW = Joint.hinge("Y", 0, 150, degrees=True)
WRAPPED_HINGE = Joint.hinge("Z", 100, 250, degrees=True)  # a range across ±180°
WRIST = Joint.universal("ZY", (-30, -70), (30, 70), degrees=True)
FOOT = Joint.universal("YX", (-45, -20), (30, 20), degrees=True)
SHOULDER = Joint.ball("ZYX", (-90, -60, -80), (90, 170, 80), degrees=True)  # middle passes 90°
PROPER = Joint.ball("ZXZ", (-40, 10, -100), (60, 120, 30), degrees=True)
HIP = Joint.cone([0, 0, -1], 60, -30, 30, degrees=True)
NEAREST = [ELBOW, WRAPPED_HINGE, WRIST, FOOT, SHOULDER, PROPER]
EVERY = NEAREST + [HIP, Joint.fixed()]
ONE_DEGREE = np.deg2rad(1)


def _names(joint: Joint) -> str:
    return f"{joint.kind}-{getattr(joint, 'axes', '')}"


def _inside(joint: Joint, n: int, seed: int) -> np.ndarray:
    """``n`` random angle triples in the joint's box (its ``rotation`` parameters)."""
    low, high = joint.box()
    return np.random.default_rng(seed).uniform(low, high, (n, low.size))


def test_kinds_and_the_common_interface():
    kinds = [Hinge, Hinge, Universal, Universal, Ball, Ball, ConeTwist, Fixed]
    assert [type(j) for j in EVERY] == kinds
    assert all(isinstance(j, Joint) for j in EVERY)
    assert [j.dof for j in EVERY] == [1, 1, 2, 2, 3, 3, 3, 0]
    assert ELBOW.low == (0.0,) and np.isclose(ELBOW.high[0], np.deg2rad(150))  # stored radians
    assert ELBOW == Joint.hinge("Y", 0, np.deg2rad(150), degrees=False)
    assert_allclose(ELBOW.rotation([40], degrees=True).angle(), np.deg2rad(40))
    assert_allclose(ELBOW.rotation([0.5]).angle(), 0.5)  # rotation() is radians by default
    assert_allclose(
        SHOULDER.rotation([20, 30, -10], degrees=True).array,
        Quaternion.from_euler([20, 30, -10], "ZYX", degrees=True).array,
        atol=1e-15,
    )
    assert Joint.fixed().rotation(np.zeros((5, 0))).shape == (5,)


def test_degrees_must_be_said():
    """The constructors used to take degrees: without the keyword they refuse to guess."""
    with pytest.raises(TypeError, match="degrees"):
        Joint.hinge("Y", 0, 150)  # type: ignore[call-arg]
    with pytest.raises(ValueError, match="degrees=True"):
        Joint.hinge("Y", 0, 150, degrees=False)  # 150 rad is not a joint limit
    with pytest.raises(ValueError, match="degrees=True"):
        Joint.cone([1, 0, 0], 60, -30, 30, degrees=False)
    with pytest.raises(TypeError, match="True or False"):
        Joint.ball("ZYX", (0, 0, 0), (1, 1, 1), degrees="yes")  # type: ignore[arg-type]


def test_the_regression_case_maps_to_itself_exactly():
    """(0°, 120°, 0°) is allowed; to_euler returns (180°, 60°, 180°), which the old
    per-angle clamp moved by 45.08°."""
    pose = SHOULDER.rotation([0, 120, 0], degrees=True)
    assert np.array_equal(SHOULDER.limit(pose).array, pose.array)
    other = pose.to_euler("ZYX", degrees=True)
    assert_allclose(other, [180, 60, 180], atol=1e-12)
    old = Quaternion.from_euler(clamp_angle(np.deg2rad(other), *SHOULDER.box()), "ZYX")
    assert 45 < np.rad2deg(old.angle_to(pose)) < 45.1  # 45.08°


@pytest.mark.parametrize("joint", NEAREST, ids=_names)
def test_limit_is_within_one_degree_of_a_dense_search(joint):
    q = Quaternion.random(200, rng=11)
    ours, dense = joint.limit(q), nearest_by_search(joint, q)
    gap = q.angle_to(ours) - q.angle_to(dense)
    print(f"{_names(joint)}: limit − dense search, max {np.rad2deg(gap.max()):.2e}°")
    assert np.all(gap <= ONE_DEGREE)
    assert_allclose(joint.limit(ours).array, ours.array, atol=1e-12)  # and ours is allowed


@pytest.mark.parametrize("order", euler.ORDERS)
def test_limit_is_the_nearest_for_every_order_and_random_ranges(order):
    """The closed-form candidates against the dense search: ball joints of all 12 orders and
    universal joints on their first two axes, each with random ranges (some across ±180°,
    some containing the lock), on random rotations. limit is never farther than the search
    (beyond rounding), every result is allowed, and allowed rotations stay."""
    rng = np.random.default_rng(sum(map(ord, order)))
    for kind, axes in ((Joint.ball, order), (Joint.universal, order[:2])):
        low = rng.uniform(-np.pi, 0.5, len(axes))
        high = low + rng.uniform(0.2, 2 * np.pi - 0.2, len(axes))
        joint = kind(axes, low, np.minimum(high, 2 * np.pi), degrees=False)
        q = Quaternion.random(20, rng=rng.integers(1 << 30))
        ours, dense = joint.limit(q), nearest_by_search(joint, q, step=np.deg2rad(6))
        gap = np.rad2deg(q.angle_to(ours) - q.angle_to(dense))
        print(f"{joint.kind} {axes}: limit − dense search at most {gap.max():.1e}°")
        assert gap.max() <= 1e-9, (axes, joint.low, joint.high)
        assert_allclose(joint.limit(ours).array, ours.array, atol=1e-12)
        inside = joint.rotation(_inside(joint, 20, seed=1))
        assert_allclose(joint.limit(inside).array, inside.array, atol=1e-12)


def test_the_dense_search_agrees_with_scipy():
    """The reference itself, checked on the shoulder by scipy's bounded minimiser."""
    from scipy.optimize import minimize

    q = Quaternion.random(4, rng=5)
    low, high = SHOULDER.box()
    for qi, dense in zip(q.array, nearest_by_search(SHOULDER, q).array):

        def distance(angles, qi=qi):
            return 1 - abs(SHOULDER.rotation(angles).array @ qi)  # 1 − cos(angle / 2)

        found = [
            minimize(distance, start, bounds=list(zip(low, high)), method="L-BFGS-B").fun
            for start in _inside(SHOULDER, 12, seed=2)
        ]
        assert 1 - abs(dense @ qi) <= min(found) + 1e-9


def test_per_angle_clamping_is_not_the_nearest():
    """Clamping the better Euler representative's angles (the old rule) lands far off."""
    q = Quaternion.random(400, rng=3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", euler.GimbalLockWarning)
        angles = q.to_euler("ZYX")
    old = Quaternion.from_euler(clamp_angle(angles, *SHOULDER.box()), "ZYX")
    extra = np.rad2deg(q.angle_to(old) - q.angle_to(SHOULDER.limit(q)))
    assert extra.min() > -1e-9 and extra.max() > 30


@pytest.mark.parametrize("joint", [*NEAREST, HIP], ids=_names)
def test_allowed_poses_map_to_themselves(joint):
    poses = joint.rotation(_inside(joint, 300, seed=4))
    assert_allclose(joint.limit(poses).array, poses.array, atol=1e-12)


@pytest.mark.parametrize("joint", EVERY, ids=_names)
def test_limit_is_idempotent_and_vectorised(joint):
    q = Quaternion.random((4, 6), rng=8)
    once = joint.limit(q)
    assert once.shape == (4, 6)
    assert_allclose(joint.limit(once).array, once.array, atol=1e-12)
    assert_allclose(joint.limit(q[2, 3]).array, once[2, 3].array, atol=1e-12)
    assert_allclose(np.linalg.norm(once.array, axis=-1), 1, atol=1e-14)


def test_hinge_is_the_clamped_twist_around_the_circle():
    q = Quaternion.random(500, rng=6)
    twist = twist_angle(q, [0, 0, 1])
    expected = Quaternion.from_axis_angle([0, 0, 1], clamp_angle(twist, *WRAPPED_HINGE.box()))
    assert_allclose(np.abs(WRAPPED_HINGE.limit(q).dot(expected)), 1, atol=1e-12)
    off_axis = Quaternion.from_axis_angle([1, 0, 0], 0.5) * ELBOW.rotation([30], degrees=True)
    assert_allclose(np.cross(ELBOW.limit(off_axis).vector, [0, 1, 0]), 0, atol=1e-15)
    too_far = ELBOW.limit(ELBOW.rotation([200], degrees=True))  # 200° is 50° past 150°
    assert_allclose(too_far.array, ELBOW.rotation([150], degrees=True).array, atol=1e-12)


@given(rotations())
def test_every_limit_is_allowed(q):
    hip = HIP.limit(q)
    assert cone_angle(hip, [0, 0, -1]) <= np.deg2rad(60) + 1e-9
    assert abs(twist_angle(hip, [0, 0, -1])) <= np.deg2rad(30) + 1e-9
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", euler.GimbalLockWarning)
        wrist = WRIST.limit(q).to_euler("ZYX", degrees=True)
    assert abs(wrist[2]) < 1e-6 and np.all(np.abs(wrist[:2]) <= [30 + 1e-6, 70 + 1e-6])
    assert -1e-12 <= np.rad2deg(twist_angle(ELBOW.limit(q), [0, 1, 0])) <= 150 + 1e-9
    assert Joint.fixed().limit(q) == Quaternion.identity()


def test_the_cone_clamp_is_what_its_docstring_says():
    """Swing shortened along its great circle, twist clamped, each kept otherwise."""
    from qanim.constraints import swing_twist

    q = Quaternion.random(300, rng=9)
    swing, twist = swing_twist(q, HIP.bone)
    held_swing, held_twist = swing_twist(HIP.limit(q), HIP.bone)
    axes = swing.canonical().to_axis_angle()[0]
    moved = cone_angle(q, HIP.bone) > HIP.cone_angle + 1e-6
    assert_allclose(held_swing.canonical().to_axis_angle()[0][moved], axes[moved], atol=1e-9)
    expected = clamp_angle(twist_angle(twist, HIP.bone), HIP.twist_low, HIP.twist_high)
    assert_allclose(twist_angle(held_twist, HIP.bone), expected, atol=1e-9)


@pytest.mark.parametrize(
    "build, error, message",
    [
        (lambda: Joint.hinge("W", 0, 1, degrees=False), ValueError, "axis letters"),
        (lambda: Joint.hinge("X", 10, 0, degrees=True), ValueError, "inverted"),
        (lambda: Joint.hinge("X", np.nan, 10, degrees=True), ValueError, "finite"),
        (lambda: Joint.universal("ZZ", (0, 0), (1, 1), degrees=False), ValueError, "different"),
        (lambda: Joint.universal("ZY", (0,), (1,), degrees=False), ValueError, "2 ranges"),
        (lambda: Joint.ball("XXY", (0, 0, 0), (1, 1, 1), degrees=False), ValueError, "order"),
        (lambda: Joint.cone([0, 0, 0], 30, -1, 1, degrees=True), ValueError, "non-zero"),
        (lambda: Joint.cone([1, 0, 0], 200, -1, 1, degrees=True), ValueError, r"\[0°, 180°\]"),
        (lambda: Joint.cone([1, 0, 0], 30, -200, 1, degrees=True), ValueError, "lie in"),
        (lambda: Joint.hinge("X", "a", 1, degrees=True), ValueError, "real numbers"),
        (lambda: ELBOW.rotation([1, 2]), ValueError, "takes 1 angles"),
        (lambda: HIP.rotation([1, 2]), ValueError, "takes 3 angles"),
        (lambda: ELBOW.limit(Quaternion(0, 0, 0, 0)), ValueError, "zero quaternion"),
        (lambda: ELBOW.limit([1.0, 0, 0]), ValueError, r"\(\.\.\., 4\)"),
        (lambda: Joint.universal("ZY", ["a", 0], [1, 1], degrees=True), ValueError, r"^low must"),
        (lambda: Joint.universal("ZY", [0, 0], ["b", 1], degrees=True), ValueError, r"^high must"),
        (lambda: Joint.cone([1, 0, 0], "wide", -1, 1, degrees=True), ValueError,
         "^cone_angle must"),
        (lambda: Joint.cone([1, 0, 0], 30, "a", 1, degrees=True), ValueError, r"^twist_low must"),
        (lambda: Joint.cone([1, 0, 0], 30, -1, "b", degrees=True), ValueError, r"^twist_high must"),
        (lambda: Joint.cone(["x", 0, 0], 30, -1, 1, degrees=True), ValueError, r"^bone must"),
    ],
)
def test_bad_input(build, error, message):
    with pytest.raises(error, match=message):
        build()


# ---- hostile input: only ValueError/TypeError, or a right answer --------------------------------


@settings(max_examples=300)
@given(anything(), st.sampled_from(EVERY))
def test_limit_of_hostile_input_is_a_unit_fixed_point_or_an_error(value, joint):
    limited = attempt(joint.limit, value)
    if limited is not None:
        assert not has_imaginary(value)
        assert np.all(np.isfinite(limited.array))
        assert_allclose(np.linalg.norm(limited.array, axis=-1), 1, atol=1e-12)
        assert_allclose(joint.limit(limited).array, limited.array, atol=1e-9)
    turned = attempt(joint.rotation, value)
    if turned is not None:
        assert not has_imaginary(value)
        assert np.all(np.isfinite(turned.array))


@settings(max_examples=300)
@given(st.sampled_from(["hinge", "universal", "ball", "cone"]), anything(), anything())
def test_joint_constructors_on_hostile_bounds_build_or_raise(kind, low, high):
    build = {
        "hinge": lambda lo, hi: Joint.hinge("X", lo, hi, degrees=True),
        "universal": lambda lo, hi: Joint.universal("XY", lo, hi, degrees=True),
        "ball": lambda lo, hi: Joint.ball("ZYX", lo, hi, degrees=True),
        "cone": lambda lo, hi: Joint.cone([1, 0, 0], 60, lo, hi, degrees=True),
    }[kind]
    joint = attempt(build, low, high)
    if joint is not None:
        assert not (has_imaginary(low) or has_imaginary(high))
        box = np.concatenate(joint.box())
        assert np.all(np.isfinite(box))
        assert np.all(joint.box()[0] <= joint.box()[1])


@settings(max_examples=100)
@given(anything(), st.sampled_from([ELBOW, WRIST, Joint.fixed()]))
def test_nearest_by_search_on_hostile_input_is_never_farther(value, joint):
    found = attempt(nearest_by_search, joint, value)
    if found is not None:
        assert not has_imaginary(value)
        assert np.all(np.isfinite(found.array))
        ours = Quaternion(value).normalized()
        assert np.all(ours.angle_to(joint.limit(ours)) <= ours.angle_to(found) + 1e-9)


# ---- the constructors: any limits they accept work; any bad number is refused in its unit -------

BUILD = {
    "hinge": lambda low, high, degrees: Joint.hinge("Z", low, high, degrees=degrees),
    "universal": lambda low, high, degrees: Joint.universal("ZY", low, high, degrees=degrees),
    "ball": lambda low, high, degrees: Joint.ball("ZYX", low, high, degrees=degrees),
    "cone": lambda low, high, degrees: Joint.cone(
        [0, 0, 1], 60 if degrees else 1.0, low, high, degrees=degrees
    ),
}
DOF = {"hinge": 1, "universal": 2, "ball": 3, "cone": 1}  # ranges each constructor takes
BOUND = {"hinge": 360, "universal": 360, "ball": 360, "cone": 180}  # |limit| ≤ bound (°)


@settings(max_examples=150, deadline=None)
@given(
    st.sampled_from(sorted(BUILD)),
    st.booleans(),
    st.lists(st.floats(-500, 500), min_size=6, max_size=6),
)
def test_every_joint_the_constructors_accept_limits_every_rotation(kind, degrees, ends):
    """A hinge wider than a turn was accepted and then failed inside ``limit``: whatever
    limits a constructor accepts (degrees, or radians scaled down), ``limit`` works on
    every rotation and returns one the joint allows."""
    n = DOF[kind]
    scale = 1.0 if degrees else np.pi / 180
    low = [scale * min(a, b) for a, b in zip(ends[:n], ends[3 : 3 + n])]
    high = [scale * max(a, b) for a, b in zip(ends[:n], ends[3 : 3 + n])]
    joint = attempt(BUILD[kind], low, high, degrees)
    fits = all(
        abs(v) <= BOUND[kind] and abs(b - a) <= 360
        for a, b in zip(ends[:n], ends[3 : 3 + n])
        for v in (a, b)
    )
    assert (joint is not None) == fits, (low, high)
    if joint is not None:
        q = Quaternion.random(8, rng=1)
        held = joint.limit(q)
        assert_allclose(joint.limit(held).array, held.array, atol=1e-9)


def test_a_full_turn_typed_in_degrees_is_one_turn():
    """deg2rad(7) − deg2rad(−353) exceeds 2π by rounding: still a joint that turns freely."""
    free = Joint.hinge("Z", -353, 7, degrees=True)
    q = Quaternion.from_axis_angle([0, 0, 1], np.random.default_rng(2).uniform(-9, 9, 50))
    assert_allclose(np.abs(free.limit(q).dot(q)), 1, atol=1e-15)


def _bad(kind: str, flaw: str, degrees: bool, at: int):
    """Limits for ``kind`` (a valid joint's, in the unit of ``degrees``) with one flaw at
    range ``at``; the name of the argument the message must name, and what it expects."""
    n, bound, unit = DOF[kind], BOUND[kind], 1.0 if degrees else np.pi / 180
    low, high = [-30.0 * unit] * n, [60.0 * unit] * n
    names = ("twist_low", "twist_high") if kind == "cone" else ("low", "high")
    if flaw in ("nan", "inf", "-inf"):
        high[at] = float(flaw)
        return low, high, names[1], "must be finite"
    if flaw == "bool":
        low[at] = True
        return low, high, names[0], "real numbers"
    if flaw == "string":
        high[at] = "60"
        return low, high, names[1], "real numbers"
    if flaw == "inverted":
        low[at] = 90.0 * unit
        return low, high, names[0], f"expected ranges {names[0]} ≤ {names[1]}"
    if flaw == "count":
        return low[:-1] if n > 1 else low + low, high, names[0], f"{n} ranges low ≤ high"
    if flaw == "outside":
        high[at] = (bound + 1.0) * unit
        return low, high, names[1], f"must lie in [−{bound}°, {bound}°]" if degrees else "radians"
    low[at], high[at] = -200.0 * unit, 200.0 * unit  # "wide": more than a turn
    return low, high, names[0], "at most one turn (360°)" if degrees else "one turn (2π)"


FLAWS = ["nan", "inf", "-inf", "bool", "string", "inverted", "count", "outside", "wide"]


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(sorted(BUILD)), st.sampled_from(FLAWS), st.booleans(), st.integers(0, 2))
def test_every_bad_limit_is_refused_in_the_unit_typed(kind, flaw, degrees, at):
    """Every constructor refuses NaN, ±inf, booleans, strings, inverted and wide ranges,
    the wrong count and limits past a turn, with a ValueError naming the argument and what
    was expected, in the unit the user typed: degrees with ``°`` and no advice to pass
    ``degrees=True``, radians with the advice only where the numbers would fit in degrees."""
    if kind == "cone" and flaw == "wide":
        flaw = "outside"  # twists lie in [−180°, 180°]: never wider than a turn
    low, high, name, expected = _bad(kind, flaw, degrees, min(at, DOF[kind] - 1))
    if kind == "cone":
        low, high = low[0] if flaw != "count" else low, high[0]
    with pytest.raises(ValueError) as error:
        BUILD[kind](low, high, degrees)
    message = str(error.value)
    assert name in message and expected in message, message
    advised = not degrees and flaw == "outside"  # small radians past a turn: degrees?
    assert ("degrees=True" in message) == advised, message
    if degrees and flaw in ("inverted", "outside", "wide"):
        assert "°" in message and "radians" not in message, message


@pytest.mark.parametrize(
    "build, advised",
    [
        (lambda: Joint.hinge("Y", 0, 150, degrees=False), True),  # 150 rad; fine as 150°
        (lambda: Joint.ball("ZYX", (0, 0, 0), (1, 1, 90), degrees=False), True),
        (lambda: Joint.cone([1, 0, 0], 60, -30, 30, degrees=False), True),
        (lambda: Joint.cone([1, 0, 0], 1, -30, 30, degrees=False), True),  # the twist
        (lambda: Joint.hinge("Y", 0, 400, degrees=False), False),  # 400° is no limit either
        (lambda: Joint.cone([1, 0, 0], 200, -1, 1, degrees=False), False),
        (lambda: Joint.cone([1, 0, 0], 1, -200, 1, degrees=False), False),
        (lambda: Joint.hinge("Y", 0, 400, degrees=True), False),
        (lambda: Joint.cone([1, 0, 0], 200, -1, 1, degrees=True), False),
    ],
)
def test_the_degrees_advice_only_where_it_applies(build, advised):
    with pytest.raises(ValueError, match="must") as error:
        build()
    assert ("angles typed in degrees need degrees=True" in str(error.value)) == advised


@pytest.mark.parametrize(
    "cone, degrees, words",
    [
        (np.nan, True, "^cone_angle must be finite"),
        (np.inf, False, "^cone_angle must be finite"),
        (-1, True, r"^cone_angle must be in \[0°, 180°\], got -1.0°$"),
        (181, True, r"^cone_angle must be in \[0°, 180°\], got 181.0°$"),
        (3.5, False, r"^cone_angle must be in \[0, π\] radians, got 3.5: angles typed"),
        ([30, 40], True, r"^cone_angle must be one angle, got \(30.0°, 40.0°\)"),
        (True, True, "^cone_angle must be real numbers"),
    ],
)
def test_a_bad_cone_angle_is_named_in_its_unit(cone, degrees, words):
    with pytest.raises(ValueError, match=words):
        Joint.cone([1, 0, 0], cone, -30, 30, degrees=degrees)


@given(st.sampled_from([1e-300, 1e-150, 1.0, 1e150, 1e300]), st.integers(0, 2))
def test_a_bone_of_any_finite_length_is_its_direction(scale, axis):
    """``[1e300, 1e300, 0]`` became ``(0, 0, 0)`` (its norm overflowed) and
    ``[1e-300, 1e-300, 0]`` was called zero."""
    bone = np.roll([scale, scale, 0.0], axis)
    joint = Joint.cone(bone, 60, -30, 30, degrees=True)
    assert_allclose(joint.bone, np.roll([0.5**0.5, 0.5**0.5, 0], axis), atol=1e-15)


def test_the_classes_check_what_they_store():
    """The classes take radians directly: strings and booleans are refused, not converted."""
    with pytest.raises(ValueError, match=r"^low must be real numbers"):
        Hinge("X", ("0",), (1.0,))
    with pytest.raises(ValueError, match=r"^twist_high must be real numbers"):
        ConeTwist((1.0, 0.0, 0.0), 0.5, -0.1, True)
    with pytest.raises(ValueError, match=r"^a joint range must be at most one turn \(2π\)"):
        Hinge("X", (-4.0,), (4.0,))
    assert Hinge("X", 0, 1) == Hinge("X", (0.0,), (1.0,))  # stored as tuples of floats


KINDS = [
    Joint.hinge("Y", 0, 150, degrees=True),
    Joint.universal("ZX", (-30, -80), (40, 70), degrees=True),
    Joint.ball("ZYX", (-90, -60, -80), (90, 170, 80), degrees=True),
    Joint.ball("ZXZ", (-170, 10, -90), (170, 120, 90), degrees=True),
    Joint.cone([1, 0, 0], 80, -90, 45, degrees=True),
    Joint.fixed(),
]


@pytest.mark.parametrize("joint", KINDS, ids=lambda j: j.kind + str(getattr(j, "axes", "")))
def test_allows_is_whether_the_limit_keeps_the_rotation(joint):
    # The quick test qanim.ik uses instead of the limit: True for every rotation of angles in
    # the box, False for every random rotation the limit moves by more than 1e-6 rad; and an
    # angle joint's allowed_angles rebuild the rotation within its box.
    rng = np.random.default_rng(21)
    low, high = joint.box()
    for angles in rng.uniform(low, high, (200, joint.dof)):
        q = joint.rotation(angles).array
        assert joint.allows(q)
        if "angles" in joint.ik_motions and joint.dof:
            found = joint.allowed_angles(q)
            assert np.all(found >= low - 1e-9) and np.all(found <= high + 1e-9)
            assert float(Quaternion(q).angle_to(joint.rotation(found))) < 1e-9
    for q in rng.normal(size=(200, 4)):
        q = q / np.linalg.norm(q)
        if float(Quaternion(q).angle_to(joint.limit(Quaternion(q)))) > 1e-6:
            assert not joint.allows(q)


def _scipy(q: Quaternion) -> Rotation:
    """scipy's rotation of a qanim quaternion: scipy stores (x, y, z, w), scalar last."""
    return Rotation.from_quat(np.roll(q.array, -1, axis=-1))


@pytest.mark.parametrize(
    ("build", "words"),
    [
        (
            lambda: Joint.cone([1, 0], 30, -1, 1, degrees=True),
            r"^bone must have shape \(\.\.\., 3\)",
        ),
        (
            lambda: Joint.cone([1, 0, 0], 60, -1, 1, degrees=False),  # 60 rad, or 60°?
            r"got 60.0: angles typed in degrees need degrees=True$",
        ),
        (lambda: Joint.fixed().rotation([1.0]), r"^a fixed joint takes 0 angles"),
    ],
)
def test_messages_say_what_was_expected_and_how_to_fix_it(build, words):
    with pytest.raises(ValueError, match=words):
        build()


def test_a_wrong_bone_shape_is_refused_by_the_class_too():
    with pytest.raises(ValueError, match=r"^bone must"):
        ConeTwist((1.0, 0.0), 0.5, -0.1, 0.1)


def test_wrong_axes_messages_name_the_kind_and_the_orders():
    with pytest.raises(ValueError, match="hinge joint needs 1 axis"):
        Joint.hinge("XY", 0, 1, degrees=False)
    with pytest.raises(ValueError, match="expected one of " + ", ".join(euler.ORDERS)):
        Joint.ball("XYY", (0, 0, 0), (1, 1, 1), degrees=False)


def test_a_universal_joint_in_degrees_is_r_first_times_r_second_in_radians():
    wrist = Joint.universal("ZY", (-30, -70), (30, 70), degrees=True)
    low, high = wrist.box()
    assert_allclose(low, np.deg2rad([-30, -70]), rtol=1e-15)
    assert_allclose(high, np.deg2rad([30, 70]), rtol=1e-15)
    angles = np.deg2rad([20.0, -50.0])
    expected = Rotation.from_euler("ZY", angles)  # capitals: intrinsic, R_Z(a) R_Y(b)
    got = _scipy(wrist.rotation(np.rad2deg(angles), degrees=True))
    assert (got.inv() * expected).magnitude() < 1e-12
    assert_allclose(wrist.limit(wrist.rotation(angles)).array, wrist.rotation(angles).array)


def test_a_cone_joint_keeps_its_bone_as_a_unit_vector():
    long = Joint.cone([0, 0, -4], 60, -30, 30, degrees=True)
    unit = Joint.cone([0, 0, -1], 60, -30, 30, degrees=True)
    assert long.bone == (0.0, 0.0, -1.0)
    q = Quaternion.from_rotvec([1.5, 0.4, 2.0])
    assert_allclose(long.limit(q).array, unit.limit(q).array, atol=1e-15)


@pytest.mark.parametrize("cone", [0, 180])
def test_cone_angles_at_the_ends_of_zero_to_pi_are_allowed(cone):
    joint = Joint.cone([1, 0, 0], cone, -30, 30, degrees=True)
    assert joint.cone_angle == pytest.approx(np.deg2rad(cone))
    swung = Quaternion.from_axis_angle([0, 0, 1], 3.0)
    held = joint.limit(swung)
    bone = held.rotate([1.0, 0.0, 0.0])
    angle = np.arccos(np.clip(bone[0], -1, 1))
    assert angle == pytest.approx(min(3.0, np.deg2rad(cone)), abs=1e-9)


def test_a_cone_joints_box_is_direction_all_round_swing_up_to_the_cone_and_the_twist():
    joint = Joint.cone([1, 0, 0], 60, -30, 45, degrees=True)
    low, high = joint.box()
    assert_allclose(low, [-np.pi, 0.0, np.deg2rad(-30)], rtol=1e-15)
    assert_allclose(high, [np.pi, np.deg2rad(60), np.deg2rad(45)], rtol=1e-15)
    # a small swing (below 1 rad) in any direction is inside the box and allowed as it is
    small = joint.rotation([-170.0, 10.0, 0.0], degrees=True)
    assert_allclose(joint.limit(small).array, small.array, atol=1e-15)


@pytest.mark.parametrize("shape", [(), (2, 3)])
def test_a_fixed_joint_gives_one_identity_per_row_of_zero_angles(shape):
    q = Joint.fixed().rotation(np.zeros(shape + (0,)))
    assert q.shape == shape
    assert_allclose(q.array, np.broadcast_to([1.0, 0, 0, 0], shape + (4,)))


@pytest.mark.parametrize(
    "build",
    [
        lambda low, high: Joint.hinge("X", low, high, degrees=True),
        lambda low, high: Joint.ball("ZYX", [low, 0, 0], [high, 1, 1], degrees=True),
    ],
    ids=["hinge", "ball"],
)
@pytest.mark.parametrize(("low", "high", "name"), [("a", 1, "low"), (0, "b", "high")])
def test_the_bad_limit_is_named(build, low, high, name):
    with pytest.raises(ValueError, match=rf"^{name} must"):
        build(low, high)


def test_limits_are_checked_one_by_one():
    # one range missing, one limit not finite, one limit past 2π: each alone is refused
    with pytest.raises(ValueError, match="expected 2 ranges"):
        Joint.universal("ZY", (0, 0), (1,), degrees=False)
    with pytest.raises(ValueError, match="expected 2 ranges"):
        Joint.universal("ZY", (0,), (1, 1), degrees=False)
    with pytest.raises(ValueError, match=r"^joint limits must be finite numbers"):
        Hinge("X", (np.nan,), (1.0,))
    with pytest.raises(ValueError, match=r"^joint limits must be finite numbers"):
        Hinge("X", (0.0,), (np.inf,))
    with pytest.raises(ValueError, match=r"lie in \[−6\.283, 6\.283\] radians"):
        Joint.hinge("X", 0, 7.0, degrees=False)  # 7 rad: 401°, more than a turn
    assert Joint.hinge("X", -2 * np.pi, 0, degrees=False).dof == 1  # each end up to a turn
    assert Joint.hinge("X", 0, 2 * np.pi, degrees=False).dof == 1


def test_a_range_of_one_angle_locks_the_joint_there():
    locked = Joint.hinge("X", 30, 30, degrees=True)
    held = locked.limit(Quaternion.from_axis_angle([1, 0, 0], 1.0))
    assert_allclose(held.array, Quaternion.from_axis_angle([1, 0, 0], np.deg2rad(30)).array)


def test_more_messages_name_the_argument_and_the_joint_kind():
    with pytest.raises(ValueError, match=r"^low must be a number or a flat sequence"):
        Joint.universal("ZY", [[0, 0]], [1, 1], degrees=True)
    cone = Joint.cone([1, 0, 0], 60, -30, 30, degrees=True)
    with pytest.raises(ValueError, match=r"^a cone joint takes 3 angles"):
        cone.rotation([1.0, 2.0])


def test_a_cone_joints_angles_are_radians_unless_degrees_is_true():
    joint = Joint.cone([1, 0, 0], 90, -45, 45, degrees=True)
    assert np.isclose(joint.rotation([0.0, np.pi / 4, 0.0]).angle(), np.pi / 4)
    assert np.isclose(joint.rotation([0.0, 45.0, 0.0], degrees=True).angle(), np.pi / 4)


def test_a_fixed_joint_is_the_identity_for_any_batch_and_its_box_is_empty():
    fixed = Joint.fixed()
    assert_allclose(fixed.rotation(np.zeros((5, 0))).array, np.tile([1.0, 0, 0, 0], (5, 1)))
    assert fixed.rotation(np.zeros((2, 3, 0))).shape == (2, 3)
    low, high = fixed.box()
    assert low.shape == high.shape == (0,)


def test_cone_twist_limit_does_not_depend_on_the_sign_of_the_input():
    # q and −q are one rotation: the nearest allowed one must be the same rotation
    joint = Joint.cone([0, 0, 1], 40, -30, 50, degrees=True)
    q = Quaternion(np.random.default_rng(161).normal(size=(300, 4))).normalized()
    a, b = joint.limit(q).array, joint.limit(-q).array
    assert_allclose(np.abs(np.sum(a * b, axis=-1)), 1.0, atol=1e-12)


def test_cone_twist_limit_of_a_half_turn_swing_is_an_allowed_swing_without_twist():
    # a half turn about x (perpendicular to the bone z) has no defined twist: the limit keeps
    # the twist at zero and shortens the swing onto the cone, about the same axis
    joint = Joint.cone([0, 0, 1], 40, -30, 50, degrees=True)
    limited = joint.limit(Quaternion.from_axis_angle([1, 0, 0], np.pi))
    assert_allclose(limited.array, Quaternion.from_axis_angle([1, 0, 0], np.radians(40)).array,
                    atol=1e-12)


@pytest.mark.parametrize("angle", [0.3, np.pi, -np.pi])
def test_a_range_of_zero_width_and_one_reaching_a_half_turn_are_allowed(angle):
    hinge = Joint.hinge("Z", angle, angle, degrees=False)
    assert hinge.box()[0][0] == hinge.box()[1][0] == pytest.approx(angle)
