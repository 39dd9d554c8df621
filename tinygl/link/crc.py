"""CRC-32 of the panel copy from per-row CRCs (numba): only the rows a frame changed are read.

FRAME_END carries zlib.crc32 of the whole frame as big-endian RGB565. CRC-32 is linear over
GF(2): with raw(M) the register after M from 0 (no inversions), raw(A + B) = shift(raw(A), |B|)
^ raw(B), where shift(s, n) runs the register over n zero bytes. So each row's raw CRC is kept,
recomputed (slice-by-8 tables, straight from the uint16 pixels, four rows side by side so their
table lookups overlap) only for rows whose pixels changed, and the frame's CRC is Horner's rule
over the rows with one precomputed shift by a row's bytes (four 256-entry tables).
"""
from __future__ import annotations

import zlib

import numpy as np
from numba import njit

POLY = 0xEDB88320   # CRC-32, reflected
MASK = 0xFFFFFFFF
LANES = 4           # rows whose CRCs are computed side by side


def _slice_tables() -> np.ndarray:
    """(8, 256) uint32: the byte tables of slice-by-8 (table k: a byte followed by k zero bytes)."""
    c = np.arange(256, dtype=np.uint32)
    for _ in range(8):
        c = np.where(c & 1, (c >> 1) ^ np.uint32(POLY), c >> 1).astype(np.uint32)
    t = np.empty((8, 256), np.uint32)
    t[0] = c
    for k in range(1, 8):
        t[k] = (t[k - 1] >> 8) ^ t[0][t[k - 1] & 0xFF]
    return t


SLICE = _slice_tables().reshape(-1).astype(np.int64)


def _zero_shift(s: int, n: int) -> int:
    """The register s run over n zero bytes (zlib inverts before and after)."""
    return ~zlib.crc32(bytes(n), ~s & MASK) & MASK


def shift_tables(n: int) -> np.ndarray:
    """(4, 256) uint32: shift(s, n) = T[0][s & 255] ^ T[1][s >> 8 & 255] ^ T[2][..] ^ T[3][s >> 24]."""
    basis = np.array([_zero_shift(1 << i, n) for i in range(32)], np.uint32)
    t = np.zeros((4, 256), np.uint32)
    for k in range(4):
        for i in range(8):
            t[k][(np.arange(256) >> i) & 1 == 1] ^= basis[8 * k + i]
    return t


@njit(cache=True, inline='always')
def _step8(c, v0, v1, v2, v3, table):
    """The register c run over four pixels' 8 big-endian bytes (slice-by-8)."""
    c ^= np.int64((v0 >> 8) | ((v0 & 0xFF) << 8) | ((v1 >> 8) << 16) | ((v1 & 0xFF) << 24))
    return (table[1792 + (c & 0xFF)] ^ table[1536 + ((c >> 8) & 0xFF)] ^ table[1280 + ((c >> 16) & 0xFF)]
            ^ table[1024 + ((c >> 24) & 0xFF)] ^ table[768 + (v2 >> 8)] ^ table[512 + (v2 & 0xFF)]
            ^ table[256 + (v3 >> 8)] ^ table[v3 & 0xFF])


@njit(cache=True, inline='always')
def _step1(c, byte, table):
    return table[(c ^ byte) & 0xFF] ^ (c >> 8)


@njit(cache=True)
def row_crc(px, y, table):
    """The raw CRC (from 0, no inversions) of row y of the uint16 pixels ``px`` as big-endian
    bytes (slice-by-8; ``table`` is SLICE flattened: table k at k * 256)."""
    w = px.shape[1]
    c = np.int64(0)
    x = 0
    while x + 4 <= w:
        c = _step8(c, np.int64(px[y, x]), np.int64(px[y, x + 1]), np.int64(px[y, x + 2]), np.int64(px[y, x + 3]),
                   table)
        x += 4
    while x < w:
        v = np.int64(px[y, x])
        c = _step1(_step1(c, v >> 8, table), v & 0xFF, table)
        x += 1
    return c


