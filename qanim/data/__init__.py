"""Motion-capture clips shipped with qanim (sources and credits in ``qanim/data/README.md``)."""

from __future__ import annotations

from pathlib import Path

from qanim.bvh import load
from qanim.motion import Motion

HERE = Path(__file__).parent


def cmu_01_01() -> Motion:
    """Eight seconds of CMU subject 01, trial 01: 240 frames at 30 fps, 38 joints.

    Frames 240–1199 of the original 120 fps clip, every fourth; the subject moves about
    65 units along z.

    The data used in this project was obtained from mocap.cs.cmu.edu. The database was
    created with funding from NSF EIA-0196217.
    """
    return load(HERE / "cmu_01_01_excerpt.bvh")


def sinusoidal() -> Motion:
    """fairmotion's synthetic 4-joint chain (BSD licence): 120 frames at 60 fps."""
    return load(HERE / "fairmotion_sinusoidal.bvh")
