"""The general claims of chapter 11 (skinning), each checked over a sweep or random samples;
each test quotes the sentence it checks. The chapter's cells check its single examples.

``ANSWERS``: answers to the chapter's checkers, one :class:`tests.checkers.Answer` each, run by
``tests/test_checkers.py``; below the table, the checkers' own tests, and those of the
chapter's explorer presets (:mod:`qanim.figures.ch11`): the screw view and the two skinned arms
draw what they get."""

from __future__ import annotations

import numpy as np
import pytest

from qanim import Quaternion, slerp
from qanim.dualquat import DualQuaternion
from qanim.exercises import ch11
from qanim.figures.ch11 import (
    ScrewView,
    SkinnedArms,
    example_motion,
    screw_explorer,
    skinning_explorer,
    sweep,
)
from qanim.skinning import (
    arm_mesh,
    arm_pose,
    bone_segments,
    falloff_weights,
    humanoid_mesh,
    ring_areas,
    segment_distances,
    volume,
)
from tests.checkers import MISTAKE, NEAR_MISS, RIGHT, Answer, recorded

ARM = arm_mesh()
TWISTS = np.linspace(0, 180, 61)
BENDS = np.linspace(0, 150, 51)
RNG = np.random.default_rng(1111)


@pytest.fixture(scope="module")
def twisted():
    return sweep(twists=TWISTS, mesh=ARM)


@pytest.fixture(scope="module")
def bent():
    return sweep(bends=BENDS, mesh=ARM)


def random_motions(n: int) -> DualQuaternion:
    return DualQuaternion.from_rotation_translation(
        Quaternion.random(n, rng=RNG), RNG.normal(size=(n, 3))
    )


def test_unit_dual_quaternions_meet_two_constraints():
    """ "a unit dual quaternion meets two constraints, |r| = 1 and r · d = 0" (and so does
    every motion built from a rotation and a translation)."""
    m = random_motions(2000).array
    assert np.allclose(np.linalg.norm(m[:, :4], axis=1), 1, atol=1e-14)
    assert np.abs(np.einsum("ij,ij->i", m[:, :4], m[:, 4:])).max() < 1e-14


def test_every_rigid_motion_is_a_screw():
    """ "Any rigid motion is a turn by an angle θ about some line, together with a slide s
    along that same line": rebuilding from (l, m, θ, s) gives the motion back, and points of
    the line only slide along it."""
    motions = random_motions(500)
    screw = motions.to_screw()
    assert np.allclose(DualQuaternion.from_screw(*screw).to_matrix(), motions.to_matrix())
    on_line = screw.point + 0.7 * screw.axis
    slid = motions.transform_points(on_line) - on_line
    assert np.allclose(slid, screw.displacement[:, None] * screw.axis, atol=1e-8)


def _screw_of(turn: float, tilt: float, translation) -> tuple:
    axis = [0, np.sin(np.radians(tilt)), np.cos(np.radians(tilt))]
    rotation = Quaternion.from_axis_angle(axis, turn, degrees=True)
    return DualQuaternion.from_rotation_translation(rotation, translation).to_screw(), axis


@pytest.mark.parametrize("turn", [30.0, 90.0, 150.0, -120.0])
@pytest.mark.parametrize("tilt", [0.0, 30.0, -60.0])
def test_the_explorers_screw_axis_moves_as_the_chapter_says(turn, tilt):
    """ "a move *along* the turning axis only slides the screw; a move *across* it shifts the
    line, and at a turn of 0 the screw is a pure slide.\""""
    start = np.array([0.8, 0.3, 0.5])
    before, axis = _screw_of(turn, tilt, start)
    along, _ = _screw_of(turn, tilt, start + 0.6 * np.array(axis))
    assert np.allclose(along.point, before.point) and np.allclose(along.axis, before.axis)
    assert np.isclose(along.displacement - before.displacement, 0.6 * np.sign(before.axis @ axis))
    across, _ = _screw_of(turn, tilt, start + 0.6 * np.array([1.0, 0, 0]))
    assert np.linalg.norm(across.point - before.point) > 0.1
    for translation in ([0.8, 0.3, 0.5], [0, 0, 1.0], [-1.2, 0.4, 0]):
        slide, _ = _screw_of(0.0, tilt, translation)
        assert slide.angle == 0 and np.isclose(slide.displacement, np.linalg.norm(translation))


