"""Animations for lectures: 3D scenes rendered frame by frame into GIF or MP4 files.

``python -m qanim animation slerp out.gif`` writes the plane turning from one key to
another along slerp, with the trace of its nose (chapter 06); ``keyed-capture`` the CMU
capture reduced to keys within 10° per joint, in-betweened by squad (chapter 09). GIF
needs nothing beyond qanim's dependencies; MP4 needs ``imageio-ffmpeg``
(``pip install imageio-ffmpeg``).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from qanim.interpolate import slerp
from qanim.quaternion import Quaternion


def slerp_frames(frames: int = 48, size: tuple[int, int] = (480, 360)) -> list[np.ndarray]:
    """Frames of the plane slerping between two orientations (chapter 06), as RGB arrays."""
    from qanim.viz.scene import Scene

    scene = Scene(size, title="slerp")
    plane, axes = scene.add_airplane(), scene.add_body_axes()
    q0 = Quaternion.from_euler([0, 0, 20], "XYZ", degrees=True)
    q1 = Quaternion.from_euler([40, 30, 140], "XYZ", degrees=True)
    path = slerp(q0, q1, np.linspace(0, 1, frames))
    scene.add_trace(frames, "#7b3fa0").set_points(path.rotate([1.4, 0, 0]))
    images = []
    for q in path:
        plane.set_pose(q)
        axes.set_pose(q)
        images.append(scene.image())
    scene.close()
    return images


def keyed_capture_frames(frames: int = 48, size: tuple[int, int] = (480, 360)) -> list[np.ndarray]:
    """Frames of the shipped CMU clip reduced to key frames within 10° per joint
    (:func:`qanim.keyframes.fit`, chapter 09's "mocap against key framing"), evenly spaced
    over the clip, as RGB arrays."""
    from qanim import data
    from qanim.keyframes import fit
    from qanim.viz.player import Player

    clip = fit(data.cmu_01_01(), 10.0).clip
    player = Player(clip, size=size, trails=["Head"], up="y", title="CMU 01_01, 10 deg keys")
    images = [player.image(t) for t in np.linspace(0.0, clip.duration, frames)]
    player.scene.close()
    return images


ANIMATIONS: dict[str, Callable[..., list[np.ndarray]]] = {
    "slerp": slerp_frames,
    "keyed-capture": keyed_capture_frames,
}
FORMATS = (".gif", ".mp4")
MAX_FRAMES = 600  # held in memory (0.5 MB each at 480 × 360): 25 s at 24 fps, 20 s of BVH at 30


def write(name: str, path: str | Path, frames: int = 48, fps: int = 24) -> Path:
    """Render animation ``name`` and write it to ``path`` (``.gif`` or ``.mp4``).

    Raises
    ------
    ValueError
        For an unknown name or file type, or ``frames`` not an integer in
        ``[1, MAX_FRAMES]``, or ``fps`` not an integer in ``[1, 1000]``.
    RuntimeError
        For MP4 without ``imageio-ffmpeg``.

    All before rendering anything.
    """
    import imageio.v3 as iio

    from qanim.viz.player import require_ffmpeg

    if name not in ANIMATIONS:
        raise ValueError(f"unknown animation {name!r}: expected one of {', '.join(ANIMATIONS)}")
    path = Path(path)
    if path.suffix not in FORMATS:
        raise ValueError(f"expected a {' or '.join(FORMATS)} file name, got {path.name!r}")
    for value, what, top in ((frames, "frames", MAX_FRAMES), (fps, "fps", 1000)):
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, np.integer))
            or not 1 <= value <= top
        ):
            raise ValueError(f"expected {what} to be an integer from 1 to {top}, got {value!r}")
    if path.suffix == ".mp4":
        require_ffmpeg()
    images = ANIMATIONS[name](frames)
    if path.suffix == ".gif":
        iio.imwrite(path, np.stack(images), duration=1000 / fps, loop=0)
    else:
        iio.imwrite(path, np.stack(images), fps=fps, plugin="FFMPEG")
    return path
