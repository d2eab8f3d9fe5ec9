"""The lecture-figure registry and ``python -m qanim figures``."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from PIL import Image

from qanim.__main__ import main
from qanim.book import FORMATS, REGISTRY, STYLES, render, select
from qanim.book.registry import CHAPTER_MODULES
from qanim.book.rendering import render_one
from qanim.notebooks import figure_calls

ROOT = Path(__file__).parent.parent
SVG = "{http://www.w3.org/2000/svg}"


def _assert_picture(path: Path, size: tuple[int, int] | None = None) -> None:
    """A real PNG: the expected size, mostly one background colour, but not only that."""
    image = np.asarray(Image.open(path).convert("RGB"))
    if size is not None:
        assert image.shape[1::-1] == size, path
    colours, counts = np.unique(image.reshape(-1, 3), axis=0, return_counts=True)
    assert len(colours) > 20 and counts.max() / counts.sum() < 0.97, path


def _figure_calls(notebook: Path, chapter: int) -> set[str]:
    """The names the notebook imports from ``qanim.figures.chNN`` and calls."""
    cells = json.loads(notebook.read_text(encoding="utf-8"))
    return set(figure_calls(cells, f"qanim.figures.ch{chapter:02d}"))


CHAPTERS = sorted(int(p.name[:2]) for p in (ROOT / "chapters").glob("[0-9][0-9]-*.ipynb"))


def test_every_chapter_has_a_figure_module():
    assert [int(m[-2:]) for m in CHAPTER_MODULES] == CHAPTERS


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_every_chapter_has_three_figures_and_calls_each(chapter):
    registered = {e.make.__name__ for e in select() if e.chapter == chapter}
    assert len(registered) >= 3, f"chapter {chapter} registers {sorted(registered)}"
    (notebook,) = (ROOT / "chapters").glob(f"{chapter:02d}-*.ipynb")
    unused = registered - _figure_calls(notebook, chapter)
    assert not unused, f"{notebook.name} does not import and call {sorted(unused)}"


def test_the_call_check_sees_a_missing_call():
    cells = [
        {"cell_type": "code", "source": ["from qanim.figures.ch03 import gimbal_at_lock, x\n"]},
        {"cell_type": "markdown", "source": ["x()"]},
        {"cell_type": "code", "source": ["%matplotlib inline"]},  # not Python: skipped
        {"cell_type": "code", "source": ["y = x()\n", "gimbal_at_lock  # shown, not called"]},
    ]
    assert figure_calls({"cells": cells}, "qanim.figures.ch03") == {"x": 3}


def test_every_figure_renders(tmp_path):
    for entry in select():
        (path,) = render_one(entry, tmp_path, ["png"], dpi=40, size=(300, 220))
        _assert_picture(path, (300, 220))


def test_every_figure_fits_the_pixel_limits_at_the_highest_dpi():
    """``--dpi`` stops at MAX_DPI so that every figure, at its own size, stays within
    MAX_SIDE pixels a side and MAX_PIXELS in all (checked up front, not after drawing)."""
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    from qanim.book.registry import MAX_DPI, check_size
    from qanim.book.rendering import drawable

    widest = 0.0
    for entry in select():
        shown = drawable(entry.make())
        if isinstance(shown, Figure):
            width, height = shown.get_size_inches() * MAX_DPI
            check_size(MAX_DPI, (round(width), round(height)))
            widest = max(widest, width / MAX_DPI)
            plt.close(shown)
        else:
            shown.close()
    print(f"widest figure {widest:g} in: {widest * MAX_DPI:.0f} pixels at {MAX_DPI} dpi")
    assert widest <= 12


def test_a_size_past_the_limits_is_refused_before_drawing(tmp_path):
    from qanim.book.registry import MAX_DPI

    for options, words in (
        ({"dpi": MAX_DPI + 1}, "dpi to be an integer from 1 to 600"),
        ({"dpi": 2.5}, "dpi to be an integer"),
        ({"size": (40000, 40000)}, "from 1 to 8192 pixels a side, got (40000, 40000)"),
        ({"size": (8192, 8192)}, "at most 33,554,432 pixels (8192 × 4096)"),
    ):
        with pytest.raises(ValueError) as refused:
            render(select(names=["gimbal"]), tmp_path / "out", **options, progress=False)
        assert words in str(refused.value)
    assert not (tmp_path / "out").exists()


def test_the_command_writes_each_format_and_an_index(tmp_path, capsys):
    names = ["joint-angle-curves", "gimbal"]  # a matplotlib figure and a pyvista scene
    main(["figures", "--only", *names, "--format", *FORMATS, "--out", str(tmp_path),
          "--size", "320x240", "--dpi", "80"])  # fmt: skip
    printed = capsys.readouterr().out.split()
    assert printed == [str(tmp_path / f"{n}.{f}") for n in names for f in FORMATS]
    for name in names:
        _assert_picture(tmp_path / f"{name}.png", (320, 240))
        assert (tmp_path / f"{name}.pdf").read_bytes().startswith(b"%PDF")
        assert (tmp_path / f"{name}.pdf").stat().st_size > 5000
    curves = ET.parse(tmp_path / "joint-angle-curves.svg").getroot()
    assert len(list(curves.iter(f"{SVG}path"))) > 10  # vectors
    assert len(list(curves.iter(f"{SVG}text"))) + len(list(curves.iter(f"{SVG}use"))) > 5
    scene = ET.parse(tmp_path / "gimbal.svg").getroot()
    assert len(list(scene.iter(f"{SVG}image"))) == 1  # the rendered scene, embedded
    assert b"/Image" in (tmp_path / "gimbal.pdf").read_bytes()
    index = (tmp_path / "index.md").read_text()
    assert REGISTRY["gimbal"].caption in index and "(gimbal.svg)" in index
    page = (tmp_path / "index.html").read_text()
    assert '<img src="joint-angle-curves.png"' in page and "Chapter 02" in page


def test_files_are_deterministic(tmp_path):
    entries = select(names=["lock-distance-maps", "gimbal-lock"])
    first = render(entries, tmp_path / "a", ["svg", "pdf", "png"], progress=False)
    second = render(entries, tmp_path / "b", ["svg", "pdf", "png"], progress=False)
    for a, b in zip(first, second):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_slides_style_has_large_type_and_thick_lines():
    with matplotlib.rc_context(STYLES["slides"]):
        figure = REGISTRY["joint-angle-curves"].make()
    axes = figure.axes[0]
    assert axes.lines[0].get_linewidth() >= 3 and axes.xaxis.label.get_size() >= 16


def test_chapter_and_list(capsys):
    main(["figures", "--chapter", "03", "--list"])
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 3 and all(line.startswith("03  ") for line in lines)
    assert any("lock-distance-maps" in line for line in lines)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--only", "gimbal", "nope"], "unknown figure 'nope'"),
        (["--chapter", "99"], "no figures for chapter 99"),
        (["--chapter", "two"], "expected a chapter number"),
        (["--size", "300"], "expected WIDTHxHEIGHT"),
        (["--dpi", "0"], "expected an integer from 1 to 600"),
        (["--dpi", "601"], "expected an integer from 1 to 600"),
        (["--size", "8193x10"], "expected size from 1 to 8192 pixels a side"),
        (["--size", "8000x5000"], "at most 33,554,432 pixels"),
        (["--style", "poster"], "invalid choice: 'poster'"),
    ],
)
def test_bad_choices_are_one_line_with_status_2(args, message, tmp_path, capsys):
    with pytest.raises(SystemExit) as stopped:
        main(["figures", "--out", str(tmp_path / "out"), *args])
    err = capsys.readouterr().err
    assert stopped.value.code == 2 and len(err.splitlines()) == 1 and message in err
    assert not (tmp_path / "out").exists()


def test_library_errors():
    with pytest.raises(ValueError, match="unknown figure 'nope'"):
        select(names=["nope"])
    with pytest.raises(ValueError, match="expected formats from png, svg, pdf"):
        render(select(names=["gimbal"]), "unused", ["jpg"])
    with pytest.raises(ValueError, match="figure 'gimbal' is registered twice"):
        from qanim.book import register

        register("gimbal", 2, "again")(lambda: None)
