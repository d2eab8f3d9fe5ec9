"""Every chapter in a real browser: JupyterLab (default settings) + Debian's Chromium.

For each chapter the test opens it in JupyterLab, runs all cells from the Run menu, and
checks what a student would see: every cell ran, no error or warning output, no "Error
displaying widget", no page errors. Then it drags the first slider of the chapter with the
keyboard and checks that the view beside it changed, is a real rendered frame (mostly
background, a moderate number of colours — not black, not pixel noise) and settles.

Playwright's sync API handles events (and so the offline routing of requests) only while the
test calls into it: waits use ``page.wait_for_timeout``, never ``time.sleep``.

Chromium is started by the test itself (headless, remote debugging on a free loopback port)
and driven through Playwright's CDP connection, so both processes are ours to stop by pid,
always. Every request to a non-loopback address is blocked: the book must work offline.

Without /usr/bin/chromium or Playwright the tests skip with the reason, unless
``QANIM_REQUIRE_BROWSER=1`` (set by ``.ci/run``), where a skip would hide a failure and
becomes one. Screenshots of failures are kept in a temporary folder whose path is printed.
"""

from __future__ import annotations

import io
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from urllib.parse import urlparse

import numpy as np
import pytest

CHROMIUM = Path("/usr/bin/chromium")
ROOT = Path(__file__).parent.parent
CHAPTERS = sorted((ROOT / "chapters").glob("[0-9][0-9]-*.ipynb"))
TOKEN = "qanim-browser-test"
ARTIFACTS = Path(tempfile.mkdtemp(prefix="qanim-browser-"))


def _missing() -> str:
    if not CHROMIUM.exists():
        return f"{CHROMIUM} not found (apt-get install chromium)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "Playwright is not installed (pip install playwright; never `playwright install`)"
    return ""


REASON = _missing()
if REASON and os.environ.get("QANIM_REQUIRE_BROWSER") == "1":
    raise RuntimeError(f"browser tests are required here but cannot run: {REASON}")
pytestmark = [pytest.mark.browser, pytest.mark.skipif(bool(REASON), reason=REASON)]


# ---- processes --------------------------------------------------------------------------------


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for(url: str, timeout: float, process: subprocess.Popen) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise RuntimeError(
                f"{process.args[0]} exited with {process.returncode} before {url} answered"
            )
        try:
            with urllib.request.urlopen(url, timeout=2):
                return
        except OSError:
            time.sleep(0.25)
    raise TimeoutError(f"{url} did not answer within {timeout:.0f} s")


def _stop(process: subprocess.Popen) -> None:
    """Stop a process and its children (it leads its own process group)."""
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGTERM)
        try:
            process.wait(10)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait(10)


@pytest.fixture(scope="module")
def lab(tmp_path_factory) -> Iterator[tuple[str, Path]]:
    """JupyterLab with default settings on a copy of the chapters; yields (URL, folder)."""
    home = tmp_path_factory.mktemp("lab")
    book = home / "chapters"
    shutil.copytree(ROOT / "chapters", book)
    port = _free_port()
    env = {
        **os.environ,
        "JUPYTER_RUNTIME_DIR": str(home / "runtime"),
        "JUPYTER_CONFIG_DIR": str(home / "config"),
        "MPLBACKEND": "agg",
    }
    command = [
        sys.executable,
        "-m",
        "jupyter",
        "lab",
        "--no-browser",
        "--allow-root",
        "--ServerApp.ip=127.0.0.1",
        f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={TOKEN}",
        f"--ServerApp.root_dir={book}",
        f"--LabApp.user_settings_dir={home / 'settings'}",
        f"--LabApp.workspaces_dir={home / 'workspaces'}",
        "--LabApp.news_url=",
        "--LabApp.check_for_updates_class=jupyterlab.handlers.announcements.NeverCheckForUpdate",
    ]
    log = open(home / "server.log", "w")  # closed in the finally below
    server = subprocess.Popen(
        command, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
    )
    try:
        url = f"http://127.0.0.1:{port}"
        _wait_for(f"{url}/api/status?token={TOKEN}", 60, server)
        yield url, book
    finally:
        _stop(server)
        log.close()
        shutil.copy(home / "server.log", ARTIFACTS / "server.log")


