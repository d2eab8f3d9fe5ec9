"""Properties of qanim.bvh that mutation testing found untested (issue 16).

Each test states a documented property or a reference value; together they kill the mutmut
survivors of ``benchmarks/mutation.sh bvh`` (benchmarks/mutation-summary.md).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from qanim import Quaternion, bvh
from qanim.skeleton import Skeleton
from tests.test_bvh import frame_values, spun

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


# ---- every malformed-file message, with its line ---------------------------------------------

DEEP = """HIERARCHY
ROOT hips
{
  OFFSET 0 0 0
  CHANNELS 1 Zrotation
  JOINT arm
  {
    OFFSET 0 1 0
    CHANNELS 1 Xrotation
    End Site
    {
      OFFSET 0 2 0
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.1
0 0
"""


def _deep(old: str, new: str) -> str:
    assert old in DEEP
    return DEEP.replace(old, new, 1)


def _lines(count: int) -> str:
    """The first ``count`` lines of PARTIAL_POSITIONS: a file that ends early."""
    return "\n".join(PARTIAL_POSITIONS.splitlines()[:count])


@pytest.mark.parametrize(
    ("text", "line", "message"),
    [
        ("", 0, "the file ends early: expected HIERARCHY"),
        (_lines(4), 4, "the file ends early: expected a joint, '}' or MOTION"),
        (_lines(11), 11, "the file ends early: expected Frames:"),
        (_lines(12), 12, "the file ends early: expected Frame Time:"),
        ("HIERARCHY\nMOTION", 2, "expected a ROOT before MOTION"),
        (_broken("  End Site", "  End Site here"), 6, "expected 'End Site', got 'End Site here'"),
        (_broken("  End Site", "  JOINT"), 6, "expected a name after JOINT"),
        (_broken("}\nMOTION", "}\nROOT again\n{\nOFFSET 0 0 0\n}\nMOTION"), 11,
         "only one ROOT is supported"),
        (_broken("ROOT hips\n{", "ROOT hips\nJOINT arm\n{"), 3, "expected '{' after 'hips'"),
        (_deep("      OFFSET 0 2 0\n", ""), 12, "expected an OFFSET for 'arm_end'"),
        (_broken("ROOT hips", "OFFSET 1 2 3\nROOT hips"), 2, "OFFSET outside a joint block"),
        (_broken("  End Site\n  {", "  End Site\n  OFFSET 0 4 0\n  {"), 7,
         "OFFSET outside a joint block"),
        (_deep("  CHANNELS 1 Zrotation\n", "").replace("  }\n}", "  }\n  CHANNELS 1 Zrotation\n}"),
         14, "expected the CHANNELS of 'hips' before its joints"),
        (_deep("JOINT arm", "JOINT hips"), 6, "a second joint named 'hips': names must be unique"),
        (_broken("OFFSET 1 2 3", "OFFSET 1 zero 3"), 4,
         "expected numbers for OFFSET, got '1 zero 3'"),
        (_broken("OFFSET 1 2 3", "OFFSET 1 inf 3"), 4,
         "expected finite numbers for OFFSET, got '1 inf 3'"),
        (_broken("Frames: 2", "Frames 2"), 12, "expected 'Frames: <value>', got 'Frames 2'"),
        (_broken("Frames: 2", "Frames: two"), 12, "expected an integer frame count, got 'two'"),
        (_broken("Frame Time: 0.5", "Frame Time 0.5"), 13,
         "expected 'Frame Time: <value>', got 'Frame Time 0.5'"),
        (_broken("Frame Time: 0.5", "Frame Time: fast"), 13,
         "expected numbers for Frame Time, got 'fast'"),
        (_broken("Frame Time: 0.5", "Frame Time: 0"), 13,
         "expected a positive frame time, got 0.0"),
        (_broken("7 8\n-7 -8\n", ""), 13, "'Frames: 2' but the file has 0 frame lines"),
        (_broken("Frames: 2", "Frames: 5").replace("-7 -8", "-7 -8\n1 1"), 16,
         "'Frames: 5' but the file has 3 frame lines"),
        (_broken("7 8\n-7 -8", "7 8 9\n-7 -8 -9"), 14, "expected 2 numbers for frame 0, got 3"),
        (_broken("7 8\n-7 -8", "7 8 # a comment\n-7 -8"), 14,
         "expected 2 numbers for frame 0, got 5"),
        (_broken("-7 -8", "-7 x"), 15, "expected numbers for frame 1, got '-7 x'"),
    ],
    ids=["empty", "ends-in-hierarchy", "ends-at-motion", "ends-at-frames", "no-root",
         "end-site-words", "no-name", "second-root", "no-brace", "no-offset", "offset-outside",
         "offset-before-brace", "channels-late", "same-name", "offset-word", "offset-inf",
         "frames-colon", "frames-word", "frame-time-colon", "frame-time-word", "frame-time-0",
         "no-frame-lines", "too-few-frame-lines", "every-frame-too-long", "comment",
         "second-frame"],
)
def test_every_malformed_file_message_names_its_line_and_what_was_expected(text, line, message):
    """A BVH file has no comments and no optional parts: each mistake is named where it is."""
    with pytest.raises(bvh.BVHError, match=rf"^line {line}: {re.escape(message)}$") as caught:
        bvh.loads(text)
    assert caught.value.line == line


def test_loads_wants_text():
    with pytest.raises(TypeError, match=r"^expected the BVH text as a str, got bytes$"):
        bvh.loads(PARTIAL_POSITIONS.encode())


def test_sample_names_the_times_it_refuses():
    with pytest.raises(ValueError, match=r"^times must be finite, got nan"):
        bvh.loads(PARTIAL_POSITIONS).sample(np.nan)


def test_three_end_sites_of_one_joint_are_numbered_and_written_back():
    """``<parent>_end``, ``_end1``, ``_end2``: the module docstring's numbering, both ways."""
    end_site = "  End Site\n  {\n    OFFSET 0 4 0\n  }\n"
    motion = bvh.loads(_broken(end_site, end_site * 3))
    assert motion.skeleton.names == ["hips", "hips_end", "hips_end1", "hips_end2"]
    assert bvh.loads(bvh.dumps(motion)).skeleton.names == motion.skeleton.names


# ---- what save refuses, in full --------------------------------------------------------------


def _partial(**changes) -> bvh.Motion:
    """PARTIAL_POSITIONS (hips: Zposition Xposition, then hips_end), with attributes changed."""
    motion = bvh.loads(PARTIAL_POSITIONS)
    for key, value in changes.items():
        setattr(motion, key, value)
    return motion


def _turned(degrees: float, axis: str, channel: str) -> bvh.Motion:
    """A one-joint motion with one ``channel``: identity, then ``degrees`` about ``axis``."""
    turn = Quaternion.from_axis_angle(np.eye(3)["XYZ".index(axis)], [0.0, degrees], degrees=True)
    return spun(turn, (channel,))


def _moved(delta: float) -> bvh.Motion:
    """hips moved along Y (no Yposition channel; OFFSET y = 2) by ``delta`` in frame 1."""
    motion = bvh.loads(PARTIAL_POSITIONS)
    motion.translations[1, 0, 1] += delta
    return motion


def _renamed(j: int, name: str) -> bvh.Motion:
    motion = bvh.loads(DEEP)
    motion.skeleton.names[j] = name
    return motion


def _end_site_with_a_child() -> bvh.Motion:
    motion = bvh.loads(DEEP)
    motion.channels[1], motion.end_sites[1] = (), True
    motion.rotations = Quaternion.identity((1, 3))
    return motion


def _not_depth_first() -> bvh.Motion:
    skeleton = Skeleton(["a", "b", "c", "d"], [-1, 0, 0, 1], np.zeros((4, 3)))
    return bvh.Motion(skeleton, Quaternion.identity((0, 4)), np.zeros((0, 4, 3)), 0.1,
                      [()] * 4, [False] * 4)


CHANNEL_NAMES = "Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation"


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: _partial(frame_time=float("inf")),
         "expected a positive finite frame_time in seconds, got inf"),
        (lambda: _partial(translations=np.zeros((2, 2, 2))),
         "translations must have shape (..., 3), got shape (2, 2, 2)"),
        (lambda: _partial(channels=[(), ()]),
         "cannot write 2 frames but no channels: the frame lines would be blank, and a reader "
         "skips blank lines"),
        (lambda: _renamed(1, "left  arm"),
         "cannot write joint 'left  arm': a BVH name is non-empty, with single spaces between "
         "words (no tabs, newlines, or spaces at either end)"),
        (lambda: _partial(channels=[("Zposition", "Wrotation"), ()]),
         f"cannot write joint 'hips': expected distinct channels among {CHANNEL_NAMES}, got "
         "('Zposition', 'Wrotation')"),
        (_end_site_with_a_child, "joint 'arm' is an End Site: expected no channels or children"),
        (lambda: _renamed(2, "tip"),
         "End Site 'tip' would be read back as 'arm_end': rename it, or make it a joint with no "
         "channels (end_sites[j] = False)"),
        (_not_depth_first,
         "cannot write joint 'd': BVH lists joints depth first, so its parent must be the joint "
         "before it or one of that joint's ancestors"),
        (lambda: _moved(0.5),
         "cannot write joint 'hips': its translation along Y in frame 1 is 2.5 but it has no "
         "Yposition channel, so the file would give its OFFSET 2.0"),
        (lambda: _turned(90, "X", "Xposition"),
         "cannot write joint 'root': its rotation in frame 1 is 90° away from any rotation about "
         "its 0 rotation channel(s) (none)"),
        (lambda: _turned(30, "X", "Zrotation"),
         "cannot write joint 'root': its rotation in frame 1 is 30° away from any rotation about "
         "its 1 rotation channel(s) Z"),
    ],
    ids=["frame-time-inf", "translations-shape", "no-channels", "name", "channels",
         "end-site-child", "end-site-name", "depth-first", "lost-translation", "no-rotation",
         "one-rotation"],
)
def test_what_save_refuses_is_said_in_full(make, message):
    """Each message names the joint, what the file cannot hold, and what would be expected."""
    with pytest.raises(ValueError, match=rf"^{re.escape(message)}$"):
        bvh.dumps(make())


