"""firmware/device.py under CPython with the local machine/time fakes (tests/firmware_fakes.py).

Packets are built with tglwire and the host encoder; what the device writes to the panel bus is
replayed into a frame-memory array by a tiny CASET/RASET/RAMWR interpreter written here and
compared with the image the host meant to show; replies are parsed with tglwire.
"""
from __future__ import annotations

import zlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tinygl.firmware import tglwire as w
from firmware_fakes import Board, Firmware, decode_in_chunks


def gram_replay(cmds, gram: np.ndarray, window: list[int]) -> None:
    """Apply CASET/RASET/RAMWR (MADCTL 0, no offsets) to a (rows, cols) uint16 frame memory;
    ``window`` [x0, x1, y0, y1] is the chip's CASET/RASET registers, kept from call to call as
    the chip keeps them (the firmware does not resend a range they already hold)."""
    for c, d, _ in cmds:
        if c == 0x2A:
            window[:2] = (d[0] << 8) | d[1], (d[2] << 8) | d[3]
        elif c == 0x2B:
            window[2:] = (d[0] << 8) | d[1], (d[2] << 8) | d[3]
        elif c == 0x2C:
            x0, x1, y0, y1 = window
            px = np.frombuffer(d, ">u2")
            w_, h_ = x1 - x0 + 1, y1 - y0 + 1
            n = len(px)
            idx = np.arange(n) % (w_ * h_)  # RAMWR wraps to the window start
            gram[y0 + idx // w_, x0 + idx % w_] = px


WINDOW = 16  # the credits pico_st7789 announces (firmware/boards/pico_st7789.py)


class Rig:
    """One fake device running the firmware, with helpers to talk to it like the host does."""

    def __init__(self, board_name="pico_st7789", override=None, tmp_path=None):
        self.fw = Firmware(Board(0, 0), cwd=tmp_path)
        self.board = dict(self.fw.module("boards").load(board_name))
        self.board.update(override or {})
        self.fw.board.panel_cs = self.board["panel"]["cs"]
        self.fw.board.panel_dc = self.board["panel"]["dc"]
        self.sent = []
        self.dev = self.fw.module("device").Device(self.board, self.sent.append)
        self.parser = w.Parser()
        self.seq = 0
        p = self.dev.panel
        self.gram = np.zeros((p.height, p.width), np.uint16)
        self.window = [0, 0, 0, 0]
        self.flush_bus()

    def flush_bus(self):
        gram_replay(self.fw.board.commands(), self.gram, self.window)

    def replies(self):
        out = []
        for data in self.sent:
            for ptype, flags, seq, payload in self.parser.packets(data):
                out.append((ptype, seq, bytes(payload)))
        self.sent.clear()
        return out

    def hello(self, session=1):
        self.dev.feed(w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, session)))
        self.seq = 0
        return self.replies()

    def packet(self, ptype, payload, seq=None):
        if seq is None:
            seq = self.seq
            self.seq = (self.seq + 1) & 0xFFFF
        return w.build_packet(ptype, seq, payload)


def be(a):
    return np.ascontiguousarray(a, dtype=">u2").tobytes()


def test_boot_info_then_hello_echoes_session():
    r = Rig()
    boot = [w.unpack_info(p) for t, s, p in r.replies() if t == w.INFO]
    assert len(boot) == 1 and boot[0]["flags"] == w.INFO_BOOT | w.INFO_CHECKS_CRC
    assert (boot[0]["width"], boot[0]["height"], boot[0]["rotation"]) == (240, 240, 0)
    assert boot[0]["encodings"] == 31 and boot[0]["inputs"] == w.INPUT_BUTTONS   # TDELTA: a shadow frame
    assert (boot[0]["max_payload"], boot[0]["window"]) == (2048, WINDOW)
    assert (boot[0]["board"], boot[0]["panel"]) == ("pico-st7789", "st7789")
    info = [w.unpack_info(p) for t, s, p in r.hello(0xDEADBEEF) if t == w.INFO]
    assert info[0]["session"] == 0xDEADBEEF and info[0]["flags"] == w.INFO_CHECKS_CRC



