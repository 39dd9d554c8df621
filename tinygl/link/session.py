"""The host end of protocols v1 and v2: handshake, go-back-N sending with credits, upstream events.

A Session holds a Transport (write, read(max_bytes, timeout), clock, close). Every wait is bounded by the transport's
clock: no progress for the retransmission timeout (RFC 6298 from the measured send -> ACK
delays, at most ``ack_timeout``) re-sends from the oldest unacknowledged packet, together with a
duplicate-seq PING probe whose ACK shows the device is alive; the timeout only starts doubling
when nothing answers. After ``(max_retries + 1) * ack_timeout`` without progress a LinkTimeout
names the port and what it waited for. Device packets that are malformed, duplicated or
unexpected are counted in ``counters`` and otherwise ignored.

Loss adaptation: every NAK or timeout halves ``payload_cap`` (down to ``min_payload``) and the
packets in flight (down to MIN_CWND), and cuts the RECT packets still unacknowledged to the new
size (through ``splitter``); a run of GROW_AFTER packets acknowledged at the first try doubles
the cap again, up to the device's max_payload, and each such ACK widens the window by one, up
to the device's window. Re-cut packets are renumbered from the oldest unacknowledged seq: the
device may have drawn some of the old ones, but re-drawing part of the same frame is
idempotent, and the new packet numbered j never starts later in the frame than the old one did,
so whatever the device expects next, nothing is skipped (the link delivers in order).
"""
from __future__ import annotations

import itertools
from collections import deque
from typing import Callable, Protocol

from tinygl.firmware import tglwire as w
from tinygl.input.events import Event
from tinygl.link.errors import DeviceReset, LinkError, LinkTimeout, ProtocolVersionError

MAX_EVENTS = 1024   # events kept for events() before the oldest are dropped
MAX_DEVICE_ERRORS = 64
EPS = 1e-6  # seconds: a wait shorter than this counts as expired (float clocks may not advance)
MIN_PAYLOAD = 64   # bytes: the smallest payload cap loss adaptation goes down to
GROW_AFTER = 16    # packets acknowledged at the first try in a row before the cap doubles
MIN_RTO = 0.002    # seconds: the retransmission timer never fires sooner than this
FAST_RETRIES = 4   # timeouts in a row at the measured RTO before it starts doubling
MIN_CWND = 4.0     # packets: the loss-halved window never goes below this
HANDSHAKE_BYTES = 100  # about the wire bytes of HELLO plus INFO

Splitter = Callable[[int, bytes, int], "list[bytes] | None"]  # type, payload, max payload -> pieces
SPLITTABLE = (w.RECT, w.RECTS)


class _Out:
    """One sequenced packet waiting for its ACK."""
    __slots__ = ("seq", "ptype", "payload", "pkt", "sent_at", "queued", "resent")

    def __init__(self, seq: int, ptype: int, payload: bytes) -> None:
        self.seq, self.ptype, self.payload = seq, ptype, payload
        self.pkt = w.build_packet(ptype, seq, payload)
        self.sent_at: float | None = None  # first transmission (None: not sent yet)
        self.queued = 0                    # bytes on the wire up to and including it when first sent
        self.resent = False


class Transport(Protocol):
    """A byte pipe to the device (pyserial wrapper, hostsim's SimLink host end, test fakes)."""

    def write(self, data: bytes) -> None: ...
    def read(self, max_bytes: int, timeout: float) -> bytes: ...
    def clock(self) -> float: ...
    def close(self) -> None: ...


_session_ids = itertools.count(1)


