"""Fast host-side pixel codecs for RECT payloads: RAW big-endian RGB565, RLE, DELTA, TDELTA and HDELTA (numba kernels).

RLE, DELTA, TDELTA and HDELTA here are byte-for-byte the reference encoders of firmware/tglwire.py
(greedy, canonical), compiled with numba so a 240x240 frame encodes in well under a millisecond.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from tinygl.firmware import tglwire


@njit(cache=True)
def rle_encode_into(px, out):
    """numba kernel: RLE of the 1-D uint16 pixels ``px`` into ``out`` (uint8, >= 3*len+3); returns the length."""
    n = px.shape[0]
    o = 0
    i = 0
    while i < n:
        v = px[np.uintp(i)]
        r = 1
        while i + r < n and r < 129 and px[np.uintp(i + r)] == v:
            r += 1
        if r >= 2:
            out[o] = 0x7E + r
            out[o + 1] = v >> 8
            out[o + 2] = v & 0xFF
            o += 3
            i += r
            continue
        j = i + 1
        while j < n and j - i < 128:
            if j + 1 < n and px[np.uintp(j)] == px[np.uintp(j + 1)]:
                break
            j += 1
        out[o] = j - i - 1
        o += 1
        for k in range(i, j):
            out[o] = px[k] >> 8
            out[o + 1] = px[k] & 0xFF
            o += 2
        i = j
    return o


@njit(cache=True)
def rle_len(px, cap):
    """numba kernel: length in bytes of the RLE of the 1-D uint16 pixels ``px`` (same greedy
    rules), or a length past ``cap`` as soon as it passes cap (the rest left uncounted)."""
    n = px.shape[0]
    o = 0
    i = 0
    while i < n:
        v = px[np.uintp(i)]
        r = 1
        while i + r < n and r < 129 and px[np.uintp(i + r)] == v:
            r += 1
        if r >= 2:
            o += 3
            i += r
            if o > cap:
                return o
            continue
        j = i + 1
        while j < n and j - i < 128:
            if j + 1 < n and px[np.uintp(j)] == px[np.uintp(j + 1)]:
                break
            j += 1
        o += 1 + 2 * (j - i)
        i = j
        if o > cap:
            return o
    return o


NO_PREV = np.zeros((0, 0), np.uint16)  # "no previous frame" (TDELTA not used): one array type for the kernels
_NIB_OF_CODE = np.array(tglwire.DELTA_NIB_OF_CODE, np.int64)
MAX_REPEAT = tglwire.DELTA_MAX_REPEAT
MAX_LITERAL = tglwire.DELTA_MAX_LITERAL
MAX_PAIRS = tglwire.DELTA_MAX_PAIRS
NIBBLE_MIN = tglwire.DELTA_NIBBLE_MIN
REPEAT_BREAK = tglwire.DELTA_REPEAT_BREAK


@njit(cache=True)
def delta_code(a, b):
    """numba twin of tglwire.delta_code: the 0rrgggbb byte stepping pixel a to b, or -1."""
    a = np.int64(a)
    b = np.int64(b)
    dr = (b >> 11) - (a >> 11)
    dg = ((b >> 5) & 63) - ((a >> 5) & 63)
    db = (b & 31) - (a & 31)
    if -2 <= dr <= 1 and -4 <= dg <= 3 and -2 <= db <= 1:
        return ((dr + 2) << 5) | ((dg + 4) << 2) | (db + 2)
    return -1


@njit(cache=True)
def nibble_code(a, b):
    c = delta_code(a, b)
    return _NIB_OF_CODE[c] if c >= 0 else -1


@njit(cache=True)
def _delta(px, out, write):
    """DELTA of the 1-D uint16 pixels ``px`` (tglwire.delta_encode's rules); writes ``out`` if ``write``."""
    n = px.shape[0]
    o = 0
    p = 0
    i = 0
    while i < n:
        r = 0
        while i + r < n and r < MAX_REPEAT and px[i + r] == p:
            r += 1
        if r >= 2:
            if write:
                out[o] = 0x80 | (r - 1)
            o += 1
            i += r
            continue
        run = 0
        q = p
        while i + run < n and run < 2 * MAX_PAIRS and nibble_code(q, px[i + run]) >= 0:
            if run and px[i + run] == q:
                k = 1
                while k < REPEAT_BREAK and i + run + k < n and px[i + run + k] == q:
                    k += 1
                if k >= REPEAT_BREAK:
                    break
            q = px[i + run]
            run += 1
        if run >= NIBBLE_MIN:
            pairs = run // 2
            if write:
                out[o] = 0xE0 | (pairs - 1)
                for k in range(pairs):
                    a = px[i + 2 * k]
                    out[o + 1 + k] = (nibble_code(p, a) << 4) | nibble_code(a, px[i + 2 * k + 1])
                    p = px[i + 2 * k + 1]
            o += 1 + pairs
            i += 2 * pairs
            p = px[i - 1]
            continue
        c = delta_code(p, px[i])
        if c >= 0:
            if write:
                out[o] = c
            o += 1
            p = px[i]
            i += 1
            continue
        k = i + 1
        while k < n and k - i < MAX_LITERAL and delta_code(px[k - 1], px[k]) < 0:
            k += 1
        if write:
            out[o] = 0xC0 | (k - i - 1)
            for j in range(i, k):
                out[o + 1 + 2 * (j - i)] = px[j] >> 8
                out[o + 2 + 2 * (j - i)] = px[j] & 0xFF
        o += 1 + 2 * (k - i)
        p = px[k - 1]
        i = k
    return o


@njit(cache=True)
def delta_encode_into(px, out):
    """numba kernel: DELTA of the 1-D uint16 pixels ``px`` into ``out`` (uint8, at least
    2*len + len//32 + 2 bytes); returns the length."""
    return _delta(px, out, True)


@njit(cache=True)
def delta_len(px):
    """numba kernel: length in bytes of the DELTA of the 1-D uint16 pixels ``px``."""
    return _delta(px, np.empty(0, np.uint8), False)


ZERO_CODE = tglwire.DELTA_ZERO
MAX_TABLE = tglwire.TDELTA_MAX_TABLE


@njit(cache=True)
def table_of(hist, nib_of):
    """TDELTA's table from a step histogram (tglwire.tdelta_table's choice: the up to 15 most
    frequent steps but none, by count, then by code): fills ``nib_of`` (128 int64: code ->
    nibble, -1 if none; no change -> 0) and returns the table size. Clears hist[ZERO_CODE]."""
    hist[ZERO_CODE] = 0
    nib_of[:] = -1
    nib_of[ZERO_CODE] = 0
    top = np.empty(MAX_TABLE, np.int64)   # the steps chosen so far, best first (an insertion sort)
    t = 0
    for c in range(128):
        h = hist[c]
        if h == 0 or (t == MAX_TABLE and h <= hist[top[t - 1]]):
            continue
        j = min(t, MAX_TABLE - 1)
        while j > 0 and hist[top[j - 1]] < h:   # after the equals: they have smaller codes
            top[j] = top[j - 1]
            j -= 1
        top[j] = c
        t = min(t + 1, MAX_TABLE)
    for k in range(t):
        nib_of[top[k]] = k + 1
    return t


@njit(cache=True)
def _tdelta(px, sp, out, write):
    """TDELTA of the 1-D uint16 pixels ``px`` over the shadow pixels ``sp`` (tglwire.tdelta_encode's
    rules); writes ``out`` if ``write``; returns the length. Each pixel's step code is found
    first (step_code, no branch: the pass vectorises), then the table from their histogram (four
    interleaved counts, so consecutive equal codes do not wait on each other), then the operations."""
    n = px.shape[0]
    codes = np.empty(n + REPEAT_BREAK, np.uint8)
    for i in range(n):
        codes[i] = step_code(sp[i], px[i])
    codes[n:] = ESCAPE   # past the end: no stretch of unchanged pixels runs on
    counts = np.zeros((4, ESCAPE + 1), np.int64)
    for i in range(0, n - 3, 4):
        counts[0, codes[i]] += 1
        counts[1, codes[i + 1]] += 1
        counts[2, codes[i + 2]] += 1
        counts[3, codes[i + 3]] += 1
    for i in range(n - n % 4, n):
        counts[0, codes[i]] += 1
    hist = counts[0] + counts[1] + counts[2] + counts[3]
    nib_of = np.full(ESCAPE + 1, -1, np.int64)   # code -> nibble (-1: none; ESCAPE: none)
    t = table_of(hist[:128], nib_of[:128])
    if write:
        out[0] = t
        for c in range(128):
            if nib_of[c] > 0:
                out[nib_of[c]] = c
    return tdelta_ops(px, codes, nib_of, out, 1 + t, write)


@njit(cache=True)
def tdelta_ops(px, codes, nib_of, out, o, write):
    """TDELTA's operations for ``px`` from out[o] (written if ``write``), given each pixel's step
    code from its shadow pixel (``codes``, ESCAPE where none, REPEAT_BREAK ESCAPEs past the end)
    and the table (``nib_of``: code -> nibble, -1 if none); returns the end offset."""
    n = px.shape[0]
    i = 0
    while i < n:
        r = 0
        while r < MAX_REPEAT and codes[np.uintp(i + r)] == ZERO_CODE:
            r += 1
        if r >= 2:
            if write:
                out[o] = 0x80 | (r - 1)
            o += 1
            i += r
            continue
        run = 0
        while i + run < n and run < 2 * MAX_PAIRS and nib_of[codes[np.uintp(i + run)]] >= 0:
            if run and _unchanged_stretch(codes, i + run):
                break
            run += 1
        if run >= NIBBLE_MIN:
            pairs = run // 2
            if write:
                out[o] = 0xE0 | (pairs - 1)
                for k in range(pairs):
                    out[o + 1 + k] = (nib_of[codes[i + 2 * k]] << 4) | nib_of[codes[i + 2 * k + 1]]
            o += 1 + pairs
            i += 2 * pairs
            continue
        c = codes[np.uintp(i)]
        if c != ESCAPE:
            if write:
                out[o] = c
            o += 1
            i += 1
            continue
        k = i + 1
        while k < n and k - i < MAX_LITERAL and codes[np.uintp(k)] == ESCAPE:
            k += 1
        if write:
            out[o] = 0xC0 | (k - i - 1)
            for j in range(i, k):
                out[o + 1 + 2 * (j - i)] = px[j] >> 8
                out[o + 2 + 2 * (j - i)] = px[j] & 0xFF
        o += 1 + 2 * (k - i)
        i = k
    return o


@njit(cache=True, inline='always')
def _unchanged_stretch(codes, i):
    """Whether REPEAT_BREAK pixels from i on are unchanged (where a nibble run stops)."""
    for k in range(REPEAT_BREAK):
        if codes[np.uintp(i + k)] != ZERO_CODE:
            return False
    return True


@njit(cache=True)
def tdelta_encode_into(px, sp, out):
    """numba kernel: TDELTA of ``px`` over the shadow pixels ``sp`` into ``out`` (uint8, at least
    2*len + len//32 + 17 bytes); returns the length."""
    return _tdelta(px, sp, out, True)


@njit(cache=True)
def tdelta_len(px, sp):
    """numba kernel: length in bytes of the TDELTA of ``px`` over ``sp``."""
    return _tdelta(px, sp, np.empty(0, np.uint8), False)


ESCAPE = tglwire.HDELTA_ESCAPE
SYMBOLS = tglwire.HDELTA_SYMBOLS
MAX_LEN = tglwire.HDELTA_MAX_LEN
HEADER = tglwire.HDELTA_HEADER
RUN = tglwire.HDELTA_RUN
RUNS = tglwire.HDELTA_RUNS


@njit(cache=True)
def _huffman_depths(counts, n, depth, work):
    """numba twin of tglwire._huffman_depths: lengths of the n >= 2 ascending counts into depth[:n]
    (``work``: at least 6 * n int64 of scratch, nothing read before it is written)."""
    weight = work[:2 * n - 1]
    parent = work[2 * n:4 * n - 1]
    d = work[4 * n:6 * n - 1]
    weight[:n] = counts[:n]
    li = 0
    ii = n
    for nxt in range(n, 2 * n - 1):
        total = 0
        for _ in range(2):
            if li < n and (ii >= nxt or weight[li] <= weight[ii]):
                parent[li] = nxt
                total += weight[li]
                li += 1
            else:
                parent[ii] = nxt
                total += weight[ii]
                ii += 1
        weight[nxt] = total
    d[2 * n - 2] = 0
    for k in range(2 * n - 3, -1, -1):
        d[k] = d[parent[k]] + 1
    worst = 0
    for k in range(n):
        depth[k] = d[k]
        worst = max(worst, d[k])
    return worst


@njit(cache=True)
def hdelta_lengths(hist, lengths):
    """numba twin of tglwire.hdelta_lengths: fills ``lengths`` (SYMBOLS int64) from ``hist``. One
    scratch array for all its buffers (six allocations were about half of its 5 us a call)."""
    work = np.empty(9 * SYMBOLS, np.int64)
    counts = work[:SYMBOLS]
    syms = work[SYMBOLS:2 * SYMBOLS]
    n = 0
    for c in range(SYMBOLS):   # the symbols used, by count, then symbol (an insertion sort: few are used)
        if hist[c] > 0:
            j = n
            while j > 0 and counts[j - 1] > hist[c]:
                counts[j] = counts[j - 1]
                syms[j] = syms[j - 1]
                j -= 1
            counts[j] = hist[c]
            syms[j] = c
            n += 1
    lengths[:] = 0
    if n == 1:
        lengths[syms[0]] = 1
    elif n > 1:
        depth = work[2 * SYMBOLS:3 * SYMBOLS]
        while _huffman_depths(counts, n, depth, work[3 * SYMBOLS:]) > MAX_LEN:
            for k in range(n):
                counts[k] = (counts[k] + 1) >> 1
        for k in range(n):
            lengths[syms[k]] = depth[k]


@njit(cache=True)
def hdelta_cost(hist, lengths):
    """Bytes of an HDELTA stream whose symbols have ``hist`` and code ``lengths`` (header included)."""
    bits = 16 * hist[ESCAPE]
    used = 0
    for c in range(SYMBOLS):
        bits += hist[c] * lengths[c]
        if lengths[c]:
            used += 1
    return HEADER + used + (bits + 7) // 8


@njit(cache=True)
def step_code(a, b):
    """delta_code without branches (vectorisable): the 0rrgggbb byte stepping a to b, or ESCAPE."""
    a = np.int32(a)
    b = np.int32(b)
    dr = (b >> 11) - (a >> 11) + 2
    dg = ((b >> 5) & 63) - ((a >> 5) & 63) + 4
    db = (b & 31) - (a & 31) + 2
    bad = (dr & ~3) | (dg & ~7) | (db & ~3)
    return np.int32(ESCAPE) if bad else (dr << 5) | (dg << 2) | db


@njit(cache=True)
def _put_stretch(sym, m, run):
    """HDELTA's codes of ``run`` >= 4 pixels equal to their predictor written at sym[m:] (greedy
    runs of 4 << k, the rest no-change steps); returns the new end."""
    while run >= 4:
        k = 0
        while k < RUNS - 1 and 8 << k <= run:
            k += 1
        sym[m] = RUN + k
        m += 1
        run -= 4 << k
    for _ in range(run):
        sym[m] = ZERO_CODE
        m += 1
    return m


@njit(cache=True)
def hdelta_symbols(px, lag, sym, pos):
    """HDELTA's codes for ``px`` with predictor ``lag`` (tglwire._hdelta_symbols) into sym[:m]
    and each code's first pixel into pos[:m] (both at least len(px) long); returns m. Each
    pixel's step code from its predictor is found first, in sym itself (no branch, from slices
    of the pixels so no index can be negative: the pass vectorises), then the codes are kept in
    place, each stretch of 4 or more unchanged pixels rewritten as runs where it ends (m <= i:
    a code is read before it is overwritten)."""
    n = px.shape[0]
    for i in range(min(lag, n)):
        sym[i] = step_code(np.uint16(0), px[i])
    before, now, dst = px[:max(n - lag, 0)], px[lag:], sym[lag:n]
    for i in range(now.shape[0]):
        dst[i] = step_code(before[i], now[i])
    m = 0
    run = 0
    for i in range(n):
        c = sym[i]
        same = c == ZERO_CODE
        if not same and run >= 4:
            m = _put_stretch(sym, m - run, run)
        sym[m] = c
        pos[m] = i
        m += 1
        run = run + 1 if same else 0
    if run >= 4:
        m = _put_stretch(sym, m - run, run)
    return m


@njit(cache=True)
def _symbol_size(sym, m, hist, lengths):
    """Bytes of the HDELTA stream of the codes sym[:m] (header included), exact: fills ``hist``
    and ``lengths`` (SYMBOLS int64) with their counts and code lengths."""
    hist[:] = 0
    for j in range(m):
        hist[sym[j]] += 1
    hdelta_lengths(hist, lengths)
    return hdelta_cost(hist, lengths)


@njit(cache=True)
def hdelta_encode_into(px, out, lag=0):
    """numba kernel: HDELTA of the 1-D uint16 pixels ``px`` with predictor ``lag`` (0: the
    shorter of 1 and 2) into ``out`` (uint8; 3 * len + HEADER + SYMBOLS bytes always suffice);
    returns the length, or len(out) + 1 if it does not fit (then nothing is written: the size
    is known exactly before the codes are)."""
    cap = out.shape[0]
    n = px.shape[0]
    sym = np.empty(n, np.uint8)
    pos = np.empty(n, np.int32)
    hist = np.zeros(SYMBOLS, np.int64)
    lengths = np.zeros(SYMBOLS, np.int64)
    if lag == 0:
        m = hdelta_symbols(px, 1, sym, pos)
        size = _symbol_size(sym, m, hist, lengths)
        sym2 = np.empty(n, np.uint8)
        pos2 = np.empty(n, np.int32)
        m2 = hdelta_symbols(px, 2, sym2, pos2)
        lengths2 = np.zeros(SYMBOLS, np.int64)
        size2 = _symbol_size(sym2, m2, hist, lengths2)
        lag = 1
        if size2 < size:
            lag, sym, pos, m, size, lengths = 2, sym2, pos2, m2, size2, lengths2
    else:
        m = hdelta_symbols(px, lag, sym, pos)
        size = _symbol_size(sym, m, hist, lengths)
    if size > cap:
        return cap + 1
    return _hdelta_write(px, sym, pos, m, lag, lengths, out)


@njit(cache=True)
def _hdelta_write(px, sym, pos, m, lag, lengths, out):
    """The HDELTA stream of the codes sym[:m] with code ``lengths`` into ``out``; returns its length."""
    code = np.zeros(SYMBOLS, np.int64)
    used = np.empty(SYMBOLS, np.int64)
    u = 0
    for c in range(SYMBOLS):
        if lengths[c]:
            used[u] = c
            u += 1
    out[0] = lag
    for k in range(1, MAX_LEN + 1):
        out[k] = 0
    o = HEADER
    nxt = 0
    for k in range(1, MAX_LEN + 1):   # canonical: by length, then symbol
        for j in range(u):
            c = used[j]
            if lengths[c] == k:
                code[c] = nxt
                nxt += 1
                out[k] += 1
                out[o] = c
                o += 1
        nxt <<= 1
    acc = np.uint64(0)
    nbits = 0
    for j in range(m):
        c = sym[j]
        acc = (acc << np.uint64(lengths[c])) | np.uint64(code[c])
        nbits += lengths[c]
        if c == ESCAPE:
            acc = (acc << np.uint64(16)) | np.uint64(px[pos[j]])
            nbits += 16
        if nbits >= 32:   # at most 31 + 8 + 16 bits are ever pending
            nbits -= 32
            word = acc >> np.uint64(nbits)
            out[o] = np.uint8((word >> np.uint64(24)) & np.uint64(0xFF))
            out[o + 1] = np.uint8((word >> np.uint64(16)) & np.uint64(0xFF))
            out[o + 2] = np.uint8((word >> np.uint64(8)) & np.uint64(0xFF))
            out[o + 3] = np.uint8(word & np.uint64(0xFF))
            o += 4
            acc &= (np.uint64(1) << np.uint64(nbits)) - np.uint64(1)
    while nbits >= 8:
        nbits -= 8
        out[o] = np.uint8((acc >> np.uint64(nbits)) & np.uint64(0xFF))
        o += 1
    if nbits:
        out[o] = np.uint8((acc << np.uint64(8 - nbits)) & np.uint64(0xFF))
        o += 1
    return o


def hdelta_encode(block: np.ndarray, lag: int = 0) -> bytes:
    """HDELTA encoding of the pixels (row-major, the predictor runs across rows) with predictor
    ``lag`` (0: the shorter of 1 and 2); equals tglwire.hdelta_encode of raw_bytes."""
    px = _flat(block)
    out = np.empty(3 * px.size + HEADER + SYMBOLS, np.uint8)
    n = hdelta_encode_into(px, out, lag)
    return out[:n].tobytes()


def _flat(block: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(block, dtype=np.uint16).reshape(-1)


def raw_bytes(block: np.ndarray) -> bytes:
    """RAW encoding: the pixels row-major as big-endian RGB565 bytes."""
    return np.ascontiguousarray(block, dtype=">u2").tobytes()


def rle_encode(block: np.ndarray) -> bytes:
    """RLE encoding of the pixels (row-major, runs cross rows); equals tglwire.rle_encode of raw_bytes."""
    px = _flat(block)
    out = np.empty(3 * px.size + 3, np.uint8)
    n = rle_encode_into(px, out)
    return out[:n].tobytes()


def rle_size(block: np.ndarray) -> int:
    """Size in bytes of rle_encode(block), without building it."""
    px = _flat(block)
    return int(rle_len(px, 3 * px.size + 3))


def delta_encode(block: np.ndarray) -> bytes:
    """DELTA encoding of the pixels (row-major, the predictor runs across rows); equals
    tglwire.delta_encode of raw_bytes."""
    px = _flat(block)
    out = np.empty(2 * px.size + px.size // 32 + 2, np.uint8)
    n = delta_encode_into(px, out)
    return out[:n].tobytes()


def tdelta_encode(block: np.ndarray, prev: np.ndarray) -> bytes:
    """TDELTA encoding of the pixels over the panel's previous pixels ``prev`` (same shape);
    equals tglwire.tdelta_encode of the two raw_bytes."""
    px, sp = _flat(block), _flat(prev)
    out = np.empty(2 * px.size + px.size // 32 + 2 + MAX_TABLE, np.uint8)
    n = tdelta_encode_into(px, sp, out)
    return out[:n].tobytes()


def decode(encoding: int, data: bytes, w: int, h: int, prev: np.ndarray | None = None) -> np.ndarray:
    """Decode RECT pixel data to an (h, w) uint16 array with the reference codec (tests, fakes);
    TDELTA needs ``prev``, the (h, w) pixels the panel showed there."""
    if encoding == tglwire.ENC_TDELTA:
        if prev is None:
            raise ValueError("TDELTA needs the previous pixels")
        raw = bytes(tglwire.tdelta_decode(data, raw_bytes(prev)))
    elif encoding == tglwire.ENC_RAW:
        if len(data) != 2 * w * h:
            raise ValueError("RAW data is %d bytes, expected %d" % (len(data), 2 * w * h))
        raw = bytes(data)
    elif encoding == tglwire.ENC_RLE:
        raw = bytes(tglwire.rle_decode(data, w * h))
    elif encoding == tglwire.ENC_DELTA:
        raw = bytes(tglwire.delta_decode(data, w * h))
    elif encoding == tglwire.ENC_HDELTA:
        raw = bytes(tglwire.hdelta_decode(data, w * h))
    elif encoding == tglwire.ENC_SOLID:
        if len(data) != 2:
            raise ValueError("SOLID data is %d bytes, expected 2" % len(data))
        raw = bytes(data) * (w * h)
    else:
        raise ValueError("unknown encoding %d" % encoding)
    return np.frombuffer(raw, dtype=">u2").astype(np.uint16).reshape(h, w)
