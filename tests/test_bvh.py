"""BVH: real files, the semantics they need, round trips, malformed input and a fuzz test."""

from __future__ import annotations

import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from qanim import bvh, data

SIMPLE = """HIERARCHY
ROOT Hips
{
  OFFSET 1 2 3
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT mixamorig:Left Leg.001
  {
    OFFSET 0 -4 0
    CHANNELS 3 Xrotation Yrotation Zrotation
    End Site
    {
      OFFSET 0 -2 0
    }
  }
  JOINT Arm
  {
    OFFSET 3 0 0
    CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation
  }
}
MOTION
Frames: 2
Frame Time: 0.5
10 0 0 90 0 0 0 0 0 3 0 0 0 0 0
10 0 0 0 0 0 90 0 0 0 5 0 0 0 0
"""


def test_the_shipped_cmu_clip():
    motion = data.cmu_01_01()
    assert (motion.n_frames, len(motion.skeleton)) == (240, 38)
    assert motion.skeleton.names[:3] == ["Hips", "LHipJoint", "LeftUpLeg"]
    assert "LeftToeBase_end" in motion.skeleton.names and sum(motion.end_sites) == 7
    assert np.isclose(motion.frame_time, 1 / 30, rtol=1e-5)
    assert motion.world_positions().shape == (240, 38, 3)


def test_forward_kinematics_matches_an_independent_scipy_computation():
    """Compose each joint's Rotation.from_euler (upper case = intrinsic) down the chain."""
    rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    motion = data.cmu_01_01()
    skeleton, channels = motion.skeleton, motion.channels
    text = (data.HERE / "cmu_01_01_excerpt.bvh").read_text().splitlines()
    start = next(i for i, line in enumerate(text) if line.startswith("Frame Time")) + 1
    values = np.array([line.split() for line in text[start:] if line.strip()], float)
    world_r, world_p, column = {}, {}, 0
    for j, parent in enumerate(skeleton.parents):
        names = channels[j]
        block = values[:, column : column + len(names)]
        column += len(names)
        order = "".join(c[0] for c in names if c.endswith("rotation"))
        angles = block[:, [k for k, c in enumerate(names) if c.endswith("rotation")]]
        local = (
            rotation.from_euler(order, angles, degrees=True)
            if order
            else rotation.identity(len(values))
        )
        offset = np.broadcast_to(skeleton.offsets[j], (len(values), 3)).copy()
        for k, c in enumerate(names):
            if c.endswith("position"):
                offset[:, "XYZ".index(c[0])] = block[:, k]
        if parent < 0:
            world_r[j], world_p[j] = local, offset
        else:
            world_r[j] = world_r[parent] * local
            world_p[j] = world_p[parent] + world_r[parent].apply(offset)
    expected = np.stack([world_p[j] for j in range(len(skeleton))], axis=1)
    ours = motion.world_positions()
    assert_allclose(ours, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())


def test_semantics_names_crlf_and_position_channels_replace_offsets():
    motion = bvh.loads(SIMPLE.replace("\n", "\r\n"))
    assert motion.skeleton.names == [
        "Hips",
        "mixamorig:Left Leg.001",
        "mixamorig:Left Leg.001_end",
        "Arm",
    ]
    p = motion.world_positions()
    # frame 0: root at (10, 0, 0) (position channels replace the root OFFSET), turned 90° about z;
    # the Arm's own position channels (3, 0, 0) replace its OFFSET (3, 0, 0): not doubled
    assert_allclose(p[0, 0], [10, 0, 0])
    assert_allclose(p[0, 1], [14, 0, 0], atol=1e-12)  # (0, −4, 0) turned by 90° about z
    assert_allclose(p[0, 3], [10, 3, 0], atol=1e-12)
    # frame 1: the leg's X rotation of 90° swings its End Site (0, −2, 0) to (0, 0, −2)
    assert_allclose(p[1, 2], [10, -4, -2], atol=1e-12)
    assert_allclose(p[1, 3], [10, 5, 0], atol=1e-12)


def test_a_root_offset_is_used_without_position_channels():
    text = broken(
        "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
        "CHANNELS 3 Zrotation Xrotation Yrotation",
    )
    text = text.replace("\n10 0 0 ", "\n")  # drop the root's three position values per frame
    motion = bvh.loads(text)
    assert_allclose(motion.world_positions()[:, 0], [[1, 2, 3], [1, 2, 3]])


@pytest.mark.parametrize("loader", [data.cmu_01_01, data.sinusoidal])
def test_round_trip(loader, tmp_path):
    motion = loader()
    path = tmp_path / "out.bvh"
    bvh.save(path, motion)
    again = bvh.load(path)
    assert again.skeleton.names == motion.skeleton.names and again.channels == motion.channels
    before, after = motion.world_positions(), again.world_positions()
    assert_allclose(after, before, rtol=1e-9, atol=1e-9 * np.abs(before).max())


