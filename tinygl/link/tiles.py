"""Changed-region finder (numba): the changed pixels of a frame covered by few, tight rectangles.

The frame is cut into blocks of BLOCK rows. Each block is tried as 1, 2 or 4 bands of equal
height; in a band, the columns holding changes form segments (gaps of up to GAP columns, or as
many as a packet's cost pays for, are bridged) and each segment becomes a rectangle shrunk to
the rows it changes. Per block the split with the smallest estimated wire cost wins: packet
overhead against unchanged pixels carried along, every proposed rectangle priced from one pass
over its pixels for the block's encodings (prices.py, block_encodings), no trial encoding; the
split that won last frame is costed first, so the others stop once they lose. A block weighs
its splits so one frame in a few (find_rects: ``every``) and keeps last frame's otherwise.
Sparse changes (a rotating lit sphere's shading contours) get thin rectangles, solid moving
shapes get tall ones.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from tinygl.firmware import tglwire
from tinygl.link.prices import is_solid, price_marked, rect_bits, row_extent

BLOCK = 16
SPLITS = (1, 2, 4)             # bands per block tried (8 as well: bytes -0.5 % at most, the search 10-25 % slower)
SETTLED = 2                    # a block is weighed every frame until this many weighs in a row kept its split
GAP = 4                        # unchanged columns bridged inside a band
PACKET_COST = tglwire.OVERHEAD + tglwire.RECT_HEADER_SIZE   # bytes a rectangle costs besides its pixels


@njit(cache=True)
def changed_mask(shadow, frame, stale, d, first, last):
    """Fills ``d`` (H, W) bool with the pixels that differ from the panel copy or whose panel
    content is unknown, and ``first``, ``last`` with each row's first and last of them (w, -1
    where none), in one pass."""
    h, w = frame.shape
    for y in range(h):
        anyc = False
        for x in range(w):   # no branch in this loop: it vectorises
            c = (shadow[y, x] != frame[y, x]) | stale[y, x]
            d[y, x] = c
            anyc |= c
        row_extent(d, y, anyc, first, last)


@njit(cache=True)
def commit(shadow, frame, first, last, rows_changed):
    """The panel copy ``shadow`` takes the frame's pixels first[y]..last[y] of every row (where it
    differs); ``rows_changed`` marks the rows it wrote."""
    for y in range(frame.shape[0]):
        if first[y] <= last[y]:
            rows_changed[y] = True
            shadow[y, first[y]:last[y] + 1] = frame[y, first[y]:last[y] + 1]


@njit(cache=True)
def rect_cost(planes, lengths, meta, use, frame, x0, y0, x1, y1, room, packet_cost):
    """Estimated wire bytes of one rectangle (inclusive corners): SOLID, or the cheapest of RAW
    and the ``use``d encodings by their prices, plus the overhead of its bands."""
    if is_solid(planes, frame, x0, y0, x1, y1):
        return packet_cost + 2
    bits = np.empty(5, np.int64)
    rect_bits(planes, lengths, meta, use, frame, x0, y0, x1, y1, bits)
    data = 2 * (x1 - x0 + 1) * (y1 - y0 + 1)
    for k in range(5):
        if bits[k] >= 0:
            data = min(data, (bits[k] + 7) // 8)
    return data + packet_cost * (data // room + 1)


@njit(cache=True, inline='always')
def _row_changes(d, y, a, b):
    """Whether row y of the changed mask has a change in columns a..b."""
    for x in range(a, b + 1):
        if d[y, x]:
            return True
    return False


@njit(cache=True)
def _segments(d, y0, y1, out, k, cols, gap, packet_cost, tdelta, first, last):
    """Rectangles of the changes in rows y0..y1-1 (``first``, ``last``: each row's changed
    columns) appended to out from row k; returns k."""
    # bridge a gap when carrying it along (about 2 bytes a pixel, a quarter with TDELTA) is
    # cheaper than a new packet
    if tdelta:
        gap = max(gap, 4 * packet_cost // (y1 - y0))
    else:
        gap = max(gap, packet_cost // (2 * (y1 - y0)))
    a = first[y0:y1].min()
    z = last[y0:y1].max()
    cols[a:z + 1] = False
    for y in range(y0, y1):          # row-major: which columns change anywhere in the band
        for x in range(first[y], last[y] + 1):
            cols[x] |= d[y, x]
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
        r0 = y0   # the first and last rows changing in columns s..e (some row does)
        while not _row_changes(d, r0, max(s, first[r0]), min(e, last[r0])):
            r0 += 1
        r1 = y1 - 1
        while r1 > r0 and not _row_changes(d, r1, max(s, first[r1]), min(e, last[r1])):
            r1 -= 1
        out[k, 0] = s
        out[k, 1] = r0
        out[k, 2] = e
        out[k, 3] = r1
        k += 1
    return k


@njit(cache=True)
def _split_cost(planes, lengths, meta, use, frame, cand, n, room, packet_cost, bound, tie_wins):
    """The estimated cost of a split's n rectangles ``cand``, or -1 once it is sure to lose to
    ``bound`` (>= 0; a tie wins if ``tie_wins``): the sum stops there."""
    cost = 0
    for j in range(n):
        cost += rect_cost(planes, lengths, meta, use, frame, cand[j, 0], cand[j, 1], cand[j, 2], cand[j, 3],
                          room, packet_cost)
        if bound >= 0 and (cost > bound or (cost == bound and not tie_wins)):
            return -1
    return cost


def rect_work(height: int, width: int) -> tuple:
    """find_rects' buffers, kept from frame to frame (allocating them each frame cost page
    faults): rectangles out, each split's proposals, the pixels to price (all False between
    calls), a band's changed columns."""
    return (np.empty((height * width // 2 + height, 4), np.int32),
            np.empty((len(SPLITS), BLOCK * (width // 2 + 1), 4), np.int32),
            np.zeros((height, width), np.bool_), np.empty(width, np.bool_))


@njit(cache=True)
def find_rects(d, frame, room, gap, packet_cost, block_use, prev, pr, first, last, hint, won, frame_no, every,
               weighed, settled, work):
    """Changed mask -> disjoint rectangles (K, 4) int32 [x0, y0, x1, y1], inclusive corners.
    ``first`` and ``last`` are each row's first and last changed column (w, -1 where none:
    prices.row_extents). Per block, the rectangles every split proposes are priced (their pixels
    only, prices.price_marked: ``pr`` holds planes, lengths, meta, tables, hist, thist as
    prices.Prices does) for the encodings ``block_use`` gives the block (one row per BLOCK
    rows: RLE, DELTA, TDELTA over ``prev``, HDELTA); the planes then hold the prices of the
    rectangles returned. A block keeps the split that won it last frame (``hint``, one per
    block, updated; -1: none, as after a frame without changes there) and weighs every split,
    pricing them, only then, when its bands had no encoding but RAW and SOLID (``won[k]`` == 0,
    as prices.block_encodings), until SETTLED weighs in a row kept its split (``settled[k]``,
    updated), or on its turn (block k in frame ``frame_no`` when (frame_no + k) % ``every`` ==
    0); ``weighed[k]`` says which blocks it priced (the others' rectangles are
    not priced: the band encoder tries their encodings for real). Weighing, the last winner is
    costed first, so the others' sums stop as soon as they lose (the choice is the same as
    costing every split whole: the cheapest, the first of equals). ``work``: rect_work's buffers
    (the rectangles returned are a view of its first)."""
    planes, lengths, meta, tables, hist, thist = pr
    out, cand, need, cols = work
    h = d.shape[0]
    counts = np.zeros(len(SPLITS), np.int64)
    rows = last >= 0
    k = 0
    for b0 in range(0, h, BLOCK):
        b1 = min(b0 + BLOCK, h)
        kb = b0 // BLOCK
        weighed[kb] = False
        if not rows[b0:b1].any():
            hint[kb] = -1
            settled[kb] = 0
            continue
        use = block_use[kb]
        weigh = hint[kb] < 0 or won[kb] == 0 or settled[kb] < SETTLED or (frame_no + kb) % every == 0
        weighed[kb] = weigh
        best = max(hint[kb], 0)
        for si in range(len(SPLITS)):
            if not weigh and si != best:
                continue
            bh = (b1 - b0 + SPLITS[si] - 1) // SPLITS[si]
            n = 0
            for y in range(b0, b1, bh):
                n = _segments(d, y, min(y + bh, b1), cand[si], n, cols, gap, packet_cost, use[2], first, last)
            counts[si] = n
            if weigh:
                for j in range(n):
                    need[cand[si, j, 1]:cand[si, j, 3] + 1, cand[si, j, 0]:cand[si, j, 2] + 1] = True
        if weigh:   # the proposals lie within the block's changed columns
            a, z = first[b0:b1].min(), last[b0:b1].max()
            price_marked(frame, prev, d, need, b0, b1, a, z, use, tables, planes, hist, thist)
            need[b0:b1, a:z + 1] = False
            best_cost = _split_cost(planes, lengths, meta, use, frame, cand[best], counts[best], room, packet_cost,
                                    -1, False)
            for si in range(len(SPLITS)):
                if si != best:
                    cost = _split_cost(planes, lengths, meta, use, frame, cand[si], counts[si], room, packet_cost,
                                       best_cost, si < best)
                    if cost >= 0:
                        best_cost = cost
                        best = si
        if weigh:
            settled[kb] = settled[kb] + 1 if best == hint[kb] else 0
        hint[kb] = best
        out[k:k + counts[best]] = cand[best, :counts[best]]
        k += counts[best]
    return out[:k]