def info_problem(info: dict) -> str | None:
    """What is out of bounds in an INFO dict (tglwire's MAX_* limits), or None."""
    wd, ht = info["width"], info["height"]
    if not (1 <= wd <= w.MAX_SIDE and 1 <= ht <= w.MAX_SIDE and wd * ht <= w.MAX_PIXELS):
        return "size %dx%d (sides 1..%d, at most %d pixels)" % (wd, ht, w.MAX_SIDE, w.MAX_PIXELS)
    if info["rotation"] > 3:
        return "rotation %d" % info["rotation"]
    if info["pixel_format"] != w.PIXFMT_RGB565_BE:
        return "pixel format %d (only 1, RGB565 big-endian)" % info["pixel_format"]
    if not w.MIN_MAX_PAYLOAD <= info["max_payload"] <= w.MAX_MAX_PAYLOAD:
        return "max_payload %d (%d..%d)" % (info["max_payload"], w.MIN_MAX_PAYLOAD, w.MAX_MAX_PAYLOAD)
    if not info["max_payload"] + w.OVERHEAD <= info["rx_buffer_bytes"] <= w.MAX_RX_BUFFER:
        return "rx_buffer_bytes %d (one packet of max_payload .. %d)" % (info["rx_buffer_bytes"],
                                                                          w.MAX_RX_BUFFER)
    if info["window"] < 1:
        return "window 0"
    return None