@pytest.mark.parametrize("fails_at", [1, 2, None])
def test_shadow_dropped_when_the_heap_cannot_keep_16_kb_beside_it(fails_at):
    """The shadow is allocated first; without SHADOW_RESERVE contiguous right after it (check 1) or
    once the other buffers exist (check 2), the device runs unchecked and offers no TDELTA."""
    fw = Firmware(Board(0, 0))
    board = dict(fw.module("boards").load("pico_st7789"))
    fw.board.panel_cs, fw.board.panel_dc = board["panel"]["cs"], board["panel"]["dc"]
    device = fw.module("device")
    calls = []

    def heap_block_free(n):
        calls.append(n)
        return len(calls) != fails_at

    device.heap_block_free = heap_block_free
    sent = []
    dev = device.Device(board, sent.append)
    assert calls == [device.SHADOW_RESERVE] * (fails_at or 2)
    info = w.unpack_info(next(w.Parser().packets(sent[0]))[3])
    kept = fails_at is None
    assert (dev.shadow is not None) == kept and (dev._sh is not None) == kept
    assert info["flags"] == w.INFO_BOOT | (w.INFO_CHECKS_CRC if kept else 0)
    assert bool(info["encodings"] & w.ENCMASK_TDELTA) == kept

def frames():
    rng = np.random.default_rng(3)
    a = np.full((240, 240), 0x07E0, np.uint16)
    a[10:60, 20:200] = rng.integers(0, 65536, (50, 180), dtype=np.uint16)
    a[100:180, :] = (np.arange(240, dtype=np.uint16) // 5) * 0x0841
    b = a.copy()
    b[30:40, 30:220] = 0xFFFF
    b[200:239, 1:3] = rng.integers(0, 65536, (39, 2), dtype=np.uint16)
    return a, b


@settings(max_examples=12, deadline=None)
@given(chunk=st.integers(1, 3000))
def test_frames_reach_the_panel_and_crcs_match(chunk):
    from tinygl.link.encoder import Encoder

    r = Rig()
    info = [w.unpack_info(p) for t, s, p in r.hello() if t == w.INFO][-1]
    enc = Encoder(240, 240, encodings=info["encodings"])   # what the device announced, as a session does
    stream = bytearray()
    crcs = []
    for n, img in enumerate(frames(), 1):
        ef = enc.encode(img)
        for band in ef.bands:
            stream += r.packet(w.RECT, band.payload())
        crcs.append(zlib.crc32(be(img)))
        stream += r.packet(w.FRAME_END, w.pack_frame_end(n, crcs[-1]))
    for i in range(0, len(stream), chunk):
        r.dev.feed(stream[i:i + chunk])
    r.flush_bus()
    np.testing.assert_array_equal(r.gram, frames()[1])
    rep = r.replies()
    done = [w.unpack_frame_done(p) for t, s, p in rep if t == w.FRAME_DONE]
    assert done == [(1, crcs[0], w.DONE_MATCH), (2, crcs[1], w.DONE_MATCH)]
    assert [w.unpack_ack(p) for t, s, p in rep if t == w.ACK] == [(i + 1, WINDOW) for i in range(r.seq)]


def test_mismatch_unchecked_and_duplicate_frame_end():
    r = Rig()
    r.hello()
    solid = w.pack_rect_header(0, 0, 240, 240, w.ENC_SOLID) + b"\x00\x1f"
    r.dev.feed(r.packet(w.RECT, solid))
    good = zlib.crc32(b"\x00\x1f" * 240 * 240)
    end = r.packet(w.FRAME_END, w.pack_frame_end(5, good ^ 0x100))
    r.dev.feed(end)
    r.dev.feed(end)  # duplicate: FRAME_DONE again, ACK again, nothing else
    rep = r.replies()
    done = [p for t, s, p in rep if t == w.FRAME_DONE]
    assert [w.unpack_frame_done(p) for p in done] == [(5, good, w.DONE_MISMATCH)] * 2
    assert [w.unpack_ack(p) for t, s, p in rep if t == w.ACK] == [(1, WINDOW), (2, WINDOW), (2, WINDOW)]

    u = Rig(override={"shadow_framebuffer": False})
    assert not w.unpack_info(u.replies()[0][2])["flags"] & w.INFO_CHECKS_CRC
    u.hello()
    u.dev.feed(u.packet(w.FRAME_END, w.pack_frame_end(9, 1234)))
    done = [w.unpack_frame_done(p) for t, s, p in u.replies() if t == w.FRAME_DONE]
    assert done == [(9, 0, w.DONE_UNCHECKED)]


def test_bad_rectangles_are_errors_and_draw_nothing():
    r = Rig()
    r.hello()
    r.fw.board.commands()
    bad = [
        (w.pack_rect_header(230, 0, 11, 1, w.ENC_SOLID) + b"\xff\xff", w.ERR_RECT_BOUNDS),
        (w.pack_rect_header(0, 0, 0, 5, w.ENC_SOLID) + b"\xff\xff", w.ERR_RECT_BOUNDS),
        (w.pack_rect_header(0, 0, 2, 2, w.ENC_RAW) + b"\x00" * 7, w.ERR_BAD_PAYLOAD),
        (w.pack_rect_header(0, 0, 2, 2, w.ENC_RLE) + bytes([0x83, 1, 2]), w.ERR_RLE),   # 5 px != 4
        (w.pack_rect_header(0, 0, 2, 2, w.ENC_RLE) + bytes([0x03, 1, 2]), w.ERR_RLE),   # cut off
        (w.pack_rect_header(0, 0, 2, 2, 9) + b"\x00" * 8, w.ERR_ENCODING),
        (b"\x00\x00\x01", w.ERR_BAD_PAYLOAD),
    ]
    for payload, _ in bad:
        r.dev.feed(r.packet(w.RECT, payload))
    r.dev.feed(r.packet(w.ROTATION, w.pack_u8(4)))
    r.dev.feed(r.packet(0x30, b""))
    assert r.fw.board.commands() == []
    rep = r.replies()
    errors = [w.unpack_error(p)[:2] for t, s, p in rep if t == w.ERROR]
    assert errors == [(code, i) for i, (_, code) in enumerate(bad)] + [
        (w.ERR_BAD_VALUE, len(bad)), (w.ERR_UNKNOWN_TYPE, len(bad) + 1)]
    assert [w.unpack_ack(p)[0] for t, s, p in rep if t == w.ACK] == list(range(1, len(bad) + 3))


def test_sequencing_nak_rate_limit_and_wraparound():
    r = Rig()
    r.replies()  # the boot INFO
    rect = w.pack_rect_header(0, 0, 1, 1, w.ENC_SOLID) + b"\x12\x34"
    r.dev.feed(w.build_packet(w.RECT, 0, rect))
    assert r.replies() == [(w.NAK, 0, w.pack_nak(0, w.NAK_NOT_HANDSHAKEN))]
    r.hello()
    for s in (2, 3, 4):  # a gap: one NAK for expected 0, not three
        r.dev.feed(w.build_packet(w.RECT, s, rect))
    pkt = bytearray(w.build_packet(w.RECT, 0, rect))
    pkt[12] ^= 1
    r.dev.feed(bytes(pkt))  # corrupt, still expecting 0: rate limit holds
    assert r.replies() == [(w.NAK, 0, w.pack_nak(0, w.NAK_OUT_OF_ORDER))]
    r.dev.feed(w.build_packet(w.RECT, 0, rect))
    r.dev.feed(bytes(pkt))  # corrupt while expecting 1: a new NAK
    assert r.replies() == [(w.ACK, 0, w.pack_ack(1, WINDOW)), (w.NAK, 0, w.pack_nak(1, w.NAK_CORRUPT))]
    r.dev.expected = 0xFFFF  # near the u16 wrap (white box: 65535 packets would be slow)
    r.dev.feed(w.build_packet(w.RECT, 0xFFFF, rect) + w.build_packet(w.RECT, 0, rect)
               + w.build_packet(w.RECT, 0xFFFE, rect))
    assert [w.unpack_ack(p) for t, s, p in r.replies()] == [(0, WINDOW), (1, WINDOW), (1, WINDOW)]


def test_rotation_reconfigures_madctl_offsets_and_reports_info():
    r = Rig("esp32s3_st7789")
    r.hello()
    r.fw.board.commands()
    r.dev.feed(r.packet(w.ROTATION, w.pack_u8(1)))
    cmds = r.fw.board.commands()
    assert cmds[0][:2] == (0x36, b"\x60")
    assert cmds[1][1] == bytes([0, 0, 0x01, 0x3F]) and cmds[2][1] == bytes([0, 0, 0, 0xEF])  # cleared
    info = [w.unpack_info(p) for t, s, p in r.replies() if t == w.INFO]
    assert (info[0]["width"], info[0]["height"], info[0]["rotation"]) == (320, 240, 1)
    r.dev.feed(r.packet(w.RECT, w.pack_rect_header(300, 200, 20, 40, w.ENC_SOLID) + b"\xab\xcd"))
    r.dev.feed(r.packet(w.RECT, w.pack_rect_header(300, 201, 20, 40, w.ENC_SOLID) + b"\xab\xcd"))
    assert [t for t, s, p in r.replies()] == [w.ACK, w.ERROR, w.ACK]
    img = np.zeros((240, 320), np.uint16)
    img[200:240, 300:320] = 0xABCD
    r.dev.feed(r.packet(w.FRAME_END, w.pack_frame_end(1, zlib.crc32(be(img)))))
    done = [w.unpack_frame_done(p) for t, s, p in r.replies() if t == w.FRAME_DONE]
    assert done[0][2] == w.DONE_MATCH


def test_backlight_sleep_ping():
    r = Rig()
    r.hello()
    fake = r.fw.board
    fake.commands()
    r.dev.feed(r.packet(w.BACKLIGHT, w.pack_u8(0)))
    assert fake.levels[13] == 0
    r.dev.feed(r.packet(w.SLEEP, w.pack_u8(1)))
    r.dev.feed(r.packet(w.BACKLIGHT, w.pack_u8(90)))  # asleep: remembered, stays dark
    assert fake.levels[13] == 0
    r.dev.feed(r.packet(w.SLEEP, w.pack_u8(0)))
    assert [c for c, _, _ in fake.commands()] == [0x28, 0x10, 0x11, 0x29] and fake.levels[13] == 1
    fake.clock.ms = 123456
    r.dev.feed(r.packet(w.PING, w.pack_ping(77)))
    pong = [w.unpack_pong(p) for t, s, p in r.replies() if t == w.PONG]
    assert pong == [(77, 123456)]


def test_bytes_wanted_never_asks_past_the_packet():
    r = Rig()
    pkt = w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 5))
    assert r.dev.bytes_wanted() == 10
    r.dev.feed(pkt[:4])
    assert r.dev.bytes_wanted() == 6
    r.dev.feed(pkt[4:10])
    assert r.dev.bytes_wanted() == len(pkt) - 10
    r.dev.feed(pkt[10:])
    assert r.dev.bytes_wanted() == 10


