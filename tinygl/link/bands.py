"""Rectangles -> RECT bands (numba): SOLID if uniform, else the cheapest of RLE, DELTA, TDELTA and HDELTA by price, else RAW.

A band is a sub-rectangle of whole rows (and, on payloads narrower than a row, a column strip)
whose encoded pixel data fits ``room`` bytes, so every band is one self-contained RECT packet.
Band records (B, 7) int64: x, y, w, h, encoding, offset, length into one output byte buffer.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from tinygl.firmware.tglwire import RECT_HEADER_SIZE
from tinygl.link.codec import (NO_PREV, SYMBOLS, delta_encode_into, hdelta_encode_into, rle_encode_into, rle_len,
                               tdelta_encode_into)
from tinygl.link.prices import (P_DELTA, P_HD1, P_HD2, P_RLE, P_TDELTA, PLANES, SCALE_ONE, band_header_bits, is_solid,
                                price_planes, rect_ranges, row_bits)

ENC_RAW, ENC_RLE, ENC_SOLID, ENC_DELTA, ENC_TDELTA, ENC_HDELTA = 0, 1, 2, 3, 4, 5  # tglwire.ENC_* (plain globals for numba)
OUT_SLACK = 160  # ``out`` bytes the encoder keeps beyond 3 * H * W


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


@njit(cache=True, inline='always')
def _encode(enc, lag, px, sp, out):
    """Encode px with ``enc`` (RLE, DELTA, TDELTA over the previous pixels sp, HDELTA with
    predictor ``lag``, 0: the shorter of 1 and 2) into out; returns the length."""
    if enc == ENC_RLE:
        return rle_encode_into(px, out)
    if enc == ENC_DELTA:
        return delta_encode_into(px, out)
    if enc == ENC_TDELTA:
        return tdelta_encode_into(px, sp, out)
    return hdelta_encode_into(px, out, lag)


ENC_OF_PLANE = (ENC_RLE, ENC_DELTA, ENC_TDELTA, ENC_HDELTA, ENC_HDELTA)   # price plane -> encoding
ENC_OF_USE = (ENC_RLE, ENC_DELTA, ENC_TDELTA, ENC_HDELTA)   # a ``use`` flag's index (block_use's order) -> encoding


@njit(cache=True, inline='always')
def _strip_bands(frame, prev, x, y, w, h, room, use, pr, out, o, tab, nb, rows, scratch):
    """Bands of one strip whose rows fit a payload raw (2 * w <= room): each as many rows as fit
    ``room`` by the prices of the ``use``d encodings (``pr``: planes, lengths, meta, scale, calib
    as prices.Prices holds them), given the cheapest by its price, encoded once; RAW where that
    is not smaller. TDELTA codes over ``prev``, the panel's pixels. A band whose real size passes
    ``room`` is tried with the next cheapest encoding, then with fewer rows."""
    planes, lengths, meta, scale, calib = pr
    if not use.any():
        return _raw_bands(frame, x, y, w, h, room, out, o, tab, nb)
    k = 5
    acc = np.empty(k, np.int64)
    est = np.empty(k, np.int64)
    r0 = 0
    while r0 < h:
        band_header_bits(meta, use, acc)
        r1 = r0
        while r1 < h:   # as many rows as the cheapest encoding fits in room, by the prices
            rows[r1, :] = 0
            row_bits(planes, lengths, use, frame, x, x + w - 1, y + r1, r1 == r0, rows[r1])
            fits = False
            for e in range(k):
                if acc[e] >= 0 and (acc[e] + rows[r1, e]) * scale[e] <= 8 * SCALE_ONE * room:
                    fits = True
            if not fits:
                break
            for e in range(k):
                if acc[e] >= 0:
                    acc[e] += rows[r1, e]
            r1 += 1
        if r1 == r0:
            r1 = r0 + 1
        while True:
            band_header_bits(meta, use, est)
            for r in range(r0, r1):
                for e in range(k):
                    if est[e] >= 0:
                        est[e] += rows[r, e]
            nb, o, length = _band(frame, prev, x, y, w, r0, r1, room, est, scale, calib, out, o, tab, nb, scratch)
            if length <= room or r1 - r0 == 1 or length >= 2 * w * (r1 - r0):
                break
            # the prices underestimated the band: fewer rows
            r1 = r0 + max(1, min(r1 - r0 - 1, (r1 - r0) * room // length))
        if length > room or length >= 2 * w * (r1 - r0):
            nb, o = _raw_bands(frame, x, y + r0, w, r1 - r0, room, out, o, tab, nb)
        r0 = r1
    return nb, o


@njit(cache=True, inline='always')
def _gather(frame, prev, x, y, w, h, with_prev, scratch):
    """The pixels of the rectangle (x, y, w, h) row-major into scratch[0], the previous ones into
    scratch[1] if ``with_prev`` (TDELTA's); returns their number."""
    n = 0
    for yy in range(y, y + h):
        for xx in range(x, x + w):
            scratch[0, n] = frame[yy, xx]
            n += 1
    if with_prev:
        n = 0
        for yy in range(y, y + h):
            for xx in range(x, x + w):
                scratch[1, n] = prev[yy, xx]
                n += 1
    return n


@njit(cache=True, inline='always')
def _band(frame, prev, x, y, w, r0, r1, room, est, scale, calib, out, o, tab, nb, scratch):
    """Rows r0..r1-1 of the strip as one band, encoded with the cheapest encoding by ``est``
    (priced bits per plane, -1 for the unused, times ``scale``), then the next cheapest while one
    does not fit ``room`` or beat RAW; appended if one does, its priced and real bits added to
    ``calib``. Returns (nb, o, length: the band's, or the smallest of the encodings that did not fit)."""
    n = _gather(frame, prev, x, y + r0, w, r1 - r0, est[P_TDELTA] >= 0, scratch)
    missed = -1
    for c in range(est.shape[0]):
        if est[c] >= 0:
            est[c] = est[c] * scale[c] // SCALE_ONE
    for _ in range(est.shape[0]):
        e = -1
        for c in range(est.shape[0]):
            if est[c] >= 0 and (e < 0 or est[c] < est[e]):
                e = c
        if e < 0 or est[e] >= 16 * n:
            break
        priced = est[e] * SCALE_ONE // scale[e]
        est[e] = -1
        if e == P_HD1 or e == P_HD2:
            est[P_HD1] = -1   # the other lag would miss as well
            est[P_HD2] = -1
        enc = ENC_OF_PLANE[e]
        length = _encode(enc, e - P_HD1 + 1 if enc == ENC_HDELTA else 0, scratch[0, :n], scratch[1, :n], out[o:])
        calib[e, 0] += priced
        calib[e, 1] += 8 * length
        if length <= room and length < 2 * n:
            nb = _put(tab, nb, x, y + r0, w, r1 - r0, enc, o, length)
            return nb, o + length, length
        if missed < 0 or length < missed:
            missed = length  # the best of the misses decides about fewer rows
    if missed < 0:
        missed = 2 * n
    return nb, o, missed


@njit(cache=True)
def _uniform(frame, x0, y0, x1, y1):
    """Whether every pixel of the rectangle (inclusive corners) has the colour of its first."""
    c = frame[y0, x0]
    for y in range(y0, y1 + 1):
        for x in range(x0, x1 + 1):
            if frame[y, x] != c:
                return False
    return True


@njit(cache=True, inline='always')
def _tried(frame, prev, x, y, w, r0, r1, use, lag, out, o, spare, scratch):
    """Rows r0..r1-1 of a strip encoded with each ``use``d encoding (HDELTA with predictor
    ``lag``, 0: the shorter of 1 and 2; TDELTA over ``prev``; DELTA; then RLE, counted only
    until it loses) for real, the smallest kept at out[o:] (``spare`` holds the others
    while they are tried); returns (encoding, length)."""
    n = _gather(frame, prev, x, y + r0, w, r1 - r0, use[2], scratch)
    px, sp = scratch[0, :n], scratch[1, :n]
    best, size = ENC_RAW, 2 * n
    for e in range(3, 0, -1):
        if use[e]:
            enc = ENC_OF_USE[e]
            dst = out[o:] if best == ENC_RAW else spare
            length = _encode(enc, lag, px, sp, dst)
            if length < size:
                if best != ENC_RAW:
                    out[o:o + length] = spare[:length]
                best, size = enc, length
    # RLE last, counted only until it loses
    if use[0] and rle_len(px, size - 1) < size:
        best, size = ENC_RLE, rle_encode_into(px, out[o:])
    return best, size


@njit(cache=True, inline='always')
def _tried_bands(frame, prev, x, y, w, h, room, use, lag, out, o, tab, nb, spare, scratch):
    """Bands of one strip (2 * w <= room) whose rectangle was not priced: each band's
    encodings tried for real (_tried), as many rows as the last band's bytes per row say fit
    ``room`` (all rows first), fewer while it does not fit; RAW where nothing is smaller."""
    r0 = 0
    rows = h
    while r0 < h:
        r1 = min(h, r0 + rows)
        while True:
            enc, length = _tried(frame, prev, x, y, w, r0, r1, use, lag, out, o, spare, scratch)
            if length <= room or r1 - r0 == 1 or enc == ENC_RAW:
                break
            r1 = r0 + max(1, min(r1 - r0 - 1, (r1 - r0) * room * 15 // (16 * length)))
        if enc == ENC_RAW or length > room:
            nb, o = _raw_bands(frame, x, y + r0, w, r1 - r0, room, out, o, tab, nb)
        else:
            nb = _put(tab, nb, x, y + r0, w, r1 - r0, enc, o, length)
            o += length
            rows = max(1, (r1 - r0) * room * 15 // (16 * max(length, 1)))
        r0 = r1
    return nb, o


def band_work(height: int, width: int, out_size: int) -> tuple:
    """encode_priced's buffers, kept from frame to frame (allocating them each frame cost page
    faults): each row's priced bits, a band's pixels and previous pixels, a spare output of
    ``out_size`` bytes (the output's)."""
    return np.empty((height, 5), np.int64), np.empty((2, height * width), np.uint16), np.empty(out_size, np.uint8)


PLANE_OF = np.array([-1, P_RLE, -1, P_DELTA, P_TDELTA, P_HD1])   # encoding -> its price plane (HDELTA's lag 1)


@njit(cache=True)
def encode_priced(frame, rects, room, use_solid, out, tab, prev, block_use, block, planes, lengths, meta, scale,
                  calib, won, weighed, work):
    """encode_rects with the frame's prices already made (prices.Prices: planes over the
    rectangles, lengths, meta, scale; ``calib`` gathers the bands' priced and real bits). A
    rectangle in rows y // ``block`` == k (each lies in one) uses the encodings ``block_use[k]``
    (RLE, DELTA, TDELTA over ``prev``, HDELTA): priced for them (the planes it has) where
    ``weighed[k]``, else each band tried for real (_tried_bands) with the encodings the block's
    bands had last frame and RLE (``block_use``; HDELTA with the predictors they had: ``won[k]``
    on entry); ``won[k]`` then gets the bit 1 << PLANE_OF[encoding] of each band
    encoded there (HDELTA: P_HD1 + its predictor - 1). ``work``: band_work's buffers."""
    rows, scratch, spare = work
    last = won.copy()
    won[:] = 0
    base = prev if prev.shape[0] != 0 else frame
    pr = (planes, lengths, meta, scale, calib)
    nb = 0
    o = 0
    for k in range(rects.shape[0]):
        x, y = rects[k, 0], rects[k, 1]
        w, h = rects[k, 2] - x + 1, rects[k, 3] - y + 1
        kb = y // block
        priced = weighed[kb]
        if use_solid and (is_solid(planes, frame, x, y, x + w - 1, y + h - 1) if priced
                          else _uniform(frame, x, y, x + w - 1, y + h - 1)):
            c = frame[y, x]
            out[o] = c >> 8
            out[o + 1] = c & 0xFF
            nb = _put(tab, nb, x, y, w, h, ENC_SOLID, o, 2)
            o += 2
            continue
        use = block_use[kb]
        start = nb
        sw = min(w, room // 2)
        for cx in range(x, x + w, sw):
            if priced:
                nb, o = _strip_bands(frame, base, cx, y, min(sw, x + w - cx), h, room, use, pr, out, o,
                                     tab, nb, rows, scratch)
            else:
                hd = (last[kb] >> P_HD1) & 3
                nb, o = _tried_bands(frame, base, cx, y, min(sw, x + w - cx), h, room, use, 0 if hd == 3 else hd,
                                     out, o, tab, nb, spare, scratch)
        for b in range(start, nb):
            plane = PLANE_OF[tab[b, 4]]
            if plane == P_HD1:
                plane += out[tab[b, 5]] - 1   # the band's predictor
            if plane >= 0:
                won[kb] |= 1 << plane
    return nb, o


def encode_rects(frame: np.ndarray, rects: np.ndarray, room: int, use_rle: bool, use_solid: bool, out: np.ndarray,
                 tab: np.ndarray, use_delta: bool = False, prev: np.ndarray = NO_PREV, use_tdelta: bool = False,
                 use_hdelta: bool = False) -> tuple[int, int]:
    """Encode every rectangle (rows of ``rects``: x0, y0, x1, y1 inclusive) into bands.

    ``out`` must hold 3 * H * W + OUT_SLACK bytes and ``tab`` H * W + 1 rows. DELTA bands only with
    ``use_delta`` (the device announced ENCMASK_DELTA), HDELTA only with ``use_hdelta``
    (ENCMASK_HDELTA), TDELTA bands only with ``use_tdelta`` and
    ``prev``, the image the panel shows (a v2 device announcing ENCMASK_TDELTA, whose shadow
    frame holds it; codec.NO_PREV when there is none). The rectangles are priced here (the
    encoder prices a frame once for its search and its bands: encode_priced). Returns (bands,
    bytes used). Python around the compiled steps, so encode_priced's code is compiled once.
    """
    h_all, w_all = frame.shape
    has_prev = prev.shape[0] != 0
    use = np.array([use_rle, use_delta, use_tdelta and has_prev, use_hdelta], np.bool_)
    lo = np.empty(h_all, np.int64)
    hi = np.empty(h_all, np.int64)
    rect_ranges(rects, h_all, w_all, lo, hi)
    d = np.zeros((h_all, w_all), np.bool_)
    for x0, y0, x1, y1 in rects.tolist():
        d[y0:y1 + 1, x0:x1 + 1] = True
    planes = np.empty((PLANES, h_all, w_all + 1), np.int32)
    lengths = np.zeros((2, SYMBOLS + 1), np.int64)
    meta = np.zeros(5, np.int64)
    price_planes(frame, prev, d, lo, hi, use, planes, lengths, meta)
    return encode_priced(frame, rects, room, use_solid, out, tab, prev, use.reshape(1, 4), h_all, planes, lengths,
                         meta, np.full(5, SCALE_ONE, np.int64), np.zeros((5, 2), np.int64), np.zeros(1, np.int64),
                         np.ones(1, np.bool_), band_work(h_all, w_all, out.shape[0]))


@njit(cache=True)
def pack_entries(tab, data, max_payload, entry_size):
    """Each band as an entry (<HHHHB header, then <H data length if ``entry_size`` is a RECTS
    entry's 11 bytes, then its data) in one new byte array, a new payload started where the next
    entry would pass ``max_payload`` (0: one payload per entry, RECT payloads). Returns the
    array, ``ends`` (where payload i ends in it) and the number of payloads."""
    total = 0
    for b in range(tab.shape[0]):
        total += entry_size + tab[b, 6]
    out = np.empty(total, np.uint8)
    ends = np.empty(max(tab.shape[0], 1), np.int64)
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
        if entry_size > RECT_HEADER_SIZE:
            out[o + 9] = tab[b, 6] & 0xFF
            out[o + 10] = tab[b, 6] >> 8
        off = tab[b, 5]
        out[o + entry_size:o + size] = data[off:off + tab[b, 6]]   # a slice copy: about 3x faster than by byte
        o += size
    if o > start:
        ends[n] = o
        n += 1
    return out, ends, n
