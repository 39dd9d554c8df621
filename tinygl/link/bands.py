"""Rectangles -> RECT bands (numba): SOLID if uniform, else the smallest of RLE, DELTA, TDELTA and HDELTA, else RAW.

A band is a sub-rectangle of whole rows (and, on payloads narrower than a row, a column strip)
whose encoded pixel data fits ``room`` bytes, so every band is one self-contained RECT packet.
Band records (B, 7) int64: x, y, w, h, encoding, offset, length into one output byte buffer.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from tinygl.link.codec import (NO_PREV, delta_encode_into, delta_len, hdelta_histogram, hdelta_cost, hdelta_encode_into,
                               hdelta_lengths, rle_encode_into, rle_len, step_histogram, table_of,
                               tdelta_encode_into, tdelta_ops, ESCAPE, SYMBOLS)

ENC_RAW, ENC_RLE, ENC_SOLID, ENC_DELTA, ENC_TDELTA, ENC_HDELTA = 0, 1, 2, 3, 4, 5  # tglwire.ENC_* (plain globals for numba)
CANDIDATES = (ENC_RLE, ENC_DELTA, ENC_TDELTA, ENC_HDELTA)  # the columns of the per-row size table
TABLE_BYTES = 16  # a TDELTA band's table, at most (what the per-row sizes leave out)
HDELTA_TABLE_BYTES = 40  # an HDELTA band's header and symbols, typically
HDELTA_MIN_PIXELS = 256  # smaller strips are not tried with HDELTA (its header would eat the gain)
HDELTA_MIN_BITS = 2  # nor strips the other encodings pack below this many bits a pixel (it seldom does better)
OUT_SLACK = 160  # ``out`` bytes beyond 3 * H * W: an HDELTA band may be tried there before it is refused


@njit(cache=True)
def _put(tab, nb, x, y, w, h, enc, off, length):
    tab[nb, 0] = x
    tab[nb, 1] = y
    tab[nb, 2] = w
    tab[nb, 3] = h
    tab[nb, 4] = enc
    tab[nb, 5] = off
    tab[nb, 6] = length
    return nb + 1


@njit(cache=True)
def _raw_bands(frame, x, y, w, h, room, out, o, tab, nb):
    step = room // (2 * w)
    r = 0
    while r < h:
        hh = min(step, h - r)
        start = o
        for yy in range(y + r, y + r + hh):
            for xx in range(x, x + w):
                v = frame[yy, xx]
                out[o] = v >> 8
                out[o + 1] = v & 0xFF
                o += 2
        nb = _put(tab, nb, x, y + r, w, hh, ENC_RAW, start, o - start)
        r += hh
    return nb, o


@njit(cache=True)
def _encode(enc, px, sp, out, lag):
    """Encode px with RLE, DELTA, TDELTA (over the previous pixels sp) or HDELTA (predictor ``lag``)
    into out; returns the length."""
    if enc == ENC_RLE:
        return rle_encode_into(px, out)
    if enc == ENC_DELTA:
        return delta_encode_into(px, out)
    if enc == ENC_HDELTA:
        return hdelta_encode_into(px, out, lag)
    return tdelta_encode_into(px, sp, out)


@njit(cache=True)
def _hdelta_bits(row, lag, lengths):
    """Bits of a row's HDELTA codes (predictor ``lag``) with the strip's code ``lengths``."""
    hist = np.zeros(SYMBOLS, np.int64)
    hdelta_histogram(row, lag, hist)
    bits = 16 * hist[ESCAPE]
    for c in range(SYMBOLS):
        bits += hist[c] * lengths[c]
    return bits


@njit(cache=True)
def _row_size(enc, row, prow, nib_of, no_output, lag, lengths):
    """A row's encoded size; for TDELTA without a table, with the strip's table ``nib_of``; for
    HDELTA without its header, with the strip's predictor ``lag`` and code ``lengths``."""
    if enc == ENC_RLE:
        return rle_len(row)
    if enc == ENC_DELTA:
        return delta_len(row)
    if enc == ENC_HDELTA:
        return (_hdelta_bits(row, lag, lengths) + 7) // 8
    return tdelta_ops(row, prow, nib_of, no_output, 0, False)


