"""The skeleton hierarchy and forward kinematics, sensors, its bad-input table, hostile input."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from qanim import Quaternion, Skeleton
from tests.conftest import rotations
from tests.hostile import ANY_SHAPE, FLOATS, ODD, arrays_of, attempt

ARM = Skeleton(
    ["shoulder", "elbow", "wrist", "hand"],
    [-1, 0, 1, 2],
    [[0, 0, 0], [0.3, 0, 0], [0.25, 0, 0], [0.1, 0, 0]],
)
ROOTED = Skeleton(  # a root offset and offsets along every axis
    ["root", "shoulder", "elbow", "hand"],
    [-1, 0, 1, 2],
    [[0.5, -1.0, 2.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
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


def _tree(tree):
    return lambda: Skeleton.from_tree(tree)


def _skeleton(names, parents, offsets, joints=None):
    return lambda: Skeleton(names, parents, offsets, joints)


TWO = np.zeros((2, 3))
BAD = {  # id: (call, error, the message from its start)
    # constructor: names, parents, offsets, joints
    "names-str": (_skeleton("ab", [-1, 0], TWO), ValueError,
                  r"^expected a list of non-empty joint names"),
    "names-none": (_skeleton(["a", None], [-1, 0], TWO), ValueError,
                   "^expected a list of non-empty"),
    "names-empty": (_skeleton(["a", ""], [-1, 0], TWO), ValueError,
                    "^expected a list of non-empty"),
    "unique": (_skeleton(["a", "a"], [-1, 0], TWO), ValueError, r"^joint names must be unique$"),
    "empty": (_skeleton([], [], np.zeros((0, 3))), ValueError,
              r"^a skeleton needs at least one joint$"),
    "ragged-parents": (_skeleton(["a", "b"], [-1, [0]], TWO), ValueError,
                       r"^expected a list of integer parent indices, got \[-1, \[0\]\]$"),
    "parents-float": (_skeleton(["a", "b"], [-1, 0.5], TWO), ValueError, "integer parent"),
    "parents-str": (_skeleton(["a", "b"], [-1, "0"], TWO), ValueError, "integer parent"),
    "parents-complex": (_skeleton(["a", "b"], np.zeros(0, complex), TWO), ValueError,
                        "integer parent"),
    "parent-count": (_skeleton(["a", "b"], [-1, 0], np.zeros((3, 3))), ValueError,
                     "expected 2 parents"),
    "two-roots": (_skeleton(["a", "b"], [-1, -1], TWO), ValueError,
                  r"^the first joint must be the only root \(parent −1\)$"),
    "own-parent": (_skeleton(["a", "b"], [-1, 1], TWO), ValueError,
                   r"^every parent must come before its children$"),
    "parent-after-child": (_skeleton(["a", "b", "c"], [-1, 2, 0], np.zeros((3, 3))), ValueError,
                           "before its children"),
    "offsets": (_skeleton(["a"], [-1], [[0.0, np.nan, 0.0]]), ValueError,
                "^offsets must be finite"),
    "offsets-inf": (_skeleton(["a"], [-1], [[0, 0, np.inf]]), ValueError, "offsets must be finite"),
    "offset-shape": (_skeleton(["a"], [-1], [[0.0, 0.0]]), ValueError,
                     r"^offsets must have shape \(\.\.\., 3\)"),
    "joint-count": (_skeleton(["a"], [-1], np.zeros((1, 3)), [None, None]), ValueError,
                    r"^expected 1 joints, got 2$"),
    "joint-type": (_skeleton(["a"], [-1], np.zeros((1, 3)), ["hinge"]), TypeError,
                   r"^expected a qanim\.joints\.Joint for 'a', got 'hinge'$"),
    "joint-without-dof": (_skeleton(["a"], [-1], np.zeros((1, 3)),
                                    [type("Half", (), {"limit": 0})()]),
                          TypeError, r"^expected a qanim\.joints\.Joint for 'a'"),
    # from_tree: the bad node named
    "tree-node": (_tree("hips"), TypeError,
                  r"^the root node: expected a dict with keys name, offset, joint, children, "
                  r"got 'hips'$"),
    "tree-keys": (_tree({"offset": (0, 0, 0), "children": []}), ValueError,
                  r"""^the root node: expected a non-empty str under "name", got None """
                  r"""\(keys: 'offset', 'children'\)$"""),
    "tree-no-name": (_tree({"offset": (0, 0, 0)}), ValueError,
                     'the root node: expected a non-empty str under "name"'),
    "tree-child-no-name": (_tree({"name": "a", "children": [{"joint": None}]}), ValueError,
                           "child 0 of 'a': expected a"),
    "tree-name-empty": (_tree({"name": ""}), ValueError, "non-empty str"),
    "tree-name-int": (_tree({"name": 3}), ValueError, "non-empty str"),
    "tree-unknown-key": (_tree({"name": "a", "childs": []}), ValueError,
                         "node 'a': unknown key 'childs'; the allowed"),
    "tree-key-case": (_tree({"name": "a", "Offset": (1, 0, 0)}), ValueError,
                      "name, offset, joint, children"),
    "tree-offset-shape": (_tree({"name": "a", "children": [{"name": "b", "offset": (1, 2)}]}),
                          ValueError, "node 'b'"),
    "tree-offset-str": (_tree({"name": "a", "offset": "far"}), ValueError,
                        "'a' offset must be real numbers"),
    "tree-offset-nan": (_tree({"name": "a", "offset": (0, np.nan, 0)}), ValueError,
                        "'a' offset must be finite"),
    "tree-children-dict": (_tree({"name": "a", "children": {"name": "b"}}), TypeError,
                           "node 'a': expected a list"),
    "tree-child-str": (_tree({"name": "a", "children": ["b"]}), TypeError,
                       "child 0 of 'a': expected a dict"),
    "tree-joint-str": (_tree({"name": "a", "joint": "hinge"}), TypeError, "Joint for 'a'"),
    "tree-unique": (_tree({"name": "a", "children": [{"name": "a"}]}), ValueError, "unique"),
    # queries
    "index-high": (lambda: ROOTED.index(4), ValueError, r"^joint index 4 out of range 0\.\.3$"),
    "index-negative": (lambda: ROOTED.index(-1), ValueError,
                       r"^joint index -1 out of range 0\.\.3$"),
    "index-name": (lambda: ROOTED.index("knee"), ValueError,
                   r"^no joint named 'knee'; joints: root, shoulder, elbow, hand$"),
    "rotations-shape": (lambda: ARM.forward_kinematics(Quaternion.identity(3)), ValueError,
                        r"shape \(\.\.\., 4\)"),
    "translations-shape": (lambda: ROOTED.forward_kinematics(ROOTED.rest_pose(), np.zeros((4, 2))),
                           ValueError, r"^translations must have shape \(\.\.\., 3\)"),
    "translations": (lambda: ROOTED.forward_kinematics(ROOTED.rest_pose(), "far"), ValueError,
                     r"^translations must be real numbers"),
    "overflow": (lambda: ROOTED.forward_kinematics(ROOTED.rest_pose(), np.full((4, 3), 1e308)),
                 ValueError, r"^the world positions overflow \(beyond ±1\.8e308\): expected "
                 r"smaller translations$"),
    "pose-batch": (lambda: ROOTED.pose({"elbow": Quaternion.identity(2)}), ValueError,
                   r"^expected one quaternion for 'elbow', got shape \(2,\)$"),
    "pose-list": (lambda: ROOTED.pose("elbow"), TypeError,
                  r"^expected a dict \{joint name: quaternion\}"),
    "point": (lambda: ROOTED.sensor_position("hand", [0, np.nan, 0], ROOTED.rest_pose()),
              ValueError, r"^point must be finite"),
    "point-shape": (lambda: ROOTED.sensor_position("hand", [0.0, 1.0], ROOTED.rest_pose()),
                    ValueError, r"^point must have shape \(\.\.\., 3\)"),
}


@pytest.mark.parametrize(("call", "error", "message"), BAD.values(), ids=BAD.keys())
def test_a_bad_skeleton_or_query_says_what_was_expected(call, error, message):
    with pytest.raises(error, match=message):
        call()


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


# ---- from_tree ----------------------------------------------------------------------------------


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


def test_from_tree_of_any_depth():
    tree = leaf = {"name": "j0"}
    for k in range(1, 3000):
        leaf["children"] = [{"name": f"j{k}", "offset": (0, 1, 0)}]
        leaf = leaf["children"][0]
    skeleton = Skeleton.from_tree(tree)
    assert len(skeleton) == 3000 and skeleton.parents[-1] == 2998


# ---- bad rotations ------------------------------------------------------------------------------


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


def test_rest_pose_takes_an_int_or_a_shape():
    assert ARM.rest_pose(3).shape == (3, 4) and ARM.rest_pose((2, 3)).shape == (2, 3, 4)
    with pytest.raises(TypeError, match="dict"):
        ARM.pose([("elbow", Quaternion.identity())])


# ---- hostile input: random shapes, dtypes and values --------------------------------------------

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
def test_forward_kinematics_of_hostile_input_is_unit_or_an_error(local, translations):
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
def test_unit_rotations_queries_and_sensors_on_hostile_input(local, joint):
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
def test_skeleton_constructors_on_hostile_input_build_or_raise(value):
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


@given(rotations(), rotations(), rotations(), rotations())
def test_a_sensor_at_a_childs_offset_is_at_the_child(q0, q1, q2, q3):
    """Chapter 08: the point ``t[child]`` fixed in the parent's frame is the child's joint."""
    local = Quaternion(np.stack([q.array for q in (q0, q1, q2, q3)]))
    _, positions = ROOTED.forward_kinematics(local)
    for child in (1, 2, 3):
        parent = int(ROOTED.parents[child])
        sensor = ROOTED.sensor_position(parent, ROOTED.offsets[child], local)
        np.testing.assert_allclose(sensor, positions[child], atol=1e-12)


@given(rotations(), rotations())
def test_a_sensor_moves_with_the_translations_given(q0, q1):
    """``p_joint + R_joint · point`` with ``p_joint`` from these translations, not the offsets."""
    local = Quaternion(np.stack([q0.array, q1.array, q0.array, q1.array]))
    moved = ROOTED.offsets + [[3.0, -2.0, 1.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]
    rotations_, positions = ROOTED.forward_kinematics(local, moved)
    point = np.array([0.2, -0.1, 0.4])
    expected = positions[2] + rotations_[2].rotate(point)
    np.testing.assert_allclose(ROOTED.sensor_position(2, point, local, moved), expected, atol=1e-12)


def test_a_skeleton_prints_as_its_hierarchy_and_reprs_as_its_size_and_root():
    """``str``: one line per joint, indented two spaces per depth, offset and joint kind."""
    assert repr(ROOTED) == "Skeleton(4 joints, root 'root')"
    lines = str(ROOTED).splitlines()
    assert lines[0] == "root  (0.5, -1, 2)  ball" and lines[3] == "      hand  (0, 0, 1)  ball"


@given(rotations(), rotations())
def test_unit_rotations_keep_unit_input_and_normalise_the_rest(q, p):
    """Unit quaternions come back as given; ``c q`` (any ``c > 0``) comes back as ``q``."""
    local = np.stack([q.array, p.array, q.array, p.array])
    scaled = local * np.array([[1.0], [2.0], [1e-3], [1.0]])
    np.testing.assert_allclose(ROOTED.unit_rotations(scaled).array, local, atol=1e-15)
    np.testing.assert_array_equal(ROOTED.unit_rotations(local).array, local)


def test_the_default_joint_is_a_ball_whose_box_is_the_whole_euler_range():
    """No limits: ZYX from ±180°, ±90°, ±180°; the box's middle is the rest pose (IK starts
    there) and every rotation is allowed unchanged."""
    skeleton = Skeleton(["a", "b"], [-1, 0], np.zeros((2, 3)))
    low, high = skeleton.joints[1].box()
    np.testing.assert_array_equal(low, [-np.pi, -np.pi / 2, -np.pi])
    np.testing.assert_array_equal(high, [np.pi, np.pi / 2, np.pi])
    assert skeleton.joints[0].kind == "ball"
    local = Quaternion.random((5, 2), rng=2)
    for j, joint in enumerate(skeleton.joints):
        allowed = joint.limit(local[:, j])
        np.testing.assert_allclose(np.abs(allowed.dot(local[:, j])), 1.0, atol=1e-12)


def test_from_tree_offsets_default_to_zero():
    skeleton = Skeleton.from_tree({"name": "a", "children": [{"name": "b"}]})
    np.testing.assert_array_equal(skeleton.offsets, np.zeros((2, 3)))


def test_positions_that_overflow_raise_without_a_runtime_warning():
    """Turned bones of 1e308 give inf − inf = NaN on the way: one clear ValueError, no warning."""
    local = Quaternion.random((3, len(ROOTED)), rng=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=r"^the world positions overflow"):
            ROOTED.forward_kinematics(local, np.full((len(ROOTED), 3), 1e308))