def _paths(start: DualQuaternion, end: DualQuaternion, points: np.ndarray) -> tuple:
    """ScLERP's and slerp + lerp's paths of ``points`` from ``start`` to ``end``."""
    t = np.linspace(0, 1, 21)[:, None]
    (r0, t0), (r1, t1) = start.to_rotation_translation(), end.to_rotation_translation()
    screw = start.sclerp(end, t).transform_points(points)
    parts = slerp(r0, r1, t).rotate(points) + ((1 - t) * t0 + t * t1)[:, None]
    return screw, parts


def _screw_through(point, axis, angle: float, slide: float) -> DualQuaternion:
    """A turn by ``angle`` about the line through ``point`` along ``axis``, and a slide."""
    axis = np.asarray(axis) / np.linalg.norm(axis)
    turn = Quaternion.from_axis_angle(axis, angle)
    return DualQuaternion.from_rotation_translation(
        turn, point - turn.rotate(point) + slide * axis
    )


def test_sclerp_and_slerp_lerp_share_end_points_and_differ_in_between_in_general():
    """ "Both start and end at the same poses; in between they differ in general. They agree
    when the relative motion σ₀* σ₁ (written in the body's frame at the start) is a pure
    translation, or a screw whose axis passes through the body's origin; from rest, σ₀* σ₁ is
    the end pose itself": checked from random starts; a screw through the *world's* origin
    is not enough."""
    points = RNG.normal(size=(4, 3))
    for start, end in zip(random_motions(50), random_motions(50)):
        screw, parts = _paths(start, end, points)
        assert np.allclose(screw[[0, -1]], parts[[0, -1]], atol=1e-12)
        assert np.abs(screw - parts).max() > 1e-3
    for start in random_motions(100):
        origin = start.transform_points(np.zeros(3))  # the body's origin at the start
        angle, slide = RNG.uniform(0.1, 3.0), RNG.normal()
        through_body = _screw_through(origin, RNG.normal(size=3), angle, slide) * start
        shifted = DualQuaternion.from_translation(RNG.normal(size=3)) * start
        for end in (through_body, shifted):
            screw, parts = _paths(start, end, points)
            assert np.allclose(screw, parts, atol=1e-12)
        through_world = _screw_through(np.zeros(3), RNG.normal(size=3), angle, slide) * start
        screw, parts = _paths(start, through_world, points)
        assert np.abs(screw - parts).max() > 1e-5
    for _ in range(20):  # from rest
        axis = RNG.normal(size=3)
        end = _screw_through(np.zeros(3), axis, RNG.uniform(0.1, 3.0), RNG.normal())
        screw, parts = _paths(DualQuaternion.identity(), end, points)
        assert np.allclose(screw, parts, atol=1e-12)


def test_a_vertex_as_far_from_two_joints_bones_follows_each_by_half_if_the_others_are_cut():
    """ "A vertex equally far from the bones of two joints, and so much farther from the
    others that their weights fall under that 1%, follows each by half: the elbow's and the
    wrist's rings are blended 50/50 (the next joint's weight there is under 0.05% before it
    is dropped)": swept over points in the planes through the elbow and the wrist across the
    arm (as far from the bones on both sides), at distances from 1 mm to 40 cm; the farther
    ones keep a third joint (e.g. (0.55, 0, 1.55): 0.483, 0.483, 0.034)."""
    skeleton = ARM.skeleton
    around = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    rho = np.geomspace(1e-3, 0.4, 40)[:, None]
    for x in (0.3, 0.55):
        y, z = rho * np.cos(around), 1.4 + rho * np.sin(around)
        points = np.stack([np.full_like(y, x), y, z], axis=-1).reshape(-1, 3)
        _, before = falloff_weights(skeleton, points, cutoff=0.0)
        _, after = falloff_weights(skeleton, points)
        others_cut = np.sort(before, axis=1)[:, -3] < 0.01
        assert np.allclose(np.sort(before, axis=1)[:, -1], np.sort(before, axis=1)[:, -2])
        is_half = np.all(np.isclose(np.sort(after, axis=1)[:, -2:], 0.5), axis=1)
        assert np.array_equal(is_half, others_cut) and 0 < others_cut.sum() < len(points)
    _, before = falloff_weights(skeleton, ARM.vertices, cutoff=0.0)
    for ring in (30, 60):
        assert np.sort(before[ARM.rings[ring]], axis=1)[:, -3].max() < 0.0005
    _, weights = falloff_weights(skeleton, [[0.55, 0, 1.55]])
    assert np.allclose(weights, [[0.483, 0.483, 0.034, 0]], atol=5e-4)


