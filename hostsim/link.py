"""The serial link to a simulated board: an in-memory pipe with a bandwidth/latency model and fault
injection (``SimLink``, deterministic from a seed and the simulated clock), and real byte streams
(a TCP socket or a pty pair) that pyserial opens exactly as it opens real hardware.

``SimLink`` is the host transport (PROTOCOL.md section 3): ``write``, ``read(max_bytes, timeout)``
in simulated seconds, ``clock()``, ``close()``. Bytes travel in USB-packet-sized chunks; each chunk
leaves when the wire is free, takes ``len / bytes_per_s``, arrives ``latency_s`` later and is fed to
the device's firmware then. Faults are drawn per chunk from a seeded generator, so a run with the
same seed and the same traffic is bit-for-bit repeatable.
"""
from __future__ import annotations

import errno
import math
import os
import select
import socket
import threading
import time
import tty
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from tinygl.hostsim.board import SimBoard
from tinygl.hostsim.clock import SimClock


@dataclass
class Faults:
    """Fault injection for one direction. Rates are per byte, except ``stall_prob`` (per chunk)."""

    flip_rate: float = 0.0          # a byte gets one random bit flipped
    drop_rate: float = 0.0          # a byte is lost
    dup_rate: float = 0.0           # a byte arrives twice
    stall_prob: float = 0.0         # the wire stops for ``stall_s`` before a chunk
    stall_s: float = 0.05
    reset_after: tuple[int, ...] = ()   # reset the device once this many bytes were delivered (host->device)
    reset_at_s: tuple[float, ...] = ()  # reset the device at these simulated times (host->device)

    def check(self) -> None:
        for name in ("flip_rate", "drop_rate", "dup_rate", "stall_prob"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"Faults.{name} must be a probability in 0..1, got {getattr(self, name)!r}")
        if self.stall_s < 0:
            raise ValueError("Faults.stall_s must be >= 0")


@dataclass
class LinkStats:
    sent: int = 0
    delivered: int = 0
    flipped: int = 0
    dropped: int = 0
    duplicated: int = 0
    stalls: int = 0
    resets: int = 0


@dataclass
class _Direction:
    bytes_per_s: float
    latency_us: int
    faults: Faults
    rng: np.random.Generator
    deliver: Callable[[bytes], None]
    stats: LinkStats = field(default_factory=LinkStats)
    free_at_us: float = 0.0          # fractional, so per-chunk wire times do not accumulate rounding
    resets_done: int = 0


class LinkClosed(OSError):
    pass


class SimLink:
    """Host end of an in-memory link to ``board`` (Transport interface, simulated time).

    USB full-speed CDC through MicroPython's stdin reaches about 150 kB/s (HARDWARE.md); the
    defaults model that, 64-byte packets and 1 ms latency.
    """

    def __init__(self, board: SimBoard, *, bytes_per_s: float = 150_000, up_bytes_per_s: float | None = None,
                 latency_s: float = 0.001, chunk: int = 64, seed: int = 0, down: Faults | None = None,
                 up: Faults | None = None) -> None:
        if chunk < 1 or bytes_per_s <= 0 or (up_bytes_per_s is not None and up_bytes_per_s <= 0) or latency_s < 0:
            raise ValueError("SimLink needs chunk >= 1, bytes_per_s > 0 and latency_s >= 0")
        for faults in (down, up):
            if faults is not None:
                faults.check()
        self.board = board
        self.sim_clock: SimClock = board.clock
        self.chunk = chunk
        self._rx = bytearray()
        self._closed = False
        seeds = np.random.SeedSequence(seed).spawn(2)
        lat = int(round(latency_s * 1e6))
        self.down = _Direction(bytes_per_s, lat, down or Faults(), np.random.default_rng(seeds[0]), board.feed)
        self.up = _Direction(up_bytes_per_s or bytes_per_s, lat, up or Faults(), np.random.default_rng(seeds[1]),
                             self._rx.extend)
        board.on_upstream = self._from_device
        for t in self.down.faults.reset_at_s:
            self.sim_clock.call_at(int(t * 1e6), self._reset_now, isr=False)

    def _reset_now(self) -> None:
        if not self._closed:
            self.down.stats.resets += 1
            self.board.reset()

    # -- Transport --------------------------------------------------------------------------
    def write(self, data: bytes) -> None:
        if self._closed:
            raise LinkClosed(errno.EBADF, "SimLink is closed")
        self._send(self.down, bytes(data), isr=False)

    def read(self, max_bytes: int, timeout: float) -> bytes:
        """Up to ``max_bytes`` that have arrived; lets simulated time run up to ``timeout`` seconds."""
        if self._closed:
            raise LinkClosed(errno.EBADF, "SimLink is closed")
        deadline = self.sim_clock.now_us + int(round(max(0.0, timeout) * 1e6))
        while not self._rx and self.sim_clock.now_us < deadline:
            nxt = self.sim_clock.next_event_us()
            self.sim_clock.run_until(deadline if nxt is None else min(max(nxt, self.sim_clock.now_us), deadline))
        out = bytes(self._rx[:max_bytes])
        del self._rx[:max_bytes]
        return out

    def clock(self) -> float:
        """Simulated seconds (the board's clock)."""
        return self.sim_clock.now()

    def close(self) -> None:
        self._closed = True
        self.board.on_upstream = lambda data: None

    @property
    def stats(self) -> dict[str, LinkStats]:
        return {"down": self.down.stats, "up": self.up.stats}

    # -- the wire -----------------------------------------------------------------------------
    def _from_device(self, data: bytes) -> None:
        if not self._closed:
            self._send(self.up, data, isr=True)

    def _send(self, d: _Direction, data: bytes, *, isr: bool) -> None:
        for i in range(0, len(data), self.chunk):
            part = data[i:i + self.chunk]
            f = d.faults
            start = max(float(self.sim_clock.now_us), d.free_at_us)
            if f.stall_prob and d.rng.random() < f.stall_prob:
                start += f.stall_s * 1e6
                d.stats.stalls += 1
            d.free_at_us = start + len(part) * 1e6 / d.bytes_per_s
            d.stats.sent += len(part)
            faulty = self._corrupt(d, part)
            arrival = int(math.ceil(d.free_at_us - 1e-6)) + d.latency_us
            self.sim_clock.call_at(arrival, lambda b=faulty, d=d: self._arrive(d, b), isr=isr)

    def _corrupt(self, d: _Direction, part: bytes) -> bytes:
        f = d.faults
        if not (f.flip_rate or f.drop_rate or f.dup_rate):
            return part
        n = len(part)
        a = np.frombuffer(part, dtype=np.uint8).copy()
        flips = d.rng.random(n) < f.flip_rate
        bits = d.rng.integers(0, 8, n).astype(np.uint8)
        a[flips] ^= (np.uint8(1) << bits[flips])
        drop = d.rng.random(n) < f.drop_rate
        dup = d.rng.random(n) < f.dup_rate
        d.stats.flipped += int(flips.sum())
        d.stats.dropped += int(drop.sum())
        d.stats.duplicated += int((dup & ~drop).sum())
        reps = np.where(drop, 0, np.where(dup, 2, 1))
        return np.repeat(a, reps).tobytes()

    def _arrive(self, d: _Direction, data: bytes) -> None:
        if d is self.down and d.faults.reset_after:
            pending = list(d.faults.reset_after[d.resets_done:])
            while pending and d.stats.delivered + len(data) >= pending[0]:
                k = pending.pop(0) - d.stats.delivered
                if k > 0:
                    d.stats.delivered += k
                    d.deliver(data[:k])
                data = data[k:] if k > 0 else data
                d.resets_done += 1
                self._reset_now()
        d.stats.delivered += len(data)
        if data:
            d.deliver(data)


