"""Slider → picture, measured where a student sees it: JupyterLab + Chromium, end to end.

Run ``python benchmarks/bench_browser.py [chapters…] [--steps N]`` from the repository root
(chapters by number, e.g. ``03 07``; all by default). For each chapter it starts from a fresh
page of JupyterLab (default settings, 127.0.0.1, offline) in Debian's headless Chromium driven
by Playwright over CDP — the machinery of ``tests/test_browser.py``, from
``tests/browser_support.py`` — runs all cells from the Run menu and takes the chapter's first
explorer with a slider (its main one; ``--explorer N``: the N-th). In the page, a
``MutationObserver`` notes with ``performance.now()`` when the ``src`` of one of the
explorer's images changes (a new frame has reached the page) and a key listener when a key
is pressed on a slider. It measures

* **step latency**: ``--steps`` single key presses (ArrowRight/ArrowLeft, alternating, each
  after the previous frame settled) on each of the explorer's first ``--sliders`` sliders,
  from the key press to the next change of the picture; median and 90th percentile;
* **a 1-second drag**: ``--drag`` key presses ``--interval`` = 33 ms apart on the first
  slider (dispatched by a timer in the page, so they are on time); the frames per second the
  main image showed from the first key press to the frame of the last values, and the lag of
  that frame after the last key press. Explorers whose views draw drafts while a slider moves
  send one more frame, the full-quality redraw, once it rests (its time is printed too);

and where the time goes:

* **kernel** (run in the chapter's kernel, on its main thread, through a second client): the
  explorer's update function; per 3D view the draft render, the full render, the encoding of
  a frame and the whole ``refresh``, in ms (medians);
* **transfer**: bytes per frame (of each image view);
* **browser**: decoding a frame (``HTMLImageElement.decode`` of the current image) and the
  typesetting of an ``HTMLMath`` readout (from setting its text to MathJax inserting the
  typeset math, when the readout has math).

``--compare DIR`` measures a second qanim too (``DIR`` on the kernels' ``PYTHONPATH``, e.g.
``git worktree add --detach ../base main``), alternating with this one chapter by chapter
for ``--rounds`` rounds, and prints a table for each ("before" is DIR).

A benchmark, not a test: the machine's load changes the numbers (the table notes the load);
run it on a quiet machine. Targets (issue 11): step latency ≤ 50 ms median, ≤ 80 ms p90; ≥ 30
frames/s during a drag (≥ 24 on the heaviest scene), the last frame ≤ 60 ms after the last
step; ≤ 60 KB per frame.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from contextlib import ExitStack
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).parent.parent))  # the repository's tests/ package
from tests.browser_support import (
    ARTIFACTS,
    CHAPTERS,
    Kernel,
    Page,
    chromium,
    explorer_model_ids,
    jupyter_lab,
    record_frames,
    recorded,
    wait_until_quiet,
)

QUIET_MS = 250  # no new frame for this long: a step's frames have all arrived


def kernel_timings(model_id: str, repeats: int = 15) -> dict[str, Any]:
    """Time one explorer's redraw in parts, in the kernel (this function's source runs there).

    The first slider control is stepped back and forth around its value; the update function,
    each view's render (3D views: ``scene.image()``) and its whole ``refresh`` are timed; the
    explorer is redrawn at its own values at the end.
    """
    import gc
    import sys
    import time

    import ipywidgets

    from qanim.viz.explorer import Explorer

    explorer = next(
        o for o in gc.get_objects() if isinstance(o, Explorer) and o.widget.model_id == model_id
    )
    sliders = [
        (name, c)
        for name, c in explorer.controls.items()
        if isinstance(c, ipywidgets.IntSlider | ipywidgets.FloatSlider)
    ]
    name, slider = sliders[0]

    def ms(action: Any, *args: Any, **kwargs: Any) -> tuple[float, Any]:
        start = time.perf_counter()
        result = action(*args, **kwargs)
        return 1e3 * (time.perf_counter() - start), result

    times: dict[str, list[float]] = {"update": []}
    for k in range(repeats):
        values = {**explorer.values(), name: slider.value + (k % 2) * slider.step}
        elapsed, content = ms(explorer._update, **values)
        times["update"].append(elapsed)
        for view_name, view in explorer.views.items():
            if hasattr(view, "encode"):  # a SceneView: render (draft and full) and encode
                times.setdefault(f"{view_name} draft", []).append(ms(view.render, True)[0])
                elapsed, frame = ms(view.render)
                times.setdefault(f"{view_name} render", []).append(elapsed)
                times.setdefault(f"{view_name} encode", []).append(ms(view.encode, frame)[0])
            elif hasattr(view, "scene"):  # before issue 11: refresh = render + encode
                times.setdefault(f"{view_name} render", []).append(ms(view.scene.image)[0])
            if getattr(view, "drafts", False) and not hasattr(view, "encode"):
                draft = ms(view.refresh, (content or {}).get(view_name), True)[0]
                times.setdefault(f"{view_name} draft refresh", []).append(draft)
            refresh = ms(view.refresh, (content or {}).get(view_name))[0]
            times.setdefault(f"{view_name} refresh", []).append(refresh)
    explorer.redraw()
    sizes = {
        view_name: len(view.widget.value)
        for view_name, view in explorer.views.items()
        if isinstance(view.widget, ipywidgets.Image)
    }
    return {
        "ms": {key: float(np.median(value)) for key, value in times.items()},
        "bytes": sizes,
        "drafts": any(getattr(view, "drafts", False) for view in explorer.views.values()),
        "qanim": sys.modules["qanim"].__file__,
    }


_DECODE = """async root => {
    const blob = await (await fetch(root.querySelector('img').src)).blob(), times = [];
    for (let k = 0; k < 10; k++) {
        const image = new Image();
        image.src = URL.createObjectURL(blob);  // a new URL: not decoded before
        const start = performance.now();
        await image.decode();
        times.push(performance.now() - start);
    }
    times.sort((a, b) => a - b);
    return times[5];
}"""


def _direction(handle: Any) -> str:
    """ArrowRight unless the slider is in its upper half (so steps stay inside its range)."""
    now, high, low = (float(handle.get_attribute(f"aria-value{k}")) for k in ("now", "max", "min"))
    return "ArrowLeft" if now > (low + high) / 2 else "ArrowRight"


def single_steps(explorer: Any, page: Any, handles: list, steps: int) -> tuple[list, list]:
    """Latency (ms) from each single key press to the next change of the explorer's picture
    (of every image that changed), and to its last change (a full-quality frame after a
    draft)."""
    latencies, settled = [], []
    for handle in handles:
        handle.focus()
        forward = _direction(handle)
        back = "ArrowLeft" if forward == "ArrowRight" else "ArrowRight"
        for k in range(steps):
            before = recorded(explorer)
            handle.press(forward if k % 2 == 0 else back)
            page.wait_for_timeout(40)
            wait_until_quiet(explorer, QUIET_MS, 3000)
            after = recorded(explorer)
            pressed = after["keys"][len(before["keys"]) :]
            frames = after["frames"][len(before["frames"]) :]
            first = {}  # image index → when it first changed after the key press
            for frame in frames:
                first.setdefault(frame["image"], frame["t"])
            if pressed and first:
                latencies.append(max(first.values()) - pressed[0])
                settled.append(frames[-1]["t"] - pressed[0])
    return latencies, settled


# Timed in the page (a press through Playwright takes 10–50 ms on a loaded machine): the same
# keydown events the slider's keyboard handler gets from a real key.
_PRESSES = """(handle, [key, steps, interval]) => {
    const start = performance.now();
    const press = k => {
        handle.dispatchEvent(new KeyboardEvent('keydown', {key, bubbles: true}));
        const next = start + (k + 1) * interval - performance.now();
        if (k + 1 < steps) setTimeout(() => press(k + 1), next);
    };
    press(0);
}"""


def drag(explorer: Any, page: Any, handle: Any, steps: int, interval: float) -> dict[str, list]:
    """Key presses ``interval`` ms apart; the key and frame times of the main image (ms)."""
    handle.focus()
    before = recorded(explorer)
    handle.evaluate(_PRESSES, [_direction(handle), steps, interval])
    page.wait_for_timeout(steps * interval + 500)
    wait_until_quiet(explorer, QUIET_MS, 3000)
    after = recorded(explorer)
    keys = after["keys"][len(before["keys"]) :]
    frames = [f["t"] for f in after["frames"][len(before["frames"]) :] if f["image"] == 0]
    return {"keys": keys, "frames": [t for t in frames if t > keys[0]]}


TRACE_CATEGORIES = [
    "devtools.timeline",
    "disabled-by-default-devtools.timeline",
    "v8.execute",
    "blink",
    "cc",
    "viz",
    "gpu",
    "toplevel",
]


def trace_summary(trace: dict, frames: int, top: int = 8) -> dict[str, Any]:
    """Where Chromium's threads spent their time during a traced drag, per frame shown.

    For each thread (named ``process/thread``), its busy time (the durations of its top-level
    trace events) and the events with the most *self* time (their duration minus that of the
    events nested in them), both in thread CPU ms (``tdur``; wall time where a trace event has
    none), divided by ``frames``.
    """
    names: dict[tuple, str] = {}
    processes: dict[int, str] = {}
    spans: dict[tuple, list[tuple[float, float, float, str]]] = {}
    for event in trace["traceEvents"]:
        key = (event.get("pid"), event.get("tid"))
        if event.get("ph") == "M" and event.get("name") == "thread_name":
            names[key] = event["args"]["name"]
        elif event.get("ph") == "M" and event.get("name") == "process_name":
            processes[event["pid"]] = event["args"]["name"]
        elif event.get("ph") == "X" and "dur" in event:
            cpu = event.get("tdur", event["dur"])
            spans.setdefault(key, []).append((event["ts"], event["dur"], cpu, event["name"]))
    threads: dict[str, list] = {}
    for key, events in spans.items():
        events.sort(key=lambda e: (e[0], -e[1]))
        own: dict[str, float] = {}
        busy, stack = 0.0, []  # stack: [end, name, cpu left after children]
        for start, duration, cpu, name in events:
            while stack and stack[-1][0] <= start:
                _, parent, left = stack.pop()
                own[parent] = own.get(parent, 0.0) + left
            if stack:
                stack[-1][2] -= cpu
            else:
                busy += cpu
            stack.append([start + duration, name, cpu])
        for _, parent, left in stack:
            own[parent] = own.get(parent, 0.0) + left
        thread = names.get(key) or (  # (the trace may lack the renderer's thread names)
            "CrRendererMain" if any(e[3] == "ProxyMain::BeginMainFrame" for e in events) else key[1]
        )
        # Threads of the same name in several processes (the renderers of pages opened
        # before) are added up.
        total = threads.setdefault(f"{processes.get(key[0], key[0])}/{thread}", [0.0, {}])
        total[0] += busy
        for name, ms in own.items():
            total[1][name] = total[1].get(name, 0.0) + ms
    summary = {}
    for label, (busy, own) in sorted(threads.items(), key=lambda item: -item[1][0]):
        hot = sorted(own.items(), key=lambda item: -item[1])[:top]
        summary[label] = {
            "busy": busy / 1e3 / frames,
            "self": {name: ms / 1e3 / frames for name, ms in hot if ms > 0},
        }
    return summary


def drag_metrics(keys: list[float], frames: list[float], drafts: bool) -> dict[str, float]:
    """Frames per second from the first key press to the last frame of the last values, that
    frame's lag after the last key press, and (``drafts``: the last frame is the full-quality
    redraw) when the full-quality frame came."""
    refined = frames[-1] - keys[-1] if frames else float("nan")
    if drafts and frames:
        frames = frames[:-1]
    if not frames:
        return {"fps": 0.0, "lag": float("nan"), "frames": 0, "refined": refined,
                "duration": keys[-1] - keys[0]}
    return {
        "fps": 1e3 * len(frames) / (frames[-1] - keys[0]),
        "lag": frames[-1] - keys[-1],
        "frames": len(frames),
        "refined": refined if drafts else float("nan"),
        "duration": keys[-1] - keys[0],
    }


def _process_pid() -> int:
    """The kernel's process id (runs in the kernel)."""
    import os

    return os.getpid()