def test_the_twist_is_outside_the_wrists_joint():
    """ "This twist about the forearm's own axis is the forearm's turn, pronation, which
    chapter 07's wrist — a universal joint, ZY, no turn about x — does not have: arm_pose
    puts it into the wrist's rotation directly, outside that joint's limits." """
    wrist = ARM.skeleton.joints[ARM.skeleton.index("wrist")]
    assert wrist.axes == "ZY"
    for twist in (20.0, 90.0, 180.0):
        pose = arm_pose(twist, 0, degrees=True)[2]
        assert not np.allclose(wrist.limit(pose).to_matrix(), pose.to_matrix(), atol=1e-6)


def test_the_humanoids_vertices_have_four_influences_but_the_tube_end_centres():
    """ "only the 40 centres of the tubes' ends lie on a bone and have fewer: 32 sit at a
    joint, on the bones of two joints, and follow those two by half; 8, at the hips and at the
    free ends of the head, hands and toes, follow one joint alone" """
    body = humanoid_mesh(rings=32, segments=16)
    skeleton = body.skeleton
    bones, weights = falloff_weights(skeleton, body.vertices, cutoff=0.0)
    _, joints = skeleton.forward_kinematics(skeleton.rest_pose())
    segments, _ = bone_segments(skeleton, joints)
    on_bone = segment_distances(body.vertices, segments).min(axis=1) < 1e-12
    count = (weights > 0).sum(axis=1)
    assert np.array_equal(on_bone, count < 4) and on_bone.sum() == 40
    at_joint = np.linalg.norm(body.vertices[:, None] - joints, axis=-1).min(axis=1) < 1e-12
    assert np.all(at_joint[on_bone])  # the tubes' ends: every bone's ends are joints
    assert np.all(weights[count == 2][:, :2] == 0.5) and np.sum(count == 2) == 32
    alone = {skeleton.names[b] for b in bones[count == 1, 0]}
    ends = {skeleton.names[skeleton.parents[j]] for j in range(len(skeleton))
            if not skeleton.children(j)}
    assert np.sum(count == 1) == 8 and alone == ends | {"hips"}


def test_the_lbs_cross_section_shrinks_with_the_twist_to_nothing_at_180(twisted):
    """ "As the wrist twists from 0° towards 180°, the narrowest cross-section of the forearm
    shrinks" ... "to nothing at 180°\""""
    section = twisted["lbs"]["section"]
    assert np.all(np.diff(section) < 0)
    assert np.all(section[:-1] > 0) and section[-1] < 1e-12


def test_the_wrist_ring_shrinks_by_cos_squared_and_the_elbow_ring_by_cos():
    """ "The ring shrinks by cos(θ/2), its area by cos²(θ/2)" (twist) and "only its extent
    across the bend shrinks by cos(θ/2)" (bend)."""
    rest = ring_areas(ARM.vertices, ARM.rings)
    wrist = ring_areas(ARM.lbs(arm_pose(TWISTS, 0, degrees=True)), ARM.rings)[:, 60] / rest[60]
    assert np.allclose(wrist, np.cos(np.radians(TWISTS) / 2) ** 2, atol=1e-12)
    elbow = ring_areas(ARM.lbs(arm_pose(0, BENDS, degrees=True)), ARM.rings)[:, 30] / rest[30]
    assert np.allclose(elbow, np.cos(np.radians(BENDS) / 2), atol=1e-12)


def test_lbs_loses_volume_bent_or_twisted(twisted, bent):
    """ "The elbow **pinches**, and the arm loses volume, bent or twisted\""""
    for measures in (twisted, bent):
        kept = measures["lbs"]["volume"]
        assert np.all(np.diff(kept) < 0) and np.all(kept[1:] < 1)


def test_dqs_keeps_every_cross_section_and_the_volume_under_a_twist(twisted):
    """ "The twist that collapsed LBS leaves DQS's cross-sections whole — every ring just
    turns — and keeps the volume to within 0.2%.\""""
    assert np.all(twisted["dqs"]["section"] > 1 - 1e-9)
    assert np.all(twisted["dqs"]["volume"] > 0.998)
    rest = ARM.vertices[ARM.rings]
    for skinned in ARM.dqs(arm_pose(TWISTS[::6], 0, degrees=True)):
        ring = skinned[ARM.rings]
        # a rigid move of each ring: every distance between its vertices is kept
        for k in range(1, 12):
            kept = np.linalg.norm(ring - np.roll(ring, k, axis=1), axis=-1)
            assert np.allclose(kept, np.linalg.norm(rest - np.roll(rest, k, axis=1), axis=-1))


