"""The one display interface (show / events / close) and its implementation over a link Session."""
from __future__ import annotations

import time
from functools import partial
from typing import Callable, Iterator, TypeVar

import numpy as np

from tinygl.firmware import tglwire as w
from tinygl.input.events import Event
from tinygl.link.encoder import Encoder, as_frame
from tinygl.link.errors import DeviceReset, FrameMismatchError, LinkError, LinkTimeout
from tinygl.link.session import Session, Transport
from tinygl.link.tiles import PACKET_COST

MAX_RESET_RECOVERIES = 3  # device resets survived within one show() before giving up
T = TypeVar("T")
MIN_RATE_SAMPLE = 4096    # bytes: smaller frames say more about latency than about throughput
MAX_PACKET_COST = 4096    # bytes: cap of the latency part of a packet's cost
CLOCK_RESOLUTION_S = 1e-6  # wait() stops this close to its end (a simulated clock counts whole microseconds)


class Display:
    """A panel the host can show RGB565 frames on. Subclasses implement show/events/close."""

    width: int
    height: int

    def show(self, fb, dirty=None) -> dict:
        """Put an (H, W) uint16 RGB565 frame on the panel; returns stats (bytes_sent, rects, encode_ms...).

        ``dirty``: optional (x, y, w, h) rectangles holding every change since the last show (a
        tinygl.draw2d canvas's ``take_dirty()``); link displays then compare and send only those.
        """
        raise NotImplementedError

    def events(self) -> Iterator[Event]:
        """Input events received since the last call (touch, joystick, buttons)."""
        return iter(())

    def clock(self) -> float:
        """Seconds on the display's clock (simulated time for a simulated board)."""
        return time.monotonic()

    def wait(self, seconds: float) -> None:
        """Let ``seconds`` pass on the display's clock, taking in what the device sends meanwhile."""
        time.sleep(max(0.0, seconds))

    def close(self) -> None:
        """Release the device; idempotent."""

    def __enter__(self) -> "Display":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class LinkDisplay(Display):
    """A display behind a tinygl link (serial, socket, simulated): handshake, delta frames, recovery.

    ``budget_bytes`` caps the RECT bytes of one show() (None: no cap): larger changes are
    spread over the following frames, oldest first, so latency per frame stays bounded.
    ``target_fps`` derives such a cap from the link's measured throughput (bytes per second of
    the previous show() calls, on the transport clock) so that show() takes about 1/target_fps.
    Bands are cut to the session's loss-adapted ``payload_cap``. A show() that fails leaves the
    panel copy invalid (the next frame is full) and, after a LinkTimeout, the next call
    re-handshakes first, so the panel never keeps a wrong pixel once the link is back.
    """

    def __init__(self, transport: Transport, name: str = "device", ack_timeout: float = 0.5,
                 max_retries: int = 6, budget_bytes: int | None = None, tile: tuple[int, int] = (16, 8),
                 target_fps: float | None = None) -> None:
        if target_fps is not None and not target_fps > 0:
            raise ValueError("target_fps must be > 0, got %r" % (target_fps,))
        self.transport = transport
        self.name = name
        self.budget_bytes = budget_bytes
        self.target_fps = target_fps
        self.throughput: float | None = None  # bytes/s measured over show() calls
        self.tile = tile
        self.session = Session(transport, name, ack_timeout, max_retries)
        self.frame_no = 0
        self._ping_token = 0
        self._closed = False
        self._lost_session = False  # a LinkTimeout left the session unusable: handshake first
        self.connections = 0        # handshakes so far: more than one means the panel was redrawn
        try:
            self._connect()
        except BaseException:
            self.transport.close()
            raise

    @property
    def info(self) -> dict:
        """The device's last INFO (size, rotation, buffers, firmware, board, panel...)."""
        return self.session.info

    def _connect(self, resync: bool = False) -> None:
        self._new_encoder(self.session.handshake(resync=resync))
        self.connections += 1

    def _new_encoder(self, info: dict) -> None:
        """An encoder for the panel (and protocol version) INFO describes; the next frame is full."""
        self.width, self.height = info["width"], info["height"]
        self.encoder = Encoder(self.width, self.height, info["max_payload"], info["encodings"] | w.ENCMASK_RAW,
                               self.tile, info["version"])

    def _recover(self) -> None:
        """After a device reset: re-handshake and forget the panel copy (next frame is full)."""
        for _ in range(MAX_RESET_RECOVERIES):
            self.session.counters["resets"] += 1
            try:
                self._connect()
                return
            except DeviceReset:
                continue
        raise LinkError("%s: keeps resetting during the handshake" % self.name)

    def _budget(self) -> int | None:
        if self.target_fps is None or self.throughput is None:
            return self.budget_bytes
        auto = int(self.throughput / self.target_fps)
        return auto if self.budget_bytes is None else min(auto, self.budget_bytes)

    def _measure(self, sent: int, seconds: float) -> None:
        """Running estimate of the link's throughput from one show() (large enough samples only),
        and from it what a packet costs: with a window of n packets per round trip, each packet
        also stands for rtt / n seconds of link time (half of it counted: sending overlaps)."""
        if sent >= MIN_RATE_SAMPLE and seconds > 0:
            rate = sent / seconds
            self.throughput = rate if self.throughput is None else 0.5 * (self.throughput + rate)
        if self.throughput is not None and self.session.rtt and self.session.version < 2:
            wait = self.throughput * self.session.rtt / (2 * max(1, self.info["window"]))
            self.encoder.packet_cost = PACKET_COST + min(int(wait), MAX_PACKET_COST)

    def _check_open(self) -> None:
        if self._closed:
            raise LinkError("%s: display is closed" % self.name)
        if self._lost_session:
            self._connect(resync=True)
            self._lost_session = False

    def show(self, fb, dirty=None) -> dict:
        self._check_open()
        counters = dict(self.session.counters)
        t0 = self.transport.clock()
        stats = dict(rects=0, packets=0, encode_ms=0.0, deferred=0, full=False, status="unchecked")
        frame = as_frame(fb, self.width, self.height)
        try:
            for _ in range(MAX_RESET_RECOVERIES + 1):
                try:
                    self._send(frame, stats, dirty)
                    break
                except DeviceReset:
                    self._recover()
                    frame = as_frame(fb, self.width, self.height)
            else:
                raise LinkError("%s: reset %d times during one frame" % (self.name, MAX_RESET_RECOVERIES))
        except LinkError as e:
            self.encoder.invalidate()  # the panel holds some unknown part of this frame
            self._lost_session = isinstance(e, LinkTimeout)
            raise
        finally:
            self.session.splitter = None
        for key in ("bytes_sent", "retransmits", "naks", "timeouts", "shrinks", "grows"):
            stats[key] = self.session.counters[key] - counters[key]
        stats["resets"] = self.session.counters["resets"] - counters["resets"]
        stats["frame"] = self.frame_no
        self._measure(stats["bytes_sent"], self.transport.clock() - t0)
        return stats

    def _send(self, frame: np.ndarray, stats: dict, dirty=None) -> None:
        mismatches = 0
        self.session.splitter = partial(self.encoder.split, frame)
        while True:
            self.encoder.set_max_payload(self.session.payload_cap)
            enc = self.encoder.encode(frame, self._budget(), dirty)
            stats["encode_ms"] += enc.encode_ms
            stats["full"] = stats["full"] or enc.full
            stats["deferred"] = enc.deferred
            for ptype, payload in enc.packets:
                self.session.send(ptype, payload)
            stats["rects"] += len(enc.table)
            stats["packets"] += len(enc.packets)
            self.frame_no = (self.frame_no + 1) & 0xFFFFFFFF
            fe = self.session.send(w.FRAME_END, w.pack_frame_end(self.frame_no, enc.crc))
            crc, status = self.session.frame_done(self.frame_no, fe)
            if status == w.DONE_UNCHECKED:
                return
            if status == w.DONE_MATCH and crc == enc.crc:
                stats["status"] = "match"
                return
            mismatches += 1
            if mismatches > 1:
                raise FrameMismatchError("%s: frame %d CRC %08x != host %08x even after a full refresh"
                                         % (self.name, self.frame_no, crc, enc.crc))
            self.encoder.invalidate()

    def _reliably(self, op: Callable[[], T]) -> T:
        """Run a control exchange; after a device reset, re-handshake and run it once more."""
        self._check_open()
        try:
            try:
                return op()
            except DeviceReset:
                self._recover()
                return op()
        except LinkTimeout:
            self._lost_session = True
            raise

    def events(self) -> Iterator[Event]:
        self._reliably(lambda: self.session.poll(0.0))
        while self.session.events:
            yield self.session.events.popleft()

    def clock(self) -> float:
        return self.transport.clock()

    def wait(self, seconds: float) -> None:
        end = self.transport.clock() + max(0.0, seconds)
        while (left := end - self.transport.clock()) >= CLOCK_RESOLUTION_S:
            self._reliably(lambda: self.session.poll(left))

    def ping(self) -> float:
        """Round-trip time in seconds (transport clock)."""
        self._ping_token = (self._ping_token + 1) & 0xFFFFFFFF
        return self._reliably(lambda: self.session.ping(self._ping_token))[0]

    def set_backlight(self, level: int) -> None:
        if not 0 <= level <= 255:
            raise ValueError("backlight level %r not in 0..255" % (level,))
        self._reliably(lambda: self.session.control(w.BACKLIGHT, level))

    def sleep(self, asleep: bool = True) -> None:
        self._reliably(lambda: self.session.control(w.SLEEP, 1 if asleep else 0))

    def set_rotation(self, rotation: int) -> None:
        """Rotate the panel (0..3 quarter turns); the size may swap and the next frame is full."""
        if rotation not in (0, 1, 2, 3):
            raise ValueError("rotation %r not in 0..3" % (rotation,))
        self._new_encoder(self._reliably(lambda: self.session.rotate(rotation)))

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self.transport.close()
