"""What chapter 09 (key-frame animation) shows. Its lecture figures: two in-betweens of the same
shoulder keys, easing, the animators' tension, continuity and bias, and motion capture reduced
to a few keys per joint.

Each figure takes the chapter's data (the chapter computes it where it teaches) and, when
called with no argument, computes the same data itself."""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from qanim import characters, data
from qanim.book.registry import register
from qanim.figures.curves import plot_curves
from qanim.interpolate import angular_velocity
from qanim.keyframes import Clip, Fit, RotationTrack, ValueTrack, ease_in_out, fit

__all__ = ["easing_curves", "key_reduction", "shoulder_inbetweens", "tcb_curves"]

# chapter 09's shoulder keys: ZYX angles in degrees at their own times
_SHOULDER_TIMES = [0.0, 0.6, 1.4, 2.2, 3.0]
_SHOULDER_KEYS = [[0, 0, 0], [60, -55, 40], [-40, -50, -30], [60, -55, 40], [0, 0, 0]]

Curves = Mapping[str, tuple[ArrayLike, ArrayLike]]


def _speed(q, t: np.ndarray) -> np.ndarray:
    """|ω| in degrees per second from consecutive samples (at the midpoints of ``t``)."""
    return np.degrees(np.linalg.norm(angular_velocity(q, t), axis=-1))


def _midpoints(t: ArrayLike) -> np.ndarray:
    t = np.asarray(t, float)
    return 0.5 * (t[1:] + t[:-1])


def _shoulder_data() -> tuple:
    """The chapter's shoulder in-betweened by Euler-angle Catmull–Rom curves and by squad."""
    t = np.linspace(0, 3, 301)
    euler = ValueTrack(_SHOULDER_TIMES, np.radians(_SHOULDER_KEYS), "catmull-rom")
    squad = RotationTrack.from_euler(_SHOULDER_TIMES, _SHOULDER_KEYS, "ZYX", kind="squad")
    q_euler = characters.arm().joints[0].rotation(euler.evaluate(t))
    speeds = {
        "squad": (t, np.degrees(np.linalg.norm(squad.evaluate(t, nu=1), axis=-1))),
        "Euler Hermite": (_midpoints(t), _speed(q_euler, t)),
    }
    read_back = squad.evaluate(t).to_euler("ZYX", degrees=True)
    return t, np.degrees(euler.evaluate(t)), read_back, _SHOULDER_TIMES, _SHOULDER_KEYS, speeds


@register("shoulder-inbetweens", 9, "The same shoulder keys in-betweened angle by angle "
          "(Euler Hermite) and by squad: the ZYX angles, and the angular speed.")  # fmt: skip
def shoulder_inbetweens(
    t: ArrayLike | None = None,
    euler: ArrayLike | None = None,
    squad: ArrayLike | None = None,
    key_times: ArrayLike | None = None,
    keys: ArrayLike | None = None,
    speeds: Curves | None = None,
) -> Figure:
    """Left: the ZYX angles ``(N, 3)`` (degrees) of the Euler-angle in-between (solid) and of
    squad read back (dashed) at the times ``t``, with the ``keys`` as dots. Right: each
    ``label: (times, |ω|)`` of ``speeds`` (degrees per second)."""
    if any(a is None for a in (t, euler, squad, key_times, keys, speeds)):
        t, euler, squad, key_times, keys, speeds = _shoulder_data()
    euler, squad = np.asarray(euler, float), np.asarray(squad, float)
    fig, (ax_angles, ax_speed) = plt.subplots(1, 2, figsize=(10, 3.3), layout="constrained")
    for k, axis in enumerate("ZYX"):
        ax_angles.plot(t, euler[:, k], color=f"C{k}", label=f"{axis}: Euler Hermite")
        ax_angles.plot(t, squad[:, k], "--", color=f"C{k}", label=f"{axis}: squad")
    ax_angles.plot(key_times, keys, "ko", ms=4)
    ax_angles.set(xlabel="time (s)", ylabel="shoulder angle (°)")
    ax_angles.legend(fontsize=7, ncol=3, loc="lower left", bbox_to_anchor=(0, 1.02))
    for label, (times, speed) in speeds.items():
        ax_speed.plot(times, speed, label=label)
    ax_speed.set(xlabel="time (s)", ylabel="angular speed (°/s)")
    ax_speed.legend()
    return fig


