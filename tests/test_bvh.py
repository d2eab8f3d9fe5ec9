"""BVH: real files, the semantics they need, round trips, malformed and hostile input."""

from __future__ import annotations

import re
import time
import timeit
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from qanim import Quaternion, bvh, data
from qanim.skeleton import Skeleton
from tests.hostile import ANY_SHAPE, FLOATS, ODD, arrays_of, attempt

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


# ---- malformed files ----------------------------------------------------------------------------


DIALECTS = {
    "plain": lambda text: text,
    "tabs": lambda text: "\n".join("\t".join(line.split(" ")) for line in text.split("\n")),
    "crlf": lambda text: text.replace("\n", "\r\n"),
    "bom": lambda text: "\ufeff" + text,
    "cr": lambda text: text.replace("\n", "\r"),
}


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
@pytest.mark.parametrize("dialect", ["plain", "tabs", "crlf", "bom", "cr"])
def test_malformed_files_name_the_line(text, line, message, dialect):
    """The same line number whatever the whitespace, line ends or byte-order mark."""
    with pytest.raises(bvh.BVHError, match=message) as caught:
        bvh.loads(DIALECTS[dialect](text))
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
        action = draw(
            st.sampled_from(["delete", "duplicate", "garble", "swap", "truncate", "space"])
        )
        if action == "space":
            lines[k] = respaced(draw, lines[k])
        elif action == "delete":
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
    return draw(st.sampled_from(["", "\ufeff"])) + draw(st.sampled_from(["\n", "\r\n"])).join(lines)


WHITESPACE = st.sampled_from([" ", "  ", "\t", " \t ", "\t\t", "\x0b", "\x0c", "\xa0"])


def respaced(draw, line: str) -> str:
    """The same tokens, separated (and surrounded) by other whitespace."""
    words = line.split()
    return draw(WHITESPACE) + "".join(w + draw(WHITESPACE) for w in words)


@st.composite
def respaced_file(draw, text: str) -> str:
    """A file with every separator replaced by other whitespace, blank lines, BOM or CRLF."""
    lines = [respaced(draw, line) for line in text.splitlines()]
    for _ in range(draw(st.integers(0, 3))):
        lines.insert(draw(st.integers(0, len(lines))), draw(WHITESPACE))
    bom = draw(st.sampled_from(["", "\ufeff"]))
    return bom + draw(st.sampled_from(["\n", "\r\n", "\r"])).join(lines)


