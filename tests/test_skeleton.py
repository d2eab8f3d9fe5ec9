"""The skeleton hierarchy and forward kinematics."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from qanim import Quaternion
from qanim.skeleton import Skeleton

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
    bent = arm.pose({"elbow": Quaternion.from_axis_angle([0, 1, 0], np.deg2rad(-200))})
    limited = arm.apply_limits(bent)
    assert_allclose(np.rad2deg(limited[1].angle()), 150)  # the elbow stops at its limit
    assert limited[0] == Quaternion.identity()
    poses = Quaternion.random((7, len(body)), rng=3)
    assert body.apply_limits(poses).shape == (7, 21)
    tree = Skeleton.from_tree(
        {"name": "a", "children": [{"name": "b", "offset": (1, 0, 0), "joint": Joint.fixed()}]}
    )
    assert tree.parents.tolist() == [-1, 0] and tree.joints[1].kind == "fixed"
