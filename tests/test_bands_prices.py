"""The encoder's one-pass prices (tinygl/link/prices.py): every stream the encoder chooses from
them decodes, with the reference decoders of firmware/tglwire.py, to the frame byte for byte
(hypothesis frames and a dithered animation, protocol 1 and 2, every encoding announced); the
prices are exact where they say so (an RLE row, a solid rectangle, HDELTA's size before its
codes are written); and the choice stays close to the best real encoding of each band."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from test_hdelta import dithered
from tinygl.firmware import tglwire as w
from tinygl.link import codec, encoder, prices, tiles
from tinygl.link.encoder import ALL_ENCODINGS, Encoder

ALL_USED = np.array([True, True, False, True])   # RLE, DELTA, TDELTA, HDELTA


def apply_packets(panel: np.ndarray, packets) -> None:
    """Draw RECT / RECTS packets on ``panel`` as a device does, decoding each rectangle with the
    reference decoders (TDELTA over what the panel shows there)."""
    for ptype, payload in packets:
        if ptype == w.RECT:
            x, y, bw, bh, enc = w.unpack_rect_header(payload)
            entries = [(x, y, bw, bh, enc, payload[w.RECT_HEADER_SIZE:])]
        else:
            assert ptype == w.RECTS
            entries = [(x, y, bw, bh, enc, payload[a:b]) for x, y, bw, bh, enc, a, b in w.rects_entries(payload)]
        for x, y, bw, bh, enc, data in entries:
            h, wd = panel.shape
            assert 0 <= x and x + bw <= wd and 0 <= y and y + bh <= h and bw > 0 and bh > 0
            if enc == w.ENC_TDELTA:
                raw = bytes(w.tdelta_decode(bytes(data), codec.raw_bytes(panel[y:y + bh, x:x + bw])))
            elif enc == w.ENC_RLE:
                raw = bytes(w.rle_decode(bytes(data), bw * bh))
            elif enc == w.ENC_DELTA:
                raw = bytes(w.delta_decode(bytes(data), bw * bh))
            elif enc == w.ENC_HDELTA:
                raw = bytes(w.hdelta_decode(bytes(data), bw * bh))
            elif enc == w.ENC_SOLID:
                assert len(data) == 2
                raw = bytes(data) * (bw * bh)
            else:
                assert enc == w.ENC_RAW and len(data) == 2 * bw * bh
                raw = bytes(data)
            panel[y:y + bh, x:x + bw] = np.frombuffer(raw, ">u2").reshape(bh, bw)


def shaded_frame(h: int, wd: int, t: int) -> np.ndarray:
    """A dithered gradient disc on black that turns and moves with t, a moving marker and a block
    of noise brightening a step a frame (a cheap stand-in for the book's shaded animations:
    dither noise, smooth steps, edges, unchanged background, pixels a step from the last frame)."""
    y, x = np.mgrid[0:h, 0:wd]
    cx, cy, r = wd / 2 + 6 * np.cos(t / 3), h / 2 + 4 * np.sin(t / 2), min(h, wd) / 3
    inside = (x - cx) ** 2 + (y - cy) ** 2 < r * r
    frame = np.where(inside, dithered(h, wd, phase=3 * t), 0).astype(np.uint16)
    frame[2:6, 4 + t:12 + t] = 0xF800                      # a small solid marker moving right
    noise = np.random.default_rng(7).integers(0, 0x10000, (12, 20)).astype(np.uint16) & 0xF81F
    frame[h - 14:h - 2, 2:22] = noise | ((20 + t) << 5)    # noise whose green rises a step a frame
    return frame


edits = st.lists(st.tuples(st.integers(0, 63), st.integers(0, 47), st.integers(1, 40), st.integers(1, 30),
                           st.sampled_from(["solid", "noise", "dither", "steps"]), st.integers(0, 0xFFFF)),
                 min_size=1, max_size=5)


def paint_edit(fb: np.ndarray, rng, x, y, bw, bh, kind, c) -> None:
    blk = fb[y:y + bh, x:x + bw]
    if kind == "solid":
        blk[...] = c
    elif kind == "noise":
        blk[...] = rng.integers(0, 0x10000, blk.shape)
    elif kind == "dither":
        blk[...] = dithered(blk.shape[0], blk.shape[1], c % 64)
    else:   # small steps from c: what DELTA's and TDELTA's nibbles code
        blk[...] = (c + rng.integers(0, 3, blk.shape) * 0x0821) & 0xFFFF


@settings(max_examples=40, deadline=None)
@given(st.lists(edits, min_size=1, max_size=5), st.sampled_from([1, 2]), st.sampled_from([64, 300, 2048]))
def test_every_chosen_stream_decodes_to_the_frame(seq, version, max_payload):
    rng = np.random.default_rng(1)
    enc = Encoder(64, 48, max_payload=max_payload, encodings=ALL_ENCODINGS, version=version)
    panel = np.full((48, 64), 0x1234, np.uint16)   # unknown before the first frame
    fb = np.zeros((48, 64), np.uint16)
    for frame_edits in seq:
        for edit in frame_edits:
            paint_edit(fb, rng, *edit)
        f = enc.encode(fb)
        assert all(len(p) <= max_payload for _, p in f.packets)
        apply_packets(panel, f.packets)
        assert panel.tobytes() == fb.tobytes()


def test_a_dithered_animation_decodes_frame_by_frame_and_uses_the_delta_encodings():
    used = set()
    for version in (1, 2):
        enc = Encoder(96, 80, encodings=ALL_ENCODINGS, version=version)
        panel = np.zeros((80, 96), np.uint16)
        for t in range(8):
            fb = shaded_frame(80, 96, t)
            f = enc.encode(fb)
            used |= set(f.table[:, 4].tolist())
            apply_packets(panel, f.packets)
            assert panel.tobytes() == fb.tobytes(), (version, t)
    assert {w.ENC_HDELTA, w.ENC_TDELTA, w.ENC_SOLID} <= used


def test_blocks_not_weighed_try_their_encodings_and_decode(monkeypatch):
    """Between a block's weighs its bands are tried for real with last frame's encodings
    (bands._tried_bands): over 16 frames, with payloads that force several bands per rectangle,
    some changed blocks go unpriced, every frame decodes to the frame, and the bytes stay within
    5 % of an encoder that weighs (prices) every block every frame."""
    sizes = {}
    for every in (encoder.REPRICE_EVERY, 1):
        monkeypatch.setattr(encoder, "REPRICE_EVERY", every)
        for version in (1, 2):
            for max_payload in (300, 2048):
                enc = Encoder(96, 80, max_payload=max_payload, encodings=ALL_ENCODINGS, version=version)
                panel = np.zeros((80, 96), np.uint16)
                total, unpriced = 0, 0
                for t in range(16):
                    fb = shaded_frame(80, 96, t)
                    f = enc.encode(fb)
                    apply_packets(panel, f.packets)
                    assert panel.tobytes() == fb.tobytes(), (every, version, max_payload, t)
                    assert all(len(p) <= max_payload for _, p in f.packets)
                    total += f.wire_bytes
                    unpriced += int(np.count_nonzero((enc._split_hint >= 0) & ~enc._weighed))
                sizes[every, version, max_payload] = total
                assert (unpriced > 0) == (every > 1), (every, version, max_payload)
    for (every, version, max_payload), total in sizes.items():
        assert total <= 1.05 * sizes[1, version, max_payload], (version, max_payload, sizes)


def priced(frame: np.ndarray, use=ALL_USED, prev=codec.NO_PREV) -> prices.Prices:
    """The frame priced whole (every pixel changed), as the encoder prices a full refresh."""
    h, wd = frame.shape
    p = prices.Prices(h, wd)
    d = np.ones((h, wd), bool)
    p.prepare(frame, prev, d, use, tiles.BLOCK)
    p.price_all(frame, prev, d, use, tiles.BLOCK)
    return p


@settings(max_examples=80, deadline=None)
@given(st.lists(st.sampled_from([0x0000, 0x0001, 0xF800, 0x07E0]), min_size=1, max_size=128))
def test_rle_price_of_a_whole_row_is_exact(pixels):
    """A row of at most 128 pixels (no run or literal reaches RLE's limits) as a band of its own:
    the RLE price is its real RLE size."""
    row = np.array(pixels, np.uint16).reshape(1, -1)
    p = priced(row)
    bits = np.zeros(5, np.int64)
    prices.row_bits(p.planes, p.lengths, ALL_USED, row, 0, row.shape[1] - 1, 0, True, bits)
    assert bits[prices.P_RLE] == 8 * len(codec.rle_encode(row))


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 12), st.integers(1, 12), st.integers(0, 3), st.data())
def test_solid_price_is_exact(bh, bw, kind, data):
    rng = np.random.default_rng(kind)
    frame = rng.integers(0, 3, (16, 16)).astype(np.uint16)
    y0, x0 = data.draw(st.integers(0, 16 - bh)), data.draw(st.integers(0, 16 - bw))
    if kind:
        frame[y0:y0 + bh, x0:x0 + bw] = kind
    p = priced(frame)
    block = frame[y0:y0 + bh, x0:x0 + bw]
    assert prices.is_solid(p.planes, frame, x0, y0, x0 + bw - 1, y0 + bh - 1) == bool((block == block[0, 0]).all())


def test_hdelta_size_is_exact_before_its_codes_are_written():
    """hdelta_encode_into knows the stream's size before writing a code: an output of exactly
    that size takes it, one byte less takes nothing at all."""
    for px in (dithered(24, 40).reshape(-1), np.random.default_rng(5).integers(0, 0x10000, 500).astype(np.uint16)):
        for lag in (0, 1, 2):
            want = codec.hdelta_encode(px, lag)
            assert want == bytes(w.hdelta_encode(codec.raw_bytes(px), lag))
            out = np.full(len(want) + 8, 0xA5, np.uint8)
            assert codec.hdelta_encode_into(px, out[:len(want)], lag) == len(want)
            assert out[:len(want)].tobytes() == want and (out[len(want):] == 0xA5).all()
            out[:] = 0xA5
            assert codec.hdelta_encode_into(px, out[:len(want) - 1], lag) == len(want)
            assert (out == 0xA5).all()


def best_real(frame: np.ndarray, x, y, bw, bh, prev) -> int:
    """The smallest real encoding of one band among RAW, RLE, DELTA, TDELTA and HDELTA."""
    block = frame[y:y + bh, x:x + bw]
    sizes = [2 * bw * bh, len(codec.rle_encode(block)), len(codec.delta_encode(block)),
             len(codec.hdelta_encode(block))]
    if prev is not None:
        sizes.append(len(codec.tdelta_encode(block, prev[y:y + bh, x:x + bw])))
    return min(sizes)


def test_chosen_encodings_stay_near_the_best_real_one_of_each_band():
    """Over a dithered animation the bands' chosen encodings, picked from prices only, come
    within 10 % of the bytes the best real encoding of every band would give."""
    for version in (1, 2):
        enc = Encoder(96, 80, encodings=ALL_ENCODINGS, version=version)
        chosen = best = 0
        for t in range(8):
            fb = shaded_frame(80, 96, t)
            prev = enc.shadow.copy() if version == 2 and t else None
            f = enc.encode(fb)
            if t == 0:
                continue
            for x, y, bw, bh, e, _, n in f.table.tolist():
                if e == w.ENC_SOLID:
                    continue
                chosen += n
                best += best_real(fb, x, y, bw, bh, prev)
        assert best <= chosen <= 1.10 * best, (version, chosen, best)


def test_rect_cost_prices_delta_and_hdelta_near_their_real_size():
    """A dithered block: RLE finds no runs (about 2 bytes a pixel); DELTA and HDELTA pack it far
    better, and the rectangle cost must price them near their real length, or the search cuts
    such regions into many small rectangles for nothing."""
    yy, xx = np.mgrid[:32, :64]
    block = (((yy // 4) << 11) | ((xx // 16) << 5) | (xx & 1)).astype(np.uint16)  # blue dithered
    delta = len(codec.delta_encode(block))
    hdelta = len(codec.hdelta_encode(block))
    assert delta < 0.4 * 2 * block.size and hdelta < delta   # the premise
    for use, real in (([True, True, False, False], delta), ([True, False, False, True], hdelta)):
        use = np.array(use)
        p = priced(block, use)
        cost = tiles.rect_cost(p.planes, p.lengths, p.meta, use, block, 0, 0, 63, 31, 2037, 0)
        assert 0.7 * real <= cost <= 1.3 * real + 16, (use, cost, real)
    use = np.array([True, False, False, False])
    p = priced(block, use)
    assert tiles.rect_cost(p.planes, p.lengths, p.meta, use, block, 0, 0, 63, 31, 2037, 0) > 2 * delta


def test_a_block_prices_the_encodings_its_bands_had_last_frame():
    """Block 0 had HDELTA bands, block 1 TDELTA and DELTA, block 2 none: block 0 prices RLE and
    HDELTA only, block 1 RLE, DELTA and TDELTA, block 2 everything; on a block's turn (every 4th
    frame, blocks staggered) everything; never an encoding ``use`` leaves out."""
    use = np.array([True, True, True, True])
    won = np.array([1 << prices.P_HD1, (1 << prices.P_TDELTA) | (1 << prices.P_DELTA), 0, 1 << prices.P_HD1])
    out = np.empty((4, 4), bool)
    prices.block_encodings(use, won, 1, 4, out)
    assert out.tolist() == [[True, False, False, True], [True, True, True, False], [True] * 4, [True] * 4]
    prices.block_encodings(np.array([True, False, True, True]), won, 0, 4, out)
    assert out.tolist() == [[True, False, True, True], [True, False, True, False], [True, False, True, True],
                            [True, False, False, True]]


def test_encoder_records_each_blocks_encodings():
    """After a frame the encoder's per-block record holds the price planes of the encodings its
    bands there were given (what the next frame prices or tries)."""
    enc = Encoder(96, 80, encodings=ALL_ENCODINGS, version=2)
    for t in range(3):
        f = enc.encode(shaded_frame(80, 96, t))
    want = np.zeros_like(enc._won)
    plane = {w.ENC_RLE: prices.P_RLE, w.ENC_TDELTA: prices.P_TDELTA, w.ENC_HDELTA: prices.P_HD1}
    for x, y, bw, bh, e, off, _ in f.table.tolist():
        if e in plane:   # HDELTA: the plane of the band's predictor (its first byte, 1 or 2)
            want[y // tiles.BLOCK] |= 1 << (plane[e] + (f.data[off] - 1 if e == w.ENC_HDELTA else 0))
    assert want.any() and enc._won.tolist() == want.tolist()
