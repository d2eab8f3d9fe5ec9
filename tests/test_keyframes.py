"""Key-frame tracks and clips (issue 13): keys reproduced, continuity as promised, clips,
conversions with BVH, key reduction, bad input, hostile input."""

from __future__ import annotations

import functools

import ipywidgets
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from qanim import bvh, characters, data
from qanim.joints import Joint
from qanim.keyframes import (
    ROTATION_KINDS,
    VALUE_KINDS,
    Clip,
    RotationTrack,
    ValueTrack,
    ease_in_out,
    fit,
    frame_times,
    tcb_tangents,
)
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton
from tests.frontend import all_widgets, from_page
from tests.hostile import (
    BAD_NUMBERS,
    anything,
    assert_keeps_copies,
    assert_names,
    attempt,
    caller_arrays,
)

TIMES = np.array([0.0, 0.4, 1.5, 2.0, 3.2])
RNG = np.random.default_rng(9)
KEYS = Quaternion.random(5, rng=RNG)
VALUES = RNG.normal(size=(5, 3))

C1_ROTATION = {"squad", "bezier"}
C1_VALUE = {"hermite", "catmull-rom", "bezier", "tcb"}


def _jump(f, knots, eps=1e-7):
    """Largest jump of ``f`` across the interior knots (values just before vs just after)."""
    return max(np.abs(np.asarray(f(k + eps)) - np.asarray(f(k - eps))).max() for k in knots)


def _value_track(kind: str) -> ValueTrack:
    tangents = RNG.normal(size=VALUES.shape) if kind == "hermite" else None
    return ValueTrack(TIMES, VALUES, kind, tangents=tangents, tension=0.3, bias=-0.2)


# ---- keys and continuity ------------------------------------------------------------------------


@pytest.mark.parametrize("kind", ROTATION_KINDS)
def test_rotation_tracks_reproduce_every_key(kind):
    track = RotationTrack(TIMES, KEYS, kind)
    assert np.allclose(track.evaluate(TIMES).angle_to(KEYS), 0.0, atol=1e-7)


@pytest.mark.parametrize("kind", VALUE_KINDS)
def test_value_tracks_reproduce_every_key(kind):
    assert np.allclose(_value_track(kind).evaluate(TIMES), VALUES, atol=1e-12)


@pytest.mark.parametrize("kind", ROTATION_KINDS)
def test_rotation_continuity_is_as_promised(kind):
    track = RotationTrack(TIMES, KEYS, kind)
    inner = TIMES[1:-1]
    position = _jump(lambda t: track.evaluate(t).canonical().array, inner)
    velocity = _jump(lambda t: track.evaluate(t, nu=1), inner)
    if kind == "step":
        assert position > 0.1  # it jumps at the keys
    else:
        assert position < 1e-5
    if kind in C1_ROTATION:
        assert velocity < 1e-3
    elif kind == "slerp":
        assert velocity > 0.1  # a kink at every interior key


@pytest.mark.parametrize("kind", VALUE_KINDS)
def test_value_continuity_is_as_promised(kind):
    track = _value_track(kind)
    inner = TIMES[1:-1]
    position = _jump(track.evaluate, inner)
    velocity = _jump(lambda t: track.evaluate(t, nu=1), inner)
    assert (position > 0.1) if kind == "step" else (position < 1e-5)
    if kind in C1_VALUE:
        assert velocity < 1e-3
    elif kind == "linear":
        assert velocity > 0.1


@pytest.mark.parametrize("kind", ["bezier", "tcb"])
def test_value_derivative_matches_finite_differences(kind):
    track = _value_track(kind)
    t = np.linspace(0.05, 3.15, 50)
    h = 1e-6
    numeric = (track.evaluate(t + h) - track.evaluate(t - h)) / (2 * h)
    assert np.allclose(track.evaluate(t, nu=1), numeric, atol=1e-5)


def test_tcb_continuity_makes_a_corner_and_zero_parameters_are_catmull_rom():
    even = np.arange(5.0)
    corner = ValueTrack(even, VALUES, "tcb", continuity=0.5)
    assert _jump(lambda t: corner.evaluate(t, nu=1), even[1:-1]) > 0.05
    plain = ValueTrack(even, VALUES, "tcb")
    catmull = ValueTrack(even, VALUES, "catmull-rom")
    t = np.linspace(0, 4, 41)
    assert np.allclose(plain.evaluate(t), catmull.evaluate(t))
    incoming, outgoing = tcb_tangents(VALUES, even, tension=1.0)
    assert np.allclose(incoming, 0) and np.allclose(outgoing, 0)


@settings(max_examples=50)
@given(
    st.lists(st.floats(-2.0, 1.0), min_size=1, max_size=6),
    st.integers(0, 2**32 - 1),
)
def test_tcb_with_zero_parameters_is_catmull_rom_on_uneven_times(exponents, seed):
    """Kochanek and Bartels' adjustment for uneven spacing: TCB(0, 0, 0) is the Catmull–Rom
    curve of the same keys on any key times (durations 0.01 to 10, so up to 10³ apart),
    slopes and curve alike. Before the adjustment, chapter 09's times put them 11° apart."""
    times = np.r_[0.0, np.cumsum(10.0 ** np.array(exponents))]
    values = np.random.default_rng(seed).normal(scale=50.0, size=(len(times), 2))
    plain = ValueTrack(times, values, "tcb")
    catmull = ValueTrack(times, values, "catmull-rom")
    incoming, outgoing = tcb_tangents(values, times)
    tangents = catmull.evaluate(times, nu=1)  # a C¹ curve's slopes at its keys
    assert np.allclose(incoming, tangents) and np.allclose(outgoing, tangents)
    t = np.linspace(times[0], times[-1], 201)
    assert np.allclose(plain.evaluate(t), catmull.evaluate(t), atol=1e-9)
    assert np.allclose(plain.evaluate(t, nu=1), catmull.evaluate(t, nu=1), atol=1e-6)


def test_bezier_handles_are_editable_and_broken_tangents_make_a_corner():
    flat = np.zeros_like(VALUES)
    track = ValueTrack(TIMES, VALUES, "bezier", tangents=flat)
    after, before = track.handles()
    assert np.allclose(after, VALUES) and np.allclose(before, VALUES)
    broken = ValueTrack(TIMES, VALUES, "bezier", tangents=flat, out_tangents=flat + 1.0)
    assert _jump(lambda t: broken.evaluate(t, nu=1), TIMES[1:-1]) > 0.5
    with pytest.raises(ValueError, match="no Bézier handles"):
        ValueTrack(TIMES, VALUES, "linear").handles()


def test_a_single_key_is_a_constant():
    track = RotationTrack([1.0], KEYS[:1], "squad")
    assert np.allclose(track.evaluate([0, 5]).angle_to(KEYS[0]), 0)
    assert np.allclose(track.evaluate([0, 5], nu=1), 0)
    assert np.allclose(ValueTrack([1.0], [[1, 2, 3]]).evaluate([0, 9]), [[1, 2, 3]] * 2)


# ---- editing ------------------------------------------------------------------------------------


