"""Slider → picture, measured where a student sees it: JupyterLab + Chromium, end to end.

Run ``python benchmarks/bench_browser.py [chapters…] [--steps N]`` from the repository root
(chapters by number, e.g. ``03 07``; all by default). For each chapter it starts from a fresh
page of JupyterLab as the README starts it (``python -m qanim lab``: default settings, the
kernel websockets with ``TCP_NODELAY``; 127.0.0.1, offline) in Debian's headless Chromium driven
by Playwright over CDP (WebGL on the CPU: SwiftShader) — the machinery of
``tests/browser/test_browser.py``, from ``harness/browser.py`` — runs all cells from the Run menu
and takes the chapter's first explorer with a slider (its main one; ``--explorer N``: the
N-th). In the page a key listener notes when a key is pressed on a slider and a
``MutationObserver`` notes, with ``performance.now()`` and the animation frame it came in,
every new picture of the explorer's views: a live 3D view (:mod:`qanim.viz.live_scene`)
drawing a frame of a new update (its ``data-qanim-update`` changes; ``data-qanim-frames``
counts every frame it draws), or an image's new ``src`` (a matplotlib figure; the JPEG frames
of the design before the live view). Live 3D views come first, so the main view is the 3D
one where there is one. It measures

* **step latency**: ``--steps`` single key presses (ArrowRight/ArrowLeft, alternating, each
  after the previous frame settled) on each of the explorer's first ``--sliders`` sliders,
  from the key press to the next new picture of every view; median and 90th percentile;
* **a 1-second drag at pointer rate**: ``--drag`` = 60 key presses ``--interval`` = 16.7 ms
  apart on the first slider (dispatched by a timer in the page; the table gives the key rate
  it reached, which a starved page cannot keep); the animation frames that showed a new
  picture of the main view per second, from the first key press to the picture of the last
  values, and the lag of that picture after the last key press;
* **orbit** (live 3D views): the mouse pressed on the canvas and moved 60 times at 60 Hz
  across it: the frames the view drew per second meanwhile, the kernel messages sent and
  received meanwhile (none: the camera turns in the page), the CPU per frame;
* **the player** (chapter 09's first explorer): Play for 2 s, the new pictures per second;
* **the page's memory**: the JavaScript heap in use (CDP ``Performance.getMetrics``);

and where the time goes:

* **kernel** (run in the chapter's kernel, on its main thread, through a second client): the
  explorer's update function and each view's whole ``refresh`` (wall and process CPU ms;
  for JPEG 3D views also the draft and full render and the encoding; a live view's refresh
  gives the bytes it sent), medians;
* **the wire**: per update that brings a new picture (a live view's update message, or a
  JPEG frame), the bytes the kernel's websocket carried to the page (every message: status,
  echoes, acknowledgements, readouts and the update), the update message itself, and the
  bytes to the kernel per value sent;
* **CPU** of the kernel, the server and Chromium during the drag (until the page is quiet
  again), per picture shown, per update and per second from the first key to the last frame;
* **browser**: decoding an image (``HTMLImageElement.decode``) and the typesetting of an
  ``HTMLMath`` readout (from setting its text to MathJax inserting the typeset math);
* **the websocket** during the drag, seen from the page: values sent for the keys pressed,
  and for each value when the kernel made (its header's date) and when the page received
  the kernel's ``busy``, echo, update message and ``idle``; ``--nagle`` measures the same
  with plain ``jupyter lab`` too (jupyter_server's default: Nagle's algorithm on the kernel
  websocket), alternating.

``--link 50ms,20mbit`` also measures every setup over an emulated course link (alternating
with loopback; ``--only-link``: the link alone): Chromium reaches the server through
:class:`benchmarks.course_link.DelayingProxy` on loopback, which delays each direction by half
the round trip behind a token bucket of the rate. ``--probe-link`` first times a kernel
request's round trip on the kernel websocket and an HTTP request's, on loopback, under
Chromium's own network emulation (CDP ``Network.emulateNetworkConditions``) and through the
proxy: whether the emulation reaches websocket frames.

``--null`` measures the floor instead: a *null explorer* — one slider and one
``ipywidgets.Image`` whose observer only swaps in pre-encoded JPEG frames of chapter 03's
gimbal (600×400, rendered and encoded before the page opens: no render, no encode, near-zero
kernel work) — with the same key presses, drag, ``MutationObserver`` and CPU accounting, in
a page of its own (``null``) and at the top of each chapter named (``null-in-03``: the chapter's
cells run too, so the page is as big as the chapter's). Variants of the null explorer, each
in its own small page: ``null-noecho`` (the kernel does not echo the slider's value back,
``echo_update=False``), ``null-readout`` (an ``HTML`` readout changed with each frame, as
the chapters' explorers have) and ``null-push`` (the first value of a drag starts 30 frames
sent by the kernel 33 ms apart, not waiting for the slider: what the page can show when the
frontend's one-value-in-flight round trip does not set the pace). What the null explorer
cannot reach, no explorer can.

``--compare DIR`` measures a second qanim too (``DIR`` on the kernels' ``PYTHONPATH``, e.g.
``git worktree add --detach ../base main``: the JPEG design, its pictures counted from the
images' ``src``), alternating with this one chapter by chapter for ``--rounds`` rounds, and
prints a table for each ("before" is DIR). The functions run in the kernels are sent as
source read from this file: run from a copy that does not change meanwhile.

A benchmark, not a test: the machine's load changes the numbers (the table notes the load);
run it on a quiet machine. Targets (issue 23): during a drag at 60 Hz ≥ 50 frames/s with new
values, step latency ≤ 25 ms median on loopback; over a 50 ms, 20 Mbit/s link ≥ 30 frames/s
and latency ≤ the round trip + 25 ms; orbit ≥ 50 frames/s with no kernel message; ≤ 2 KB per
update; kernel CPU ≤ 3 ms median per update; the player's 30 fps clip at 30 frames/s."""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import sys
import tempfile
from contextlib import ExitStack
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).parent.parent))  # the repository's harness/ and benchmarks/
from benchmarks.course_link import DelayingProxy, parse_link
from harness.browser import (
    ARTIFACTS,
    CHAPTERS,
    HANDLE,
    LIVE,
    VIEW,
    Kernel,
    Page,
    chromium,
    explorer_model_ids,
    jupyter_lab,
    log_socket,
    orbit,
    play,
    record_frames,
    recorded,
    wait_until_quiet,
)

