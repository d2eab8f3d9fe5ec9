"""An emulated course link on loopback: a TCP proxy that delays and rate-limits each direction.

``benchmarks/bench_browser.py --link 50ms,20mbit`` puts a :class:`DelayingProxy` between
Chromium and the Jupyter server, so that every byte (pages, kernel websockets) crosses a link
of that round trip and bandwidth: what a student on a campus or home network sees of a
course's JupyterHub. Each direction is a FIFO: a token bucket of ``rate`` bits per second
(``burst`` bytes deep) lets a piece leave, and it arrives ``delay`` seconds later (half the
round trip). The proxy listens on 127.0.0.1 only, forwards to a loopback port only, and stops
by itself after ``lifetime`` seconds (so a benchmark that dies cannot leave it running).

asyncio and the standard library only; the proxy's event loop runs on a thread of its own.
"""

from __future__ import annotations

import asyncio
import math
import re
import threading
from dataclasses import dataclass

__all__ = ["DelayingProxy", "Link", "TokenBucket", "parse_link"]

LOOPBACK = ("127.0.0.1", "localhost", "::1")
CHUNK = 65536  # bytes read at a time from a socket


@dataclass(frozen=True)
class Link:
    """A symmetric link: one-way ``delay`` (s), ``rate`` (bit/s, ``inf``: unlimited) and the
    token bucket's ``burst`` (bytes) in each direction."""

    delay: float = 0.025
    rate: float = 20e6
    burst: int = 16384

    def __post_init__(self) -> None:
        if not (math.isfinite(self.delay) and self.delay >= 0):
            raise ValueError(f"delay must be a finite number of seconds ≥ 0, got {self.delay!r}")
        if not self.rate > 0:
            raise ValueError(f"rate must be > 0 bits per second, got {self.rate!r}")
        if not (isinstance(self.burst, int) and self.burst >= 1):
            raise ValueError(f"burst must be a whole number of bytes ≥ 1, got {self.burst!r}")

    @property
    def round_trip(self) -> float:
        """The round trip of an empty message (s): twice the one-way delay."""
        return 2 * self.delay

    def __str__(self) -> str:
        rate = "unlimited" if math.isinf(self.rate) else f"{self.rate / 1e6:g} Mbit/s"
        return f"{1e3 * self.round_trip:g} ms round trip, {rate}"


_TIME = {"us": 1e-6, "ms": 1e-3, "s": 1.0}
_RATE = {"kbit": 1e3, "mbit": 1e6, "gbit": 1e9}


def parse_link(text: str) -> Link:
    """``"50ms,20mbit"`` → a :class:`Link` of 50 ms round trip (25 ms each way) and 20 Mbit/s
    each way; the rate may be left out (``"50ms"``: unlimited).

    Raises ``ValueError`` naming the ``--link`` option and the form expected.
    """
    expected = "ROUNDTRIP[,RATE] with units ms/s/us and kbit/mbit/gbit, e.g. 50ms,20mbit"
    parts = [p.strip().lower() for p in str(text).split(",")]
    timed = re.fullmatch(r"(\d+(?:\.\d*)?)(us|ms|s)", parts[0])
    rated = re.fullmatch(r"(\d+(?:\.\d*)?)(kbit|mbit|gbit)", parts[1]) if len(parts) == 2 else None
    if timed is None or len(parts) > 2 or (len(parts) == 2 and rated is None):
        raise ValueError(f"--link: expected {expected}, got {text!r}")
    round_trip = float(timed[1]) * _TIME[timed[2]]
    rate = float(rated[1]) * _RATE[rated[2]] if rated else math.inf
    if rate == 0:
        raise ValueError(f"--link: the rate must be above 0, got {text!r}")
    return Link(delay=round_trip / 2, rate=rate)


class TokenBucket:
    """Departure times of pieces through a link of ``rate`` bit/s: the bucket holds at most
    ``burst`` bytes of credit and refills at ``rate / 8`` bytes per second; a piece of ``n ≤
    burst`` bytes leaves once the bucket has ``n``, in the order the pieces came."""

    def __init__(self, rate: float, burst: int) -> None:
        self.fill = rate / 8  # bytes per second
        self.burst = burst
        self._tokens = float(burst)
        self._clock = -math.inf  # when the bucket last changed

    def depart(self, now: float, size: int) -> float:
        """When a piece of ``size`` bytes that is ready at ``now`` (s) leaves."""
        if not 0 < size <= self.burst:
            raise ValueError(f"size must be 1 to {self.burst} bytes (the burst), got {size}")
        if math.isinf(self.fill):
            return now
        start = max(now, self._clock)  # behind the pieces already waiting
        tokens = min(self.burst, self._tokens + (start - self._clock) * self.fill)
        leave = start + max(0.0, size - tokens) / self.fill
        self._tokens = max(0.0, tokens - size)
        self._clock = leave
        return leave