def test_a_translation_lost_by_more_than_rounding_is_refused():
    """``load(save(m))`` gives translations exactly: 1e-9 off the OFFSET cannot be dropped."""
    with pytest.raises(ValueError, match=r"translation along Y in frame 1 is 2\.000000001 "):
        bvh.dumps(_moved(1e-9))
    assert bvh.loads(bvh.dumps(_moved(1e-13))).translations[1, 0, 1] == 2.0  # rounding: kept


# ---- the Euler solution chosen frame by frame ------------------------------------------------


def test_the_written_angles_follow_the_middle_angle_through_the_lock_and_back():
    """Z 10°, Y 20° and X through 90° three times, in steps up to 31°: written as they were.

    At X = 94° (after 125°) the solution nearer the previous frame is (10, 94, 20), not
    to_euler's (−170, 86, −160), which is nearer the first frame (10, 85, 20).
    """
    x = np.array([85.0, 95, 125, 94, 80, 100, 70])
    path = np.stack([np.full_like(x, 10.0), x, np.full_like(x, 20.0)], axis=1)
    rotations = Quaternion.from_euler(path, "ZXY", degrees=True)
    values = frame_values(bvh.dumps(spun(rotations, ("Zrotation", "Xrotation", "Yrotation"))))
    np.testing.assert_allclose(values, path, atol=1e-9)


def test_at_an_exact_tie_the_solution_is_kept():
    """(0, 0, 0) then (180, 0, 90) in ZXY: the other solution (0, 180, 180) is as near (270°),
    not nearer, so the file keeps the angles it had."""
    path = np.array([[0.0, 0, 0], [180, 0, 90]])
    rotations = Quaternion.from_euler(path, "ZXY", degrees=True)
    values = frame_values(bvh.dumps(spun(rotations, ("Zrotation", "Xrotation", "Yrotation"))))
    np.testing.assert_allclose(values, path, atol=1e-9)
