"""Fuzz targets (seeded random, deterministic per seed): each ``run(seed, budget_s)`` feeds hostile
input to one part of tinygl for about ``budget_s`` seconds and returns
``{"target", "inputs", "findings"}``, a finding being a short text naming the input's seed.

- ``host_session``: a hostile device (random, mutated and forged packets) against the host's
  LinkDisplay; only LinkError may come out, bookkeeping stays bounded, events stay in range.
- ``firmware``: a hostile host (mutated HELLO/RECT/RECTS/FRAME_END/control streams, every
  encoding including TDELTA over the device's shadow and HDELTA) against firmware/device.py; nothing escapes feed(), no internal exception is reported, no panel window
  leaves the controller's frame memory.
- ``touch``: XPT2046, FT6x36 and CST816S drivers reading noise and out-of-range registers;
  every touch event is inside the panel, in a DOWN/MOVE/UP order.
- ``webgl``: random call sequences against the WebGL error model of the calls it knows.

tests/test_fuzz.py runs each briefly; bench/fuzz.py runs them long and prints the findings.
"""
from __future__ import annotations

import random
import time

import numpy as np

from firmware_fakes import Board, Firmware
from tinygl.firmware import tglwire as w


MIN_INPUTS = 5  # tried whatever the clock says: a first input that compiles kernels on a cold cache can outlast the budget


def _deadline(budget_s: float) -> float:
    return time.monotonic() + budget_s


def _going(end: float, n: int) -> bool:
    """Whether a target tries another input: for its first MIN_INPUTS inputs, then while its budget lasts."""
    return n < MIN_INPUTS or time.monotonic() < end


# ---- host session vs a hostile device ----------------------------------------------------------
def _device_packet(rng: random.Random, sid: int, size: tuple[int, int]) -> bytes:
    """One packet a hostile or broken device might send: valid, forged or damaged."""
    kind = rng.randrange(9)
    seq = rng.randrange(65536) if rng.random() < 0.3 else rng.randrange(8)
    if kind == 0:
        p = w.pack_ack(rng.randrange(65536) if rng.random() < 0.5 else seq, rng.randrange(256))
        t = w.ACK
    elif kind == 1:
        p, t = w.pack_nak(rng.randrange(65536), rng.choice((1, 2, 3, rng.randrange(256)))), w.NAK
    elif kind == 2:
        p, t = w.pack_frame_done(rng.randrange(8), rng.getrandbits(32), rng.randrange(4)), w.FRAME_DONE
    elif kind == 3:
        p, t = w.pack_pong(rng.getrandbits(32), rng.getrandbits(32)), w.PONG
    elif kind == 4:
        ev = rng.choice((w.EV_TOUCH_DOWN, w.EV_TOUCH_MOVE, w.EV_TOUCH_UP, w.EV_JOYSTICK, w.EV_BUTTON_DOWN))
        fields = ((rng.randrange(-32768, 32768), rng.randrange(-32768, 32768), rng.randrange(65536))
                  if ev <= w.EV_TOUCH_UP else (rng.randrange(-32768, 32768), rng.randrange(-32768, 32768))
                  if ev == w.EV_JOYSTICK else (rng.randrange(256),))
        p, t = w.pack_event(ev, rng.getrandbits(32), *fields), w.EVENT
    elif kind == 5:
        wd, ht = size if rng.random() < 0.5 else (rng.randrange(65536), rng.randrange(65536))
        flags = rng.choice((0, 0, w.INFO_BOOT, rng.randrange(256)))
        p = w.pack_info(flags, wd, ht, rng.randrange(5), rng.getrandbits(32), rng.randrange(65536),
                        rng.randrange(256), rng.randrange(256), rng.randrange(8),
                        sid if rng.random() < 0.7 else rng.getrandbits(32), "f", "b", "p",
                        version=rng.choice((1, 2, 2, rng.randrange(256))))
        t = w.INFO
    elif kind == 6:
        p, t = w.pack_error(rng.randrange(256), seq, "x" * rng.randrange(40)), w.ERROR
    elif kind == 7:
        p, t = bytes(rng.getrandbits(8) for _ in range(rng.randrange(40))), rng.randrange(256)
    else:
        return bytes(rng.getrandbits(8) for _ in range(rng.randrange(1, 80)))
    pkt = bytearray(w.build_packet(t, seq, p))
    if rng.random() < 0.1:
        pkt[rng.randrange(len(pkt))] ^= 1 << rng.randrange(8)
    return bytes(pkt)


