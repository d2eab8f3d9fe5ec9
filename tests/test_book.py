"""``python -m qanim book``: a Sphinx + myst-nb site, checked in headless Chromium offline.

The book is built on two chapters (01 with 3D scenes and figures, 04 with displayed math and
an explorer) to keep the test fast; tiny notebooks check the failure message and
``--no-solutions``. The browser part reuses the browser tests' Chromium (``tests/conftest.py``).
"""

from __future__ import annotations

import functools
import http.server
import json
import shutil
import threading
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from urllib.parse import urljoin

import pytest

from harness.browser import REASON, blocked_requests
from qanim import book, notebooks

pytest.importorskip("myst_nb", reason="the book needs the [book] extra")

ROOT = Path(__file__).parent.parent
TWO = ["01-articulated-figures.ipynb", "04-quaternion-algebra.ipynb"]


def _notebook(path: Path, *cells: tuple[str, str, list[str]]) -> Path:
    """Write a notebook of ``(kind, source, tags)`` cells."""
    notebook = {
        "cells": [
            {"cell_type": kind, "metadata": {"tags": tags}, "source": source}
            | ({"outputs": [], "execution_count": None} if kind == "code" else {})
            for kind, source, tags in cells
        ],
        "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3"}},
        "nbformat": 4,
        "nbformat_minor": 4,
    }
    path.write_text(json.dumps(notebook), encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    chapters = tmp_path_factory.mktemp("chapters")
    for name in TWO:
        shutil.copy(ROOT / "chapters" / name, chapters)
    out = tmp_path_factory.mktemp("site")
    pages = book.build(out, chapters)
    assert pages == [out / "index.html", *(out / n.replace(".ipynb", ".html") for n in TWO)]
    return out


def test_pages_are_offline_and_complete(site):
    landing = (site / "index.html").read_text(encoding="utf-8")
    assert landing.count('<img alt="') >= 2  # a picture per chapter
    chapter = (site / "04-quaternion-algebra.html").read_text(encoding="utf-8")
    assert "_static/mathjax/tex-chtml.js" in chapter and (site / "_static/mathjax").is_dir()
    assert "data:image/jpeg;base64," in chapter  # an explorer's static view
    assert "Traceback" not in chapter and "Not yet solved" in chapter
    for page in [*site.glob("*.html"), *site.glob("scenes/*.html")]:
        text = page.read_text(encoding="utf-8")
        assert 'src="http' not in text and "cdn." not in text, page.name
    first = (site / "01-articulated-figures.html").read_text(encoding="utf-8")
    for text, scene in ((first, "mocap-frames"), (chapter, "axis-angle-turn")):
        assert text.count("<iframe") == text.count(f'<iframe src="scenes/{scene}.html"') == 1
    assert (site / "scenes/mocap-frames.html").stat().st_size > 100_000  # the renderer is inlined


def test_a_failing_chapter_names_the_cell(tmp_path):
    _notebook(
        tmp_path / "01-broken.ipynb",
        ("markdown", "# Broken", []),
        ("code", "x = 1", []),
        ("code", "raise ValueError('the third cell fails')", []),
    )
    with pytest.raises(book.ChapterError, match=r"01-broken\.ipynb, cell 3 .*third cell fails"):
        book.build(tmp_path / "out", tmp_path)


def test_a_failing_cell_below_a_scene_keeps_its_number(tmp_path):
    """The iframe cell the book adds below a scene does not shift the cell numbers reported."""
    _notebook(
        tmp_path / "01-scene.ipynb",
        ("markdown", "# Scene", []),
        ("code", "from qanim.figures.ch01 import skeleton_frames\nskeleton_frames()", []),
        ("code", "raise ValueError('the cell below the scene fails')", []),
    )
    with pytest.raises(book.ChapterError, match=r"01-scene\.ipynb, cell 3 .*below the scene"):
        book.build(tmp_path / "out", tmp_path)
    built = json.loads((tmp_path / "out/.build/instructor/source/01-scene.ipynb").read_text())
    assert [c.get("id") for c in built["cells"]][2] == "rotatable-mocap-frames"


def test_without_solutions(tmp_path):
    _notebook(
        tmp_path / "01-tiny.ipynb",
        ("markdown", "# Tiny", []),
        ("code", "print('exercise')", []),
        ("code", "print('the' + ' reference solution')", ["solution"]),
    )
    student = (book.build(tmp_path / "student", tmp_path, solutions=False))[1].read_text()
    teacher = (book.build(tmp_path / "teacher", tmp_path))[1].read_text()
    assert "exercise" in student and "reference solution" not in student
    assert "the reference solution" in teacher


# ---- in a real browser --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def served(site) -> Iterator[str]:
    """The site on a loopback file server; yields its URL."""
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(site))
    handler.log_message = lambda *args: None
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


