"""FRAME_END's CRC from cached row CRCs (tinygl/link/crc.py) equals zlib.crc32 of the whole frame
(an independent reference), whichever rows change, on widths whose rows are not 8-byte multiples."""
import zlib

import numpy as np
from hypothesis import given, settings, strategies as st

from tinygl.link.crc import FrameCRC, row_crc, SLICE


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 40), st.integers(1, 37), st.lists(st.lists(st.integers(0, 39), max_size=12), min_size=1, max_size=6),
       st.integers(0, 2 ** 32 - 1))
def test_frame_crc_follows_changed_rows(h, w, frames, seed):
    rng = np.random.default_rng(seed)
    be = rng.integers(0, 256, 2 * h * w).astype(np.uint8)
    c = FrameCRC(h, w)
    assert c.crc(be, h) == zlib.crc32(be.tobytes())
    for rows in frames:
        for y in rows:
            y %= h
            be[2 * w * y + int(rng.integers(0, 2 * w))] ^= 1 + int(rng.integers(0, 255))
            c.dirty[y] = True
        assert c.crc(be, len(set(y % h for y in rows))) == zlib.crc32(be.tobytes())


def test_a_row_left_unmarked_is_not_reread():
    """Only marked rows are read: a change in an unmarked row (which the encoder never makes)
    leaves the cached CRC, which proves the cache is what is used."""
    be = np.zeros(2 * 8 * 16, np.uint8)
    c = FrameCRC(8, 16)
    assert c.crc(be, 8) == zlib.crc32(be.tobytes())   # every row changed: zlib's, rows still marked
    assert c.crc(be, 0) == zlib.crc32(be.tobytes())   # few changed: the marked rows are read
    assert not c.dirty.any()
    be[5] = 1   # row 0, unmarked
    assert c.crc(be, 0) == zlib.crc32(bytes(len(be)))
    c.dirty[0] = True
    assert c.crc(be, 1) == zlib.crc32(be.tobytes())


def test_row_crc_is_the_raw_register():
    """The register after the bytes from 0, no inversions: zlib.crc32(M, v) inverts v before and
    the result after, so it is ~zlib.crc32(M, 0xFFFFFFFF)."""
    data = np.random.default_rng(2).integers(0, 256, 1001).astype(np.uint8)
    for a, b in ((0, 1001), (3, 3), (5, 12), (7, 1000)):
        assert int(row_crc(data, a, b, SLICE)) == ~zlib.crc32(data[a:b].tobytes(), 0xFFFFFFFF) & 0xFFFFFFFF