def _stat(pid: int) -> list[str]:
    """Fields of ``/proc/<pid>/stat`` after the command name."""
    text = Path(f"/proc/{pid}/stat").read_text()
    return text[text.rindex(")") + 2 :].split()


def processes(kernel_pid: int, profile: Path) -> dict[str, list[int]]:
    """The pids of the kernel, of the Jupyter server (its parent) and of Chromium (the process
    group of the browser started with ``profile``)."""
    groups: dict[int, list[int]] = {}
    browser_group = None
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            groups.setdefault(int(_stat(int(entry.name))[2]), []).append(int(entry.name))
            if f"--user-data-dir={profile}".encode() in (entry / "cmdline").read_bytes():
                browser_group = int(_stat(int(entry.name))[2])
        except OSError:  # the process ended meanwhile
            continue
    server = int(_stat(kernel_pid)[1])
    return {"kernel": [kernel_pid], "server": [server], "browser": groups.get(browser_group, [])}


def cpu_ms(pids: dict[str, list[int]]) -> dict[str, float]:
    """CPU time (user + system, ms) used so far by each group of processes."""
    ticks = os.sysconf("SC_CLK_TCK")
    used = {}
    for name, group in pids.items():
        total = 0
        for pid in group:
            try:
                fields = _stat(pid)
            except OSError:
                continue
            total += int(fields[11]) + int(fields[12])
        used[name] = 1e3 * total / ticks
    return used


