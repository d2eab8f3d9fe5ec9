"""JupyterLab + Debian's Chromium, driven by Playwright: shared by the browser tests and
the benchmarks (``benchmarks/bench_browser.py``, ``bench_keyframes.py --browser``).

* :func:`jupyter_lab` starts JupyterLab with default settings on 127.0.0.1 (a fixed token, a
  private runtime, config, settings and workspace folder) on a copy of the chapters.
* :func:`chromium` starts headless Chromium with remote debugging on a free loopback port and
  yields Playwright's CDP connection to it. Both processes lead their own process group and are
  stopped by pid, always.
* :class:`Page` is one chapter open in JupyterLab, offline (every request to another host is
  blocked), with Run All and the page's errors.
* :class:`Kernel` runs code in a chapter's kernel (as a second client), to read what the
  explorers in it know: their values, a reference render, the kernel-side timings.

Playwright's sync API handles events only while the caller calls into it: waits use
``page.wait_for_timeout`` or a condition watched in the page, never ``time.sleep``.
"""

from __future__ import annotations

import inspect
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
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any
from urllib.parse import urlparse

import numpy as np

CHROMIUM = Path("/usr/bin/chromium")
ROOT = Path(__file__).parent.parent
CHAPTERS = sorted((ROOT / "chapters").glob("[0-9][0-9]-*.ipynb"))
TOKEN = "qanim-browser-test"
HANDLE = ".noUi-handle, input.qanim-slider"
"""A slider's handle: ipywidgets' (noUiSlider) or :class:`qanim.viz.slider.Slider`'s input."""
ARTIFACTS = Path(tempfile.mkdtemp(prefix="qanim-browser-"))


def missing() -> str:
    """Why the browser cannot run here ("" when it can)."""
    if not CHROMIUM.exists():
        return f"{CHROMIUM} not found (apt-get install chromium)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "Playwright is not installed (pip install playwright; never `playwright install`)"
    return ""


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


