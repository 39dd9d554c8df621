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
from tinygl.link.codec import NO_PREV, delta_code, nibble_code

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
def run_breaks(frame):
    """(H, W + 1) int32 prefix counts of run starts: breaks[y, x + 1] - breaks[y, s + 1] is the number
    of pixels in s+1..x differing from their left neighbour (so a segment's run count is 1 + that)."""
    h, w = frame.shape
    brk = np.zeros((h, w + 1), np.int32)
    for y in range(h):
        acc = 0
        for x in range(w):
            if x > 0 and frame[y, x] != frame[y, x - 1]:
                acc += 1
            brk[y, x + 1] = acc
    return brk


# DELTA cost estimate per pixel from its left neighbour, in quarter bytes: equal (inside a
# repeat), a nibble step (half a byte in a nibble run), a 0rrgggbb step, anything else (literal)
DQ_SAME, DQ_NIBBLE, DQ_STEP, DQ_LITERAL = 0, 2, 4, 9


@njit(cache=True)
def delta_quarters(frame):
    """(H, W + 1) int32 prefix sums of the estimated DELTA cost (quarter bytes) of each pixel
    after the first of its row: dq[y, x + 1] - dq[y, s + 1] prices pixels s+1..x."""
    h, w = frame.shape
    dq = np.zeros((h, w + 1), np.int32)
    for y in range(h):
        acc = 0
        for x in range(w):
            if x > 0:
                a = frame[y, x - 1]
                b = frame[y, x]
                if a == b:
                    acc += DQ_SAME
                elif nibble_code(a, b) >= 0:
                    acc += DQ_NIBBLE
                elif delta_code(a, b) >= 0:
                    acc += DQ_STEP
                else:
                    acc += DQ_LITERAL
            dq[y, x + 1] = acc
    return dq


# TDELTA cost estimate per pixel from the panel's pixel at its place, in quarter bytes:
# unchanged (in a skip or a nibble run), a 0rrgggbb step (a table nibble, mostly), anything else
TQ_SAME, TQ_STEP, TQ_LITERAL = 1, 2, 9
TQ_TABLE = 16  # quarters of a band's table (about 4 bytes on average)
NO_TQ = np.zeros((0, 1), np.int32)          # rect_cost without TDELTA


@njit(cache=True)
def temporal_quarters(frame, prev):
    """(H, W + 1) int32 prefix sums of the estimated TDELTA cost (quarter bytes) of each pixel
    over ``prev``, the image the panel shows: tq[y, x + 1] - tq[y, s] prices pixels s..x."""
    h, w = frame.shape
    tq = np.zeros((h, w + 1), np.int32)
    for y in range(h):
        acc = 0
        for x in range(w):
            a = prev[y, x]
            b = frame[y, x]
            if a == b:
                acc += TQ_SAME
            elif delta_code(a, b) >= 0:
                acc += TQ_STEP
            else:
                acc += TQ_LITERAL
            tq[y, x + 1] = acc
    return tq


@njit(cache=True)
def rect_cost(brk, dq, frame, x0, y0, x1, y1, room, packet_cost, tq=NO_TQ):
    """Estimated wire bytes of one rectangle (inclusive corners): SOLID, or the cheapest of RAW,
    RLE (about 2.5 bytes per run of equal pixels), DELTA (``dq``; pass an empty array when the
    device has no DELTA) and TDELTA (``tq``; empty when TDELTA is not used), plus the overhead of its bands."""
    c = frame[y0, x0]
    solid = True
    runs = 0
    quarters = 0
    tquarters = TQ_TABLE
    for y in range(y0, y1 + 1):
        r = 1 + brk[y, x1 + 1] - brk[y, x0 + 1]
        runs += r
        if dq.shape[0]:
            quarters += DQ_LITERAL + dq[y, x1 + 1] - dq[y, x0 + 1]
        if tq.shape[0]:
            tquarters += tq[y, x1 + 1] - tq[y, x0]
        if r != 1 or frame[y, x0] != c:
            solid = False
    if solid:
        return packet_cost + 2
    data = min((5 * runs) // 2, 2 * (x1 - x0 + 1) * (y1 - y0 + 1))
    if dq.shape[0]:
        data = min(data, quarters // 4 + 1)
    if tq.shape[0]:
        data = min(data, tquarters // 4 + 1)
    return data + packet_cost * (data // room + 1)


@njit(cache=True)
def _band(d, brk, dq, tq, frame, y0, y1, room, out, k, cols, gap, packet_cost):
    """Rectangles of the changes in rows y0..y1-1 appended to out from row k; returns (k, cost)."""
    w = d.shape[1]
    # bridge a gap when carrying it along (about 2 bytes a pixel, a quarter with TDELTA) is
    # cheaper than a new packet
    if tq.shape[0]:
        gap = max(gap, 4 * packet_cost // (y1 - y0))
    else:
        gap = max(gap, packet_cost // (2 * (y1 - y0)))
    cols[:] = False
    for y in range(y0, y1):          # row-major: which columns change anywhere in the band
        for x in range(w):
            if d[y, x]:
                cols[x] = True
    cost = 0
    x = 0
    while x < w:
        while x < w and not cols[x]:
            x += 1
        if x == w:
            break
        s = x
        e = x
        while x < w and x - e <= gap:  # extend over changed columns, bridging short gaps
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
        cost += rect_cost(brk, dq, frame, s, r0, e, r1, room, packet_cost, tq)
    return k, cost


@njit(cache=True)
def find_rects(d, frame, room, gap=GAP, packet_cost=PACKET_COST, use_delta=False, prev=NO_PREV):
    """Changed mask -> disjoint rectangles (K, 4) int32 [x0, y0, x1, y1], inclusive corners.
    ``use_delta``: price rectangles with DELTA too (the device announced it); ``prev``: the
    image the panel shows, to price TDELTA too (an empty array when TDELTA is not used)."""
    h, w = d.shape
    out = np.empty((h * w // 2 + h, 4), np.int32)
    trial = np.empty((BLOCK * (w // 2 + 1), 4), np.int32)
    cols = np.empty(w, np.bool_)
    brk = run_breaks(frame)
    dq = delta_quarters(frame) if use_delta else np.zeros((0, w + 1), np.int32)
    tq = temporal_quarters(frame, prev) if prev.shape[0] else np.zeros((0, w + 1), np.int32)
    rows = np.zeros(h, np.bool_)
    for y in range(h):
        for x in range(w):
            if d[y, x]:
                rows[y] = True
                break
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
                n, c = _band(d, brk, dq, tq, frame, y, min(y + bh, b1), room, trial, n, cols, gap, packet_cost)
                cost += c
            if best_cost < 0 or cost < best_cost:
                best_cost = cost
                best_split = split
        bh = (b1 - b0 + best_split - 1) // best_split
        for y in range(b0, b1, bh):
            k, _ = _band(d, brk, dq, tq, frame, y, min(y + bh, b1), room, out, k, cols, gap, packet_cost)
    return out[:k]