def typesetting(text: list[dict]) -> float:
    """Median ms from an HTMLMath readout's new text to MathJax's typeset output (nan if none)."""
    delays, raw = [], None
    for change in text:
        if not change["math"] and raw is None:
            raw = change["t"]
        elif change["math"] and raw is not None:
            delays.append(change["t"] - raw)
            raw = None
    return float(np.median(delays)) if delays else float("nan")


def nth_explorer(view: Page, n: int) -> Any:
    """The output area of the chapter's ``n``-th explorer with a slider (1: the first), found
    by the index of its cell in the windowed notebook while scrolling through; or None."""
    if n == 1:
        return view.first_explorer()
    cells: set[int] = set()
    for _ in view.scroll_through():
        with_sliders = view.page.locator(".jp-Cell:has(.jp-OutputArea-output .noUi-handle)")
        cells |= set(
            with_sliders.evaluate_all("cs => cs.map(c => Number(c.dataset.windowedListIndex))")
        )
        if len(cells) >= n:
            cell = view.page.locator(f'.jp-Cell[data-windowed-list-index="{sorted(cells)[n - 1]}"]')
            explorer = cell.locator(".jp-OutputArea-output:has(.noUi-handle)").first
            explorer.locator("img").first.scroll_into_view_if_needed()
            return explorer
    return None