class OfflinePage:
    """A browser tab, offline (:data:`harness.browser.NOWHERE`: requests to other hosts fail
    and are recorded), that records the page's errors."""

    def __init__(self, browser) -> None:
        self.context = browser.new_context(viewport={"width": 1300, "height": 900})
        self.page = self.context.new_page()
        self.errors: list[str] = []
        self.blocked = blocked_requests(self.page)
        self.page.on("pageerror", lambda error: self.errors.append(f"page error: {error}"))
        self.page.on("console", self._console)

    def _console(self, message) -> None:
        # the browser asks every site for /favicon.ico (not the page); the book has none
        if message.type == "error" and not message.location["url"].endswith("/favicon.ico"):
            self.errors.append(f"console: {message.text}")

    def open(self, url: str) -> None:
        self.page.goto(url, wait_until="load")
        # MathJax (deferred) has started by "load"; its startup promise resolves once typeset
        self.page.evaluate(
            "async () => { if (window.MathJax && MathJax.startup) await MathJax.startup.promise; }"
        )
        self.page.wait_for_timeout(300)


@pytest.mark.browser
@pytest.mark.skipif(bool(REASON), reason=REASON)
def test_every_page_in_chromium_offline(site, served, browser):
    tab = OfflinePage(browser)
    pages = ["index.html", *(n.replace(".ipynb", ".html") for n in TWO), "search.html"]
    links: set[str] = set()
    try:
        for name in pages:
            tab.open(urljoin(served, name))
            page = tab.page
            broken = page.evaluate(
                "() => [...document.images].filter(i => !(i.complete && i.naturalWidth > 0))"
                ".map(i => i.src.slice(0, 80))"
            )
            assert not broken, f"{name}: images that did not load: {broken}"
            if name != "search.html":
                assert page.locator("img").count() >= 2, name
            if name == "04-quaternion-algebra.html":
                assert page.locator("mjx-container").count() > 10, "math was not typeset"
                assert "\\begin{pmatrix}" not in page.inner_text("main")  # no raw LaTeX
            if name != "index.html" and name != "search.html":
                assert page.locator("a.left-prev, a.right-next").count() >= 1, name
            hrefs = page.evaluate(
                "() => [...document.querySelectorAll('a[href]')].map(a => a.href)"
            )
            links |= {h.split("#")[0] for h in hrefs if h.startswith(served)}
        tab.open(urljoin(served, "search.html?q=quaternion"))
        tab.page.wait_for_selector("#search-results li", timeout=30_000)
        assert tab.page.locator("#search-results li").count() >= 1
        assert not tab.errors, tab.errors
        assert not tab.blocked, f"requests to other hosts: {tab.blocked}"
    finally:
        tab.context.close()
    assert {urljoin(served, n) for n in pages} <= links  # every page is linked
    for link in sorted(links):
        with urllib.request.urlopen(link, timeout=10) as answer:  # navigation resolves
            assert answer.status == 200, link


