"""tinygl.link.codec against the reference codec in firmware/tglwire.py."""
import struct

import numpy as np
from hypothesis import given, settings, strategies as st
from hypothesis.extra.numpy import arrays

from tinygl.firmware import tglwire
from tinygl.link import codec

# few distinct colours so runs of every length (including > 129) occur
blocks = st.tuples(st.integers(1, 12), st.integers(1, 40)).flatmap(
    lambda hw: arrays(np.uint16, hw, elements=st.sampled_from([0, 1, 0xF800, 0xFFFF])))


def test_raw_is_big_endian():
    b = np.array([[0x1234, 0xABCD]], dtype=np.uint16)
    assert codec.raw_bytes(b) == struct.pack(">HH", 0x1234, 0xABCD)


@settings(max_examples=150, deadline=None)
@given(blocks)
def test_rle_matches_reference(block):
    ref = bytes(tglwire.rle_encode(codec.raw_bytes(block)))
    assert codec.rle_encode(block) == ref
    assert codec.rle_size(block) == len(ref)
    assert np.array_equal(codec.decode(tglwire.ENC_RLE, ref, block.shape[1], block.shape[0]), block)


def test_rle_long_runs_and_noise():
    rng = np.random.default_rng(1)
    noise = rng.integers(0, 65536, size=(7, 300), dtype=np.uint16)
    flat = np.full((5, 400), 0x07E0, dtype=np.uint16)
    for block in (noise, flat, noise[:, ::3]):
        assert codec.rle_encode(block) == bytes(tglwire.rle_encode(codec.raw_bytes(block)))
    assert codec.rle_size(flat) == 3 * 16  # 2000 pixels = 15 runs of 129 + one of 65


def test_solid_decode():
    assert codec.decode(tglwire.ENC_SOLID, b"\xf8\x1f", 2, 1).tolist() == [[0xF81F, 0xF81F]]
