"""Properties of qanim.bvh that mutation testing found untested (issue 16).

Each test states a documented property or a reference value; together they kill the mutmut
survivors of ``benchmarks/mutation.sh bvh`` (benchmarks/mutation-summary.md).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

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


def _broken(old: str, new: str) -> str:
    assert old in PARTIAL_POSITIONS
    return PARTIAL_POSITIONS.replace(old, new, 1)


@pytest.mark.parametrize(
    ("text", "line", "message"),
    [
        (_broken("{\n  OFFSET 1 2 3", "{\n  ROOT again\n  {\n  OFFSET 1 2 3"), 4,
         "only one ROOT is supported"),
        (_broken("    OFFSET 0 4 0", "    OFFSET 0 4 0\n    JOINT tip"), 9,
         "an End Site has no children: expected OFFSET or '}'"),
        (_broken("    OFFSET 0 4 0", "    OFFSET 0 4 0\n    CHANNELS 1 Xrotation"), 9,
         "an End Site has no CHANNELS"),
        (_broken("ROOT hips\n{", "ROOT hips\n{\n{"), 4, "unexpected '{'"),
        (_broken("  End Site\n  {", "  End Site\n  }"), 7, "expected '{', got '}'"),
        (_broken("\nMOTION", "\n}\nMOTION"), 11, "unbalanced '}'"),
        (_broken("  }\n}\nMOTION", "  }\nMOTION"), 10,
         "expected '}' to close every joint before MOTION"),
        (_broken("CHANNELS 2 Zposition Xposition", "CHANNELS"), 5,
         "expected the number of channels after CHANNELS"),
        (_broken("CHANNELS 2 Zposition Xposition", "CHANNELS 2 Zposition Zposition"), 5,
         "a channel is listed twice"),
        (_broken("ROOT hips", "JOINT hips"), 2, "expected ROOT before JOINT"),
        (_broken("ROOT hips\n{", "{"), 2, "unexpected '{'"),
        (_broken("  OFFSET 1 2 3", "  OFFSET 1 2 3\n  ROTATE 1"), 5,
         "expected ROOT, JOINT, End Site, OFFSET, CHANNELS, '{', '}' or MOTION, got 'ROTATE 1'"),
    ],
    ids=["two-roots", "end-site-child", "end-site-channels", "brace", "close-before-open",
         "unbalanced", "unclosed", "channel-count", "channel-twice", "no-root", "no-joint",
         "unknown"],
)
def test_a_malformed_file_says_what_was_expected_in_full(text, line, message):
    """The whole message after ``line N:``, as a student reads it (not only a keyword)."""
    with pytest.raises(bvh.BVHError, match=rf"^line {line}: {re.escape(message)}$") as caught:
        bvh.loads(text)
    assert caught.value.line == line


def test_a_motion_without_frames_cannot_be_sampled():
    motion = bvh.loads(_broken("Frames: 2", "Frames: 0").replace("7 8\n-7 -8\n", ""))
    assert motion.n_frames == 0
    with pytest.raises(ValueError, match=r"^cannot sample a motion with no frames$"):
        motion.sample(0.0)


def test_load_reads_utf8_and_replaces_bytes_that_are_not(tmp_path):
    """A name in UTF-8 comes back as written; a stray Latin-1 byte becomes U+FFFD, not an error."""
    text = PARTIAL_POSITIONS.replace("ROOT hips", "ROOT Épaule")
    path = tmp_path / "utf8.bvh"
    bvh.save(path, bvh.loads(text))
    assert bvh.load(path).skeleton.names[0] == "Épaule"
    assert path.read_bytes().count("É".encode()) == 1
    path.write_bytes(text.replace("É", "\udce9").encode("utf-8", "surrogateescape"))  # b"\xe9"
    assert bvh.load(path).skeleton.names[0] == "\ufffdpaule"


@pytest.mark.parametrize(
    ("x", "y", "distance"),
    [([350.0], [10.0], 20.0), ([10.0], [350.0], 20.0), ([720.5], [0.0], 0.5),
     ([0.0, 0.0, 0.0], [180.0, -90.0, 90.0], 360.0),
     ([[1.0, 2.0], [3.0, 4.0]], [0.0, 0.0], [3.0, 7.0])],
)
def test_circle_distance_sums_each_angle_difference_wrapped_to_180(x, y, distance):
    """The rule that picks the Euler solution nearer the previous frame (``_joint_angles``)."""
    np.testing.assert_allclose(bvh._circle_distance(np.array(x), np.array(y)), distance)


def test_saving_a_pose_at_gimbal_lock_warns_nothing_and_reads_back(recwarn):
    """At a lock any split of the aligned turn is as good: the rotation is kept, silently."""
    motion = bvh.loads(PARTIAL_POSITIONS.replace(
        "CHANNELS 2 Zposition Xposition", "CHANNELS 5 Zposition Xposition Zrotation Yrotation "
        "Xrotation").replace("7 8\n-7 -8", "7 8 30 90 0\n-7 -8 0 -90 45"))
    again = bvh.loads(bvh.dumps(motion))
    assert not recwarn.list
    np.testing.assert_allclose(np.abs(again.rotations.dot(motion.rotations)), 1.0, atol=1e-12)
