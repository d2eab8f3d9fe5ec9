"""Sampling a key-frame clip of the 21-joint humanoid, and playing it (issue 13).

Run ``python benchmarks/bench_keyframes.py [--browser] [--compare DIR]`` from the repository
root.

* Sampling: every joint with a squad track of 3–7 keys at its own times, plus a root track,
  sampled at 30 fps over 10 s (301 frames) in one call.
* A player frame in the kernel (the 600×400 default size, shown to a live view), alternating
  over rounds so both see the same load: a frame as a slider drives it (forward kinematics of
  one time, the scene update, the diff sent to the live view) against a Play step (frames
  precomputed: the scene update and the diff); no render, no encoding (target: ≤ 3 ms
  median per frame played).
* ``--browser``: playback where a student sees it (JupyterLab + headless Chromium, the
  machinery of ``harness/browser.py``, its press and frame log as
  ``tests/browser/test_browser_player.py`` uses them): a notebook with the humanoid's player
  (default size) and chapter 09's wave player; press play, ``--seconds`` of playback, pause.
  Frames per second shown while playing (target ≥ 30) and the lag of the last frame after pause.
  ``--compare DIR`` measures the qanim in ``DIR`` too (e.g. a checkout of main, whose Play
  is ``ipywidgets.Play``), alternating with this one for ``--rounds`` rounds.
"""

from __future__ import annotations

import argparse
import inspect
import json
import os
import sys
import tempfile
import time
import timeit
from contextlib import ExitStack
from pathlib import Path
from typing import Any

import numpy as np

from qanim import characters
from qanim.keyframes import Clip, RotationTrack, ValueTrack
from qanim.quaternion import Quaternion


def humanoid_clip(seed: int = 0) -> Clip:
    """The humanoid with 3–7 random keys per moving joint over 10 s, and a walking root."""
    skeleton, rng = characters.humanoid(), np.random.default_rng(seed)
    tracks = {}
    for name, joint in zip(skeleton.names, skeleton.joints):
        if joint.dof:
            n = int(rng.integers(3, 8))
            times = np.sort(rng.choice(np.linspace(0, 10, 101), n, replace=False))
            tracks[name] = RotationTrack(times, Quaternion.random(n, rng=rng), "squad")
    root = ValueTrack([0, 5, 10], [[0, 0, 0.95], [1, 0, 0.95], [2, 0, 0.95]])
    return Clip(skeleton, tracks, root, duration=10.0)


def median_ms(function, repeat: int = 15) -> float:
    return 1e3 * float(np.median(timeit.repeat(function, number=1, repeat=repeat)))


def sampling() -> None:
    clip = humanoid_clip()
    t = np.arange(301) / 30
    clip.sample(t)
    print(
        f"sample 21 joints × 301 frames (30 fps, 10 s): {median_ms(lambda: clip.sample(t)):.2f} ms"
    )
    print(f"one time (a player's frame): {1e3 * median_ms(lambda: clip.sample(3.3), 200):.0f} µs")
    positions = clip.world_positions(t)
    print(f"sample + FK, 301 frames: {median_ms(lambda: clip.world_positions(t)):.2f} ms")
    assert positions.shape == (301, 21, 3)


def kernel_frames(rounds: int = 40) -> None:
    """Per frame of the humanoid's player, alternating the two ways of showing one."""
    from qanim.viz.player import Player

    clip = humanoid_clip()
    player = Player(clip)
    view, count = player.view, len(player.frames)
    view.widget.send_scene()  # as a live frontend would ask (no frontend here: sent nowhere)

    def slider_frame(k: int) -> None:  # FK of one time, the diff
        player.show(float(player.times[k % count]))
        view.refresh()

    def play_step(k: int) -> None:  # Play: a precomputed frame, the diff
        player.show_frame(k % count)
        view.refresh()

    ways = {"FK + update + diff": slider_frame, "Play step: update + diff": play_step}
    times: dict[str, list[float]] = {name: [] for name in ways}
    for k in range(rounds):
        for name, way in ways.items():
            start = time.perf_counter()
            way(k)
            times[name].append(1e3 * (time.perf_counter() - start))
    sizes = [(player.show_frame(k % count), view.widget.refresh())[1] for k in range(20)]
    parts = {
        "FK of one time": median_ms(lambda: clip.world_positions(1.7), 50),
        "scene update": median_ms(lambda: player.show_frame(7), 50),
        "diff": median_ms(view.widget.refresh, 50),
    }
    player.scene.close()
    print(f"\nkernel, one frame of the 21-joint humanoid ({rounds} rounds, "
          f"alternating; load {os.getloadavg()[0]:.1f}):")
    for name, ms in times.items():
        print(f"  {name}: {np.median(ms):.2f} ms median, p90 {np.percentile(ms, 90):.2f}")
    print(f"  bytes per Play step: {np.median(sizes):.0f}")
    print("  parts: " + ", ".join(f"{name} {value:.2f} ms" for name, value in parts.items()))


