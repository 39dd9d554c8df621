"""HDELTA (encoding 5, Huffman-coded steps from the pixel 1 or 2 before): the reference codec in
firmware/tglwire.py against a stream written out by hand, the numba encoder against the
reference, the firmware decoders (portable and viper, under CPython) against the reference on
host-made and hostile streams with their writes bounded, the device's announcement and errors,
and the band encoder choosing it for a dithered gradient."""
from __future__ import annotations

import functools
import zlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from firmware_fakes import Board, Firmware
from test_delta import pixel_walks, px_bytes
from test_firmware_device import be
from test_tdelta import GUARD, guarded_expand, v2_rig
from tinygl.firmware import tglwire as w
from tinygl.hostsim.micropython import ptr8, ptr16, ptr32
from tinygl.link import bands, codec
from tinygl.link.encoder import Encoder

# 11 pixels, lag 1: four symbols of 2 bits each, canonical by symbol: 0x53 (+1 blue) 00,
# 0x56 (+1 green) 01, escape 10, a run of 4 11
HAND_PIXELS = [0xF800, 0xF801, 0xF802, 0xF802, 0xF802, 0xF802, 0xF802, 0xF822, 0x0001, 0x0002, 0x0022]
HAND_BITS = ("10" + format(0xF800, "016b") + "00" + "00" + "11" + "01" + "10" + format(0x0001, "016b")
             + "00" + "01")


def bits_to_bytes(bits: str) -> bytes:
    bits += "0" * (-len(bits) % 8)
    return bytes(int(bits[i:i + 8], 2) for i in range(0, len(bits), 8))


HAND_STREAM = bytes([1, 0, 4, 0, 0, 0, 0, 0, 0, 0x53, 0x56, 0x80, 0x81]) + bits_to_bytes(HAND_BITS)


def test_a_stream_written_by_hand():
    assert bytes(w.hdelta_encode(px_bytes(HAND_PIXELS))) == HAND_STREAM
    assert bytes(w.hdelta_decode(HAND_STREAM, 11)) == px_bytes(HAND_PIXELS)
    assert codec.hdelta_encode(np.array(HAND_PIXELS, np.uint16)) == HAND_STREAM
    fw = Firmware(Board(0, 0))
    hd = fw.module("hdelta")
    assert hd.SELFTEST_SRC == HAND_STREAM and hd.EMITTER == "portable"


