"""The emulated course link of ``bench_browser.py --link`` (``benchmarks/course_link.py``): its
option, its token bucket and the delaying proxy, on loopback (fast, no browser)."""

from __future__ import annotations

import math
import os
import socket
import threading
import time

import pytest
from hypothesis import given
from hypothesis import strategies as st

from benchmarks import course_link as link

# ---- the option ---------------------------------------------------------------------------------


@given(st.integers(0, 2000), st.integers(1, 1000), st.sampled_from(["kbit", "mbit", "gbit"]))
def test_parse_link_reads_every_round_trip_and_rate(ms, rate, unit):
    parsed = link.parse_link(f"{ms}ms,{rate}{unit}")
    scale = {"kbit": 1e3, "mbit": 1e6, "gbit": 1e9}[unit]
    assert parsed.delay == pytest.approx(ms / 2e3) and parsed.round_trip == pytest.approx(ms / 1e3)
    assert parsed.rate == pytest.approx(rate * scale)


def test_parse_link_defaults_and_units():
    assert link.parse_link("50ms,20mbit") == link.Link(0.025, 20e6)
    assert link.Link() == link.Link(0.025, 20e6)  # the course link
    assert math.isinf(link.parse_link("0.1s").rate) and link.parse_link("0.1s").delay == 0.05
    assert link.parse_link("500us,1gbit").delay == pytest.approx(250e-6)
    assert str(link.parse_link("50ms,20mbit")) == "50 ms round trip, 20 Mbit/s"


@pytest.mark.parametrize("bad", ["", "50", "fast", "50ms,", "50ms,20", "20mbit,50ms",
                                 "50ms,20mbit,1", "-5ms", "50ms,0mbit", "50 ms,20 mb"])
def test_parse_link_rejects_other_forms_naming_the_option(bad):
    with pytest.raises(ValueError, match=r"--link.*(expected|above 0)"):
        link.parse_link(bad)


@pytest.mark.parametrize(
    "kwargs, name",
    [({"delay": -1.0}, "delay"), ({"delay": math.nan}, "delay"), ({"rate": 0.0}, "rate"),
     ({"burst": 0}, "burst"), ({"burst": 1.5}, "burst")],
)
def test_link_rejects_impossible_settings_naming_them(kwargs, name):
    with pytest.raises(ValueError, match=rf"^{name} must be"):
        link.Link(**kwargs)


# ---- the token bucket ---------------------------------------------------------------------------

pieces = st.lists(st.tuples(st.floats(0, 0.01), st.integers(1, 4096)), min_size=1, max_size=60)


@given(pieces, st.floats(1e4, 1e8))
def test_token_bucket_never_exceeds_its_rate_beyond_the_burst(arrivals, rate):
    """Every piece leaves at or after it is ready, in order, and the bytes that have left by
    any departure are at most ``burst`` plus ``rate`` × the time since the first arrival."""
    burst = 4096
    bucket = link.TokenBucket(rate, burst)
    now, first, sent, last = 0.0, None, 0, -math.inf
    for gap, size in arrivals:
        now += gap
        first = now if first is None else first
        leave = bucket.depart(now, size)
        sent += size
        assert leave >= now and leave >= last
        assert sent <= burst + rate / 8 * (leave - first) * (1 + 1e-9) + 1e-6
        last = leave


def test_token_bucket_lets_a_burst_through_then_paces_at_the_rate():
    bucket = link.TokenBucket(8e3, 1000)  # 1000 bytes per second, 1000 bytes deep
    assert bucket.depart(0.0, 1000) == 0.0  # full at the start
    assert bucket.depart(0.0, 500) == pytest.approx(0.5)
    assert bucket.depart(0.0, 500) == pytest.approx(1.0)
    assert bucket.depart(5.0, 1000) == pytest.approx(5.0)  # refilled while idle, up to burst
    assert bucket.depart(5.0, 1) == pytest.approx(5.001)
    with pytest.raises(ValueError, match="size must be 1 to 1000 bytes"):
        bucket.depart(6.0, 1001)
    assert link.TokenBucket(math.inf, 10).depart(3.0, 10) == 3.0


# ---- the proxy ----------------------------------------------------------------------------------


