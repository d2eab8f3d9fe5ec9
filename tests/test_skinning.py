"""Skinning: linear blend and dual-quaternion skinning against per-vertex formulations,
rigid and one-bone cases, frames, normals, weights, meshes and bad input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from qanim import Quaternion
from qanim.dualquat import DualQuaternion
from qanim.skinning import (
    SkinnedMesh,
    arm_mesh,
    arm_pose,
    bone_segments,
    falloff_weights,
    humanoid_mesh,
    ring_areas,
    segment_distances,
    tube,
    vertex_normals,
    volume,
)
from tests.hostile import anything, attempt

ARM = arm_mesh()
BODY = humanoid_mesh()


def random_weights(mesh: SkinnedMesh, seed: int, k: int = 4) -> SkinnedMesh:
    """The same mesh with ``k`` random bones and weights per vertex."""
    rng = np.random.default_rng(seed)
    joints = len(mesh.skeleton)
    bones = np.stack([rng.choice(joints, k, replace=False) for _ in mesh.vertices])
    weights = rng.random(bones.shape) + 0.05
    weights /= weights.sum(axis=1, keepdims=True)
    return SkinnedMesh(mesh.skeleton, mesh.vertices, mesh.faces, bones, weights)


MIXED = random_weights(BODY, 0)


def lbs_by_vertex(mesh: SkinnedMesh, pose: Quaternion) -> np.ndarray:
    """Textbook LBS: each influence's matrix applied to the vertex, weighted, summed."""
    matrices = mesh.bone_motions(pose).to_matrix()
    out = np.zeros_like(mesh.vertices)
    for k in range(mesh.bones.shape[1]):
        m = matrices[mesh.bones[:, k]]
        out += mesh.weights[:, k, None] * (
            np.einsum("vij,vj->vi", m[:, :3, :3], mesh.vertices) + m[:, :3, 3]
        )
    return out


def dqs_by_vertex(mesh: SkinnedMesh, pose: Quaternion) -> np.ndarray:
    """DQS with :meth:`DualQuaternion.blend`, the heaviest bone first (the pivot)."""
    sigma = mesh.bone_motions(pose).array[mesh.bones]  # (V, K, 8)
    order = np.argsort(-mesh.weights, axis=1, kind="stable")
    sigma = np.take_along_axis(sigma, order[..., None], axis=1)
    weights = np.take_along_axis(mesh.weights, order, axis=1)
    return DualQuaternion.blend(DualQuaternion(sigma), weights).transform_points(mesh.vertices)


poses = st.integers(0, 2**32 - 1).map(lambda seed: Quaternion.random(21, rng=seed))


@settings(max_examples=20, deadline=None)
@given(poses)
def test_both_methods_match_their_per_vertex_formulas(pose):
    assert np.allclose(MIXED.lbs(pose), lbs_by_vertex(MIXED, pose), atol=1e-12)
    assert np.allclose(MIXED.dqs(pose), dqs_by_vertex(MIXED, pose), atol=1e-12)


@settings(max_examples=20, deadline=None)
@given(poses, st.integers(0, 20))
def test_one_bone_moves_its_vertices_rigidly_in_both_methods(pose, joint):
    n = len(BODY.vertices)
    bones = np.full((n, 1), joint)
    rigid = SkinnedMesh(BODY.skeleton, BODY.vertices, BODY.faces, bones, np.ones((n, 1)))
    expected = rigid.bone_motions(pose)[joint].transform_points(BODY.vertices)
    assert np.allclose(rigid.lbs(pose), expected, atol=1e-12)
    assert np.allclose(rigid.dqs(pose), expected, atol=1e-12)


@settings(max_examples=20, deadline=None)
@given(poses)
def test_a_motion_of_the_whole_figure_moves_every_vertex_rigidly(pose):
    """Only the root turns (and the figure moves): every joint's motion is the same."""
    root = Quaternion(pose.array[0])
    local = BODY.skeleton.rest_pose().array.copy()
    local[0] = root.array
    shift = BODY.skeleton.offsets.copy()
    shift[0] += [0.3, -0.2, 0.1]
    expected = MIXED.bone_motions(local, shift)[0].transform_points(MIXED.vertices)
    assert np.allclose(MIXED.lbs(local, shift), expected, atol=1e-12)
    assert np.allclose(MIXED.dqs(local, shift), expected, atol=1e-12)


