"""Properties of qanim.skeleton that mutation testing found untested (issue 16).

Each test states a documented property or a reference value; together they kill the mutmut
survivors of ``benchmarks/mutation.sh skeleton`` (benchmarks/mutation-summary.md).
"""

from __future__ import annotations

import numpy as np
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