QUIET_MS = 250  # no new frame for this long: a step's frames have all arrived


def kernel_timings(model_id: str, repeats: int = 15) -> dict[str, Any]:
    """Time one explorer's redraw in parts, in the kernel (this function's source runs there).

    The first slider control is stepped back and forth around its value; the update function,
    each view's whole ``refresh`` (process CPU ms too), and for a JPEG 3D view its render
    (draft and full) and encoding are timed; a live 3D view's refresh returns the bytes it
    sent. The explorer is redrawn at its own values at the end.
    """
    import gc
    import sys
    from time import perf_counter, process_time

    import ipywidgets

    from qanim.viz.explorer import Explorer

    explorer = next(
        o for o in gc.get_objects() if isinstance(o, Explorer) and o.widget.model_id == model_id
    )
    sliders = [  # ipywidgets' sliders or qanim's (qanim.viz.slider; "before" may not have it)
        (name, c) for name, c in explorer.controls.items() if hasattr(c, "step")
    ]
    name, slider = sliders[0]

    def ms(action: Any, *args: Any, **kwargs: Any) -> tuple[float, Any]:
        start = perf_counter()
        result = action(*args, **kwargs)
        return 1e3 * (perf_counter() - start), result

    times: dict[str, list[float]] = {"update": []}
    sizes: dict[str, list[int]] = {}
    for k in range(repeats):
        step = slider.step if slider.value + slider.step <= slider.max else -slider.step
        values = {**explorer.values(), name: slider.value + (k % 2) * step}
        elapsed, content = ms(explorer._update, **values)
        times["update"].append(elapsed)
        for view_name, view in explorer.views.items():
            if hasattr(view, "encode"):  # a JPEG SceneView: render (draft and full), encode
                times.setdefault(f"{view_name} draft", []).append(ms(view.render, True)[0])
                elapsed, frame = ms(view.render)
                times.setdefault(f"{view_name} render", []).append(elapsed)
                times.setdefault(f"{view_name} encode", []).append(ms(view.encode, frame)[0])
            if getattr(view, "drafts", False):
                draft = ms(view.refresh, (content or {}).get(view_name), True)[0]
                times.setdefault(f"{view_name} draft refresh", []).append(draft)
            live = hasattr(view.widget, "send_scene")  # a live 3D view: returns bytes sent
            cpu = process_time()
            refresh, sent = (
                ms(view.widget.refresh)
                if live
                else ms(view.refresh, (content or {}).get(view_name))
            )
            times.setdefault(f"{view_name} refresh", []).append(refresh)
            times.setdefault(f"{view_name} refresh CPU", []).append(
                1e3 * (process_time() - cpu)
            )
            if live:
                sizes.setdefault(view_name, []).append(sent)
    explorer.redraw()
    for view_name, view in explorer.views.items():
        if isinstance(view.widget, ipywidgets.Image):
            sizes[view_name] = [len(view.widget.value)]
    return {
        "ms": {key: float(np.median(value)) for key, value in times.items()},
        "bytes": {key: float(np.median(value)) for key, value in sizes.items()},
        "drafts": any(getattr(view, "drafts", False) for view in explorer.views.values()),
        "live": any(hasattr(view.widget, "send_scene") for view in explorer.views.values()),
        "qanim": sys.modules["qanim"].__file__,
    }