@contextmanager
def jupyter_lab(
    home: Path, pythonpath: str | None = None, nagle: bool = False, work: bool = False
) -> Iterator[tuple[str, Path]]:
    """JupyterLab as the README starts it (``python -m qanim lab``: its default settings, the
    kernel websockets with ``TCP_NODELAY``) on a copy of the chapters in ``home``.

    Yields ``(URL, folder of the chapters)``; the server log is kept in :data:`ARTIFACTS`.
    ``pythonpath``: the kernels' ``PYTHONPATH`` instead of this process's (e.g. another
    checkout of qanim, to compare), whose chapters are then the ones shown; the server runs
    this checkout's qanim either way (a kernel spec of its own gives the kernels theirs).
    ``nagle``: ``jupyter lab`` itself, with jupyter_server's default (Nagle's algorithm on).
    ``work``: ``python -m qanim lab`` with no folder, exactly as a student starts it: the
    server copies the checkout's chapters into a working folder (``home / "work"``, through
    ``QANIM_WORK``) and opens that.
    """
    book = home / ("work" if work else "chapters")
    if not work:
        shutil.copytree(Path(pythonpath or ROOT) / "chapters", book)
    port = _free_port()
    env = {
        **os.environ,
        "QANIM_WORK": str(book),
        "JUPYTER_RUNTIME_DIR": str(home / "runtime"),
        "JUPYTER_CONFIG_DIR": str(home / "config"),
        "JUPYTER_DATA_DIR": str(home / "data"),
        "JUPYTER_PREFER_ENV_PATH": "0",  # its kernel spec before the environment's
        "MPLBACKEND": "agg",
    }
    if pythonpath is not None:
        spec = home / "data" / "kernels" / "python3"
        spec.mkdir(parents=True, exist_ok=True)
        (spec / "kernel.json").write_text(json.dumps({
            "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
            "display_name": "Python 3 (ipykernel)", "language": "python",
            "env": {"PYTHONPATH": pythonpath}, "metadata": {"debugger": True},
        }))
    command = [
        sys.executable,
        "-m",
        *(["jupyter", "lab"] if nagle else ["qanim", "lab"]),
        *([] if work else [str(book)]),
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
    home.mkdir(parents=True, exist_ok=True)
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


NOWHERE = "http://127.0.0.1:9"
"""The proxy Chromium sends every request to another host through: nothing listens there, so
each fails at once (the book must work offline). Chromium never proxies the loopback, where
JupyterLab is. Unlike Playwright's routing, this keeps the browser's cache, as a student's
browser keeps JupyterLab's scripts from one notebook to the next."""


def blocked_requests(page: Any) -> list[str]:
    """A list that fills with the address of every request of ``page`` to another host."""
    blocked: list[str] = []

    def note(request: Any) -> None:
        host = urlparse(request.url).hostname or ""
        if request.url.startswith("http") and host not in ("127.0.0.1", "localhost"):
            blocked.append(request.url)

    page.on("requestfailed", note)
    return blocked


@contextmanager
def chromium(profile: Path) -> Iterator[Any]:
    """Headless Chromium, started here and connected to over CDP (a Playwright ``Browser``)."""
    from playwright.sync_api import sync_playwright

    port = _free_port()
    command = [
        str(CHROMIUM),
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--use-angle=swiftshader",  # WebGL (the live 3D views) on the CPU
        "--enable-unsafe-swiftshader",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-dev-shm-usage",
        f"--proxy-server={NOWHERE}",  # offline: see NOWHERE
        f"--user-data-dir={profile}",
        "--remote-debugging-address=127.0.0.1",
        f"--remote-debugging-port={port}",
        "--window-size=1400,1000",
        "about:blank",
    ]
    process = subprocess.Popen(
        command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    try:
        _wait_for(f"http://127.0.0.1:{port}/json/version", 30, process)
        with sync_playwright() as playwright:
            connected = playwright.chromium.connect_over_cdp(f"http://127.0.0.1:{port}")
            yield connected
            connected.close()
    finally:
        _stop(process)


# ---- what a student sees ----------------------------------------------------------------------


_EMPTY_OUTPUTS = """() => [...document.querySelectorAll('.jp-OutputArea-output')]
    .filter(output => output.childElementCount === 0)
    .map(output => output.closest('[data-windowed-list-index]')?.dataset.windowedListIndex)"""
_TWO_FRAMES = """() => new Promise(done =>
    requestAnimationFrame(() => requestAnimationFrame(done)))"""


def settle(page: Any, timeout_ms: float = 30_000) -> None:
    """Wait until every output attached to the page shows what it renders (a widget, or the
    error displaying it), and the page has drawn two more frames: what changed is laid out and
    painted. Waits as long as the page needs, idle or loaded, not a fixed time."""
    from playwright.sync_api import TimeoutError as Timeout

    try:
        page.wait_for_function(f"() => ({_EMPTY_OUTPUTS})().length === 0", timeout=timeout_ms)
    except Timeout:
        cells = page.evaluate(_EMPTY_OUTPUTS)
        raise AssertionError(
            f"outputs of cells {cells} still show nothing after {timeout_ms / 1000:.0f} s"
        ) from None
    page.evaluate(_TWO_FRAMES)


class Page:
    """One chapter open in JupyterLab, with the console errors and blocked requests seen."""

    def __init__(self, browser: Any, lab: tuple[str, Path], chapter: Path) -> None:
        self.lab, self.book = lab
        # Chromium's own context: its cache keeps JupyterLab's scripts from page to page.
        self.page = browser.contexts[0].new_page()
        self.page.set_viewport_size({"width": 1400, "height": 1000})
        self.page.set_default_timeout(60_000)
        self.errors: list[str] = []
        self.blocked = blocked_requests(self.page)
        self.page.on("pageerror", lambda error: self.errors.append(f"page error: {error}"))
        self.page.on("console", self._console)
        self.chapter = chapter
        self.ran: dict | None = None
        # A workspace per chapter: JupyterLab reopens no other tab.
        self.page.goto(
            f"{self.lab}/lab/workspaces/{chapter.stem}/tree/{chapter.name}?token={TOKEN}"
        )

    def _console(self, message: Any) -> None:
        if message.type == "error":
            self.errors.append(f"console error: {message.text}")

    def close(self) -> None:
        """Close the page and shut its kernel down (each chapter's kernel holds ~400 MB)."""
        session = self.session()
        self.page.close()
        if session:
            url = f"{self.lab}/api/sessions/{session['id']}?token={TOKEN}"
            urllib.request.urlopen(urllib.request.Request(url, method="DELETE")).close()

    def screenshot(self, label: str) -> Path:
        path = ARTIFACTS / f"{self.chapter.stem}-{label}.png"
        self.page.screenshot(path=str(path), full_page=False)
        return path

    def session(self) -> dict | None:
        """The server's session of this notebook (with its kernel), if there is one."""
        with urllib.request.urlopen(f"{self.lab}/api/sessions?token={TOKEN}") as answer:
            sessions = json.load(answer)
        mine = [s for s in sessions if s["path"].endswith(self.chapter.name) and s.get("kernel")]
        return mine[0] if mine else None

    def _wait_for_idle_kernel(self, timeout: float) -> None:
        """Wait until the server reports this notebook's kernel started and idle."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            session = self.session()
            if session and session["kernel"]["execution_state"] == "idle":
                return
            self.page.wait_for_timeout(250)  # (not time.sleep: Playwright handles events meanwhile)
        raise AssertionError(f"the kernel of {self.chapter.name} did not start in {timeout:.0f} s")

    def saved(self, timeout: float = 20) -> dict:
        """Save the notebook from the page (Ctrl+S, again every 2 s until the file changes: a
        key pressed while a menu closes is lost) and read what JupyterLab wrote, once whole."""
        path = self.book / self.chapter.name
        before = path.stat().st_mtime_ns
        deadline, pressed = time.monotonic() + timeout, 0.0
        while time.monotonic() < deadline:
            if time.monotonic() - pressed > 2:
                self.page.keyboard.press("Control+s")
                pressed = time.monotonic()
            self.page.wait_for_timeout(100)
            if path.stat().st_mtime_ns == before:
                continue
            try:
                return json.loads(path.read_text(encoding="utf-8"))
            except json.JSONDecodeError:  # still being written
                continue
        raise AssertionError(f"{self.chapter.name} was not saved as JSON in {timeout:.0f} s")

    def _code_cells(self) -> list[dict]:
        """The code cells of the notebook as saved now; a cell that raised fails the test."""
        code = [c for c in self.saved()["cells"] if c["cell_type"] == "code"]
        failed = [o for c in code for o in c["outputs"] if o["output_type"] == "error"]
        assert not failed, f"a cell raised {failed[0]['ename']}: {failed[0]['evalue']}"
        return code

    def run_all(self, timeout: float = 120) -> dict:
        """Run → Run All Cells; wait until every code cell has run; return the saved notebook.

        The cells run once per page: a later call returns the notebook of the first run (the
        checks that share a page share its run, see :class:`OpenChapters`). JupyterLab renders
        only the cells near the viewport, so progress is read from the notebook that the page
        saves, not from the page.
        """
        if self.ran is not None:
            return self.ran
        page = self.page
        page.wait_for_selector(".jp-Notebook .jp-Cell")
        self._wait_for_idle_kernel(timeout=120)
        page.click(".jp-Notebook .jp-Cell")  # focus the notebook, so Ctrl+S saves it
        page.click(".lm-MenuBar-itemLabel:text-is('Run')")
        page.click(".lm-Menu-itemLabel:text-is('Run All Cells')")
        deadline, code = time.monotonic() + timeout, []
        while time.monotonic() < deadline:
            self._wait_for_idle_kernel(timeout=deadline - time.monotonic())
            code = self._code_cells()
            if all(c["execution_count"] for c in code):  # a count is set by the cell's reply
                self.ran = {"cells": code}
                return self.ran
        ran = sum(bool(c["execution_count"]) for c in code)
        raise AssertionError(f"{ran} of {len(code)} cells ran in {timeout:.0f} s")

    def scroll_through(self) -> Iterator[None]:
        """Scroll the notebook from top to bottom, pausing at each screenful."""
        panel = self.page.locator(".jp-WindowedPanel-outer").first
        panel.evaluate("element => element.scrollTo(0, 0)")
        while True:
            settle(self.page)
            yield
            at_end = panel.evaluate(
                "e => { const y = e.scrollTop; e.scrollBy(0, 0.8 * e.clientHeight);"
                " return e.scrollTop === y; }"
            )
            if at_end:
                return

    def first_explorer(self) -> Any:
        """The output area of the first explorer with a slider (scrolled into view), or None."""
        for _ in self.scroll_through():
            sliders = self.page.locator(f".jp-OutputArea-output :is({HANDLE})")
            if sliders.count():
                explorer = sliders.first.locator(
                    "xpath=ancestor::div[contains(@class, 'jp-OutputArea-output')]"
                )
                explorer.locator(VIEW).first.scroll_into_view_if_needed()
                return explorer
        return None


class OpenChapters:
    """The chapter last opened in JupyterLab, kept open for the next check of it: the browser
    tests of one chapter share one page and one Run All (the root ``conftest.py`` runs them one
    after another, in one worker)."""

    def __init__(self, browser: Any, lab: tuple[str, Path]) -> None:
        self.browser, self.lab = browser, lab
        self.view: Page | None = None

    @contextmanager
    def run(self, chapter: Path, label: str = "failure") -> Iterator[Page]:
        """``chapter`` open in a page, its cells run (:meth:`Page.run_all`). On a failure the
        page's screenshot is kept and the page closed, so that the next check starts afresh."""
        if self.view is None or self.view.chapter != chapter:
            self.close()
            self.view = Page(self.browser, self.lab, chapter)
        view = self.view
        try:
            view.run_all()
            yield view
        except BaseException:
            print(f"screenshot of the failure: {view.screenshot(label)}")
            print(f"server log: {self.lab[1].parent / 'server.log'}")
            self.close()
            raise

    def close(self) -> None:
        """Close the open page, if any (and so shut its kernel down)."""
        view, self.view = self.view, None
        if view is not None:
            view.close()


def explorer_model_ids(notebook: dict) -> list[str]:
    """The widget model ids of the explorers displayed in a saved notebook, in cell order."""
    return [
        o["data"]["application/vnd.jupyter.widget-view+json"]["model_id"]
        for c in notebook["cells"]
        for o in c.get("outputs", [])
        if "application/vnd.jupyter.widget-view+json" in o.get("data", {})
        and "Explorer(" in "".join(o["data"].get("text/plain", ""))
    ]


# ---- the kernel behind the page ---------------------------------------------------------------


class Kernel:
    """A second client of a chapter's kernel: runs code there on its main thread."""

    def __init__(self, page: Page) -> None:
        from jupyter_client import BlockingKernelClient

        session = page.session()
        assert session, f"no kernel for {page.chapter.name}"
        runtime = page.book.parent / "runtime"
        self.client = BlockingKernelClient(
            connection_file=str(runtime / f"kernel-{session['kernel']['id']}.json")
        )
        self.client.load_connection_file()
        self.client.start_channels()

    def run(self, code: str, timeout: float = 60) -> Any:
        """Run ``code`` (which prints one JSON document last) and return that document."""
        printed: list[str] = []

        def keep(message: dict) -> None:
            if message["msg_type"] == "stream" and message["content"]["name"] == "stdout":
                printed.append(message["content"]["text"])
            elif message["msg_type"] == "error":
                printed.append("\n".join(message["content"]["traceback"]))

        reply = self.client.execute_interactive(
            code, store_history=False, timeout=timeout, output_hook=keep
        )
        text = "".join(printed)
        assert reply["content"]["status"] == "ok", f"the kernel failed: {text}"
        return json.loads(text.strip().splitlines()[-1])

    def call(self, function: Callable[..., Any], *args: Any) -> Any:
        """Run ``function(*args)`` in the kernel and return its result (JSON in and out).

        The function's source is sent: it must import what it uses (``numpy as np`` and
        ``typing.Any`` are given) and runs in a namespace of its own.
        """
        source = "from typing import Any\nimport numpy as np\n" + inspect.getsource(function)
        return self.run(
            f"import json as _json\n_ns = {{}}\nexec({source!r}, _ns)\n"
            f"print(_json.dumps(_ns[{function.__name__!r}](*{args!r})))\ndel _ns, _json"
        )

    def close(self) -> None:
        self.client.stop_channels()


# ---- frames as they reach the page ------------------------------------------------------------

LIVE = ".qanim-live-scene"
"""A live 3D view (:mod:`qanim.viz.live_scene`): ``data-qanim-frames`` counts the frames it drew,
``data-qanim-update`` names the last update it drew; a ``<canvas>`` inside."""
VIEW = f"{LIVE}, img"
"""An explorer's picture: a live 3D view or an image (a matplotlib figure, a JPEG frame)."""

# Views: the live 3D views first, then the images (so view 0 is the 3D view where there is
# one). A "frame" is a change of an image's src or of a live view's data-qanim-update (the
# view drew a frame of a new update), with the number of the animation frame (``tick``, a
# requestAnimationFrame counter) it came in; ``drawn`` notes every frame a live view drew.
_RECORD = """(root, live) => {
    const READOUTS = '.widget-htmlmath-content, .widget-html-content';
    const views = [...root.querySelectorAll(live), ...root.querySelectorAll('img')];
    const log = {keys: [], frames: [], text: [], drawn: [], tick: 0};
    root.__qanim = log;
    const tick = () => { log.tick += 1; requestAnimationFrame(tick); };
    requestAnimationFrame(tick);
    root.addEventListener('keydown', () => log.keys.push(performance.now()), true);
    new MutationObserver(records => {
        const t = performance.now();
        for (const r of records) {
            if (r.type === 'attributes') {
                const view = views.indexOf(r.target);
                if (view < 0) continue;  // slider readouts mutate too
                if (r.attributeName === 'data-qanim-frames') {
                    log.drawn.push({t, n: Number(r.target.dataset.qanimFrames), tick: log.tick});
                    continue;
                }
                const update = Number(r.target.dataset.qanimUpdate);
                if (r.attributeName === 'data-qanim-update' && r.oldValue === String(update)) {
                    continue;  // the same update drawn again (the camera turned)
                }
                log.frames.push({t, image: view, update, tick: log.tick});
            } else if (r.target.closest && r.target.closest(READOUTS)) {
                const math = [...r.addedNodes].some(n => n.nodeName === 'MJX-CONTAINER');
                log.text.push({t, math});
            }
        }
    }).observe(root, {attributes: true, attributeOldValue: true, childList: true, subtree: true,
                      attributeFilter: ['src', 'data-qanim-update', 'data-qanim-frames']});
}"""

_LOG = """root => ({
    keys: root.__qanim.keys, text: root.__qanim.text, drawn: root.__qanim.drawn,
    frames: root.__qanim.frames.map(f => ({t: f.t, image: f.image, update: f.update,
                                           tick: f.tick})),
})"""

def record_frames(explorer: Any) -> None:
    """Start logging, with ``performance.now()`` in the page, every key press in ``explorer``,
    every new frame of its views (a live 3D view drew a new update; an image's ``src``
    changed), every frame a live view drew, and every change of its HTMLMath readouts
    (``math``: MathJax inserted its typeset output)."""
    explorer.evaluate(_RECORD, LIVE)


def recorded(explorer: Any) -> dict[str, list]:
    """What :func:`record_frames` logged so far: ``keys`` (ms), ``frames`` (``t``, ``image``:
    the view's index in the explorer, live views first; ``update``: a live view's update
    number; ``tick``: the animation frame), ``drawn`` (``t``, ``n``: a live view's frame
    counter, ``tick``) and ``text`` (``t``, ``math``)."""
    return explorer.evaluate(_LOG)


def wait_until_quiet(explorer: Any, quiet_ms: float, timeout_ms: float = 10_000) -> None:
    """Wait until no image of the explorer has changed for ``quiet_ms`` (at most
    ``timeout_ms``); needs :func:`record_frames`."""
    waited, seen = 0.0, len(recorded(explorer)["frames"])
    while waited < timeout_ms:
        explorer.page.wait_for_timeout(quiet_ms)
        waited += quiet_ms
        now = len(recorded(explorer)["frames"])
        if now == seen:
            return
        seen = now


# The kernel's websocket, seen from the page: when each message was sent (a slider's new
# value, as a comm message) and when each arrived (before JupyterLab handles it), with its
# kind: "status busy", "status idle", "comm_msg update" (an image's message is bigger than
# FRAME_BYTES), "comm_msg custom update" (a live 3D view's update; "… scene": the whole
# scene; "… drawn": a streaming slider's acknowledgement), "comm_msg echo_update", …
# Patching the prototype reaches the socket JupyterLab opened; messages are in Jupyter's v1
# websocket protocol (or JSON text).
_SOCKET = """() => {
    if (window.__qanimSocket) return;
    const log = window.__qanimSocket = {sent: [], received: []}, seen = new WeakSet();
    const text = new TextDecoder();
    const parts = data => {  // [channel, header, parent, metadata, content] as text
        if (typeof data === 'string') {
            const m = JSON.parse(data);
            return [m.channel, m.header, m.parent_header, m.metadata, m.content];
        }
        const view = new DataView(data), n = Number(view.getBigUint64(0, true)), out = [];
        for (let i = 0; i < Math.min(n - 1, 5); i++) {
            const a = Number(view.getBigUint64(8 * (i + 1), true));
            const b = Number(view.getBigUint64(8 * (i + 2), true));
            const wanted = i === 1 || i === 4;  // the header and the content
            out.push(wanted ? JSON.parse(text.decode(new Uint8Array(data, a, b - a))) : null);
        }
        return out;
    };
    const kind = data => {  // the message's kind and when the kernel made it (ms, page clock)
        try {
            const [, header, , , content] = parts(data);
            const type = header.msg_type, made = Date.parse(header.date) - performance.timeOrigin;
            if (type === 'status') return [`status ${content.execution_state}`, made];
            const method = content.data && content.data.method;
            const inner = method === 'custom' && content.data.content;  // e.g. {kind: 'update'}
            const what = inner ? ` ${inner.kind || Object.keys(inner)[0]}` : '';
            if (type === 'comm_msg') return [`comm_msg ${method}${what}`, made];
            return [type, made];
        } catch (error) {
            return ['unknown', NaN];
        }
    };
    const size = d => typeof d === 'string' ? d.length : d.byteLength;
    const send = WebSocket.prototype.send;
    WebSocket.prototype.send = function (data) {
        if (this.url.includes('/channels')) {
            log.sent.push({t: performance.now(), n: size(data)});
            if (!seen.has(this)) {
                seen.add(this);
                const note = event => {
                    const t = performance.now();
                    const [what, made] = kind(event.data);
                    log.received.push({t, n: size(event.data), kind: what, made});
                };
                const handle = this.onmessage;  // JupyterLab's: wrapped, to note arrivals first
                if (typeof handle === 'function') {
                    this.onmessage = event => { note(event); return handle.call(this, event); };
                } else {
                    this.addEventListener('message', note);
                }
            }
        }
        return send.call(this, data);
    };
}"""


def log_socket(page: Any) -> None:
    """Start logging the kernel websocket's messages in ``page`` (``window.__qanimSocket``:
    ``sent`` and ``received``, each ``t`` (ms), ``n`` (bytes), a received one's ``kind`` and
    ``made`` (when the kernel made it, page ms))."""
    page.evaluate(_SOCKET)


_NOW = "() => performance.now()"


def orbit(explorer: Any, page: Any, moves: int = 60, rate: float = 60.0) -> dict[str, Any]:
    """Turn the explorer's (first) live 3D view with the mouse: press on its canvas, move
    ``moves`` times at ``rate`` per second across it, release. Returns the frames it drew
    per second while the mouse moved (``data-qanim-frames``), the kernel websocket's
    messages sent and received meanwhile (:func:`log_socket` must be logging), and the
    page times (ms) of the press and the release."""
    canvas = explorer.locator(f"{LIVE} canvas").first
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    x, y = box["x"] + 0.25 * box["width"], box["y"] + 0.5 * box["height"]
    before = recorded(explorer)
    page.mouse.move(x, y)
    page.mouse.down()
    start, clock = page.evaluate(_NOW), time.monotonic()
    for k in range(1, moves + 1):
        page.mouse.move(x + 0.5 * box["width"] * k / moves, y - 0.1 * box["height"] * k / moves)
        wait = clock + k / rate - time.monotonic()
        if wait > 0:
            page.wait_for_timeout(1e3 * wait)
    end = page.evaluate(_NOW)
    page.mouse.up()
    page.wait_for_timeout(300)
    drawn = [d["t"] for d in recorded(explorer)["drawn"][len(before["drawn"]) :]]
    during = [t for t in drawn if start < t <= end]
    socket = page.evaluate("() => window.__qanimSocket")
    return {
        "fps": 1e3 * len(during) / (end - start),
        "frames": len(during),
        "sent": sum(start <= m["t"] <= end for m in socket["sent"]),
        "received": sum(start <= m["t"] <= end for m in socket["received"]),
        "pressed": start,
        "released": end,
    }


# ---- for the browser tests: skip or require, what a real frame looks like -----------------

REASON = missing()
if REASON and os.environ.get("QANIM_REQUIRE_BROWSER") == "1":
    raise RuntimeError(f"browser tests are required here but cannot run: {REASON}")


def _frame_statistics(png: bytes) -> dict[str, float]:
    """Background fraction (pixels within 12 levels of the most common colour), distinct
    colours per pixel, and the mean level."""
    from PIL import Image

    rgb = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).reshape(-1, 3).astype(int)
    packed = (rgb[:, 0] << 16) | (rgb[:, 1] << 8) | rgb[:, 2]  # one integer per colour
    colours, counts = np.unique(packed, return_counts=True)
    top = colours[np.argmax(counts)]
    background = np.array([top >> 16, (top >> 8) & 255, top & 255])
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


def first_painted_frame(image: Any, timeout_ms: float = 5000) -> bytes:
    """A screenshot of ``image`` once the page has painted it: a real frame, or after
    ``timeout_ms`` the last screenshot (which :func:`assert_real_frame` then rejects).

    Just scrolled into view, JupyterLab's windowed notebook can show an output one uniform
    colour for a moment before painting it (seen once in CI: one grey, mean 189).
    """
    deadline = time.monotonic() + timeout_ms / 1000
    while True:
        shot = image.screenshot()
        try:
            assert_real_frame(shot)
        except AssertionError:
            if time.monotonic() > deadline:
                return shot
            image.page.wait_for_timeout(200)
        else:
            return shot


def changed_picture(
    image: Any, before: bytes, quiet_ms: float = 700, timeout_ms: float = 20_000
) -> tuple[bytes, bool]:
    """A screenshot of ``image`` once it differs from ``before`` and has stayed the same for
    ``quiet_ms``, and True; or after ``timeout_ms``, the last screenshot and False (it did not
    change, or kept changing)."""
    deadline = time.monotonic() + timeout_ms / 1000
    shot, since = image.screenshot(), time.monotonic()
    while time.monotonic() < deadline:
        image.page.wait_for_timeout(100)
        now = image.screenshot()
        if now != shot:
            shot, since = now, time.monotonic()
        elif shot != before and time.monotonic() - since >= quiet_ms / 1000:
            return shot, True
    return shot, False


def rgb_of(jpeg: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(jpeg)).convert("RGB")).astype(int)


