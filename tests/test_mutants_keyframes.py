"""Properties of qanim.keyframes that mutation testing found untested (issue 16).

Each test states a documented property or a hand-computed reference value.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from qanim import characters
from qanim.keyframes import Clip, RotationTrack, ValueTrack, ease_in_out, frame_times, tcb_tangents
from qanim.quaternion import Quaternion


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


# ---- TCB tangents and Bézier handles -----------------------------------------------------------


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


# ---- key edits ---------------------------------------------------------------------------------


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


# ---- clips, retiming, blending -----------------------------------------------------------------


def _arm_clip(**options) -> Clip:
    skeleton = characters.arm()
    shoulder = RotationTrack.from_euler([0, 1], [[0, 0, 0], [40, -30, 0]], kind="slerp")
    root = ValueTrack([0.0, 1.0], [[0.0, 0.0, 1.4], [1.0, 0.0, 1.4]], "linear")
    return Clip(skeleton, {"shoulder": shoulder}, root, **options)


def test_with_track_replaces_or_removes_one_track_and_keeps_the_rest():
    clip = _arm_clip(duration=3.0, loop=True)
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
    clip = _arm_clip()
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


# ---- tracks: their key times, immutability, Euler keys (mutants mutmut had not reached) --------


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