def _easing_data() -> tuple:
    """The chapter's one-segment shoulder swing as keyed and eased in and out over 2 s."""
    swing = Clip(characters.arm(), {"shoulder": RotationTrack.from_euler(
        [0, 2], [[-60, -30, 0], [60, -30, 0]], "ZYX", kind="slerp")})  # fmt: skip
    timing = ease_in_out(2.0, 2.0)
    tt = np.linspace(0, 2, 201)
    clips = {"as keyed": swing, "ease in/out": swing.retimed(timing)}
    speeds = {label: _speed(clip.sample(tt)[0][:, 0], tt) for label, clip in clips.items()}
    return tt, {"as keyed": tt, "ease in/out": timing.evaluate(tt)}, speeds


@register("ease-in-out", 9, "Easing: the same swing, timed to start and stop at rest "
          "(clip time against playback time, and the shoulder's speed).")  # fmt: skip
def easing_curves(
    t: ArrayLike | None = None,
    timings: Mapping[str, ArrayLike] | None = None,
    speeds: Mapping[str, ArrayLike] | None = None,
) -> Figure:
    """Per label: the clip time ``timings[label]`` against the playback times ``t``, and the
    joint's speed ``speeds[label]`` (degrees per second, at the midpoints of ``t``)."""
    if t is None or timings is None or speeds is None:
        t, timings, speeds = _easing_data()
    fig, (ax_s, ax_w) = plt.subplots(1, 2, figsize=(10, 3), layout="constrained")
    for label, clip_time in timings.items():
        ax_s.plot(t, clip_time, label=label)
        ax_w.plot(_midpoints(t), speeds[label], label=label)
    ax_s.set(xlabel="playback time (s)", ylabel="clip time (s)")
    ax_w.set(xlabel="playback time (s)", ylabel="shoulder speed (°/s)")
    ax_s.legend()
    ax_w.legend()
    return fig


def _tcb_data() -> tuple:
    """The chapter's elbow channel through five keys with five tension/continuity/bias."""
    times, values = np.arange(5.0), np.array([0.0, 60, 20, 80, 40])
    settings = {"T=C=B=0": {}, "tension 0.8": {"tension": 0.8},
                "continuity −0.8": {"continuity": -0.8}, "continuity +0.8": {"continuity": 0.8},
                "bias +0.8": {"bias": 0.8}}  # fmt: skip
    x = np.linspace(0, 4, 401)
    curves = {label: ValueTrack(times, values, "tcb", **knobs).evaluate(x)
              for label, knobs in settings.items()}  # fmt: skip
    return x, curves, times, values


@register("tcb-curves", 9, "Kochanek–Bartels: tension shortens the slopes, continuity makes "
          "corners, bias overshoots; every setting passes every key.")  # fmt: skip
def tcb_curves(
    t: ArrayLike | None = None,
    curves: Mapping[str, ArrayLike] | None = None,
    key_times: ArrayLike | None = None,
    keys: ArrayLike | None = None,
) -> Figure:
    """Each curve ``label: values`` at the times ``t`` (an elbow angle, degrees), and the
    keys as dots."""
    if t is None or curves is None or key_times is None or keys is None:
        t, curves, key_times, keys = _tcb_data()
    fig, ax = plt.subplots(figsize=(8, 3.2), layout="constrained")
    plot_curves(ax, t, curves, "time (s)", "elbow angle (°)", fontsize=8)
    ax.plot(key_times, keys, "ko")
    return fig


@register("key-reduction", 9, "Motion capture reduced to a few keys per joint: the error "
          "(worst joint, and mean of the joints' worst) against the keys kept.")  # fmt: skip
def key_reduction(fits: Mapping[float, Fit] | None = None, total: int | None = None) -> Figure:
    """The worst and the mean per-joint error (degrees) of each :func:`~qanim.keyframes.fit`
    in ``fits`` (by tolerance) against its keys kept, of ``total`` keys; by default the CMU
    clip at 2°, 5°, 10° and 20°."""
    if fits is None or total is None:
        capture = data.cmu_01_01()
        fits = {tolerance: fit(capture, tolerance) for tolerance in (2.0, 5.0, 10.0, 20.0)}
        total = capture.n_frames * len(capture.skeleton)
    kept = [f.keys_kept for f in fits.values()]
    fig, ax = plt.subplots(figsize=(6, 3), layout="constrained")
    ax.plot(kept, [f.max_error for f in fits.values()], "o-", label="worst joint")
    mean = [np.mean(list(f.errors.values())) for f in fits.values()]
    ax.plot(kept, mean, "s-", label="mean of the joints' worst")
    ax.set(xlabel=f"keys kept (of {total})", ylabel="error (°)")
    ax.legend()
    return fig