def picture_difference(a: bytes, b: bytes) -> float:
    """Mean absolute difference of two pictures (PNG or JPEG bytes), per channel (0–255)."""
    return float(np.abs(rgb_of(a) - rgb_of(b)).mean())


def wait_for_update(scene: Any, number: int, timeout_ms: float = 10_000) -> None:
    """Wait until the live 3D view ``scene`` (a locator of its element) has drawn update
    ``number`` (``data-qanim-update``), and until the screen shows it (:func:`settle`)."""
    scene.page.wait_for_function(
        "([e, n]) => Number(e.dataset.qanimUpdate) >= n",
        arg=[scene.element_handle(), number],
        timeout=timeout_ms,
    )
    settle(scene.page)


def neighbour_difference(rgb: np.ndarray) -> float:
    """Mean absolute difference between horizontally adjacent pixels, per channel: 3–5 for a
    rendered frame, above 20 for the pixel noise of VTK rendering off the main thread."""
    return float(np.abs(np.diff(rgb, axis=1)).mean())


# ---- the key-frame player ----------------------------------------------------------------------

CLICK = "element => { element.click(); return performance.now(); }"


def play_button(explorer: Any) -> Any:
    """The play/pause button: qanim's Playback toggle, or ipywidgets.Play's (the player
    before issue 13's kernel-driven playback, for ``bench_keyframes.py --compare``)."""
    toggle = explorer.locator(".qanim-play")
    return toggle.first if toggle.count() else explorer.locator(".widget-play button").first