def measure_chapter(
    browser: Any, profile: Path, lab: tuple[str, Path], chapter: Path, options: Any
) -> dict:
    view = Page(browser, lab, chapter)
    try:
        notebook = view.run_all()
        explorer = nth_explorer(view, options.explorer)
        if explorer is None:
            return {"chapter": chapter.stem[:2], "none": True}
        view.page.wait_for_timeout(1000)  # let the first frames and typesetting settle
        record_frames(explorer)
        handles = explorer.locator(".noUi-handle").all()
        latencies, settled = single_steps(
            explorer, view.page, handles[: options.sliders], options.steps
        )
        kernel = Kernel(view)
        try:
            pids = processes(kernel.call(_process_pid), profile)
            used = cpu_ms(pids)
            if options.trace:
                browser.start_tracing(page=view.page, categories=TRACE_CATEGORIES)
            dragged = drag(explorer, view.page, handles[0], options.drag, options.interval)
            used = {k: v - used[k] for k, v in cpu_ms(pids).items()}
            trace = json.loads(browser.stop_tracing()) if options.trace else None
            if trace:
                handle, name = tempfile.mkstemp(".json", f"trace-{chapter.stem[:2]}-", ARTIFACTS)
                with os.fdopen(handle, "w") as saved:
                    json.dump(trace, saved)
                saved = Path(name)
                print(f"trace of the drag: {saved} (chrome://tracing, ui.perfetto.dev)")
            model_id = explorer_model_ids(notebook)[options.explorer - 1]
            inside = kernel.call(kernel_timings, model_id)
        finally:
            kernel.close()
        log = recorded(explorer)
        metrics = drag_metrics(dragged["keys"], dragged["frames"], inside["drafts"])
        return {
            "chapter": chapter.stem[:2],
            "median": float(np.median(latencies)),
            "p90": float(np.percentile(latencies, 90)),
            "steps": len(latencies),
            "settled": float(np.median(settled)),
            **metrics,
            "cpu": {k: v / max(metrics["frames"], 1) for k, v in used.items()},
            "kernel": inside,
            "decode": explorer.evaluate(_DECODE),
            "typeset": typesetting(log["text"]),
            "trace": trace and trace_summary(trace, max(len(dragged["frames"]), 1)),
        }
    finally:
        view.close()


