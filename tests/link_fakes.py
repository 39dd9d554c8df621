"""Scripted stand-ins for the link tests: a protocol-v1 device model and a lossy in-memory link.

Written from docs/protocol.md independently of firmware/ and hostsim/, so the host side can be
tested (and its faults scripted exactly) on its own.
"""
import zlib

import numpy as np

from tinygl.firmware import tglwire as w
from tinygl.link import codec


class FakeDevice:
    """The device rules of docs/protocol.md over a numpy panel."""

    def __init__(self, width=48, height=32, max_payload=256, window=4, rx=8192, encodings=7,
                 version=1, checks_crc=True):
        self.width, self.height = width, height
        self.panel = np.zeros((height, width), np.uint16)
        self.max_payload, self.window, self.rx, self.encodings = max_payload, window, rx, encodings
        self.version, self.checks_crc = version, checks_crc
        self.parser = w.Parser(max_payload)
        self.outbox = []          # packets to the host
        self.handshaken = False
        self.expected = 0
        self.nak_for = None
        self.last_done = None
        self.processed = []       # (ptype, seq) drawn/acted on, in order
        self.seen_seqs = []       # every sequenced seq that arrived intact
        self.up_seq = 0
        self.unacked_events = []  # (seq, payload)
        self.rotation = 0
        self.corrupt_panel_once = False  # simulate a wrong pixel before the next FRAME_END
        self.corrupt_panel_always = False
        self.ticks = 0
        self.errors = []

    def send(self, ptype, payload, seq=0, flags=0):
        self.outbox.append(w.build_packet(ptype, seq, payload, flags))

    def info(self, flags, session):
        f = flags | (w.INFO_CHECKS_CRC if self.checks_crc else 0)
        self.send(w.INFO, w.pack_info(f, self.width, self.height, self.rotation, self.rx, self.max_payload,
                                      self.window, self.encodings, 7, session, "fake 1", "fake-board",
                                      "fake-panel", version=self.version))

    def boot(self):
        """Power-on: forget everything, announce with BOOT."""
        self.handshaken = False
        self.expected = 0
        self.parser.reset()
        self.panel[:] = 0
        self.info(w.INFO_BOOT, 0)

    def event(self, kind, *fields):
        payload = w.pack_event(kind, self.ticks, *fields)
        self.unacked_events.append((self.up_seq, payload))
        self.send(w.EVENT, payload, seq=self.up_seq)
        self.up_seq = (self.up_seq + 1) & 0xFFFF

    def resend_events(self):
        for seq, payload in self.unacked_events:
            self.send(w.EVENT, payload, seq=seq)

    def feed(self, data):
        before = self.parser.crc_errors + self.parser.header_errors
        for ptype, flags, seq, payload in self.parser.packets(data):
            self.handle(ptype, seq, bytes(payload))
        if self.parser.crc_errors + self.parser.header_errors > before and self.handshaken:
            self.nak(w.NAK_CORRUPT)

    def nak(self, reason):
        if self.nak_for != self.expected:
            self.nak_for = self.expected
            self.send(w.NAK, w.pack_nak(self.expected, reason))

    def handle(self, ptype, seq, payload):
        if ptype == w.HELLO:
            _, _, self.session = w.unpack_hello(payload)
            self.handshaken, self.expected, self.nak_for = True, 0, None
            self.info(0, self.session)
            return
        if ptype == w.UP_ACK:
            n = w.unpack_up_ack(payload)
            self.unacked_events = [(s, p) for s, p in self.unacked_events if w.seq_diff(s, n) >= 0]
            return
        if not self.handshaken:
            self.send(w.NAK, w.pack_nak(0, w.NAK_NOT_HANDSHAKEN))
            return
        self.seen_seqs.append(seq)
        d = w.seq_diff(seq, self.expected)
        if d < 0:
            self.send(w.ACK, w.pack_ack(self.expected, self.window))
            if ptype == w.FRAME_END and self.last_done is not None:
                self.outbox.append(self.last_done)
            return
        if d > 0:
            self.nak(w.NAK_OUT_OF_ORDER)
            return
        self.expected = (self.expected + 1) & 0xFFFF
        self.nak_for = None
        self.processed.append((ptype, seq))
        self.process(ptype, seq, payload)
        self.send(w.ACK, w.pack_ack(self.expected, self.window))
        if ptype == w.FRAME_END:
            self.outbox.append(self.last_done)

    def process(self, ptype, seq, payload):
        if ptype == w.RECT:
            x, y, rw, rh, enc = w.unpack_rect_header(payload)
            if x + rw > self.width or y + rh > self.height:
                self.send(w.ERROR, w.pack_error(w.ERR_RECT_BOUNDS, seq, "rect out of bounds"))
                return
            try:
                self.panel[y:y + rh, x:x + rw] = codec.decode(enc, payload[9:], rw, rh)
            except ValueError as e:
                self.send(w.ERROR, w.pack_error(w.ERR_RLE, seq, str(e)))
        elif ptype == w.FRAME_END:
            frame_no, crc = w.unpack_frame_end(payload)
            if self.corrupt_panel_once or self.corrupt_panel_always:
                self.panel[0, 0] ^= 1
                self.corrupt_panel_once = False
            mine = zlib.crc32(self.panel.astype(">u2").tobytes())
            status = (w.DONE_MATCH if mine == crc else w.DONE_MISMATCH) if self.checks_crc else w.DONE_UNCHECKED
            self.last_done = w.build_packet(w.FRAME_DONE, 0, w.pack_frame_done(frame_no, mine, status))
        elif ptype == w.PING:
            self.send(w.PONG, w.pack_pong(w.unpack_ping(payload), self.ticks))
        elif ptype == w.ROTATION:
            r = w.unpack_u8(payload)
            if (r - self.rotation) % 2:
                self.width, self.height = self.height, self.width
                self.panel = np.zeros((self.height, self.width), np.uint16)
            self.rotation = r
            self.info(0, self.session)