def play(explorer: Any, milliseconds: float) -> dict[str, Any]:
    """Press play on ``explorer`` (recorded with :func:`record_frames`), wait, press pause and
    wait until no frame has come for a second. Returns the page times (ms) of the presses,
    the main image's frames after play (``t``, and ``index`` into the recording) and the
    frames per second shown while playing."""
    start = len(recorded(explorer)["frames"])
    pressed = play_button(explorer).evaluate(CLICK)
    explorer.page.wait_for_timeout(milliseconds)
    paused = play_button(explorer).evaluate(CLICK)
    wait_until_quiet(explorer, 1000)
    frames = [
        {"t": f["t"], "index": start + k}
        for k, f in enumerate(recorded(explorer)["frames"][start:])
        if f["image"] == 0
    ]
    during = [f["t"] for f in frames if f["t"] <= paused]
    fps = 1e3 * (len(during) - 1) / (during[-1] - during[0]) if len(during) > 1 else 0.0
    return {"pressed": pressed, "paused": paused, "frames": frames, "fps": fps}


# ---- layout: what fits in the notebook, at a given window width -------------------------------

CONTROL = (
    ".qanim-slider-box, .widget-slider, .widget-dropdown, .widget-play, .widget-toggle-button,"
    " .widget-button, .widget-checkbox"
)
"""An explorer's controls: the book's sliders, ipywidgets' sliders, menus, Play, buttons."""