def test_a_finer_tube_loses_less_volume():
    """ "That 0.2% is the triangles, not the method ... a finer tube loses less.\""""
    pose = arm_pose(180, 0, degrees=True)
    lost = []
    for rings, segments in ((15, 12), (30, 24), (60, 48), (120, 48)):
        mesh = arm_mesh(rings, segments)
        lost.append(1 - volume(mesh.dqs(pose), mesh.faces) / volume(mesh.vertices, mesh.faces))
    assert np.all(np.diff(lost) < 0) and lost[-1] < 2e-4


def test_under_a_bend_every_dqs_vertex_turns_about_the_elbow_axis():
    """ "Every joint motion near the elbow is then a turn about that same line, and DQS's blend
    of them is again a turn about it, by a blended angle": every vertex keeps its distance
    to the elbow's axis (the line through the elbow along y) and its y."""
    elbow = np.array([0.3, 0.0, 1.4])

    def off_axis(points):
        d = points - elbow
        return np.hypot(d[..., 0], d[..., 2])

    skinned = ARM.dqs(arm_pose(0, BENDS, degrees=True))
    assert np.allclose(off_axis(skinned), off_axis(ARM.vertices), atol=1e-12)
    assert np.allclose(skinned[..., 1], ARM.vertices[:, 1], atol=1e-12)


def test_dqs_bulges_more_the_more_the_elbow_bends_and_keeps_the_volume(bent):
    """ "the outside of the elbow **bulges**" (farther from the bones than in the bind pose,
    more with every degree) — "Neither is free: LBS loses volume, DQS puts it where no muscle
    is" (DQS keeps the volume within 0.2%, as under the twist)."""
    farthest = bent["dqs"]["farthest"]
    assert np.all(np.diff(farthest) > 0) and np.all(farthest[1:] > 1)
    assert np.all(farthest[1:] > bent["lbs"]["farthest"][1:])
    assert np.all(bent["dqs"]["volume"] > 0.998)


# ---- the checkers: answers a student might write, and the verdict each gets ---------------


def motion_to_dual(r, t):
    return np.r_[r, (0.5 * Quaternion(0, *t) * Quaternion(r)).array]


def translation_of(sigma):
    return 2 * (Quaternion(sigma[4:]) * Quaternion(sigma[:4]).conjugate()).vector


def blend_only_divided(a, b, w):
    """The sign rule and the division by |r|, without taking d's part along r out."""
    b = -b if a[:4] @ b[:4] < 0 else b
    blended = (1 - w) * a + w * b
    return blended / np.linalg.norm(blended[:4])


def blend_two(a, b, w, sign_of=slice(0, 4)):
    b = -b if a[sign_of] @ b[sign_of] < 0 else b
    blended = (1 - w) * a + w * b
    n = np.linalg.norm(blended[:4])
    r, d = blended[:4] / n, blended[4:] / n
    return np.r_[r, d - (r @ d) * r]


def _half_t_r_conjugate(r, t):
    return np.r_[r, (0.5 * Quaternion(0, *t) * Quaternion(r).conjugate()).array]


def _motion_in_float32(r, t):
    r, t = np.float32(r), np.float32(t)
    return np.r_[r, (0.5 * Quaternion(0, *t) * Quaternion(r)).array.astype(np.float32)]


def _two_d_r(sigma):
    return 2 * (Quaternion(sigma[4:]) * Quaternion(sigma[:4])).vector


def _signed_on(part):
    return lambda a, b, w: blend_two(a, b, w, sign_of=part)


def _library_blend(a, b, w):
    return DualQuaternion.blend(DualQuaternion(np.stack([a, b])), [1 - w, w]).array


