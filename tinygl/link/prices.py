"""Per-pixel prices of every encoding in one pass (numba): row prefix sums, in bits.

The rectangle search (tiles.py) and the band encoder (bands.py) price any run of a row's
pixels under RLE, DELTA, TDELTA and HDELTA (lag 1 and 2) from these sums, with no trial
encoding: only the encoding a band is given is then encoded, once, for real. The prices are
estimates (a band's own TDELTA table and HDELTA code, runs crossing rows, RLE's limits of 128
and 129 pixels are left out), exact for RLE over a whole row of at most 128 pixels and for the
breaks plane, which tells a solid rectangle.

``planes[k, y, x]`` is the price of the pixels a..x-1 of row y, a being where its priced run of
pixels starts (planes[k, y, a] = 0), so the pixels s..e of that run cost
``planes[k, y, e + 1] - planes[k, y, s + 1]`` plus the first pixel s, whose predictor in a
band's stream lies outside (row_bits adds it).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from tinygl.link.codec import (ESCAPE, RUN, RUNS, SYMBOLS, ZERO_CODE, HEADER, hdelta_lengths, step_code,
                               table_of, _NIB_OF_CODE)

P_RLE, P_DELTA, P_TDELTA, P_HD1, P_HD2, P_BREAKS = 0, 1, 2, 3, 4, 5   # planes; P_BREAKS counts pixels unlike their left
PLANES = 6
# DELTA and TDELTA, from a pixel's code (from its left neighbour, or from the panel's pixel):
# a nibble (no change, a DELTA nibble step or a step of the frame's TDELTA table: 0rrgggbb bytes
# for the first 3 of a stretch, then a nibble run, half a byte each), another 0rrgggbb step, a
# literal (a control per 32, then 2 bytes); pixels equal to their predictor are a repeat or a
# skip (a control per 64) from the 2nd on, or inside a nibble run from the 5th on
NIB, LIT, STEP = -1, -2, 8
RLE_FIRST = 24   # a row's first pixel starts a run (3 bytes) or a literal (control + 2 bytes)
DUMMY = SYMBOLS  # histogram slot of pixels that add no symbol (inside a run)
SCALE_ONE = 256  # calibration scales (real bytes / priced bytes) in 1/256


def _delta_kinds() -> np.ndarray:
    out = np.full(SYMBOLS + 1, LIT, np.int32)
    for c in range(128):
        out[c] = NIB if _NIB_OF_CODE[c] >= 0 else STEP
    return out


DELTA_KINDS = _delta_kinds()   # DELTA: 0rrgggbb code or ESCAPE -> NIB, STEP or LIT


@njit(cache=True)
def _kind_bits(kind):
    """What one pixel of a kind costs on its own (a row's first, whose stretch is unknown)."""
    return 4 if kind == NIB else (24 if kind == LIT else kind)


@njit(cache=True)
def _greedy_step(kind, same, n, m, lit, in_run):
    """One pixel of DELTA's (or TDELTA's) greedy stretches (see NIB, LIT, STEP): its bits and the
    new counters (pixels equal to the predictor, nibbles, literals in a row; whether the equal
    stretch began inside a nibble run, which it continues until 5 are equal, where outside one
    2 make a repeat or skip)."""
    if same:
        n += 1
        lit = 0
        if n == 1:
            in_run = m >= 4
        if in_run:
            if n < 5:
                return 4, n, m + 1, lit, in_run
            return (-8 if n == 5 else (8 if n % 64 == 5 else 0)), n, 0, lit, in_run
        if n == 1:
            m += 1
            return (8 if m <= 3 else (0 if m == 4 else 4)), n, m, lit, in_run
        return (8 if n % 64 == 1 else 0), n, 0, lit, in_run
    n = 0
    if kind == NIB:
        m += 1
        return (8 if m <= 3 else (0 if m == 4 else 4)), n, m, 0, in_run
    if kind == LIT:
        lit += 1
        return (24 if lit % 32 == 1 else 16), n, 0, lit, in_run
    return kind, n, 0, 0, in_run


def _run_symbols() -> np.ndarray:
    """Histogram slot of the n-th pixel (n = 1..128, at n - 1) of a stretch equal to its
    predictor: a no-change step for the first three, a run where one of 4 << k ends, else none."""
    out = np.full(128, DUMMY, np.int64)
    out[0:3] = ZERO_CODE
    for k in range(RUNS):
        out[(4 << k) - 1] = RUN + k
    return out


RUN_SYMBOLS = _run_symbols()


@njit(cache=True)
def _stretch_bits(lengths, dbits):
    """dbits[n] (n = 1..128): what the n-th pixel of a stretch equal to its predictor adds to the
    greedy codes of the stretch (runs of 4 << k, then no-change steps), so a stretch of L pixels
    sums to its exact bits (L > 128 repeats the pattern after the first 128)."""
    prev = 0
    for n in range(1, 129):
        run = n
        bits = 0
        while run >= 4:
            k = 0
            while k < RUNS - 1 and 8 << k <= run:
                k += 1
            bits += lengths[RUN + k] if lengths[RUN + k] else 64
            run -= 4 << k
        bits += run * (lengths[ZERO_CODE] if lengths[ZERO_CODE] else 64)
        dbits[n] = bits - prev
        prev = bits
    dbits[0] = dbits[128]


@njit(cache=True)
def _price_row(f, frame, prev, d, y, a, b, use, tables, planes, hist, thist):
    """price_pass for the pixels a..b of row y (the prefix sums start at 0 at pixel a)."""
    tkinds, hbits, dbits = tables
    w = frame.shape[1]
    u_rle, u_delta, u_hdelta = use[0], use[1], use[3]
    u_tdelta = prev.shape[0] != 0 and use[2]
    hb1, hb2, db1, db2 = hbits[0], hbits[1], dbits[0], dbits[1]
    hist1, hist2 = hist[0], hist[1]
    base = y * w
    p_rle, p_delta, p_tdelta = planes[P_RLE, y], planes[P_DELTA, y], planes[P_TDELTA, y]
    p_hd1, p_hd2, p_brk = planes[P_HD1, y], planes[P_HD2, y], planes[P_BREAKS, y]
    mask = d[y]
    prow = prev[y] if u_tdelta else f[:0]
    p_rle[a] = p_delta[a] = p_tdelta[a] = p_hd1[a] = p_hd2[a] = p_brk[a] = 0
    # every array from pixel a on (the pixels' from a + 1 as well, the planes' sums from a + 1), so the
    # loop's index j starts at 0 and numba checks no index for being negative
    n = b - a + 1
    row, right = f[base + a:base + a + n], f[base + a + 1:base + a + n + 1]
    s_rle, s_delta, s_tdelta = p_rle[a + 1:], p_delta[a + 1:], p_tdelta[a + 1:]
    s_hd1, s_hd2, s_brk = p_hd1[a + 1:], p_hd2[a + 1:], p_brk[a + 1:]
    s_mask = mask[a:]
    s_prow = prow[a:] if u_tdelta else prow
    rle = dl = tl = h1 = h2 = brk = 0
    dn = dm = dli = tn = tm = tli = n1 = n2 = 0
    drun = trun = False
    i0 = base + a
    q1 = f[i0 - 1] if i0 >= 1 else np.uint16(0)   # the pixels 1 and 2 before, in the frame's order
    q2 = f[i0 - 2] if i0 >= 2 else np.uint16(0)
    left_eq = a > 1 and q1 == q2
    for j in range(n):
        x = a + j
        v = row[j]
        c1 = step_code(q1, v)
        same1 = c1 == ZERO_CODE
        eq = x > 0 and same1
        brk += 0 if eq else 1
        s_brk[j] = brk
        if u_rle:
            eq_right = x + 1 < w and right[j] == v
            rle += 0 if eq else (24 if eq_right or x == 0 or left_eq else 16)
            s_rle[j] = rle
        left_eq = eq
        if u_delta:
            bits, dn, dm, dli, drun = _greedy_step(DELTA_KINDS[c1], same1, dn, dm, dli, drun)
            dl += bits
            s_delta[j] = dl
        if u_tdelta:
            ct = step_code(s_prow[j], v)
            bits, tn, tm, tli, trun = _greedy_step(tkinds[ct], ct == ZERO_CODE, tn, tm, tli, trun)
            tl += bits
            s_tdelta[j] = tl
            if s_mask[j]:
                thist[ct] += 1
        if u_hdelta:
            c2 = step_code(q2, v)
            n1 = n1 + 1 if same1 else 0
            n2 = n2 + 1 if c2 == ZERO_CODE else 0
            h1 += db1[n1 & 127] if n1 else hb1[c1]
            h2 += db2[n2 & 127] if n2 else hb2[c2]
            s_hd1[j] = h1
            s_hd2[j] = h2
            if s_mask[j]:
                hist1[RUN_SYMBOLS[(n1 - 1) & 127] if n1 else c1] += 1
                hist2[RUN_SYMBOLS[(n2 - 1) & 127] if n2 else c2] += 1
        q2 = q1
        q1 = v


@njit(cache=True)
def price_pass(frame, prev, d, lo, hi, use, tables, planes, hist, thist):
    """The one pass: fill ``planes`` (PLANES, H, W + 1) int32 for the pixels lo[y]..hi[y] of each
    row (none where lo > hi) with the code ``tables`` (make_tables), and add the codes of the
    pixels ``d`` marks to ``hist`` (2, SYMBOLS + 1: HDELTA lag 1, 2) and ``thist`` (TDELTA steps).
    ``use``: RLE, DELTA, TDELTA (over ``prev``, the panel's pixels), HDELTA."""
    f = frame.reshape(-1)
    for y in range(frame.shape[0]):
        if lo[y] <= hi[y]:
            _price_row(f, frame, prev, d, y, lo[y], hi[y], use, tables, planes, hist, thist)


@njit(cache=True)
def price_marked(frame, prev, d, need, y0, y1, x0, x1, use, tables, planes, hist, thist):
    """price_pass for the pixels ``need`` marks in rows y0..y1-1 (all in columns x0..x1), each
    run of them on its own (its prefix sums start at its first pixel)."""
    f = frame.reshape(-1)
    for y in range(y0, y1):
        x = x0
        while x <= x1:
            if not need[y, x]:
                x += 1
                continue
            a = x
            while x <= x1 and need[y, x]:
                x += 1
            _price_row(f, frame, prev, d, y, a, x - 1, use, tables, planes, hist, thist)


@njit(cache=True)
def make_tables(hist, thist, lengths, meta, tables):
    """The frame's codes from price_pass's histograms (consumed): HDELTA's code ``lengths``
    (2, SYMBOLS + 1; a symbol the code lacks gets 12 bits) and TDELTA's table, and ``tables``
    for the next price_pass (TDELTA kinds, HDELTA bits per code, per stretch pixel); ``meta``:
    [table size, HDELTA symbols used lag 1, lag 2, escape bits lag 1, lag 2]."""
    tkinds, hbits, dbits = tables
    thist[ESCAPE] = 0
    nib_of = np.empty(128, np.int64)
    meta[0] = table_of(thist[:128], nib_of)
    tkinds[:] = LIT
    for c in range(128):
        tkinds[c] = NIB if nib_of[c] >= 0 else STEP
    for lag in range(2):
        hist[lag, DUMMY] = 0
        hl = lengths[lag]
        hdelta_lengths(hist[lag, :SYMBOLS], hl[:SYMBOLS])
        used = 0
        for c in range(SYMBOLS):
            if hl[c] == 0:
                hl[c] = 12
            else:
                used += 1
        meta[1 + lag] = used
        meta[3 + lag] = hl[ESCAPE] + 16
        for c in range(SYMBOLS):
            hbits[lag, c] = hl[c]
        hbits[lag, ESCAPE] += 16
        _stretch_bits(hl, dbits[lag])
    hist[:] = 0
    thist[:] = 0


def new_tables():
    """Empty code tables for price_pass (TDELTA kinds, HDELTA bits per code and per stretch pixel)."""
    return (np.full(SYMBOLS + 1, LIT, np.int32), np.zeros((2, SYMBOLS + 1), np.int32), np.zeros((2, 129), np.int32))


@njit(cache=True)
def price_planes(frame, prev, d, lo, hi, use, planes, lengths, meta):
    """A frame priced on its own (the band encoder's rectangles from elsewhere): a first pass
    makes its codes, a second prices with them (price_pass, make_tables)."""
    tables = (np.full(SYMBOLS + 1, LIT, np.int32), np.zeros((2, SYMBOLS + 1), np.int32),
              np.zeros((2, 129), np.int32))
    hist = np.zeros((2, SYMBOLS + 1), np.int64)
    thist = np.zeros(SYMBOLS + 1, np.int64)
    price_pass(frame, prev, d, lo, hi, use, tables, planes, hist, thist)
    make_tables(hist, thist, lengths, meta, tables)
    price_pass(frame, prev, d, lo, hi, use, tables, planes, hist, thist)


@njit(cache=True)
def row_bits(planes, lengths, use, frame, x0, x1, y, first, bits):
    """Adds to ``bits`` (5 int64: RLE, DELTA, TDELTA, HDELTA lag 1, HDELTA lag 2) the estimated
    bits of the pixels x0..x1 of row y in a band's stream, the first pixel priced from its real
    predictor: the band's pixel before it (the last of the row above), unless ``first``."""
    v = frame[y, x0]
    p = frame[y - 1, x1] if not first else np.uint16(0)
    c = step_code(p, v)
    if use[0]:
        bits[P_RLE] += planes[P_RLE, y, x1 + 1] - planes[P_RLE, y, x0 + 1] + (0 if c == ZERO_CODE and not first else RLE_FIRST)
    if use[1]:
        bits[P_DELTA] += planes[P_DELTA, y, x1 + 1] - planes[P_DELTA, y, x0 + 1] + (
            0 if c == ZERO_CODE else _kind_bits(DELTA_KINDS[c]))
    if use[2]:
        bits[P_TDELTA] += planes[P_TDELTA, y, x1 + 1] - planes[P_TDELTA, y, x0]
    if use[3]:
        first_bits = 0 if c == ZERO_CODE else lengths[0, c] + (16 if c == ESCAPE else 0)
        bits[P_HD1] += planes[P_HD1, y, x1 + 1] - planes[P_HD1, y, x0 + 1] + first_bits
        p2 = frame[y - 1, x1 - 1] if not first and x1 > x0 else np.uint16(0)
        c2 = step_code(p2, v)
        first_bits = 0 if c2 == ZERO_CODE else lengths[1, c2] + (16 if c2 == ESCAPE else 0)
        bits[P_HD2] += planes[P_HD2, y, x1 + 1] - planes[P_HD2, y, x0 + 1] + first_bits


@njit(cache=True)
def band_header_bits(meta, use, bits):
    """Sets ``bits`` (5 int64, as row_bits) to what a band costs before its rows: TDELTA's table
    and HDELTA's header as the frame's would be; -1 for the encodings not used."""
    bits[P_RLE] = 0 if use[0] else -1
    bits[P_DELTA] = 0 if use[1] else -1
    bits[P_TDELTA] = 8 * (1 + meta[0]) if use[2] else -1
    bits[P_HD1] = 8 * (HEADER + meta[1]) if use[3] else -1
    bits[P_HD2] = 8 * (HEADER + meta[2]) if use[3] else -1


@njit(cache=True)
def rect_bits(planes, lengths, meta, use, frame, x0, y0, x1, y1, bits):
    """Estimated bits of one rectangle's pixel data (inclusive corners) per encoding into ``bits``
    (as row_bits; -1 where not used), as one band."""
    band_header_bits(meta, use, bits)
    for y in range(y0, y1 + 1):
        row_bits(planes, lengths, use, frame, x0, x1, y, y == y0, bits)


@njit(cache=True)
def scales(calib, scale):
    """scale[k] (1/256): real bytes over priced bytes of the bands given encoding k lately
    (``calib`` (5, 2): priced, real bits; halved here so older frames count less), 1 if none,
    clipped to 1/4..4; the prices are multiplied by it when they choose."""
    for k in range(5):
        scale[k] = SCALE_ONE
        if calib[k, 0] > 0:
            scale[k] = min(4 * SCALE_ONE, max(SCALE_ONE // 4, calib[k, 1] * SCALE_ONE // calib[k, 0]))
        calib[k, 0] //= 2
        calib[k, 1] //= 2


@njit(cache=True)
def block_encodings(use, won, frame_no, every, block_use):
    """block_use[k] (4 bool per block: RLE, DELTA, TDELTA, HDELTA): the encodings of ``use`` whose
    planes block k prices this frame: RLE always (the cheapest plane; without it a flat shape's
    edges, moving into blocks whose bands were TDELTA or HDELTA, cost cube_flat v2 9 % more
    bytes), the others where its bands had them last frame (``won[k]``: bits 1 << P_DELTA,
    P_TDELTA, P_HD1 or P_HD2), all where it had none or on its turn (block k in frame ``frame_no``
    when (frame_no + k) % ``every`` == 0)."""
    bits = (1 << P_RLE, 1 << P_DELTA, 1 << P_TDELTA, (1 << P_HD1) | (1 << P_HD2))
    for k in range(block_use.shape[0]):
        fresh = won[k] == 0 or (frame_no + k) % every == 0
        for e in range(4):
            block_use[k, e] = use[e] and (fresh or e == 0 or won[k] & bits[e] != 0)


@njit(cache=True)
def is_solid(planes, frame, x0, y0, x1, y1):
    """Whether every pixel of the rectangle has the colour of its first (from the breaks plane)."""
    c = frame[y0, x0]
    for y in range(y0, y1 + 1):
        if planes[P_BREAKS, y, x1 + 1] != planes[P_BREAKS, y, x0 + 1] or frame[y, x0] != c:
            return False
    return True


@njit(cache=True)
def row_extent(d, y, anyc, first, last):
    """first[y], last[y]: row y's first and last changed column (w, -1 where none; ``anyc``:
    whether it has one)."""
    w = d.shape[1]
    first[y] = w
    last[y] = -1
    if anyc:
        x = 0
        while not d[y, x]:
            x += 1
        first[y] = x
        x = w - 1
        while not d[y, x]:
            x -= 1
        last[y] = x


@njit(cache=True)
def row_extents(d, first, last):
    """first, last per row: its first and last changed column (w, -1 where none)."""
    for y in range(d.shape[0]):
        anyc = False
        for x in range(d.shape[1]):
            anyc |= d[y, x]
        row_extent(d, y, anyc, first, last)


@njit(cache=True)
def row_ranges(first, last, lo, hi, block):
    """lo, hi per row: the columns of each ``block``-row band's changes (``first``, ``last`` per
    row; rows of a band without changes get them too, as a rectangle of the band may cover
    them); lo > hi where none."""
    h = first.shape[0]
    for b0 in range(0, h, block):
        b1 = min(b0 + block, h)
        a = first[b0:b1].min()
        z = last[b0:b1].max()
        lo[b0:b1] = a
        hi[b0:b1] = z


@njit(cache=True)
def rect_ranges(rects, h, w, lo, hi):
    """lo, hi per row: the union of the columns of the rectangles (x0, y0, x1, y1 inclusive) there."""
    lo[:] = w
    hi[:] = -1
    for k in range(rects.shape[0]):
        for y in range(rects[k, 1], rects[k, 3] + 1):
            lo[y] = min(lo[y], rects[k, 0])
            hi[y] = max(hi[y], rects[k, 2])


class Prices:
    """An encoder's prices: the planes of the frame, and the codes (HDELTA's, TDELTA's table)
    made from the previous frame's changes, which price this one (an animation changes slowly;
    the first frame, or one after a gap, is priced with its own, in two passes)."""

    def __init__(self, height: int, width: int) -> None:
        self.planes = np.zeros((PLANES, height, width + 1), np.int32)
        self.lengths = np.zeros((2, SYMBOLS + 1), np.int64)
        self.meta = np.zeros(5, np.int64)
        self.tables = new_tables()
        self.hist = np.zeros((2, SYMBOLS + 1), np.int64)
        self.thist = np.zeros(SYMBOLS + 1, np.int64)
        self.ready = False   # the codes come from a frame before
        self.calib = np.zeros((5, 2), np.int64)   # priced and real bits per encoding, lately (scales)
        self.scale = np.full(5, SCALE_ONE, np.int64)
        self.lo = np.empty(height, np.int64)
        self.hi = np.empty(height, np.int64)
        self.first = np.empty(height, np.int64)   # each row's first and last changed column
        self.last = np.empty(height, np.int64)

    def prepare(self, frame: np.ndarray, prev: np.ndarray, d: np.ndarray, use: np.ndarray, block: int,
                extents: bool = True) -> None:
        """Before pricing the frame's changed pixels ``d``: each row's changed columns (unless
        ``extents`` is False: ``first`` and ``last`` hold them already), the codes (from the
        previous frame's pass, or, when none was made, from a pass over this frame's changes in
        ``block``-row bands) and the calibration scales."""
        if extents:
            row_extents(d, self.first, self.last)
        if not self.ready:
            self.hist[:] = 0
            self.thist[:] = 0
            row_ranges(self.first, self.last, self.lo, self.hi, block)
            price_pass(frame, prev, d, self.lo, self.hi, use, self.tables, self.planes, self.hist, self.thist)
        make_tables(self.hist, self.thist, self.lengths, self.meta, self.tables)
        scales(self.calib, self.scale)
        self.ready = bool(self.last.max() >= 0)   # this frame's pass gathers the next codes

    def price_all(self, frame: np.ndarray, prev: np.ndarray, d: np.ndarray, use: np.ndarray, block: int) -> None:
        """Price the changed columns of every ``block`` rows (row_ranges; after prepare)."""
        row_ranges(self.first, self.last, self.lo, self.hi, block)
        price_pass(frame, prev, d, self.lo, self.hi, use, self.tables, self.planes, self.hist, self.thist)