_EXPLORERS = """(panel, [control, view]) => {
    const found = [];
    for (const output of panel.querySelectorAll('.jp-OutputArea-output')) {
        if (!output.querySelector(control) || !output.querySelector(view)) continue;
        const cell = output.closest('[data-windowed-list-index]');
        const outputs = [...cell.querySelectorAll('.jp-OutputArea-output')];
        const key = `${cell.dataset.windowedListIndex}-${outputs.indexOf(output)}`;
        output.dataset.qanimExplorer = key;
        found.push(key);
    }
    return found;
}"""


def explorers(view: Page) -> Iterator[tuple[str, Any]]:
    """Scroll through the notebook and yield each explorer once (an output with a control and
    a picture): ``(key, locator)``, the key ``"<cell index>-<output index>"``, the explorer
    scrolled to the top of the notebook."""
    seen: set[str] = set()
    panel = view.page.locator(".jp-WindowedPanel-outer").first
    for _ in view.scroll_through():
        for key in panel.evaluate(_EXPLORERS, [CONTROL, VIEW]):
            if key in seen:
                continue
            seen.add(key)
            explorer = view.page.locator(f"[data-qanim-explorer='{key}']")
            explorer.evaluate("e => e.scrollIntoView({block: 'start'})")
            settle(view.page)
            yield key, explorer


