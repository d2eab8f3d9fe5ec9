"""The wheel a user installs: built from the clone, it ships the chapters (no symbolic link)."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

from qanim import notebooks

ROOT = Path(__file__).resolve().parents[2]


def test_a_built_wheel_ships_the_chapters(tmp_path):
    """``pip wheel .`` (build isolation: fetches setuptools) holds every chapter, no link."""
    built = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "-q", "-w", str(tmp_path)],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert built.returncode == 0, built.stderr
    (wheel,) = tmp_path.glob("qanim-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    shipped = sorted(n.removeprefix("qanim/chapters/") for n in names if "/chapters/" in n)
    assert shipped == [p.name for p in notebooks.chapter_sources(ROOT / "chapters")]
    assert "qanim/data/cmu_01_01_excerpt.bvh" in names and "qanim/figures/ch09.py" in names
