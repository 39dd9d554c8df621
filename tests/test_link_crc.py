"""FRAME_END's CRC from cached row CRCs (tinygl/link/crc.py) equals zlib.crc32 of the whole frame's
big-endian bytes (an independent reference), whichever rows change, on widths whose rows are not
8-byte multiples and on frames whose rows go through the four-row lanes and the leftover rows."""
import zlib

import numpy as np
from hypothesis import given, settings, strategies as st

from tinygl.link.crc import FrameCRC, row_crc, SLICE


def wire_crc(px: np.ndarray) -> int:
    return zlib.crc32(px.astype(">u2").tobytes())


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 40), st.integers(1, 37), st.lists(st.lists(st.integers(0, 39), max_size=12), min_size=1, max_size=6),
       st.integers(0, 2 ** 32 - 1))
def test_frame_crc_follows_changed_rows(h, w, frames, seed):
    rng = np.random.default_rng(seed)
    px = rng.integers(0, 65536, (h, w)).astype(np.uint16)
    c = FrameCRC(h, w)
    assert c.crc(px) == wire_crc(px)
    for rows in frames:
        for y in rows:
            y %= h
            px[y, int(rng.integers(0, w))] ^= 1 + int(rng.integers(0, 65535))
            c.dirty[y] = True
        assert c.crc(px) == wire_crc(px)


def test_a_row_left_unmarked_is_not_reread():
    """Only marked rows are read: a change in an unmarked row (which the encoder never makes)
    leaves the cached CRC, which proves the cache is what is used."""
    px = np.zeros((8, 16), np.uint16)
    c = FrameCRC(8, 16)
    assert c.crc(px) == wire_crc(px)
    assert not c.dirty.any()
    px[0, 2] = 1   # row 0, unmarked
    assert c.crc(px) == wire_crc(np.zeros((8, 16), np.uint16))
    c.dirty[0] = True
    assert c.crc(px) == wire_crc(px)


def test_row_crc_is_the_raw_register():
    """The register after a row's big-endian bytes from 0, no inversions: zlib.crc32(M, v) inverts v
    before and the result after, so it is ~zlib.crc32(M, 0xFFFFFFFF)."""
    rng = np.random.default_rng(2)
    for w in (1, 3, 4, 5, 250):
        px = rng.integers(0, 65536, (3, w)).astype(np.uint16)
        for y in range(3):
            want = ~zlib.crc32(px[y].astype(">u2").tobytes(), 0xFFFFFFFF) & 0xFFFFFFFF
            assert int(row_crc(px, y, SLICE)) == want