def print_tables(rows: list[dict]) -> None:
    print("\n| chapter | step latency median / p90 | frames shown during a 1 s drag "
          "| lag after the last step | load (1 min) |")
    print("|---|---|---|---|---|")
    for r in rows:
        if r.get("none"):
            print(f"| {r['chapter']} | (no explorer) | | |")
            continue
        print(f"| {r['chapter']} | {r['median']:.0f} / {r['p90']:.0f} ms "
              f"| {r['fps']:.1f} /s ({r['frames']} in {r['duration']:.0f} ms of keys) "
              f"| {r['lag']:.0f} ms | {r['load']:.1f} |")
    print("\nbreakdown (kernel: medians in ms on its main thread; transfer: bytes per frame; "
          "browser: image decode, HTMLMath typesetting)")
    for r in rows:
        if r.get("none"):
            continue
        print(f"{r['chapter']}: qanim in the kernel from {r['kernel']['qanim']}")
        kernel = ", ".join(f"{k} {v:.1f}" for k, v in r["kernel"]["ms"].items())
        sizes = ", ".join(f"{k} {v / 1024:.1f} KB" for k, v in r["kernel"]["bytes"].items())
        print(f"{r['chapter']}: kernel: {kernel} | transfer: {sizes} "
              f"| browser: decode {r['decode']:.1f} ms, typeset {r['typeset']:.1f} ms "
              f"| last frame of a single step after {r['settled']:.0f} ms, "
              f"of the drag after {r['refined']:.0f} ms")
        cpu = ", ".join(f"{k} {v:.0f}" for k, v in r["cpu"].items())
        print(f"    CPU ms per frame shown during the drag (2 cores: 66 ms per 33 ms frame): {cpu}")
        for thread, spent in (r["trace"] or {}).items():
            if spent["busy"] >= 0.5:
                hot = ", ".join(f"{name} {ms:.1f}" for name, ms in spent["self"].items())
                print(f"    trace, per frame: {thread} {spent['busy']:.1f} ms: {hot}")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("chapters", nargs="*", help="chapter numbers, e.g. 03 07 (default: all)")
    parser.add_argument("--steps", type=int, default=12, help="single steps per slider")
    parser.add_argument("--sliders", type=int, default=3, help="sliders stepped per chapter")
    parser.add_argument(
        "--explorer", type=int, default=1, help="measure the chapter's N-th explorer with a "
        "slider (default 1, the first; chapter 10's live target is 2)"
    )
    parser.add_argument("--drag", type=int, default=30, help="key presses in the drag")
    parser.add_argument("--interval", type=float, default=33.0, help="ms between drag presses")
    parser.add_argument(
        "--compare",
        metavar="DIR",
        help="also measure the qanim in DIR (e.g. a worktree of main), alternating with this "
        "one chapter by chapter, so that both see the same load",
    )
    parser.add_argument("--rounds", type=int, default=1, help="measurements of each chapter")
    parser.add_argument(
        "--trace",
        action="store_true",
        help="trace Chromium during the drag (CDP Tracing) and print each busy thread's CPU ms "
        "per frame shown, with the trace events that took most of it",
    )
    options = parser.parse_args(argv)
    chosen = [c for c in CHAPTERS if not options.chapters or c.stem[:2] in options.chapters]
    sides = {"": None} if not options.compare else {"before": options.compare, "after": None}
    print(f"load: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} (1 and 5 min)")
    rows: dict[str, list[dict]] = {side: [] for side in sides}
    with tempfile.TemporaryDirectory(prefix="qanim-bench-") as home, ExitStack() as stack:
        home = Path(home)
        (home / "chromium").mkdir()
        browser = stack.enter_context(chromium(home / "chromium"))
        labs = {
            side: stack.enter_context(jupyter_lab(home / f"lab-{side}", path))
            for side, path in sides.items()
        }
        for _ in range(options.rounds):
            for chapter in chosen:
                for side, lab in labs.items():
                    row = measure_chapter(browser, home / "chromium", lab, chapter, options)
                    row["load"] = os.getloadavg()[0]
                    rows[side].append(row)
                    print(side, row, flush=True)
    for side, measured in rows.items():
        if side:
            print(f"\n## {side}: qanim from {options.compare if side == 'before' else 'here'}")
        print_tables(measured)
    print(f"load at the end: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f}")


if __name__ == "__main__":
    main()
