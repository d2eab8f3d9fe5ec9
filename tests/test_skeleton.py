"""The skeleton hierarchy and forward kinematics."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from qanim import Quaternion
from qanim.skeleton import Skeleton
from tests.fuzzing import ANY_SHAPE, FLOATS, ODD, arrays_of, attempt

ARM = Skeleton(
    ["shoulder", "elbow", "wrist", "hand"],
    [-1, 0, 1, 2],
    [[0, 0, 0], [0.3, 0, 0], [0.25, 0, 0], [0.1, 0, 0]],
)


def test_hierarchy_queries_and_printout():
    assert ARM.children("elbow") == [2] and ARM.chain("hand") == [0, 1, 2, 3]
    assert ARM.depth("wrist") == 2 and len(ARM) == 4
    assert str(ARM).splitlines()[2] == "    wrist  (0.25, 0, 0)  ball"


def test_forward_kinematics_of_a_bent_arm():
    """Shoulder turned 90° about z, elbow bent 90° about z: the forearm points back along −x."""
    quarter = Quaternion.from_axis_angle([0, 0, 1], np.pi / 2)
    local = Quaternion(np.array([quarter.array, quarter.array, [1, 0, 0, 0], [1, 0, 0, 0]]))
    rotations, positions = ARM.forward_kinematics(local)
    assert_allclose(
        positions, [[0, 0, 0], [0, 0.3, 0], [-0.25, 0.3, 0], [-0.35, 0.3, 0]], atol=1e-15
    )
    assert_allclose(rotations[3].angle(), np.pi)
    sensor = ARM.sensor_position("wrist", [0.05, 0.02, 0], local)
    assert_allclose(sensor, [-0.3, 0.28, 0], atol=1e-15)  # a point on the hand, turned by 180°


def test_forward_kinematics_is_vectorised_over_frames():
    local = Quaternion.random((5, 2, 4), rng=0)
    rotations, positions = ARM.forward_kinematics(local)
    assert rotations.shape == (5, 2, 4) and positions.shape == (5, 2, 4, 3)
    one = ARM.forward_kinematics(local[3, 1])[1]
    assert_allclose(positions[3, 1], one, atol=1e-15)
    bones = np.linalg.norm(np.diff(positions, axis=-2), axis=-1)  # rotations keep bone lengths
    assert_allclose(bones, np.broadcast_to([0.3, 0.25, 0.1], bones.shape))


@pytest.mark.parametrize(
    "build, message",
    [
        (lambda: Skeleton(["a", "a"], [-1, 0], np.zeros((2, 3))), "unique"),
        (lambda: Skeleton(["a", "b"], [-1, -1], np.zeros((2, 3))), "only root"),
        (lambda: Skeleton(["a", "b", "c"], [-1, 2, 0], np.zeros((3, 3))), "before its children"),
        (lambda: Skeleton(["a", "b"], [-1, 0], np.zeros((3, 3))), "expected 2 parents"),
        (lambda: ARM.forward_kinematics(Quaternion.identity(3)), r"shape \(\.\.\., 4\)"),
        (lambda: ARM.index("knee"), "no joint named 'knee'"),
    ],
)
def test_bad_input(build, message):
    with pytest.raises(ValueError, match=message):
        build()


def test_built_in_characters_and_pose_helpers():
    from qanim import characters
    from qanim.joints import Joint

    arm, body = characters.arm(), characters.humanoid()
    assert [j.dof for j in arm.joints] == [3, 1, 2, 0]
    assert len(body) == 21 and body.names[0] == "hips"
    rest = body.forward_kinematics(body.rest_pose())[1]
    assert (
        rest[body.index("head"), 2] > rest[body.index("hips"), 2] > rest[body.index("left_toe"), 2]
    )
    assert rest[body.index("left_hand"), 1] > 0 > rest[body.index("right_hand"), 1]
    tree = Skeleton.from_tree(
        {"name": "a", "children": [{"name": "b", "offset": (1, 0, 0), "joint": Joint.fixed()}]}
    )
    assert tree.parents.tolist() == [-1, 0] and tree.joints[1].kind == "fixed"


# ---- from_tree ---------------------------------------------------------------------------------


def test_from_tree_refuses_a_cycle_without_hanging():
    """A dict that contains itself: memory grew by ~80 MB/s before."""
    node = {"name": "spine", "children": []}
    node["children"].append(node)
    with pytest.raises(ValueError, match=r"node 'spine' .* reached twice: a cycle"):
        Skeleton.from_tree(node)
    hips = {"name": "hips", "children": [{"name": "spine", "children": []}]}
    hips["children"][0]["children"].append(hips)  # a longer loop
    with pytest.raises(ValueError, match="node 'hips' \\(child 0 of 'spine'\\) is reached twice"):
        Skeleton.from_tree(hips)
    leg = {"name": "leg"}
    with pytest.raises(ValueError, match=r"'leg'.*shared by two parents"):
        Skeleton.from_tree({"name": "hips", "children": [leg, leg]})


@pytest.mark.parametrize(
    "tree, error, message",
    [
        ({"offset": (0, 0, 0)}, ValueError, 'the root node: expected a non-empty str under "name"'),
        ({"name": "a", "children": [{"joint": None}]}, ValueError, "child 0 of 'a': expected a"),
        ({"name": ""}, ValueError, "non-empty str"),
        ({"name": 3}, ValueError, "non-empty str"),
        ({"name": "a", "childs": []}, ValueError, "node 'a': unknown key 'childs'; the allowed"),
        ({"name": "a", "Offset": (1, 0, 0)}, ValueError, "name, offset, joint, children"),
        ({"name": "a", "children": [{"name": "b", "offset": (1, 2)}]}, ValueError, "node 'b'"),
        ({"name": "a", "offset": "far"}, ValueError, "'a' offset must be real numbers"),
        ({"name": "a", "offset": (0, np.nan, 0)}, ValueError, "'a' offset must be finite"),
        ({"name": "a", "children": {"name": "b"}}, TypeError, "node 'a': expected a list"),
        ({"name": "a", "children": ["b"]}, TypeError, "child 0 of 'a': expected a dict"),
        ({"name": "a", "joint": "hinge"}, TypeError, "Joint for 'a'"),
        ("hips", TypeError, "expected a dict"),
        ({"name": "a", "children": [{"name": "a"}]}, ValueError, "unique"),
    ],
)
def test_from_tree_names_the_bad_node(tree, error, message):
    with pytest.raises(error, match=message):
        Skeleton.from_tree(tree)


def test_from_tree_of_any_depth():
    tree = leaf = {"name": "j0"}
    for k in range(1, 3000):
        leaf["children"] = [{"name": f"j{k}", "offset": (0, 1, 0)}]
        leaf = leaf["children"][0]
    skeleton = Skeleton.from_tree(tree)
    assert len(skeleton) == 3000 and skeleton.parents[-1] == 2998


# ---- bad rotations -----------------------------------------------------------------------------


def test_forward_kinematics_names_a_zero_or_nan_rotation():
    local = ARM.rest_pose().array.copy()
    local[2] = 0
    with pytest.raises(
        ValueError, match=r"joint 'wrist' is \[0\.0, 0\.0, 0\.0, 0\.0\]: expected a non-zero"
    ):
        ARM.forward_kinematics(Quaternion(local))
    batch = ARM.rest_pose((3, 2)).array.copy()
    batch[2, 1, 1, 3] = np.nan
    with pytest.raises(ValueError, match=r"joint 'elbow' in frame \(2, 1\)"):
        ARM.forward_kinematics(batch)
    frames = ARM.rest_pose(5).array.copy()
    frames[4, 0] = [np.inf, 0, 0, 0]
    with pytest.raises(ValueError, match="joint 'shoulder' in frame 4 "):
        ARM.sensor_position("hand", [0, 0, 0], frames)
    with pytest.raises(ValueError, match="joint 'hand' is"):
        ARM.pose({"hand": Quaternion(0, 0, 0, 0)})
    with pytest.raises(ValueError, match=r"joint 'elbow' is \[1\.0, nan, 0\.0, 0\.0\]"):
        ARM.pose({"elbow": [1, np.nan, 0, 0]})
    with pytest.raises(ValueError, match="joint 'elbow' in frame 0"):
        ARM.unit_rotations(np.stack([local[[0, 2, 1, 3]]]))  # the zero row moved to the elbow


def test_non_unit_rotations_are_normalised():
    """As documented: q stands for the rotation of q / |q|, for any positive scale."""
    local = Quaternion.random((6, 4), rng=1)
    scales = np.array([1e-300, 1e-150, 0.5, 3.0, 1e150, 1e300])[:, None, None]
    rotations, positions = ARM.forward_kinematics(local.array * scales)
    unit_rotations, unit_positions = ARM.forward_kinematics(local)
    assert_allclose(positions, unit_positions, atol=1e-15)
    assert_allclose(rotations.norm(), 1, atol=1e-15)
    assert_allclose(np.abs(rotations.dot(unit_rotations)), 1, atol=1e-15)


def test_forward_kinematics_leaves_the_callers_array_alone():
    local = 2.0 * Quaternion.random((2, len(ARM)), rng=5).array  # non-unit: FK normalises
    before = local.copy()
    ARM.forward_kinematics(local)
    np.testing.assert_array_equal(local, before)  # not normalised in place
    assert local.flags.writeable  # and not frozen by the Quaternion it was wrapped in


def test_unit_rotations_check_the_joint_count():
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 4\) \(one per joint\), got \(3,\)"):
        ARM.unit_rotations(Quaternion.identity(3))
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 4\)"):
        ARM.unit_rotations(Quaternion.identity((2, 5)))


@pytest.mark.parametrize("scale", [2.0**-1070, 2.0**-600, 2.0**600, 2.0**1023])  # exact inputs
def test_unit_rotations_normalise_tiny_and_huge_quaternions(scale):
    # Components near 1e308 have a length above the largest float: q / |q| is found anyway.
    direction = np.array([1.0, -1.0, 0.5, 0.25])
    unit = ARM.unit_rotations(np.tile(direction * scale, (len(ARM), 1))).array
    assert_allclose(unit, np.tile(direction / np.sqrt(2.3125), (len(ARM), 1)), rtol=1e-15)


def test_translations_that_do_not_fit_are_named():
    with pytest.raises(ValueError, match=r"broadcast to \(2, 4, 3\).*got shape \(3, 4, 3\)"):
        ARM.forward_kinematics(ARM.rest_pose(2), np.zeros((3, 4, 3)))


@pytest.mark.parametrize(
    "build, error",
    [
        (lambda: Skeleton(["a", "b"], [-1, 0.5], np.zeros((2, 3))), "integer parent"),
        (lambda: Skeleton(["a", "b"], [-1, "0"], np.zeros((2, 3))), "integer parent"),
        (lambda: Skeleton(["a", "b"], np.zeros(0, complex), np.zeros((2, 3))), "integer parent"),
        (lambda: Skeleton("ab", [-1, 0], np.zeros((2, 3))), "list of non-empty joint names"),
        (lambda: Skeleton(["a", None], [-1, 0], np.zeros((2, 3))), "list of non-empty"),
        (lambda: Skeleton(["a", ""], [-1, 0], np.zeros((2, 3))), "list of non-empty"),
        (lambda: Skeleton([], [], np.zeros((0, 3))), "at least one joint"),
        (lambda: Skeleton(["a"], [-1], [[0, 0, np.inf]]), "offsets must be finite"),
    ],
)
def test_bad_skeletons(build, error):
    with pytest.raises(ValueError, match=error):
        build()


def test_rest_pose_takes_an_int_or_a_shape():
    assert ARM.rest_pose(3).shape == (3, 4) and ARM.rest_pose((2, 3)).shape == (2, 3, 4)
    with pytest.raises(TypeError, match="dict"):
        ARM.pose([("elbow", Quaternion.identity())])


# ---- fuzz: random shapes, dtypes and values --------------------------------------------------

ROTATIONS = st.one_of(  # mostly (..., 4 joints, 4) to get past the shape check
    arrays_of(st.tuples(st.integers(0, 3)).map(lambda f: (*f, 4, 4))),
    arrays_of(st.just((4, 4))),
    arrays_of(ANY_SHAPE),
    ODD,
    FLOATS,
)
TRANSLATIONS = st.one_of(st.none(), arrays_of(st.sampled_from([(4, 3), (1, 4, 3), (3,)])), ODD)


def reference_positions(local: np.ndarray, t: np.ndarray) -> np.ndarray:
    """FK of ARM by scipy, one joint after another (quaternions scaled, then normalised)."""
    rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    q = local / np.abs(local).max(axis=-1, keepdims=True)
    world, positions = [], []
    for j, parent in enumerate(ARM.parents):
        r = rotation.from_quat(np.roll(q[..., j, :].reshape(-1, 4), -1, axis=-1))
        tj = t[..., j, :].reshape(-1, 3)
        if parent < 0:
            world.append(r)
            positions.append(tj)
        else:
            positions.append(positions[parent] + world[parent].apply(tj))
            world.append(world[parent] * r)
    return np.stack(positions, axis=1).reshape(t.shape)


@settings(max_examples=400, deadline=None)
@given(ROTATIONS, TRANSLATIONS)
def test_fuzz_forward_kinematics(local, translations):
    result = attempt(ARM.forward_kinematics, local, translations)
    if result is None:
        return
    rotations, positions = result
    assert_allclose(rotations.norm(), 1, atol=1e-14)
    raw = np.asarray(local, dtype=float)
    t = np.broadcast_to(ARM.offsets if translations is None else translations, positions.shape)
    expected = reference_positions(raw, t.copy())  # a copy: scipy refuses a read-only buffer
    scale = 1 + np.abs(expected).max(initial=0.0)  # initial: no frames at all
    assert_allclose(positions, expected, rtol=1e-12, atol=1e-12 * scale)


@settings(max_examples=300, deadline=None)
@given(ROTATIONS, st.one_of(ODD, FLOATS, st.sampled_from(["elbow", "knee", 2, 7, -1, 1.0])))
def test_fuzz_unit_rotations_queries_and_sensors(local, joint):
    unit = attempt(ARM.unit_rotations, local)
    if unit is not None:
        assert_allclose(unit.norm(), 1, atol=1e-12)
    queries = attempt(lambda: (ARM.index(joint), ARM.chain(joint), ARM.depth(joint)))
    if queries is not None:
        j, chain, depth = queries
        assert ARM.names[j] == joint or j == joint
        assert chain[-1] == j and depth == len(chain) - 1
        assert all(ARM.parents[c] == j for c in ARM.children(joint))
    attempt(  # a finite point or a documented error
        lambda: ARM.sensor_position(
            joint, local if np.ndim(local) == 1 else [0, 0, 0.1], ARM.rest_pose()
        )
    )


@settings(max_examples=300, deadline=None)
@given(st.one_of(ODD, FLOATS, arrays_of(ANY_SHAPE), st.lists(st.one_of(ODD, FLOATS), max_size=4)))
def test_fuzz_constructors(value):
    """Every argument of Skeleton(...), from_tree, pose and rest_pose given nonsense."""
    for build in (
        lambda: Skeleton(value, [-1, 0], np.zeros((2, 3))),
        lambda: Skeleton(["a", "b"], value, np.zeros((2, 3))),
        lambda: Skeleton(["a", "b"], [-1, 0], value),
        lambda: Skeleton(["a"], [-1], [[0, 0, 0]], value),
        lambda: Skeleton.from_tree(value),
        lambda: Skeleton.from_tree({"name": "a", "offset": value}),
        lambda: Skeleton.from_tree({"name": "a", "children": value}),
        lambda: Skeleton.from_tree({"name": "a", "joint": value}),
        lambda: Skeleton.from_tree({"name": value}),
        lambda: ARM.pose({"elbow": value}),
        lambda: ARM.pose(value),
        lambda: ARM.rest_pose(value),
    ):
        result = attempt(build)
        if isinstance(result, Skeleton):
            assert np.isfinite(result.offsets).all() and len(result.joints) == len(result)
            assert all(isinstance(n, str) and n for n in result.names)
        elif result is not None:
            assert_allclose(result.norm(), 1, atol=1e-14)