def test_the_bind_pose_leaves_the_mesh_where_it_was():
    for mesh in (ARM, BODY, MIXED):
        rest = mesh.skeleton.rest_pose()
        assert np.allclose(mesh.lbs(rest), mesh.vertices, atol=1e-12)
        assert np.allclose(mesh.dqs(rest), mesh.vertices, atol=1e-12)


def test_a_bind_pose_other_than_the_rest_pose():
    bind = arm_pose(0, 40, degrees=True)
    posed = ARM.lbs(bind)
    rebound = SkinnedMesh(ARM.skeleton, posed, ARM.faces, ARM.bones, ARM.weights, bind_pose=bind)
    assert np.allclose(rebound.dqs(bind), posed, atol=1e-12)
    assert np.allclose(rebound.dqs(ARM.skeleton.rest_pose())[:100], ARM.vertices[:100], atol=1e-12)


def test_frames_are_skinned_in_one_call_like_one_by_one():
    frames = Quaternion.random((2, 3, 21), rng=4)
    for method in (MIXED.lbs, MIXED.dqs):
        together = method(frames)
        assert together.shape == (2, 3, len(MIXED.vertices), 3)
        for i in range(2):
            for j in range(3):
                assert np.allclose(together[i, j], method(frames[i, j]), atol=1e-12)
        points, normals = method(frames, normals=True)
        assert normals.shape == points.shape
        assert np.allclose(np.linalg.norm(normals, axis=-1), 1.0)


@settings(max_examples=10, deadline=None)
@given(poses)
def test_normals_turn_with_the_skin(pose):
    for method in ("lbs", "dqs"):
        _, normals = getattr(MIXED, method)(pose, normals=True)
        assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)
    # one bone: both normals are the bone's rotation of the bind normals
    n = len(BODY.vertices)
    rigid = SkinnedMesh(
        BODY.skeleton, BODY.vertices, BODY.faces, np.full((n, 1), 3), np.ones((n, 1))
    )
    turned = rigid.bone_motions(pose)[3].real.rotate(BODY.normals)
    for method in ("lbs", "dqs"):
        assert np.allclose(getattr(rigid, method)(pose, normals=True)[1], turned, atol=1e-12)


def test_lbs_normals_are_perpendicular_to_what_the_blended_matrix_does_to_tangents():
    """For the blended matrix A, (cof A n) · (A e) = det A (n · e) = 0 for every e ⟂ n; the
    surface itself also bends by the weights' change along it, so the normals recomputed
    from the skinned triangles agree only nearly."""
    pose = arm_pose(120, 90, degrees=True)
    points, normals = ARM.lbs(pose, normals=True)
    m = np.einsum("vk,vkij->vij", ARM.weights, ARM.bone_motions(pose).to_matrix()[ARM.bones])
    tangents = np.cross(ARM.normals, np.random.default_rng(3).normal(size=ARM.normals.shape))
    moved = np.einsum("vij,vj->vi", m[:, :3, :3], tangents)
    assert np.abs(np.einsum("vi,vi->v", normals, moved)).max() < 1e-12
    cosine = np.einsum("vi,vi->v", normals, vertex_normals(points, ARM.faces))
    assert np.median(cosine) > 0.99


def test_dqs_blends_are_unit_and_lbs_blends_are_not_rotations():
    pose = arm_pose(150, 100, degrees=True)
    motions = ARM.bone_motions(pose)
    blended = DualQuaternion.blend(DualQuaternion(motions.array[ARM.bones]), ARM.weights)
    assert np.all(blended.is_unit())
    m = np.einsum("vk,vkij->vij", ARM.weights, motions.to_matrix()[ARM.bones])[:, :3, :3]
    det = np.linalg.det(m)
    assert det.min() < 0.1 and np.isclose(det.max(), 1.0)  # the wrist ring: det cos²(75°)


# ---- weights ------------------------------------------------------------------------------------


def test_falloff_weights_are_normalised_and_at_most_four():
    for mesh in (ARM, BODY):
        assert mesh.bones.shape[1] == 4
        assert np.allclose(mesh.weights.sum(axis=1), 1.0) and np.all(mesh.weights >= 0)
        assert np.all(mesh.weights[mesh.weights > 0] >= 0.01 - 1e-12)


