"""Play key-frame clips and motion capture, edit keys, export GIF and MP4 (chapter 09).

* :class:`Player` — a skeleton scene for a :class:`qanim.keyframes.Animation` (a clip, a
  retimed one) or a :class:`qanim.bvh.Motion`: Play/pause (:class:`Playback`),
  a frame slider, speed, loop, optional joint trails and onion skinning (faint ghost poses
  at the neighbouring key times). It renders through :class:`qanim.viz.explorer.Explorer`, so on the
  kernel's main thread, and shows a static frame without a frontend.
* :class:`Playback` — Play/pause driven by the kernel: a timer on the kernel's main event
  loop moves the frame slider to the frame due at the clock (frames it had no time for are
  skipped), so playback is not paced by a browser → kernel → browser round trip per frame.
* :class:`KeyEditor` — pick a joint and a time, set the joint's rotation with three
  sliders (ZYX Euler angles, degrees), add/replace, move or delete a key; the curves (angle
  per channel, angular speed) update and the player shows the edited clip.
* :func:`export` — any clip or motion to ``.gif`` or ``.mp4`` (imageio; ``imageio-ffmpeg``
  ships its own ffmpeg), with a ``tqdm.auto`` progress bar.

Positions come from forward kinematics of whole time arrays (:meth:`Animation.world_positions`
or the motion's FK), computed once per clip for every frame at the player's rate.
"""

from __future__ import annotations

import asyncio
import math
import numbers
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

import ipywidgets as widgets
import numpy as np
import pyvista as pv

from qanim.keyframes import Animation, Clip, RotationTrack, ValueTrack, frame_times
from qanim.motion import Motion
from qanim.quaternion import Quaternion
from qanim.viz.explorer import Explorer, FigureView, TextView, angle_slider, arrange, wrapping
from qanim.viz.flow import Stream
from qanim.viz.scene import Scene, SceneView
from qanim.viz.slider import IntSlider, Slider

__all__ = [
    "FORMATS",
    "KeyEditor",
    "Playback",
    "Player",
    "SideBySide",
    "check_export",
    "export",
    "guess_up",
    "require_ffmpeg",
]

FORMATS = (".gif", ".mp4")
GHOST_COLOR = "#9aa0a6"
TRAIL_COLORS = ("#7b3fa0", "#e6b800", "#1f77b4", "#2ca02c")
Up = Literal["x", "y", "z"]
MAX_FRAMES = 100_000  # frames whose poses a player computes up front
MAX_EXPORT_FRAMES = 1_200  # frames export holds in memory: 40 s at 30 fps, 0.5 MB each at 480 × 360
MAX_SIDE = 4096  # pixels per side of a player's picture


