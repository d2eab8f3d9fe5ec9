"""``python -m qanim handout``: student notebooks without solutions, instructor ones with."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from qanim.__main__ import main
from qanim.book.handout import write_handouts
from qanim.notebooks import is_solution

ROOT = Path(__file__).parent.parent
CHAPTERS = ROOT / "chapters"


def _cells(path: Path) -> list[dict]:
    return json.loads(path.read_text(encoding="utf-8"))["cells"]


def test_students_get_no_solutions_and_instructors_get_the_chapter(tmp_path, capsys):
    main(["handout", "--chapter", "1", "4", "--out", str(tmp_path), "--chapters", str(CHAPTERS)])
    printed = capsys.readouterr().out.split()
    assert len(printed) == 4 and all(Path(p).exists() for p in printed)
    for name in ("01-articulated-figures.ipynb", "04-quaternion-algebra.ipynb"):
        original = _cells(CHAPTERS / name)
        student, instructor = (
            _cells(tmp_path / "student" / name),
            _cells(tmp_path / "instructor" / name),
        )
        assert instructor == original and any(map(is_solution, original))
        assert not any(map(is_solution, student))
        assert student == [c for c in original if not is_solution(c)]
    assert sorted(p.name for p in (tmp_path / "student").iterdir()) == [
        "01-articulated-figures.ipynb",
        "04-quaternion-algebra.ipynb",
    ]


def test_a_student_notebook_passes_nbval_with_its_checkers_unsolved(tmp_path):
    (student,) = [p for p in write_handouts(CHAPTERS, tmp_path, [1]) if p.parent.name == "student"]
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "agg"}
    command = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--nbval-lax"]
    result = subprocess.run(
        [*command, "--nbval-current-env", student.name],
        cwd=student.parent, env=env, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert result.returncode == 0, result.stdout[-2000:]
    assert " passed" in result.stdout and "failed" not in result.stdout


def test_checkers_say_not_yet_solved(tmp_path):
    import nbformat
    from nbclient import NotebookClient

    (student,) = [p for p in write_handouts(CHAPTERS, tmp_path, [1]) if p.parent.name == "student"]
    notebook = nbformat.read(student, as_version=4)
    NotebookClient(notebook, timeout=600, resources={"metadata": {"path": str(ROOT)}}).execute()
    checks = [c for c in notebook.cells if "check_" in c.source and c.cell_type == "code"]
    shown = [json.dumps(c.outputs) for c in checks if "raise NotImplementedError" in c.source]
    assert len(shown) == 3 and all("Not yet solved" in text for text in shown)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--chapter", "42"], "no chapter 42: expected one of 1, 2"),
        (["--chapters", "."], "no chapters (NN-*.ipynb) found in '.'"),
    ],
)
def test_bad_choices_are_one_line_with_status_2(args, message, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as stopped:
        main(["handout", "--out", "out", "--chapters", str(CHAPTERS), *args])
    err = capsys.readouterr().err
    assert stopped.value.code == 2 and len(err.splitlines()) == 1 and message in err
    assert not (tmp_path / "out").exists()


MALFORMED = {
    "invalid JSON": ('{"cells": [', "not a notebook: invalid JSON at line 1, column 12"),
    "not UTF-8": (b'{"cells": "\xff"}', "not a notebook: not UTF-8 text"),
    "a JSON list": ("[1, 2]", "not a notebook: expected a JSON object with 'nbformat'"),
    "nbformat 3": ('{"nbformat": 3, "worksheets": []}', "nbformat 3 notebook: expected nbformat 4"),
    "no cells": ('{"nbformat": 4, "metadata": {}}', "expected 'cells', each with a cell_type"),
    "a bare cell": ('{"nbformat": 4, "cells": [{"source": "x"}]}', "each with a cell_type"),
}


def _malformed(folder: Path, text: str | bytes) -> Path:
    """A chapter folder with one good chapter (01) and one malformed one (02)."""
    folder.mkdir()
    (folder / "01-good.ipynb").write_text((CHAPTERS / "01-articulated-figures.ipynb").read_text())
    bad = folder / "02-bad.ipynb"
    bad.write_bytes(text if isinstance(text, bytes) else text.encode())
    return bad


@pytest.mark.parametrize("kind", sorted(MALFORMED))
def test_a_malformed_notebook_is_named_with_what_is_wrong(kind, tmp_path, capsys):
    """A JSON error without the file's name, and a KeyError traceback for nbformat 3, before:
    now a ValueError naming the file and what is wrong (the library), and one line with
    status 2 (the command), both before anything is written."""
    text, expected = MALFORMED[kind]
    bad = _malformed(tmp_path / "chapters", text)
    with pytest.raises(ValueError, match=rf"^{re.escape(str(bad))}: .*{re.escape(expected)}"):
        write_handouts(bad.parent, tmp_path / "library")
    assert not (tmp_path / "library").exists()
    with pytest.raises(SystemExit) as stopped:
        main(["handout", "--chapters", str(bad.parent), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert stopped.value.code == 2 and len(err.splitlines()) == 1, err
    assert str(bad) in err and expected in err
    assert not (tmp_path / "out").exists()
    assert len(write_handouts(bad.parent, tmp_path / "one", [1])) == 2  # the good one alone
