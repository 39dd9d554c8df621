"""TDELTA (encoding 4, pixels over the device's shadow frame): the reference codec in
firmware/tglwire.py against hand arithmetic, the numba encoder against the reference, the
firmware decoders (portable and viper, under CPython) against the reference on thousands of
random and hostile streams with their writes bounded, the device's negotiation, and frames on
the hostsim glass through SimDisplay."""
from __future__ import annotations

import functools
import zlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from firmware_fakes import Board, Firmware
from test_firmware_device import Rig, be
from tinygl.firmware import tglwire as w
from tinygl.hostsim.micropython import ptr8, ptr16, ptr32
from tinygl.link import codec
from tinygl.link.encoder import Encoder


def rgb(r: int, g: int, b: int) -> int:
    return (r << 11) | (g << 5) | b


def px_bytes(pixels) -> bytes:
    return b"".join(int(p).to_bytes(2, "big") for p in pixels)


# ---- the format, by hand -------------------------------------------------------------------------
def test_decode_every_operation_by_hand():
    prev = [rgb(3, 10, 7)] * 4 + [rgb(0, 0, 0), rgb(31, 63, 31), rgb(5, 5, 5), rgb(5, 5, 5), rgb(9, 9, 9)]
    data = bytes([2, 0b1010011, 0b0110010,   # table: 1 = (0, 0, +1), 2 = (-1, 0, 0)
                  0x81,                     # two unchanged pixels
                  0b0_11_111_00,            # (+1, +3, -2)
                  0xE1, 0x12, 0x0F,         # nibble pairs: 1, 2, then 0 (unchanged), 15 (> table: unchanged)
                  0xC0, 0x12, 0x34,         # a literal 0x1234
                  0x80])                    # one unchanged
    # black - 1 red is 0xF800: the sum is taken modulo 2^16, as for DELTA
    want = [rgb(3, 10, 7)] * 2 + [rgb(4, 13, 5), rgb(3, 10, 8), 0xF800, rgb(31, 63, 31), rgb(5, 5, 5), 0x1234,
                                  rgb(9, 9, 9)]
    assert bytes(w.tdelta_decode(data, px_bytes(prev))) == px_bytes(want)


def test_encoder_choices_by_hand():
    prev = [rgb(4, 4, 4)] * 6
    # unchanged: one skip byte after an empty table
    assert bytes(w.tdelta_encode(px_bytes(prev), px_bytes(prev))) == b"\x00\x85"
    # four pixels of one step (+1 blue) and one of another: the two codes in the table by count
    cur = [rgb(4, 4, 5)] * 3 + [rgb(4, 5, 4), rgb(4, 4, 4), rgb(4, 4, 4)]
    data = bytes(w.tdelta_encode(px_bytes(cur), px_bytes(prev)))
    blue, green = w.delta_code(prev[0], cur[0]), w.delta_code(prev[0], cur[3])
    # (the two unchanged pixels at the end ride in the nibble run: only 5 or more break it)
    assert data == bytes([2, blue, green, 0xE2, 0x11, 0x12, 0x00])
    # a jump is a literal
    assert bytes(w.tdelta_encode(px_bytes([0xF800]), px_bytes([0x001F]))) == b"\x00\xc0\xf8\x00"


def test_reference_rejects_bad_tables_and_cut_streams():
    prev = px_bytes([0, 0])
    for data in (b"", b"\x10", b"\x02\x53", b"\x00\xc1\x12\x34", b"\x00\xe0", b"\x00\x80", b"\x00\x82"):
        with pytest.raises(ValueError):
            w.tdelta_decode(data, prev)