def test_button_events_sequenced_resent_until_acknowledged():
    r = Rig("pico_st7789")
    r.hello()
    fake = r.fw.board
    a_pin = r.board["buttons"]["A"]
    fake.clock.ms = 1000
    r.dev.tick()
    fake.inputs[a_pin] = 0
    for _ in range(8):  # 80 ms held: debounced DOWN
        fake.clock.ms += 10
        r.dev.tick()
    fake.inputs[a_pin] = 1
    for _ in range(8):
        fake.clock.ms += 10
        r.dev.tick()
    ev = [(s, w.unpack_event(p)) for t, s, p in r.replies() if t == w.EVENT]
    # sorted names: A is button 0; stamped when the level changed, not when debounce ended
    assert ev == [(0, (w.EV_BUTTON_DOWN, 1010, (0,))), (1, (w.EV_BUTTON_UP, 1090, (0,)))]
    fake.clock.ms += 250
    r.dev.tick()
    assert [s for t, s, p in r.replies() if t == w.EVENT] == [0, 1]  # re-sent
    r.dev.feed(w.build_packet(w.UP_ACK, 0, w.pack_up_ack(1)))
    fake.clock.ms += 250
    r.dev.tick()
    assert [s for t, s, p in r.replies() if t == w.EVENT] == [1]
    r.dev.feed(w.build_packet(w.UP_ACK, 0, w.pack_up_ack(2)))
    fake.clock.ms += 250
    r.dev.tick()
    assert r.replies() == []