class HostileDevice:
    """A transport whose device answers HELLO properly (so sessions start) and then, mixed with
    the ACKs a device would send, says anything at all."""

    def __init__(self, rng: random.Random, size=(48, 32)) -> None:
        self.rng, self.size = rng, size
        self.t = 0.0
        self.sid = 0
        self.expected = 0
        self.inbox = bytearray()
        self.parser = w.Parser(w.DEFAULT_MAX_PAYLOAD)

    def write(self, data: bytes) -> None:
        for ptype, _, seq, payload in self.parser.packets(data):
            if ptype == w.HELLO:
                self.sid = w.unpack_hello(payload)[2]
                self.expected = 0
                self.inbox += w.build_packet(w.INFO, 0, w.pack_info(0, *self.size, 0, 8192, 256, 4, 7, 7,
                                                                     self.sid, "f", "b", "p"))
            elif ptype in w.SEQUENCED_TYPES and self.rng.random() < 0.8:
                if seq == self.expected:
                    self.expected = (seq + 1) & 0xFFFF
                self.inbox += w.build_packet(w.ACK, 0, w.pack_ack(self.expected, 4))
                if ptype == w.FRAME_END and self.rng.random() < 0.7:
                    frame_no, crc = w.unpack_frame_end(payload)
                    self.inbox += w.build_packet(w.FRAME_DONE, 0, w.pack_frame_done(frame_no, crc, 0))

    def read(self, max_bytes: int, timeout: float) -> bytes:
        self.t += 0.001
        if self.rng.random() < 0.6:
            self.inbox += _device_packet(self.rng, self.sid, self.size)
        out = bytes(self.inbox[:max_bytes])
        del self.inbox[:max_bytes]
        if not out:
            self.t += timeout
        return out

    def clock(self) -> float:
        return self.t

    def close(self) -> None:
        pass


def host_session(seed: int, budget_s: float) -> dict:
    from tinygl.display.base import LinkDisplay
    from tinygl.link.errors import LinkError
    from tinygl.link.encoder import Encoder
    from tinygl.link.session import info_problem

    for version in (1, 2):   # the encoder's numba kernels loaded before the clock starts
        warm = Encoder(48, 32, 256, 7, version=version)
        for k in range(2):
            warm.encode(np.full((32, 48), k, np.uint16))
    end, n, findings = _deadline(budget_s), 0, []
    while _going(end, n):
        case = seed * 100_003 + n
        rng = random.Random(case)
        n += 1
        try:
            dev = HostileDevice(rng)
            disp = LinkDisplay(dev, "hostile", ack_timeout=0.05, max_retries=2)
            fb = np.zeros((disp.height, disp.width), np.uint16)
            for k in range(4):
                fb[k % disp.height, :] = rng.randrange(65536)
                try:
                    disp.show(fb)
                    list(disp.events())
                except LinkError:
                    pass
                s = disp.session
                if len(s._frame_done) > 1 or len(s._pongs) > len(s._ping_tokens) or len(s.events) > 1024:
                    findings.append("case %d: unbounded bookkeeping" % case)
                if s.info is not None and info_problem(s.info):
                    findings.append("case %d: accepted INFO %s" % (case, info_problem(s.info)))
                for e in s.events:
                    if e.x is not None and e.kind.name.startswith("TOUCH") and not (
                            0 <= e.x < s.info["width"] and 0 <= e.y < s.info["height"]):
                        findings.append("case %d: touch event outside the panel %r" % (case, e))
        except LinkError:
            pass
        except Exception as e:  # anything else is a finding
            findings.append("case %d: %s: %s" % (case, type(e).__name__, e))
    return {"target": "host_session", "inputs": n, "findings": findings}