def set_width(view: Page, width: int) -> None:
    """Resize the page's viewport to ``width`` px (1000 high) and let JupyterLab lay out."""
    view.page.set_viewport_size({"width": width, "height": 1000})
    settle(view.page)


_LAYOUT = """(explorer, [control, view]) => {
    const panel = explorer.closest('.jp-WindowedPanel-outer').getBoundingClientRect();
    const outer = explorer.closest('.jp-WindowedPanel-outer');
    const right = panel.left + outer.clientWidth;  // without its scroll bar
    const box = e => { const r = e.getBoundingClientRect();
                       return {x: r.left, y: r.top, width: r.width, height: r.height}; };
    const shown = e => e.getClientRects().length > 0 && getComputedStyle(e).visibility !== 'hidden';
    const name = e => (e.querySelector('label > span, .widget-label, button, input + span')
                       || e).textContent.trim() || e.className;
    const controls = [...explorer.querySelectorAll(control)].filter(shown).map(e =>
        ({name: name(e), ...box(e), inside: box(e).x >= panel.left - 1 &&
          box(e).x + box(e).width <= right + 1}));
    const views = [...explorer.querySelectorAll(view)].filter(shown).map(e =>
        ({kind: e.tagName === 'IMG' ? 'image' : 'live', ...box(e)}));
    return {left: panel.left, right, controls, views};
}"""


