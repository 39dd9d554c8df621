"""Delta encoder: bands reconstruct the frame exactly, fit the payload, respect the byte budget."""
import struct
import zlib

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from tinygl.firmware import tglwire
from tinygl.link import codec
from tinygl.link.encoder import Encoder


def paint(panel, frame_bands, max_payload):
    """Apply bands like a device would; check each is inside the panel and within max_payload."""
    h, w = panel.shape
    covered = np.zeros(panel.shape, int)
    for b in frame_bands:
        payload = b.payload()
        assert len(payload) <= max_payload
        x, y, bw, bh, enc = tglwire.unpack_rect_header(payload)
        assert 0 <= x and x + bw <= w and 0 <= y and y + bh <= h and bw > 0 and bh > 0
        panel[y:y + bh, x:x + bw] = codec.decode(enc, payload[tglwire.RECT_HEADER_SIZE:], bw, bh)
        covered[y:y + bh, x:x + bw] += 1
    assert covered.max(initial=0) <= 1, "bands overlap"


def be_crc(a):
    return zlib.crc32(struct.pack(">%dH" % a.size, *a.ravel().tolist()))


def test_one_pixel_change_is_one_solid_band():
    enc = Encoder(32, 16)
    fb = np.zeros((16, 32), np.uint16)
    first = enc.encode(fb)
    assert first.full and len(first.bands) == 1 and first.bands[0].encoding == tglwire.ENC_SOLID
    fb[5, 20] = 0xF800
    f = enc.encode(fb)
    assert not f.full
    assert [(b.x, b.y, b.w, b.h, b.encoding, b.data) for b in f.bands] == [(20, 5, 1, 1, 2, b"\xf8\x00")]
    assert f.wire_bytes == 14 + 9 + 2
    assert f.crc == be_crc(fb)
    assert enc.encode(fb).bands == []


def test_noise_full_frame_is_raw_bands_of_whole_rows():
    rng = np.random.default_rng(3)
    fb = rng.integers(0, 65536, (240, 240), dtype=np.uint16)
    enc = Encoder(240, 240, max_payload=2048)
    f = enc.encode(fb)
    rows = (2048 - 9) // 480  # 4 rows per band
    assert all(b.encoding == tglwire.ENC_RAW for b in f.bands)
    assert len(f.bands) == 240 // rows
    assert f.wire_bytes == 60 * 23 + 115200
    panel = np.zeros_like(fb)
    paint(panel, f.bands, 2048)
    assert np.array_equal(panel, fb)


frames = st.lists(st.tuples(st.integers(0, 47), st.integers(0, 39), st.integers(1, 30), st.integers(1, 30),
                            st.sampled_from([0, 0x001F, 0xFFFF, -1])), min_size=1, max_size=6)


@settings(max_examples=40, deadline=None)
@given(st.lists(frames, min_size=1, max_size=5), st.sampled_from([40, 100, 2048]),
       st.sampled_from([7, 3, 1]))
def test_bands_reconstruct_every_frame(seq, max_payload, encodings):
    rng = np.random.default_rng(0)
    enc = Encoder(48, 40, max_payload=max_payload, encodings=encodings)
    panel = np.full((40, 48), 0x1234, np.uint16)  # unknown content before the first frame
    fb = np.zeros((40, 48), np.uint16)
    for edits in seq:
        for x, y, w, h, c in edits:
            blk = fb[y:y + h, x:x + w]
            blk[...] = rng.integers(0, 4, blk.shape) * 0x0841 if c < 0 else c
        f = enc.encode(fb)
        if not encodings & tglwire.ENCMASK_RLE:
            assert all(b.encoding != tglwire.ENC_RLE for b in f.bands)
        if not encodings & tglwire.ENCMASK_SOLID:
            assert all(b.encoding != tglwire.ENC_SOLID for b in f.bands)
        paint(panel, f.bands, max_payload)
        assert np.array_equal(panel, fb)
        assert f.crc == be_crc(fb)


