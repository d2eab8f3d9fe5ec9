"""The analysis and the generated notebooks of ``benchmarks/bench_browser.py`` (no browser)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).parent.parent
_spec = importlib.util.spec_from_file_location(
    "bench_browser", ROOT / "benchmarks" / "bench_browser.py"
)
bench = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bench)


def message(t: float, kind: str, made: float, n: int = 550) -> dict:
    return {"t": t, "kind": kind, "made": made, "n": n}


def test_socket_legs_pair_each_value_with_the_kernels_next_messages():
    # two round trips: value sent → busy → echo → frame (big) → idle → next value sent
    socket = {"sent": [{"t": 0.0, "n": 414}, {"t": 55.5, "n": 414}], "received": []}
    for start in (0.0, 55.5):
        socket["received"] += [
            message(start + 10, "status busy", start + 5),
            message(start + 50, "comm_msg echo_update", start + 6),
            message(start + 52, "comm_msg update", start + 7, n=54_000),
            message(start + 53, "comm_msg update", start + 7.5, n=600),  # a readout: not the frame
            message(start + 55, "status idle", start + 8),
        ]
    frames = [54.0, 109.5]
    legs = bench.socket_legs(socket, keys=[0.0, 30.0], frames=frames)
    print(legs)
    assert legs["sent"] == 2 and legs["keys"] == 2
    expected = {"busym": 5, "busya": 10, "echom": 6, "echoa": 50, "framem": 7, "framea": 52,
                "idlem": 8, "idlea": 55, "page": 2}
    for leg, value in expected.items():
        assert legs[leg] == pytest.approx(value), leg
    assert legs["next send"] == pytest.approx(0.5)  # only the first idle has a value after it


def test_socket_legs_without_an_echo_report_nan_for_it():
    socket = {"sent": [{"t": 0.0, "n": 414}],
              "received": [message(5, "status busy", 2), message(9, "comm_msg update", 3, 9000),
                           message(12, "status idle", 4)]}
    legs = bench.socket_legs(socket, keys=[0.0], frames=[10.0])
    assert legs["echoa"] != legs["echoa"]  # nan
    assert legs["framea"] == 9 and legs["page"] == 1 and legs["next send"] != legs["next send"]


def test_drag_metrics_leave_out_the_full_quality_frame_after_drafts():
    keys, frames = [0.0, 33.0, 66.0], [30.0, 70.0, 100.0, 300.0]
    drafts = bench.drag_metrics(keys, frames, drafts=True)
    assert drafts["frames"] == 3 and drafts["lag"] == 34.0 and drafts["refined"] == 234.0
    assert drafts["fps"] == pytest.approx(30.0)
    every = bench.drag_metrics(keys, frames, drafts=False)
    assert every["frames"] == 4 and every["lag"] == 234.0


@pytest.mark.parametrize("variant", sorted(bench.NULL_VARIANTS))
def test_null_notebooks_are_valid_and_put_the_null_explorer_first(tmp_path, variant):
    chapter = sorted((ROOT / "chapters").glob("03-*.ipynb"))[0]
    alone = bench.null_notebook(tmp_path, variant)
    padded = bench.null_notebook(tmp_path, variant, chapter)
    cells = len(json.loads(chapter.read_text(encoding="utf-8"))["cells"])
    for path, count in [(alone, 1), (padded, cells + 1)]:
        notebook = nbformat.read(path, as_version=4)
        nbformat.validate(notebook)
        assert len(notebook.cells) == count
        source = notebook.cells[0].source
        compile(source, str(path), "exec")  # the generated cell is Python
        flags = bench.NULL_VARIANTS[variant]
        assert ("if not False:" in source) == (not flags["echo"])
        assert ("if True:  # a burst" in source) == flags["push"]
    print(f"{variant}: {alone.name}, {padded.name} ({cells} cells of chapter 03 after it)")


def test_a_live_views_update_and_a_big_image_update_bring_a_picture_a_sliders_ack_not():
    kind = bench.message_kind
    assert kind(message(0, "comm_msg custom update", 0, n=300)) == "frame"
    assert kind(message(0, "comm_msg custom scene", 0, n=90_000)) == "frame"
    assert kind(message(0, "comm_msg custom drawn", 0, n=590)) != "frame"  # a slider's
    assert kind(message(0, "comm_msg update", 0, n=bench.FRAME_BYTES + 1)) == "frame"
    assert kind(message(0, "comm_msg update", 0, n=600)) == "comm_msg update"  # a readout
    assert kind(message(0, "status idle", 0, n=90_000)) == "status idle"


def test_wire_bytes_divide_the_kernels_traffic_in_the_window_by_its_updates():
    received = [
        message(5, "status busy", 4, n=300),
        message(6, "comm_msg custom update", 5, n=700),
        message(6.5, "comm_msg custom drawn", 5, n=100),  # the slider's acknowledgement
        message(7, "comm_msg update", 5, n=500),  # a readout: counted, not an update
        message(8, "status idle", 6, n=300),
        message(20, "comm_msg custom update", 19, n=900),
        message(99, "comm_msg custom scene", 98, n=10_000),  # after the window
    ]
    socket = {"sent": [{"t": 1.0, "n": 400}, {"t": 15.0, "n": 420}, {"t": 0.5, "n": 9}],
              "received": received}
    wire = bench.wire_bytes(socket, start=1.0, end=50.0)
    assert wire["updates"] == 2
    assert wire["down"] == pytest.approx((300 + 700 + 100 + 500 + 300 + 900) / 2)
    assert wire["message"] == pytest.approx(800)
    assert wire["up"] == pytest.approx(410)  # the message before the window is left out
    empty = bench.wire_bytes({"sent": [], "received": []}, 0.0, 1.0)
    assert empty["updates"] == 0 and empty["down"] == 0 and empty["message"] != empty["message"]