def test_key_edits_return_new_tracks():
    track = RotationTrack(TIMES, KEYS, "squad")
    q = Quaternion.from_axis_angle([0, 0, 1], 1.0)
    added = track.set_key(1.0, q)
    assert len(added) == 6 and len(track) == 5  # the original is unchanged
    assert np.isclose(added.evaluate(1.0).angle_to(q), 0)
    replaced = added.set_key(1.0, KEYS[0])
    assert len(replaced) == 6 and np.isclose(replaced.evaluate(1.0).angle_to(KEYS[0]), 0)
    moved = track.move_key(0, 5.0)
    assert np.allclose(moved.times, [0.4, 1.5, 2.0, 3.2, 5.0])
    assert np.isclose(moved.evaluate(5.0).angle_to(KEYS[0]), 0)
    removed = track.remove_key(-1)
    assert np.allclose(removed.times, TIMES[:-1])


def test_value_key_edits_keep_tangents_and_parameters_per_key():
    track = ValueTrack(TIMES, VALUES, "tcb", tension=[0, 0.1, 0.2, 0.3, 0.4])
    added = track.set_key(1.0, [1, 1, 1])
    assert np.allclose(added.tension, [0, 0.1, 0, 0.2, 0.3, 0.4])
    assert np.allclose(added.evaluate(1.0), [1, 1, 1])
    hermite = ValueTrack(TIMES, VALUES, "hermite", tangents=VALUES)
    assert np.allclose(hermite.remove_key(0).tangents, VALUES[1:])
    with pytest.raises(ValueError, match=r"two keys at time 1\.5"):
        track.move_key(0, 1.5)
    with pytest.raises(ValueError, match="only key"):
        ValueTrack([0.0], [1.0]).remove_key(0)
    with pytest.raises(ValueError, match="out of range"):
        track.remove_key(5)
    with pytest.raises(ValueError, match="shape"):
        track.set_key(9.0, [1, 2])


# ---- clips --------------------------------------------------------------------------------------


def _arm_clip() -> Clip:
    arm = characters.arm()
    return Clip(
        arm,
        {
            "shoulder": RotationTrack.from_euler(
                [0, 1, 2.5], [[0, 0, 0], [40, -30, 0], [0, 10, 20]]
            ),
            "elbow": ValueTrack([0.5, 2.0], np.radians([[-10], [-120]]), "hermite"),
            "wrist": RotationTrack([0.0, 0.7, 1.3, 2.0], Quaternion.random(4, rng=RNG), "slerp"),
        },
    )


def test_clip_sampling_reproduces_keys_with_independent_key_times():
    clip = _arm_clip()
    times = clip.key_times()
    assert not np.array_equal(times["shoulder"], times["wrist"])  # per-joint key times
    for name, track in clip.tracks.items():
        j = clip.skeleton.index(name)
        got = clip.sample(track.times)[0][:, j]
        expected = (
            track.keys
            if isinstance(track, RotationTrack)
            else clip.skeleton.joints[j].rotation(track.values)
        )
        assert np.allclose(got.angle_to(expected), 0, atol=1e-7), name
    rotations, root = clip.sample(np.zeros((2, 3)))
    assert rotations.shape == (2, 3, 4) and root.shape == (2, 3, 3)
    assert np.allclose(rotations[..., 3].angle(), 0)  # the untracked fingertip: rest pose
    assert np.allclose(root, clip.skeleton.offsets[0])


def test_clip_sampling_agrees_with_each_track_for_every_kind():
    # a clip evaluates all tracks of one kind in one call; it must equal each track's own
    skeleton = characters.humanoid()
    names = [n for n, joint in zip(skeleton.names, skeleton.joints, strict=True) if joint.dof]
    kinds = [*ROTATION_KINDS, "one key"]
    tracks = {}
    for k, name in enumerate(names):
        kind = kinds[k % len(kinds)]
        n = 1 if kind == "one key" else int(RNG.integers(2, 6))
        times = np.sort(RNG.choice(np.linspace(0, 4, 41), n, replace=False))
        keys = Quaternion.random(n, rng=RNG)
        tracks[name] = RotationTrack(times, keys, "squad" if kind == "one key" else kind)
    clip = Clip(skeleton, tracks, duration=4.0)
    t = np.linspace(-0.5, 4.5, 77).reshape(7, 11)
    rotations = clip.sample(t)[0]
    for name, track in tracks.items():
        expected = track.evaluate(np.clip(t, 0, 4))
        assert np.allclose(rotations[..., skeleton.index(name)].angle_to(expected), 0, atol=1e-7)


def test_a_key_on_one_joint_leaves_the_others_unchanged():
    clip = _arm_clip()
    t = np.linspace(0, 2.5, 60)
    before = clip.sample(t)[0]
    edited = clip.with_track("wrist", clip.tracks["wrist"].set_key(1.0, Quaternion.identity()))
    after = edited.sample(t)[0]
    wrist = clip.skeleton.index("wrist")
    others = [j for j in range(4) if j != wrist]
    assert np.allclose(after.array[:, others], before.array[:, others])
    assert not np.allclose(after.array[:, wrist], before.array[:, wrist])


def test_looping_and_clamping():
    clip = _arm_clip()
    looped = Clip(clip.skeleton, clip.tracks, duration=2.5, loop=True)
    t = np.array([0.3, 1.1])
    assert np.allclose(looped.sample(t + 2.5)[0].array, clip.sample(t)[0].array)
    assert np.allclose(clip.sample(99.0)[0].array, clip.sample(2.5)[0].array)


def test_ease_in_out_retiming_keeps_the_ends_and_slows_the_start():
    clip = _arm_clip()
    eased = clip.retimed(ease_in_out(5.0, clip.duration))
    assert eased.duration == 5.0
    assert np.allclose(eased.sample(0.0)[0].array, clip.sample(0.0)[0].array)
    assert np.allclose(eased.sample(5.0)[0].array, clip.sample(2.5)[0].array)
    timing = ease_in_out(5.0, 2.5)
    assert np.isclose(timing.evaluate(0.0, nu=1), 0) and np.isclose(
        timing.evaluate(2.5, nu=1), 0.75
    )
    doubled = clip.retimed(lambda t: t / 2)
    assert np.allclose(doubled.sample(2.0)[0].array, clip.sample(1.0)[0].array)


# ---- conversions -------------------------------------------------------------------------------


@pytest.mark.parametrize("tolerance", [0.5, 2.0, 5.0])
def test_key_reduction_of_mocap_stays_within_its_tolerance(tolerance):
    motion = data.cmu_01_01()
    reduced = fit(motion, tolerance)
    t = np.arange(motion.n_frames) * motion.frame_time
    rotations = reduced.clip.sample(t)[0]
    error = np.degrees(rotations.angle_to(motion.rotations))
    assert error.max() <= tolerance + 1e-9
    assert np.allclose(error.max(axis=0), list(reduced.errors.values()))
    assert reduced.keys_kept < 0.5 * motion.n_frames * len(motion.skeleton)


def test_looser_tolerance_keeps_fewer_keys():
    motion = data.cmu_01_01()
    kept = [fit(motion, tol).keys_kept for tol in (0.5, 2.0, 8.0)]
    assert kept[0] > kept[1] > kept[2]


