"""The device's protocol engine (docs/protocol.md): packets in, panel writes and replies out.

``Device(board, write)`` builds the panel and inputs from a board dict (firmware/boards/), then
``feed(data)`` consumes received bytes (``receive(readinto)`` reads them into the parser's
buffer itself), ``tick()`` polls inputs and re-sends unacknowledged
events, ``bytes_wanted()`` says how many bytes complete the packet in progress. Every packet's
CRC is checked (tglwire.Parser) before it can draw; RAW, RLE, DELTA and SOLID rectangles go
straight to the panel through preallocated buffers, mirrored into a shadow frame (when the board
enables it) whose CRC-32 is compared with the host's at FRAME_END (folded from band CRCs, of
which only the bands of rows drawn since the last frame are recomputed: shadowcrc.py).
"""
import gc
import sys
import time

import delta
import fastpath
import panels
import rle
import shadowcrc
import tdelta
import tglwire as w
from bus import PanelBus
from inputs import Inputs
from panel import pattern_fill

FIRMWARE_VERSION = "tinygl-fw 0.1.0"
CHUNK = 1024  # bytes of decoded pixels per SPI write for RLE and DELTA rectangles
SHADOW_RESERVE = 16 * 1024  # contiguous heap the main loop keeps beside a shadow frame
ENCODINGS = w.ENCMASK_RAW | w.ENCMASK_RLE | w.ENCMASK_SOLID | w.ENCMASK_DELTA
# HDELTA (encoding 5) only where the board says "hdelta": True: its decoders and 256-entry code table
# cost heap that a Pico with its 115 KB shadow frame does not have, and it decodes slower than DELTA
OUT_SIZE = w.OVERHEAD + w.UPSTREAM_MAX_PAYLOAD  # upstream packets are built here


def heap_block_free(n):
    """True if n contiguous heap bytes can be allocated now (tried, then collected again)."""
    gc.collect()
    try:
        spare = bytearray(n)
    except MemoryError:
        return False
    del spare
    gc.collect()
    return True


def make_panel(panel_cfg, bus):
    """The driver object for a board's "panel" entry."""
    name = panel_cfg["driver"]
    if name == "st7789":
        from st7789 import ST7789 as cls
    elif name == "ili9341":
        from ili9341 import ILI9341 as cls
    elif name == "st7735":
        from st7735 import ST7735 as cls
    else:
        raise ValueError("unknown panel driver %r" % (name,))
    return cls(bus, panel_cfg["width"], panel_cfg["height"], panel_cfg.get("rotation", 0),
               panel_cfg.get("variant"))


