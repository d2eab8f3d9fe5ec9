"""Nothing counts the chapters: a chapter's notebook ``chapters/NN-*.ipynb``, its figures
``qanim/figures/chNN.py`` and its checkers ``qanim/exercises/chNN.py`` are found by name, so
adding chapter 12 is adding those files, with no list to edit."""

from __future__ import annotations

import inspect
import os
import shutil
import subprocess
import sys
from pathlib import Path

import qanim.exercises
from qanim.book import registry, select
from qanim.notebooks import CHAPTERS, chapter_modules, chapter_sources

ROOT = Path(__file__).resolve().parents[1]


def test_every_notebook_has_a_figure_module_and_an_exercise_module_and_nothing_else_does():
    numbers = [int(p.name[:2]) for p in chapter_sources(CHAPTERS)]
    assert numbers and list(chapter_modules("qanim.figures")) == numbers
    assert list(chapter_modules("qanim.exercises")) == numbers
    assert registry.CHAPTER_MODULES == tuple(chapter_modules("qanim.figures").values())


def test_every_figure_is_registered_under_the_chapter_of_its_module():
    wrong = {
        e.name: (e.chapter, e.make.__module__)
        for e in select()
        if e.make.__module__ != chapter_modules("qanim.figures").get(e.chapter)
    }
    assert not wrong, f"registered under another chapter than its module's: {wrong}"


def test_every_checker_of_every_chapter_is_re_exported_once():
    defined = [
        function
        for name in chapter_modules("qanim.exercises").values()
        for function in vars(sys.modules[name]).values()
        if inspect.isfunction(function)
        and function.__name__.startswith("check_")
        and function.__module__ == name
    ]
    assert len(defined) == len(qanim.exercises.CHECKERS), "two chapters define one name"
    assert set(qanim.exercises.CHECKERS.values()) == set(defined)
    assert all(getattr(qanim.exercises, f.__name__) is f for f in defined)
    assert set(qanim.exercises.__all__) >= {f.__name__ for f in defined}


def test_chapter_modules_are_chNN_by_name(tmp_path, monkeypatch):
    package = tmp_path / "somebook"
    package.mkdir()
    for name in ("__init__", "ch01", "ch12", "ch1", "ch123", "chapter01", "curves"):
        (package / f"{name}.py").write_text("")
    (package / "ch02").mkdir()  # a subpackage is a module too
    (package / "ch02" / "__init__.py").write_text("")
    monkeypatch.syspath_prepend(str(tmp_path))
    assert chapter_modules("somebook") == {
        1: "somebook.ch01", 2: "somebook.ch02", 12: "somebook.ch12"
    }
    assert "somebook.ch12" not in sys.modules  # found, not imported


TWELVE_FIGURE = '''
import matplotlib.pyplot as plt

from qanim.book.registry import register


@register("twelve", 12, "A new chapter's figure.")
def twelve():
    return plt.figure()
'''
TWELVE_CHECKER = "def check_twelve(student):\n    return student()\n"
FOUND = """
from qanim.book import select
from qanim.exercises import check_twelve
from qanim.notebooks import CHAPTERS, chapter_sources, choose

assert check_twelve(lambda: 12) == 12
assert [e.chapter for e in select(chapters=[12])] == [12]
assert [p.name for p in choose(chapter_sources(CHAPTERS), [12])] == ["12-new.ipynb"]
print("found")
"""


def test_a_twelfth_chapter_is_found_where_its_files_are_dropped(tmp_path):
    """The recipe for a new chapter: its three files, and nothing else, on a copy of qanim."""
    shutil.copytree(ROOT / "qanim", tmp_path / "qanim", ignore=shutil.ignore_patterns("__py*"))
    (tmp_path / "qanim" / "figures" / "ch12.py").write_text(TWELVE_FIGURE)
    (tmp_path / "qanim" / "exercises" / "ch12.py").write_text(TWELVE_CHECKER)
    (tmp_path / "chapters").mkdir()
    for name in ("01-old.ipynb", "12-new.ipynb"):
        (tmp_path / "chapters" / name).write_text("{}")
    env = {**os.environ, "PYTHONPATH": str(tmp_path), "MPLBACKEND": "Agg"}
    run = subprocess.run(
        [sys.executable, "-c", FOUND], cwd=tmp_path, env=env, capture_output=True, text=True
    )
    assert run.returncode == 0 and run.stdout == "found\n", run.stderr