# ---- what the caller passed in ------------------------------------------------------------------

TRACK_BUILDS = {
    "RotationTrack": lambda t, v: RotationTrack(t, v, "squad"),
    "ValueTrack": lambda t, v: ValueTrack(t, v, "catmull-rom"),
    "ValueTrack bezier": lambda t, v, m, o: ValueTrack(t, v, "bezier", tangents=m, out_tangents=o),
    "ValueTrack tcb": lambda t, v, a, b, c: ValueTrack(
        t, v, "tcb", tension=a, continuity=b, bias=c
    ),
}


@pytest.mark.parametrize("name", TRACK_BUILDS)
@given(caller_arrays(width=4))
def test_tracks_keep_copies_of_the_callers_arrays(name, arrays):
    """Issue 25: a ValueTrack kept the caller's times (editing them left the track with
    unsorted times, never re-checked), and building froze the caller's array. Any caller
    arrays of times, keys, tangents and TCB parameters: they stay writable, and editing them
    changes nothing in the track; ``tcb_tangents`` leaves them writable too."""
    times, values = arrays
    n = len(times)
    extra = {
        "ValueTrack bezier": (values[::-1].copy(), values.copy()),
        "ValueTrack tcb": tuple(np.linspace(-0.5, 0.5, n) * k for k in (1.0, -0.5, 0.25)),
    }.get(name, ())
    t = np.linspace(times[0] - 1, times[-1] + 1, 17)
    assert_keeps_copies(tcb_tangents, lambda result: (), values.copy(), times.copy())
    assert_keeps_copies(
        TRACK_BUILDS[name],
        lambda track: (track.times, track.evaluate(t), track.evaluate(t, nu=1)),
        times,
        values,
        *extra,
    )


def test_a_clips_tracks_cannot_be_replaced_behind_its_back():
    """Issue 25: ``clip.tracks`` was a plain dict: replacing or deleting an entry made
    ``sample`` raise KeyError. It is a read-only mapping, and the caller's dict is copied."""
    given_tracks = dict(_arm_clip().tracks)
    clip = Clip(characters.arm(), given_tracks)
    before = clip.sample([0.0, 1.2, 2.5])[0]
    with pytest.raises(TypeError):
        clip.tracks["elbow"] = given_tracks["shoulder"]
    with pytest.raises(TypeError):
        del clip.tracks["wrist"]
    given_tracks.pop("shoulder")
    given_tracks["fingertip"] = given_tracks["wrist"]
    assert np.array_equal(clip.sample([0.0, 1.2, 2.5])[0].array, before.array)
    assert set(clip.with_track("elbow", None).tracks) == {"shoulder", "wrist"}
    reduced = fit(data.sinusoidal(), 5.0)
    with pytest.raises(TypeError):
        reduced.keys["joint"] = 0


@settings(max_examples=30)
@given(
    st.one_of(
        st.floats(-5.0, 5.0).map(lambda c: (lambda t: c)),
        st.just(lambda t: np.asarray(t) / 2),
        st.just(lambda t: 0.5 * np.ones((2,) + np.shape(t))),
        st.just(lambda t: np.ravel(t)[:1]),
    ),
    st.lists(st.floats(0.0, 2.5), min_size=0, max_size=5),
)
def test_sampling_n_times_gives_n_poses_whatever_the_timing(timing, times):
    """Issue 25: ``clip.retimed(lambda t: 0.5).sample([0, .25, .5, 1])`` returned one pose,
    and a timing of the wrong count was broadcast silently. A timing that returns one clip
    time per playback time, or one number (a held pose), gives one pose per time; any
    other shape is a ValueError that says what was expected."""
    retimed = _arm_clip().retimed(timing)
    t = np.array(times)
    result = np.asarray(timing(t))
    if result.shape in ((), t.shape):
        rotations, root = retimed.sample(t)
        assert rotations.shape == (len(t), 4) and root.shape == (len(t), 3)
        held = retimed.base.sample(np.broadcast_to(np.clip(result, 0, 2.5), t.shape))[0]
        assert np.array_equal(rotations.array, held.array)
    else:
        with pytest.raises(ValueError, match="one clip time per playback time"):
            retimed.sample(t)


def test_the_default_root_tolerance_is_one_percent_of_the_longest_bone():
    """Issue 25: documented as 1 % of the largest offset, computed as 1 % of max(1, largest
    offset component). Now 1 % of the longest bone: the same capture in metres and in
    centimetres keeps the same root keys (before, metres got a tolerance 3.3 × too loose)."""
    motion = data.sinusoidal()
    bone = np.linalg.norm(motion.skeleton.offsets[1:], axis=-1).max()
    reduced = fit(motion, 5.0)
    explicit = fit(motion, 5.0, position_tolerance=0.01 * bone)
    assert reduced.root_error == explicit.root_error
    assert len(reduced.clip.root or []) == len(explicit.clip.root or [])
    capture = data.cmu_01_01()
    scaled = Skeleton(
        capture.skeleton.names, capture.skeleton.parents, 0.01 * capture.skeleton.offsets,
        capture.skeleton.joints,
    )
    in_metres = fit(
        bvh.Motion(scaled, capture.rotations, 0.01 * capture.translations,
                   capture.frame_time, capture.channels, capture.end_sites), 20.0
    )
    in_units = fit(capture, 20.0)
    assert len(in_metres.clip.root) == len(in_units.clip.root)
    assert np.isclose(in_metres.root_error, 0.01 * in_units.root_error)


@functools.cache
def _motion() -> bvh.Motion:
    return data.sinusoidal()


# what takes a number, the name its errors use, and which numbers it allows
NUMBER_ARGUMENTS = {
    "frame_times(duration)": (lambda x: frame_times(x, 30), "duration", "≥ 0"),
    "frame_times(fps)": (lambda x: frame_times(2.0, x), "fps", "> 0"),
    "ease_in_out(duration)": (lambda x: ease_in_out(x), "duration", "> 0"),
    "ease_in_out(clip_duration)": (lambda x: ease_in_out(1.0, x), "clip_duration", "≥ 0"),
    "Clip(duration)": (lambda x: Clip(characters.arm(), {}, duration=x), "duration", "≥ 0"),
    "fit(tolerance)": (lambda x: fit(_motion(), x), "tolerance", "≥ 0"),
    "fit(position_tolerance)": (
        lambda x: fit(_motion(), 5.0, position_tolerance=x), "position_tolerance", "≥ 0"
    ),
    "set_key(t)": (
        lambda x: RotationTrack(TIMES, KEYS).set_key(x, Quaternion.identity()), "key time", "any"
    ),
    "move_key(t)": (lambda x: ValueTrack(TIMES, VALUES).move_key(1, x), "key time", "any"),
    "remove_key(index)": (lambda x: ValueTrack(TIMES, VALUES).remove_key(x), "key index", "any"),
    "ValueTrack(tension)": (
        lambda x: ValueTrack(TIMES, VALUES, "tcb", tension=x), "tension", "any"
    ),
    "ValueTrack(bias)": (lambda x: ValueTrack(TIMES, VALUES, "tcb", bias=x), "bias", "any"),
    "evaluate(t)": (lambda x: ValueTrack(TIMES, VALUES).evaluate([0.5, x]), "t", "any"),
    "sample(t)": (lambda x: _arm_clip().sample(x), "t", "any"),
}
OUT_OF_RANGE = {"> 0": [0, -0.0, -1, -1e-300], "≥ 0": [-1, -1e-300, -(10**400)], "any": []}