def layout(explorer: Any, timeout: float = 30) -> dict[str, Any]:
    """Where an explorer's shown controls and views are: ``controls`` (``name``, ``x``, ``y``,
    ``width``, ``height``, ``inside``: within the notebook's visible width), ``views`` (boxes,
    and ``kind``: "image" or "live") and the notebook's visible ``left`` and ``right`` (px).
    Read once it stays the same over two frames (a view may resize itself after a resize)."""
    deadline = time.monotonic() + timeout
    seen = explorer.evaluate(_LAYOUT, [CONTROL, VIEW])
    while True:
        settle(explorer.page)
        now = explorer.evaluate(_LAYOUT, [CONTROL, VIEW])
        if now == seen or time.monotonic() > deadline:
            return now
        seen = now


def rows(boxes: list[dict[str, float]], tolerance: float = 2.0) -> list[list[dict[str, float]]]:
    """Boxes grouped into rows: those whose tops are within ``tolerance`` px of each other."""
    grouped: list[list[dict[str, float]]] = []
    for b in sorted(boxes, key=lambda b: (b["y"], b["x"])):
        if grouped and abs(grouped[-1][0]["y"] - b["y"]) <= tolerance:
            grouped[-1].append(b)
        else:
            grouped.append([b])
    return grouped


_PICTURES_AND_READOUTS = """e => {
    const hash = text => { let h = 0; for (let i = 0; i < text.length; i += 7)
                           h = (h * 31 + text.charCodeAt(i)) | 0; return `${text.length}:${h}`; };
    return JSON.stringify([
        [...e.querySelectorAll('img')].map(i => hash(i.src)),
        [...e.querySelectorAll('.qanim-live-scene')].map(v => v.dataset.qanimUpdate),
        [...e.querySelectorAll('.widget-html-content, .widget-htmlmath-content')]
            .map(t => t.textContent)]);
}"""


