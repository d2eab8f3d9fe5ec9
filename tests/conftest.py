"""Shared test set-up: hypothesis profiles, strategies for quaternions, and the browser tests'
JupyterLab and Chromium (one of each per worker, for the whole run)."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from contextlib import ExitStack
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


class BrowserProcesses:
    """JupyterLab, Chromium and the open chapter, shared by the browser tests one after another:
    started when a test first needs them, stopped once the next test needs none (Playwright's
    sync API keeps an asyncio loop running in this thread meanwhile, which the tests of the
    explorers' scheduling on the kernel's event loop must not see)."""

    def __init__(self, factory: pytest.TempPathFactory) -> None:
        self.factory = factory
        self.stack = ExitStack()
        self.started: dict[str, Any] = {}

    def _start(self, name: str, make: Callable[[], Any]) -> Any:
        if name not in self.started:
            self.started[name] = make()
        return self.started[name]

    def lab(self) -> tuple[str, Path]:
        from harness.browser import jupyter_lab

        return self._start(
            "lab", lambda: self.stack.enter_context(jupyter_lab(self.factory.mktemp("lab")))
        )

    def browser(self) -> Any:
        from harness.browser import chromium

        return self._start(
            "browser",
            lambda: self.stack.enter_context(chromium(self.factory.mktemp("chromium"))),
        )

    def chapters(self) -> Any:
        from harness.browser import OpenChapters

        def make() -> OpenChapters:
            opened = OpenChapters(self.browser(), self.lab())
            self.stack.callback(opened.close)
            return opened

        return self._start("chapters", make)

    def stop(self) -> None:
        self.started.clear()
        self.stack.close()


@pytest.fixture(scope="session")
def browser_processes(tmp_path_factory: pytest.TempPathFactory) -> Iterator[BrowserProcesses]:
    processes = BrowserProcesses(tmp_path_factory)
    yield processes
    processes.stop()


@pytest.fixture
def lab(browser_processes: BrowserProcesses) -> tuple[str, Path]:
    """JupyterLab with default settings on a copy of the chapters: (URL, folder)."""
    return browser_processes.lab()


@pytest.fixture
def browser(browser_processes: BrowserProcesses) -> Any:
    """Headless Chromium, started here and connected to over CDP."""
    return browser_processes.browser()


@pytest.fixture
def chapters(browser_processes: BrowserProcesses) -> Any:
    """Chapters opened and run in JupyterLab, each once for all its browser tests
    (:class:`harness.browser.OpenChapters`)."""
    return browser_processes.chapters()


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_teardown(item: pytest.Item, nextitem: pytest.Item | None) -> None:
    """Close a chapter's page (and its kernel) once the next test is not one of its; stop the
    browser tests' processes once the next test needs none of them."""
    processes = getattr(item, "funcargs", {}).get("browser_processes")
    if processes is None:
        return
    if nextitem is None or not {"lab", "browser", "chapters"} & set(nextitem.fixturenames):
        processes.stop()
        return
    opened = processes.started.get("chapters")
    following = getattr(nextitem, "callspec", None)
    if opened is not None and opened.view is not None and (
        following is None or following.params.get("chapter") != opened.view.chapter
    ):
        opened.close()
