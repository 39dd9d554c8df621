"""The serial link to a simulated board: an in-memory pipe with a bandwidth/latency model and fault
injection (``SimLink``, deterministic from a seed and the simulated clock), and real byte streams
(a TCP socket or a pty pair) that pyserial opens exactly as it opens real hardware.

``SimLink`` is the host transport (tinygl.link.session.Transport): ``write``, ``read(max_bytes, timeout)``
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
import sys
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
    reset_rate: float = 0.0         # device resets per second, at random times (host->device side)
    unplug_rate: float = 0.0        # unplugs per second: no bytes either way for unplug_s, then a
    unplug_s: float = 0.2           # replug, which powers the device up afresh (host->device side)

    def check(self) -> None:
        for name in ("flip_rate", "drop_rate", "dup_rate", "stall_prob"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"Faults.{name} must be a probability in 0..1, got {getattr(self, name)!r}")
        for name in ("stall_s", "reset_rate", "unplug_rate", "unplug_s"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"Faults.{name} must be >= 0, got {getattr(self, name)!r}")


FAULT_KEYS = {"flip": "flip_rate", "drop": "drop_rate", "dup": "dup_rate", "stall": "stall_prob",
              "stall_s": "stall_s", "reset": "reset_rate", "unplug": "unplug_rate", "unplug_s": "unplug_s"}


def parse_faults(spec: str) -> tuple[Faults, Faults]:
    """"flip=1e-5,drop=1e-5,stall=1e-3,reset=0.01,unplug=0.005" -> (down, up) Faults: byte faults
    and stalls both ways, resets and unplugs on the device side. ValueError names a bad key."""
    values: dict[str, float] = {}
    for item in filter(None, (part.strip() for part in spec.split(","))):
        key, sep, value = item.partition("=")
        if not sep or key.strip() not in FAULT_KEYS:
            raise ValueError(f"fault {item!r}: use KEY=VALUE with KEY one of {', '.join(FAULT_KEYS)}")
        try:
            values[FAULT_KEYS[key.strip()]] = float(value)
        except ValueError:
            raise ValueError(f"fault {item!r}: {value!r} is not a number") from None
    both = {k: v for k, v in values.items() if k in ("flip_rate", "drop_rate", "dup_rate", "stall_prob", "stall_s")}
    down, up = Faults(**values), Faults(**both)
    down.check()
    up.check()
    return down, up


def corrupt(faults: Faults, rng: np.random.Generator, stats: "LinkStats", part: bytes) -> bytes:
    """``part`` with the byte faults of ``faults`` applied (flips, drops, duplicates), counted in ``stats``."""
    f = faults
    if not (f.flip_rate or f.drop_rate or f.dup_rate):
        return part
    n = len(part)
    a = np.frombuffer(part, dtype=np.uint8).copy()
    flips = rng.random(n) < f.flip_rate
    bits = rng.integers(0, 8, n).astype(np.uint8)
    a[flips] ^= (np.uint8(1) << bits[flips])
    drop = rng.random(n) < f.drop_rate
    dup = rng.random(n) < f.dup_rate
    stats.flipped += int(flips.sum())
    stats.dropped += int(drop.sum())
    stats.duplicated += int((dup & ~drop).sum())
    reps = np.where(drop, 0, np.where(dup, 2, 1))
    return np.repeat(a, reps).tobytes()


@dataclass
class LinkStats:
    sent: int = 0
    delivered: int = 0
    flipped: int = 0
    dropped: int = 0
    duplicated: int = 0
    stalls: int = 0
    resets: int = 0
    unplugs: int = 0
    lost_unplugged: int = 0   # bytes sent while unplugged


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

    USB full-speed CDC through MicroPython's stdin reaches about 150 kB/s; the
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
        seeds = np.random.SeedSequence(seed).spawn(3)
        lat = int(round(latency_s * 1e6))
        self.down = _Direction(bytes_per_s, lat, down or Faults(), np.random.default_rng(seeds[0]), board.feed)
        self.up = _Direction(up_bytes_per_s or bytes_per_s, lat, up or Faults(), np.random.default_rng(seeds[1]),
                             self._rx.extend)
        board.on_upstream = self._from_device
        for t in self.down.faults.reset_at_s:
            self.sim_clock.call_at(int(t * 1e6), self._reset_now, isr=False)
        self._events_rng = np.random.default_rng(seeds[2])
        self._unplugged_until = -1
        self._schedule("reset_rate", self._reset_now)
        self._schedule("unplug_rate", self._unplug)

    def _schedule(self, rate_name: str, action: Callable[[], None]) -> None:
        """Run ``action`` at random times, ``down.faults.<rate_name>`` per simulated second on
        average (read again each time: setting the rate to 0 stops it)."""
        rate = getattr(self.down.faults, rate_name)
        if rate <= 0:
            return

        def fire() -> None:
            if not self._closed and getattr(self.down.faults, rate_name) > 0:
                action()
                self._schedule(rate_name, action)
        delay = int(self._events_rng.exponential(1.0 / rate) * 1e6) + 1
        self.sim_clock.call_at(self.sim_clock.now_us + delay, fire, isr=False)

    def _unplug(self) -> None:
        """The cable is out for unplug_s: bytes either way are lost; the replug powers the device up."""
        self.down.stats.unplugs += 1
        self._unplugged_until = self.sim_clock.now_us + int(self.down.faults.unplug_s * 1e6)
        self.sim_clock.call_at(self._unplugged_until, self._reset_now, isr=False)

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
            if self.sim_clock.now_us < self._unplugged_until:
                d.stats.lost_unplugged += len(part)
                continue
            faulty = corrupt(d.faults, d.rng, d.stats, part)
            arrival = int(math.ceil(d.free_at_us - 1e-6)) + d.latency_us
            self.sim_clock.call_at(arrival, lambda b=faulty, d=d: self._arrive(d, b), isr=isr)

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
                 log: Callable[[str], None] = lambda msg: print(msg, file=sys.stderr, flush=True),
                 down: Faults | None = None, up: Faults | None = None, seed: int = 0,
                 max_step_us: int = 20_000) -> None:
        if (listen is None) == (not pty):
            raise ValueError("give exactly one of listen='socket://host:port' or pty=True")
        self.board = board
        self.poll_s = poll_s
        self.max_step_us = max_step_us
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._conn: socket.socket | None = None
        self._peer: tuple = ("", 0)
        self._unplugged_until = 0.0
        self._lsock: socket.socket | None = None
        self._master = self._slave = -1
        if pty:
            self._master, self._slave = os.openpty()
            tty.setraw(self._slave)
            os.set_blocking(self._master, False)
            self.url = os.ttyname(self._slave)
        else:
            host, port = _parse_socket_url(listen)
            if host in ("0.0.0.0", "::"):
                log(f"hostsim: warning: {listen} accepts connections from every network interface; "
                    "anyone who can reach this machine can drive the board")
            family = socket.AF_INET6 if ":" in host else socket.AF_INET
            self._lsock = socket.socket(family, socket.SOCK_STREAM)
            self._lsock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            self._lsock.bind((host, port))
            self._lsock.listen(1)
            shown = f"[{host}]" if family == socket.AF_INET6 else host
            self.url = f"socket://{shown}:{self._lsock.getsockname()[1]}"
        self.log = log
        self.refused = 0  # connections turned away while another client owned the board
        # fault injection as SimLink's, in wall-clock time (resets and unplugs: per second)
        self.faults = {"down": down or Faults(), "up": up or Faults()}
        for f in self.faults.values():
            f.check()
        self.stats = {"down": LinkStats(), "up": LinkStats()}
        self._rng = np.random.default_rng(seed)
        now = time.monotonic()
        self._next_reset = now + self._gap(self.faults["down"].reset_rate)
        self._next_unplug = now + self._gap(self.faults["down"].unplug_rate)
        board.on_upstream = self._send

    def _gap(self, rate: float) -> float:
        return float(self._rng.exponential(1.0 / rate)) if rate > 0 else math.inf

    def _faulty(self, direction: str, data: bytes) -> bytes:
        """Bytes of one direction after its stalls (the server sleeps) and byte faults."""
        f, st = self.faults[direction], self.stats[direction]
        st.sent += len(data)
        if f.stall_prob and self._rng.random() < f.stall_prob:
            st.stalls += 1
            time.sleep(f.stall_s)
        data = corrupt(f, self._rng, st, data)
        st.delivered += len(data)
        return data

    def _timed_faults(self) -> None:
        """Device resets and unplugs (the client is cut off and the board powers up) when due."""
        now = time.monotonic()
        f = self.faults["down"]
        if now >= self._next_reset:
            self._next_reset = now + self._gap(f.reset_rate)
            self.stats["down"].resets += 1
            self.board.reset()
        if now >= self._next_unplug:
            self._next_unplug = now + f.unplug_s + self._gap(f.unplug_rate)
            self.stats["down"].unplugs += 1
            self._drop_client()
            self._unplugged_until = now + f.unplug_s
            self.board.reset()

    def _send(self, data: bytes) -> None:
        data = self._faulty("up", data)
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

    @property
    def connected(self) -> bool:
        """A client is connected (a pty counts as connected from the start)."""
        return self._conn is not None or self._master >= 0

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
            if self._conn is not None and self._conn in ready:  # the owner's bytes (or close) first
                data = self._recv(self._conn)
                if data:
                    board.feed(self._faulty("down", data))
            if self._master >= 0 and ready:
                data = self._recv(self._master)
                if data:
                    board.feed(self._faulty("down", data))
            if self._lsock is not None and self._lsock in ready:
                self._accept()
            self._timed_faults()
            with board.lock:
                now = board.clock.now_us
                board.clock.run_until(min(max(now, sim0 + int((time.monotonic() - t0) * 1e6)), now + self.max_step_us))

    def _accept(self) -> None:
        """A serial port has one owner: a new client gets the board only if the last one is gone;
        otherwise it is closed at once and the refusal is logged."""
        conn, peer = self._lsock.accept()
        if time.monotonic() < self._unplugged_until:  # the cable is still out
            conn.close()
            return
        if self._conn is not None and self._owner_alive():
            self.refused += 1
            self.log(f"hostsim: refused a connection from {peer[0]}:{peer[1]}: the board is in use "
                     f"by {self._peer[0]}:{self._peer[1]} (one client at a time, as on a serial port)")
            conn.close()
            return
        conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self._conn, self._peer = conn, peer

    def _owner_alive(self) -> bool:
        """Feed whatever the connected client still sent; False once it has closed."""
        while self._conn is not None:
            ready, _, _ = select.select([self._conn], [], [], 0)
            if not ready:
                return True
            data = self._recv(self._conn)
            if data:
                self.board.feed(data)
        return False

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
    """socket://HOST:PORT -> (host, port); an IPv6 literal is written in brackets, [::1]."""
    if not url.startswith("socket://"):
        raise ValueError(f"--listen wants socket://host:port, got {url!r}")
    host, _, port = url[len("socket://"):].rpartition(":")
    if host.startswith("[") and host.endswith("]"):
        host = host[1:-1]
    elif ":" in host:
        host = ""  # an IPv6 literal without brackets is ambiguous
    if not host or not port.isdigit() or int(port) > 65535:
        raise ValueError(f"--listen wants socket://host:port (IPv6 as socket://[::1]:port), got {url!r}")
    return host, int(port)