# -- real byte streams ------------------------------------------------------------------------
class StreamServer:
    """Serves one board over a real byte stream in real time: TCP (``socket://host:port``) or a pty.

    The board's simulated clock follows the wall clock (an emulated board slower than real time
    runs at most ``max_step_us`` per poll, so it keeps answering); received bytes are fed to the
    device as they come; everything the device sends goes to the connected client (dropped while
    none is).
    ``serve_forever`` runs until ``stop()``; use ``start()`` for a background thread.
    """

    def __init__(self, board: SimBoard, *, listen: str | None = None, pty: bool = False, poll_s: float = 0.002,
                 max_step_us: int = 20_000) -> None:
        if (listen is None) == (not pty):
            raise ValueError("give exactly one of listen='socket://host:port' or pty=True")
        self.board = board
        self.poll_s = poll_s
        self.max_step_us = max_step_us
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._conn: socket.socket | None = None
        self._lsock: socket.socket | None = None
        self._master = self._slave = -1
        if pty:
            self._master, self._slave = os.openpty()
            tty.setraw(self._slave)
            os.set_blocking(self._master, False)
            self.url = os.ttyname(self._slave)
        else:
            host, port = _parse_socket_url(listen)
            self._lsock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            self._lsock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            self._lsock.bind((host, port))
            self._lsock.listen(1)
            self.url = f"socket://{host}:{self._lsock.getsockname()[1]}"
        board.on_upstream = self._send

    def _send(self, data: bytes) -> None:
        if self._master >= 0:
            try:
                os.write(self._master, data)
            except BlockingIOError:
                pass                      # nobody reads the pty: the bytes are lost, as on a dead port
            return
        if self._conn is not None:
            try:
                self._conn.sendall(data)
            except OSError:
                self._drop_client()

    def _drop_client(self) -> None:
        if self._conn is not None:
            self._conn.close()
            self._conn = None

    def start(self) -> "StreamServer":
        self._thread = threading.Thread(target=self.serve_forever, name="hostsim-server", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=5)
        self._drop_client()
        for fd in (self._master, self._slave):
            if fd >= 0:
                os.close(fd)
        self._master = self._slave = -1
        if self._lsock is not None:
            self._lsock.close()
            self._lsock = None

    def serve_forever(self) -> None:
        board = self.board
        t0, sim0 = time.monotonic(), board.clock.now_us
        while not self._stop.is_set():
            watch = [self._master] if self._master >= 0 else [self._lsock] + ([self._conn] if self._conn else [])
            try:
                ready, _, _ = select.select(watch, [], [], self.poll_s)
            except (OSError, ValueError):
                break
            for src in ready:
                if src is self._lsock:
                    conn, _ = self._lsock.accept()
                    conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                    self._drop_client()
                    self._conn = conn
                    continue
                data = self._recv(src)
                if data:
                    board.feed(data)
            with board.lock:
                now = board.clock.now_us
                board.clock.run_until(min(max(now, sim0 + int((time.monotonic() - t0) * 1e6)), now + self.max_step_us))

    def _recv(self, src: object) -> bytes:
        try:
            if isinstance(src, int):
                return os.read(src, 65536)
            data = src.recv(65536)
        except (BlockingIOError, InterruptedError):
            return b""
        except OSError:
            self._drop_client()
            return b""
        if not data:
            self._drop_client()
        return data


def _parse_socket_url(url: str) -> tuple[str, int]:
    if not url.startswith("socket://"):
        raise ValueError(f"--listen wants socket://host:port, got {url!r}")
    host, _, port = url[len("socket://"):].rpartition(":")
    if not host or not port.isdigit():
        raise ValueError(f"--listen wants socket://host:port, got {url!r}")
    return host, int(port)
