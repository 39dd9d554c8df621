"""Changed-region finder (numba): the changed pixels of a frame covered by few, tight rectangles.

The frame is cut into blocks of BLOCK rows. Each block is tried as 1, 2, 4 or 8 bands of equal
height; in a band, the columns holding changes form segments (gaps of up to GAP columns, or as
many as a packet's cost pays for, are bridged) and each segment becomes a rectangle shrunk to
the rows it changes. Per block the split with the smallest estimated wire cost wins: packet
overhead against unchanged pixels carried along. Sparse changes (a rotating lit sphere's
shading contours) get thin rectangles, solid moving shapes get tall ones.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from tinygl.firmware import tglwire
from tinygl.link.prices import SCALE_ONE, is_solid, rect_bits

BLOCK = 16
SPLITS = (1, 2, 4, 8)          # bands per block tried
GAP = 4                        # unchanged columns bridged inside a band
PACKET_COST = tglwire.OVERHEAD + tglwire.RECT_HEADER_SIZE   # bytes a rectangle costs besides its pixels


@njit(cache=True)
def changed_mask(shadow, frame, stale):
    """(H, W) bool: pixels that differ from the panel copy or whose panel content is unknown."""
    h, w = frame.shape
    d = np.empty((h, w), np.bool_)
    for y in range(h):
        for x in range(w):
            d[y, x] = shadow[y, x] != frame[y, x] or stale[y, x]
    return d


@njit(cache=True)
def rect_cost(planes, lengths, meta, scale, use, frame, x0, y0, x1, y1, room, packet_cost):
    """Estimated wire bytes of one rectangle (inclusive corners): SOLID, or the cheapest of RAW
    and the ``use``d encodings by their prices (times their ``scale``), plus the overhead of its bands."""
    if is_solid(planes, frame, x0, y0, x1, y1):
        return packet_cost + 2
    bits = np.empty(5, np.int64)
    rect_bits(planes, lengths, meta, use, frame, x0, y0, x1, y1, bits)
    data = 2 * (x1 - x0 + 1) * (y1 - y0 + 1)
    for k in range(5):
        if bits[k] >= 0:
            data = min(data, (bits[k] * scale[k] // SCALE_ONE + 7) // 8)
    return data + packet_cost * (data // room + 1)


@njit(cache=True)
def _band(d, planes, lengths, meta, scale, use, frame, y0, y1, room, out, k, cols, gap, packet_cost, first, last):
    """Rectangles of the changes in rows y0..y1-1 (``first``, ``last``: each row's changed
    columns) appended to out from row k; returns (k, cost)."""
    # bridge a gap when carrying it along (about 2 bytes a pixel, a quarter with TDELTA) is
    # cheaper than a new packet
    if use[2]:
        gap = max(gap, 4 * packet_cost // (y1 - y0))
    else:
        gap = max(gap, packet_cost // (2 * (y1 - y0)))
    a = first[y0:y1].min()
    z = last[y0:y1].max()
    cols[a:z + 1] = False
    for y in range(y0, y1):          # row-major: which columns change anywhere in the band
        for x in range(first[y], last[y] + 1):
            cols[x] |= d[y, x]
    cost = 0
    x = a
    while x <= z:
        while x <= z and not cols[x]:
            x += 1
        if x > z:
            break
        s = x
        e = x
        while x <= z and x - e <= gap:  # extend over changed columns, bridging short gaps
            if cols[x]:
                e = x
            x += 1
        r0 = -1
        r1 = -1
        for y in range(y0, y1):
            for xx in range(s, e + 1):
                if d[y, xx]:
                    if r0 < 0:
                        r0 = y
                    r1 = y
                    break
        out[k, 0] = s
        out[k, 1] = r0
        out[k, 2] = e
        out[k, 3] = r1
        k += 1
        cost += rect_cost(planes, lengths, meta, scale, use, frame, s, r0, e, r1, room, packet_cost)
    return k, cost


@njit(cache=True)
def find_rects(d, frame, room, gap, packet_cost, planes, lengths, meta, scale, use, first, last):
    """Changed mask -> disjoint rectangles (K, 4) int32 [x0, y0, x1, y1], inclusive corners,
    priced from the frame's price planes, code lengths, meta and scales (prices.Prices, filled
    for every BLOCK rows' changed columns) for the encodings ``use`` (RLE, DELTA, TDELTA, HDELTA); ``first``
    and ``last`` are each row's first and last changed column (w, -1 where none: prices.row_extents)."""
    h, w = d.shape
    out = np.empty((h * w // 2 + h, 4), np.int32)
    trial = np.empty((BLOCK * (w // 2 + 1), 4), np.int32)
    cols = np.empty(w, np.bool_)
    rows = last >= 0
    k = 0
    for b0 in range(0, h, BLOCK):
        b1 = min(b0 + BLOCK, h)
        if not rows[b0:b1].any():
            continue
        best_cost = -1
        best_split = 1
        for split in SPLITS:
            bh = (b1 - b0 + split - 1) // split
            n = 0
            cost = 0
            for y in range(b0, b1, bh):
                n, c = _band(d, planes, lengths, meta, scale, use, frame, y, min(y + bh, b1), room, trial, n, cols, gap, packet_cost,
                             first, last)
                cost += c
            if best_cost < 0 or cost < best_cost:
                best_cost = cost
                best_split = split
        bh = (b1 - b0 + best_split - 1) // best_split
        for y in range(b0, b1, bh):
            k, _ = _band(d, planes, lengths, meta, scale, use, frame, y, min(y + bh, b1), room, out, k, cols, gap,
                         packet_cost, first, last)
    return out[:k]