def test_budget_defers_and_catches_up_oldest_first():
    rng = np.random.default_rng(5)
    enc = Encoder(64, 64, max_payload=512)
    panel = np.zeros((64, 64), np.uint16)
    fb = rng.integers(0, 65536, (64, 64), dtype=np.uint16)
    budget = 2000
    f = enc.encode(fb, budget=budget)
    paint(panel, f.bands, 512)
    assert f.deferred > 0 and f.wire_bytes <= budget
    assert f.crc == be_crc(panel)  # the CRC is of what the panel should now show
    # keep changing the top rows every frame: the deferred bottom must still arrive
    for n in range(1, 30):
        fb[0:4, :] = rng.integers(0, 65536, (4, 64), dtype=np.uint16)
        f = enc.encode(fb, budget=budget)
        assert f.wire_bytes <= budget
        paint(panel, f.bands, 512)
        assert f.crc == be_crc(panel)
        if np.array_equal(panel[4:], fb[4:]):
            break
    # 60 rows below of raw noise = 7680 bytes + overhead: at ~2000 bytes per frame -> within ~6 frames
    assert n <= 7
    f = enc.encode(fb)  # unlimited: everything left goes out
    paint(panel, f.bands, 512)
    assert np.array_equal(panel, fb) and f.deferred == 0


def test_invalidate_forces_full_refresh():
    enc = Encoder(16, 8)
    fb = np.arange(128, dtype=np.uint16).reshape(8, 16)
    enc.encode(fb)
    assert enc.encode(fb).bands == []
    enc.invalidate()
    f = enc.encode(fb)
    panel = np.zeros_like(fb)
    paint(panel, f.bands, 2048)
    assert f.full and np.array_equal(panel, fb)


def test_bad_frames_are_rejected_clearly():
    enc = Encoder(16, 8)
    with pytest.raises(ValueError, match="16x8"):
        enc.encode(np.zeros((16, 8), np.uint16))
    with pytest.raises(TypeError, match="uint16"):
        enc.encode(np.zeros((8, 16), np.float32))
    with pytest.raises(TypeError):
        enc.encode([[0] * 16] * 8)


DIGEST_SCRIPT = """
import hashlib, numpy as np
from tinygl.link.encoder import Encoder
rng = np.random.default_rng(7)
enc = Encoder(64, 48, max_payload=300)
fb = np.zeros((48, 64), np.uint16)
h = hashlib.sha256()
for k in range(4):
    fb[k * 9:k * 9 + 12, 5:40] = rng.integers(0, 3, (12, 35)) * 0x1111
    fb[40:, k::4] = 0xF800
    f = enc.encode(fb, budget=900 if k == 2 else None)
    for b in f.bands:
        h.update(b.payload())
    h.update(f.crc.to_bytes(4, "little"))
print(h.hexdigest())
"""


def test_same_bytes_with_and_without_jit():
    import os
    import subprocess
    import sys
    out = {}
    for jit in ("0", "1"):
        env = dict(os.environ, NUMBA_DISABLE_JIT=jit)
        out[jit] = subprocess.run([sys.executable, "-c", DIGEST_SCRIPT], env=env, capture_output=True,
                                  text=True, check=True, timeout=120).stdout.strip()
    assert out["0"] == out["1"] and len(out["0"]) == 64


def test_dearer_packets_mean_fewer_larger_rectangles():
    rng = np.random.default_rng(11)
    prev = np.zeros((64, 96), np.uint16)
    fb = prev.copy()
    ys, xs = rng.integers(0, 64, 60), rng.integers(0, 96, 60)
    fb[ys, xs] = 0xFFFF  # 60 scattered pixels
    counts = {}
    for cost in (23, 400):
        enc = Encoder(96, 64)
        enc.encode(prev)
        enc.packet_cost = cost
        f = enc.encode(fb)
        panel = prev.copy()
        paint(panel, f.bands, 2048)
        assert np.array_equal(panel, fb)
        counts[cost] = (len(f.bands), f.wire_bytes)
    assert counts[400][0] < counts[23][0]


def test_v1_packets_are_each_bands_rect_payload():
    """The compiled packing of v1 RECT payloads gives each band's header and data (Band.payload,
    built with struct) in order."""
    rng = np.random.default_rng(4)
    enc = Encoder(64, 48, max_payload=300)
    fb = rng.integers(0, 4, (48, 64)).astype(np.uint16) * 0x0841
    enc.encode(np.zeros((48, 64), np.uint16))
    f = enc.encode(fb)
    assert len(f.bands) > 3
    assert f.packets == [(tglwire.RECT, b.payload()) for b in f.bands]
    assert [p for _, p in f.packets] == f.payloads()
