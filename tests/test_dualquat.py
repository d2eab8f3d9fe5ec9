"""Dual quaternions: properties (hypothesis), the formulas of Kavan et al. (2008), and a
cross-check against pytransform3d.

Conventions compared with pytransform3d (checked in ``test_pytransform3d_stores_the_same_
eight_numbers``): both store ``(r_w, r_x, r_y, r_z, d_w, d_x, d_y, d_z)``, scalar first, real
part first, with the dual part ``d = ½ t r`` — the same eight numbers for the same motion.
The differences are elsewhere: pytransform3d's position–quaternion "pq" puts the position
*first*, ``(x, y, z, q_w, q_x, q_y, q_z)``; its screw parameters are a point ``q`` on the
axis, the unit direction ``s``, the pitch ``h`` (slide per radian) and the angle ``θ``,
where qanim gives the axis, its moment ``m = p × l``, the angle and the slide ``s = h θ``;
and its ``dq_conj`` is qanim's ``"combined"`` conjugate, ``dq_q_conj`` the ``"quaternion"``
one.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pytransform3d import transformations as pt

from qanim import Quaternion
from qanim.dualquat import DualQuaternion
from tests.conftest import rotations
from tests.hostile import anything, attempt

translations = st.tuples(*[st.floats(-5.0, 5.0, allow_nan=False)] * 3).map(np.array)
motions = st.builds(DualQuaternion.from_rotation_translation, rotations(), translations)
points = st.tuples(*[st.floats(-3.0, 3.0, allow_nan=False)] * 3).map(np.array)


def same_motion(a: DualQuaternion, b: DualQuaternion, atol: float = 1e-9) -> bool:
    """``a`` and ``b`` move points alike (``σ`` and ``−σ`` are one motion)."""
    return np.allclose(a.to_matrix(), b.to_matrix(), atol=atol)


def same_numbers(x: np.ndarray, y: np.ndarray) -> bool:
    """The same eight numbers, up to the sign of all of them."""
    return np.allclose(x, y, atol=1e-12) or np.allclose(x, -y, atol=1e-12)


# ---- properties ---------------------------------------------------------------------------------


@given(motions, translations)
def test_a_motion_rotates_then_translates(motion, p):
    r, t = motion.to_rotation_translation()
    assert np.allclose(motion.transform_points(p), r.rotate(p) + t, atol=1e-12)
    assert np.allclose(motion.to_matrix()[:3] @ np.r_[p, 1.0], r.rotate(p) + t, atol=1e-12)


@given(motions, motions, points)
def test_the_product_composes_like_matrices(a, b, p):
    ab = a * b
    assert np.allclose(ab.transform_points(p), a.transform_points(b.transform_points(p)))
    assert np.allclose(ab.to_matrix(), a.to_matrix() @ b.to_matrix(), atol=1e-9)
    assert ab.is_unit()


@given(motions, points)
def test_the_inverse_undoes_the_motion(a, p):
    assert np.allclose(a.inverse().transform_points(a.transform_points(p)), p, atol=1e-9)
    assert same_motion(a * a.inverse(), DualQuaternion.identity())


@given(motions, st.floats(0.1, 10.0), st.floats(-10.0, 10.0))
def test_normalising_removes_a_dual_number_factor(a, c, e):
    r, d = a.array[:4], a.array[4:]
    scaled = DualQuaternion(np.r_[c * r, c * d + e * r])  # σ (c + ε e)
    norm = scaled.norm()
    assert np.isclose(norm[0], c) and np.isclose(norm[1], e)
    assert not scaled.is_unit() or (np.isclose(c, 1) and abs(e) < 1e-9)
    back = scaled.normalized()
    assert back.is_unit() and np.allclose(back.array, a.array, atol=1e-9)


@given(
    st.lists(st.floats(-3.0, 3.0), min_size=8, max_size=8).filter(
        lambda v: np.linalg.norm(v[:4]) > 0.1
    )
)
def test_normalised_dual_quaternions_meet_both_constraints(values):
    unit = DualQuaternion(values).normalized()
    r, d = unit.array[:4], unit.array[4:]
    assert np.isclose(np.linalg.norm(r), 1.0) and abs(r @ d) < 1e-12
    assert np.allclose(unit.normalized().array, unit.array, atol=1e-15)


@given(motions)
def test_the_screw_round_trip(a):
    screw = a.to_screw()
    assert np.isclose(np.linalg.norm(screw.axis), 1.0) and abs(screw.axis @ screw.moment) < 1e-9
    assert 0 <= screw.angle <= np.pi
    assert same_motion(DualQuaternion.from_screw(*screw), a, atol=1e-8)


@given(motions.filter(lambda m: m.to_screw().angle > 1e-3))
def test_points_on_the_screw_axis_slide_along_it(a):
    screw = a.to_screw()
    on_axis = screw.point + np.array([[0.0], [1.5], [-2.0]]) * screw.axis
    moved = a.transform_points(on_axis)
    assert np.allclose(moved - on_axis, screw.displacement * screw.axis, atol=1e-8)


@given(motions, points)
def test_every_motion_is_a_screw_chasles(a, p):
    """A point's path under σ^t keeps its distance to the screw axis, and moves along it by
    the fraction t of the slide."""
    screw = a.to_screw()
    if screw.angle < 1e-3:
        return
    t = np.linspace(0.0, 1.0, 9)
    path = (a**t).transform_points(p)
    off = path - screw.point
    along = off @ screw.axis
    radial = np.linalg.norm(off - along[:, None] * screw.axis, axis=1)
    assert np.allclose(radial, radial[0], atol=1e-7)
    assert np.allclose(along - along[0], t * screw.displacement, atol=1e-7)


@given(motions, motions)
def test_sclerp_ends_at_its_end_points(a, b):
    assert same_motion(a.sclerp(b, 0.0), a) and same_motion(a.sclerp(b, 1.0), b, atol=1e-8)


@given(motions, motions)
def test_sclerp_moves_at_a_constant_screw_speed(a, b):
    """Equal steps of t are equal relative motions: σ(t_i)⁻¹ σ(t_{i+1}) is one screw."""
    path = a.sclerp(b, np.linspace(0.0, 1.0, 6))
    steps = [path[i].inverse() * path[i + 1] for i in range(5)]
    for step in steps[1:]:
        assert same_motion(step, steps[0], atol=1e-8)


@given(motions, st.floats(-2.0, 2.0), st.floats(-2.0, 2.0))
def test_powers_add(a, s, t):
    if a.to_screw().angle > np.pi - 1e-6:
        return  # at a half turn the axis' sign is a choice
    assert same_motion(a**s * a**t, a ** (s + t), atol=1e-7)


@given(motions, st.lists(motions, min_size=1, max_size=3))
def test_blending_one_influence_is_the_rigid_motion(a, others):
    stack = DualQuaternion(np.stack([a.array] + [o.array for o in others]))
    weights = np.r_[1.0, np.zeros(len(others))]
    assert same_motion(DualQuaternion.blend(stack, weights), a)
    assert same_motion(DualQuaternion.blend(DualQuaternion(a.array[None]), [1.0]), a)


@given(st.lists(motions, min_size=2, max_size=4), st.data())
def test_blending_does_not_depend_on_the_signs(ms, data):
    stack = np.stack([m.array for m in ms])
    weights = np.array(
        data.draw(st.lists(st.floats(0.05, 1.0), min_size=len(ms), max_size=len(ms)))
    )
    weights /= weights.sum()
    flips = np.array(
        data.draw(st.lists(st.sampled_from([-1.0, 1.0]), min_size=len(ms), max_size=len(ms)))
    )
    plain = DualQuaternion.blend(DualQuaternion(stack), weights)
    flipped = DualQuaternion.blend(DualQuaternion(stack * flips[:, None]), weights)
    assert same_motion(plain, flipped, atol=1e-9)


def test_the_sign_rule_is_what_keeps_the_short_way():
    a = DualQuaternion.identity()
    b = DualQuaternion.from_rotation_translation(Quaternion.from_axis_angle([0, 0, 1], 0.4))
    stack = DualQuaternion(np.stack([a.array, -b.array]))
    half = DualQuaternion.blend(stack, [0.5, 0.5])
    assert np.isclose(half.real.angle(), 0.2)
    naive = DualQuaternion(0.5 * a.array - 0.5 * b.array).normalized()
    assert np.isclose(naive.real.angle(), np.pi - 0.2)  # the long way round


# ---- Kavan et al. (2008) ------------------------------------------------------------------------


@given(st.lists(motions, min_size=2, max_size=4), st.data(), points)
def test_blending_follows_kavans_algorithm(ms, data, p):
    """Kavan et al. 2008, §4 (DLB) and Algorithm 1: b = Σ w_i q̂_i, c0 = b0/‖b0‖,
    cε = bε/‖b0‖, and with c0 = (w0, v0), cε = (wε, vε) the motion is the rotation of c0 and
    the translation t = 2 (w0 vε − wε v0 + v0 × vε)."""
    stack = np.stack([m.array for m in ms])
    stack = np.where((stack[:, :4] @ stack[0, :4] < 0)[:, None], -stack, stack)  # same side
    w = np.array(data.draw(st.lists(st.floats(0.05, 1.0), min_size=len(ms), max_size=len(ms))))
    w /= w.sum()
    b = w @ stack
    c0, ce = b[:4] / np.linalg.norm(b[:4]), b[4:] / np.linalg.norm(b[:4])
    w0, v0, we, ve = c0[0], c0[1:], ce[0], ce[1:]
    t = 2 * (w0 * ve - we * v0 + np.cross(v0, ve))
    kavan = Quaternion(c0).rotate(p) + t
    ours = DualQuaternion.blend(DualQuaternion(stack), w).transform_points(p)
    assert np.allclose(ours, kavan, atol=1e-9)


# ---- pytransform3d ------------------------------------------------------------------------------

CASES = [
    DualQuaternion.from_rotation_translation(
        Quaternion.random(rng=seed), np.random.default_rng(seed).normal(size=3)
    )
    for seed in range(8)
]


@pytest.mark.parametrize("a", CASES)
def test_pytransform3d_stores_the_same_eight_numbers(a):
    assert same_numbers(pt.dual_quaternion_from_transform(a.to_matrix()), a.array)
    r, t = a.to_rotation_translation()
    pq = np.r_[t, r.array]  # position first in pytransform3d's pq
    assert same_numbers(pt.dual_quaternion_from_pq(pq), a.array)
    assert np.allclose(pt.transform_from_dual_quaternion(a.array), a.to_matrix())


@pytest.mark.parametrize("a, b", list(itertools.pairwise(CASES)))
def test_pytransform3d_products_points_and_conjugates_agree(a, b):
    assert np.allclose(pt.concatenate_dual_quaternions(a.array, b.array), (a * b).array)
    p = np.array([0.3, -1.2, 2.0])
    assert np.allclose(pt.dq_prod_vector(a.array, p), a.transform_points(p))
    assert np.allclose(pt.dq_conj(a.array), a.conjugate("combined").array)
    assert np.allclose(pt.dq_q_conj(a.array), a.conjugate("quaternion").array)


@pytest.mark.parametrize("a, b", list(itertools.pairwise(CASES)))
def test_pytransform3d_sclerp_and_power_agree(a, b):
    for t in (0.0, 0.25, 0.5, 0.9):
        theirs = DualQuaternion(pt.dual_quaternion_sclerp(a.array, b.array, t))
        assert same_motion(theirs, a.sclerp(b, t), atol=1e-8)
        assert same_motion(DualQuaternion(pt.dual_quaternion_power(a.array, t)), a**t, atol=1e-8)


@pytest.mark.parametrize("a", CASES)
def test_pytransform3d_screw_parameters_agree(a):
    q, s_axis, h, theta = pt.screw_parameters_from_dual_quaternion(a.array)
    ours = a.to_screw()
    sign = np.sign(s_axis @ ours.axis)  # the same line, perhaps turned the other way round
    assert np.allclose(sign * s_axis, ours.axis)
    angle = theta if sign > 0 else 2 * np.pi - theta
    assert np.isclose(np.mod(angle, 2 * np.pi), ours.angle)
    assert np.allclose(np.cross(q, ours.axis), ours.moment, atol=1e-9)  # q lies on our axis
    assert np.isclose(h * theta * sign, ours.displacement)


# ---- bad input ----------------------------------------------------------------------------------


def test_bad_input_is_refused_with_a_clear_message():
    unit = CASES[0]
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 8\)"):
        DualQuaternion([1, 0, 0, 0])
    with pytest.raises(ValueError, match="must be finite"):
        DualQuaternion([1, 0, 0, 0, 0, np.nan, 0, 0])
    with pytest.raises(ValueError, match=r"non-unit dual quaternion.*\.normalized\(\)"):
        DualQuaternion([2, 0, 0, 0, 0, 0, 0, 0]).transform_points([0, 0, 0])
    with pytest.raises(ValueError, match="r · d = 0"):
        DualQuaternion([1, 0, 0, 0, 0.5, 0, 0, 0]).to_matrix()
    with pytest.raises(ValueError, match="real part is zero"):
        DualQuaternion([0, 0, 0, 0, 1, 0, 0, 0]).normalized()
    with pytest.raises(ValueError, match="last row"):
        DualQuaternion.from_matrix(np.ones((4, 4)))
    with pytest.raises(ValueError, match="kind must be one of 'quaternion', 'dual', 'combined'"):
        unit.conjugate("both")
    with pytest.raises(ValueError, match="weights must broadcast"):
        DualQuaternion.blend(DualQuaternion(np.stack([unit.array] * 2)), [1.0, 0.0, 0.0])
    with pytest.raises(TypeError, match="shape \\(\\.\\.\\., K\\)"):
        DualQuaternion.blend(unit, [1.0])
    with pytest.raises(ValueError, match="perpendicular"):
        DualQuaternion.from_screw([0, 0, 1], [0, 0, 1], 1.0, 0.0)
    with pytest.raises(ValueError, match="translation must have shape"):
        DualQuaternion.from_rotation_translation(Quaternion.identity(), [1, 2])
    with pytest.raises(TypeError, match="DualQuaternion to interpolate to"):
        unit.sclerp(unit.array, 0.5)


def test_a_pure_translation_and_the_identity_have_screws_too():
    slide = DualQuaternion.from_translation([0, 3, 4]).to_screw()
    assert np.allclose(slide.axis, [0, 0.6, 0.8]) and slide.angle == 0
    assert np.isclose(slide.displacement, 5) and np.all(slide.moment == 0)
    assert slide.pitch == np.inf
    rest = DualQuaternion.identity().to_screw()
    assert np.allclose(rest.axis, [1, 0, 0]) and rest.angle == 0 and rest.displacement == 0


def test_a_dual_quaternion_is_immutable_and_indexes_like_an_array():
    batch = DualQuaternion(np.stack([c.array for c in CASES]))
    assert batch.shape == (8,) and len(batch) == 8 and batch[2] == CASES[2]
    with pytest.raises(ValueError):
        batch.array[0, 0] = 5.0
    source = CASES[0].array.copy()
    copy = DualQuaternion(source)
    source[0] = 9.0
    assert copy.array[0] != 9.0


@settings(max_examples=30)
@given(motions)
def test_from_matrix_reads_back_to_matrix(a):
    assert same_motion(DualQuaternion.from_matrix(a.to_matrix()), a)


# ---- hostile input at the public edge -----------------------------------------------------------


@settings(max_examples=300)
@given(anything(8), anything())
def test_hostile_input_gets_a_clear_error_or_a_finite_result(value, other):
    """Constructors, the operations on a built value and the motions it reads: only
    ValueError or TypeError, never NaN, inf or a numpy warning (``tests/hostile.py``)."""
    for build in (
        DualQuaternion,
        lambda v: DualQuaternion.from_rotation_translation(v, other),
        DualQuaternion.from_translation,
        DualQuaternion.from_matrix,
        lambda v: DualQuaternion.from_screw(v, other, 1.0, 0.5),
    ):
        sigma = attempt(build, value)
        if sigma is None:
            continue
        for call in (
            DualQuaternion.normalized,
            DualQuaternion.norm,
            DualQuaternion.to_matrix,
            DualQuaternion.to_screw,
            DualQuaternion.inverse,
            lambda s: s.transform_points(other),
            lambda s: s**other,
            lambda s: s * other,
            lambda s: s * s,
            lambda s: s.conjugate(other),
            lambda s: s.sclerp(s, other),
            lambda s: DualQuaternion.blend(s, other),
        ):
            attempt(call, sigma)