_DECODE = """async root => {
    if (!root.querySelector('img')) return NaN;  // live 3D views only: nothing to decode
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


def drag(explorer: Any, page: Any, handle: Any, steps: int, interval: float) -> dict[str, Any]:
    """Key presses ``interval`` ms apart; the key and frame times of the main view (ms: a
    new image, or a live view's frame of a new update), the ``span`` (s) from the first key
    to the last frame, and the animation frames (``ticks``) that showed a new picture."""
    handle.focus()
    before = recorded(explorer)
    handle.evaluate(_PRESSES, [_direction(handle), steps, interval])
    page.wait_for_timeout(steps * interval + 500)
    wait_until_quiet(explorer, QUIET_MS, 3000)
    after = recorded(explorer)
    keys = after["keys"][len(before["keys"]) :]
    shown = [f for f in after["frames"][len(before["frames"]) :] if f["image"] == 0]
    shown = [f for f in shown if f["t"] > keys[0]]
    frames = [f["t"] for f in shown]
    # from the first key press to the last frame (s): the time the CPU use is spread over
    span = ((frames[-1] if frames else keys[-1]) - keys[0]) / 1e3
    ticks = len({f["tick"] for f in shown})  # animation frames that showed a new picture
    return {"keys": keys, "frames": frames, "span": span, "ticks": ticks}


FRAME_BYTES = 5000


def message_kind(message: dict) -> str:
    """A received message's kind, "frame" for what brings a new picture: an image's update
    (bigger than :data:`FRAME_BYTES`) or a live 3D view's update (or whole scene)."""
    big = message["kind"] == "comm_msg update" and message["n"] > FRAME_BYTES
    live = message["kind"] in ("comm_msg custom update", "comm_msg custom scene")
    return "frame" if big or live else message["kind"]


def wire_bytes(socket: dict, start: float, end: float) -> dict[str, float]:
    """The kernel websocket's traffic from ``start`` to ``end`` (page ms): ``updates`` (the
    messages that bring a new picture, :func:`message_kind`), the bytes from the kernel per
    update (every message: status, echoes, readouts and the update itself), the median update
    message, and the bytes to the kernel per message sent (slider values)."""
    received = [m for m in socket["received"] if start <= m["t"] <= end]
    sent = [m for m in socket["sent"] if start <= m["t"] <= end]
    updates = [m["n"] for m in received if message_kind(m) == "frame"]
    return {
        "updates": len(updates),
        "down": sum(m["n"] for m in received) / max(len(updates), 1),
        "message": float(np.median(updates)) if updates else float("nan"),
        "up": sum(m["n"] for m in sent) / max(len(sent), 1),
    }


def socket_legs(socket: dict, keys: list[float], frames: list[float]) -> dict[str, float]:
    """Where a drag's round trips went (medians, ms after sending a slider value): when the
    kernel made (``…m``, the message header's date) and when the page received (``…a``) its
    "busy", its echo of the value, the frame's message and its "idle"; from that message to
    the new ``src`` (JupyterLab's and ipywidgets' JavaScript); from
    "idle" to the next value sent (the frontend holds a new value until the kernel is idle);
    and how many values were sent for the keys pressed."""
    start, end = keys[0], (frames[-1] if frames else keys[-1])
    sent = [m["t"] for m in socket["sent"] if start <= m["t"] <= end]
    received = [m for m in socket["received"] if m["t"] >= start]

    def first(kind: str, after: float) -> dict | None:
        return next((m for m in received if m["t"] > after and message_kind(m) == kind), None)

    kinds = [("busy", "status busy"), ("echo", "comm_msg echo_update"), ("frame", "frame"),
             ("idle", "status idle")]
    legs: dict[str, list[float]] = {
        k: [] for k in ("page", "next send", *(f"{leg}{at}" for leg, _ in kinds for at in "ma"))
    }
    for t in sent:
        arrived = {leg: first(kind, t) for leg, kind in kinds}
        for leg, message in arrived.items():
            if message is not None:  # made in the kernel, arrived in the page
                legs[f"{leg}m"].append(message["made"] - t)
                legs[f"{leg}a"].append(message["t"] - t)
        if arrived["frame"] is not None:
            shown = next((f for f in frames if f >= arrived["frame"]["t"]), None)
            if shown is not None:
                legs["page"].append(shown - arrived["frame"]["t"])
        if arrived["idle"] is not None:
            following = next((u for u in sent if u >= arrived["idle"]["t"]), None)
            if following is not None:
                legs["next send"].append(following - arrived["idle"]["t"])
    medians = {k: float(np.median(v)) if v else float("nan") for k, v in legs.items()}
    return {**medians, "sent": len(sent), "keys": len(keys)}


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

NULL_FRAMES = 64  # gimbal frames, first angle 0°…63°: a drag of 30 steps never repeats one

_NULL_CELL = """import asyncio
import pathlib

import ipywidgets as widgets

frames = [p.read_bytes() for p in sorted(pathlib.Path("null-frames").glob("*.jpg"))]
if {stream}:  # qanim's streaming slider
    from qanim.viz.slider import Slider

    slider = Slider(30, -180, 180, 1, "first °", ".0f", layout=widgets.Layout(width="320px"))
else:
    slider = widgets.FloatSlider(value=30, min=-180, max=180, step=1, description="first °",
                                 readout_format=".0f", continuous_update=True,
                                 style={{"description_width": "initial"}},
                                 layout=widgets.Layout(width="320px"))
if not {echo}:
    slider._value_metadata = {{"echo_update": False}}  # traitlets' per-instance metadata
image = widgets.Image(value=frames[30], format="jpeg")
readout = widgets.HTML("first = 30°")
loop, pushing = asyncio.get_running_loop(), []


def push(k, first, start):  # frame k of a burst of 30, 33 ms apart, from the main thread
    image.value = frames[(first + k) % len(frames)]
    if k + 1 < 30:
        loop.call_at(start + 0.033 * (k + 1), push, k + 1, first, start)
    else:
        pushing.clear()


def show(change):
    if {push}:  # a burst of frames, whatever the slider does meanwhile
        if not pushing:
            pushing.append(True)
            loop.call_soon_threadsafe(lambda: push(0, round(change["new"]), loop.time()))
        return
    image.value = frames[round(change["new"]) % len(frames)]
    if {readout}:
        readout.value = f"first = {{change['new']:.0f}}°"


slider.observe(show, names="value")
widgets.HBox([image, widgets.VBox([slider, *([readout] if {readout} else [])])])"""

NULL_VARIANTS = {
    "null": {"echo": True, "readout": False, "push": False, "stream": False},
    "null-noecho": {"echo": False, "readout": False, "push": False, "stream": False},
    "null-readout": {"echo": True, "readout": True, "push": False, "stream": False},
    "null-push": {"echo": True, "readout": False, "push": True, "stream": False},
    "null-stream": {"echo": False, "readout": False, "push": False, "stream": True},
}


def null_frames(folder: Path) -> int:
    """Chapter 03's gimbal at first angles 0°, 1°, … as its explorer sends them (JPEG q90
    4:4:4), written to ``folder``; returns their mean size in bytes."""
    from qanim.figures.ch03 import gimbal_at_lock

    gimbal = gimbal_at_lock()
    folder.mkdir(exist_ok=True)
    sizes = []
    for k in range(NULL_FRAMES):
        gimbal.set_angles(np.deg2rad([k, 70, -20]), "XYZ")
        data = gimbal.scene.encode("jpeg")
        (folder / f"{k:03d}.jpg").write_bytes(data)
        sizes.append(len(data))
    gimbal.scene.plotter.close()
    return int(np.mean(sizes))


def null_notebook(book: Path, variant: str, chapter: Path | None = None) -> Path:
    """A notebook in ``book`` with the null explorer ``variant`` (:data:`NULL_VARIANTS`),
    alone or as the first cell of ``chapter``'s notebook."""
    source = _NULL_CELL.format(**NULL_VARIANTS[variant])
    cell = {"cell_type": "code", "execution_count": None, "id": "null-explorer",
            "metadata": {}, "outputs": [], "source": source}
    if chapter is None:
        notebook = {"cells": [], "metadata": {"kernelspec": {
            "display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}},
            "nbformat": 4, "nbformat_minor": 5}
        name = f"00-{variant}.ipynb"
    else:
        notebook = json.loads(chapter.read_text(encoding="utf-8"))
        name = f"00-{variant}-in-{chapter.stem[:2]}.ipynb"
    notebook["cells"].insert(0, cell)
    path = book / name
    path.write_text(json.dumps(notebook, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    return path


def null_kernel_timings() -> dict[str, Any]:
    """What :func:`kernel_timings` reports, for the null explorer (runs in its kernel)."""
    from IPython import get_ipython

    image = get_ipython().user_ns["image"]
    return {"ms": {}, "bytes": {"image": len(image.value)}, "drafts": False,
            "qanim": "(none: the null explorer)"}


def _check_source(side: str, path: str | None, row: dict) -> None:
    """Stop when a compared side's kernel imported qanim from elsewhere than ``path`` (the
    null explorer's kernel reports no file: nothing to check)."""
    source = row.get("kernel", {}).get("qanim", "")
    if path and Path(source).is_absolute() and not source.startswith(str(Path(path).resolve())):
        sys.exit(f"the {side} kernel imported qanim from {source}, not {path}")


def nth_explorer(view: Page, n: int) -> Any:
    """The output area of the chapter's ``n``-th explorer with a slider (1: the first), found
    by the index of its cell in the windowed notebook while scrolling through; or None."""
    if n == 1:
        return view.first_explorer()
    cells: set[int] = set()
    for _ in view.scroll_through():
        with_sliders = view.page.locator(f".jp-Cell:has(.jp-OutputArea-output :is({HANDLE}))")
        cells |= set(
            with_sliders.evaluate_all("cs => cs.map(c => Number(c.dataset.windowedListIndex))")
        )
        if len(cells) >= n:
            cell = view.page.locator(f'.jp-Cell[data-windowed-list-index="{sorted(cells)[n - 1]}"]')
            explorer = cell.locator(f".jp-OutputArea-output:has(:is({HANDLE}))").first
            explorer.locator(VIEW).first.scroll_into_view_if_needed()
            return explorer
    return None


def js_heap(view: Page) -> float:
    """The page's JavaScript heap in use (MB, CDP ``Performance.getMetrics``)."""
    session = view.context.new_cdp_session(view.page)
    try:
        session.send("Performance.enable")
        metrics = {m["name"]: m["value"] for m in session.send("Performance.getMetrics")["metrics"]}
    finally:
        session.detach()
    return metrics["JSHeapUsedSize"] / 2**20


# A kernel's websocket opened by the page itself (Jupyter's JSON protocol): the round trip of
# a kernel_info_request, and of an HTTP request to the server, medians of ``n`` (ms).
_PROBE = """async ([kernel, token, n]) => {
    const ws = new WebSocket(`ws://${location.host}/api/kernels/${kernel}/channels?token=${token}`);
    await new Promise((ok, fail) => { ws.onopen = ok; ws.onerror = fail; });
    const socket = [], http = [];
    for (let k = 0; k < n; k++) {
        const id = `probe-${k}-${Math.random()}`;
        const header = {msg_id: id, msg_type: 'kernel_info_request', username: '', session: 'probe',
                        version: '5.3', date: new Date().toISOString()};
        const start = performance.now();
        await new Promise(ok => {
            ws.onmessage = e => {
                const m = JSON.parse(e.data);
                if (m.parent_header.msg_id === id && m.msg_type === 'kernel_info_reply') ok();
            };
            ws.send(JSON.stringify({header, parent_header: {}, metadata: {}, content: {},
                                    channel: 'shell', buffers: []}));
        });
        socket.push(performance.now() - start);
        const asked = performance.now();
        await (await fetch(`/api/status?token=${token}`, {cache: 'no-store'})).text();
        http.push(performance.now() - asked);
    }
    ws.close();
    const median = a => a.sort((x, y) => x - y)[a.length >> 1];
    return {websocket: median(socket), http: median(http)};
}"""


def probe_link(browser: Any, proxy: DelayingProxy, n: int = 15) -> dict[str, dict[str, float]]:
    """Whether a link's delay reaches websocket frames: the round trip of a kernel request on
    the kernel's websocket and of an HTTP request, from a page on loopback, on loopback under
    Chromium's network emulation (CDP ``Network.emulateNetworkConditions`` with the proxy's
    link), and through the proxy (medians of ``n``, ms)."""
    import urllib.request

    from harness.browser import TOKEN

    direct = f"http://127.0.0.1:{proxy.target[1]}"
    asked = urllib.request.Request(f"{direct}/api/kernels?token={TOKEN}", data=b"{}",
                                   headers={"Content-Type": "application/json"}, method="POST")
    with urllib.request.urlopen(asked) as answer:
        kernel = json.load(answer)["id"]
    results = {}
    try:
        for name, base, emulate in [("loopback", direct, False), ("CDP emulation", direct, True),
                                    ("proxy", proxy.url, False)]:
            context = browser.new_context(bypass_csp=True)  # the API's pages forbid websockets
            page = context.new_page()
            page.goto(f"{base}/api/status?token={TOKEN}")
            if emulate:
                session = context.new_cdp_session(page)
                session.send("Network.enable")
                rate = proxy.link.rate / 8 if math.isfinite(proxy.link.rate) else -1
                session.send("Network.emulateNetworkConditions", {
                    "offline": False, "latency": 1e3 * proxy.link.round_trip,
                    "downloadThroughput": rate, "uploadThroughput": rate})
            results[name] = page.evaluate(_PROBE, [kernel, TOKEN, n])
            context.close()
    finally:
        gone = urllib.request.Request(f"{direct}/api/kernels/{kernel}?token={TOKEN}",
                                      method="DELETE")
        urllib.request.urlopen(gone).close()
    return results


def measure_chapter(
    browser: Any, profile: Path, lab: tuple[str, Path], chapter: Path, options: Any
) -> dict:
    """Measure explorer number ``options.explorer`` (1: the first) of ``chapter``, a notebook
    in the lab's folder (one whose name starts with ``00-`` holds a null explorer)."""
    null = chapter.stem.startswith("00-")
    label = chapter.stem[3:] if null else chapter.stem[:2]
    view = Page(browser, lab, chapter)
    try:
        notebook = view.run_all()
        explorer = nth_explorer(view, options.explorer)
        if explorer is None:
            return {"chapter": label, "none": True}
        view.page.wait_for_timeout(1000)  # let the first frames and typesetting settle
        record_frames(explorer)
        handles = explorer.locator(HANDLE).all()
        latencies, settled = single_steps(
            explorer, view.page, handles[: options.sliders], options.steps
        )
        kernel = Kernel(view)
        try:
            pids = processes(kernel.call(_process_pid), profile)
            used = cpu_ms(pids)
            if options.trace:
                browser.start_tracing(page=view.page, categories=TRACE_CATEGORIES)
            log_socket(view.page)
            dragged = drag(explorer, view.page, handles[0], options.drag, options.interval)
            socket = view.page.evaluate("() => window.__qanimSocket")
            used = {k: v - used[k] for k, v in cpu_ms(pids).items()}
            trace = json.loads(browser.stop_tracing()) if options.trace else None
            if trace:
                handle, name = tempfile.mkstemp(".json", f"trace-{label}-", ARTIFACTS)
                with os.fdopen(handle, "w") as saved:
                    json.dump(trace, saved)
                saved = Path(name)
                print(f"trace of the drag: {saved} (chrome://tracing, ui.perfetto.dev)")
            live = explorer.locator(LIVE).count() > 0
            turned = None
            if live:
                spent = cpu_ms(pids)
                turned = orbit(explorer, view.page)
                spent = {k: v - spent[k] for k, v in cpu_ms(pids).items()}
                # CPU ms per frame drawn, from the press to 300 ms after the release
                turned["cpu"] = {k: v / max(turned["frames"], 1) for k, v in spent.items()}
            played = (
                play(explorer, 2000)["fps"]
                if label == "09" and options.explorer == 1
                else float("nan")
            )
            inside = (
                kernel.call(null_kernel_timings)
                if null
                else kernel.call(kernel_timings, explorer_model_ids(notebook)[options.explorer - 1])
            )
        finally:
            kernel.close()
        log = recorded(explorer)
        metrics = drag_metrics(dragged["keys"], dragged["frames"], inside["drafts"])
        end = dragged["keys"][0] + 1e3 * dragged["span"] + QUIET_MS
        wire = wire_bytes(socket, dragged["keys"][0], end)
        updates = max(wire["updates"], 1)
        return {
            "chapter": label,
            "live": live,
            "median": float(np.median(latencies)),
            "p90": float(np.percentile(latencies, 90)),
            "steps": len(latencies),
            "settled": float(np.median(settled)),
            **metrics,
            "ticks": dragged["ticks"],
            "cpu": {k: v / max(metrics["frames"], 1) for k, v in used.items()},
            "cpu_update": {k: v / updates for k, v in used.items()},
            "cpu_s": {k: v / max(dragged["span"], 1e-3) for k, v in used.items()},
            "wire": wire,
            "orbit": turned,
            "player": played,
            "heap": js_heap(view),
            "kernel": inside,
            "decode": explorer.evaluate(_DECODE),
            "typeset": typesetting(log["text"]),
            "trace": trace and trace_summary(trace, max(len(dragged["frames"]), 1)),
            "socket": socket_legs(socket, dragged["keys"], dragged["frames"]),
        }
    finally:
        view.close()


def _orbit_cell(turned: dict | None) -> str:
    if turned is None:
        return "—"
    return f"{turned['fps']:.0f} /s ({turned['sent']}/{turned['received']} msgs)"


def print_tables(rows: list[dict]) -> None:
    print("\n| chapter | view | step latency median / p90 | frames/s with new values "
          "(drag; keys/s it reached) | lag after the last step "
          "| orbit frames/s (kernel msgs sent/received) "
          "| bytes per update: from the kernel / update message / to the kernel per value "
          "| kernel CPU ms per update | kernel + server CPU-s per s of drag | JS heap MB "
          "| player frames/s | load (1 min) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        if r.get("none"):
            print(f"| {r['chapter']} | (no explorer) |" + " |" * 10)
            continue
        wire, cpu = r["wire"], r["cpu_update"]
        player = "" if r["player"] != r["player"] else f"{r['player']:.1f}"
        print(f"| {r['chapter']} | {'live' if r['live'] else 'JPEG'} "
              f"| {r['median']:.0f} / {r['p90']:.0f} ms "
              f"| {1e3 * r['ticks'] / max(r['duration'] + r['lag'], 1):.1f} "
              f"({r['ticks']} in {r['duration'] + r['lag']:.0f} ms; "
              f"{1e3 * (r['socket']['keys'] - 1) / max(r['duration'], 1):.0f}) "
              f"| {r['lag']:.0f} ms | {_orbit_cell(r['orbit'])} "
              f"| {wire['down']:.0f} / {wire['message']:.0f} / {wire['up']:.0f} B "
              f"| {cpu['kernel']:.1f} | {(r['cpu_s']['kernel'] + r['cpu_s']['server']) / 1e3:.2f} "
              f"| {r['heap']:.0f} | {player} | {r['load']:.1f} |")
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
        if r.get("orbit") and "cpu" in r["orbit"]:
            spent = ", ".join(f"{k} {v:.0f}" for k, v in r["orbit"]["cpu"].items())
            print(f"    orbit: {r['orbit']['frames']} frames while the mouse moved; CPU ms per "
                  f"frame: {spent}")
        cpu = ", ".join(f"{k} {v:.0f}" for k, v in r["cpu"].items())
        per_s = ", ".join(f"{k} {v:.0f}" for k, v in r["cpu_s"].items())
        print(f"    CPU ms per frame shown during the drag (2 cores: 66 ms per 33 ms frame): {cpu}"
              f"; per second of the drag (2 cores: 2000): {per_s}")
        legs = r["socket"]
        made = ", ".join(
            f"{leg} {legs[leg + 'm']:.0f}/{legs[leg + 'a']:.0f}"
            for leg in ("busy", "echo", "frame", "idle")
        )
        print(f"    drag: {legs['sent']} values sent for {legs['keys']} keys; ms after a value "
              f"is sent, the kernel's messages made / in the page: {made}; frame's message → "
              f"src {legs['page']:.1f} ms; idle → next value sent {legs['next send']:.1f} ms")
        for thread, spent in (r["trace"] or {}).items():
            if spent["busy"] >= 0.5:
                hot = ", ".join(f"{name} {ms:.1f}" for name, ms in spent["self"].items())
                print(f"    trace, per frame: {thread} {spent['busy']:.1f} ms: {hot}")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("chapters", nargs="*", help="chapter numbers, e.g. 03 07 (default: all)")
    parser.add_argument(
        "--nagle",
        action="store_true",
        help="also measure with plain `jupyter lab` (Nagle's algorithm on the kernel "
        "websockets, jupyter_server's default), alternating with `python -m qanim lab`",
    )
    parser.add_argument(
        "--null",
        action="store_true",
        help="measure the floor: the null explorer (a slider swapping pre-encoded frames) and "
        "its variants in small pages, and at the top of each chapter named",
    )
    parser.add_argument("--steps", type=int, default=12, help="single steps per slider")
    parser.add_argument("--sliders", type=int, default=3, help="sliders stepped per chapter")
    parser.add_argument(
        "--explorer", type=int, default=1, help="measure the chapter's N-th explorer with a "
        "slider (default 1, the first; chapter 10's live target is 2)"
    )
    parser.add_argument("--drag", type=int, default=60, help="key presses in the drag")
    parser.add_argument(
        "--interval", type=float, default=1e3 / 60, help="ms between drag presses (60 Hz)"
    )
    parser.add_argument(
        "--link",
        type=parse_link,
        metavar="RTT[,RATE]",
        help="also measure over an emulated course link, e.g. 50ms,20mbit (a delaying proxy "
        "between Chromium and the server, benchmarks/course_link.py), alternating",
    )
    parser.add_argument(
        "--only-link", action="store_true", help="with --link: measure over the link only"
    )
    parser.add_argument(
        "--probe-link",
        action="store_true",
        help="with --link: first time a kernel websocket's and an HTTP request's round trip on "
        "loopback, under Chromium's own network emulation (CDP) and through the proxy",
    )
    parser.add_argument(
        "--compare",
        metavar="DIR",
        help="also measure the qanim in DIR (e.g. a worktree of main), alternating with this "
        "one chapter by chapter, so that both see the same load",
    )
    parser.add_argument(
        "--shipped",
        action="store_true",
        help="with --compare: DIR's side under plain `jupyter lab`, as qanim shipped before "
        "`python -m qanim lab` (a before/after of both changes of issue 11)",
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
    if options.null and not options.chapters:
        chosen = []  # the null explorer in its own pages only
    sides = {"": None} if not options.compare else {"before": options.compare, "after": None}
    # side → (the kernels' PYTHONPATH, whether the server keeps Nagle's algorithm, the link)
    setups = {
        side: (path, options.shipped and path is not None, None) for side, path in sides.items()
    }
    if options.nagle:
        setups.update({f"{side} nagle".strip(): (path, True, None) for side, path in sides.items()})
    if options.link:
        linked = {
            f"{side} link".strip(): (p, n, options.link) for side, (p, n, _) in setups.items()
        }
        setups = linked if options.only_link else {**setups, **linked}
    print(f"load: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} (1 and 5 min)")
    rows: dict[str, list[dict]] = {side: [] for side in setups}
    with tempfile.TemporaryDirectory(prefix="qanim-bench-") as home, ExitStack() as stack:
        home = Path(home)
        (home / "chromium").mkdir()
        browser = stack.enter_context(chromium(home / "chromium"))
        servers: dict[tuple, tuple[str, Path]] = {}  # one server per (PYTHONPATH, Nagle)
        labs = {}
        for side, (path, nagle, link) in setups.items():
            if (path, nagle) not in servers:
                folder = home / f"lab-{len(servers)}"
                servers[path, nagle] = stack.enter_context(jupyter_lab(folder, path, nagle))
            url, book = servers[path, nagle]
            if link is not None:
                port = int(url.rsplit(":", 1)[1])
                proxy = stack.enter_context(DelayingProxy(port, link))
                url = proxy.url
                if options.probe_link:
                    print(f"{side}: {link}: round trips (median ms)", probe_link(browser, proxy))
            labs[side] = (url, book)
        if options.null:
            size = null_frames(home / "null-frames")
            print(f"null explorer: {NULL_FRAMES} frames of chapter 03's gimbal, {size} bytes each")
        for _ in range(options.rounds):
            for chapter in chosen if not options.null else [None, *chosen]:
                for side, (url, book) in labs.items():
                    notebooks = [chapter] if chapter else []
                    if chapter:  # as shipped: a round's page saves its outputs, whose
                        # execution counts would end the next round's Run All at once
                        path = setups[side][0]
                        source = Path(path) / "chapters" / chapter.name if path else chapter
                        shutil.copy(source, book / chapter.name)
                    if options.null:
                        shutil.copytree(home / "null-frames", book / "null-frames",
                                        dirs_exist_ok=True)
                        notebooks = (
                            [null_notebook(book, variant, chapter) for variant in NULL_VARIANTS]
                            if chapter is None
                            else [null_notebook(book, "null", chapter)]
                        )
                    for notebook in notebooks:
                        row = measure_chapter(
                            browser, home / "chromium", (url, book), notebook, options
                        )
                        row["load"], row["load5"] = os.getloadavg()[:2]
                        _check_source(side, setups[side][0], row)
                        rows[side].append(row)
                        print(side, row, flush=True)
    for side, measured in rows.items():
        if side:
            path, nagle, link = setups[side]
            print(f"\n## {side}: qanim from {path or 'here'}"
                  + (", plain `jupyter lab` (Nagle's algorithm on)" if nagle else "")
                  + (f", over an emulated link ({link})" if link else ", loopback"))
        print_tables(measured)
    print(f"load at the end: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f}")


if __name__ == "__main__":
    main()