def test_lag_two_follows_a_two_pixel_dither():
    """A 2-pixel dither pattern stepping by one blue every other pixel: from the pixel 2 before
    that is one symbol (1 bit a pixel), from the left neighbour two alternating ones."""
    px = []
    for i in range(64):
        px.append((0x0800 if i % 2 else 0) + i // 2)
    data = bytes(w.hdelta_encode(px_bytes(px)))
    assert data[0] == 2
    assert bytes(w.hdelta_decode(data, 64)) == px_bytes(px)


@pytest.mark.parametrize("data, why", [
    (b"", "header"), (b"\x03" + bytes(8) + b"\x00" * 2, "lag"),
    (b"\x01\x03" + bytes(7) + b"\x52\x53\x54\x00", "overfull"),         # 3 codes of 1 bit
    (b"\x01\x01" + bytes(7) + b"\x87\x00", "range"),                    # symbol 135
    (b"\x01\x01" + bytes(7), "cut off"),                                # symbols missing
    (HAND_STREAM[:-1], "run past"), (HAND_STREAM + b"\x00", "after its last code"),
    (b"\x01\x01" + bytes(7) + b"\x86\x00", "rectangle"),                # a run of 128 in 11 pixels
    (b"\x01\x00\x01" + bytes(6) + b"\x52\xff", "not assigned"),          # code 11 unused
])
def test_reference_rejects_bad_streams(data, why):
    with pytest.raises(ValueError, match=why):
        w.hdelta_decode(data, 11)


@settings(max_examples=60, deadline=None)
@given(pixel_walks(), st.integers(1, 7))
def test_numba_encoder_is_the_reference(pixels, rows):
    rows = min(rows, len(pixels))
    block = np.array(pixels[:len(pixels) // rows * rows], np.uint16).reshape(rows, -1)
    ref = bytes(w.hdelta_encode(codec.raw_bytes(block)))
    assert codec.hdelta_encode(block) == ref
    for lag in (1, 2):
        assert codec.hdelta_encode(block, lag) == bytes(w.hdelta_encode(codec.raw_bytes(block), lag))
    assert np.array_equal(codec.decode(w.ENC_HDELTA, ref, block.shape[1], block.shape[0]), block)


def test_numba_encoder_never_writes_past_a_short_buffer():
    px = np.random.default_rng(1).integers(0, 0x10000, 300).astype(np.uint16)
    out = np.full(400, GUARD, np.uint8)
    n = codec.hdelta_encode_into(px, out[:200])
    assert n == 201 and (out[200:] == GUARD).all()


# ---- firmware decoders -------------------------------------------------------------------------
@functools.cache
def decoders():
    """The portable hdelta module and hdelta_fast.py run under CPython with hostsim's viper
    pointer stand-ins (the MicroPython unix-port test runs it for real), loaded once."""
    fw = Firmware(Board(0, 0))
    hd = fw.module("hdelta")
    path = hd.__file__.replace("hdelta.py", "hdelta_fast.py")
    ns = {"__builtins__": fw.builtins, "ptr8": ptr8, "ptr16": ptr16, "ptr32": ptr32}
    exec(compile(open(path).read(), path, "exec"), ns)
    return hd, ns


def decode(hd, fns, data, npx, chunk):
    """(header ok, stream ok, bytes decoded, bytes written past a chunk) with fns = (check, expand, fill)."""
    check, expand, fill = fns
    st_, table = hd.new_state(), hd.new_table()
    saved, hd.fill = hd.fill, fill
    try:
        if not hd.start(st_, table, data, 3, len(data), npx):
            return False, False, b"", 0
    finally:
        hd.fill = saved
    ok = bool(check(data, st_, table))
    buf = bytearray(chunk + 8)
    out = bytearray()
    overrun = 0
    while True:
        k, over = guarded_expand(expand, data, buf, chunk, st_, table)
        overrun += over
        if not k:
            break
        out += buf[:k]
    return True, ok, bytes(out), overrun


def hostile(rng, data: bytes) -> bytes:
    """A host stream damaged: bytes flipped, cut or appended, or its codes replaced by noise."""
    kind = int(rng.integers(0, 4))
    b = bytearray(data)
    if kind == 0:
        for _ in range(int(rng.integers(1, 4))):
            b[int(rng.integers(0, len(b)))] ^= int(rng.integers(1, 256))
    elif kind == 1:
        b = b[:int(rng.integers(0, len(b)))]
    elif kind == 2:
        b += bytes(rng.integers(0, 256, int(rng.integers(1, 5)), dtype=np.uint8))
    else:
        head = w.HDELTA_HEADER + sum(b[1:w.HDELTA_HEADER])
        b = b[:head] + bytes(rng.integers(0, 256, int(rng.integers(0, 40)), dtype=np.uint8))
    return bytes(b)


def random_pixels(rng) -> np.ndarray:
    n = int(rng.integers(1, 120))
    if rng.random() < 0.3:
        return rng.integers(0, 0x10000, n).astype(np.uint16)
    steps = np.array(w.DELTA_SINGLE, np.uint16)[rng.choice([0x52, 0x52, 0x53, 0x51, 0x56, 0x4E, 0x72, 0x12], n)]
    px = np.cumsum(steps, dtype=np.uint16)
    px[rng.random(n) < 0.03] = rng.integers(0, 0x10000)
    return px


@pytest.mark.parametrize("seed", [1, 2])
def test_portable_and_viper_decoders_match_the_reference(seed):
    """Host streams and damaged ones: the portable and viper loops agree on which they accept,
    accept exactly what the reference decodes, decode it alike in any chunk size, and never
    write past their chunk or decode more than the rectangle, accepted or not."""
    hd, viper = decoders()
    rng = np.random.default_rng(seed)
    accepted = 0
    for i in range(400):
        px = random_pixels(rng)
        data = codec.hdelta_encode(px)
        if i % 2:
            data = hostile(rng, data)
        npx = len(px)
        try:
            want = bytes(w.hdelta_decode(data, npx))
        except ValueError:
            want = None
        chunk = int(rng.choice([4, 6, 10, 64, 1024]))
        results = [decode(hd, fns, b"\x07" * 3 + data, npx, chunk)
                   for fns in ((hd._check, hd._expand, hd._fill), (viper["check"], viper["expand"], viper["fill"]))]
        assert results[0] == results[1]
        head_ok, ok, got, overrun = results[0]
        assert overrun == 0 and len(got) <= 2 * npx
        assert (head_ok and ok) == (want is not None)
        if want is not None:
            assert got == want
            accepted += 1
    assert accepted > 200


# ---- the device and the encoder -----------------------------------------------------------------
def dithered(h: int, wd: int, phase: int = 0) -> np.ndarray:
    """A diagonal gradient through the 4x4 ordered dither tinygl uses: DELTA's nibbles miss it."""
    from tinygl.pipeline.ops import BAYER4
    y, x = np.mgrid[0:h, 0:wd]
    v = (x + y + phase) * 4 + BAYER4[y & 3, x & 3]
    r, g, b = (v // 16) % 32, (v // 8) % 64, (v // 24) % 32
    return ((r << 11) | (g << 5) | b).astype(np.uint16)


def test_only_a_board_that_enables_hdelta_announces_and_decodes_it():
    r, info = v2_rig()                                  # pico-st7789: no heap to spare
    assert not info["encodings"] & w.ENCMASK_HDELTA and "hdelta" not in r.fw.modules   # not even imported
    r.dev.feed(r.packet(w.RECT, w.pack_rect_header(3, 4, 4, 3, w.ENC_HDELTA) + HAND_STREAM))
    assert [w.unpack_error(p)[0] for t, s, p in r.replies() if t == w.ERROR] == [w.ERR_ENCODING]
    r, info = v2_rig(hdelta=True)
    assert info["encodings"] & w.ENCMASK_HDELTA


def test_device_draws_hdelta_frames_the_encoder_makes():
    r, info = v2_rig(hdelta=True)
    H, W = r.gram.shape
    mask = info["encodings"] & ~w.ENCMASK_TDELTA
    enc = Encoder(W, H, info["max_payload"], mask, version=2)
    for k, img in enumerate((dithered(H, W), dithered(H, W, 7)), start=1):
        ef = enc.encode(img)
        assert w.ENC_HDELTA in set(ef.table[:, 4].tolist())
        for ptype, payload in ef.packets:
            r.dev.feed(r.packet(ptype, payload))
        r.dev.feed(r.packet(w.FRAME_END, w.pack_frame_end(k, ef.crc)))
        r.flush_bus()
        assert np.array_equal(r.gram, img)
        done = [w.unpack_frame_done(p) for t, s, p in r.replies() if t == w.FRAME_DONE]
        assert done == [(k, zlib.crc32(be(img)), w.DONE_MATCH)]


def test_device_reports_a_bad_hdelta_stream_and_draws_nothing():
    r, _ = v2_rig(hdelta=True)
    r.flush_bus()
    r.gram[:] = 0
    for data in (HAND_STREAM[:-1], b"\x05" + HAND_STREAM[1:], HAND_STREAM):
        r.dev.feed(r.packet(w.RECT, w.pack_rect_header(3, 4, 4, 3, w.ENC_HDELTA) + data))  # 12 pixels, not 11
    errors = [w.unpack_error(p) for t, s, p in r.replies() if t == w.ERROR]
    assert [e[0] for e in errors] == [w.ERR_RLE] * 3 and "4x3" in errors[0][2]
    r.flush_bus()
    assert not r.gram.any()


def test_bands_pick_hdelta_for_a_dithered_gradient_and_reconstruct():
    frame = dithered(64, 240)
    h, wd = frame.shape
    out = np.empty(3 * h * wd + bands.OUT_SLACK, np.uint8)
    tab = np.empty((h * wd + 1, 7), np.int64)
    rects = np.array([[0, 0, wd - 1, h - 1]], np.int32)
    sizes = {}
    for use_hdelta in (False, True):
        nb, used = bands.encode_rects(frame, rects, 2039, True, True, out, tab, True, bands.NO_PREV, False, use_hdelta)
        got = np.zeros_like(frame)
        for x, y, bw, bh, enc, off, n in tab[:nb].tolist():
            got[y:y + bh, x:x + bw] = codec.decode(enc, out[off:off + n].tobytes(), bw, bh)
        assert np.array_equal(got, frame)
        sizes[use_hdelta] = used
        assert (w.ENC_HDELTA in set(tab[:nb, 4].tolist())) == use_hdelta
    assert sizes[True] < 0.7 * sizes[False]