def test_event_queue_is_bounded():
    r = Rig()
    r.hello()
    for i in range(20):
        r.dev._event(w.EV_BUTTON_DOWN, i, 0, 0, 0)
    assert len(r.dev.pending) == w.EVENT_QUEUE_LEN and r.dev.events_dropped == 4


class ScriptedTouch:
    """Raw readings for the calibration routine: each press yields a few samples, then lifts."""

    def __init__(self, presses):
        self.samples = []
        for raw in presses:
            self.samples += [raw] * 10 + [None] * 2

    def read(self):
        if not self.samples:
            return None
        s = self.samples.pop(0)
        return None if s is None else (s[0], s[1], 900)


def test_calibration_stores_matrix_and_touch_maps_in_every_rotation(tmp_path):
    r = Rig("pico_ili9341", tmp_path=tmp_path)
    cal = r.fw.module("calibrate")
    panel = r.dev.panel
    # a touch sensor whose raw axes are swapped and mirrored against the 320x240 landscape view:
    # raw_x = 3800 - 11 * y, raw_y = 300 + 10 * x
    to_raw = lambda x, y: (3800 - 11 * y, 300 + 10 * x)  # noqa: E731
    targets = [(int(fx * 320), int(fy * 240)) for fx, fy in cal.TARGETS]
    m = cal.run(panel, ScriptedTouch([to_raw(x, y) for x, y in targets]))
    assert (tmp_path / "touch_cal.txt").exists() and cal.load() == pytest.approx(m)
    assert panel.rotation == 0
    inputs = r.fw.module("inputs").Inputs(r.board, panel)
    assert inputs.matrix == pytest.approx(m)
    for rot in range(4):
        panel.set_rotation(rot)
        for u, v in ((0, 0), (319, 0), (100, 200), (319, 239)):
            want = {0: (u, v), 1: (v, 319 - u), 2: (319 - u, 239 - v), 3: (239 - v, u)}[rot]
            assert inputs.screen_point(*to_raw(u, v)) == want