@pytest.fixture(scope="module")
def browser(tmp_path_factory) -> Iterator[object]:
    """Headless Chromium, started here and connected to over CDP."""
    from playwright.sync_api import sync_playwright

    port = _free_port()
    profile = tmp_path_factory.mktemp("chromium")
    command = [
        str(CHROMIUM),
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-dev-shm-usage",
        f"--user-data-dir={profile}",
        "--remote-debugging-address=127.0.0.1",
        f"--remote-debugging-port={port}",
        "--window-size=1400,1000",
        "about:blank",
    ]
    chromium = subprocess.Popen(
        command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    try:
        _wait_for(f"http://127.0.0.1:{port}/json/version", 30, chromium)
        with sync_playwright() as playwright:
            connected = playwright.chromium.connect_over_cdp(f"http://127.0.0.1:{port}")
            yield connected
            connected.close()
    finally:
        _stop(chromium)


# ---- what a student sees ----------------------------------------------------------------------


class Page:
    """One chapter open in JupyterLab, with the console errors and blocked requests seen."""

    def __init__(self, browser, lab: tuple[str, Path], chapter: Path) -> None:
        self.lab, self.book = lab
        self.context = browser.new_context(viewport={"width": 1400, "height": 1000})
        self.context.route("**/*", self._offline_only)
        self.page = self.context.new_page()
        self.page.set_default_timeout(60_000)
        self.errors: list[str] = []
        self.blocked: list[str] = []
        self.page.on("pageerror", lambda error: self.errors.append(f"page error: {error}"))
        self.page.on("console", self._console)
        self.chapter = chapter
        # A workspace per chapter: JupyterLab reopens no other tab.
        self.page.goto(
            f"{self.lab}/lab/workspaces/{chapter.stem}/tree/{chapter.name}?token={TOKEN}"
        )

    def _offline_only(self, route) -> None:
        host = urlparse(route.request.url).hostname or ""
        if route.request.url.startswith(("data:", "blob:")) or host in ("127.0.0.1", "localhost"):
            route.continue_()
        else:
            self.blocked.append(route.request.url)
            route.abort()

    def _console(self, message) -> None:
        if message.type == "error":
            self.errors.append(f"console error: {message.text}")

    def screenshot(self, label: str) -> Path:
        path = ARTIFACTS / f"{self.chapter.stem}-{label}.png"
        self.page.screenshot(path=str(path), full_page=False)
        return path

    def _wait_for_idle_kernel(self, timeout: float) -> None:
        """Wait until the server reports this notebook's kernel started and idle."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with urllib.request.urlopen(f"{self.lab}/api/sessions?token={TOKEN}") as answer:
                sessions = json.load(answer)
            states = [
                s["kernel"]["execution_state"]
                for s in sessions
                if s["path"].endswith(self.chapter.name) and s.get("kernel")
            ]
            if "idle" in states:
                return
            self.page.wait_for_timeout(250)  # (not time.sleep: this lets Playwright route requests)
        raise AssertionError(f"the kernel of {self.chapter.name} did not start in {timeout:.0f} s")

    def saved(self) -> dict:
        """Save the notebook from the page (Ctrl+S) and read what JupyterLab wrote."""
        self.page.keyboard.press("Control+s")
        self.page.wait_for_timeout(700)
        return json.loads((self.book / self.chapter.name).read_text(encoding="utf-8"))

    def run_all(self, timeout: float = 120) -> dict:
        """Run → Run All Cells; wait until every code cell has run; return the saved notebook.

        JupyterLab renders only the cells near the viewport, so progress is read from the
        notebook that the page saves, not from the page.
        """
        page = self.page
        page.wait_for_selector(".jp-Notebook .jp-Cell")
        self._wait_for_idle_kernel(timeout=120)
        page.click(".jp-Notebook .jp-Cell")  # focus the notebook, so Ctrl+S saves it
        page.click(".lm-MenuBar-itemLabel:text-is('Run')")
        page.click(".lm-Menu-itemLabel:text-is('Run All Cells')")
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            page.wait_for_timeout(1500)
            code = [c for c in self.saved()["cells"] if c["cell_type"] == "code"]
            failed = [o for c in code for o in c["outputs"] if o["output_type"] == "error"]
            assert not failed, f"a cell raised {failed[0]['ename']}: {failed[0]['evalue']}"
            if all(c["execution_count"] for c in code):
                return {"cells": code}
        ran = sum(bool(c["execution_count"]) for c in code)
        raise AssertionError(f"{ran} of {len(code)} cells ran in {timeout:.0f} s")

    def scroll_through(self) -> Iterator[None]:
        """Scroll the notebook from top to bottom, pausing at each screenful."""
        panel = self.page.locator(".jp-WindowedPanel-outer").first
        panel.evaluate("element => element.scrollTo(0, 0)")
        while True:
            self.page.wait_for_timeout(300)
            yield
            at_end = panel.evaluate(
                "e => { const y = e.scrollTop; e.scrollBy(0, 0.8 * e.clientHeight);"
                " return e.scrollTop === y; }"
            )
            if at_end:
                return


def _frame_statistics(png: bytes) -> dict[str, float]:
    """Background fraction (pixels within 12 levels of the most common colour), distinct
    colours per pixel, and the mean level."""
    from PIL import Image

    rgb = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).reshape(-1, 3).astype(int)
    colours, counts = np.unique(rgb, axis=0, return_counts=True)
    background = colours[np.argmax(counts)]
    near = np.abs(rgb - background).max(axis=1) <= 12
    return {
        "background": float(near.mean()),
        "colours": len(colours) / len(rgb),
        "mean": float(rgb.mean()),
    }


def assert_real_frame(png: bytes) -> None:
    stats = _frame_statistics(png)
    assert stats["mean"] > 40, f"the frame is (nearly) black: {stats}"
    assert stats["background"] > 0.35, f"too little background — noise, not a scene: {stats}"
    assert stats["background"] < 0.995, f"the frame is empty: {stats}"
    # shading and JPEG give a rendered frame many colours, but noise gives nearly one a pixel
    assert 1e-4 < stats["colours"] < 0.25, f"implausible share of distinct colours: {stats}"


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_chapter_in_jupyterlab(browser, lab, chapter):
    view = Page(browser, lab, chapter)
    try:
        check_chapter(view)
    except BaseException:
        print(f"screenshot of the failure: {view.screenshot('failure')}")
        print(f"server log: {ARTIFACTS / 'server.log'}")
        raise
    finally:
        view.context.close()


def check_chapter(view: Page) -> None:
    notebook = view.run_all()
    streams = [o for c in notebook["cells"] for o in c["outputs"] if o["output_type"] == "stream"]
    stderr = [o["text"] for o in streams if o["name"] == "stderr"]
    assert not stderr, f"warning or error text in a cell's output: {stderr[:2]}"
    handle = None
    for _ in view.scroll_through():
        text = view.page.inner_text(".jp-Notebook")
        assert "Error displaying widget" not in text
        sliders = view.page.locator(".jp-OutputArea-output .noUi-handle")
        if handle is None and sliders.count():
            handle = sliders.first
            check_first_slider(view, handle)
    widgets_shown = any(
        "application/vnd.jupyter.widget-view+json" in o.get("data", {})
        for c in notebook["cells"]
        for o in c["outputs"]
    )
    assert (handle is not None) == widgets_shown, "explorers were displayed but no slider found"
    assert not view.errors, view.errors
    if view.blocked:
        print(f"blocked requests to other hosts (the book works without them): {view.blocked}")


def check_first_slider(view: Page, handle) -> None:
    """Drag the first slider; its explorer's view must change to a real, stable frame."""
    explorer = handle.locator("xpath=ancestor::div[contains(@class, 'jp-OutputArea-output')]")
    image = explorer.locator("img").first
    image.scroll_into_view_if_needed()
    image.wait_for(state="visible")
    before = image.screenshot()
    assert_real_frame(before)
    handle.focus()
    for _ in range(15):
        handle.press("ArrowRight")
    handle.page.wait_for_timeout(1500)  # a new frame reaches the page ~0.4 s after a step
    after = image.screenshot()
    handle.page.wait_for_timeout(1000)
    settled = image.screenshot()
    view.screenshot("after-slider")
    explorer.screenshot(path=str(ARTIFACTS / f"{view.chapter.stem}-explorer.png"))
    assert after != before, "the view did not change when the slider moved"
    assert_real_frame(after)
    assert settled == after, "the view kept changing after the slider stopped"
