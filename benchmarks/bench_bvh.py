"""BVH parse time and forward kinematics of a whole clip (2752 frames × 38 joints).

Run ``python benchmarks/bench_bvh.py [path.bvh]``. Without a path it uses the full CMU clip
from the workspace's ``shared/data`` if it exists (benchmarks may; tests may not), else the
excerpt shipped in ``qanim/data`` repeated to the same length. Targets on the 2-core
machine: parse ≤ 60 ms, FK ≤ 20 ms. Peers measured here on the same file (issue #6): a
vectorised reference 36 ms, deep-motion-editing 28 ms, fairmotion 595 ms, PyMO 4.6 s.
"""

from __future__ import annotations

import sys
import timeit
from pathlib import Path

import numpy as np

from qanim import bvh, data

FULL = Path(__file__).resolve().parents[2] / "shared" / "data" / "bvh" / "fairmotion_cmu_01_01.bvh"


def clip_text(argv: list[str]) -> tuple[str, str]:
    """The BVH text to time, and where it came from."""
    if argv:
        return Path(argv[0]).read_text(), argv[0]
    if FULL.exists():
        return FULL.read_text(), str(FULL)
    text = (data.HERE / "cmu_01_01_excerpt.bvh").read_text().splitlines()
    start = next(i for i, line in enumerate(text) if line.startswith("Frame Time")) + 1
    frames = (text[start:] * 12)[:2752]
    header = [("Frames: 2752" if line.startswith("Frames:") else line) for line in text[:start]]
    return "\n".join(header + frames), "the shipped excerpt, repeated to 2752 frames"


def main(argv: list[str]) -> None:
    """Print the medians of parsing and of forward kinematics."""
    text, source = clip_text(argv)
    motion = bvh.loads(text)
    parse = 1e3 * np.median(timeit.repeat(lambda: bvh.loads(text), number=1, repeat=7))
    fk = 1e3 * np.median(timeit.repeat(motion.world_positions, number=1, repeat=15))
    print(f"{source}: {motion.n_frames} frames × {len(motion.skeleton)} joints")
    print(f"parse {parse:6.1f} ms (target ≤ 60)   forward kinematics {fk:6.1f} ms (target ≤ 20)")


if __name__ == "__main__":
    main(sys.argv[1:])