@pytest.mark.parametrize("argument", NUMBER_ARGUMENTS)
@settings(max_examples=25)
@given(data=st.data())
def test_every_number_argument_refuses_bad_numbers_by_name(argument, data):
    """Issue 25: ``frame_times(inf, 30)`` raised OverflowError, ``frame_times(nan, 30)`` a
    conversion error, ``frame_times(-1, 30)`` returned nothing. For every public function
    and constructor of the key-frame module that takes a number: NaN, ±inf, booleans, text,
    None, complex, a list where one number is expected, and the negative or zero numbers it
    does not allow each give a ValueError or TypeError that names the argument."""
    call, name, allowed = NUMBER_ARGUMENTS[argument]
    bad = data.draw(BAD_NUMBERS | st.sampled_from([[1.0, 2.0], *OUT_OF_RANGE[allowed]]))
    if argument in ("evaluate(t)", "sample(t)") and isinstance(bad, list):
        return  # an array of times is what these take
    if bad is None and name in ("clip_duration", "position_tolerance"):
        return  # None: the default
    assert_names(lambda: call(bad), name)


def test_bad_durations_and_frame_rates_of_the_issue():
    for duration in (np.inf, np.nan, -1.0):
        with pytest.raises(ValueError, match=r"^duration must be (finite|one number ≥ 0)"):
            frame_times(duration, 30)
    with pytest.raises(ValueError, match=r"duration × fps is 3e\+301 frames .* at most"):
        frame_times(1e300, 30)
    assert np.array_equal(frame_times(0, 30), [0.0])  # a still pose: one frame
    empty = bvh.Motion(
        _motion().skeleton, _motion().rotations[:0], _motion().translations[:0], 0.1,
        _motion().channels, _motion().end_sites,
    )
    with pytest.raises(ValueError, match="the motion has no frames"):
        fit(empty)
    with pytest.raises(TypeError, match=r"motion must be a qanim\.bvh\.Motion"):
        fit(_arm_clip())


# ---- bad input ----------------------------------------------------------------------------------


def test_bad_tracks_raise_value_errors_that_name_the_problem():
    with pytest.raises(ValueError, match=r"two keys at time 0.4 \(keys 1 and 2\)"):
        RotationTrack([0.0, 0.4, 0.4], KEYS[:3])
    with pytest.raises(ValueError, match="empty"):
        RotationTrack([], Quaternion.identity(0))
    with pytest.raises(ValueError, match="empty"):
        ValueTrack([], [])
    with pytest.raises(ValueError, match="must increase"):
        ValueTrack([1.0, 0.0], [1.0, 2.0])
    with pytest.raises(ValueError, match="unknown RotationTrack kind 'linear'"):
        RotationTrack(TIMES, KEYS, "linear")
    with pytest.raises(ValueError, match="one quaternion key per key time"):
        RotationTrack(TIMES, KEYS[:3])
    with pytest.raises(ValueError, match="tension must lie"):
        ValueTrack(TIMES, VALUES, "tcb", tension=2.0)


def test_more_bad_input_is_named():
    with pytest.raises(ValueError, match="nu must be 0"):
        RotationTrack(TIMES, KEYS, "step").evaluate(0.5, nu=2)
    with pytest.raises(ValueError, match="nu must be 0"):
        ValueTrack([0.0], [1.0]).evaluate(0.5, nu=True)
    with pytest.raises(ValueError, match="motion's joints"):
        fit(data.sinusoidal(), skeleton=characters.arm())
    clip = _arm_clip()
    with pytest.raises(ValueError, match="one number per key"):
        clip.retimed(ValueTrack([0.0, 1.0], [[0.0, 1.0], [1.0, 0.0]]))
    incoming, _ = tcb_tangents([0, 1, 0], [0, 1, 2], tension=[0, 0.5, 1])
    assert np.allclose(incoming, [1, 0, 0])  # tension 1 at the last key: at rest
    with pytest.raises(ValueError, match="N ≥ 2 values"):
        tcb_tangents([0, 1], [0, 1, 2])


def test_bad_clips_raise_value_errors_that_name_the_joint():
    arm = characters.arm()
    track = RotationTrack([0.0, 1.0], KEYS[:2])
    with pytest.raises(ValueError, match="no joint named 'knee'"):
        Clip(arm, {"knee": track})
    with pytest.raises(ValueError, match="'fingertip' is fixed"):
        Clip(arm, {"fingertip": track})
    with pytest.raises(ValueError, match=r"'elbow' is a hinge joint with 1 DOF.*\(N, 1\)"):
        Clip(arm, {"elbow": ValueTrack([0.0, 1.0], np.zeros((2, 3)))})
    with pytest.raises(ValueError, match="root track"):
        Clip(arm, {}, ValueTrack([0.0, 1.0], [0.0, 1.0]))
    with pytest.raises(ValueError, match="needs a duration"):
        Clip(arm, {})
    with pytest.raises(TypeError, match="RotationTrack or ValueTrack"):
        Clip(arm, {"shoulder": "wave"})


def test_hinge_angle_tracks_turn_about_the_hinge():
    skeleton = Skeleton(
        ["a", "b"],
        [-1, 0],
        [[0, 0, 0], [1, 0, 0]],
        [Joint.fixed(), Joint.hinge("Z", -90, 90, degrees=True)],
    )
    clip = Clip(skeleton, {"b": ValueTrack([0.0, 1.0], [[0.0], [np.pi / 2]], "linear")})
    q = clip.sample(0.5)[0][1]
    assert np.allclose(q.array, Quaternion.from_axis_angle([0, 0, 1], np.pi / 4).array)


# ---- hostile input ------------------------------------------------------------------------------


@settings(max_examples=150)
@given(times=anything(), values=anything(), t=anything(), kind=st.sampled_from(VALUE_KINDS))
def test_value_tracks_refuse_junk_with_value_or_type_errors(times, values, t, kind):
    track = attempt(ValueTrack, times, values, kind)
    if track is not None:
        attempt(track.evaluate, t)  # a finite result, or a ValueError/TypeError


@settings(max_examples=150)
@given(times=anything(), keys=anything(4), t=anything(), kind=st.sampled_from(ROTATION_KINDS))
def test_rotation_tracks_refuse_junk_with_value_or_type_errors(times, keys, t, kind):
    track = attempt(RotationTrack, times, keys, kind)
    if track is not None:
        result = attempt(track.evaluate, t)
        if result is not None:
            assert np.allclose(np.linalg.norm(result.array, axis=-1), 1)