@pytest.mark.browser
@pytest.mark.skipif(bool(REASON), reason=REASON)
def test_the_main_3d_scene_turns_in_the_page(site, served, browser):
    tab = OfflinePage(browser)
    try:
        tab.open(urljoin(served, "01-articulated-figures.html"))
        frame = tab.page.locator("iframe[src='scenes/mocap-frames.html']")
        frame.scroll_into_view_if_needed()
        canvas = frame.content_frame.locator("canvas").first
        canvas.wait_for(timeout=60_000)
        tab.page.wait_for_timeout(1500)  # the renderer draws its first frame
        before = frame.screenshot()
        tab.page.wait_for_timeout(500)
        assert frame.screenshot() == before, "the scene does not hold still on its own"
        box = frame.bounding_box()
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        tab.page.mouse.move(x, y)
        tab.page.mouse.down()
        tab.page.mouse.move(x + 120, y + 40, steps=8)
        tab.page.mouse.up()
        tab.page.wait_for_timeout(800)
        assert frame.screenshot() != before, "dragging did not turn the scene"
        assert not tab.errors, tab.errors
        assert not tab.blocked, f"requests to other hosts: {tab.blocked}"
    finally:
        tab.context.close()


def test_without_shipped_chapters_the_command_says_to_pass_chapters(tmp_path, monkeypatch, capsys):
    from qanim.__main__ import main

    monkeypatch.setattr(notebooks, "CHAPTERS", tmp_path / "not-shipped")
    for command in ("book", "handout"):
        with pytest.raises(SystemExit) as stopped:
            main([command, "--out", str(tmp_path / "out")])
        err = capsys.readouterr().err
        assert stopped.value.code == 2 and len(err.splitlines()) == 1, err
        assert "no chapters (NN-*.ipynb) found" in err and "pass --chapters DIR" in err
    assert not (tmp_path / "out").exists()


def test_a_clone_finds_its_own_chapters():
    assert notebooks.CHAPTERS == (ROOT / "chapters").resolve()
    assert not (ROOT / "qanim" / "chapters").exists()  # no link: Windows checkouts lack them


def test_pyproject_lists_every_package_and_maps_the_chapters():
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    setuptools = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in ROOT.glob("qanim/**/__init__.py")}
    assert set(setuptools["packages"]) == found | {"qanim.chapters"}
    assert setuptools["package-dir"] == {"qanim.chapters": "chapters"}


def test_an_unknown_chapter_is_one_line_with_status_2(tmp_path, capsys):
    from qanim.__main__ import main

    with pytest.raises(SystemExit) as stopped:
        main(["book", "--chapter", "42", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert stopped.value.code == 2 and err.count("\n") == 1 and "no chapter 42" in err
    assert not (tmp_path / "out").exists()


def test_a_malformed_notebook_is_one_line_naming_the_file_before_the_build(tmp_path, capsys):
    """An nbformat-3 notebook was a KeyError traceback, invalid JSON an error without the
    file's name: now one line naming the file and what is wrong, status 2, nothing built."""
    from qanim.__main__ import main

    folder = tmp_path / "chapters"
    folder.mkdir()
    old, broken = folder / "01-old.ipynb", folder / "02-broken.ipynb"
    old.write_text('{"nbformat": 3, "nbformat_minor": 0, "worksheets": []}')
    broken.write_text('{"cells": [}')
    for chapter, path, words in ((1, old, "nbformat 3 notebook: expected nbformat 4"),
                                 (2, broken, "invalid JSON at line 1, column 12")):
        with pytest.raises(ValueError, match=f"^{path}: .*{words}"):
            book.build(tmp_path / "library", folder, numbers=[chapter])
        with pytest.raises(SystemExit) as stopped:
            main(["book", "--chapters", str(folder), "--chapter", str(chapter),
                  "--out", str(tmp_path / "out")])
        err = capsys.readouterr().err
        assert stopped.value.code == 2 and len(err.splitlines()) == 1, err
        assert str(path) in err and words in err
    assert not (tmp_path / "out").exists() and not (tmp_path / "library").exists()
