"""The instructors' commands: figures, animations and the book (see also test_figures.py,
test_book.py and test_handout.py)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from qanim import animations, book
from qanim.__main__ import main

CHAPTERS = Path(__file__).parent.parent / "chapters"


def test_gif_animation(tmp_path):
    iio = pytest.importorskip("imageio.v3")
    path = animations.write("slerp", tmp_path / "slerp.gif", frames=4)
    frames = iio.imread(path)
    assert frames.shape[0] == 4 and frames.shape[-1] == 3
    assert not np.array_equal(frames[0], frames[-1])  # the plane moves
    flat = frames[0].reshape(-1, 3).astype(int)
    colours, counts = np.unique(flat, axis=0, return_counts=True)
    background = np.abs(flat - colours[np.argmax(counts)]).max(axis=1) <= 12
    assert 0.3 < background.mean() < 0.99  # a rendered scene, not black or noise


def test_bad_requests(tmp_path):
    with pytest.raises(ValueError, match="unknown animation"):
        animations.write("spin", tmp_path / "a.gif")
    with pytest.raises(ValueError, match=r"\.gif or \.mp4"):
        animations.write("slerp", tmp_path / "a.avi")
    with pytest.raises(FileNotFoundError, match="no chapters"):
        book.build(tmp_path / "out", tmp_path)


def run_cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    """``python -m qanim ARGS`` in a fresh interpreter, with this checkout's qanim."""
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).parent.parent)}
    return subprocess.run(
        [sys.executable, "-m", "qanim", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


@pytest.mark.parametrize(
    "args, message",
    [
        ((), "required: command"),
        (("render",), "invalid choice: 'render'"),
        (("animation", "slerp", "out.gif", "--frames", "0"), "expected 1 to 600 frames, got 0"),
        (("animation", "slerp", "out.gif", "--frames", "601"), "expected 1 to 600 frames"),
        (("animation", "slerp", "out.gif", "--frames", "many"), "expected an integer"),
        (("animation", "spin", "out.gif"), "invalid choice: 'spin'"),
        (("animation", "slerp", "out.avi"), r"expected a \.gif or \.mp4 file name"),
        (("animation", "slerp", "missing/out.gif"), "cannot write into 'missing'"),
        (("animation", "slerp", "a_file/out.gif"), "cannot write into 'a_file'"),
        (("animation", "slerp", "a_folder.gif"), "is a folder"),
        (("animation", "slerp"), "required: path"),
        (("figures", "--format", "jpg"), "invalid choice: 'jpg'"),
        (("figures", "--out", "a_file/figures"), "cannot write into"),
        (("figures", "--frames", "3"), "unrecognized arguments"),
        (("book", "--chapters", "."), "no chapters"),
        (("book", "--out", "a_file", "--chapters", str(CHAPTERS)), "cannot write into 'a_file'"),
        (("lab", "missing"), "expected a folder to open, got 'missing'"),
        (("lab", "a_file"), "expected a folder to open, got 'a_file'"),
    ],
)
def test_argument_errors_are_one_line_with_status_2(args, message, tmp_path):
    (tmp_path / "a_file").write_text("not a folder")
    (tmp_path / "a_folder.gif").mkdir()
    result = run_cli(*args, cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert len(result.stderr.splitlines()) == 1 and "Traceback" not in result.stderr
    assert re.search(message, result.stderr), result.stderr
    assert result.stderr.startswith("python -m qanim") and result.stdout == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file", "a_folder.gif"]  # no output


@pytest.mark.parametrize(
    "args", [(), ("figures",), ("animation",), ("book",), ("handout",), ("lab",)]
)
def test_help_still_works(args, tmp_path):
    result = run_cli(*args, "--help", cwd=tmp_path)
    assert result.returncode == 0 and result.stdout.startswith("usage: python -m qanim")
    assert result.stderr == ""


def test_failures_while_running_are_one_line_with_status_1(tmp_path, monkeypatch, capsys):
    def broken(*args, **kwargs):
        raise RuntimeError("writing MP4 needs imageio-ffmpeg:\npip install imageio-ffmpeg")

    monkeypatch.setattr(animations, "write", broken)
    with pytest.raises(SystemExit) as caught:
        main(["animation", "slerp", str(tmp_path / "a.mp4")])
    assert caught.value.code == 1
    err = capsys.readouterr().err
    assert err.splitlines() == [
        "python -m qanim animation: writing MP4 needs imageio-ffmpeg: pip install imageio-ffmpeg"
    ]


@pytest.mark.parametrize("frames", [0, -1, 601, 2.5, True, "4"])
def test_the_library_checks_the_frame_count_before_rendering(frames, tmp_path):
    with pytest.raises(ValueError, match="frames to be an integer from 1 to 600"):
        animations.write("slerp", tmp_path / "a.gif", frames=frames)
    assert not (tmp_path / "a.gif").exists()