def _positive(value: object, name: str) -> float:
    """A finite number > 0 (Python's or NumPy's, not a bool), or TypeError/ValueError."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a positive number, got {value!r}")
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


def _check_frames(duration: float, fps: float, limit: int) -> None:
    """ValueError if ``duration`` at ``fps`` has more than ``limit`` frames
    (:func:`qanim.keyframes.frame_times`: one at 0, one every 1/fps), before any is made."""
    frames = duration * fps + 1e-6
    if frames >= limit:
        count = f"{math.floor(frames) + 1:,}" if math.isfinite(frames) else "inf"
        slower = (limit - 1) / duration  # as a whole number if fps is one
        most = math.floor(slower) if fps.is_integer() and slower >= 1 else slower
        raise ValueError(
            f"{duration:g} s at fps={fps:g} makes {count} frames, more than {limit:,}: use "
            f"fps={math.floor(most * 1000) / 1000:g} or less"
        )


def _check_size(size: object) -> tuple[int, int]:
    """``(width, height)``: two integers from 1 to :data:`MAX_SIDE` pixels."""
    if (
        not isinstance(size, tuple | list)
        or len(size) != 2
        or any(isinstance(v, bool | np.bool_) or not isinstance(v, numbers.Integral) for v in size)
    ):
        raise TypeError(f"size must be (width, height), two integers, got {size!r}")
    if not all(1 <= v <= MAX_SIDE for v in size):
        raise ValueError(f"size must be from 1 to {MAX_SIDE} pixels a side, got {size!r}")
    return int(size[0]), int(size[1])


def guess_up(offsets: np.ndarray) -> Up:
    """The axis the bones of a skeleton at rest extend along most: its "up" (BVH files are
    often y up, the book's scenes z up)."""
    extent = np.abs(np.asarray(offsets, float)[1:]).sum(axis=0)
    return "xyz"[int(np.argmax(extent))]  # type: ignore[return-value]


_TO_Z_UP = {
    "z": Quaternion.identity(),
    "y": Quaternion.from_axis_angle([1, 0, 0], np.pi / 2),
    "x": Quaternion.from_axis_angle([0, 1, 0], -np.pi / 2),
}


class _Source:
    """World positions of an animation or a motion at any times, and its key times."""

    def __init__(self, animation: Animation | Motion) -> None:
        if isinstance(animation, Motion):
            if animation.n_frames == 0:
                raise ValueError("the motion has no frames: nothing to play")
            self.skeleton = animation.skeleton
            self.duration = (animation.n_frames - 1) * animation.frame_time
            self.key_times = np.arange(0.0, self.duration + 1e-9, 0.5)
        elif isinstance(animation, Animation):
            self.skeleton, self.duration = animation.skeleton, animation.duration
            keys = animation.key_times().values() if isinstance(animation, Clip) else []
            self.key_times = np.unique(np.concatenate([[0.0], *keys]))
        else:
            raise TypeError(
                f"expected a keyframes Animation (e.g. a Clip) or a bvh.Motion, got "
                f"{type(animation).__name__}"
            )
        self.animation = animation

    def positions(self, t: np.ndarray) -> np.ndarray:
        if isinstance(self.animation, Motion):
            return self.skeleton.forward_kinematics(*self.animation.sample(t))[1]
        return self.animation.world_positions(t)


class Playback:
    """Play/pause of a frame slider, driven from the kernel.

    Pressing **play** starts a timer on the kernel's main event loop (captured when the
    playback is built, in a cell). Each tick moves ``slider`` to the frame due at the clock,
    ``origin frame + ⌊(now − origin time) · fps · speed⌋`` (modulo the frame count when
    looping), and schedules itself for the next frame's time. The slider's explorer then
    redraws on the main thread: the live view gets the frame's joint positions (a few hundred
    bytes) and the page draws them. A frame the kernel had no time
    for is skipped (the latest wins), and no frame waits for the browser: with
    ``ipywidgets.Play`` the frontend stepped the slider, one browser → kernel → browser round
    trip per frame. Moving the slider while playing continues from there. Without a running
    event loop (a script, nbval before anyone presses play) nothing is scheduled: the
    explorer's static frame stays.

    The page acknowledges the frames it drew (:mod:`qanim.viz.flow`): while the view's
    ``stream`` is full the tick moves the slider to no new frame (the clock keeps running, so
    the next frame shown is the one due then): a page slower than the kernel shows fewer,
    current frames instead of a growing backlog of old ones.

    Parameters
    ----------
    slider
        The frame slider (an :class:`IntSlider` from ``0`` to ``max``), or any
        :class:`qanim.viz.slider.Slider`, whose steps from ``min`` to ``max`` are the frames.
    fps
        Frames per second at speed 1.
    stream
        The flow control of the view that draws the frames (a
        :class:`qanim.viz.live_scene.LiveScene`'s ``stream``); ``None``: none.
    """

    SPEEDS = (("¼×", 0.25), ("½×", 0.5), ("1×", 1.0), ("2×", 2.0), ("4×", 4.0))
    LABELS = ("▶ play", "❚❚ pause")  # by playing: False, True

    def __init__(self, slider: Slider, fps: float, stream: Stream | None = None) -> None:
        if not isinstance(slider, Slider):
            raise TypeError(
                f"slider must be a qanim Slider or IntSlider (frames), got {type(slider).__name__}"
            )
        self.slider, self.fps, self.stream = slider, _positive(fps, "fps"), stream
        self.button = widgets.ToggleButton(False, description=self.LABELS[False])
        self.button.add_class("qanim-play")
        self.speed = widgets.Dropdown(  # not a slider: the frame slider stays the first one
            options=self.SPEEDS, value=1.0, description="speed",
            layout=widgets.Layout(width="160px"),
        )
        self.loop = widgets.Checkbox(True, description="loop")
        self.widget = widgets.Box([self.button, self.speed, self.loop], layout=wrapping())
        try:  # a cell runs on the kernel's main thread, inside its running loop
            self._loop: asyncio.AbstractEventLoop | None = asyncio.get_running_loop()
        except RuntimeError:
            self._loop = None
        self._timer: asyncio.TimerHandle | None = None
        self._origin = (0.0, 0)  # (clock, frame) that playback counts from
        self._shown = -1
        # Widget callbacks may come on a subshell thread: hand over to the main loop.
        self.button.observe(lambda _: self._on_main(self._toggled), names="value")
        self.speed.observe(lambda _: self._on_main(self.restart), names="value")

    @property
    def interval(self) -> float:
        """Seconds between frames at the chosen speed."""
        return 1.0 / (self.fps * self.speed.value)

    def _on_main(self, action: Any) -> None:
        if self._loop is not None and self._loop.is_running():
            self._loop.call_soon_threadsafe(action)

    @property
    def frames(self) -> int:
        """How many frames the slider has: its steps from ``min`` to ``max``, both ends."""
        return round((self.slider.max - self.slider.min) / self.slider.step) + 1

    @property
    def frame(self) -> int:
        """The frame the slider shows (its nearest step)."""
        return round((self.slider.value - self.slider.min) / self.slider.step)

    def _show(self, frame: int) -> None:
        self.slider.value = self.slider.min + frame * self.slider.step
        self._shown = frame

    def behind(self, now: float) -> bool:
        """Whether the view's stream is full: the page has not drawn the frames sent."""
        return self.stream is not None and self.stream.full(now)

    def _toggled(self) -> None:
        playing = self.button.value
        self.button.description = self.LABELS[playing]
        if self.stream is not None:
            self.stream.asking = playing  # the page acknowledges the frames it draws
        if self._timer is not None:
            self._timer.cancel()
            self._timer = None
        if playing:
            if self.frame >= self.frames - 1 and not self.loop.value:
                self._show(0)  # at the end: play from the start
            self.restart()
            self.tick()

    def restart(self, now: float | None = None) -> None:
        """Count the frames due from the slider's frame at ``now`` (default: the clock)."""
        self._origin = (time.monotonic() if now is None else now, self.frame)
        self._shown = self.frame

    def frame_due(self, now: float) -> int | None:
        """The frame to show at clock time ``now``; ``None`` past the end when not looping."""
        start, frame = self._origin
        frame += int(np.floor((now - start) / self.interval + 1e-9))
        count = self.frames
        if frame < count:
            return frame
        return frame % count if self.loop.value else None

    def tick(self, now: float | None = None) -> None:
        """Show the frame due at ``now`` and schedule the next tick (while playing)."""
        now = time.monotonic() if now is None else now
        if self.frame != self._shown:  # moved by hand while playing
            self.restart(now)
        frame = self.frame_due(now)
        if frame is None:
            self._show(self.frames - 1)
            self.button.value = False  # the observer stops the timer
            return
        if frame != self._shown and not self.behind(now):
            self._show(frame)
        if self.button.value and self._loop is not None:
            start = self._origin[0]
            k = np.floor((now - start) / self.interval + 1e-9) + 1  # the next frame's time
            delay = max(start + k * self.interval - time.monotonic(), 0.0)
            self._timer = self._loop.call_later(delay, self.tick)


class Player:
    """A skeleton playing a clip or a motion, with its widgets.

    Parameters
    ----------
    animation
        A :class:`qanim.keyframes.Animation` or a :class:`qanim.bvh.Motion`; a still pose
        (one frame, or a clip of duration 0) is one frame.
    fps
        Frames per second of the slider and of playback at speed 1: a finite number > 0,
        at most :data:`MAX_FRAMES` frames over the clip (their poses are computed up front).
    size
        Image size in pixels, ``(width, height)``, each from 1 to :data:`MAX_SIDE`.
    trails
        Names of joints whose path over the whole clip is drawn.
    onion
        Onion skinning: two faint ghost poses, at the key times (of any joint) just before
        and just after the shown frame (for a motion: every 0.5 s).
    up
        Which axis of the data points up ("x", "y" or "z"), shown z up. Default: z for an
        animation (the book's convention), guessed from the rest offsets for a motion
        (:func:`guess_up`).
    title
        Text in the scene's corner.
    """

    def __init__(
        self,
        animation: Animation | Motion,
        *,
        fps: float = 30.0,
        size: tuple[int, int] = (600, 400),
        trails: Sequence[str] = (),
        onion: bool = False,
        up: Up | None = None,
        title: str = "",
    ) -> None:
        fps, size = _positive(fps, "fps"), _check_size(size)
        if up is not None and up not in ("x", "y", "z"):
            raise ValueError(f"up must be 'x', 'y' or 'z' (or None: guessed), got {up!r}")
        if isinstance(trails, str) or not all(isinstance(n, str) for n in trails):
            raise TypeError(f"trails must be a list of joint names, got {trails!r}")
        if not isinstance(onion, bool):
            raise TypeError(f"onion must be True or False, got {onion!r}")
        if not isinstance(title, str):
            raise TypeError(f"title must be a str, got {title!r}")
        self.fps, self.onion, self.trail_names = fps, onion, list(trails)
        source = _Source(animation)
        unknown = [n for n in self.trail_names if n not in source.skeleton.names]
        if unknown:
            raise ValueError(
                f"trails must name joints of the skeleton ({', '.join(source.skeleton.names)}), "
                f"got {unknown[0]!r}"
            )
        if up is None:  # the book's skeletons are z up; BVH files often y up
            up = guess_up(source.skeleton.offsets) if isinstance(animation, Motion) else "z"
        self._up = _TO_Z_UP[up]
        frames = self._display(source.positions(self._times(source)))
        low, high = frames.reshape(-1, 3).min(axis=0), frames.reshape(-1, 3).max(axis=0)
        self._centre = (low + high) / 2  # the camera looks at the middle of the whole clip
        extent = max(float(np.max(high - low)) * 0.7, 0.1)
        self.scene = Scene(size, title=title, extent=extent, world_axes=False)
        self.bones = self.scene.add_bones(source.skeleton.parents)
        self._trails = [
            self.scene.add_trace(len(frames), TRAIL_COLORS[k % len(TRAIL_COLORS)])
            for k in range(len(self.trail_names))
        ]
        self._ghosts: pv.PolyData | None = None
        self.view = SceneView(self.scene)
        self.slider = IntSlider(0, 0, len(frames) - 1, description="frame")
        self.playback = Playback(self.slider, self.fps, self.view.widget.stream)
        self.play, self.speed, self.loop = (
            self.playback.button, self.playback.speed, self.playback.loop
        )
        self._explorer: Explorer | None = None
        self._names = source.skeleton.names
        self.set_animation(animation)

    # ---- data ----------------------------------------------------------------------------

    def _times(self, source: _Source) -> np.ndarray:
        _check_frames(source.duration, self.fps, MAX_FRAMES)
        return frame_times(source.duration, self.fps)

    def _display(self, positions: np.ndarray) -> np.ndarray:
        return self._up.rotate(positions)

    def set_animation(self, animation: Animation | Motion) -> None:
        """Play ``animation`` instead (same skeleton): frames, trails and ghosts recomputed."""
        source = _Source(animation)
        if source.skeleton.names != self._names:
            raise ValueError("the new animation must have the player's skeleton")
        self.source = source
        self.times = self._times(source)
        self.frames = self._display(source.positions(self.times)) - self._centre
        last = len(self.frames) - 1
        self.slider.max = last
        for trace, name in zip(self._trails, self.trail_names):
            trace.set_points(self.frames[:, source.skeleton.index(name)])
        if self.onion:
            self._key_poses = self._display(source.positions(source.key_times)) - self._centre
        self.show_frame(min(self.slider.value, last))

    def _add_ghosts(self) -> pv.PolyData:
        """Two faint skeletons (the poses at the keys before and after the shown time)."""
        parents = self.source.skeleton.parents
        j = len(parents)
        lines = [(2, k * j + p, k * j + c) for k in (0, 1) for c, p in enumerate(parents) if p >= 0]
        mesh = pv.PolyData(np.zeros((2 * j, 3)), lines=np.ravel(lines))
        self.scene.plotter.add_mesh(mesh, color=GHOST_COLOR, line_width=3, opacity=0.45)
        return mesh

    def _show_ghosts(self, t: float) -> None:
        """Move the ghosts to the last key time at or before ``t`` and the first after it."""
        if self._ghosts is None:
            self._ghosts = self._add_ghosts()
        keys = self.source.key_times
        before = int(np.clip(np.searchsorted(keys, t + 1e-9, side="right") - 1, 0, len(keys) - 1))
        after = min(before + 1, len(keys) - 1)
        self._ghosts.points = self._key_poses[[before, after]].reshape(-1, 3)

    # ---- showing -------------------------------------------------------------------------

    def show_frame(self, frame: int) -> None:
        """Pose the skeleton as in ``frame`` (0 to the number of frames − 1)."""
        if not 0 <= frame < len(self.frames):
            raise ValueError(f"expected a frame from 0 to {len(self.frames) - 1}, got {frame}")
        self.bones.set_positions(self.frames[frame])
        if self.onion:
            self._show_ghosts(float(self.times[frame]))

    def show(self, t: float) -> None:
        """Pose the skeleton at time ``t`` (seconds; forward kinematics of that one time)."""
        self.show_positions(self.source.positions(np.asarray(t, float)), t)

    def show_positions(self, positions: np.ndarray, t: float | None = None) -> None:
        """Pose the skeleton at world positions ``(J, 3)`` in the data's frame (the ghosts,
        if any, at the keys around time ``t``, when given)."""
        self.bones.set_positions(self._display(positions) - self._centre)
        if self.onion and t is not None:
            self._show_ghosts(float(t))

    def explorer(self) -> Explorer:
        """The player's explorer: Play, frame slider, speed, loop, the view and a readout."""
        if self._explorer is None:

            def update(frame: int) -> dict[str, str]:
                self.show_frame(frame)
                return {"time": f"frame {frame}, t = {self.times[frame]:.2f} s"}

            self._explorer = Explorer(
                {"frame": self.slider},
                update,
                {"view": self.view, "time": TextView()},
                extras=[self.playback.widget],
            )
        return self._explorer

    def _repr_mimebundle_(self, **kwargs: Any) -> dict[str, Any]:
        return self.explorer()._repr_mimebundle_(**kwargs)

    def image(self, t: float) -> np.ndarray:
        """The frame at time ``t`` as an ``(height, width, 3)`` uint8 array."""
        self.show(t)
        return self.scene.image()


# ---- export ------------------------------------------------------------------------------------


def export(
    animation: Animation | Motion,
    path: str | Path,
    *,
    fps: float = 30.0,
    size: tuple[int, int] = (480, 360),
    progress: bool = True,
    **options: Any,
) -> Path:
    """Render ``animation`` frame by frame at ``fps`` and write ``path`` (``.gif``/``.mp4``).

    ``options`` go to :class:`Player` (``trails``, ``onion``, ``up``, ``title``). MP4 needs
    an even width and height (H.264) and ``imageio-ffmpeg``; at most
    :data:`MAX_EXPORT_FRAMES` frames (:func:`check_export`, before rendering). A still pose
    (a one-frame motion, a clip of duration 0) gives a one-frame animation. In a GIF,
    Pillow merges identical consecutive frames into one that is shown as long (a pose held
    still). A ``tqdm.auto`` bar shows progress
    (its notebook form in Jupyter) unless ``progress=False``.
    """
    import imageio.v3 as iio
    from tqdm.auto import tqdm

    path = check_export(animation, path, fps, size)
    player = Player(animation, fps=fps, size=size, **options)
    images = []
    for frame in tqdm(range(len(player.frames)), desc=path.name, disable=not progress):
        player.show_frame(frame)
        images.append(player.scene.image())
    player.scene.close()
    if path.suffix == ".gif":
        iio.imwrite(path, np.stack(images), duration=1000.0 / fps, loop=0)
    else:
        iio.imwrite(path, np.stack(images), fps=fps, plugin="FFMPEG", macro_block_size=1)
    return path


def check_export(
    animation: Animation | Motion,
    path: str | Path,
    fps: float,
    size: tuple[int, int],
    limit: int = MAX_EXPORT_FRAMES,
) -> Path:
    """``path`` if :func:`export` can write ``animation`` there, before rendering anything.

    Raises
    ------
    TypeError, ValueError
        For a file type not in :data:`FORMATS`, a bad ``fps`` or ``size`` (an odd one for
        MP4), or more than ``limit`` frames (they are held in memory).
    RuntimeError
        For MP4 without ``imageio-ffmpeg``.
    """
    path = Path(path)
    if path.suffix not in FORMATS:
        raise ValueError(f"expected a {' or '.join(FORMATS)} file name, got {path.name!r}")
    size = _check_size(size)
    if path.suffix == ".mp4" and (size[0] % 2 or size[1] % 2):
        raise ValueError(f"an MP4 needs an even width and height, got {size}")
    _check_frames(_Source(animation).duration, _positive(fps, "fps"), limit)
    if path.suffix == ".mp4":
        require_ffmpeg()
    return path


def require_ffmpeg() -> None:
    """RuntimeError unless ``imageio-ffmpeg`` (which writes MP4) is installed."""
    try:
        import imageio_ffmpeg

        imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError):
        raise RuntimeError("writing MP4 needs imageio-ffmpeg: pip install imageio-ffmpeg") from None