ANSWERS = [
    Answer(ch11.check_motion_to_dual, "motion to dual", motion_to_dual, RIGHT),
    Answer(ch11.check_motion_to_dual, "without half",
        ch11._without_half,
        MISTAKE, 'the dual part is ½ t r:', own_hint=True),
    Answer(ch11.check_motion_to_dual, "body order",
        ch11._body_order,
        MISTAKE, "½ r t translates in the body's", own_hint=True),
    Answer(ch11.check_motion_to_dual, "translation only",
        ch11._translation_only,
        MISTAKE, '½ t alone is a pure translation:', own_hint=True),
    Answer(ch11.check_motion_to_dual, "conjugated",
        ch11._conjugated,
        MISTAKE, 'the dual part is ½ t r,', own_hint=True),
    Answer(ch11.check_translation_of, "translation of", translation_of, RIGHT),
    Answer(ch11.check_translation_of, "without two",
        ch11._without_two,
        MISTAKE, 'd r* is ½ t: the dual', own_hint=True),
    Answer(ch11.check_translation_of, "conjugate first",
        ch11._conjugate_first,
        MISTAKE, '2 r* d is the translation turned', own_hint=True),
    Answer(ch11.check_translation_of, "dual vector",
        ch11._dual_vector,
        MISTAKE, '2 d is t r, not t:', own_hint=True),
    Answer(ch11.check_translation_of, "times r",
        ch11._times_r,
        MISTAKE, '2 d r is t r r:', own_hint=True),
    Answer(ch11.check_blend_two, "blend two", blend_two, RIGHT),
    Answer(ch11.check_blend_two, "no sign rule",
        ch11._no_sign_rule,
        MISTAKE, 'b and −b are the same motion:', own_hint=True),
    Answer(ch11.check_blend_two, "real only",
        ch11._real_only,
        MISTAKE, 'divide the dual part by |r| too:', own_hint=True),
    Answer(ch11.check_blend_two, "unnormalised",
        ch11._unnormalised,
        MISTAKE, 'a blend of unit dual quaternions is', own_hint=True),
    Answer(ch11.check_blend_two, "all eight",
        ch11._all_eight,
        MISTAKE, 'the sign rule compares the rotations only,', own_hint=True),
    Answer(ch11.check_blend_two, "dual parts",
        ch11._dual_parts,
        MISTAKE, 'the sign rule compares the real parts', own_hint=True),
    Answer(ch11.check_motion_to_dual, "half t r conjugate",
        _half_t_r_conjugate,
        MISTAKE, "with r itself"),
    Answer(ch11.check_motion_to_dual, "motion in float32",
        _motion_in_float32,
        RIGHT, "all 3 test inputs"),
    Answer(ch11.check_motion_to_dual, "calls `DualQuaternion.from_rotation_translation`",
        lambda r, t: DualQuaternion.from_rotation_translation(r, t).array,
        MISTAKE, "calls `DualQuaternion.from_rotation_translation`"),
    Answer(ch11.check_translation_of, "two d r", _two_d_r, MISTAKE, "2 d r is t r r"),
    Answer(ch11.check_translation_of, "calls `DualQuaternion.to_rotation_translation`",
        lambda sigma: DualQuaternion(sigma).to_rotation_translation()[1],
        MISTAKE, "calls `DualQuaternion.to_rotation_translation`"),
    Answer(ch11.check_translation_of, "calls `DualQuaternion.transform_points`",
        lambda sigma: DualQuaternion(sigma).transform_points([0, 0, 0]),
        MISTAKE, "calls `DualQuaternion.transform_points`"),
    Answer(ch11.check_blend_two, "the dot of all 8 numbers",
        _signed_on(slice(0, 8)),
        MISTAKE, "the dot of all 8 numbers"),
    Answer(ch11.check_blend_two, "not the dual parts",
        _signed_on(slice(4, 8)),
        MISTAKE, "not the dual parts"),
    Answer(ch11.check_blend_two, "library blend",
        _library_blend,
        MISTAKE, "calls `DualQuaternion.blend`"),
    # compared by where it moves three points: −σ, and d left with a part along r, are right;
    # a near miss, an unnormalised blend and swapped weights are not
    Answer(ch11.check_blend_two, "the other sign", lambda *args: -blend_two(*args), RIGHT),
    Answer(ch11.check_blend_two, "only divided by |r|", blend_only_divided, RIGHT),
    Answer(ch11.check_blend_two, "off by 1e-12 in d",
        lambda *args: blend_two(*args) + np.r_[np.zeros(7), 1e-12], RIGHT),
    Answer(ch11.check_blend_two, "near miss",
        lambda *args: blend_two(*args) + np.r_[np.zeros(7), 1e-4], NEAR_MISS, "off by 0.0002"),
    Answer(ch11.check_blend_two, "twice the blend", lambda *args: 2 * blend_two(*args), MISTAKE),
    Answer(ch11.check_blend_two, "the weights swapped",
        lambda a, b, w: blend_two(b, a, w), MISTAKE),
    Answer(ch11.check_blend_two, "w for 1 − w", lambda a, b, w: blend_two(a, b, 1 - w), MISTAKE),
]


