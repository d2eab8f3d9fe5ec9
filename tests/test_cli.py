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

from qanim import book
from qanim.__main__ import main
from qanim.book import animations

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


@pytest.fixture
def cli(monkeypatch, capsys):
    """``python -m qanim ARGS`` run in this process, in a folder: ``cli(*args, cwd=folder)``
    gives ``(exit status, stdout, stderr)``. :func:`test_python_m_qanim_runs_main` checks that a
    fresh interpreter gives the same."""

    def run(*args: str, cwd: Path) -> tuple[int, str, str]:
        monkeypatch.chdir(cwd)
        try:
            main(list(args))
            status = 0
        except SystemExit as stop:
            status = 0 if stop.code is None else stop.code
        out, err = capsys.readouterr()
        return status, out, err

    return run


@pytest.mark.parametrize("args", [(), ("animation", "slerp", "out.avi"), ("--help",)])
def test_python_m_qanim_runs_main(args, tmp_path, cli):
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).parent.parent)}
    fresh = subprocess.run([sys.executable, "-m", "qanim", *args], cwd=tmp_path, env=env,
                           capture_output=True, text=True, timeout=120)
    assert (fresh.returncode, fresh.stdout, fresh.stderr) == cli(*args, cwd=tmp_path)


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
def test_argument_errors_are_one_line_with_status_2(args, message, tmp_path, cli):
    (tmp_path / "a_file").write_text("not a folder")
    (tmp_path / "a_folder.gif").mkdir()
    status, out, err = cli(*args, cwd=tmp_path)
    assert status == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert re.search(message, err), err
    assert err.startswith("python -m qanim") and out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file", "a_folder.gif"]  # no output


@pytest.mark.parametrize(
    "args", [(), ("figures",), ("animation",), ("book",), ("handout",), ("lab",)]
)
def test_help_still_works(args, tmp_path, cli):
    status, out, err = cli(*args, "--help", cwd=tmp_path)
    assert status == 0 and out.startswith("usage: python -m qanim")
    assert err == ""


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


def _bvh(path: Path, frames: int, seconds: float = 0.0) -> Path:
    """The shipped CMU clip cut to ``frames`` frames spread over ``seconds`` (1: a pose)."""
    from qanim import bvh, data

    clip = data.cmu_01_01()
    clip.rotations, clip.translations = clip.rotations[:frames], clip.translations[:frames]
    if frames > 1:
        clip.frame_time = seconds / (frames - 1)
    bvh.save(path, clip)
    return path


@pytest.mark.parametrize(
    "args, message",
    [
        (("figures", "--dpi", "10000"), "--dpi: expected an integer from 1 to 600, got '10000'"),
        (("figures", "--dpi", "0"), "--dpi: expected an integer from 1 to 600"),
        (("figures", "--size", "40000x40000"), "expected size from 1 to 8192 pixels a side"),
        (("figures", "--size", "8192x8192"), r"at most 33,554,432 pixels \(8192 × 4096\)"),
        (("figures", "--size", "0x10"), "expected size from 1 to 8192 pixels a side"),
        (
            ("animation", "long.bvh", "out.gif", "--fps", "1000"),
            "long.bvh: 100 s at fps=1000 makes 100,001 frames, more than 600: use fps=5 or less",
        ),
        (("animation", "long.bvh", "out.mp4"), "3,001 frames, more than 600"),
        (("animation", "broken.bvh", "out.gif"), "broken.bvh: line 2: the file ends early"),
        (("animation", "a_folder.bvh", "out.gif"), "no BVH file 'a_folder.bvh'"),
        (("handout", "--chapters", "old"), "old/01-old.ipynb: nbformat 3 notebook"),
        (("book", "--chapters", "old"), "old/01-old.ipynb: nbformat 3 notebook"),
        (("handout", "--chapters", "a_file"), "no chapters"),
        (("handout", "--out", "a_file", "--chapters", str(CHAPTERS)), "cannot write into"),
        (("handout", "--chapter"), "expected at least one argument"),
        (("figures", "--only"), "expected at least one argument"),
        (("figures", "--chapter", "42"), "no figures for chapter 42"),
        (("animation", "slerp", "out.GIF"), r"expected a \.gif or \.mp4 file name"),
        (("lab", "--chapters", "old"), r"lab takes no --chapters: python -m qanim lab \[FOLDER\]"),
        (("lab", "--chapters"), "lab takes no --chapters"),
    ],
)
def test_careless_arguments_are_one_line_with_status_2(args, message, tmp_path, cli):
    """Sizes past the stated limits, a long clip at a high --fps, malformed BVH files and
    notebooks, files where folders are expected, empty lists: refused before any work."""
    (tmp_path / "a_file").write_text("not a folder")
    (tmp_path / "a_folder.bvh").mkdir()
    (tmp_path / "old").mkdir()
    (tmp_path / "old" / "01-old.ipynb").write_text('{"nbformat": 3, "worksheets": []}')
    (tmp_path / "broken.bvh").write_text("HIERARCHY\nROOT hips\n")
    _bvh(tmp_path / "long.bvh", 240, 100.0)
    before = sorted(p.name for p in tmp_path.iterdir())
    status, _, err = cli(*args, cwd=tmp_path)
    assert status == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert re.search(message, err), err
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # no output


def test_help_states_the_limits(tmp_path, cli):
    figures = cli("figures", "--help", cwd=tmp_path)[1]
    assert "1 to 600" in " ".join(figures.split())
    assert "at most 8192 a side and 33,554,432 in all" in " ".join(figures.split())
    animation = " ".join(cli("animation", "--help", cwd=tmp_path)[1].split())
    assert "at most 600 frames" in animation and "1 to 1000" in animation


def test_a_still_pose_is_a_one_frame_animation(tmp_path, cli):
    """A one-frame BVH file (a still pose) could not be played or exported."""
    iio = pytest.importorskip("imageio.v3")
    pose = _bvh(tmp_path / "pose.bvh", 1)
    status, _, err = cli("animation", "pose.bvh", "pose.gif", cwd=tmp_path)
    assert status == 0, err
    assert iio.imread(tmp_path / "pose.gif").shape == (1, 360, 480, 3)
    assert pose.exists()


class _NoFFmpeg:
    """A ``sys.meta_path`` finder that makes imageio-ffmpeg unimportable."""

    def find_spec(self, name, path=None, target=None):
        if name == "imageio_ffmpeg" or name.startswith("imageio_ffmpeg."):
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        return None


@pytest.mark.parametrize("name", ["slerp", "pose.bvh"])
def test_mp4_without_imageio_ffmpeg_is_one_line_naming_it(name, tmp_path, monkeypatch, capsys):
    """A BVH file to MP4 without imageio-ffmpeg ended in a traceback (the named animations
    in one line, after rendering): now status 2 and one line, before rendering."""
    _bvh(tmp_path / "pose.bvh", 1)
    monkeypatch.chdir(tmp_path)
    for module in [m for m in sys.modules if m.startswith("imageio_ffmpeg")]:
        monkeypatch.delitem(sys.modules, module)
    monkeypatch.setattr(sys, "meta_path", [_NoFFmpeg(), *sys.meta_path])
    with pytest.raises(SystemExit) as caught:
        main(["animation", name, "out.mp4"])
    assert caught.value.code == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert "writing MP4 needs imageio-ffmpeg: pip install imageio-ffmpeg" in line
    assert not (tmp_path / "out.mp4").exists()