# ---- firmware vs a hostile host ----------------------------------------------------------------
def _host_stream(rng: random.Random, width: int, height: int) -> bytes:
    """A handshake and a few sequenced packets, with out-of-range fields, garbage and damage."""
    out = bytearray(w.build_packet(w.HELLO, 0, w.pack_hello(rng.choice((1, 1, 2, rng.randrange(4))),
                                                             rng.choice((1, 2, 2, rng.randrange(65536))),
                                                             rng.getrandbits(32))))
    seq = 0
    for _ in range(rng.randrange(1, 12)):
        kind = rng.randrange(8)
        x, y = rng.choice((0, rng.randrange(width), rng.randrange(65536))), rng.choice((0, rng.randrange(height)))
        rw, rh = rng.choice((1, rng.randrange(1, 40), rng.randrange(65536))), rng.choice((1, rng.randrange(1, 20)))
        enc = rng.choice((0, 1, 2, 3, 4, 4, 5, rng.randrange(256)))
        data = bytes(rng.getrandbits(8) for _ in range(rng.randrange(0, 300)))
        if enc == 0 and rng.random() < 0.5:
            data = bytes(2 * rw * rh) if rw * rh < 3000 else data
        if enc == w.ENC_TDELTA and rng.random() < 0.6 and rw * rh < 3000:
            # a stream of the rectangle's size (the device decodes it over its shadow), or one
            # mutated / cut from it
            px = bytes(rng.getrandbits(8) for _ in range(2 * rw * rh))
            prev = bytes(rng.choice((0, 1, 0x42)) for _ in range(2 * rw * rh))
            data = bytearray(w.tdelta_encode(px, prev))
            if rng.random() < 0.3:
                data[rng.randrange(len(data))] = rng.getrandbits(8)
            data = bytes(data[:rng.choice((len(data), rng.randrange(len(data) + 1)))])
        if enc == w.ENC_HDELTA and rng.random() < 0.6 and rw * rh < 3000:
            # a stream of the rectangle's size, or one mutated / cut from it
            data = bytearray(w.hdelta_encode(bytes(rng.choice((0, 1, 0x42, rng.getrandbits(8)))
                                                   for _ in range(2 * rw * rh))))
            if rng.random() < 0.3:
                data[rng.randrange(len(data))] = rng.getrandbits(8)
            data = bytes(data[:rng.choice((len(data), rng.randrange(len(data) + 1)))])
        if kind <= 2:
            t, p = w.RECT, w.pack_rect_header(x, y, rw, rh, enc) + data
        elif kind == 3:
            entries = bytearray()
            for _ in range(rng.randrange(1, 6)):
                n = len(data) if rng.random() < 0.8 else rng.randrange(65536)
                entries += w.pack_rects_entry(x, y, rw, rh, enc, n) + data
            t, p = w.RECTS, bytes(entries[:rng.choice((len(entries), rng.randrange(len(entries) + 1)))])
        elif kind == 4:
            t, p = w.FRAME_END, w.pack_frame_end(rng.getrandbits(32), rng.getrandbits(32))
        elif kind == 5:
            t, p = rng.choice((w.ROTATION, w.BACKLIGHT, w.SLEEP)), bytes((rng.randrange(256),))[:rng.randrange(2)]
        elif kind == 6:
            t, p = w.PING, bytes(rng.getrandbits(8) for _ in range(rng.randrange(6)))
        else:
            t, p = rng.randrange(256), data[:40]
        pkt = bytearray(w.build_packet(t, seq if rng.random() < 0.9 else rng.randrange(65536), p[:2048]))
        seq += 1
        if rng.random() < 0.05:
            pkt[rng.randrange(len(pkt))] ^= 1 << rng.randrange(8)
        out += pkt
    return bytes(out)