@settings(max_examples=300, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(mutated())
def test_a_mangled_file_loads_or_raises_a_bvh_error(text):
    start = time.perf_counter()
    try:
        motion = bvh.loads(text)
    except bvh.BVHError:
        pass
    else:
        assert np.isfinite(motion.world_positions()).all()
        assert_same_motion(bvh.loads(bvh.dumps(motion)), motion)
    # A guard against hangs, not a speed test: a typical example takes milliseconds, and the
    # bound leaves room for a loaded 2-core machine (2 s tripped once at load 18).
    assert time.perf_counter() - start < 20.0


# ---- whitespace, BOM, line ends -----------------------------------------------------------------

LAYOUTS = Path(__file__).parent / "data" / "channel_layouts.bvh"
SHIPPED = sorted(data.HERE.glob("*.bvh"))
TEST_TEXTS = {
    **{p.name: p.read_text() for p in [*SHIPPED, *sorted(LAYOUTS.parent.glob("*.bvh"))]},
    "SIMPLE": SIMPLE,
}


def assert_same_motion(a: bvh.Motion, b: bvh.Motion, rotation_atol: float = 1e-13) -> None:
    """The same skeleton, channels, End Sites, frame time, translations; rotations to atol."""
    assert (a.skeleton.names, a.channels, a.end_sites) == (
        b.skeleton.names,
        b.channels,
        b.end_sites,
    )
    assert a.skeleton.parents.tolist() == b.skeleton.parents.tolist()
    assert np.array_equal(a.skeleton.offsets, b.skeleton.offsets)
    assert a.frame_time == b.frame_time and a.n_frames == b.n_frames
    assert np.array_equal(a.translations, b.translations)
    if rotation_atol == 0:
        assert np.array_equal(a.rotations.array, b.rotations.array)
    elif a.n_frames:
        assert a.rotations.angle_to(b.rotations).max() <= rotation_atol


@pytest.mark.parametrize(
    "variant",
    [
        lambda t: t.replace(" ", "\t"),  # tabs between tokens and after keywords
        lambda t: t.replace(" ", "  \t "),  # runs of mixed whitespace
        lambda t: t.replace("End Site", "End  Site").replace("Frame Time:", "Frame  Time:"),
        lambda t: t.replace("Frames: ", "Frames:\t").replace("Time: ", "Time:"),
        lambda t: "\ufeff" + t.replace("\n", "\r\n"),  # what Windows tools write
        lambda t: "\n".join("\t" + line + " \t" for line in t.split("\n")),  # indents, trailers
        lambda t: t.replace("\n", "\n\n"),  # blank lines
    ],
    ids=["tabs", "runs", "End__Site", "Frames_tab", "bom_crlf", "indent", "blank_lines"],
)
@pytest.mark.parametrize("name", sorted(TEST_TEXTS))
def test_any_whitespace_separates_tokens(variant, name):
    text = TEST_TEXTS[name]
    assert_same_motion(bvh.loads(variant(text)), bvh.loads(text), rotation_atol=0)


def test_names_read_runs_of_whitespace_as_one_space():
    motion = bvh.loads(SIMPLE.replace("JOINT Arm", "JOINT\tLeft \t Arm "))
    assert motion.skeleton.names[-1] == "Left Arm"


def test_load_reads_a_bom_from_disk(tmp_path):
    path = tmp_path / "bom.bvh"
    path.write_bytes(b"\xef\xbb\xbf" + SIMPLE.replace("\n", "\r\n").encode())
    assert_same_motion(bvh.load(path), bvh.loads(SIMPLE), rotation_atol=0)


@settings(max_examples=100, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(st.data())
def test_respaced_real_files_load_the_same(data_):
    """Whitespace, blank lines, BOM and line ends never change what a real file means."""
    name = data_.draw(st.sampled_from(sorted(TEST_TEXTS)))
    text = TEST_TEXTS[name]
    assert_same_motion(bvh.loads(data_.draw(respaced_file(text))), bvh.loads(text), 0)


# ---- End Sites, empty clips, sampling -----------------------------------------------------------


def chain_with_end_sites(depth: int) -> str:
    """A chain of ``depth`` joints, each with an End Site (2·depth − 1 joints in all)."""
    lines = ["HIERARCHY", "ROOT j0", "{", "OFFSET 0 0 0", "CHANNELS 1 Zrotation"]
    for k in range(1, depth):
        lines += [f"JOINT j{k}", "{", "OFFSET 0 1 0", "CHANNELS 1 Zrotation"]
        lines += ["End Site", "{", "OFFSET 0 1 0", "}"]
    lines += ["}"] * depth + ["MOTION", "Frames: 1", "Frame Time: 0.1", " ".join(["0"] * depth)]
    return "\n".join(lines)


def test_end_site_naming_is_linear_in_the_number_of_joints():
    """4000 deep with an End Site each: over 2 s when every name was checked against all."""

    def seconds(depth: int) -> float:
        text = chain_with_end_sites(depth)
        return min(timeit.repeat(lambda: bvh.loads(text), number=1, repeat=3))

    small, large = seconds(500), seconds(4000)
    assert large < 2.0 and large / small < 8 * 3, (small, large)  # linear: 8×, quadratic 64×
    motion = bvh.loads(chain_with_end_sites(4000))
    assert len(motion.skeleton) == 7999 and motion.skeleton.names[-1] == "j3999_end"


def test_end_site_names_are_numbered_when_taken():
    text = bvh.loads(LAYOUTS.read_text()).skeleton.names
    assert text[4:7] == ["Prop", "Prop_end", "Prop_end1"]
    taken = SIMPLE.replace("JOINT Arm", "JOINT mixamorig:Left Leg.001_end1")
    end_site = "    End Site\n    {\n      OFFSET 0 -2 0\n    }\n"
    taken = taken.replace(end_site, end_site * 2)
    message = re.escape("a second joint named 'mixamorig:Left Leg.001_end1'")
    with pytest.raises(bvh.BVHError, match=message):
        bvh.loads(taken)  # the End Sites took _end and _end1 first


def test_an_end_site_has_no_children():
    text = broken("      OFFSET 0 -2 0\n", "      OFFSET 0 -2 0\n      JOINT Toe\n")
    with pytest.raises(bvh.BVHError, match="End Site has no children") as caught:
        bvh.loads(text)
    assert caught.value.line == 13


def test_channels_after_a_child_are_refused():
    """The frame columns follow the CHANNELS lines; after a child they would be misread."""
    channels = "    CHANNELS 3 Xrotation Yrotation Zrotation\n"
    end_site = "    End Site\n    {\n      OFFSET 0 -2 0\n    }\n"
    text = broken(channels + end_site, end_site + channels)
    with pytest.raises(bvh.BVHError, match="before its joints"):
        bvh.loads(text)


EMPTY = SIMPLE[: SIMPLE.index("Frames:")] + "Frames: 0\nFrame Time: 0.5\n"


def test_a_clip_with_no_frames_loads_without_warnings(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        motion = bvh.loads(EMPTY)
        assert motion.n_frames == 0 and motion.translations.shape == (0, 4, 3)
        assert motion.world_positions().shape == (0, 4, 3)
        bvh.save(tmp_path / "empty.bvh", motion)
        assert_same_motion(bvh.load(tmp_path / "empty.bvh"), motion)
    with pytest.raises(ValueError, match="no frames"):
        motion.sample([0.0])


@pytest.mark.parametrize(
    "times",
    [[np.nan], np.nan, [0.1, np.inf], -np.inf, "soon", ["0.1", None], None, [[0.1], [0.2, 0.3]]],
)
def test_sample_refuses_times_that_are_not_finite_numbers(times):
    with pytest.raises(ValueError, match="times"):
        bvh.loads(SIMPLE).sample(times)


def test_sample_shapes_and_edges():
    motion = bvh.loads(SIMPLE)
    rotations, translations = motion.sample(0.25)
    assert rotations.shape == (4,) and translations.shape == (4, 3)
    rotations, translations = motion.sample(np.zeros((2, 3)))
    assert rotations.shape == (2, 3, 4) and translations.shape == (2, 3, 4, 3)
    for times in ([], np.zeros(0)):
        assert motion.sample(times)[0].shape == (0, 4)
    far = motion.sample([-1e300, 1e300])  # clamped to the first and last frames
    assert_allclose(far[1], motion.translations[[0, -1]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # times / frame time overflows float64: no warning
        huge = motion.sample(np.finfo(float).max)
    assert_allclose(huge[1], motion.translations[-1])
    one = bvh.loads(broken("Frames: 2", "Frames: 1").rsplit("\n", 2)[0] + "\n")
    assert_allclose(one.sample([0.0, 3.0])[1], one.translations[[0, 0]])


# ---- writing ------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(TEST_TEXTS))
def test_load_save_is_the_identity_on_every_shipped_and_test_file(name, tmp_path):
    motion = bvh.loads(TEST_TEXTS[name])
    bvh.save(tmp_path / "again.bvh", motion)
    again = bvh.load(tmp_path / "again.bvh")
    assert_same_motion(again, motion)
    assert_same_motion(bvh.loads(bvh.dumps(again)), motion)


def frame_values(text: str) -> np.ndarray:
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.split()[:2] == ["Frame", "Time:"])
    return np.array([line.split() for line in lines[start + 1 :] if line.strip()], float)


def test_save_keeps_every_channel_continuous():
    """The CMU excerpt's channels step ≤ 47° between frames; re-wrapped, the root stepped 359°."""
    text = (data.HERE / "cmu_01_01_excerpt.bvh").read_text()
    before, after = frame_values(text), frame_values(bvh.dumps(bvh.loads(text)))
    assert np.abs(np.diff(before, axis=0)).max() < 47
    assert np.abs(np.diff(after, axis=0)).max() < 47
    assert_allclose(after, before, atol=1e-9)  # the very same channel values, here


def test_save_unwraps_a_steady_spin():
    """Three turns about z in 121 frames: written as 0° … 1080°, not a saw-tooth."""
    spin = np.linspace(0, 1080, 121)
    root = Quaternion.from_axis_angle([0, 0, 1], spin, degrees=True)
    motion = spun(root, ("Zrotation", "Xrotation", "Yrotation"))
    values = frame_values(bvh.dumps(motion))
    assert_allclose(values[:, 0], spin, atol=1e-9)
    assert_allclose(values[:, 1:], 0, atol=1e-9)


@settings(max_examples=100, deadline=None)
@given(
    st.sampled_from(["ZXY", "XYZ", "YZX", "ZYX"]),
    st.tuples(st.floats(-179, 179), st.floats(-85, 85), st.floats(-179, 179)),
    st.lists(st.tuples(*[st.floats(-10, 10)] * 3), min_size=1, max_size=60),
)
def test_save_writes_a_smooth_euler_path_back_as_it_was(order, start, steps):
    """Steps ≤ 10° per channel, the middle angle free to pass ±90° (frames within 3° of the
    lock dropped): the written channels are the path itself, not a re-wrapped or flipped one.
    """
    path = np.cumsum([start, *steps], axis=0)
    path = path[np.abs((path[:, 1] % 180) - 90) > 3]
    rotations = Quaternion.from_euler(path, order, degrees=True)
    values = frame_values(bvh.dumps(spun(rotations, tuple(f"{a}rotation" for a in order))))
    assert_allclose(values, path, atol=1e-8)


def spun(root: Quaternion, channels: tuple[str, ...]) -> bvh.Motion:
    """A one-joint motion with the given root rotations."""
    skeleton = Skeleton(["root"], [-1], [[0, 0, 0]])
    frames = root.shape[0]
    return bvh.Motion(skeleton, root[:, None], np.zeros((frames, 1, 3)), 0.1, [channels], [False])


def test_one_and_two_channel_joints_past_the_principal_range():
    """Y then X with Y past 90°: the second Euler solution is the one the channels hold."""
    y, x = np.linspace(60, 200, 15), np.linspace(-40, 30, 15)
    turns = Quaternion.from_axis_angle([0, 1, 0], y, degrees=True)
    turns = turns * Quaternion.from_axis_angle([1, 0, 0], x, degrees=True)
    values = frame_values(bvh.dumps(spun(turns, ("Yrotation", "Xrotation"))))
    assert_allclose(values, np.stack([y, x], axis=1), atol=1e-9)
    z = np.linspace(-170, 500, 30)
    one = Quaternion.from_axis_angle([0, 0, 1], z, degrees=True)
    assert_allclose(frame_values(bvh.dumps(spun(one, ("Zrotation",))))[:, 0], z - 0, atol=1e-9)


def motion_with(**changes) -> bvh.Motion:
    motion = bvh.loads(SIMPLE)
    for key, value in changes.items():
        setattr(motion, key, value)
    return motion


def nan_translation() -> bvh.Motion:
    motion = bvh.loads(SIMPLE)
    motion.translations[1, 0, 2] = np.nan
    return motion


def renamed(name: str) -> bvh.Motion:
    motion = bvh.loads(SIMPLE)
    motion.skeleton.names[3] = name
    return motion


def rotated_joint(j: int, q: Quaternion) -> bvh.Motion:
    motion = bvh.loads(SIMPLE)
    array = motion.rotations.array.copy()
    array[1, j] = q.array
    motion.rotations = Quaternion(array)
    return motion


def moved_joint(j: int, axis: int) -> bvh.Motion:
    motion = bvh.loads(SIMPLE)
    motion.translations[1, j, axis] += 0.5
    return motion


@pytest.mark.parametrize(
    "make, message",
    [
        (nan_translation, "translations must be finite"),
        (lambda: motion_with(frame_time=float("nan")), "positive finite frame_time"),
        (lambda: motion_with(frame_time=0.0), "positive finite frame_time"),
        (lambda: motion_with(frame_time=-0.5), "positive finite frame_time"),
        (lambda: motion_with(frame_time="0.5"), "positive finite frame_time"),
        (lambda: motion_with(frame_time=True), "positive finite frame_time"),
        (lambda: renamed("Left\nArm"), "no tabs, newlines"),
        (lambda: renamed(""), "non-empty"),
        (lambda: renamed(" Arm"), "spaces at either end"),
        (lambda: renamed("Left\tArm"), "no tabs"),
        (lambda: renamed("Left  Arm"), "single spaces"),
        (lambda: motion_with(end_sites=[False, False, True, True]), "End Site: expected no chan"),
        (lambda: motion_with(end_sites=[False, False, False, False]), None),  # fine: a JOINT
        (lambda: motion_with(end_sites=[False, False, 1, False]), "True or False"),
        (
            lambda: motion_with(channels=[("Xrotation",), (), (), ()]),
            "Hips.*translation along X in frame 0",
        ),
        (lambda: motion_with(channels=[("Xposition",) * 2, (), (), ()]), "distinct channels"),
        (lambda: motion_with(channels=[("Wrotation",), (), (), ()]), "distinct channels"),
        (lambda: motion_with(channels=[()] * 3), "channels and end_sites for each of the 4"),
        (lambda: motion_with(skeleton="Hips"), "Skeleton"),
        (lambda: motion_with(rotations=Quaternion.identity((3, 4))), "translations"),
        (lambda: rotated_joint(1, Quaternion(0, 0, 0, 0)), "joint 'mixamorig:Left Leg.001' in"),
        (lambda: rotated_joint(2, Quaternion(0, 1, 0, 0)), "'mixamorig:Left Leg.001_end'.*180°"),
        (lambda: moved_joint(2, 1), "'mixamorig:Left Leg.001_end'.*along Y in frame 1"),
        (lambda: moved_joint(3, 0), None),  # Arm has an Xposition channel
    ],
)
def test_save_checks_before_writing(make, message, tmp_path):
    path = tmp_path / "out.bvh"
    if message is None:
        bvh.save(path, make())
        return
    with pytest.raises((ValueError, TypeError), match=message):
        bvh.save(path, make())
    assert not path.exists()
    path.write_text("an older file")
    with pytest.raises((ValueError, TypeError), match=message):
        bvh.save(path, make())
    assert path.read_text() == "an older file"  # left as it was


def test_save_refuses_rotations_its_channels_cannot_hold(tmp_path):
    q = Quaternion.from_euler([10, 20, 30], "ZXY", degrees=True)
    with pytest.raises(ValueError, match=r"'root'.*frame 1 is 30° away .* Z X"):
        bvh.save(
            tmp_path / "x.bvh",
            spun(
                Quaternion(np.stack([Quaternion.identity().array, q.array])),
                ("Zrotation", "Xrotation"),
            ),
        )
    assert not (tmp_path / "x.bvh").exists()


def test_save_refuses_frames_without_channels():
    """Their frame lines would be blank, and readers skip blank lines."""
    motion = spun(Quaternion.identity(3), ())
    with pytest.raises(ValueError, match="3 frames but no channels"):
        bvh.dumps(motion)
    motion = spun(Quaternion.identity(0), ())
    assert_same_motion(bvh.loads(bvh.dumps(motion)), motion)


def test_save_refuses_joints_out_of_depth_first_order():
    skeleton = Skeleton(["a", "b", "c", "d"], [-1, 0, 0, 1], np.ones((4, 3)))
    motion = bvh.Motion(
        skeleton,
        Quaternion.identity((0, 4)),
        np.broadcast_to(skeleton.offsets, (0, 4, 3)),
        0.1,
        [()] * 4,
        [False] * 4,
    )
    with pytest.raises(ValueError, match="'d': BVH lists joints depth first"):
        bvh.dumps(motion)


def test_save_writes_end_site_names_that_load_reads_back():
    motion = bvh.loads(SIMPLE)
    motion.skeleton.names[2] = "Toe"
    with pytest.raises(ValueError, match="End Site 'Toe' would be read back as 'mixamorig"):
        bvh.dumps(motion)
    motion.end_sites[2] = False  # a joint with no channels keeps any name
    assert bvh.loads(bvh.dumps(motion)).skeleton.names[2] == "Toe"


# ---- generated skeletons and channel layouts ----------------------------------------------------

NAME = st.text(st.sampled_from("abAB:._-1 "), min_size=1, max_size=6).map(
    lambda s: " ".join(s.split()) or "j"
)


@st.composite
def bvh_file(draw) -> str:
    """BVH text of a random tree, channel layout and clip, written here (not by ``save``)."""
    count = draw(st.integers(1, 7))
    names = draw(st.lists(NAME, min_size=count, max_size=count, unique=True))
    lines, chain, columns = ["HIERARCHY"], [], 0
    for j, name in enumerate(names):
        depth = draw(st.integers(1, len(chain))) if chain else 0
        while len(chain) > depth:
            chain.pop()
            lines.append("}")
        positions = draw(st.permutations(list(bvh._POSITIONS)))[: draw(st.integers(0, 3))]
        rotations = draw(st.permutations(list(bvh._ROTATIONS)))[: draw(st.integers(0, 3))]
        channels = draw(st.permutations(positions + rotations))
        lines += [
            ("JOINT " if j else "ROOT ") + name,
            "{",
            "OFFSET "
            + " ".join(
                draw(
                    st.lists(
                        st.sampled_from(["0", "1.5", "-2", "1e-3", "40"]), min_size=3, max_size=3
                    )
                )
            ),
        ]
        if channels or draw(st.booleans()):
            lines.append(" ".join(["CHANNELS", str(len(channels)), *channels]))
        columns += len(channels)
        if draw(st.booleans()):
            lines += ["End Site", "{", "OFFSET 0 1 0", "}"]
        chain.append(j)
    lines += ["}"] * len(chain)
    frames = draw(st.integers(0, 4 if columns else 0))  # no channels: blank frame lines
    value = st.floats(-720, 720, allow_nan=False).map(lambda v: f"{v:.6g}")
    rows = [
        " ".join(draw(st.lists(value, min_size=columns, max_size=columns))) for _ in range(frames)
    ]
    time = draw(st.sampled_from(["0.0333333", "0.008333", "1", "2.5e-2"]))
    return "\n".join([*lines, "MOTION", f"Frames: {frames}", f"Frame Time: {time}", *rows])


@settings(max_examples=150, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(bvh_file())
def test_load_save_is_the_identity_on_generated_files(text):
    motion = bvh.loads(text)
    assert_same_motion(bvh.loads(bvh.dumps(motion)), motion)


# ---- hostile input: the public functions given random shapes, dtypes and values -----------------

SIX = """HIERARCHY
ROOT a
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT b
  {
    OFFSET 0 1 0
    CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation
  }
}
MOTION
Frames: 3
Frame Time: 0.25
0 0 0 0 0 0 0 1 0 0 0 0
1 2 3 90 0 0 0 1 0 0 90 0
-1 0 5 180 45 0 0 2 0 30 0 0
"""
NONSENSE = st.one_of(
    ODD, FLOATS, arrays_of(ANY_SHAPE), st.lists(st.one_of(ODD, FLOATS), max_size=4)
)


@settings(max_examples=300, deadline=None)
@given(NONSENSE)
def test_sample_at_any_times_is_finite_or_a_clear_error(times):
    motion = bvh.loads(SIX)
    sampled = attempt(motion.sample, times)
    if sampled is None:
        return
    rotations, translations = sampled
    shape = np.shape(times)
    assert rotations.shape == (*shape, 2) and translations.shape == (*shape, 2, 3)
    assert_allclose(rotations.norm(), 1, atol=1e-14)
    with np.errstate(over="ignore"):  # beyond float64: inf, clamped to the last frame
        position = np.asarray(times, float) / motion.frame_time  # linear between frames:
    for j, axis in np.ndindex(2, 3):
        expected = np.interp(position, np.arange(3), motion.translations[:, j, axis])
        assert_allclose(translations[..., j, axis], expected, atol=1e-12)


@settings(max_examples=200, deadline=None)
@given(st.one_of(NONSENSE, st.text(max_size=40), st.binary(max_size=10)))
def test_loads_of_any_input_is_finite_or_a_clear_error(text):
    attempt(lambda: bvh.loads(text).world_positions())  # finite positions or a documented error


@settings(max_examples=300, deadline=None)
@given(
    st.sampled_from(
        ["rotations", "translations", "frame_time", "channels", "end_sites", "skeleton"]
    ),
    st.one_of(NONSENSE, arrays_of(st.sampled_from([(3, 2, 4), (3, 2, 3), (3, 1, 4), (2,)]))),
)
def test_dumps_of_nonsense_in_any_field_round_trips_or_is_a_clear_error(field, value):
    """Nonsense in any field: an error, or a file that loads back to the same motion."""
    motion = bvh.loads(SIX)
    setattr(motion, field, value)
    saved = attempt(lambda: (bvh.loads(bvh.dumps(motion)), motion.world_positions()))
    if saved is None:
        return
    again, expected = saved
    assert_allclose(again.world_positions(), expected, atol=1e-9 * (1 + np.abs(expected).max()))
    assert again.frame_time == motion.frame_time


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


# ---- every malformed-file message, with its line ------------------------------------------------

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


# ---- what save refuses, in full -----------------------------------------------------------------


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


# ---- the Euler solution chosen frame by frame ---------------------------------------------------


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