# ---- in the browser ---------------------------------------------------------------------------

_NOTEBOOK_CELLS = [
    "import numpy as np\n\nfrom qanim import characters\nfrom qanim.keyframes import Clip, "
    "RotationTrack, ValueTrack\nfrom qanim.quaternion import Quaternion\n"
    "from qanim.viz.player import Player",
    inspect.getsource(humanoid_clip),
    "Player(humanoid_clip())",
]


def _humanoid_notebook(book: Path) -> Path:
    """A notebook showing the humanoid's player, written into the lab's folder."""
    cells = [
        {"cell_type": "code", "execution_count": None, "id": f"c{k}", "metadata": {},
         "outputs": [], "source": source}
        for k, source in enumerate(_NOTEBOOK_CELLS)
    ]
    notebook = {"cells": cells, "metadata": {"kernelspec": {"name": "python3",
                "display_name": "Python 3", "language": "python"}},
                "nbformat": 4, "nbformat_minor": 5}
    path = book / "bench-humanoid-player.ipynb"
    path.write_text(json.dumps(notebook, indent=1), encoding="utf-8")
    return path


def browser_playback(browser: Any, lab: tuple[str, Path], notebook: Path, seconds: float) -> dict:
    from harness.browser import Page, play, record_frames

    view = Page(browser, lab, notebook)
    try:
        view.run_all()
        explorer = view.first_explorer()
        view.page.wait_for_timeout(1000)
        record_frames(explorer)
        played = play(explorer, 1e3 * seconds)
        frames = [f["t"] for f in played["frames"]]
        return {"fps": played["fps"], "frames": sum(t <= played["paused"] for t in frames),
                "lag": frames[-1] - played["paused"] if frames else float("nan"),
                "load": os.getloadavg()[0]}
    finally:
        view.close()


def browser(options: Any) -> None:
    from harness.browser import CHAPTERS, chromium, jupyter_lab

    sides = {"": None} if not options.compare else {"before": options.compare, "after": None}
    rows: list[tuple[str, str, dict]] = []
    with tempfile.TemporaryDirectory(prefix="qanim-bench-") as home, ExitStack() as stack:
        home = Path(home)
        (home / "chromium").mkdir()
        connected = stack.enter_context(chromium(home / "chromium"))
        labs = {side: stack.enter_context(jupyter_lab(home / f"lab-{side}", path))
                for side, path in sides.items()}
        chapter = next(c for c in CHAPTERS if c.stem[:2] == "09").name
        notebooks = {side: {"humanoid": _humanoid_notebook(lab[1]), "09 wave": lab[1] / chapter}
                     for side, lab in labs.items()}
        for _ in range(options.rounds):
            for name in ("humanoid", "09 wave"):
                for side, lab in labs.items():
                    row = browser_playback(connected, lab, notebooks[side][name], options.seconds)
                    print(side or "this", name, row, flush=True)
                    rows.append((side, name, row))
    print(f"\n| player | {'qanim | ' if options.compare else ''}frames/s while playing | "
          f"frames in {options.seconds:.0f} s | last frame after pause | load |")
    print(f"|---|{'---|' if options.compare else ''}---|---|---|---|")
    for side, name, r in rows:
        print(f"| {name} | {side + ' | ' if side else ''}{r['fps']:.1f} | {r['frames']} "
              f"| {r['lag']:.0f} ms | {r['load']:.1f} |")


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-render", action="store_true", help="sampling only")
    parser.add_argument("--browser", action="store_true", help="playback in JupyterLab")
    parser.add_argument("--seconds", type=float, default=3.0, help="of playback per measure")
    parser.add_argument("--rounds", type=int, default=1, help="browser measurements per player")
    parser.add_argument("--compare", metavar="DIR", help="also the qanim in DIR (alternating)")
    options = parser.parse_args(argv)
    print(f"load: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} (1 and 5 min)")
    sampling()
    if options.no_render:
        return
    kernel_frames()
    if options.browser:
        sys.path.insert(0, str(Path(__file__).parent.parent))  # the repository's harness/
        browser(options)


if __name__ == "__main__":
    main(sys.argv[1:])