def firmware(seed: int, budget_s: float, board_name: str = "esp32s3_st7789") -> dict:
    """Hostile host bytes against firmware/device.py; the default board decodes every encoding (TDELTA over
    its shadow frame, and HDELTA)."""
    fw = Firmware(Board(0, 0))
    board = dict(fw.module("boards").load(board_name))
    fw.board.panel_cs, fw.board.panel_dc = board["panel"]["cs"], board["panel"]["dc"]
    device_mod = fw.module("device")
    mem = max(fw.module("panels").find(board["panel"]["driver"], board["panel"]["width"],
                                       board["panel"]["height"], board["panel"].get("variant"))["memory"])
    sent: list[bytes] = []
    dev = device_mod.Device(board, sent.append)  # one device: each case starts with a HELLO
    end, n, findings = _deadline(budget_s), 0, []   # the budget is for inputs, not for building the device
    while _going(end, n):
        case = seed * 100_003 + n
        rng = random.Random(case)
        n += 1
        sent.clear()
        fw.board.traffic.clear()
        try:
            stream = _host_stream(rng, dev.panel.width, dev.panel.height)
            step = rng.choice((1, 7, 64, 4096))
            for i in range(0, len(stream), step):
                dev.feed(stream[i:i + step])
        except Exception as e:
            findings.append("case %d: feed raised %s: %s" % (case, type(e).__name__, e))
            continue
        parser = w.Parser(w.UPSTREAM_MAX_PAYLOAD)
        for ptype, _, _, payload in parser.packets(b"".join(sent)):
            if ptype == w.ERROR and w.unpack_error(payload)[2].startswith("firmware "):
                findings.append("case %d: internal error %s" % (case, w.unpack_error(payload)[2]))
        for c, d, _ in fw.board.commands():
            if c in (0x2A, 0x2B) and len(d) >= 4:
                a, b = (d[0] << 8) | d[1], (d[2] << 8) | d[3]
                if a > b or b >= mem:
                    findings.append("case %d: window %d..%d outside the %d-line frame memory" % (case, a, b, mem))
                    break
    return {"target": "firmware", "inputs": n, "findings": findings}


# ---- touch drivers with noisy readings -----------------------------------------------------------
def touch(seed: int, budget_s: float) -> dict:
    end, n, findings, events = _deadline(budget_s), 0, [], 0
    for board_name, driver in (("pico_ili9341", "xpt2046"), ("esp32s3_st7789", "ft6x36"),
                               ("esp32s3_st7789", "cst816s")):
        fw = Firmware(Board(0, 0))
        board = dict(fw.module("boards").load(board_name))
        board["touch"] = dict(board["touch"], driver=driver)
        hw = fw.board
        hw.panel_cs, hw.panel_dc = board["panel"]["cs"], board["panel"]["dc"]
        rng = random.Random(seed * 7 + len(driver))
        hw.spi_reply = lambda tx: bytes(rng.getrandbits(8) for _ in tx)
        panel = fw.module("device").make_panel(board["panel"], fw.module("bus").PanelBus.from_config(board["panel"]))
        panel.init()
        inputs = fw.module("inputs").Inputs(board, panel, cal_path="/nonexistent")
        irq = board["touch"].get("irq")
        down = False
        stop = time.monotonic() + budget_s / 3
        while time.monotonic() < stop and time.monotonic() < end:
            n += 1
            if rng.random() < 0.02:
                panel.set_rotation(rng.randrange(4))
            for reg in range(0x20):
                hw.i2c_regs[(0x38, reg)] = bytes(rng.getrandbits(8) for _ in range(16))
                hw.i2c_regs[(0x15, reg)] = bytes(rng.getrandbits(8) for _ in range(16))
            hw.i2c_fail = rng.random() < 0.05
            if irq is not None:
                hw.inputs[irq] = rng.randrange(2)
            hw.clock.ms += 20
            got = []
            try:
                inputs.poll(hw.clock.ms, lambda *ev: got.append(ev))
            except OSError:
                pass  # a failing bus read is the caller's to count (main.py's loop does)
            except Exception as e:
                findings.append("%s seed %d: poll raised %s: %s" % (driver, seed, type(e).__name__, e))
                continue
            events += len(got)
            for kind, _, x, y, _ in got:
                if not (0 <= x < panel.width and 0 <= y < panel.height):
                    findings.append("%s seed %d: touch (%d, %d) outside %dx%d" % (driver, seed, x, y,
                                                                                 panel.width, panel.height))
                if (kind == w.EV_TOUCH_DOWN) == down:
                    findings.append("%s seed %d: event %d while down=%s" % (driver, seed, kind, down))
                down = kind != w.EV_TOUCH_UP
    return {"target": "touch", "inputs": n, "events": events, "findings": findings}