def test_touch_events_through_the_xpt2046(tmp_path):
    r = Rig("pico_ili9341", tmp_path=tmp_path)
    r.hello()
    fake = r.fw.board
    irq = r.board["touch"]["irq"]
    raw = {"x": 200 + 3700 // 2, "y": 200}

    def reply(tx):
        v = {0xB0: 800, 0xC0: 2000, 0xD0: raw["x"], 0x90: raw["y"]}[tx[0]] << 3
        return bytes((0, v >> 8, v & 0xFF))

    fake.spi_reply = reply
    fake.inputs[irq] = 0
    for _ in range(3):
        fake.clock.ms += 10
        r.dev.tick()
    raw["x"] += 370
    fake.clock.ms += 10
    r.dev.tick()
    fake.inputs[irq] = 1
    fake.clock.ms += 10
    r.dev.tick()
    ev = [w.unpack_event(p) for t, s, p in r.replies() if t == w.EVENT]
    # uncalibrated default: raw 200..3900 spread over the rotation-0 glass (320 x 240), both axes
    # reversed as the board's film flags say (invert_x, invert_y)
    x0 = round(319 - (raw["x"] - 370 - 200) * 319 / 3700)
    x1 = round(319 - (raw["x"] - 200) * 319 / 3700)
    assert [(k, f) for k, _, f in ev] == [(w.EV_TOUCH_DOWN, (x0, 239, 800 + 4095 - 2000)),
                                          (w.EV_TOUCH_MOVE, (x1, 239, 2895)),
                                          (w.EV_TOUCH_UP, (x1, 239, 0))]


def viper_module(fw):
    """rle_fast.py executed under CPython with viper pointer stand-ins (ptr8 indexes bytes,
    ptr32 the int32 state array): checks the viper code's logic, not its speed."""
    src = (fw.module("rle").__file__)
    ns = {"__builtins__": fw.builtins, "ptr8": lambda b: b, "ptr32": lambda a: a}
    path = src.replace("rle.py", "rle_fast.py")
    exec(compile(open(path).read(), path, "exec"), ns)
    return ns


@settings(max_examples=60, deadline=None)
@given(pixels=st.lists(st.sampled_from([0x0000, 0xFFFF, 0x1234, 0xABCD]) | st.integers(0, 65535),
                       min_size=1, max_size=600),
       chunk=st.sampled_from([2, 4, 10, 64, 1024]))
def test_rle_decoders_match_the_reference(pixels, chunk):
    fw = Firmware(Board(0, 0))
    rle = fw.module("rle")
    px = b"".join(p.to_bytes(2, "big") for p in pixels)
    data = bytes(w.rle_encode(px))
    viper = viper_module(fw)
    for count, expand in ((rle.count, rle.expand), (viper["count"], viper["expand"])):
        assert count(data, 0, len(data)) == len(pixels)
        assert count(data, 0, len(data) - 1) == -1
        st_ = rle.new_state()
        rle.start(st_, 0, len(data))
        assert decode_in_chunks(expand, data, st_, chunk) == px
    assert rle.EMITTER == "portable"


def test_usb_link_disables_ctrl_c_and_reads_only_when_ready():
    import types

    calls = []
    mp = types.ModuleType("micropython")
    mp.kbd_intr = calls.append
    ready = []

    class Poll:
        def register(self, obj, mask):
            calls.append(("register", mask))

        def poll(self, timeout):
            calls.append(("poll", timeout))
            return ready

    class In:
        def read(self, n):
            calls.append(("read", n))
            return b"x" * n

    written = []
    sys_ = types.SimpleNamespace(stdin=types.SimpleNamespace(buffer=In()),
                                 stdout=types.SimpleNamespace(buffer=types.SimpleNamespace(write=written.append)))
    sel = types.SimpleNamespace(poll=Poll, POLLIN=1)
    fw = Firmware(Board(0, 0), stubs={"micropython": mp, "sys": sys_, "select": sel})
    link = fw.module("linkio").open_link({"kind": "usb"})
    assert calls[0] == -1 and ("register", 1) in calls
    assert link.read(10) == b"" and ("read", 10) not in calls
    ready.append(1)
    assert link.read(10) == b"x" * 10 and calls[-1] == ("read", 10)
    link.write(b"abc")
    assert written == [b"abc"]


def test_main_loop_runs_board_from_config():
    fw = Firmware(Board(9, 8))
    fw.module("config").BOARD = "pico_st7789"
    inbox = [ValueError("flaky"), w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 3))]
    out = []

    class Stop(BaseException):  # like KeyboardInterrupt: not swallowed by the loop
        pass

    class Link:
        def readinto(self, mv):   # as linkio: exactly len(mv) bytes of what the host sent
            if not inbox:
                raise Stop
            item = inbox.pop(0)
            if isinstance(item, Exception):
                raise item  # a failing read is survived
            mv[:] = item[:len(mv)]
            if len(item) > len(mv):
                inbox.insert(0, item[len(mv):])
            return len(mv)

        write = out.append

    fw.module("linkio").open_link = lambda cfg: Link()
    with pytest.raises(Stop):
        fw.module("main").run()
    infos = [w.unpack_info(p) for d in out for t, f, s, p in w.Parser().packets(d) if t == w.INFO]
    assert [i["session"] for i in infos] == [0, 3]