class Device:
    """Protocol v1/v2 device end. ``write(data)`` sends bytes upstream (data is a fresh bytes object)."""

    def __init__(self, board, write, bus=None):
        self.board = board
        self._write = write
        pcfg = board["panel"]
        # the shadow first, while the heap's largest free block is whole (see _alloc_shadow)
        self.shadow = self._alloc_shadow(pcfg) if board.get("shadow_framebuffer") else None
        self.bus = bus if bus is not None else PanelBus.from_config(pcfg)
        self.panel = make_panel(pcfg, self.bus)
        self._hd = None
        if board.get("hdelta"):
            import hdelta
            self._hd = hdelta
        if sys.implementation.name == "micropython":   # heap a Pico needs: the other panels' tables,
            panels.keep_only(self.panel.variant)       # the decoders' self-tests and unused loops
            for m in (rle, delta, tdelta, shadowcrc, self._hd):
                if m is not None:
                    fastpath.release(m)
        self.max_payload = board.get("max_payload", w.DEFAULT_MAX_PAYLOAD)
        self.window = board.get("window", w.DEFAULT_WINDOW)
        self.parser = w.Parser(self.max_payload, board.get("rx_buffer", w.DEFAULT_RX_BUFFER))
        self._out = bytearray(OUT_SIZE)
        self._out_mv = memoryview(self._out)
        self._chunk = bytearray(CHUNK)
        self._chunk_mv = memoryview(self._chunk)
        self._rle = rle.new_state()
        self._delta = delta.new_state()
        self._tdelta = tdelta.new_state()
        self._ttable = tdelta.new_table()
        if self._hd is not None:
            self._hdelta = self._hd.new_state()
            self._htable = self._hd.new_table()
        self.panel.init()
        self.backlight = 255
        self.bus.set_backlight(self.backlight)
        self.inputs = Inputs(board, self.panel)
        if self.shadow is not None:
            self._crc = shadowcrc.BandCrc(max(pcfg["width"], pcfg["height"]))
            if heap_block_free(SHADOW_RESERVE):
                self._crc.reset(self.shadow, self.panel.width * 2, self.panel.height)
            else:  # the main loop needs the 16 KB more than the frame checks
                self.shadow = self._crc = None
        self._sh = memoryview(self.shadow) if self.shadow is not None else None
        self.handshaken = False
        self.session = 0
        self.version = w.MIN_VERSION  # until a HELLO negotiates more: v1 hosts must understand BOOT
        self.expected = 0
        self._nak_for = -1  # expected value the last rate-limited NAK was sent for
        self._errors_seen = 0
        self._last_done = None  # the last FRAME_DONE packet, re-sent for a duplicate FRAME_END
        self.up_seq = 0
        self.pending = []  # unacknowledged events: [seq, last_sent_ms, packet bytes]
        self.events_dropped = 0
        self.loop_errors = 0  # exceptions main.py's loop survived
        self.frames = 0
        self.send_info(w.INFO_BOOT)

    @staticmethod
    def _alloc_shadow(pcfg):
        """The shadow frame, allocated before every other buffer if the heap then still has
        SHADOW_RESERVE contiguous bytes (which the other buffers fit in); else None (frames go
        "unchecked"). Allocated after them, it lost its block on a flashed Pico: the buffers split
        the heap's largest free block (measured in bench/README.md's Pico section)."""
        gc.collect()
        try:
            shadow = bytearray(pcfg["width"] * pcfg["height"] * 2)  # any rotation: same size
        except MemoryError:
            return None
        return shadow if heap_block_free(SHADOW_RESERVE) else None

    # ---- upstream ------------------------------------------------------------------------
    def _send(self, ptype, n, seq=0):
        """Frame the n payload bytes already at self._out[10:] and send them."""
        total = w.finish_packet(self._out, ptype, seq, n)
        pkt = bytes(self._out_mv[:total])
        self._write(pkt)
        return pkt

    def _send_u16_u8(self, ptype, a, b):
        o = self._out
        o[10] = a & 0xFF
        o[11] = (a >> 8) & 0xFF
        o[12] = b
        self._send(ptype, 3)

    def send_info(self, flags=0, session=None):
        flags |= w.INFO_CHECKS_CRC if self.shadow is not None else 0
        p = self.panel
        payload = w.pack_info(flags, p.width, p.height, p.rotation, len(self.parser.buf),
                              self.max_payload, self.window,
                              self.encodings(), self.inputs.mask,
                              self.session if session is None else session, FIRMWARE_VERSION,
                              self.board.get("name", ""), p.controller, self.version,
                              versions=(w.MIN_VERSION, w.MAX_VERSION))
        self._out[10:10 + len(payload)] = payload
        self._send(w.INFO, len(payload))

    def encodings(self):
        """The RECT encodings this device announces (INFO's mask): TDELTA needs the shadow frame."""
        return (ENCODINGS | (w.ENCMASK_TDELTA if self.shadow is not None else 0)
                | (w.ENCMASK_HDELTA if self._hd is not None else 0))

    def _ack(self):
        self._send_u16_u8(w.ACK, self.expected, self.window)

    def _nak(self, reason):
        if self._nak_for == self.expected:
            return  # once per expected value: no NAK storms
        self._nak_for = self.expected
        self._send_u16_u8(w.NAK, self.expected, reason)

    def _error(self, code, seq, text):
        payload = w.pack_error(code, seq, text)
        self._out[10:10 + len(payload)] = payload
        self._send(w.ERROR, len(payload))

    # ---- input events ----------------------------------------------------------------------
    def _event(self, kind, t, a, b, c):
        if not self.handshaken:
            return
        if len(self.pending) >= w.EVENT_QUEUE_LEN:
            self.events_dropped += 1
            return
        if kind <= w.EV_TOUCH_UP:
            payload = w.pack_event(kind, t, a, b, c)
        elif kind == w.EV_JOYSTICK:
            payload = w.pack_event(kind, t, a, b)
        else:
            payload = w.pack_event(kind, t, a)
        seq = self.up_seq
        self.up_seq = (seq + 1) & 0xFFFF
        self.pending.append([seq, time.ticks_ms(), w.build_packet(w.EVENT, seq, payload)])
        self._write(self.pending[-1][2])

    def tick(self):
        """Poll the inputs; re-send events the host has not acknowledged for EVENT_RESEND_MS."""
        now = time.ticks_ms()
        self.inputs.poll(now, self._event)
        for ev in self.pending:
            if time.ticks_diff(now, ev[1]) >= w.EVENT_RESEND_MS:
                ev[1] = now
                self._write(ev[2])

    def _up_ack(self, p):
        if len(p) < 2:
            return
        n = p[0] | (p[1] << 8)
        keep = [ev for ev in self.pending if w.seq_diff(ev[0], n) >= 0]
        if len(keep) != len(self.pending):
            self.pending = keep

    # ---- receiving ------------------------------------------------------------------------
    def bytes_wanted(self):
        """Bytes that complete the header or packet now in progress (>= 1): a blocking read of
        exactly this many never waits for data the host has not sent."""
        ps = self.parser
        have = ps.buffered()
        if have < w.HEADER_SIZE:
            return w.HEADER_SIZE - have
        n = w.check_header(ps.buf, ps._start)
        if n < 0 or n > self.max_payload:
            return 1
        want = n + w.OVERHEAD - have
        return want if want > 0 else 1

    def feed(self, data):
        """Consume received bytes; handles every complete packet in them."""
        mv = memoryview(data)
        total = len(mv)
        off = 0
        ps = self.parser
        while True:
            if off < total:
                off += ps.feed(mv[off:])
            got = self._handle_buffered()
            if off >= total:
                return
            if not got and ps.buffered() >= len(ps.buf):
                ps.reset()  # cannot happen with a sane buffer size: never spin on a full buffer

    def receive(self, readinto):
        """Read with ``readinto(memoryview)`` (bytes read) into ``to_fill()`` and handle what the
        bytes complete: ``feed`` without a bytes object per read. Returns the bytes read."""
        n = readinto(self.to_fill())
        if n:
            self.received(n)
        return n

    def to_fill(self):
        """A view of the parser's buffer for exactly the bytes that complete the header or
        packet in progress (``bytes_wanted``): read into it, then call ``received``."""
        space = self.parser.space()
        want = self.bytes_wanted()
        return space[:want] if want < len(space) else space

    def received(self, n):
        """Handle the n bytes just read into ``to_fill()``."""
        ps = self.parser
        ps.commit(n)
        if not self._handle_buffered() and ps.buffered() >= len(ps.buf):
            ps.reset()  # as in feed

    def _handle_buffered(self):
        """Handle every complete packet the parser holds (NAK once for new corruption); True if any."""
        ps = self.parser
        got = False
        while True:
            pkt = ps.next_packet()
            if pkt is None:
                break
            got = True
            self._handle(pkt[0], pkt[1], pkt[2], pkt[3])
        errs = ps.errors()
        if errs != self._errors_seen:
            self._errors_seen = errs
            if self.handshaken:
                self._nak(w.NAK_CORRUPT)
        return got

    def _handle(self, ptype, flags, seq, p):
        if ptype == w.HELLO:
            self._hello(p)
            return
        if ptype == w.UP_ACK:
            self._up_ack(p)
            return
        if ptype >= 0x80:
            return  # a device->host type echoed back: not for us
        if not self.handshaken:
            self._send_u16_u8(w.NAK, 0, w.NAK_NOT_HANDSHAKEN)
            return
        d = w.seq_diff(seq, self.expected)
        if d == 0:
            try:
                self._process(ptype, seq, p)
            except Exception as e:  # a firmware bug or MemoryError: report it, keep the link alive
                self._error(w.ERR_BAD_PAYLOAD, seq, "firmware %s: %s" % (type(e).__name__, e))
            self.expected = (self.expected + 1) & 0xFFFF
            self._nak_for = -1
            self._ack()
        elif d < 0:
            if ptype == w.FRAME_END and self._last_done is not None:
                self._write(self._last_done)
            self._ack()
        else:
            self._nak(w.NAK_OUT_OF_ORDER)

    def _hello(self, p):
        if len(p) < 8:
            return
        session = p[4] | (p[5] << 8) | (p[6] << 16) | (p[7] << 24)
        version = w.negotiate(p[0] | (p[1] << 8), p[2] | (p[3] << 8))
        if not version:  # refuse: our range in the answer, the running session (if any) untouched
            self.send_info(w.INFO_REFUSED, session)
            return
        self.version = version
        self.session = session
        self.handshaken = True
        self.expected = 0
        self._nak_for = -1
        self._last_done = None
        self.up_seq = 0
        self.pending = []
        self.send_info(0)

    def _process(self, ptype, seq, p):
        n = len(p)
        if ptype == w.RECT:
            self._rect(seq, p, n)
        elif ptype == w.RECTS and self.version >= 2:
            self._rects(seq, p, n)
        elif ptype == w.FRAME_END:
            if n < 8:
                self._error(w.ERR_BAD_PAYLOAD, seq, "FRAME_END payload too short")
                return
            frame_no, crc = w.unpack_frame_end(p)
            self._frame_end(frame_no, crc)
        elif ptype == w.PING:
            if n < 4:
                self._error(w.ERR_BAD_PAYLOAD, seq, "PING payload too short")
                return
            o = self._out
            o[10:14] = p[0:4]
            t = time.ticks_ms()
            for i in range(4):
                o[14 + i] = (t >> (8 * i)) & 0xFF
            self._send(w.PONG, 8)
        elif n < 1 and ptype in (w.BACKLIGHT, w.ROTATION, w.SLEEP):
            self._error(w.ERR_BAD_PAYLOAD, seq, "payload too short")
        elif ptype == w.BACKLIGHT:
            self.backlight = p[0]
            if not self.panel.asleep:
                self.bus.set_backlight(p[0])
        elif ptype == w.ROTATION:
            if p[0] > 3:
                self._error(w.ERR_BAD_VALUE, seq, "rotation %d not in 0..3" % p[0])
                return
            self._rotate(p[0])
        elif ptype == w.SLEEP:
            if p[0]:
                self.panel.sleep()
            else:
                self.panel.wake(self.backlight)
        else:
            self._error(w.ERR_UNKNOWN_TYPE, seq, "unknown packet type 0x%02x" % ptype)

    def _rotate(self, r):
        panel = self.panel
        panel.set_rotation(r)
        panel.fill(0, 0, panel.width, panel.height, 0)
        if self.shadow is not None:
            pattern_fill(self.shadow, 0)
            self._crc.reset(self.shadow, panel.width * 2, panel.height)
        self.send_info(0)

    def _frame_end(self, frame_no, crc):
        if self.shadow is not None and not self.panel.asleep:  # "match" means the glass shows it
            dev = self._crc.frame()
            status = w.DONE_MATCH if dev == crc else w.DONE_MISMATCH
        else:
            dev = 0
            status = w.DONE_UNCHECKED
        o = self._out
        for i in range(4):
            o[10 + i] = (frame_no >> (8 * i)) & 0xFF
            o[14 + i] = (dev >> (8 * i)) & 0xFF
        o[18] = status
        self._last_done = self._send(w.FRAME_DONE, 9)
        self.frames += 1

    # ---- rectangles -----------------------------------------------------------------------
    def _rect(self, seq, p, n):
        if n < w.RECT_HEADER_SIZE:
            self._error(w.ERR_BAD_PAYLOAD, seq, "RECT payload too short")
            return
        self._draw(seq, p[0] | (p[1] << 8), p[2] | (p[3] << 8), p[4] | (p[5] << 8), p[6] | (p[7] << 8),
                   p[8], p, w.RECT_HEADER_SIZE, n)

    def _rects(self, seq, p, n):
        """v2 RECTS: each rectangle in order; the first bad one is reported and ends the packet."""
        try:
            for x, y, rw, rh, enc, d0, end in w.rects_entries(p):
                if not self._draw(seq, x, y, rw, rh, enc, p, d0, end):
                    return
        except ValueError as e:
            self._error(w.ERR_BAD_PAYLOAD, seq, str(e))

    def _draw(self, seq, x, y, rw, rh, enc, p, d0, n):
        """One rectangle whose pixel data is p[d0:n]; False (after an ERROR) if it is bad."""
        panel = self.panel
        if rw == 0 or rh == 0 or x + rw > panel.width or y + rh > panel.height:
            self._error(w.ERR_RECT_BOUNDS, seq, "rect %d,%d %dx%d outside %dx%d"
                        % (x, y, rw, rh, panel.width, panel.height))
            return False
        if self._sh is not None:
            self._crc.touch(y, rh)
        if enc == w.ENC_RAW:
            if n - d0 != rw * rh * 2:
                self._error(w.ERR_BAD_PAYLOAD, seq, "RAW data %d bytes, want %d" % (n - d0, rw * rh * 2))
                return False
            data = p[d0:n]
            panel.blit(x, y, rw, rh, data)
            if self._sh is not None:
                self._shadow_start(x, y, rw)
                self._shadow_put(data, n - d0)
        elif enc == w.ENC_RLE:
            if rle.count(p, d0, n) != rw * rh:
                self._error(w.ERR_RLE, seq, "RLE does not decode to %dx%d pixels" % (rw, rh))
                return False
            rle.start(self._rle, d0, n)
            self._stream(x, y, rw, rh, p, rle.expand, self._rle)
        elif enc == w.ENC_DELTA:
            if delta.count(p, d0, n) != rw * rh:
                self._error(w.ERR_RLE, seq, "DELTA does not decode to %dx%d pixels" % (rw, rh))
                return False
            delta.start(self._delta, d0, n)
            self._stream(x, y, rw, rh, p, delta.expand, self._delta)
        elif enc == w.ENC_HDELTA and self._hd is not None:
            hd = self._hd
            if not (hd.start(self._hdelta, self._htable, p, d0, n, rw * rh) and hd.check(p, self._hdelta, self._htable)):
                self._error(w.ERR_RLE, seq, "HDELTA does not decode to %dx%d pixels" % (rw, rh))
                return False
            self._stream(x, y, rw, rh, p, hd.expand, self._hdelta, self._htable)
        elif enc == w.ENC_TDELTA and self._sh is not None and self.version >= 2:
            if tdelta.count(p, d0, n) != rw * rh:
                self._error(w.ERR_RLE, seq, "TDELTA does not decode to %dx%d pixels" % (rw, rh))
                return False
            stride = self.panel.width * 2
            tdelta.start(self._tdelta, self._ttable, p, d0, n, y * stride + 2 * x, rw, rh, stride)
            self._stream(x, y, rw, rh, p, tdelta.expand, self._tdelta, self._ttable, self._sh)  # writes the shadow
        elif enc == w.ENC_SOLID:
            if n - d0 < 2:
                self._error(w.ERR_BAD_PAYLOAD, seq, "SOLID needs a 2-byte colour")
                return False
            colour = (p[d0] << 8) | p[d0 + 1]
            panel.fill(x, y, rw, rh, colour)
            if self._sh is not None:
                self._shadow_fill(x, y, rw, rh, colour)
        else:
            self._error(w.ERR_ENCODING, seq, "unknown encoding %d" % enc)
            return False
        return True

    def _stream(self, x, y, rw, rh, p, expand, st, *extra):
        """Decode a validated RLE/DELTA/HDELTA/TDELTA stream chunk by chunk into the panel window
        (and shadow); ``extra``: HDELTA's table, or TDELTA's table and the shadow, which TDELTA's
        expand itself updates pixel by pixel (nothing to copy)."""
        panel = self.panel
        panel.set_window(x, y, rw, rh)
        chunk = self._chunk_mv
        copy = self._sh is not None and len(extra) < 2
        if copy:
            self._shadow_start(x, y, rw)
        while True:
            k = expand(p, chunk, st, *extra)
            if not k:
                break
            part = chunk if k == CHUNK else chunk[:k]
            panel.write(part)
            if copy:
                self._shadow_put(part, k)

    def _shadow_start(self, x, y, rw):
        """Point the shadow cursor at the rectangle's first row."""
        self._sh_row = (y * self.panel.width + x) * 2
        self._sh_col = 0
        self._sh_wb = rw * 2

    def _shadow_put(self, src, n):
        """Copy the n bytes of src (the rectangle's row-major pixel stream) into the shadow rows.

        Each copy goes into a view of exactly its target (``sh[o:o + k][:] = ...``): MicroPython's
        slice store into a buffer also memmoves everything after the slice onto itself, which for
        a row near the top of the 115 KB shadow cost about 1.3 ms on the Pico (measured on the
        emulated RP2040), 600 ms per cube frame; into an exact view that tail is empty."""
        sh = self._sh
        stride = self.panel.width * 2
        if self._sh_wb == stride:  # full-width rows are one contiguous run of the shadow
            o = self._sh_row + self._sh_col
            sh[o:o + n][:] = src
            self._sh_row += (self._sh_col + n) // stride * stride
            self._sh_col = (self._sh_col + n) % stride
            return
        i = 0
        while i < n:
            k = self._sh_wb - self._sh_col
            if k > n - i:
                k = n - i
            o = self._sh_row + self._sh_col
            sh[o:o + k][:] = src[i:i + k]
            i += k
            self._sh_col += k
            if self._sh_col == self._sh_wb:
                self._sh_col = 0
                self._sh_row += stride

    def _shadow_fill(self, x, y, rw, rh, colour):
        sh = self._sh
        stride = self.panel.width * 2
        o = (y * self.panel.width + x) * 2
        wb = rw * 2
        pattern_fill(sh[o:o + wb], colour)
        row = sh[o:o + wb]
        for r in range(1, rh):
            q = o + r * stride
            sh[q:q + wb][:] = row  # into an exact view: see _shadow_put