class DelayingProxy:
    """A TCP proxy on 127.0.0.1 to ``127.0.0.1:target_port`` over an emulated :class:`Link`.

    Use as a context manager; ``port`` is where it listens, ``url`` its HTTP address, and
    ``received`` / ``sent`` count the bytes that went to the client / to the target.
    """

    def __init__(
        self, target_port: int, link: Link, lifetime: float = 3 * 3600,
        target_host: str = "127.0.0.1",
    ) -> None:
        if target_host not in LOOPBACK:
            raise ValueError(f"target_host must be a loopback address {LOOPBACK}, "
                             f"got {target_host!r}")
        if not (isinstance(target_port, int) and 0 < target_port < 65536):
            raise ValueError(f"target_port must be a TCP port 1–65535, got {target_port!r}")
        if not lifetime > 0:
            raise ValueError(f"lifetime must be > 0 seconds, got {lifetime!r}")
        self.target = (target_host, target_port)
        self.link, self.lifetime = link, lifetime
        self.port = 0
        self.received = self.sent = 0
        self._loop: asyncio.AbstractEventLoop | None = None
        self._stopped: asyncio.Event | None = None
        self._thread: threading.Thread | None = None
        self._ready = threading.Event()
        self._error: BaseException | None = None

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def __enter__(self) -> DelayingProxy:
        self._thread = threading.Thread(target=self._run, name="delaying-proxy", daemon=True)
        self._thread.start()
        self._ready.wait(10)
        if self._error is not None or not self.port:
            raise RuntimeError(f"the delaying proxy did not start: {self._error!r}")
        return self

    def __exit__(self, *exc: object) -> None:
        if self._loop is not None and self._stopped is not None and not self._loop.is_closed():
            try:
                self._loop.call_soon_threadsafe(self._stopped.set)
            except RuntimeError:  # the lifetime ended meanwhile: the loop has closed
                pass
        if self._thread is not None:
            self._thread.join(10)

    def _run(self) -> None:
        try:
            asyncio.run(self._serve())
        except BaseException as error:  # reported by __enter__ if it happens at the start
            self._error = error
            self._ready.set()

    async def _serve(self) -> None:
        self._loop = asyncio.get_running_loop()
        self._stopped = asyncio.Event()
        tasks: set[asyncio.Task] = set()

        def accept(reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
            task = asyncio.ensure_future(self._connection(reader, writer))
            tasks.add(task)
            task.add_done_callback(tasks.discard)

        server = await asyncio.start_server(accept, "127.0.0.1", 0)
        self.port = server.sockets[0].getsockname()[1]
        self._ready.set()
        try:
            await asyncio.wait_for(self._stopped.wait(), self.lifetime)
        except asyncio.TimeoutError:
            pass  # the lifetime is over
        server.close()
        for task in list(tasks):
            task.cancel()
        await asyncio.gather(*tasks, return_exceptions=True)
        await server.wait_closed()

    async def _connection(self, client_r: asyncio.StreamReader,
                          client_w: asyncio.StreamWriter) -> None:
        try:
            target_r, target_w = await asyncio.open_connection(*self.target)
        except OSError:
            client_w.close()
            return
        try:
            await asyncio.gather(
                self._pipe(client_r, target_w, "sent"), self._pipe(target_r, client_w, "received")
            )
        finally:
            for w in (client_w, target_w):
                w.close()

    async def _pipe(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter,
                    counter: str) -> None:
        """One direction: read, let each piece through the bucket, deliver it ``delay``
        later; a bounded queue (about 1 MB) holds what is in flight, so a fast sender is
        slowed by TCP's own flow control, as by a router's buffer."""
        loop = asyncio.get_running_loop()
        bucket = TokenBucket(self.link.rate, self.link.burst)
        flight: asyncio.Queue = asyncio.Queue(maxsize=max(8, 2**20 // self.link.burst))

        async def deliver() -> None:
            while (item := await flight.get()) is not None:
                due, data = item
                await asyncio.sleep(max(0.0, due - loop.time()))
                setattr(self, counter, getattr(self, counter) + len(data))  # before the peer
                writer.write(data)  # can read them, so a count read after a reply is whole
                await writer.drain()
            if writer.can_write_eof():
                writer.write_eof()

        delivering = asyncio.ensure_future(deliver())
        try:
            while data := await reader.read(CHUNK):
                for start in range(0, len(data), self.link.burst):
                    piece = data[start : start + self.link.burst]
                    due = bucket.depart(loop.time(), len(piece)) + self.link.delay
                    await flight.put((due, piece))
        except (ConnectionError, OSError):
            pass
        except asyncio.CancelledError:
            delivering.cancel()
            raise
        await flight.put(None)
        try:
            await delivering
        except (ConnectionError, OSError):
            pass