def test_sampling_between_frames():
    motion = bvh.loads(SIMPLE)
    rotations, translations = motion.sample(np.array([0.0, 0.25, 0.5, 9.0]))
    assert rotations.shape == (4, 4)
    assert_allclose(rotations[0].array, motion.rotations[0].array, atol=1e-15)
    assert_allclose(rotations[3].array, motion.rotations[1].array, atol=1e-15)  # clamped
    assert_allclose(np.rad2deg(rotations[1, 0].angle()), 45, atol=1e-9)  # halfway: 45° of 90°
    assert_allclose(translations[1, 3], [1.5, 2.5, 0])


# ---- malformed files ------------------------------------------------------------------------


def broken(old: str, new: str) -> str:
    assert old in SIMPLE
    return SIMPLE.replace(old, new, 1)


@pytest.mark.parametrize(
    "text, line, message",
    [
        (SIMPLE[: SIMPLE.index("MOTION")], 20, "ends early"),
        (broken("10 0 0 90 0 0 0 0 0 3 0 0 0 0 0", "10 0 0 90 0 0"), 24, "expected 15 numbers"),
        (broken("10 0 0 0 0 0 90", "10 0 0 0 zero 0 90"), 25, "expected numbers"),
        (
            broken("Xrotation Yrotation Zrotation", "Xrotation Yrotation Wrotation"),
            9,
            "unknown channel",
        ),
        (broken("    }\n  }\n  JOINT Arm", "    }\n  JOINT Arm"), 20, "close every joint"),
        (broken("}\nMOTION", "}\n}\nMOTION"), 21, "unbalanced"),
        (broken("Frames: 2", "Frames: 3"), 25, "'Frames: 3' but the file has 2"),
        (broken("Frames: 2", "Frames: 1000000000000"), 25, "file has 2 frame lines"),
        (broken("Frame Time: 0.5", "Frame Time: -1"), 23, "positive frame time"),
        (broken("OFFSET 0 -4 0", "OFFSET 0 -4"), 8, "expected 3 numbers for OFFSET"),
        (broken("CHANNELS 6 Xposition", "CHANNELS 7 Xposition"), 5, "says 7 but lists 6"),
        (broken("HIERARCHY", "HIERARCHIES"), 1, "expected HIERARCHY"),
        (broken("10 0 0 90", "10 0 0 nan"), 24, "finite"),
    ],
)
def test_malformed_files_name_the_line(text, line, message):
    with pytest.raises(bvh.BVHError, match=message) as caught:
        bvh.loads(text)
    assert caught.value.line == line, str(caught.value)


def test_a_huge_frame_count_is_rejected_before_allocating():
    start = time.perf_counter()
    with pytest.raises(bvh.BVHError):
        bvh.loads(broken("Frames: 2", "Frames: 1000000000000"))
    assert time.perf_counter() - start < 1.0


def test_deep_hierarchies_do_not_hit_a_recursion_limit():
    depth = 5000
    lines = [
        "HIERARCHY",
        "ROOT j0",
        "{",
        "OFFSET 0 0 0",
        "CHANNELS 3 Zrotation Xrotation Yrotation",
    ]
    for k in range(1, depth):
        lines += [f"JOINT j{k}", "{", "OFFSET 0 1 0", "CHANNELS 3 Zrotation Xrotation Yrotation"]
    lines += ["}"] * depth + ["MOTION", "Frames: 1", "Frame Time: 0.1", " ".join(["0"] * 3 * depth)]
    motion = bvh.loads("\n".join(lines))
    assert_allclose(motion.world_positions()[0, -1], [0, depth - 1, 0])


SINUSOIDAL = (data.HERE / "fairmotion_sinusoidal.bvh").read_text()


@st.composite
def mutated(draw):
    lines = SINUSOIDAL.splitlines()
    for _ in range(draw(st.integers(1, 4))):
        k = draw(st.integers(0, len(lines) - 1))
        action = draw(st.sampled_from(["delete", "duplicate", "garble", "swap", "truncate"]))
        if action == "delete":
            del lines[k]
        elif action == "duplicate":
            lines.insert(k, lines[k])
        elif action == "garble":
            text = lines[k]
            i = draw(st.integers(0, max(len(text) - 1, 0)))
            lines[k] = (
                text[:i]
                + draw(st.sampled_from(["{", "}", "x", "1e999", " ", "-", ":", "\t"]))
                + text[i + 1 :]
            )
        elif action == "swap":
            j = draw(st.integers(0, len(lines) - 1))
            lines[k], lines[j] = lines[j], lines[k]
        else:
            lines = lines[:k]
        if not lines:
            break
    return "\n".join(lines)


@settings(max_examples=300, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(mutated())
def test_fuzz_only_bvh_errors(text):
    start = time.perf_counter()
    try:
        motion = bvh.loads(text)
    except bvh.BVHError:
        pass
    else:
        assert np.isfinite(motion.world_positions()).all()
    assert time.perf_counter() - start < 2.0