@settings(max_examples=80)
@given(t=anything(), duration=anything(), loop=st.booleans())
def test_clips_refuse_junk_times_with_value_or_type_errors(t, duration, loop):
    clip = attempt(lambda: Clip(characters.arm(), _arm_clip().tracks, duration=duration, loop=loop))
    if clip is not None:
        attempt(clip.sample, t)  # finite rotations and translation, or a ValueError/TypeError


# ---- player, key editor, export (qanim.viz.player) ----------------------------------------------


@pytest.fixture(scope="module")
def player_module():
    pytest.importorskip("pyvista")
    from qanim.viz import player

    return player


def test_export_writes_gif_and_mp4_with_the_right_frames_and_size(player_module, tmp_path):
    import imageio.v3 as iio

    clip = _arm_clip()  # 2.5 s
    gif = player_module.export(clip, tmp_path / "arm.gif", fps=8, size=(160, 120), progress=False)
    mp4 = player_module.export(clip, tmp_path / "arm.mp4", fps=8, size=(160, 120), progress=False)
    frames = len(clip.frame_times(8))
    assert frames == 21
    assert iio.imread(gif).shape == (frames, 120, 160, 3)
    assert iio.imread(mp4, plugin="FFMPEG").shape == (frames, 120, 160, 3)
    with pytest.raises(ValueError, match="even width"):
        player_module.export(clip, tmp_path / "odd.mp4", size=(161, 120))
    with pytest.raises(ValueError, match=r"\.gif or \.mp4"):
        player_module.export(clip, tmp_path / "arm.avi")


def test_player_plays_clips_and_motions(player_module):
    clip = _arm_clip()
    player = player_module.Player(clip, fps=10, trails=["fingertip"], onion=True)
    assert player.slider.max == 25
    player.speed.value = 2.0
    assert player.playback.interval == 0.05
    explorer = player.explorer()
    player.slider.value = 12
    explorer.redraw()
    assert "t = 1.20 s" in explorer.views["time"].widget.value
    every = clip.world_positions(player.times).reshape(-1, 3)  # z up already: not turned
    centre = (every.min(axis=0) + every.max(axis=0)) / 2  # the middle of the whole clip
    assert np.allclose(player.frames[12], clip.world_positions(1.2) - centre)
    assert "text/html" in player._repr_mimebundle_()  # a static frame without a frontend
    keys = np.unique(np.concatenate(list(clip.key_times().values())))
    assert np.allclose(player.source.key_times, keys)
    (ghosts,) = [  # the faint skeletons: the mesh drawn in the ghosts' colour
        actor.mapper.dataset.points.reshape(2, 4, 3)
        for actor in player.scene.plotter.actors.values()
        if actor.prop.color == player_module.GHOST_COLOR
    ]
    for ghost, key in zip(ghosts, (1.0, 1.3), strict=True):  # at 1.2 s: the keys around it
        assert np.allclose(ghost, clip.world_positions(key) - centre)
    with pytest.raises(ValueError, match="expected a frame"):
        player.show_frame(26)
    with pytest.raises(TypeError, match="Animation"):
        player_module.Player("clip.bvh")
    motion = data.sinusoidal()
    assert player_module.Player(motion, fps=60).frames.shape == (motion.n_frames, 4, 3)


def test_playback_shows_the_frame_due_at_the_clock(player_module):
    """The frame due: from the origin at fps × speed, skipping frames the kernel missed,
    wrapping when looping and stopping at the end otherwise; a hand-moved slider restarts."""
    player = player_module.Player(_arm_clip(), fps=10)  # 26 frames
    playback = player.playback
    playback.button.value = True  # no event loop here: nothing is scheduled
    playback.restart(now=100.0)
    for now, frame in [(100.0, 0), (100.099, 0), (100.1, 1), (100.75, 7), (102.5, 25)]:
        playback.tick(now)
        assert player.slider.value == frame, now
    playback.tick(102.6)  # past the end, looping: frame 26 is frame 0 again
    assert player.slider.value == 0
    player.slider.value = 20  # moved by hand: playback continues from there
    playback.tick(103.0)
    assert player.slider.value == 20
    playback.tick(103.3)
    assert player.slider.value == 23
    playback.speed.value = 4.0  # 40 frames/s
    playback.restart(now=200.0)
    playback.loop.value = False
    playback.tick(200.05)
    assert player.slider.value == 25  # 23 + 2
    playback.tick(200.2)  # past the end, not looping: the last frame, and stop
    assert player.slider.value == 25 and not playback.button.value
    assert playback.frame_due(1e9) is None


def test_playback_waits_for_the_page_and_then_shows_the_frame_due(player_module):
    """While the view's stream is full (qanim.viz.flow: WINDOW frames the page has not drawn)
    the tick moves the slider to no new frame; once the page catches up, to the frame due at
    that time (not the next one in line); a page silent for STALL does not stop playback."""
    from qanim.viz.flow import STALL, WINDOW

    player = player_module.Player(_arm_clip(), fps=10)
    player.explorer()  # redraws the view on each frame (no event loop here: at once)
    view = player.view.widget
    view.send = lambda content, buffers=None: None  # to a page
    from_page(view, {"kind": "hello"})  # the page shows the view: the scene is 1
    stream, playback = view.stream, player.playback
    stream.acknowledge(1, now=0.0)
    playback.button.value = True
    playback.restart(now=0.0)
    for k in range(1, WINDOW + 2):  # frames 1 … WINDOW go; then the stream is full
        playback.tick(0.1 * k)
    assert (player.slider.value, stream.sent) == (WINDOW, 1 + WINDOW)
    assert playback.behind(0.1 * (WINDOW + 1))
    stream.acknowledge(stream.sent, now=0.1 * (WINDOW + 1))
    playback.tick(0.1 * (WINDOW + 3.5))  # caught up: the frame due now
    assert (player.slider.value, stream.sent) == (WINDOW + 3, 2 + WINDOW)
    heard = 0.1 * (WINDOW + 1)
    for k in range(4, 4 + WINDOW):  # WINDOW - 1 more go (one is unacknowledged)
        playback.tick(0.1 * (WINDOW + k))
    assert playback.behind(heard + STALL - 0.01) and player.slider.value == 2 * WINDOW + 2
    playback.tick(heard + STALL + 0.01)  # silent: frames go regardless
    assert player.slider.value == int((heard + STALL + 0.01) / 0.1 + 1e-9)


def test_playback_runs_on_the_event_loop_and_stops_on_pause(player_module):
    """With a running event loop (as in a kernel) Play advances the frames by the clock and
    the explorer redraws each; pause stops them."""
    import asyncio

    async def play() -> tuple[list[int], int, int, list[int]]:
        player = player_module.Player(_arm_clip(), fps=30)  # 76 frames, 2.5 s
        explorer = player.explorer()
        drawn: list[int] = []
        refresh = player.view.refresh
        player.view.refresh = lambda content=None: (
            drawn.append(player.slider.value), refresh(content)
        )
        seen: list[int] = []
        player.slider.observe(lambda change: seen.append(change["new"]), names="value")
        player.play.value = True
        await asyncio.sleep(0.6)
        assert player.view.widget.stream.asking, "playing: the page acknowledges frames"
        player.play.value = False
        await asyncio.sleep(0.05)
        assert not player.view.widget.stream.asking
        stopped = player.slider.value
        await asyncio.sleep(0.4)
        text = explorer.views["time"].widget.value
        assert f"frame {stopped}," in text
        return seen, stopped, player.slider.value, drawn

    seen, stopped, later, drawn = asyncio.run(play())
    assert seen == sorted(seen) and len(seen) >= 4, seen  # frames advanced, in order
    assert 4 <= stopped <= 20, stopped  # about 0.6 s at 30 fps (the machine may be slow)
    assert later == stopped  # paused: the slider stays put
    assert drawn[-1] == stopped  # the last frame drawn is the one paused on


