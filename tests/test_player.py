"""The player's arguments (qanim.viz.player): Player, Playback, KeyEditor and export refuse
bad ones with an error naming the argument and what is allowed, before any work; a still
pose plays and exports as one frame. Playing and editing themselves: test_keyframes.py."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from qanim import Quaternion, bvh, characters, data
from qanim.keyframes import Clip, RotationTrack

player_module = pytest.importorskip("qanim.viz.player")
Player, Playback, KeyEditor, export = (
    player_module.Player,
    player_module.Playback,
    player_module.KeyEditor,
    player_module.export,
)

ARM = characters.arm()
BENT = Quaternion.from_axis_angle([0, 1, 0], [0.0, 1.0])
CLIP = Clip(ARM, {"elbow": RotationTrack([0.0, 1.0], BENT)})  # 1 s
STILL = Clip(ARM, {"elbow": RotationTrack([0.0], BENT[1:])})  # duration 0
BAD_NUMBERS = st.sampled_from(
    [0, -1, -0.0, math.nan, math.inf, -math.inf, np.float32("nan"), True, np.bool_(False), "30",
     "fast", None, 1j, [30]]
)  # fmt: skip


def _pose() -> bvh.Motion:
    """The shipped CMU capture's first frame: a still pose."""
    clip = data.cmu_01_01()
    return bvh.Motion(
        clip.skeleton, clip.rotations[:1], clip.translations[:1], clip.frame_time,
        clip.channels, clip.end_sites,
    )  # fmt: skip


def _refused(build, error: type, *words: str) -> str:
    with pytest.raises(error) as caught:
        build()
    message = str(caught.value)
    assert all(word in message for word in words), message
    return message


@settings(max_examples=60, deadline=None)
@given(BAD_NUMBERS, st.sampled_from(["player", "playback", "export"]))
def test_any_bad_fps_is_refused_by_every_constructor(fps, where):
    """``Player(clip, fps="fast")`` was a comparison error, and Playback took 0, negative,
    NaN and inf fps and failed later: each is a TypeError (not a number) or ValueError
    (not a finite number > 0) naming fps, from Player, Playback and export."""
    build = {
        "player": lambda: Player(CLIP, fps=fps),
        "playback": lambda: Playback(player_module.IntSlider(0, 0, 10), fps),
        "export": lambda: export(CLIP, "/nonexistent/never.gif", fps=fps, progress=False),
    }[where]
    real = isinstance(fps, int | float | np.floating) and not isinstance(fps, bool | np.bool_)
    if real:
        _refused(build, ValueError, "fps must be a finite number > 0, got")
    else:
        _refused(build, TypeError, "fps must be a positive number, got")


@pytest.mark.parametrize("fps", [np.float32(12.5), np.int64(12), 12])
def test_numpy_numbers_are_frame_rates(fps):
    assert len(Player(CLIP, fps=fps).frames) == int(fps) + 1


@pytest.mark.parametrize(
    "options, error, words",
    [
        ({"up": "w"}, ValueError, "up must be 'x', 'y' or 'z' (or None: guessed), got 'w'"),
        ({"up": "Y"}, ValueError, "up must be 'x', 'y' or 'z'"),
        ({"up": 1}, ValueError, "up must be 'x', 'y' or 'z'"),
        ({"size": (0, 400)}, ValueError, "size must be from 1 to 4096 pixels a side"),
        ({"size": (40000, 400)}, ValueError, "size must be from 1 to 4096 pixels a side"),
        ({"size": (600.0, 400)}, TypeError, "size must be (width, height), two integers"),
        ({"size": "big"}, TypeError, "size must be (width, height), two integers"),
        ({"size": (True, 400)}, TypeError, "size must be (width, height), two integers"),
        ({"trails": "fingertip"}, TypeError, "trails must be a list of joint names"),
        ({"trails": ["nope"]}, ValueError, "trails must name joints of the skeleton (shoulder"),
        ({"onion": "yes"}, TypeError, "onion must be True or False, got 'yes'"),
        ({"title": 3}, TypeError, "title must be a str, got 3"),
    ],
)
def test_bad_player_options_name_the_option_and_the_allowed_values(options, error, words):
    """``Player(clip, up="w")`` was a KeyError; the others were taken or failed inside VTK."""
    _refused(lambda: Player(CLIP, **options), error, words)