def test_the_blend_cases_need_the_sign_rule_and_the_dual_norm():
    """Each typical mistake fails on at least one case: some pair points away from the
    other, some blend is far from unit, and on some pair a sign rule read on the dual parts
    or on all 8 numbers (translations of metres) disagrees with the one on r."""
    cases = ch11._BLENDS
    assert any(a[:4] @ b[:4] < 0 for a, b, _ in cases)
    assert any(np.linalg.norm((1 - w) * a[:4] + w * b[:4]) < 0.99 for a, b, w in cases)
    assert any(a[:4] @ b[:4] > 0 > a[4:] @ b[4:] and a @ b > 0 for a, b, _ in cases)
    assert any(a[:4] @ b[:4] > 0 > a @ b for a, b, _ in cases)


def test_the_sign_rule_on_all_8_numbers_fails_on_the_readers_pair():
    """a = 10° about z with t = (3, 0, 0) m, b = 20° with t = (−3, 0, 0) m, w = ½: r_a · r_b
    = 0.996 but the 8-number dot is −1.25, so b is flipped: a 165° turn with t = (0, −68.7,
    0) m instead of the blend's 15° with t = (0, 0.131, 0) m."""
    a, b, w = ch11._BLENDS[-1]
    assert np.isclose(a[:4] @ b[:4], 0.996, atol=5e-4) and np.isclose(a @ b, -1.25, atol=5e-3)
    for blend, degrees, shift in ((_signed_on(slice(0, 8)), 165, -68.7), (blend_two, 15, 0.131)):
        rotation, t = DualQuaternion(blend(a, b, w)).to_rotation_translation()
        assert np.isclose(np.degrees(2 * np.arccos(abs(rotation.w))), degrees)
        assert np.allclose(t, [0, shift, 0], atol=5e-4 * abs(shift))


@pytest.mark.parametrize(
    "checker", [ch11.check_motion_to_dual, ch11.check_translation_of, ch11.check_blend_two]
)
def test_every_diagnosis_of_a_checker_is_the_hint_of_one_of_its_rows(checker):
    """Each typical mistake gets its own explanation: the first case it fails on tells it
    from the others (the blend's diagnoses are wrapped, and keep the names)."""
    explanations = {text for _, text in recorded(checker)["diagnoses"]}
    rows = [a.answer for a in ANSWERS if a.checker is checker and a.own_hint]
    assert {checker(answer).hint for answer in rows} == explanations


# ---- the explorer presets (qanim.figures.ch11) ---------------------------------------------------


MESH = arm_mesh(rings_per_bone=8, segments=12)


def test_the_screw_view_moves_the_block_axis_and_path():
    view = ScrewView(title="test", path_points=16)
    try:
        before = view.scene.image()
        motion = example_motion()
        screw = motion.to_screw()
        line = screw.point + np.outer([-2.0, 2.0], screw.axis)
        path = (motion ** np.linspace(0, 1, 16)).transform_points([0.3, 0.2, 0.1])
        view.show(motion, line, path)
        assert not np.array_equal(view.scene.image(), before)
        with pytest.raises(ValueError, match="expected 1 to 16 points"):
            view.show(motion, line, np.zeros((17, 3)))
        explorer = screw_explorer(lambda **values: None, view)
        assert set(explorer.controls) == {"turn", "tilt", "tx", "ty", "tz"}
    finally:
        view.scene.close()


def test_the_skinned_arms_show_each_method_in_its_own_scene():
    arms = SkinnedArms(MESH, window_size=(200, 160))
    try:
        pose = arm_pose(180, 60, degrees=True)
        joints = MESH.skeleton.forward_kinematics(pose)[1]
        before = {name: scene.image() for name, scene in arms.scenes.items()}
        points, normals = MESH.lbs(pose, normals=True)
        arms.show("lbs", points, normals, joints)
        assert not np.array_equal(arms.scenes["lbs"].image(), before["lbs"])
        assert np.array_equal(arms.scenes["dqs"].image(), before["dqs"])
        with pytest.raises(ValueError, match="method must be one of lbs, dqs"):
            arms.show("slerp", points, normals, joints)
        with pytest.raises(ValueError, match="expected points and normals of shape"):
            arms.show("dqs", points[:-1], normals[:-1], joints)
        explorer = skinning_explorer(lambda **values: None, arms)
        assert set(explorer.controls) == {"twist", "bend"}
        assert set(explorer.views) == {"lbs", "dqs", "numbers"}
    finally:
        for scene in arms.scenes.values():
            scene.close()