def test_key_editor_adds_moves_and_deletes_keys_and_the_player_follows(player_module):
    clip = _arm_clip()
    player = player_module.Player(clip, fps=10)
    editor = player_module.KeyEditor(player, joint="wrist")
    assert list(editor.joint.options) == ["shoulder", "wrist"]  # the elbow has an angle track
    before = player.frames.copy()
    editor.time.value = 1.0
    editor.angles["Z"].value = 30.0
    press(editor, "set key")
    assert len(editor.clip.tracks["wrist"]) == 5
    assert np.isclose(
        editor.clip.sample(1.0)[0][2].angle_to(
            editor.rotation(Z=30.0, Y=editor.angles["Y"].value, X=editor.angles["X"].value)
        ),
        0,
    )
    assert not np.allclose(player.frames, before)  # the player shows the edited clip
    angles, speed = editor.figure.axes  # the curves show the new key
    dots = [line for line in angles.get_lines() if line.get_marker() == "o"]
    assert len(dots) == 3  # one per ZYX channel, at the keys of the edited track
    assert all(np.allclose(d.get_xdata(), editor.clip.tracks["wrist"].times) for d in dots)
    shown = speed.get_lines()[-1].get_ydata()
    omega = editor.clip.tracks["wrist"].evaluate(player.times, nu=1)
    assert np.allclose(shown, np.degrees(np.linalg.norm(omega, axis=-1)))  # °/s, the edited track
    editor.key.value = 0
    editor.time.value = 0.2
    press(editor, "move key")
    assert np.isclose(editor.clip.tracks["wrist"].times[0], 0.2)
    press(editor, "delete key")
    assert len(editor.clip.tracks["wrist"]) == 4
    assert "4 keys" in editor.explorer.views["status"].widget.value
    with pytest.raises(TypeError, match="Clip"):
        player_module.KeyEditor(player_module.Player(data.sinusoidal()))


def press(editor, description: str) -> None:
    """Click the key editor's button labelled ``description``."""
    (button,) = [
        w for w in all_widgets(editor.explorer.widget)
        if isinstance(w, ipywidgets.Button) and w.description == description
    ]
    button.click()


def test_side_by_side_links_the_sliders_in_the_kernel_and_keeps_one_play(player_module):
    clip = _arm_clip()
    first, second = (player_module.Player(clip, fps=10) for _ in range(2))
    both = player_module.SideBySide(first, second)
    first.slider.value = 7
    assert second.slider.value == 7 and np.allclose(second.bones.positions, second.frames[7])
    second.slider.value = 3  # either slider drives both
    assert first.slider.value == 3
    shown = list(all_widgets(both.widget))
    assert first.slider in shown and first.play in shown  # one set of controls: the first's
    assert second.slider not in shown and second.play not in shown
    assert first.view.widget in shown and second.view.widget in shown
    assert both._repr_mimebundle_()["text/html"].count("<img") == 2  # two static frames
    with pytest.raises(ValueError, match="as many frames"):
        player_module.SideBySide(first, player_module.Player(clip, fps=20))


def test_export_shows_a_progress_bar(player_module, tmp_path, capsys):
    player_module.export(_arm_clip(), tmp_path / "arm.gif", fps=4, size=(80, 60))
    bar = capsys.readouterr().err
    assert "arm.gif" in bar and "11/11" in bar  # tqdm's bar, every frame counted
    player_module.export(_arm_clip(), tmp_path / "quiet.gif", fps=4, size=(80, 60), progress=False)
    assert "quiet.gif" not in capsys.readouterr().err


def test_the_command_line_renders_a_bvh_file(player_module, tmp_path, capsys):
    import imageio.v3 as iio

    from qanim.__main__ import main

    out = tmp_path / "chain.mp4"  # a GIF merges identical consecutive frames (Pillow)
    main(["animation", str(data.HERE / "fairmotion_sinusoidal.bvh"), str(out), "--fps", "15"])
    motion = data.sinusoidal()
    frames = int(np.floor((motion.n_frames - 1) * motion.frame_time * 15 + 1e-6)) + 1
    assert iio.imread(out, plugin="FFMPEG").shape == (frames, 360, 480, 3)
    assert str(out) in capsys.readouterr().out


def test_the_chapter_09_animation_renders_the_reduced_capture(player_module, tmp_path):
    import imageio.v3 as iio

    from qanim.book import animations

    path = animations.write("keyed-capture", tmp_path / "keyed.gif", frames=4, fps=8)
    frames = iio.imread(path)
    assert frames.shape == (4, 360, 480, 3)  # a walk: no two frames alike (GIF keeps all)
    assert min(np.abs(np.diff(frames.astype(int), axis=0)).mean(axis=(1, 2, 3))) > 0.1


def test_frame_times_are_every_frame_at_or_before_the_duration():
    assert_allclose(frame_times(1.0, 4), [0.0, 0.25, 0.5, 0.75, 1.0])
    assert_allclose(frame_times(0.99, 4), [0.0, 0.25, 0.5, 0.75])
    assert_allclose(frame_times(0.1 * 3, 10), [0.0, 0.1, 0.2, 0.3])  # 0.30000000000000004
    with pytest.raises(ValueError, match="fps"):
        frame_times(1.0, 0)


def test_ease_in_out_is_the_smoothstep_of_its_docstring():
    # s(t) = D (3u² − 2u³), u = t / duration: zero slope at both ends, 1.5 × average mid-way
    timing = ease_in_out(2.0, 6.0)
    t = np.linspace(0.0, 2.0, 9)
    u = t / 2.0
    assert_allclose(timing.evaluate(t), 6.0 * (3 * u**2 - 2 * u**3), atol=1e-12)
    assert_allclose(timing.evaluate([0.0, 1.0, 2.0], nu=1), [0.0, 1.5 * 3.0, 0.0], atol=1e-12)
    same = ease_in_out(2.0)
    assert_allclose(same.evaluate(t), 2.0 * (3 * u**2 - 2 * u**3), atol=1e-12)


def test_a_step_track_holds_each_key_until_the_next():
    track = ValueTrack([0.0, 1.0, 3.0], [5.0, 7.0, 2.0], "step")
    got = track.evaluate([-1.0, 0.0, 0.5, 1.0, 2.9, 3.0, 9.0])
    assert_allclose(got, [5.0, 5.0, 5.0, 7.0, 7.0, 2.0, 2.0])
    assert_allclose(track.evaluate([0.5, 2.0], nu=1), [0.0, 0.0])