def test_too_many_frames_are_refused_before_any_is_made():
    """100 s at 1000 fps is 100,001 frames: refused up front, with the rate that fits."""
    long = Clip(ARM, CLIP.tracks, duration=100.0)
    words = "100 s at fps=1000 makes 100,001 frames, more than 100,000: use fps=999 or less"
    _refused(lambda: Player(long, fps=1000), ValueError, words)
    assert len(Player(long, fps=999.99).frames) == 99_999 + 1
    limit = player_module.MAX_EXPORT_FRAMES
    _refused(lambda: export(long, "/nonexistent/never.gif", fps=30), ValueError,
             f"makes 3,001 frames, more than {limit:,}: use fps=11 or less")  # fmt: skip


def test_mp4_export_without_imageio_ffmpeg_says_what_to_install(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # import → ImportError
    _refused(lambda: export(CLIP, tmp_path / "a.mp4", progress=False), RuntimeError,
             "writing MP4 needs imageio-ffmpeg: pip install imageio-ffmpeg")  # fmt: skip
    assert not (tmp_path / "a.mp4").exists()


def test_playback_and_key_editor_name_what_they_expected():
    player = Player(CLIP, fps=10)
    _refused(lambda: Playback("frame", 30), TypeError, "slider must be a qanim Slider or IntSlider")
    _refused(lambda: KeyEditor("player"), TypeError, "player must be a Player, got str")
    _refused(lambda: KeyEditor(player, joint="nope"), ValueError,
             "joint must be one of shoulder, elbow, wrist, got 'nope'")  # fmt: skip
    _refused(lambda: KeyEditor(player, joint=3), ValueError, "joint must be one of")
    assert KeyEditor(player, joint="wrist").joint.value == "wrist"


@pytest.mark.parametrize("still", [STILL, _pose()], ids=["clip", "motion"])
def test_a_still_pose_plays_and_exports_as_one_frame(still, tmp_path):
    """A clip of duration 0 or a one-frame motion could not be played or exported."""
    iio = pytest.importorskip("imageio.v3")
    player = Player(still)
    assert len(player.frames) == 1 and player.slider.max == 0
    assert player.playback.frame_due(1e6) == 0  # looping over its one frame
    assert "text/html" in player._repr_mimebundle_()
    for name in ("still.gif", "still.mp4"):
        path = export(still, tmp_path / name, size=(160, 120), progress=False)
        assert iio.imread(path).shape == (1, 120, 160, 3)
    if isinstance(still, Clip):
        editor = KeyEditor(player)
        assert editor.time.min == editor.time.max == 0.0


def test_a_motion_with_no_frames_is_refused():
    pose = _pose()
    empty = bvh.Motion(pose.skeleton, pose.rotations[:0], pose.translations[:0],
                       pose.frame_time, pose.channels, pose.end_sites)  # fmt: skip
    _refused(lambda: Player(empty), ValueError, "the motion has no frames: nothing to play")


def test_playback_steps_a_float_slider_through_its_steps():
    """Playback of any qanim Slider (chapter 05's θ, 0…720° by 5°): its steps are the frames."""
    from qanim.viz.slider import Slider

    slider = Slider(0.0, 0.0, 720.0, 5.0)
    playback = Playback(slider, fps=8)
    assert playback.frames == 145
    playback.restart(now=0.0)
    assert playback.frame_due(10 / 8) == 10
    playback.tick(now=10 / 8)  # not playing: shows the frame due, schedules nothing
    assert slider.value == 50.0 and playback.frame == 10
    assert playback.frame_due(150 / 8) == 5  # looping: past the end, round again
    playback.loop.value = False
    assert playback.frame_due(145 / 8) is None