def test_main_safe_mode_when_a_button_is_held_at_boot():
    fw = Firmware(Board(9, 8))
    fw.module("config").BOARD = "pico_st7789"
    fw.board.inputs[fw.module("boards").load("pico_st7789")["buttons"]["A"]] = 0
    opened = []
    fw.module("linkio").open_link = opened.append
    assert fw.module("main").run() is None and opened == []
    assert fw.clock.ms >= fw.module("main").BOOT_GRACE_MS  # the Ctrl-C window came first


@pytest.mark.parametrize("name", ["pico-st7789", "pico-ili9341", "esp32s3-st7789"])
def test_on_hostsim_every_rotation_shows_the_frame_upright(name):
    from tinygl.hostsim import board as board_mod
    from tinygl.link.encoder import Encoder

    b = board_mod.SimBoard(name)
    b.feed(w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 5)))
    seq = 0
    for rot in range(4):
        b.feed(w.build_packet(w.ROTATION, seq, w.pack_u8(rot)))
        seq += 1
        W, H = b.infos[-1]["width"], b.infos[-1]["height"]
        img = (np.arange(W * H, dtype=np.uint32).reshape(H, W) * 7919 % 65536).astype(np.uint16)
        img[:H // 3] = 0x0F0F
        ef = Encoder(W, H, encodings=b.infos[-1]["encodings"]).encode(img)
        for band in ef.bands:
            b.feed(w.build_packet(w.RECT, seq, band.payload()))
            seq += 1
        b.feed(w.build_packet(w.FRAME_END, seq, w.pack_frame_end(rot, zlib.crc32(be(img)))))
        seq += 1
        assert b.frames_done[-1] == (rot, zlib.crc32(be(img)), w.DONE_MATCH)
        np.testing.assert_array_equal(b.panel.visible(), img)
    assert b.panel.log.ignored == []  # every command respected the datasheet waits


def test_on_hostsim_calibrated_xpt2046_taps_land_within_a_pixel():
    from tinygl.hostsim import board as board_mod
    b = board_mod.SimBoard("pico-ili9341")
    b.feed(w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 5)))
    dev = b.device
    cal = b.firmware.import_module("calibrate")
    w0, h0 = dev.panel.width, dev.panel.height
    t0 = b.clock.now_us / 1000
    for i, (fx, fy) in enumerate(cal.TARGETS):
        b.gestures.tap(int(fx * w0), int(fy * h0), at_ms=t0 + 50 + 400 * i, hold_ms=150)
    m = cal.run(dev.panel, dev.inputs.touch, timeout_ms=5000)
    assert m is not None and cal.load() == pytest.approx(m)
    dev.inputs.matrix = m
    seq = 0
    for rot in range(4):
        b.feed(w.build_packet(w.ROTATION, seq, w.pack_u8(rot)))
        seq += 1
        W, H = b.infos[-1]["width"], b.infos[-1]["height"]
        for x, y in ((W // 3, H // 4), (W - 5, H - 3), (2, H - 10)):
            # acknowledge everything so far (hostsim also ticked the device during calibration)
            b.feed(w.build_packet(w.UP_ACK, 0, w.pack_up_ack(dev.up_seq)))
            n = len(b.events)
            b.gestures.tap(x, y, hold_ms=100)
            b.run_for(200)
            downs = [f for k, t, f in b.events[n:] if k == w.EV_TOUCH_DOWN]
            assert downs, (rot, x, y)
            assert abs(downs[0][0] - x) <= 1 and abs(downs[0][1] - y) <= 1, (rot, x, y, downs[0])


def test_a_failing_draw_is_reported_and_the_link_stays_alive():
    r = Rig()
    r.hello()

    def broken(*a):
        raise MemoryError("no room")

    r.dev.panel.fill = broken
    r.dev.feed(r.packet(w.RECT, w.pack_rect_header(0, 0, 1, 1, w.ENC_SOLID) + b"\x00\x00"))
    rep = r.replies()
    assert [t for t, s, p in rep] == [w.ERROR, w.ACK]
    assert w.unpack_error(rep[0][2]) == (w.ERR_BAD_PAYLOAD, 0, "firmware MemoryError: no room")


def test_uart_link_opens_the_board_pins_and_never_blocks():
    import types

    made = {}

    class UART:
        def __init__(self, id, **kw):
            made.update(kw, id=id)
            self.buf = bytearray()

        def any(self):
            return len(self.buf)

        def read(self, n):
            out, self.buf[:] = bytes(self.buf[:n]), self.buf[n:]
            return out

        def write(self, data):
            made.setdefault("sent", []).append(bytes(data))

    machine = types.ModuleType("machine")
    machine.UART = UART
    machine.Pin = lambda n: ("pin", n)
    fw = Firmware(Board(0, 0), stubs={"machine": machine})
    link = fw.module("linkio").open_link({"kind": "uart", "id": 1, "tx": 4, "rx": 5, "baud": 921600})
    assert made["id"] == 1 and made["baudrate"] == 921600 and made["timeout"] == 0
    assert made["tx"] == ("pin", 4) and made["rx"] == ("pin", 5) and made["rxbuf"] >= 2 * 2062
    assert link.read(10) == b""
    link.uart.buf += b"abcdef"
    assert link.read(2) == b"abcdef"  # everything buffered: reads never block on a UART
    link.write(b"xy")
    assert made["sent"] == [b"xy"]
    with pytest.raises(ValueError, match="unknown link kind 'spi'"):
        fw.module("linkio").open_link({"kind": "spi"})


@pytest.mark.parametrize("lo, hi", [(3, 3), (3, 65535), (0, 0), (5, 3)])
def test_hello_outside_the_devices_versions_is_refused_with_its_range(lo, hi):
    """docs/protocol.md: the device answers a HELLO it cannot speak with INFO flagged REFUSED,
    carrying its own version range, and does not start (or change) a session."""
    r = Rig()
    r.hello(7)
    r.dev.feed(w.build_packet(w.HELLO, 0, w.pack_hello(lo, hi, 99)))
    infos = [w.unpack_info(p) for t, s, p in r.replies() if t == w.INFO]
    assert len(infos) == 1 and infos[0]["flags"] & w.INFO_REFUSED and infos[0]["session"] == 99
    assert (infos[0]["min_version"], infos[0]["max_version"]) == (w.MIN_VERSION, w.MAX_VERSION)
    assert r.dev.session == 7 and r.dev.handshaken  # the running session goes on
    fresh = Rig()
    fresh.dev.feed(w.build_packet(w.HELLO, 0, w.pack_hello(lo, hi, 99)))
    assert not fresh.dev.handshaken


def test_hello_negotiates_the_highest_common_version():
    r = Rig()
    infos = [w.unpack_info(p) for t, s, p in r.hello() if t == w.INFO]
    assert infos[0]["flags"] & w.INFO_BOOT and infos[0]["version"] == 1  # what a v1 host understands
    assert infos[-1]["version"] == 1 and not infos[-1]["flags"] & w.INFO_REFUSED  # HELLO(1, 1)
    r.dev.feed(w.build_packet(w.HELLO, 0, w.pack_hello(1, 200, 5)))
    infos = [w.unpack_info(p) for t, s, p in r.replies() if t == w.INFO]
    assert infos[0]["version"] == w.MAX_VERSION and r.dev.session == 5


def test_the_shadow_crc_from_band_crcs_is_the_whole_frames_crc32():
    """shadowcrc.BandCrc against zlib.crc32 of the whole shadow: after random rectangles (only
    their rows touched) and after a reset to other sizes (a rotated 320x240 panel; 135 rows,
    whose last band is shorter; a panel of fewer rows than a band)."""
    shadowcrc = Firmware(Board(0, 0)).module("shadowcrc")
    rng = np.random.default_rng(5)
    shadow = bytearray(320 * 240 * 2)
    bands = shadowcrc.BandCrc(320)
    for stride, height in ((640, 240), (480, 320), (480, 135), (640, 5)):
        view = memoryview(shadow)[:stride * height]
        view[:] = bytes(len(view))
        bands.reset(view, stride, height)
        assert bands.frame() == zlib.crc32(view)
        for _ in range(12):
            y = int(rng.integers(0, height))
            h = min(int(rng.integers(1, 12)), height - y)
            x = int(rng.integers(0, stride // 2 - 4))
            for r in range(y, y + h):
                view[r * stride + 2 * x:r * stride + 2 * x + 8] = rng.bytes(8)
            bands.touch(y, h)
            assert bands.frame() == zlib.crc32(view)
    view[5] ^= 1                                      # a change nobody announced is not seen:
    assert bands.frame() != zlib.crc32(view)          # every shadow write must touch its rows