# ---- the WebGL API against its error model --------------------------------------------------------
def webgl(seed: int, budget_s: float) -> dict:
    """Random calls of viewport, enable, bindBuffer, bufferData, drawArrays, clear, lineWidth with
    valid and invalid arguments; each call's getError must be what WebGL 1 specifies for it."""
    import tinygl

    end, n, findings = _deadline(budget_s), 0, []
    rng = random.Random(seed)
    gl = tinygl.create_context(16, 16)
    bad = 0x1234
    caps = (gl.DEPTH_TEST, gl.BLEND, gl.CULL_FACE, gl.SCISSOR_TEST, gl.DITHER)
    buffer = gl.createBuffer()
    bound = None
    while _going(end, n):
        n += 1
        op = rng.randrange(7)
        try:
            if op == 0:
                args = [rng.choice((0, 3, -5, 10 ** 12, float("nan"))) for _ in range(4)]
                gl.viewport(*args)
                want = gl.INVALID_VALUE if (args[2] == args[2] and args[2] < 0) or (args[3] == args[3] and args[3] < 0) \
                    else gl.NO_ERROR
            elif op == 1:
                cap = rng.choice(caps + (bad,))
                (gl.enable if rng.random() < 0.5 else gl.disable)(cap)
                want = gl.INVALID_ENUM if cap == bad else gl.NO_ERROR
            elif op == 2:
                target = rng.choice((gl.ARRAY_BUFFER, bad))
                choice = rng.choice((buffer, None))
                gl.bindBuffer(target, choice)
                want = gl.INVALID_ENUM if target == bad else gl.NO_ERROR
                if target != bad:
                    bound = choice
            elif op == 3:
                size = rng.choice((0, 16, -1))
                usage = rng.choice((gl.STATIC_DRAW, bad))
                gl.bufferData(gl.ARRAY_BUFFER, size, usage)
                want = (gl.INVALID_ENUM if usage == bad else gl.INVALID_VALUE if size < 0
                        else gl.INVALID_OPERATION if bound is None else gl.NO_ERROR)
            elif op == 4:
                mode = rng.choice((gl.TRIANGLES, gl.POINTS, bad))
                first, count = rng.choice((0, -1, 3)), rng.choice((0, -2, 3))
                gl.drawArrays(mode, first, count)
                # no program in use: INVALID_OPERATION unless the arguments fail first
                want = (gl.INVALID_ENUM if mode == bad else gl.INVALID_VALUE if first < 0 or count < 0
                        else gl.INVALID_OPERATION)
            elif op == 5:
                mask = rng.choice((gl.COLOR_BUFFER_BIT, gl.DEPTH_BUFFER_BIT, 0x8000_0000))
                gl.clear(mask)
                want = gl.INVALID_VALUE if mask == 0x8000_0000 else gl.NO_ERROR
            else:
                width = rng.choice((1.0, 0.0, -1.0))
                gl.lineWidth(width)
                want = gl.INVALID_VALUE if width <= 0 else gl.NO_ERROR
        except Exception as e:
            findings.append("seed %d call %d (op %d): %s: %s" % (seed, n, op, type(e).__name__, e))
            continue
        got = gl.getError()
        if got != want:
            findings.append("seed %d call %d (op %d): getError %#x, WebGL says %#x" % (seed, n, op, got, want))
        if gl.getError() != gl.NO_ERROR:
            findings.append("seed %d call %d: a second getError was not NO_ERROR" % (seed, n))
    return {"target": "webgl", "inputs": n, "findings": findings}


TARGETS = {"host_session": host_session, "firmware": firmware, "touch": touch, "webgl": webgl}