# ---- the numba encoder against the reference ----------------------------------------------------
@st.composite
def frame_pairs(draw, max_len=400):
    """(pixels, previous pixels): a previous row of walks and jumps, the new one mostly equal or a
    small step from it, with runs of changes and the odd new colour."""
    n = draw(st.integers(1, max_len))
    seed = draw(st.integers(0, 2 ** 32 - 1))
    rng = np.random.default_rng(seed)
    prev = (np.cumsum(rng.integers(-2, 3, n) * 0x0821) + int(rng.integers(0, 0x10000))).astype(np.uint16)
    kind = rng.integers(0, 4, n)
    step = rng.choice(np.array([0x0001, 0x0020, 0x0800, 0xFFFF, 0xFFE0, 0xF800, 0x0821, 0x0041], np.uint16), n)
    cur = np.where(kind == 0, prev, np.where(kind == 3, rng.integers(0, 0x10000, n), prev + step))
    if draw(st.booleans()):
        cur[: n // 2] = prev[: n // 2]
    return cur.astype(np.uint16), prev


@settings(max_examples=300, deadline=None)
@given(frame_pairs())
def test_numba_encoder_is_the_reference(pair):
    cur, prev = pair
    want = bytes(w.tdelta_encode(px_bytes(cur), px_bytes(prev)))
    assert codec.tdelta_encode(cur, prev) == want
    assert codec.tdelta_len(cur, prev) == len(want)
    assert bytes(w.tdelta_decode(want, px_bytes(prev))) == px_bytes(cur)


# ---- firmware decoders -------------------------------------------------------------------------
def viper_tdelta(fw):
    """tdelta_fast.py executed under CPython with hostsim's viper pointer stand-ins (and the
    delta_fast.py it calls, likewise): checks the viper code's logic (the MicroPython unix-port
    test runs it for real)."""
    import types

    from test_delta import viper_delta

    delta_fast = types.SimpleNamespace(**viper_delta(fw))
    path = fw.module("tdelta").__file__.replace("tdelta.py", "tdelta_fast.py")
    builtins = dict(fw.builtins) if isinstance(fw.builtins, dict) else dict(vars(fw.builtins))
    real_import = builtins["__import__"]
    builtins["__import__"] = lambda name, *a, **k: delta_fast if name == "delta_fast" else real_import(name, *a, **k)
    ns = {"__builtins__": builtins, "ptr8": ptr8, "ptr16": ptr16, "ptr32": ptr32}
    exec(compile(open(path).read(), path, "exec"), ns)
    assert ns["delta_fast"] is delta_fast
    return ns


GUARD = 0xA5


def guarded_expand(expand, data, buf, chunk, *state):
    """One expand() call into the first ``chunk`` bytes of ``buf`` (8 guard bytes after them);
    returns (bytes written, guard bytes it overwrote)."""
    for i in range(chunk, chunk + 8):
        buf[i] = GUARD
    k = expand(data, memoryview(buf)[:chunk], *state)
    return k, sum(1 for i in range(chunk, chunk + 8) if buf[i] != GUARD)


def decode_into_shadow(td, expand, data, off, end, shadow_px, x, y, rw, rh, stride_px, chunk):
    """Decode data[off:end] for the rw x rh rectangle at (x, y) of a shadow frame (a big-endian
    bytearray of stride_px pixels a row) as device.py does: chunk by chunk, each chunk copied into
    the shadow rows after it is decoded. Returns (pixels decoded, bytes written past a chunk)."""
    st_, table = td.new_state(), td.new_table()
    stride = 2 * stride_px
    td.start(st_, table, data, off, end, y * stride + 2 * x, rw, rh, stride)
    buf = bytearray(chunk + 8)
    out = bytearray()
    overrun = 0
    while True:
        k, over = guarded_expand(expand, data, buf, chunk, st_, table, shadow_px)
        overrun += over
        if not k:
            break
        out += buf[:k]
        for i in range(0, k, 2):   # the device's _shadow_put, pixel by pixel
            j = len(out) // 2 - k // 2 + i // 2
            o = (y + j // rw) * stride + 2 * (x + j % rw)
            shadow_px[o:o + 2] = buf[i:i + 2]
    return bytes(out), overrun


def random_case(rng):
    """A shadow frame, a rectangle in it and the new pixels there (the host encoder's stream)."""
    sw, sh_ = int(rng.integers(1, 40)), int(rng.integers(1, 12))
    rw, rh = int(rng.integers(1, sw + 1)), int(rng.integers(1, sh_ + 1))
    x, y = int(rng.integers(0, sw - rw + 1)), int(rng.integers(0, sh_ - rh + 1))
    shadow = rng.integers(0, 0x10000, (sh_, sw)).astype(np.uint16)
    if rng.random() < 0.5:
        shadow[:] = (np.cumsum(rng.integers(-1, 2, sw)) * 0x0821 + 0x4208).astype(np.uint16)
    prev = shadow[y:y + rh, x:x + rw]
    step = rng.choice(np.array([0, 0, 0, 1, 0x20, 0x800, 0xFFFF, 0xF800, 0x0821], np.uint16), (rh, rw))
    cur = (prev + step).astype(np.uint16)
    noise = rng.random((rh, rw)) < rng.random() * 0.2
    cur[noise] = rng.integers(0, 0x10000, int(noise.sum()))
    return shadow, x, y, rw, rh, cur


@pytest.mark.parametrize("seed", [1, 2])
def test_portable_and_viper_decoders_match_the_reference_on_random_streams(seed):
    """Thousands of host-encoded streams over random shadows decode identically with the reference,
    the portable and the viper loops, in any chunk size, and never write past their chunk."""
    fw = Firmware(Board(0, 0))
    td = fw.module("tdelta")
    viper = viper_tdelta(fw)
    assert td.EMITTER == "portable"
    rng = np.random.default_rng(seed)
    for _ in range(1200):
        shadow, x, y, rw, rh, cur = random_case(rng)
        data = b"\x07" * 3 + codec.tdelta_encode(cur, shadow[y:y + rh, x:x + rw])
        want = bytes(w.tdelta_decode(data[3:], be(shadow[y:y + rh, x:x + rw])))
        assert want == be(cur)
        chunk = int(rng.choice([4, 6, 10, 64, 1024]))
        for count, expand in ((td.count, td.expand), (viper["count"], viper["expand"])):
            assert count(data, 3, len(data)) == rw * rh
            sh = bytearray(be(shadow))
            got, overrun = decode_into_shadow(td, expand, data, 3, len(data), sh, x, y, rw, rh,
                                              shadow.shape[1], chunk)
            assert got == want and overrun == 0
            after = shadow.copy()
            after[y:y + rh, x:x + rw] = cur
            assert bytes(sh) == be(after)   # the shadow changed inside the rectangle only


@functools.cache
def firmware_tdelta():
    """The portable tdelta module and its viper twin, loaded once for the property tests (they
    are pure functions of their arguments; loading the firmware per example cost most of the time)."""
    fw = Firmware(Board(0, 0))
    return fw.module("tdelta"), viper_tdelta(fw)


@settings(max_examples=200, deadline=None)
@given(st.binary(min_size=0, max_size=90), st.integers(1, 7), st.integers(1, 5), st.sampled_from([4, 6, 1024]))
def test_hostile_streams_decode_alike_everywhere_and_stay_in_bounds(data, rw, rh, chunk):
    """Any bytes: count agrees between portable and viper; a stream that counts to the rectangle
    decodes to the reference's pixels; one that does not is rejected by the reference too; and
    even a stream decoded without its count check writes nothing past the chunk or rectangle."""
    td, viper = firmware_tdelta()
    shadow = np.arange(8 * 10, dtype=np.uint16).reshape(8, 10) * 0x0421
    n = td.count(data, 0, len(data))
    assert viper["count"](data, 0, len(data)) == n
    prev = be(shadow[1:1 + rh, 2:2 + rw])
    if n != rw * rh:
        with pytest.raises(ValueError):
            w.tdelta_decode(data, prev)
    for expand in (td.expand, viper["expand"]):
        sh = bytearray(be(shadow))
        if n == rw * rh:
            got, overrun = decode_into_shadow(td, expand, data, 0, len(data), sh, 2, 1, rw, rh, 10, chunk)
            assert got == bytes(w.tdelta_decode(data, prev)) and overrun == 0
        elif n >= 0 and len(data) and data[0] <= w.TDELTA_MAX_TABLE:   # the wrong size, decoded anyway
            got, overrun = decode_into_shadow(td, expand, data, 0, len(data), sh, 2, 1, rw, rh, 10, chunk)
            assert len(got) <= 2 * rw * rh and overrun == 0
            outside = np.frombuffer(bytes(sh), ">u2").reshape(8, 10).copy()
            outside[1:1 + rh, 2:2 + rw] = shadow[1:1 + rh, 2:2 + rw]
            assert np.array_equal(outside, shadow)


# ---- the device --------------------------------------------------------------------------------
def v2_rig(**override):
    r = Rig(override=override or None)
    r.dev.feed(w.build_packet(w.HELLO, 0, w.pack_hello(1, 2, 3)))
    info = [w.unpack_info(p) for t, s, p in r.replies() if t == w.INFO]
    r.seq = 0
    return r, info[-1]


def send_frame(r, enc, img, frame_no):
    ef = enc.encode(img)
    for ptype, payload in ef.packets:
        r.dev.feed(r.packet(ptype, payload))
    r.dev.feed(r.packet(w.FRAME_END, w.pack_frame_end(frame_no, ef.crc)))
    return ef


def test_device_with_a_shadow_announces_tdelta_and_draws_it_in_v2():
    r, info = v2_rig()
    assert info["version"] == 2 and info["encodings"] & w.ENCMASK_TDELTA
    H, W = r.gram.shape
    yy, xx = np.mgrid[0:H, 0:W]
    a = (((xx * 31 // W) << 11) | ((yy * 63 // H) << 5) | ((xx + yy) & 3)).astype(np.uint16)
    b = a.copy()
    b[20:200, 30:220] += np.uint16(0x0001)       # a shading step everywhere: TDELTA's case
    b[60:70, 40:50] = 0xF800
    enc = Encoder(W, H, info["max_payload"], info["encodings"], version=2)
    send_frame(r, enc, a, 1)
    ef = send_frame(r, enc, b, 2)
    assert w.ENC_TDELTA in set(ef.table[:, 4].tolist())
    r.flush_bus()
    assert np.array_equal(r.gram, b)
    done = [w.unpack_frame_done(p) for t, s, p in r.replies() if t == w.FRAME_DONE]
    assert done == [(1, zlib.crc32(be(a)), w.DONE_MATCH), (2, zlib.crc32(be(b)), w.DONE_MATCH)]


def test_tdelta_is_refused_in_v1_and_without_a_shadow():
    data = bytes(w.tdelta_encode(px_bytes([1, 2]), px_bytes([0, 0])))
    entry = w.pack_rect_header(0, 0, 2, 1, w.ENC_TDELTA) + data
    r = Rig()
    info = [w.unpack_info(p) for t, s, p in r.hello() if t == w.INFO]
    r.dev.feed(r.packet(w.RECT, entry))          # a v1 session
    errors = [w.unpack_error(p) for t, s, p in r.replies() if t == w.ERROR]
    assert [e[0] for e in errors] == [w.ERR_ENCODING]
    r, info = v2_rig(shadow_framebuffer=False)
    assert not info["encodings"] & w.ENCMASK_TDELTA and info["encodings"] & w.ENCMASK_DELTA
    r.dev.feed(r.packet(w.RECTS, w.pack_rects_entry(0, 0, 2, 1, w.ENC_TDELTA, len(data)) + data))
    errors = [w.unpack_error(p) for t, s, p in r.replies() if t == w.ERROR]
    assert [e[0] for e in errors] == [w.ERR_ENCODING]
    r.flush_bus()
    assert not r.gram.any()


def test_device_reports_a_tdelta_stream_of_the_wrong_size():
    r, _ = v2_rig()
    data = bytes(w.tdelta_encode(px_bytes([1, 2, 3]), px_bytes([0, 0, 0])))
    r.dev.feed(r.packet(w.RECTS, w.pack_rects_entry(0, 0, 2, 2, w.ENC_TDELTA, len(data)) + data))
    code, seq, text = [w.unpack_error(p) for t, s, p in r.replies() if t == w.ERROR][0]
    assert (code, seq) == (w.ERR_RLE, 0) and "TDELTA" in text and "2x2" in text
    r.flush_bus()
    assert not r.gram.any()


def test_encoder_uses_tdelta_only_when_it_may():
    H = W = 32
    rng = np.random.default_rng(4)
    a = (rng.integers(0, 0x10000, (H, W)) & 0xFFE0 | rng.integers(0, 31, (H, W))).astype(np.uint16)
    b = a + np.uint16(1)   # noise (no small steps between neighbours), each pixel one blue step up
    for version, mask, want in ((2, w.ENCMASK_TDELTA, True), (1, w.ENCMASK_TDELTA, False), (2, 0, False)):
        enc = Encoder(W, H, encodings=w.ENCMASK_RAW | w.ENCMASK_RLE | w.ENCMASK_DELTA | mask, version=version)
        enc.encode(a)
        ef = enc.encode(b)
        assert (w.ENC_TDELTA in set(ef.table[:, 4].tolist())) == want
        enc.invalidate()                        # the panel's content unknown: never over it
        assert w.ENC_TDELTA not in set(enc.encode(a).table[:, 4].tolist())
    enc = Encoder(W, H, 2048, version=2)
    enc.encode(a)
    ef = enc.encode(b)
    assert w.ENC_TDELTA in set(ef.table[:, 4].tolist())
    for payload in enc.split(b, w.RECTS, ef.packets[0][1], 64):   # re-cut packets: drawn twice alike
        assert w.ENC_TDELTA not in [e[4] for e in w.rects_entries(payload)]


@pytest.mark.parametrize("name", ["pico-st7789", "esp32s3-st7789"])
def test_shaded_animation_on_the_hostsim_glass_with_tdelta(name, monkeypatch):
    """A moving, dithered shading through SimDisplay (v2, TDELTA negotiated) in two rotations:
    every frame 'match' and the glass CRC equal to the host frame's."""
    import tinygl
    from tinygl.display.sim import SimDisplay

    used = set()
    encode = Encoder.encode

    def spy(self, *args, **kwargs):
        ef = encode(self, *args, **kwargs)
        used.update(ef.table[:, 4].tolist())
        return ef

    monkeypatch.setattr(Encoder, "encode", spy)

    with SimDisplay(name, bytes_per_s=1_000_000, latency_s=0.001) as d:
        assert d.session.version == 2 and d.info["encodings"] & w.ENCMASK_TDELTA
        for rotation in (0, 1):
            if rotation:
                d.set_rotation(rotation)
            H, W = d.height, d.width
            yy, xx = np.mgrid[0:H, 0:W]
            rng = np.random.default_rng(rotation)
            texture = (rng.integers(0, 0x10000, (H, W)) & 0xFFE0).astype(np.uint16)
            thr = ((xx & 3) * 4 + (yy & 3)) / 16.0          # a Bayer-like ordered dither
            for k in range(4):   # a textured surface brightening: dithered blue steps, a moving box
                fb = texture | np.floor(10 + 1.3 * k + 3 * xx / W + thr).astype(np.uint16)
                fb[40:60, 10 + 5 * k:30 + 5 * k] = 0xFFFF
                stats = d.show(fb)
                assert stats["status"] == "match"
                assert tinygl.frame_crc32(d.board.glass()) == tinygl.frame_crc32(fb)
        assert w.ENC_TDELTA in used and not d.session.device_errors
