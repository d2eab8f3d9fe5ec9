"""Properties of qanim.skeleton that mutation testing found untested (issue 16).

Each test states a documented property or a reference value; together they kill the mutmut
survivors of ``benchmarks/mutation.sh skeleton`` (benchmarks/mutation-summary.md).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given

from qanim import Quaternion, Skeleton
from tests.conftest import rotations

ARM = Skeleton(
    ["root", "shoulder", "elbow", "hand"],
    [-1, 0, 1, 2],
    [[0.5, -1.0, 2.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
)


@given(rotations(), rotations(), rotations(), rotations())
def test_a_sensor_at_a_childs_offset_is_at_the_child(q0, q1, q2, q3):
    """Chapter 08: the point ``t[child]`` fixed in the parent's frame is the child's joint."""
    local = Quaternion(np.stack([q.array for q in (q0, q1, q2, q3)]))
    _, positions = ARM.forward_kinematics(local)
    for child in (1, 2, 3):
        parent = int(ARM.parents[child])
        sensor = ARM.sensor_position(parent, ARM.offsets[child], local)
        np.testing.assert_allclose(sensor, positions[child], atol=1e-12)


@given(rotations(), rotations())
def test_a_sensor_moves_with_the_translations_given(q0, q1):
    """``p_joint + R_joint · point`` with ``p_joint`` from these translations, not the offsets."""
    local = Quaternion(np.stack([q0.array, q1.array, q0.array, q1.array]))
    moved = ARM.offsets + [[3.0, -2.0, 1.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]
    rotations_, positions = ARM.forward_kinematics(local, moved)
    point = np.array([0.2, -0.1, 0.4])
    expected = positions[2] + rotations_[2].rotate(point)
    np.testing.assert_allclose(ARM.sensor_position(2, point, local, moved), expected, atol=1e-12)


def test_a_skeleton_prints_as_its_hierarchy_and_reprs_as_its_size_and_root():
    """``str``: one line per joint, indented two spaces per depth, offset and joint kind."""
    assert repr(ARM) == "Skeleton(4 joints, root 'root')"
    lines = str(ARM).splitlines()
    assert lines[0] == "root  (0.5, -1, 2)  ball" and lines[3] == "      hand  (0, 0, 1)  ball"


@given(rotations(), rotations())
def test_unit_rotations_keep_unit_input_and_normalise_the_rest(q, p):
    """Unit quaternions come back as given; ``c q`` (any ``c > 0``) comes back as ``q``."""
    local = np.stack([q.array, p.array, q.array, p.array])
    scaled = local * np.array([[1.0], [2.0], [1e-3], [1.0]])
    np.testing.assert_allclose(ARM.unit_rotations(scaled).array, local, atol=1e-15)
    np.testing.assert_array_equal(ARM.unit_rotations(local).array, local)


@pytest.mark.parametrize(
    ("call", "error", "message"),
    [
        (lambda: Skeleton(["a", "b"], [-1, [0]], np.zeros((2, 3))), ValueError,
         r"^expected a list of integer parent indices, got \[-1, \[0\]\]$"),
        (lambda: Skeleton(["a", "a"], [-1, 0], np.zeros((2, 3))), ValueError,
         r"^joint names must be unique$"),
        (lambda: Skeleton(["a"], [-1], np.zeros((1, 3)), [None, None]), ValueError,
         r"^expected 1 joints, got 2$"),
        (lambda: Skeleton(["a"], [-1], np.zeros((1, 3)), ["hinge"]), TypeError,
         r"^expected a qanim\.joints\.Joint for 'a', got 'hinge'$"),
        (lambda: ARM.index(4), ValueError, r"^joint index 4 out of range 0\.\.3$"),
        (lambda: ARM.index("knee"), ValueError,
         r"^no joint named 'knee'; joints: root, shoulder, elbow, hand$"),
        (lambda: ARM.forward_kinematics(ARM.rest_pose(), np.zeros((4, 2))), ValueError,
         r"^translations must have shape \(\.\.\., 3\)"),
        (lambda: ARM.index(-1), ValueError, r"^joint index -1 out of range 0\.\.3$"),
        (lambda: ARM.pose({"elbow": Quaternion.identity(2)}), ValueError,
         r"^expected one quaternion for 'elbow', got shape \(2,\)$"),
        (lambda: ARM.pose("elbow"), TypeError, r"^expected a dict \{joint name: quaternion\}"),
        (lambda: ARM.forward_kinematics(ARM.rest_pose(), np.full((4, 3), 1e308)), ValueError,
         r"^the world positions overflow \(beyond ±1\.8e308\): expected smaller translations$"),
        (lambda: ARM.forward_kinematics(ARM.rest_pose(), "far"), ValueError,
         r"^translations must be real numbers"),
        (lambda: ARM.sensor_position("hand", [0, np.nan, 0], ARM.rest_pose()), ValueError,
         r"^point must be finite"),
        (lambda: Skeleton(["a"], [-1], [[0.0, np.nan, 0.0]]), ValueError,
         r"^offsets must be finite"),
        (lambda: ARM.sensor_position("hand", [0.0, 1.0], ARM.rest_pose()), ValueError,
         r"^point must have shape \(\.\.\., 3\)"),
        (lambda: Skeleton.from_tree("hips"), TypeError,
         r"^the root node: expected a dict with keys name, offset, joint, children, got 'hips'$"),
        (lambda: Skeleton.from_tree({"offset": (0, 0, 0), "children": []}), ValueError,
         r"""^the root node: expected a non-empty str under "name", got None """
         r"""\(keys: 'offset', 'children'\)$"""),
        (lambda: Skeleton(["a"], [-1], [[0.0, 0.0]]), ValueError,
         r"^offsets must have shape \(\.\.\., 3\)"),
        (lambda: Skeleton([], [], np.zeros((0, 3))), ValueError,
         r"^a skeleton needs at least one joint$"),
        (lambda: Skeleton(["a", "b"], [-1, -1], np.zeros((2, 3))), ValueError,
         r"^the first joint must be the only root \(parent −1\)$"),
        (lambda: Skeleton(["a", "b"], [-1, 1], np.zeros((2, 3))), ValueError,
         r"^every parent must come before its children$"),
        (lambda: Skeleton(["a"], [-1], np.zeros((1, 3)), [type("Half", (), {"limit": 0})()]),
         TypeError, r"^expected a qanim\.joints\.Joint for 'a'"),
    ],
    ids=["ragged-parents", "unique", "joint-count", "joint-type", "index-high", "index-name",
         "translations-shape",
         "index-negative", "pose-batch", "pose-list", "overflow", "translations", "point",
         "offsets", "point-shape", "tree-node", "tree-keys", "offset-shape", "empty",
         "two-roots", "own-parent", "joint-without-dof"],
)
def test_a_bad_skeleton_or_query_says_what_was_expected(call, error, message):
    with pytest.raises(error, match=message):
        call()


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
    local = Quaternion.random((3, len(ARM)), rng=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=r"^the world positions overflow"):
            ARM.forward_kinematics(local, np.full((len(ARM), 3), 1e308))