# ---- TCB tangents and Bézier handles ------------------------------------------------------------


def test_tcb_slopes_average_the_chords_over_the_mean_duration():
    # keys 0, 2, 3 at times 0, 1, 3: chords 2 and 1 over the mean duration 1.5 at the middle
    # key, 4/3 and 2/3, average 1 = (3 − 0)/(3 − 0) (Catmull–Rom); the ends: their one slope
    incoming, outgoing = tcb_tangents([0.0, 2.0, 3.0], [0.0, 1.0, 3.0])  # T = C = B = 0
    assert_allclose(incoming, [2.0, 1.0, 0.5])
    assert_allclose(outgoing, [2.0, 1.0, 0.5])
    two_keys = tcb_tangents([1.0, 4.0], [0.0, 2.0])  # N = 2 is enough: one segment
    assert_allclose(two_keys, [[1.5, 1.5], [1.5, 1.5]])


def test_tcb_tangents_name_their_bad_input():
    with pytest.raises(ValueError, match=r"^values must be real numbers"):
        tcb_tangents(["a", "b"], [0.0, 1.0])
    with pytest.raises(ValueError, match=r"^the TCB key times must increase"):
        tcb_tangents([0.0, 1.0], [1.0, 0.0])


def _bezier_point(p0, p1, p2, p3, u):
    return (1 - u) ** 3 * p0 + 3 * u * (1 - u) ** 2 * p1 + 3 * u**2 * (1 - u) * p2 + u**3 * p3


def test_the_handles_are_the_control_points_of_each_segment():
    # p_i, after_i, before_{i+1}, p_{i+1} are the Bézier control points of segment i, with
    # broken tangents (incoming ≠ outgoing) so that each side is checked
    rng = np.random.default_rng(3)
    times = np.array([0.0, 0.5, 2.0, 2.5])
    values, incoming, outgoing = rng.normal(size=(3, 4, 2))
    track = ValueTrack(times, values, "bezier", tangents=incoming, out_tangents=outgoing)
    after, before = track.handles()
    assert after.shape == before.shape == values.shape
    u = np.linspace(0.0, 1.0, 7)[:, None]
    for i in range(3):
        t = times[i] + u[:, 0] * (times[i + 1] - times[i])
        expected = _bezier_point(values[i], after[i], before[i + 1], values[i + 1], u)
        assert_allclose(track.evaluate(t), expected, atol=1e-12)
    # the end keys use their only segment (0.5 s long): a third of it along the slope
    assert_allclose(after[-1], values[-1] + 0.5 * outgoing[-1] / 3)
    assert_allclose(before[0], values[0] - 0.5 * incoming[0] / 3)


# ---- key edits ----------------------------------------------------------------------------------


def test_edits_keep_the_kind_of_the_track():
    keys = Quaternion.random(3, rng=np.random.default_rng(1))
    rotation = RotationTrack([0.0, 1.0, 2.0], keys, "slerp")
    for edited in (
        rotation.set_key(0.5, keys[0]),
        rotation.move_key(0, 3.0),
        rotation.remove_key(1),
    ):
        assert edited.kind == "slerp"
    value = ValueTrack([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], "linear")
    for edited in (value.set_key(0.5, 3.0), value.move_key(0, 3.0), value.remove_key(1)):
        assert edited.kind == "linear"
    assert_allclose(value.set_key(0.5, 3.0).evaluate(0.25), 1.5)  # linear, not Catmull–Rom


def test_replacing_a_key_keeps_its_tangents_and_parameters():
    track = ValueTrack([0.0, 1.0, 2.0], [[0.0], [1.0], [0.0]], "tcb", tension=[0.1, 0.5, 0.9])
    replaced = track.set_key(1.0, [2.0])
    assert_allclose(replaced.values, [[0.0], [2.0], [0.0]])
    assert_allclose(replaced.tension, [0.1, 0.5, 0.9])
    hermite = ValueTrack([0.0, 1.0], [0.0, 1.0], "hermite", tangents=[3.0, 4.0])
    assert_allclose(hermite.set_key(1.0, 5.0).tangents, [3.0, 4.0])


def test_a_key_added_to_a_single_key_track_has_zero_parameters():
    track = ValueTrack([0.0], [[1.0, 2.0]], "tcb", tension=0.5)
    added = track.set_key(1.0, [3.0, 4.0])
    assert_allclose(added.values, [[1.0, 2.0], [3.0, 4.0]])
    assert_allclose(added.tension, [0.5, 0.0])


def test_key_indices_are_integers_from_minus_n_to_n_minus_1():
    track = ValueTrack([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], "linear")
    assert_allclose(track.remove_key(-3).times, [1.0, 2.0])  # -N is the first key
    assert_allclose(track.move_key(-3, 5.0).times, [1.0, 2.0, 5.0])
    for bad in (1.0, True, "1", None):
        with pytest.raises(TypeError, match=r"^a key index must be an integer, got "):
            track.remove_key(bad)
    assert_allclose(track.remove_key(np.int64(1)).times, [0.0, 2.0])


