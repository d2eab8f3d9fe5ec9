"""The instructors' commands: figures, animations and the static HTML book."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from qanim import animations, book
from qanim.__main__ import main
from qanim.figures import render_all

CHAPTERS = Path(__file__).parent.parent / "chapters"


def test_figures(tmp_path):
    written = render_all(tmp_path, ("png", "svg"))
    assert {p.suffix for p in written} == {".png", ".svg"} and all(
        p.stat().st_size > 1000 for p in written
    )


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


def test_static_book_of_one_chapter(tmp_path, capsys):
    chapters = tmp_path / "chapters"
    chapters.mkdir()
    shutil.copy(CHAPTERS / "04-quaternion-algebra.ipynb", chapters)
    main(["book", str(tmp_path / "out"), "--chapters", str(chapters)])
    page = (tmp_path / "out" / "04-quaternion-algebra.html").read_text()
    assert "Static view at" in page and "data:image/jpeg;base64," in page  # the 3D frame
    assert "Traceback" not in page
    assert "04-quaternion-algebra.html" in (tmp_path / "out" / "index.html").read_text()
    assert "[1/1]" in capsys.readouterr().out  # progress is reported


def test_bad_requests(tmp_path):
    with pytest.raises(ValueError, match="unknown animation"):
        animations.write("spin", tmp_path / "a.gif")
    with pytest.raises(ValueError, match=r"\.gif or \.mp4"):
        animations.write("slerp", tmp_path / "a.avi")
    with pytest.raises(FileNotFoundError, match="no chapters"):
        book.build(tmp_path / "out", tmp_path)
