"""DELTA (encoding 3): the reference codec in firmware/tglwire.py against hand arithmetic, the
numba encoder against the reference, the band encoder's choice, and the firmware decoders
(portable and viper, under CPython) drawing DELTA rectangles with a matching frame CRC."""
from __future__ import annotations

import functools
import zlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tinygl.firmware import tglwire as w
from firmware_fakes import Board, Firmware, decode_in_chunks
from tinygl.hostsim.micropython import ptr8, ptr16, ptr32
from test_firmware_device import Rig, be
from tinygl.link import bands, codec


def rgb(r: int, g: int, b: int) -> int:
    return (r << 11) | (g << 5) | b


def px_bytes(pixels) -> bytes:
    return b"".join(int(p).to_bytes(2, "big") for p in pixels)


@st.composite
def pixel_walks(draw, max_len=300):
    """Pixel sequences like shaded rows: small per-channel steps (clamped at the channel limits),
    repeats, and the odd jump to any colour."""
    r, g, b = draw(st.integers(0, 31)), draw(st.integers(0, 63)), draw(st.integers(0, 31))
    out = []
    for _ in range(draw(st.integers(1, max_len // 4))):
        kind = draw(st.sampled_from(["step", "step", "step", "repeat", "jump"]))
        if kind == "step":
            for _ in range(draw(st.integers(1, 8))):
                r = min(31, max(0, r + draw(st.integers(-3, 2))))
                g = min(63, max(0, g + draw(st.integers(-5, 4))))
                b = min(31, max(0, b + draw(st.integers(-3, 2))))
                out.append(rgb(r, g, b))
        elif kind == "repeat":
            out.extend([rgb(r, g, b)] * draw(st.integers(1, 140)))
        else:
            v = draw(st.integers(0, 0xFFFF))
            r, g, b = v >> 11, (v >> 5) & 63, v & 31
            out.append(v)
    return out


# ---- the format, by hand -------------------------------------------------------------------------
def test_decode_every_operation_by_hand():
    data = bytes([0xC0, 0x12, 0x34,   # literal: 0x1234 = (r 2, g 17, b 20)
                  0x7C,               # 0b0_11_111_00: (+1, +3, -2) -> (3, 20, 18)
                  0x82,               # repeat 3
                  0xE0, 0x36,         # one nibble byte: 3 = (0, +1, 0), 6 = (-1, 0, 0)
                  0xC1, 0xFF, 0xFF, 0x00, 0x00])
    want = ([0x1234] + [rgb(3, 20, 18)] * 4 + [rgb(3, 21, 18), rgb(2, 21, 18), 0xFFFF, 0x0000])
    assert bytes(w.delta_decode(data, 9)) == px_bytes(want)


def test_predictor_starts_black_and_encoder_choices_by_hand():
    assert bytes(w.delta_encode(px_bytes([0, 0, 0]))) == b"\x82"            # repeat of the start colour
    assert bytes(w.delta_encode(px_bytes([rgb(1, 3, 1)]))) == bytes([0b0_11_111_11])
    assert bytes(w.delta_encode(px_bytes([0xF800, 0x07E0]))) == b"\xc1\xf8\x00\x07\xe0"
    # four pixels of nibble steps (+b, +g, (+r+g), -r-g-b) from black: one nibble run of 2 bytes
    seq = [rgb(0, 0, 1), rgb(0, 1, 1), rgb(1, 2, 1), rgb(0, 1, 0)]
    assert bytes(w.delta_encode(px_bytes(seq))) == bytes([0xE1, 0x13, 0x9E])
    # three such pixels are no cheaper as nibbles: three single-step bytes
    assert len(w.delta_encode(px_bytes(seq[:3]))) == 3
    # 64 equal pixels are one repeat byte; the 65th is one zero-step byte 0b0_10_100_10
    assert bytes(w.delta_encode(px_bytes([0] * 65))) == b"\xbf\x52"


def test_steps_never_wrap_between_channels():
    # blue 31 -> 0 with red +1 is not a small step, although the 16-bit values are neighbours
    a, b = rgb(0, 0, 31), rgb(0, 1, 0)
    assert w.delta_code(a, b) == -1
    data = w.delta_encode(px_bytes([a, b]))
    assert data[0] == 0xC1 and bytes(w.delta_decode(data, 2)) == px_bytes([a, b])
    assert w.delta_code(rgb(31, 63, 31), rgb(31, 63, 31)) == 0b0_10_100_10


@pytest.mark.parametrize("data,npx", [
    (b"\xc1\x12\x34", 2),          # literal cut off
    (b"\xe1\x11", 4),              # nibble run cut off
    (b"\x82", 2),                  # decodes to 3 pixels, 2 wanted
    (b"\x81", 3),                  # decodes to 2 pixels, 3 wanted
])
def test_reference_decoder_rejects_bad_streams(data, npx):
    with pytest.raises(ValueError):
        w.delta_decode(data, npx)


@settings(max_examples=60, deadline=None)
@given(pixel_walks())
def test_reference_round_trip_and_size_bound(pixels):
    raw = px_bytes(pixels)
    data = w.delta_encode(raw)
    assert bytes(w.delta_decode(data, len(pixels))) == raw
    n = len(pixels)
    assert len(data) <= 2 * n + n // 32 + 2  # a literal of 32 pixels costs 65 bytes, the worst case


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(0, 0xFFFF), min_size=1, max_size=200))
def test_reference_round_trip_noise(pixels):
    raw = px_bytes(pixels)
    assert bytes(w.delta_decode(w.delta_encode(raw), len(pixels))) == raw


# ---- host numba encoder --------------------------------------------------------------------------
@settings(max_examples=60, deadline=None)
@given(pixel_walks(), st.integers(1, 7))
def test_numba_encoder_matches_reference(pixels, rows):
    rows = min(rows, len(pixels))
    block = np.array(pixels[:len(pixels) // rows * rows], np.uint16).reshape(rows, -1)
    ref = bytes(w.delta_encode(codec.raw_bytes(block)))
    assert codec.delta_encode(block) == ref
    assert codec.delta_len(block.reshape(-1)) == len(ref)
    assert np.array_equal(codec.decode(w.ENC_DELTA, ref, block.shape[1], block.shape[0]), block)


def shaded(h: int = 240, wd: int = 240) -> np.ndarray:
    """A smoothly shaded, 2x2-dithered gradient: RLE finds almost no runs in it."""
    y, x = np.mgrid[0:h, 0:wd]
    r = np.clip(x * 31 // (wd - 1) + ((x + y) & 1), 0, 31)
    g = np.clip(y * 63 // (h - 1) + (x & 1), 0, 63)
    b = np.clip((x + y) * 31 // (h + wd - 2) + (y & 1), 0, 31)
    return ((r << 11) | (g << 5) | b).astype(np.uint16)


def encode_bands(frame, room, use_rle=True, use_delta=True):
    h, wd = frame.shape
    out = np.empty(3 * h * wd + 16, np.uint8)
    tab = np.empty((h * wd + 1, 7), np.int64)
    rects = np.array([[0, 0, wd - 1, h - 1]], np.int32)
    nb, used = bands.encode_rects(frame, rects, room, use_rle, True, out, tab, use_delta, bands.NO_PREV, False, False)
    return tab[:nb].copy(), out[:used].tobytes()


def reconstruct(frame_shape, table, data):
    got = np.zeros(frame_shape, np.uint16)
    for x, y, wd, h, enc, off, n in table.tolist():
        got[y:y + h, x:x + wd] = codec.decode(enc, data[off:off + n], wd, h)
    return got


@pytest.mark.parametrize("room", [64, 500, 2039])
def test_bands_pick_delta_for_shading_and_reconstruct(room):
    frame = shaded()
    frame[100:140, :] = (np.arange(240) // 8 % 2 * 0xF81F).astype(np.uint16)  # big jumps: RLE territory
    table, data = encode_bands(frame, room)
    assert np.array_equal(reconstruct(frame.shape, table, data), frame)
    assert all(n <= room for n in table[:, 6].tolist())
    encs = set(table[:, 4].tolist())
    assert w.ENC_DELTA in encs and w.ENC_RLE in encs
    without, _ = encode_bands(frame, room, use_delta=False)
    assert w.ENC_DELTA not in set(without[:, 4].tolist())
    assert table[:, 6].sum() < 0.6 * without[:, 6].sum()
    only, odata = encode_bands(frame, room, use_rle=False)
    assert w.ENC_RLE not in set(only[:, 4].tolist())
    assert np.array_equal(reconstruct(frame.shape, only, odata), frame)


# ---- firmware decoders ---------------------------------------------------------------------------
def viper_delta(fw):
    """delta_fast.py executed under CPython with hostsim's viper pointer stand-ins (ptr8/16/32
    with the widths and little-endian layout of the boards): checks the viper code's logic."""
    path = fw.module("delta").__file__.replace("delta.py", "delta_fast.py")
    ns = {"__builtins__": fw.builtins, "ptr8": ptr8, "ptr16": ptr16, "ptr32": ptr32}
    exec(compile(open(path).read(), path, "exec"), ns)
    return ns


@functools.cache
def firmware_delta():
    """The portable delta module and its viper twin, loaded once for the property tests (pure
    functions of their arguments; loading the firmware per example cost most of their time)."""
    fw = Firmware(Board(0, 0))
    return fw.module("delta"), viper_delta(fw)


@settings(max_examples=60, deadline=None)
@given(pixel_walks(), st.sampled_from([4, 6, 10, 64, 1024]))
def test_firmware_decoders_match_the_reference(pixels, chunk):
    delta, viper = firmware_delta()
    raw = px_bytes(pixels)
    data = b"\x00\x00\x00" + bytes(w.delta_encode(raw))   # the stream starts at an offset, as in a RECT
    for count, expand in ((delta.count, delta.expand), (viper["count"], viper["expand"])):
        assert count(data, 3, len(data)) == len(pixels)
        st_ = delta.new_state()
        delta.start(st_, 3, len(data))
        assert decode_in_chunks(expand, data, st_, chunk) == raw
    assert delta.EMITTER == "portable"


def test_firmware_count_rejects_cut_streams():
    delta, viper = firmware_delta()
    for count in (delta.count, viper["count"]):
        for data in (b"\xc1\x12\x34", b"\xe1\x11", b"\x7f\xc0\x12"):
            assert count(data, 0, len(data)) == -1
        assert count(b"\x7f\xbf\xc0\x12\x34\xe0\x00", 0, 7) == 1 + 64 + 1 + 2


def test_device_announces_delta_and_draws_delta_frames():
    r = Rig()
    info = [w.unpack_info(p) for t, s, p in r.replies() if t == w.INFO]
    assert info[0]["encodings"] & w.ENCMASK_DELTA
    r.hello()
    a = shaded()
    b = a.copy()
    b[50:90, 60:200] = shaded(40, 140)[::-1, ::-1]
    stream = bytearray()
    crcs = []
    used = set()
    for n, img in enumerate((a, b), 1):
        table, data = encode_bands(img, 2039)
        used |= set(table[:, 4].tolist())
        for x, y, wd, h, enc, off, ln in table.tolist():
            stream += r.packet(w.RECT, w.pack_rect_header(x, y, wd, h, enc) + data[off:off + ln])
        crcs.append(zlib.crc32(be(img)))
        stream += r.packet(w.FRAME_END, w.pack_frame_end(n, crcs[-1]))
    assert w.ENC_DELTA in used
    for i in range(0, len(stream), 777):
        r.dev.feed(stream[i:i + 777])
    r.flush_bus()
    assert np.array_equal(r.gram, b)
    done = [w.unpack_frame_done(p) for t, s, p in r.replies() if t == w.FRAME_DONE]
    assert done == [(1, crcs[0], w.DONE_MATCH), (2, crcs[1], w.DONE_MATCH)]


def test_device_reports_a_delta_stream_of_the_wrong_size():
    r = Rig()
    r.hello()
    data = bytes(w.delta_encode(px_bytes([1, 2, 3])))
    r.dev.feed(r.packet(w.RECT, w.pack_rect_header(0, 0, 2, 2, w.ENC_DELTA) + data))
    rep = r.replies()
    code, seq, text = w.unpack_error([p for t, s, p in rep if t == w.ERROR][0])
    assert (code, seq) == (w.ERR_RLE, 0) and "DELTA" in text and "2x2" in text
    assert [w.unpack_ack(p) for t, s, p in rep if t == w.ACK] == [(1, r.dev.window)]
    r.flush_bus()
    assert not r.gram.any()   # nothing drawn


@pytest.mark.parametrize("name", ["pico-st7789", "esp32s3-st7789"])
def test_delta_frames_show_on_the_hostsim_glass_in_every_rotation(name):
    from tinygl.hostsim.board import SimBoard

    with SimBoard(name, seed=2) as board:
        assert board.infos[-1]["encodings"] & w.ENCMASK_DELTA
        seq = 0

        def send(ptype, payload):
            nonlocal seq
            board.feed(w.build_packet(ptype, seq, payload))
            seq += 1

        board.feed(w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 7)))
        for r in range(4):
            send(w.ROTATION, bytes([r]))
            wd, h = board.infos[-1]["width"], board.infos[-1]["height"]
            fb = shaded(h, wd)
            table, data = encode_bands(fb, 2039)
            assert set(table[:, 4].tolist()) == {w.ENC_DELTA}
            for x, y, bw, bh, enc, off, ln in table.tolist():
                send(w.RECT, w.pack_rect_header(x, y, bw, bh, enc) + data[off:off + ln])
            send(w.FRAME_END, w.pack_frame_end(r, zlib.crc32(be(fb))))
            assert board.frames_done[-1][2] == w.DONE_MATCH
            np.testing.assert_array_equal(board.glass(), fb)


@settings(max_examples=80, deadline=None)
@given(st.binary(min_size=1, max_size=120), st.sampled_from([4, 8, 1024]))
def test_any_well_formed_stream_decodes_alike_everywhere(data, chunk):
    """Streams the host never makes (steps that wrap, repeats at the start) still decode the same
    in the reference, the portable and the viper decoder: one definition of the format."""
    delta, viper = firmware_delta()
    n = delta.count(data, 0, len(data))
    assert viper["count"](data, 0, len(data)) == n
    if n < 0:
        with pytest.raises(ValueError, match="overruns"):
            w.delta_decode(data, 100000)
        return
    want = bytes(w.delta_decode(data, n))
    for expand in (delta.expand, viper["expand"]):
        st_ = delta.new_state()
        delta.start(st_, 0, len(data))
        buf = bytearray(chunk)
        out = bytearray()
        while True:
            k = expand(data, memoryview(buf), st_)
            if not k:
                break
            out += buf[:k]
        assert bytes(out) == want


@functools.cache
def garbage_rig() -> Rig:
    """One handshaken device for every garbage example (a Rig costs about 0.25 s to build): each
    example is the next RECT of the same session, so the ACK checks the device kept counting."""
    r = Rig()
    r.hello()
    return r


@settings(max_examples=40, deadline=None)
@given(st.binary(max_size=40), st.integers(1, 6), st.integers(1, 6))
def test_device_survives_garbage_delta_payloads(data, rw, rh):
    r = garbage_rig()
    r.gram[:] = 0            # what the previous example drew (inside its rectangle) is forgotten
    r.dev.feed(r.packet(w.RECT, w.pack_rect_header(3, 4, rw, rh, w.ENC_DELTA) + data))
    rep = r.replies()
    assert [w.unpack_ack(p) for t, s, p in rep if t == w.ACK] == [(r.seq, r.dev.window)]
    errors = [w.unpack_error(p) for t, s, p in rep if t == w.ERROR]
    r.flush_bus()
    if errors:   # a stream of the wrong size: reported, nothing drawn
        assert [e[0] for e in errors] == [w.ERR_RLE] and not r.gram.any()
    else:        # the right size: exactly the reference's pixels, inside the rectangle only
        want = np.frombuffer(bytes(w.delta_decode(data, rw * rh)), ">u2").reshape(rh, rw)
        assert np.array_equal(r.gram[4:4 + rh, 3:3 + rw], want)
        outside = r.gram.copy()
        outside[4:4 + rh, 3:3 + rw] = 0
        assert not outside.any()