def test_falloff_weights_blend_the_joint_rings_half_and_half():
    for ring, pair in ((30, {0, 1}), (60, {1, 2})):
        vertices = ARM.rings[ring]
        used = ARM.weights[vertices] > 0
        assert all(set(ARM.bones[v][used[i]]) == pair for i, v in enumerate(vertices))
        assert np.allclose(np.sort(ARM.weights[vertices])[:, -2:], 0.5)


def test_falloff_weights_follow_the_nearest_bone_far_from_the_joints():
    middle = ARM.rings[15]  # mid upper arm
    assert np.all(ARM.bones[middle, np.argmax(ARM.weights[middle], axis=1)] == 0)
    assert np.all(ARM.weights[middle].max(axis=1) > 0.9)


def test_falloff_weights_without_a_cutoff_keep_every_influence_off_the_bones():
    """A vertex on a bone (the tubes' cap centres sit at joints) follows the bones it lies
    on alone, equally; every other vertex keeps four influences."""
    bones, weights = falloff_weights(BODY.skeleton, BODY.vertices, cutoff=0.0)
    _, rest = BODY.skeleton.forward_kinematics(BODY.skeleton.rest_pose())
    segments, owners = bone_segments(BODY.skeleton, rest)
    on_bone = segment_distances(BODY.vertices, segments).min(axis=1) == 0
    assert on_bone.sum() == 40 and np.allclose(weights.sum(axis=1), 1)
    assert np.all((weights[~on_bone] > 0).sum(axis=1) == 4)
    for v in np.flatnonzero(on_bone):
        used = weights[v] > 0
        touching = owners[segment_distances(BODY.vertices[v : v + 1], segments)[0] == 0]
        assert set(bones[v][used]) == set(touching)
        assert np.allclose(weights[v][used], 1 / used.sum())
    _, one = falloff_weights(BODY.skeleton, BODY.vertices, influences=1)
    assert np.all(one == 1.0)


@pytest.mark.parametrize(
    ("bones", "weights", "message"),
    [
        (np.zeros((5, 2), int), np.full((5, 2), 0.5), "one shape \\(V, K\\) with V = "),
        (None, np.ones((1, 1)), "give both bones and weights"),
        ("float", None, "integer bones"),
        ("five", None, "1 to 4 influences"),
        ("joint99", None, "joint indices 0 to 3"),
        ("negative", None, "weights must be ≥ 0"),
        ("sum", None, "must sum to 1, vertex 0's sum to 0.9"),
    ],
)
def test_bad_weights_are_refused_naming_what_was_expected(bones, weights, message):
    n = len(ARM.vertices)
    good_b, good_w = np.zeros((n, 2), int), np.full((n, 2), 0.5)
    if isinstance(bones, str):
        good_b, good_w = {
            "float": (good_b.astype(float), good_w),
            "five": (np.zeros((n, 5), int), np.full((n, 5), 0.2)),
            "joint99": (good_b + 99, good_w),
            "negative": (good_b, np.c_[np.full(n, -0.5), np.full(n, 1.5)]),
            "sum": (good_b, np.c_[np.full(n, 0.4), np.full(n, 0.5)]),
        }[bones]
        bones, weights = good_b, good_w
    with pytest.raises(ValueError, match=message):
        SkinnedMesh(ARM.skeleton, ARM.vertices, ARM.faces, bones, weights)


def test_bad_meshes_and_arguments_are_refused():
    with pytest.raises(TypeError, match=r"expected a qanim\.Skeleton"):
        SkinnedMesh("arm", ARM.vertices, ARM.faces)
    with pytest.raises(ValueError, match="vertices must have shape \\(V, 3\\)"):
        SkinnedMesh(ARM.skeleton, ARM.vertices[None], ARM.faces)
    with pytest.raises(ValueError, match="faces must index the 2186 vertices"):
        SkinnedMesh(ARM.skeleton, ARM.vertices, ARM.faces + 10_000)
    with pytest.raises(
        ValueError, match="faces must be integer vertex indices of shape \\(N, 3\\)"
    ):
        SkinnedMesh(ARM.skeleton, ARM.vertices, ARM.faces[:, :2])
    with pytest.raises(
        ValueError, match="motions must be a DualQuaternion of shape \\(\\.\\.\\., 4\\)"
    ):
        ARM.dqs_motions(DualQuaternion.identity(3))
    with pytest.raises(ValueError, match="expected local rotations of shape \\(\\.\\.\\., 4\\)"):
        ARM.lbs(Quaternion.identity(3))
    with pytest.raises(ValueError, match="influences must be an int from 1 to 4"):
        falloff_weights(ARM.skeleton, ARM.vertices, influences=5)
    with pytest.raises(ValueError, match="expected power > 0"):
        falloff_weights(ARM.skeleton, ARM.vertices, power=-1)
    with pytest.raises(ValueError, match="P positive radii"):
        tube([[0, 0, 0], [1, 0, 0]], [0.1])
    with pytest.raises(ValueError, match="segments must be an int ≥ 3"):
        tube([[0, 0, 0], [1, 0, 0]], [0.1, 0.1], segments=2)
    with pytest.raises(ValueError, match="must not repeat a point"):
        tube([[0, 0, 0], [0, 0, 0]], [0.1, 0.1])
    with pytest.raises(ValueError, match="twist must be finite"):
        arm_pose(np.nan, 0, degrees=True)
    with pytest.raises(ValueError):
        ARM.vertices[0, 0] = 1.0  # read-only: the cached columns stay in step