class FakeLink:
    """Host-end Transport over a FakeDevice, with a simulated clock and scripted faults.

    Host writes are delivered to the device when the host next reads (so the host really has
    several packets in flight). Faults are keyed by the index of the host write (one packet per
    write) or of the device packet: ``drop_down``/``corrupt_down``/``dup_down`` and
    ``drop_up``/``corrupt_up`` are sets of indices; ``silent_after`` makes the device deaf and
    mute from that host write on.
    """

    def __init__(self, device, boot=False, latency=0.001):
        self.device = device
        self.t = 0.0
        self.latency = latency
        self.pending = []
        self.inbox = bytearray()
        self.n_down = 0
        self.n_up = 0
        self.drop_down, self.corrupt_down, self.dup_down = set(), set(), set()
        self.drop_up, self.corrupt_up = set(), set()
        self.silent_after = None
        self.on_write = None  # hook(index, data) called before delivery
        self.written = []
        self.closed = False
        if boot:
            device.boot()

    def write(self, data):
        i = self.n_down
        self.n_down += 1
        self.written.append(bytes(data))
        if self.on_write:
            self.on_write(i, data)
        if self.silent_after is not None and i >= self.silent_after:
            return
        if i in self.drop_down:
            return
        if i in self.corrupt_down:
            data = bytearray(data)
            data[len(data) // 2] ^= 0x10
        self.pending.append(bytes(data))
        if i in self.dup_down:
            self.pending.append(bytes(data))

    def _deliver(self):
        for data in self.pending:
            self.device.feed(data)
        self.pending = []
        for pkt in self.device.outbox:
            j = self.n_up
            self.n_up += 1
            if j in self.drop_up:
                continue
            if j in self.corrupt_up:
                pkt = bytearray(pkt)
                pkt[-1] ^= 0x01
            self.inbox += pkt
        self.device.outbox = []

    def read(self, max_bytes, timeout):
        self._deliver()
        if not self.inbox:
            self.t += timeout
            self.device.ticks = int(self.t * 1000)
            return b""
        self.t += self.latency
        out = bytes(self.inbox[:max_bytes])
        del self.inbox[:max_bytes]
        return out

    def clock(self):
        return self.t

    def close(self):
        self.closed = True


class FakeServer:
    """Serves a FakeDevice on 127.0.0.1 (socket:// URL) from a thread; ``drop_client()`` unplugs it."""

    def __init__(self, device):
        import socket
        import threading
        self.device = device
        self.sock = socket.socket()
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(1)
        self.sock.settimeout(0.05)
        self.url = "socket://127.0.0.1:%d" % self.sock.getsockname()[1]
        self.conn = None
        self.connections = 0
        self.received = 0
        self.unplug_at = None   # after this many received bytes: power-cycle the device, drop the client
        self.lock = threading.Lock()
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        import socket
        while not self.stop.is_set():
            if self.conn is None:
                try:
                    conn, _ = self.sock.accept()
                except (socket.timeout, OSError):
                    continue
                conn.settimeout(0.02)
                with self.lock:
                    self.conn = conn
                    self.connections += 1
                continue
            conn = self.conn
            try:
                data = conn.recv(65536)
            except socket.timeout:
                continue
            except OSError:
                data = b""
            with self.lock:
                if self.conn is not conn:
                    continue
                if not data:
                    conn.close()
                    self.conn = None
                    continue
                self.received += len(data)
                if self.unplug_at is not None and self.received >= self.unplug_at:
                    self.unplug_at = None
                    self.device.boot()
                    self.device.outbox = []
                    conn.close()
                    self.conn = None
                    continue
                self.device.feed(data)
                out = b"".join(self.device.outbox)
                self.device.outbox = []
                try:
                    self.conn.sendall(out)
                except OSError:
                    pass

    def drop_client(self):
        import socket
        with self.lock:
            if self.conn is not None:
                self.conn.shutdown(socket.SHUT_RDWR)
                self.conn.close()
                self.conn = None

    def close(self):
        self.stop.set()
        self.thread.join(2)
        self.drop_client()
        self.sock.close()
