"""Properties of qanim.bvh that mutation testing found untested (issue 16).

Each test states a documented property or a reference value; together they kill the mutmut
survivors of ``benchmarks/mutation.sh bvh`` (benchmarks/mutation-summary.md).
"""

from __future__ import annotations

import numpy as np

from qanim import bvh

PARTIAL_POSITIONS = """HIERARCHY
ROOT hips
{
  OFFSET 1 2 3
  CHANNELS 2 Zposition Xposition
  End Site
  {
    OFFSET 0 4 0
  }
}
MOTION
Frames: 2
Frame Time: 0.5
7 8
-7 -8
"""


def test_position_channels_replace_only_their_own_axis_of_the_offset():
    """Module docstring: position channels replace the OFFSET, in any order and any subset."""
    motion = bvh.loads(PARTIAL_POSITIONS)
    np.testing.assert_array_equal(motion.translations[:, 0], [[8.0, 2.0, 7.0], [-8.0, 2.0, -7.0]])
    end_site = motion.world_positions()[:, 1]
    np.testing.assert_array_equal(end_site, [[8.0, 6.0, 7.0], [-8.0, 6.0, -7.0]])
    assert motion.skeleton.names == ["hips", "hips_end"] and motion.frame_time == 0.5
