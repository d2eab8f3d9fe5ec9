"""Shared test set-up: hypothesis profiles, strategies for quaternions, and the browser tests'
JupyterLab and Chromium (one of each per worker, for the whole run)."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from qanim import Quaternion

# CI replays the same examples every run (a red CI is then reproducible); locally hypothesis
# explores new examples each time.
settings.register_profile(
    "ci", derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")

finite = st.floats(-1.0, 1.0, allow_nan=False, allow_subnormal=False)


@st.composite
def quaternions(draw: st.DrawFn, unit: bool = False, min_norm: float = 1e-3) -> Quaternion:
    """Quaternions with components in [-1, 1] and norm at least ``min_norm``."""
    a = draw(arrays(np.float64, 4, elements=finite).filter(lambda a: np.linalg.norm(a) >= min_norm))
    return Quaternion(a / np.linalg.norm(a) if unit else a)


def rotations() -> st.SearchStrategy[Quaternion]:
    """Unit quaternions, i.e. rotations."""
    return quaternions(unit=True, min_norm=0.1)


vectors = arrays(np.float64, 3, elements=st.floats(-10.0, 10.0, allow_subnormal=False))


# ---- the browser tests' processes: started once per worker, when a test first needs them ----


@pytest.fixture(scope="session")
def lab(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[str, Path]]:
    """JupyterLab with default settings on a copy of the chapters; yields (URL, folder)."""
    from tests.browser_support import jupyter_lab

    with jupyter_lab(tmp_path_factory.mktemp("lab")) as running:
        yield running


@pytest.fixture(scope="session")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    """Headless Chromium, started here and connected to over CDP."""
    from tests.browser_support import chromium

    with chromium(tmp_path_factory.mktemp("chromium")) as connected:
        yield connected


@pytest.fixture(scope="session")
def chapters(browser: Any, lab: tuple[str, Path]) -> Iterator[Any]:
    """Chapters opened and run in JupyterLab, each once for all its browser tests
    (:class:`tests.browser_support.OpenChapters`)."""
    from tests.browser_support import OpenChapters

    opened = OpenChapters(browser, lab)
    yield opened
    opened.close()


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_teardown(item: pytest.Item, nextitem: pytest.Item | None) -> None:
    """Close a chapter's page (and its kernel) once the next test is not one of its."""
    opened = getattr(item, "funcargs", {}).get("chapters")
    if opened is None or opened.view is None:
        return
    following = getattr(nextitem, "callspec", None)
    if following is None or following.params.get("chapter") != opened.view.chapter:
        opened.close()