def test_key_edits_name_their_bad_input():
    track = ValueTrack([0.0, 1.0], [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]], "linear")
    with pytest.raises(ValueError, match=r"^key time must be real numbers"):
        track.set_key("later", [1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match=r"^key time must be real numbers"):
        track.move_key(0, "later")
    with pytest.raises(ValueError, match=r"^key value must be real numbers"):
        track.set_key(0.5, "up")
    with pytest.raises(ValueError, match=r"^a key value must have shape \(3,\), got \(2,\)$"):
        track.set_key(0.5, [1.0, 2.0])
    with pytest.raises(ValueError, match=r"^cannot remove the only key"):
        ValueTrack([0.0], [1.0]).remove_key(0)
    assert "keys of shape (3,)" in repr(track)


# ---- clips, retiming, blending ------------------------------------------------------------------


def _shoulder_clip(**options) -> Clip:
    skeleton = characters.arm()
    shoulder = RotationTrack.from_euler([0, 1], [[0, 0, 0], [40, -30, 0]], kind="slerp")
    root = ValueTrack([0.0, 1.0], [[0.0, 0.0, 1.4], [1.0, 0.0, 1.4]], "linear")
    return Clip(skeleton, {"shoulder": shoulder}, root, **options)


def test_with_track_replaces_or_removes_one_track_and_keeps_the_rest():
    clip = _shoulder_clip(duration=3.0, loop=True)
    wrist = RotationTrack([0.0, 1.0], Quaternion.random(2, rng=np.random.default_rng(2)))
    added = clip.with_track("wrist", wrist)
    t = np.array([0.25, 0.75])
    j = clip.skeleton.index("wrist")
    assert_allclose(added.sample(t)[0][:, j].angle_to(wrist.evaluate(t)), 0.0, atol=1e-9)
    removed = added.with_track("shoulder", None)
    assert set(removed.tracks) == {"wrist"}
    assert_allclose(removed.sample(t)[0][:, 0].angle(), 0.0, atol=1e-12)  # rest pose
    for edited in (added, removed):
        assert edited.root is clip.root and edited.duration == 3.0 and edited.loop
        assert_allclose(edited.sample(0.5)[1], [0.5, 0.0, 1.4])


def test_a_retimed_clip_lasts_its_timing_tracks_last_key_or_the_clips_own_duration():
    clip = _shoulder_clip()
    timing = ValueTrack([0.0, 1.0, 4.0], [0.0, 0.5, 1.0], "linear")
    slow = clip.retimed(timing)
    assert slow.duration == 4.0
    assert_allclose(slow.sample(2.5)[1], clip.sample(0.75)[1])
    doubled = clip.retimed(lambda t: t / 2)
    assert doubled.duration == clip.duration == 1.0
    assert len(doubled.frame_times(10)) == 11
    with pytest.raises(TypeError, match=r"^timing must be a ValueTrack or a function of time"):
        clip.retimed(2.0)
    # what a timing function returns is checked like any input: no silent bool → 0/1
    for bad in (lambda t: t > 0.5, lambda t: np.full(np.shape(t), np.nan)):
        with pytest.raises(ValueError, match=r"^the timing's clip times must"):
            clip.retimed(bad).sample(0.75)




# ---- tracks: their key times, immutability, Euler keys ------------------------------------------


def test_bad_key_times_are_named_after_the_track():
    keys = Quaternion.identity(2)
    with pytest.raises(ValueError, match=r"^the rotation track key times must increase"):
        RotationTrack([1.0, 0.0], keys)
    with pytest.raises(ValueError, match=r"^the rotation track key times must be real numbers"):
        RotationTrack(["a", "b"], keys)
    with pytest.raises(ValueError, match=r"^the value track key times must be a flat sequence"):
        ValueTrack([[0.0, 1.0]], [1.0])
    with pytest.raises(ValueError, match=r"expected one of step, slerp, squad, bezier$"):
        RotationTrack([0.0, 1.0], keys, "lerp")


def test_tracks_are_read_only():
    # step tracks build no spline, which would freeze the arrays it shares with the track
    rotation = RotationTrack([0.0, 1.0], Quaternion.identity(2), "step")
    value = ValueTrack([0.0, 1.0], [0.0, 1.0], "step")
    for array in (rotation.times, rotation.keys.array, value.times, value.values):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 5.0


def test_euler_keys_are_intrinsic_degrees_and_the_track_squad_by_default():
    angles = [[0.0, 0.0, 0.0], [90.0, 30.0, 0.0]]
    track = RotationTrack.from_euler([0.0, 1.0], angles, "ZYX")
    expected = Quaternion.from_euler(angles[1], "ZYX", intrinsic=True, degrees=True)
    assert track.kind == "squad"
    assert np.isclose(track.evaluate(1.0).angle_to(expected), 0.0, atol=1e-9)
    extrinsic = RotationTrack.from_euler([0.0, 1.0], angles, "ZYX", intrinsic=False)
    fixed_axes = Quaternion.from_euler(angles[1], "ZYX", intrinsic=False, degrees=True)
    assert np.isclose(extrinsic.evaluate(1.0).angle_to(fixed_axes), 0.0, atol=1e-9)
    assert extrinsic.evaluate(1.0).angle_to(expected) > 0.1  # the two readings differ here
    radians = RotationTrack.from_euler([0.0, 1.0], np.radians(angles), "ZYX", degrees=False)
    assert np.isclose(radians.evaluate(1.0).angle_to(expected), 0.0, atol=1e-9)
    assert RotationTrack.from_euler([0.0, 1.0], angles, kind="slerp").kind == "slerp"


def test_two_keys_make_a_curve_not_a_constant():
    quarter = Quaternion.from_axis_angle([0, 0, 1], np.pi / 2)
    track = RotationTrack([0.0, 1.0], Quaternion([[1.0, 0, 0, 0], quarter.array]), "slerp")
    assert np.isclose(track.evaluate(0.5).angle(), np.pi / 4)


def test_a_step_or_single_key_track_names_bad_times_and_is_at_rest():
    for track in (
        RotationTrack([0.0, 1.0], Quaternion.identity(2), "step"),
        RotationTrack([0.0], Quaternion.identity(1)),
    ):
        with pytest.raises(ValueError, match=r"^t must be real numbers"):
            track.evaluate("soon")
        assert_allclose(track.evaluate([[0.5, 2.0]], nu=1), np.zeros((1, 2, 3)))  # rad/s
    value = ValueTrack([0.0, 1.0], [[1.0, 2.0], [3.0, 4.0]], "step")
    with pytest.raises(ValueError, match=r"^t must be real numbers"):
        value.evaluate("soon")
    assert_allclose(value.evaluate([0.5, 2.0], nu=1), np.zeros((2, 2)))


def test_tcb_slopes_follow_the_kochanek_bartels_formula():
    # keys 0, 2, 3 at times 0, 1, 3: d− = 4/3, d+ = 2/3 at the middle key; T = 0.2, C = 0.5,
    # B = −0.3: in = 0.8 (0.5·0.7·4/3 + 1.5·1.3·2/3) / 2, out = 0.8 (1.5·0.7·4/3 + 0.5·1.3·2/3) / 2
    incoming, outgoing = tcb_tangents([0.0, 2.0, 3.0], [0.0, 1.0, 3.0], 0.2, 0.5, -0.3)
    assert_allclose([incoming[1], outgoing[1]], [0.7066666666666667, 0.7333333333333333])


@pytest.mark.parametrize("name", ["tension", "continuity", "bias"])
def test_tcb_parameters_are_named_when_they_are_wrong(name):
    values, times = [0.0, 2.0, 3.0], [0.0, 1.0, 3.0]
    with pytest.raises(ValueError, match=rf"^{name} must lie in \[−1, 1\]"):
        tcb_tangents(values, times, **{name: 2.0})
    with pytest.raises(ValueError, match=rf"^{name} must be real numbers"):
        tcb_tangents(values, times, **{name: "x"})
    for shape in ([0.1, 0.2], [[0.1, 0.2, 0.3]], [[0.1]]):
        with pytest.raises(ValueError, match=rf"^{name} must be one number or one per key \(3\)"):
            tcb_tangents(values, times, **{name: shape})


def test_bad_values_of_a_value_track_are_named():
    with pytest.raises(ValueError, match=r"^track values must be real numbers"):
        ValueTrack([0.0, 1.0], ["a", "b"])
    for values, shape in (([1.0, 2.0, 3.0], r"\(3,\)"), (5.0, r"\(\)")):
        expected = rf"^expected 2 values \(one per key time\), got shape {shape}$"
        with pytest.raises(ValueError, match=expected):
            ValueTrack([0.0, 1.0], values)
    with pytest.raises(ValueError, match=r"^the value track key times must increase"):
        ValueTrack([1.0, 0.0], [0.0, 1.0])
    for name in ("tangents", "out_tangents"):
        with pytest.raises(ValueError, match=rf"^{name} must have the shape of the values \(2,\)"):
            ValueTrack([0.0, 1.0], [0.0, 1.0], "bezier", **{name: [1.0, 2.0, 3.0]})