# ---- key editor --------------------------------------------------------------------------------


class KeyEditor:
    """Edit the rotation keys of a :class:`qanim.keyframes.Clip` shown by a :class:`Player`.

    Pick a joint and a time; the three sliders (ZYX Euler angles, degrees) preview the
    joint's rotation there; **set key** adds it (or replaces the key at that time), **move
    key** moves the chosen key to the time, **delete key** removes it. The curves show the
    joint's Euler angles and angular speed over the clip, with its keys as dots; the player
    shows the edited clip. ``clip`` is the current clip. Joints keyed by their own angles
    (a :class:`qanim.keyframes.ValueTrack`) are not offered: the sliders set rotations.
    """

    ORDER = "ZYX"

    def __init__(self, player: Player, *, joint: str | None = None) -> None:
        if not isinstance(player, Player):
            raise TypeError(f"player must be a Player, got {type(player).__name__}")
        if not isinstance(player.source.animation, Clip):
            raise TypeError("the key editor edits a keyframes.Clip: play one in the player")
        import matplotlib.pyplot as plt

        self.player, self.clip = player, player.source.animation
        skeleton = self.clip.skeleton
        movable = [  # joints keyed by their own angles (a ValueTrack) are not edited here
            name
            for name, kind in zip(skeleton.names, skeleton.joints)
            if kind.dof > 0 and not isinstance(self.clip.tracks.get(name), ValueTrack)
        ]
        if not movable:
            raise ValueError("the clip has no joint with rotation keys to edit")
        if joint is not None and joint not in movable:
            raise ValueError(f"joint must be one of {', '.join(movable)}, got {joint!r}")
        self.joint = widgets.Dropdown(
            options=movable, value=joint or movable[0], description="joint"
        )
        step = 1.0 / player.fps
        self.time = Slider(0.0, 0.0, self.clip.duration, step, "time s", ".2f",
                           continuous_update=False)
        self.angles = {axis: angle_slider(f"{axis} °", 0.0, -180.0, 180.0) for axis in self.ORDER}
        for slider in self.angles.values():
            slider.continuous_update = False
        self.key = widgets.Dropdown(description="key")
        self._revision = widgets.IntText(0, layout=widgets.Layout(display="none"))
        self._pending: str | None = None
        buttons = [widgets.Button(description=d) for d in ("set key", "move key", "delete key")]
        for button in buttons:
            button.on_click(self._request)
        self.joint.observe(lambda _: self._joint_changed(), names="value")
        self.time.observe(lambda _: self._read_pose(), names="value")
        self.key.observe(self._key_chosen, names="value")
        self.figure, (self._ax_angles, self._ax_speed) = plt.subplots(
            2, 1, figsize=(5.6, 3.8), sharex=True, constrained_layout=True
        )
        plt.close(self.figure)
        self.curves = FigureView(self.figure)
        self._joint_changed()
        self.explorer = Explorer(
            {"joint": self.joint, "time": self.time, **self.angles, "revision": self._revision},
            self._update,
            {"view": player.view, "curves": self.curves, "status": TextView()},
            extras=[widgets.Box([self.key, *buttons], layout=wrapping())],
        )

    def _repr_mimebundle_(self, **kwargs: Any) -> dict[str, Any]:
        return self.explorer._repr_mimebundle_(**kwargs)

    # ---- reading the clip -------------------------------------------------------------

    def track(self) -> RotationTrack | None:
        """The chosen joint's rotation track (``None`` if it has none)."""
        return self.clip.tracks.get(self.joint.value)

    def _joint_changed(self) -> None:
        track = self.track()
        times = [] if track is None else track.times
        self.key.options = [(f"{k}: {t:.2f} s", k) for k, t in enumerate(times)]
        self._read_pose()

    def _key_chosen(self, change: Any) -> None:
        track = self.track()
        if change["new"] is not None and track is not None:
            self.time.value = float(track.times[change["new"]])

    def _read_pose(self) -> None:
        """Set the sliders to the clip's rotation of the joint at the chosen time."""
        j = self.clip.skeleton.index(self.joint.value)
        q = self.clip.sample(self.time.value)[0][j]
        for axis, value in zip(self.ORDER, q.to_euler(self.ORDER, degrees=True)):
            self.angles[axis].value = round(float(value), 1)

    # ---- editing (applied on the main thread, in the explorer's update) --------------

    def _request(self, button: widgets.Button) -> None:
        self._pending = button.description
        self._revision.value += 1

    def rotation(self, **angles: float) -> Quaternion:
        """The rotation of the sliders' ZYX angles (degrees)."""
        return Quaternion.from_euler([angles[a] for a in self.ORDER], self.ORDER, degrees=True)

    def apply(self, action: str, q: Quaternion) -> str:
        """Apply ``action`` ("set key", "move key", "delete key") at the chosen joint and time."""
        name, t, track = self.joint.value, float(self.time.value), self.track()
        if action == "set key":
            new = RotationTrack([t], q[None]) if track is None else track.set_key(t, q)
        elif track is None or self.key.value is None:
            return f"{name} has no key to {action.split()[0]}"
        elif action == "move key":
            new = track.move_key(self.key.value, t)
        else:
            new = None if len(track) == 1 else track.remove_key(self.key.value)
        self.clip = self.clip.with_track(name, new)
        self.player.set_animation(self.clip)
        self._joint_changed()
        return f"{action}: {name} now has {0 if new is None else len(new)} keys"

    def _update(self, joint: str, time: float, revision: int, **angles: float) -> dict[str, str]:
        q = self.rotation(**angles)
        status = ""
        if self._pending is not None:
            action, self._pending = self._pending, None
            try:
                status = self.apply(action, q)
            except ValueError as error:
                status = f"⚠ {error}"
        rotations, root = self.clip.sample(time)
        j = self.clip.skeleton.index(joint)
        preview = rotations.array.copy()
        preview[j] = q.array
        positions = self.clip.skeleton.forward_kinematics(
            Quaternion(preview), self.clip.translations(root)
        )[1]
        self.player.show_positions(positions, time)
        self._draw_curves(j, time)
        return {"status": status or f"{joint} at t = {time:.2f} s (preview; set key to keep)"}

    def _draw_curves(self, j: int, time: float) -> None:
        t = self.player.times
        rotations = self.clip.sample(t)[0][:, j]
        angles = np.degrees(
            np.unwrap(np.radians(rotations.to_euler(self.ORDER, degrees=True)), axis=0)
        )
        track = self.track()
        omega = np.zeros((len(t), 3)) if track is None else track.evaluate(t, nu=1)
        speed = np.degrees(np.linalg.norm(omega, axis=-1))
        for ax in (self._ax_angles, self._ax_speed):
            ax.clear()
            ax.axvline(time, color="#999999", lw=1)
        for k, axis in enumerate(self.ORDER):
            self._ax_angles.plot(t, angles[:, k], label=axis)
        if track is not None:
            keyed = np.degrees(
                np.unwrap(np.radians(track.keys.to_euler(self.ORDER, degrees=True)), axis=0)
            )
            self._ax_angles.plot(track.times, keyed, "ko", ms=4)
        self._ax_angles.set(ylabel="angle °")
        self._ax_angles.legend(loc="upper right", fontsize=7)
        self._ax_speed.plot(t, speed, color="#7b3fa0")
        self._ax_speed.set(xlabel="time (s)", ylabel="speed °/s")