@pytest.fixture
def echo_port():
    """A loopback TCP echo server (threads), for the proxy to forward to."""
    server = socket.create_server(("127.0.0.1", 0))
    server.settimeout(0.2)
    running = True

    def serve(conn: socket.socket) -> None:
        with conn:
            while data := conn.recv(65536):
                conn.sendall(data)

    def accept() -> None:
        while running:
            try:
                conn, _ = server.accept()
            except (TimeoutError, OSError):
                continue
            threading.Thread(target=serve, args=(conn,), daemon=True).start()

    thread = threading.Thread(target=accept, daemon=True)
    thread.start()
    yield server.getsockname()[1]
    running = False
    thread.join(2)
    server.close()


def _exchange(conn: socket.socket, data: bytes) -> tuple[bytes, float]:
    """Send ``data`` (from a thread) and read its echo; the echo and the seconds it took."""
    start = time.perf_counter()
    threading.Thread(target=conn.sendall, args=(data,), daemon=True).start()
    got = b""
    while len(got) < len(data):
        chunk = conn.recv(65536)
        assert chunk, "the proxy closed the connection"
        got += chunk
    return got, time.perf_counter() - start


def _connect(port: int) -> socket.socket:
    conn = socket.create_connection(("127.0.0.1", port), timeout=5)
    conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    return conn


def test_the_proxy_delays_each_round_trip_by_twice_the_one_way_delay(echo_port):
    """Small messages: each round trip through the proxy takes at least 2 × 25 ms (the median
    less than 150 ms, even on a loaded machine); the bytes arrive unchanged."""
    with link.DelayingProxy(echo_port, link.Link(0.025, 20e6)) as proxy, _connect(
        proxy.port
    ) as conn:
        trips = []
        for k in range(8):
            message = os.urandom(100 + k)
            echoed, took = _exchange(conn, message)
            assert echoed == message
            trips.append(took)
        print(f"round trips (ms): {[round(1e3 * t, 1) for t in trips]}")
        assert min(trips) >= 0.050
        assert sorted(trips)[len(trips) // 2] < 0.050 + 0.100  # (2 cores shared: scheduling)
        assert proxy.sent == proxy.received == sum(100 + k for k in range(8))


def test_the_proxy_limits_the_bandwidth_in_each_direction(echo_port):
    """400 kB out and back at 20 Mbit/s: at least (400 kB − one burst) × 8 / 20 Mbit/s = 0.15 s
    besides the round trip (both directions overlap), and the bytes arrive in order."""
    data = os.urandom(400_000)
    spec = link.Link(0.005, 20e6)
    with link.DelayingProxy(echo_port, spec) as proxy, _connect(proxy.port) as conn:
        echoed, took = _exchange(conn, data)
    floor = (len(data) - spec.burst) * 8 / spec.rate + spec.round_trip
    print(f"400 kB echoed in {took:.3f} s (floor {floor:.3f} s)")
    assert echoed == data
    assert floor <= took < 3 * floor


def test_the_proxy_forwards_to_loopback_only_and_checks_its_settings():
    with pytest.raises(ValueError, match="target_host must be a loopback address"):
        link.DelayingProxy(80, link.Link(), target_host="192.0.2.1")
    with pytest.raises(ValueError, match="target_port must be a TCP port"):
        link.DelayingProxy(0, link.Link())
    with pytest.raises(ValueError, match="lifetime must be > 0 seconds"):
        link.DelayingProxy(8888, link.Link(), lifetime=0)


def test_the_proxy_listens_on_loopback_and_stops_after_its_lifetime(echo_port):
    proxy = link.DelayingProxy(echo_port, link.Link(0.0), lifetime=0.4)
    with proxy:
        assert proxy.url == f"http://127.0.0.1:{proxy.port}"
        with _connect(proxy.port) as conn:
            assert _exchange(conn, b"hello")[0] == b"hello"
            time.sleep(0.6)  # the lifetime ends: the open connection is closed too
            conn.settimeout(2)
            assert conn.recv(10) == b""
        with pytest.raises(ConnectionRefusedError):
            socket.create_connection(("127.0.0.1", proxy.port), timeout=2).close()


def test_the_proxy_closes_the_client_when_the_target_is_not_there():
    with socket.socket() as unused:
        unused.bind(("127.0.0.1", 0))
        port = unused.getsockname()[1]  # nothing listens here once closed
    with link.DelayingProxy(port, link.Link(0.0)) as proxy, _connect(proxy.port) as conn:
        conn.settimeout(2)
        assert conn.recv(10) == b""