def shown_state(explorer: Any) -> str:
    """What an explorer shows, as a string that changes when a picture (an image's data, a live
    view's update number) or a readout's text does (the sliders' own readouts excluded)."""
    return explorer.evaluate(_PICTURES_AND_READOUTS)


_SLIDERS = """(e, handle) => [...e.querySelectorAll(handle)].map(h => {
    const box = h.getBoundingClientRect(), value = name => Number(h.getAttribute(name));
    return {shown: box.width > 0 && box.height > 0 && getComputedStyle(h).visibility !== 'hidden',
            atEnd: value('aria-valuenow') >= value('aria-valuemax'),
            label: (h.closest('label, .widget-slider') || h).textContent.trim() || 'slider'};
})"""


def state_changes(explorer: Any, before: str, timeout_ms: float) -> bool:
    """Whether what ``explorer`` shows (:func:`shown_state`) differs from ``before`` within
    ``timeout_ms``: watched in the page, one round trip however long it takes."""
    from playwright.sync_api import TimeoutError as Timeout

    try:
        explorer.page.wait_for_function(
            f"([e, before]) => ({_PICTURES_AND_READOUTS})(e) !== before",
            arg=[explorer.element_handle(), before], timeout=timeout_ms, polling=50,
        )
    except Timeout:
        return False
    return True


def sliders_that_change_nothing(explorer: Any, timeout_ms: float = 8000) -> list[str]:
    """Move every visible slider of ``explorer`` three steps (with the keyboard, away from the
    end it is at) and return the labels of those after which no picture or readout of the
    explorer changed within ``timeout_ms``."""
    dead = []
    handles = explorer.locator(HANDLE)
    for k, slider in enumerate(explorer.evaluate(_SLIDERS, HANDLE)):
        if not slider["shown"]:
            continue
        before = shown_state(explorer)
        for _ in range(3):  # each press focuses the handle first: a key that reaches the
            # notebook instead moves between cells, or folds a heading (ArrowLeft)
            handles.nth(k).press("ArrowLeft" if slider["atEnd"] else "ArrowRight")
        if not state_changes(explorer, before, timeout_ms):
            dead.append(slider["label"])
    return dead