@njit(cache=True)
def _strip_code(frame, x, y, w, h, lengths):
    """(lag, bytes): the HDELTA predictor of a strip's bands and the code lengths that price its
    rows (each band gets its own code when encoded): of lag 1 and 2 the cheaper over the rows."""
    best_lag = 1
    best = -1
    trial = np.zeros(SYMBOLS, np.int64)
    for lag in (1, 2):
        hist = np.zeros(SYMBOLS, np.int64)
        for r in range(h):
            hdelta_histogram(frame[y + r, x:x + w], lag, hist)
        hdelta_lengths(hist, trial)
        size = hdelta_cost(hist, trial)
        if best < 0 or size < best:
            best, best_lag = size, lag
            lengths[:] = trial
    return best_lag, best


@njit(cache=True)
def _strip_bands(frame, prev, x, y, w, h, room, allowed, out, o, tab, nb, sizes, scratch):
    """Bands of one strip whose rows fit a payload raw (2 * w <= room): per band the smallest of
    the ``allowed`` encodings (CANDIDATES order; estimated from per-row sizes, checked when
    encoded), RAW where none is smaller. TDELTA codes over ``prev``, the panel's pixels."""
    if not allowed.any():
        return _raw_bands(frame, x, y, w, h, room, out, o, tab, nb)
    use = allowed.copy()
    use[3] = allowed[3] and w * h >= HDELTA_MIN_PIXELS
    nib_of = np.empty(128, np.int64)
    no_output = np.empty(0, np.uint8)
    if use[2]:   # the strip's TDELTA table prices its rows (each band gets its own when encoded)
        hist = np.zeros(128, np.int64)
        for r in range(h):
            step_histogram(frame[y + r, x:x + w], prev[y + r, x:x + w], hist)
        table_of(hist, nib_of)
    lengths = np.zeros(SYMBOLS, np.int64)
    k = len(CANDIDATES)
    total = 0
    for r in range(h):
        row = frame[y + r, x:x + w]
        prow = prev[y + r, x:x + w]
        best = 2 * w
        for e in range(k - 1):
            sizes[r, e] = _row_size(CANDIDATES[e], row, prow, nib_of, no_output, 1, lengths) if use[e] else 4 * w + 16
            best = min(best, sizes[r, e])
        sizes[r, k - 1] = 4 * w + 16
        sizes[r, k] = best
        total += best
    lag = 1
    use[3] = use[3] and 8 * total > HDELTA_MIN_BITS * w * h
    if use[3]:   # HDELTA's rows are priced only where its strip-wide size promises to beat the others
        lag, size = _strip_code(frame, x, y, w, h, lengths)
        use[3] = size < total
    if use[3]:
        total = 0
        for r in range(h):
            sizes[r, k - 1] = _row_size(ENC_HDELTA, frame[y + r, x:x + w], prev[y + r, x:x + w], nib_of, no_output,
                                        lag, lengths)
            sizes[r, k] = min(sizes[r, k], sizes[r, k - 1])
            total += sizes[r, k]
    if total >= 2 * w * h:
        return _raw_bands(frame, x, y, w, h, room, out, o, tab, nb)
    r0 = 0
    while r0 < h:
        r1 = r0
        acc = max(TABLE_BYTES if use[2] else 0, HDELTA_TABLE_BYTES if use[3] else 0)
        while r1 < h and acc + sizes[r1, len(CANDIDATES)] <= room:
            acc += sizes[r1, len(CANDIDATES)]
            r1 += 1
        if r1 == r0:
            r1 = r0 + 1
        while True:
            nb, o, length = _band(frame, prev, x, y, w, r0, r1, room, use, lag, out, o, tab, nb, sizes, scratch)
            if length <= room or r1 - r0 == 1 or length >= 2 * w * (r1 - r0):
                break
            # the rows' sizes underestimated the band (the stream runs across rows): fewer rows
            r1 = r0 + max(1, min(r1 - r0 - 1, (r1 - r0) * room // length))
        if length > room or length >= 2 * w * (r1 - r0):
            nb, o = _raw_bands(frame, x, y + r0, w, r1 - r0, room, out, o, tab, nb)
        r0 = r1
    return nb, o


@njit(cache=True)
def _band(frame, prev, x, y, w, r0, r1, room, allowed, lag, out, o, tab, nb, sizes, scratch):
    """Rows r0..r1-1 of the strip as one band of the allowed encodings, tried from the smallest
    by the rows' sizes until one fits ``room`` and beats RAW; appended if one does.
    Returns (nb, o, length: the band's, or the smallest of the encodings that did not fit)."""
    k = len(CANDIDATES)
    est = np.zeros(k, np.int64)
    for r in range(r0, r1):
        for e in range(k):
            est[e] += sizes[r, e]
    est[3] += HDELTA_TABLE_BYTES   # its header, which the rows' sizes leave out
    n = 0
    for yy in range(y + r0, y + r1):
        for xx in range(x, x + w):
            scratch[0, n] = frame[yy, xx]
            scratch[1, n] = prev[yy, xx]
            n += 1
    missed = -1
    for _ in range(k):
        e = -1
        for c in range(k):
            if allowed[c] and est[c] >= 0 and (e < 0 or est[c] < est[e]):
                e = c
        if e < 0:
            break
        est[e] = -1
        length = _encode(CANDIDATES[e], scratch[0, :n], scratch[1, :n], out[o:], lag)
        if length <= room and length < 2 * n:
            nb = _put(tab, nb, x, y + r0, w, r1 - r0, CANDIDATES[e], o, length)
            return nb, o + length, length
        if missed < 0 or length < missed:
            missed = length  # the best of the misses decides about fewer rows
    return nb, o, missed


@njit(cache=True)
def encode_rects(frame, rects, room, use_rle, use_solid, out, tab, use_delta=False, prev=NO_PREV,
                 use_tdelta=False, use_hdelta=False):
    """Encode every rectangle (rows of ``rects``: x0, y0, x1, y1 inclusive) into bands.

    ``out`` must hold 3 * H * W + OUT_SLACK bytes and ``tab`` H * W + 1 rows. DELTA bands only with
    ``use_delta`` (the device announced ENCMASK_DELTA), HDELTA only with ``use_hdelta``
    (ENCMASK_HDELTA), TDELTA bands only with ``use_tdelta`` and
    ``prev``, the image the panel shows (a v2 device announcing ENCMASK_TDELTA, whose shadow
    frame holds it; codec.NO_PREV when there is none). Returns (bands, bytes used). Callers pass every
    argument with these types, so the kernel compiles once.
    """
    h_all, w_all = frame.shape
    sizes = np.empty((h_all, len(CANDIDATES) + 1), np.int64)
    scratch = np.empty((2, h_all * w_all), np.uint16)
    has_prev = prev.shape[0] != 0
    allowed = np.array([use_rle, use_delta, use_tdelta and has_prev, use_hdelta])
    base = prev if has_prev else frame
    nb = 0
    o = 0
    for k in range(rects.shape[0]):
        x, y = rects[k, 0], rects[k, 1]
        w, h = rects[k, 2] - x + 1, rects[k, 3] - y + 1
        if use_solid:
            c = frame[y, x]
            same = True
            for yy in range(y, y + h):
                for xx in range(x, x + w):
                    if frame[yy, xx] != c:
                        same = False
                        break
                if not same:
                    break
            if same:
                out[o] = c >> 8
                out[o + 1] = c & 0xFF
                nb = _put(tab, nb, x, y, w, h, ENC_SOLID, o, 2)
                o += 2
                continue
        sw = min(w, room // 2)
        for cx in range(x, x + w, sw):
            nb, o = _strip_bands(frame, base, cx, y, min(sw, x + w - cx), h, room, allowed, out, o,
                                 tab, nb, sizes, scratch)
    return nb, o


@njit(cache=True)
def pack_entries(tab, data, max_payload, entry_size, out, ends):
    """v2 RECTS payloads: each band as an entry (<HHHHBH header, then its data) in ``out``, a new
    payload started where the next entry would pass ``max_payload``. ``ends[i]`` is where
    payload i ends in ``out``; returns the number of payloads."""
    o = 0
    start = 0
    n = 0
    for b in range(tab.shape[0]):
        size = entry_size + tab[b, 6]
        if o > start and o - start + size > max_payload:
            ends[n] = o
            n += 1
            start = o
        for i in range(4):
            out[o + 2 * i] = tab[b, i] & 0xFF
            out[o + 2 * i + 1] = tab[b, i] >> 8
        out[o + 8] = tab[b, 4]
        out[o + 9] = tab[b, 6] & 0xFF
        out[o + 10] = tab[b, 6] >> 8
        off = tab[b, 5]
        for k in range(tab[b, 6]):
            out[o + entry_size + k] = data[off + k]
        o += size
    if o > start:
        ends[n] = o
        n += 1
    return n