class Session:
    """One handshaken conversation with a tinygl device.

    ``splitter(ptype, payload, max_payload)`` (set by the display for the frame being sent) cuts
    a RECT or RECTS payload into pieces of that type of at most ``max_payload`` bytes that draw
    the same pixels, or returns None if it cannot. ``version`` is the protocol version the
    handshake agreed on.
    """

    def __init__(self, transport: Transport, name: str = "device", ack_timeout: float = 0.5,
                 max_retries: int = 6, min_payload: int = MIN_PAYLOAD) -> None:
        self.transport = transport
        self.name = name
        self.ack_timeout = float(ack_timeout)
        self.max_retries = int(max_retries)
        self.min_payload = int(min_payload)
        self.parser = w.Parser(w.UPSTREAM_MAX_PAYLOAD)
        self.info: dict | None = None
        self.rtt: float | None = None  # seconds from HELLO to its INFO at the last handshake
        self.counters = dict(bytes_sent=0, retransmits=0, naks=0, timeouts=0, bad_payloads=0,
                             unexpected=0, bogus_acks=0, dup_events=0, event_gaps=0, bad_events=0,
                             device_errors=0, resets=0, shrinks=0, grows=0, splits=0)
        self.device_errors: deque = deque(maxlen=MAX_DEVICE_ERRORS)
        self.events: deque[Event] = deque(maxlen=MAX_EVENTS)
        self.splitter: Splitter | None = None
        self.payload_cap = w.DEFAULT_MAX_PAYLOAD  # current max payload of new RECT packets
        self._srtt: float | None = None            # smoothed send -> ACK delay (Karn: first tries only)
        self._rttvar = 0.0
        self._per_byte = 0.0                       # smoothed upper bound of the wire time per byte
        self._sample_bytes = 0.0                   # smoothed size of the sampled packets
        self._good_run = 0
        self._cwnd = float(w.DEFAULT_WINDOW)       # packets in flight allowed now (<= window)
        self._frame_done: dict[int, tuple[int, int]] = {}  # at most the awaited frame's answer
        self._want_frame: int | None = None                 # frame_no of the last FRAME_END sent
        self._pongs: dict[int, int] = {}                    # tokens of _ping_tokens only
        self._ping_tokens: dict[int, float] = {}
        self._sid = 0                                       # session id of the last HELLO
        self._info_seen = 0
        self._clear_link_state()

    # ---- state -------------------------------------------------------------------------------
    def _clear_link_state(self) -> None:
        self._next_seq = 0
        self._queue: deque[_Out] = deque()  # unacknowledged packets in seq order
        self._sent = 0                      # how many of _queue (from the front) are on the wire
        self._sent_bytes = 0
        self._high = 0                      # seq after the highest ever transmitted
        self._credits = w.DEFAULT_WINDOW
        self._up_next: int | None = None  # adopt the first EVENT seq after a handshake
        self._frame_done.clear()
        self._pongs.clear()
        self._backoff = 0
        self._progress_at = self._timer_at = self.transport.clock()
        self._heard_at = -1.0  # clock of the last valid packet from the device

    @property
    def version(self) -> int:
        """The protocol version of the handshake (1 before one)."""
        return self.info["version"] if self.info else 1

    @property
    def parser_errors(self) -> int:
        """Packets from the device rejected by framing (bad header, CRC, oversize)."""
        return self.parser.errors()

    @property
    def rto(self) -> float:
        """Retransmission timeout for the oldest unacknowledged packet (see _rto_for)."""
        return self._rto_for(len(self._queue[0].pkt) if self._queue else 0)

    def _rto_for(self, nbytes: int) -> float:
        """srtt + 4 rttvar (RFC 6298), plus the wire time of the bytes an ``nbytes`` packet has
        above the sampled ones (the cap grows faster than samples follow), within
        [MIN_RTO, ack_timeout], doubling after FAST_RETRIES fruitless rounds. Before any sample:
        3 handshake round trips, and a wire time as if HELLO and INFO had filled the round trip."""
        if self._srtt is not None:
            base = self._srtt + 4 * self._rttvar
            extra = max(0.0, nbytes - self._sample_bytes) * self._per_byte
        elif self.rtt:
            base, extra = 3 * self.rtt, nbytes * self.rtt / HANDSHAKE_BYTES
        else:
            return self.ack_timeout
        rto = max(MIN_RTO, base) + extra
        return min(self.ack_timeout, rto * (1 << max(0, self._backoff - FAST_RETRIES)))

    def _write(self, data: bytes) -> None:
        self.transport.write(data)
        self.counters["bytes_sent"] += len(data)

    # ---- receiving ------------------------------------------------------------------------------
    def _receive(self, timeout: float) -> list[tuple[int, int, int, bytes]]:
        data = self.transport.read(4096, max(0.0, timeout))
        return [(t, f, s, bytes(p)) for t, f, s, p in self.parser.packets(data)] if data else []

    def poll(self, timeout: float = 0.0) -> None:
        """Read what the device sent within ``timeout`` and act on it (ACKs, events, resets...)."""
        for pkt in self._receive(timeout):
            self._heard_at = self.transport.clock()
            self._handle(*pkt)
        self._pump()

    def _handle(self, ptype: int, flags: int, seq: int, payload: bytes) -> None:
        try:
            if ptype == w.ACK:
                n, credits = w.unpack_ack(payload)
                self._release(n)
                self._credits = credits
            elif ptype == w.NAK:
                n, reason = w.unpack_nak(payload)
                self.counters["naks"] += 1
                if reason == w.NAK_NOT_HANDSHAKEN:
                    self._reset_detected("NAK: not handshaken")
                if self._release(n) and self._queue and self._sent:
                    self._lost()
            elif ptype == w.FRAME_DONE:
                frame_no, crc, status = w.unpack_frame_done(payload)
                if frame_no == self._want_frame:  # answers to earlier frames are not kept
                    self._frame_done[frame_no] = (crc, status)
            elif ptype == w.PONG:
                token, ticks = w.unpack_pong(payload)
                if token in self._ping_tokens:  # only PINGs of the running ping() call
                    self._pongs[token] = ticks
            elif ptype == w.ERROR:
                self.device_errors.append(w.unpack_error(payload))
                self.counters["device_errors"] += 1
            elif ptype == w.EVENT:
                self._event(seq, payload)
            elif ptype == w.INFO:
                info = w.unpack_info(payload)
                if info["flags"] & w.INFO_BOOT:
                    self._reset_detected("unsolicited INFO (BOOT)")
                if info["session"] != self._sid:
                    self.counters["unexpected"] += 1  # not an answer in this session
                    return
                self.info = self._check_info(info)
                self._info_seen += 1
            else:
                self.counters["unexpected"] += 1
        except ValueError:
            self.counters["bad_payloads"] += 1

    def _reset_detected(self, why: str) -> None:
        raise DeviceReset("%s reset or lost its session (%s)" % (self.name, why))

    def _check_info(self, info: dict) -> dict:
        """The INFO if every field is within what the protocol and the panels allow (the host
        sizes buffers and windows from it); ProtocolVersionError or LinkError otherwise."""
        if info["flags"] & w.INFO_REFUSED or not w.MIN_VERSION <= info["version"] <= w.MAX_VERSION:
            raise ProtocolVersionError("%s speaks protocol v%d..v%d; this host speaks v%d..v%d"
                                       % (self.name, info["min_version"], info["max_version"],
                                          w.MIN_VERSION, w.MAX_VERSION))
        problem = info_problem(info)
        if problem:
            raise LinkError("%s announced an impossible INFO: %s" % (self.name, problem))
        return info

    def _release(self, n: int) -> bool:
        """ACK(n): everything before n is delivered. False for an ACK outside the range from the
        oldest unacknowledged packet to the highest seq ever transmitted: after a timeout only a
        few packets are on the wire again, but the device may have drawn many more before it."""
        if not self._queue:
            return True
        d = w.seq_diff(n, self._queue[0].seq)
        if d < 0 or d > min(len(self._queue), w.seq_diff(self._high, self._queue[0].seq)):
            self.counters["bogus_acks"] += 1
            return False
        if not d:
            return True
        now = self.transport.clock()
        for i in range(d):
            out = self._queue.popleft()
            if i < self._sent:
                self._sent_bytes -= len(out.pkt)
            self._good_run = 0 if out.resent else self._good_run + 1
            if not out.resent:
                self._cwnd += 1.0
        self._sent = max(0, self._sent - d)
        if not out.resent and out.sent_at is not None:  # Karn: a re-sent packet's ACK may answer either copy
            self._sample(now - out.sent_at, out.queued, len(out.pkt))
        if self._good_run >= GROW_AFTER:
            self._grow()
        self._backoff = 0
        self._progress_at = self._timer_at = now
        return True

    def _sample(self, delay: float, queued: int, size: int) -> None:
        """One send -> ACK delay of a ``size``-byte packet sent once, with ``queued`` bytes on the
        wire then (RFC 6298 smoothing; delay / queued bounds the wire time per byte from above)."""
        per_byte = delay / max(1, queued)
        if self._srtt is None:
            self._srtt, self._rttvar, self._per_byte = delay, delay / 2, per_byte
            self._sample_bytes = float(size)
        else:
            self._sample_bytes += 0.125 * (size - self._sample_bytes)
            self._rttvar += 0.25 * (abs(self._srtt - delay) - self._rttvar)
            self._srtt += 0.125 * (delay - self._srtt)
            self._per_byte += 0.125 * (per_byte - self._per_byte)

    def _event(self, seq: int, payload: bytes) -> None:
        kind, ts, fields = w.unpack_event(payload)  # validate before accepting the seq
        if self._up_next is None:
            self._up_next = seq
        d = w.seq_diff(seq, self._up_next)
        if d == 0:
            if self._event_in_range(kind, fields):
                self.events.append(Event.from_wire(kind, ts, fields))
            else:
                self.counters["bad_events"] += 1  # acknowledged (or it comes back), not delivered
            self._up_next = (seq + 1) & 0xFFFF
        elif d < 0:
            self.counters["dup_events"] += 1
        else:
            self.counters["event_gaps"] += 1  # the device re-sends in order; wait for the missing one
        self._write(w.build_packet(w.UP_ACK, 0, w.pack_up_ack(self._up_next)))

    def _event_in_range(self, kind: int, fields: tuple) -> bool:
        """Touch inside the panel as announced, joystick in -32767..32767, a plausible button."""
        if kind in (w.EV_TOUCH_DOWN, w.EV_TOUCH_MOVE, w.EV_TOUCH_UP):
            return (self.info is not None and 0 <= fields[0] < self.info["width"]
                    and 0 <= fields[1] < self.info["height"])
        if kind == w.EV_JOYSTICK:
            return all(-w.JOYSTICK_MAX <= v <= w.JOYSTICK_MAX for v in fields)
        return fields[0] < w.MAX_BUTTONS

    # ---- loss adaptation ------------------------------------------------------------------------
    def _device_max_payload(self) -> int:
        return self.info["max_payload"] if self.info else w.DEFAULT_MAX_PAYLOAD

    def _grow(self) -> None:
        self._good_run = 0
        top = self._device_max_payload()
        if self.payload_cap < top:
            self.payload_cap = min(top, 2 * self.payload_cap)
            self.counters["grows"] += 1

    def _lost(self) -> None:
        """The oldest unacknowledged packet did not arrive: halve the cap, re-cut, go back to it."""
        self._good_run = 0
        self._cwnd = max(MIN_CWND, self._cwnd / 2)
        floor = min(self.min_payload, self._device_max_payload())
        if self.payload_cap > floor:
            self.payload_cap = max(floor, self.payload_cap // 2)
            self.counters["shrinks"] += 1
        self._resplit()
        self._sent = 0
        self._sent_bytes = 0
        self._timer_at = self.transport.clock()
        self._pump()

    def _resplit(self) -> None:
        """Cut queued RECT packets larger than the cap; renumber the queue from its first seq."""
        if self.splitter is None or not any(o.ptype in SPLITTABLE and len(o.payload) > self.payload_cap
                                            for o in self._queue):
            return
        old, self._queue = self._queue, deque()
        seq = old[0].seq
        for out in old:
            pieces = None
            if out.ptype in SPLITTABLE and len(out.payload) > self.payload_cap:
                pieces = self.splitter(out.ptype, out.payload, self.payload_cap)
            if pieces and len(pieces) > 1:
                self.counters["splits"] += 1
            for payload in pieces or (out.payload,):
                if seq == out.seq and payload is out.payload:
                    new = out
                else:
                    new = _Out(seq, out.ptype, payload)
                    new.resent = out.sent_at is not None
                self._queue.append(new)
                seq = (seq + 1) & 0xFFFF
        self._next_seq = seq

    # ---- sending --------------------------------------------------------------------------------
    def _window(self) -> int:
        window = self.info["window"] if self.info else w.DEFAULT_WINDOW
        self._cwnd = min(self._cwnd, float(window))
        return max(1, min(window, self._credits, int(self._cwnd)))

    def _pump(self) -> None:
        """Put queued packets on the wire while the window and the device's rx buffer allow."""
        rx = self.info["rx_buffer_bytes"] if self.info else w.DEFAULT_RX_BUFFER
        window = self._window()
        while self._sent < len(self._queue) and self._sent < window:
            out = self._queue[self._sent]
            if self._sent and self._sent_bytes + len(out.pkt) > rx:
                break
            if not self._sent:
                self._timer_at = self.transport.clock()
            self._sent += 1
            self._sent_bytes += len(out.pkt)
            if w.seq_diff(out.seq + 1, self._high) > 0:
                self._high = (out.seq + 1) & 0xFFFF
            if out.sent_at is None:
                out.sent_at = self.transport.clock()
                out.queued = self._sent_bytes
            else:
                out.resent = True
                self.counters["retransmits"] += 1
            self._write(out.pkt)

    def _probe(self) -> bytes:
        """A PING with the seq before the oldest unacknowledged one: a duplicate, which the device
        only answers with ACK(expected). It tells a lossy but live link from a dead one (a lost
        re-sent packet gets no second NAK), so the timer backs off only when nothing answers."""
        return w.build_packet(w.PING, (self._queue[0].seq - 1) & 0xFFFF, w.pack_ping(0))

    def _service(self, what: str, until: float | None = None) -> None:
        """Wait a little (never past clock ``until``) for device packets; on a retransmission
        timeout go back, after too long raise."""
        now = self.transport.clock()
        give_up = self._progress_at + self.ack_timeout * (self.max_retries + 1) - now
        if give_up < EPS:
            raise LinkTimeout("%s: no answer while waiting for %s for %.2f s (%d retransmissions; "
                              "%d bad packets received)"
                              % (self.name, what, self.ack_timeout * (self.max_retries + 1),
                                 self.counters["retransmits"], self.parser_errors))
        left = self._timer_at + self.rto - now
        if left < EPS:
            self.counters["timeouts"] += 1
            alive = self._heard_at > self._timer_at  # e.g. the ACK of the previous round's probe
            self._write(self._probe())
            self._lost()
            self._backoff = 0 if alive else min(self._backoff + 1, 32)
            left = self.rto
        if until is not None:
            give_up = min(give_up, until - now)
        self.poll(min(left, give_up))

    def send(self, ptype: int, payload: bytes) -> bytes:
        """Queue a sequenced packet (a RECT above the cap is cut first); returns once all of it is on
        the wire. Returns the (last) packet's bytes."""
        if not self._queue:
            self._progress_at = self.transport.clock()
            self._backoff = 0
        if ptype == w.FRAME_END:
            self._want_frame = w.unpack_frame_end(payload)[0]
            self._frame_done.clear()
        pieces = None
        if ptype in SPLITTABLE and len(payload) > self.payload_cap and self.splitter is not None:
            pieces = self.splitter(ptype, payload, self.payload_cap)
            self.counters["splits"] += bool(pieces and len(pieces) > 1)
        for p in pieces or (payload,):
            last = _Out(self._next_seq, ptype, p)
            self._queue.append(last)
            self._next_seq = (self._next_seq + 1) & 0xFFFF
        self._pump()
        while self._sent < len(self._queue):
            self._service("ACK of seq %d" % self._queue[0].seq)
        return last.pkt

    def flush(self) -> None:
        """Wait until every sequenced packet is acknowledged."""
        while self._queue:
            self._service("ACK of seq %d" % self._queue[0].seq)

    def _wait_for(self, done, what: str, resend: bytes | None = None) -> None:
        """Poll until done(); every retransmission timeout re-send ``resend`` (a duplicate the device
        answers); LinkTimeout after (max_retries + 1) * ack_timeout."""
        self.flush()
        start = last = self.transport.clock()
        backoff = 1
        size = len(resend) if resend is not None else 0
        limit = self.ack_timeout * (self.max_retries + 1)
        while not done():
            now = self.transport.clock()
            if now - start > limit - EPS:
                raise LinkTimeout("%s: no %s within %.2f s" % (self.name, what, limit))
            wait = min(self.ack_timeout, self._rto_for(size) * backoff)
            if now - last > wait - EPS:
                self.counters["timeouts"] += 1
                if resend is not None:
                    self._write(resend)
                    self.counters["retransmits"] += 1
                last = now
                backoff *= 2
                wait = min(self.ack_timeout, self._rto_for(size) * backoff)
            self.poll(min(wait - (now - last), limit - (now - start)))

    # ---- protocol operations -----------------------------------------------------------------------
    def handshake(self, hello_timeout: float | None = None, resync: bool = False) -> dict:
        """HELLO until the device answers INFO with our session id; returns the INFO dict.

        A device whose link died mid-packet waits for the rest of that packet before it can see
        a HELLO, so re-sent HELLOs (and the first one if ``resync``) follow one packet's worth
        of zero bytes: whatever the device's parser holds completes, fails its CRC and is skipped.
        """
        hello_timeout = self.ack_timeout if hello_timeout is None else hello_timeout
        self._clear_link_state()
        sid = self._sid = next(_session_ids) & 0xFFFFFFFF
        hello = w.build_packet(w.HELLO, 0, w.pack_hello(w.MIN_VERSION, w.MAX_VERSION, sid))
        padding = bytes(self._device_max_payload() + w.OVERHEAD)
        received = 0
        for attempt in range(self.max_retries + 1):
            start = self.transport.clock()
            if attempt or resync:
                self._write(padding)
            self._write(hello)
            while self.transport.clock() - start < hello_timeout - EPS:
                data = self.transport.read(4096, hello_timeout - (self.transport.clock() - start))
                received += len(data)
                for ptype, _, _, payload in self.parser.packets(data):
                    if ptype != w.INFO:
                        continue
                    try:
                        info = w.unpack_info(payload)
                    except ValueError:
                        self.counters["bad_payloads"] += 1
                        continue
                    if info["session"] == sid:
                        self._check_info(info)
                        self.rtt = self.transport.clock() - start
                        self.info = info
                        self._info_seen += 1
                        self._clear_link_state()
                        self.payload_cap = (info["max_payload"] if self._srtt is None
                                            else min(self.payload_cap, info["max_payload"]))
                        return info
        raise LinkTimeout("%s: no INFO reply to HELLO after %d tries of %.2f s (%d bytes received, "
                          "%d valid packets, %d rejected)"
                          % (self.name, self.max_retries + 1, hello_timeout, received,
                             self.parser.packets_ok, self.parser_errors))

    def frame_done(self, frame_no: int, frame_end_packet: bytes) -> tuple[int, int]:
        """Wait for FRAME_DONE of ``frame_no`` -> (device_crc, status); re-sends FRAME_END if lost."""
        self._wait_for(lambda: frame_no in self._frame_done, "FRAME_DONE for frame %d" % frame_no,
                       resend=frame_end_packet)
        result = self._frame_done.pop(frame_no)
        self._frame_done.clear()  # re-sent answers to earlier frames
        return result

    def ping(self, token: int) -> tuple[float, int]:
        """PING -> (round-trip seconds of the answered PING on the transport clock, device ticks_ms).

        The device answers a duplicate PING with an ACK only, so a lost PONG is not recovered by
        re-sending: when a PING is acknowledged but no PONG came within the retransmission timeout
        (doubling each time), a new PING (new seq, token + k * 65536) goes out, and a PONG for any
        PING of this call answers it. LinkTimeout after (max_retries + 1) * ack_timeout without one.
        """
        self._pongs.clear()  # late answers to earlier calls
        sent: dict[int, float] = {}  # token -> clock when that PING was queued
        self._ping_tokens = sent

        def new_ping() -> None:
            tok = (token + (len(sent) << 16)) & 0xFFFFFFFF
            sent[tok] = self.transport.clock()
            self.send(w.PING, w.pack_ping(tok))

        new_ping()
        self.flush()
        start = last = self.transport.clock()
        size = w.OVERHEAD + 4  # bytes of a PING packet
        limit = self.ack_timeout * (self.max_retries + 1)
        backoff = 1
        while not (answered := [t for t in sent if t in self._pongs]):
            now = self.transport.clock()
            if now - start > limit - EPS:
                raise LinkTimeout("%s: no PONG to %d PING(s) within %.2f s"
                                  % (self.name, len(sent), limit))
            if self._queue:  # the latest PING is not acknowledged yet: go-back-N handles it
                self._service("ACK of PING seq %d" % self._queue[0].seq, until=start + limit)
                continue
            wait = min(self.ack_timeout, self._rto_for(size) * backoff)
            if now - last > wait - EPS:
                self.counters["timeouts"] += 1
                new_ping()
                last = self.transport.clock()
                backoff *= 2
                continue
            self.poll(min(wait - (now - last), limit - (now - start)))
        tok = max(answered, key=sent.__getitem__)  # the latest answered PING: its own round trip
        rtt = self.transport.clock() - sent[tok]
        ticks = self._pongs[tok]
        self._pongs.clear()
        self._ping_tokens = {}
        return rtt, ticks

    def control(self, ptype: int, value: int) -> None:
        """BACKLIGHT / SLEEP (u8 payload), delivered reliably."""
        self.send(ptype, w.pack_u8(value))
        self.flush()

    def rotate(self, rotation: int) -> dict:
        """ROTATION: wait for the device's INFO with the new size; returns it."""
        seen = self._info_seen
        self.send(w.ROTATION, w.pack_u8(rotation))
        self._wait_for(lambda: self._info_seen > seen, "INFO after ROTATION")
        return self.info