@njit(cache=True)
def _rows_crc(px, rows, ys, k, table):
    """rows[y] = row_crc(px, y) for the k rows ys[:k], LANES of them side by side."""
    w = px.shape[1]
    j = 0
    while j + LANES <= k:
        y0, y1, y2, y3 = ys[j], ys[j + 1], ys[j + 2], ys[j + 3]
        c0 = c1 = c2 = c3 = np.int64(0)
        for x in range(0, w - 3, 4):
            c0 = _step8(c0, np.int64(px[y0, x]), np.int64(px[y0, x + 1]), np.int64(px[y0, x + 2]),
                        np.int64(px[y0, x + 3]), table)
            c1 = _step8(c1, np.int64(px[y1, x]), np.int64(px[y1, x + 1]), np.int64(px[y1, x + 2]),
                        np.int64(px[y1, x + 3]), table)
            c2 = _step8(c2, np.int64(px[y2, x]), np.int64(px[y2, x + 1]), np.int64(px[y2, x + 2]),
                        np.int64(px[y2, x + 3]), table)
            c3 = _step8(c3, np.int64(px[y3, x]), np.int64(px[y3, x + 1]), np.int64(px[y3, x + 2]),
                        np.int64(px[y3, x + 3]), table)
        for x in range(w - w % 4, w):
            c0 = _step1(_step1(c0, np.int64(px[y0, x]) >> 8, table), np.int64(px[y0, x]) & 0xFF, table)
            c1 = _step1(_step1(c1, np.int64(px[y1, x]) >> 8, table), np.int64(px[y1, x]) & 0xFF, table)
            c2 = _step1(_step1(c2, np.int64(px[y2, x]) >> 8, table), np.int64(px[y2, x]) & 0xFF, table)
            c3 = _step1(_step1(c3, np.int64(px[y3, x]) >> 8, table), np.int64(px[y3, x]) & 0xFF, table)
        rows[y0], rows[y1], rows[y2], rows[y3] = c0, c1, c2, c3
        j += LANES
    for i in range(j, k):
        rows[ys[i]] = row_crc(px, ys[i], table)


@njit(cache=True)
def frame_crc(px, rows, dirty, table, shift, start):
    """zlib.crc32 of the (H, W) uint16 pixels ``px`` as big-endian bytes: the raw CRCs ``rows``
    of the rows ``dirty`` marks are recomputed (and their marks cleared), then combined with
    ``shift`` (shift_tables of a row's bytes); ``start`` is the register 0xFFFFFFFF shifted over
    the whole frame."""
    h = rows.shape[0]
    ys = np.empty(h, np.int64)
    k = 0
    for y in range(h):
        if dirty[y]:
            ys[k] = y
            k += 1
            dirty[y] = False
    _rows_crc(px, rows, ys, k, table)
    acc = np.int64(0)
    for y in range(h):
        acc = (shift[0, acc & 0xFF] ^ shift[1, (acc >> 8) & 0xFF] ^ shift[2, (acc >> 16) & 0xFF]
               ^ shift[3, acc >> 24] ^ rows[y])
    return ~(acc ^ start) & MASK


class FrameCRC:
    """The CRC-32 of an (H, W) RGB565 frame's big-endian bytes, from cached row CRCs."""

    def __init__(self, height: int, width: int) -> None:
        self.rows = np.zeros(height, np.int64)
        self.dirty = np.ones(height, np.bool_)   # rows whose CRC is not known
        self.shift = shift_tables(2 * width).astype(np.int64)
        self.start = _zero_shift(MASK, 2 * width * height)

    def crc(self, px: np.ndarray) -> int:
        """zlib.crc32 of the (H, W) uint16 ``px`` as big-endian bytes, reading only the rows
        marked in ``dirty`` since the last call."""
        return int(frame_crc(px, self.rows, self.dirty, SLICE, self.shift, self.start))
