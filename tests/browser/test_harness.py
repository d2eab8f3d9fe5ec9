"""The browser harness's own promises: the browser is offline (:data:`harness.browser.NOWHERE`:
a request to any other host fails, by name or by address, and is recorded; the loopback still
answers), and :func:`harness.browser.settle` waits for outputs to show, naming those that never
do."""

from __future__ import annotations

import http.server
import threading

import pytest

from harness.browser import REASON, blocked_requests, settle

pytestmark = [pytest.mark.browser, pytest.mark.skipif(bool(REASON), reason=REASON)]

OUTSIDE = ("http://example.org/picture.png", "https://93.184.215.14/script.js",
           "http://[2606:2800:21f:cb07:6820:80da:af6b:8b2c]/style.css")

PROXY_FAILED = {"net::ERR_PROXY_CONNECTION_FAILED", "net::ERR_TUNNEL_CONNECTION_FAILED"}


class Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args) -> None:
        pass


def test_requests_to_other_hosts_fail_and_are_named_and_the_loopback_answers(browser, tmp_path):
    (tmp_path / "here.txt").write_text("loopback")
    page_html = "".join(
        [f'<img src="{OUTSIDE[0]}">', f'<script src="{OUTSIDE[1]}"></script>',
         f'<link rel="stylesheet" href="{OUTSIDE[2]}">']
    )
    (tmp_path / "index.html").write_text(page_html)
    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), lambda *a: Quiet(*a, directory=str(tmp_path))
    )
    threading.Thread(target=server.serve_forever, daemon=True).start()
    context = browser.new_context()
    try:
        page = context.new_page()
        blocked = blocked_requests(page)
        reasons = set()
        page.on("requestfailed", lambda request: reasons.add(request.failure))
        url = f"http://127.0.0.1:{server.server_address[1]}"
        page.goto(f"{url}/index.html", wait_until="load")
        fetched = page.evaluate(
            "async url => { try { await fetch(url); return 'answered'; }"
            " catch (e) { return 'failed'; } }", "http://example.com/data.json"
        )
        assert fetched == "failed"
        assert page.evaluate("async url => (await fetch(url)).text()", f"{url}/here.txt") == (
            "loopback"
        )
        assert sorted(blocked) == sorted([*OUTSIDE, "http://example.com/data.json"]), blocked
        # failed at the proxy, not at a name server or a host: nothing left the machine
        assert reasons <= PROXY_FAILED, reasons
    finally:
        context.close()
        server.shutdown()
        server.server_close()


def test_settle_waits_for_an_output_to_show_and_names_the_cells_of_those_that_never_do(browser):
    context = browser.new_context()
    try:
        page = context.new_page()
        page.set_content(
            '<div data-windowed-list-index="3"><div class="jp-OutputArea-output"></div></div>'
            "<script>setTimeout(() => document.querySelector('.jp-OutputArea-output')"
            ".append(document.createElement('p')), 300)</script>"
        )
        settle(page)
        assert page.locator(".jp-OutputArea-output p").count() == 1
        page.set_content(
            '<div data-windowed-list-index="7"><div class="jp-OutputArea-output"></div></div>'
        )
        with pytest.raises(AssertionError, match=r"outputs of cells \['7'\] still show nothing"):
            settle(page, timeout_ms=500)
    finally:
        context.close()