def test_a_motion_stored_with_either_sign_blends_alike():
    """The sign rule puts every real part on the pivot's side, so the blend's real part has
    r · r_pivot ≥ w_pivot > 0: it is never zero."""
    n = len(ARM.vertices)
    pair = np.c_[np.zeros(n, int), np.ones(n, int)]
    mesh = SkinnedMesh(ARM.skeleton, ARM.vertices, ARM.faces, pair, np.full((n, 2), 0.5))
    sigma = mesh.bone_motions(arm_pose(0, 70, degrees=True)).array.copy()
    sigma[1] = -sigma[0]  # joint 1 stored as the opposite of joint 0: the same motion
    expected = DualQuaternion(sigma[0]).transform_points(ARM.vertices)
    assert np.allclose(mesh.dqs_motions(DualQuaternion(sigma)), expected, atol=1e-12)


# ---- meshes -------------------------------------------------------------------------------------


def test_a_tube_is_closed_and_outward_and_its_volume_is_a_prism():
    path = np.c_[np.linspace(0, 1, 11), np.zeros(11), np.zeros(11)]
    t = tube(path, np.full(11, 0.2), segments=32)
    edges = np.sort(
        np.concatenate([t.faces[:, [0, 1]], t.faces[:, [1, 2]], t.faces[:, [2, 0]]]), axis=1
    )
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert np.all(counts == 2)  # every edge between two triangles: closed
    polygon = 0.5 * 32 * 0.2**2 * np.sin(2 * np.pi / 32)  # a ring's area
    assert np.isclose(volume(t.vertices, t.faces), polygon * 1.0)
    assert np.allclose(ring_areas(t.vertices, t.rings), polygon)
    normals = vertex_normals(t.vertices, t.faces)[t.rings[5]]
    outward = t.vertices[t.rings[5]] - path[5]
    assert np.all(np.einsum("vi,vi->v", normals, outward) > 0)


def test_the_arm_and_the_humanoid_meshes():
    assert ARM.rings.shape == (91, 24) and len(ARM.vertices) == 91 * 24 + 2
    assert np.allclose(ARM.vertices[ARM.rings[30], 0], 0.3) and np.allclose(
        ARM.vertices[ARM.rings[60], 0], 0.55
    )
    assert len(BODY.skeleton) == 21 and len(BODY.vertices) == 20 * (12 * 16 + 2)
    assert volume(BODY.vertices, BODY.faces) > 0


@settings(max_examples=200)
@given(anything(4), anything(3), anything())
def test_hostile_input_gets_a_clear_error_or_a_finite_result(rotations, points, other):
    """The public edge of skinning: only ValueError or TypeError, never NaN, inf or a numpy
    warning (``tests/hostile.py``)."""
    small = arm_mesh(rings_per_bone=3, segments=4)
    for call in (
        lambda: small.lbs(rotations),
        lambda: small.dqs(rotations, normals=True),
        lambda: small.lbs(small.skeleton.rest_pose(), points),
        lambda: small.dqs(small.skeleton.rest_pose(), other),
        lambda: arm_pose(other, 30, degrees=True),
        lambda: falloff_weights(small.skeleton, points),
        lambda: tube(points, other),
        lambda: SkinnedMesh(small.skeleton, points, small.faces),
        lambda: small.bone_distance_ratio(points, rotations),
    ):
        attempt(call)