class SideBySide:
    """Players shown next to each other (:func:`qanim.viz.explorer.arrange`: one size, in a
    row that wraps) over one set of controls, the first player's: its Play, speed, loop and
    frame slider drive all. The others' frame sliders follow it through a link in the kernel
    and are not shown (each player keeps its explorer, which draws its view, and its static
    frame).

    The link is in the kernel, not the frontend (``jslink``): the first player's
    :class:`Playback` moves its slider in the kernel, and a frontend link would add a browser
    round trip before the other players' frames.
    """

    def __init__(self, *players: Player) -> None:
        counts = {len(p.frames) for p in players}
        if len(players) < 2 or len(counts) != 1:
            raise ValueError(f"expected two or more players with as many frames, got {counts}")
        self.players = players
        self.links = [
            widgets.link((players[0].slider, "value"), (other.slider, "value"))
            for other in players[1:]
        ]
        explorers = [p.explorer() for p in players]
        errors = [e.error_line for e in explorers[1:]]  # their failed updates, if any
        panel = explorers[0].panel
        panel.children = [*panel.children, *errors]
        self.widget = arrange([p.view.widget for p in players], panel)

    def _repr_mimebundle_(self, **kwargs: Any) -> dict[str, Any]:
        bundle = self.widget._repr_mimebundle_(**kwargs)
        bundle["text/html"] = "".join(p.explorer().static_html() for p in self.players)
        bundle["text/plain"] = f"SideBySide({len(self.players)} players): run in Jupyter to play"
        return bundle
