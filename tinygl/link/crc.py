"""CRC-32 of the panel copy from per-row CRCs (numba): only the rows a frame changed are read.

FRAME_END carries zlib.crc32 of the whole frame as big-endian RGB565. CRC-32 is linear over
GF(2): with raw(M) the register after M from 0 (no inversions), raw(A + B) = shift(raw(A), |B|)
^ raw(B), where shift(s, n) runs the register over n zero bytes. So each row's raw CRC is kept,
recomputed (slice-by-8 tables) only for rows whose pixels changed, and the frame's CRC is
Horner's rule over the rows with one precomputed shift by a row's bytes (four 256-entry tables);
a frame that changed many rows takes zlib's CRC instead.
"""
from __future__ import annotations

import zlib

import numpy as np
from numba import njit

POLY = 0xEDB88320   # CRC-32, reflected
MASK = 0xFFFFFFFF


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


@njit(cache=True)
def row_crc(be, a, b, table):
    """The raw CRC (from 0, no inversions) of the bytes be[a:b] (slice-by-8; ``table`` is SLICE
    flattened: table k at k * 256)."""
    c = np.int64(0)
    i = a
    while i + 8 <= b:
        c ^= np.int64(be[i]) | (np.int64(be[i + 1]) << 8) | (np.int64(be[i + 2]) << 16) | (np.int64(be[i + 3]) << 24)
        c = np.int64(table[1792 + (c & 0xFF)] ^ table[1536 + ((c >> 8) & 0xFF)] ^ table[1280 + ((c >> 16) & 0xFF)]
                     ^ table[1024 + (c >> 24)] ^ table[768 + np.int64(be[i + 4])] ^ table[512 + np.int64(be[i + 5])]
                     ^ table[256 + np.int64(be[i + 6])] ^ table[np.int64(be[i + 7])])
        i += 8
    while i < b:
        c = np.int64(table[(c ^ be[i]) & 0xFF]) ^ (c >> 8)
        i += 1
    return c


@njit(cache=True)
def frame_crc(be, rows, dirty, row_bytes, table, shift, start):
    """zlib.crc32 of ``be`` (the frame's bytes, rows of ``row_bytes``): the raw CRCs ``rows`` of
    the rows ``dirty`` marks are recomputed (and their marks cleared), then combined with
    ``shift`` (shift_tables(row_bytes)); ``start`` is the register 0xFFFFFFFF shifted over the
    whole frame."""
    acc = np.int64(0)
    for y in range(rows.shape[0]):
        if dirty[y]:
            rows[y] = row_crc(be, y * row_bytes, (y + 1) * row_bytes, table)
            dirty[y] = False
        acc = (shift[0, acc & 0xFF] ^ shift[1, (acc >> 8) & 0xFF] ^ shift[2, (acc >> 16) & 0xFF]
               ^ shift[3, acc >> 24] ^ rows[y])
    return ~(acc ^ start) & MASK


class FrameCRC:
    """The CRC-32 of an (H, W) RGB565 frame kept as big-endian bytes, from cached row CRCs."""

    def __init__(self, height: int, width: int) -> None:
        self.row_bytes = 2 * width
        self.rows = np.zeros(height, np.int64)
        self.dirty = np.ones(height, np.bool_)   # rows whose CRC is not known
        self.shift = shift_tables(self.row_bytes).astype(np.int64)
        self.start = _zero_shift(MASK, self.row_bytes * height)

    def crc(self, be: np.ndarray, changed_rows: int) -> int:
        """zlib.crc32(be), reading only the rows marked in ``dirty`` since the last call. Where
        ``changed_rows`` (the rows this frame changed) is a third of the rows or more, zlib's own
        over the whole frame instead (it reads about 3x faster than the slice-by-8 loop here;
        the rows stay marked, read once the changes get small)."""
        if 3 * changed_rows >= len(self.dirty):
            return zlib.crc32(be) & MASK
        return int(frame_crc(be, self.rows, self.dirty, self.row_bytes, SLICE, self.shift, self.start))
