"""Streaming HDELTA (encoding 5, docs/protocol.md) decoder: Huffman-coded steps from the pixel 1 or 2 before.

``start`` reads a stream's header (predictor, code lengths, symbols) into a 256-entry lookup
table (the next 8 bits -> code length << 8 | symbol; 0 = no code) and says whether the header is
sound; ``check`` walks the codes without output and says whether they make exactly the
rectangle's pixels and end in the stream's last byte (so a bad stream draws nothing);
``expand`` decodes into a preallocated chunk (even length, at least 4 bytes), resuming from the
state, never more than the rectangle's pixels and reading no byte past the stream. Viper versions
(hdelta_fast.py) are chosen at import where the emitter exists and pass a self-test.
"""
import array
import fastpath

import tglwire

# state array indices (array('i', STATE_LEN))
POS = 0  # next source byte (past END: zero bits are read)
END = 1  # end of the source stream
ACC = 2  # bits read ahead (the low NBITS bits count)
NBITS = 3
P1 = 4  # the last pixel decoded
P2 = 5  # the one before it
LAG = 6  # 1: predict from P1, 2: from P2
LEFT = 7  # pixels of the rectangle still to decode
RUN = 8  # pixels of the current run still to repeat
STATE_LEN = 9

ESCAPE = tglwire.HDELTA_ESCAPE
SYMBOLS = tglwire.HDELTA_SYMBOLS
# symbol -> addend (mod 2^16): the 0rrgggbb steps; the escape and the runs add nothing
SINGLE = array.array("H", list(tglwire.DELTA_SINGLE) + [0] * (SYMBOLS - 128))


def new_state():
    """A zeroed decoder state (allocate once, reuse per rectangle)."""
    return array.array("i", [0] * STATE_LEN)


def new_table():
    """The code lookup table (allocate once; ``start`` fills it per rectangle)."""
    return array.array("H", [0] * 256)


def _fill(table, a, n, v):
    for i in range(a, a + n):
        table[i] = v


def start(st, table, src, off, end, npixels):
    """Read the header of the stream src[off:end] of an npixels rectangle into ``table`` and
    point the state at its codes; False if the header is cut off or bad (lag, counts, symbols)."""
    if end - off < tglwire.HDELTA_HEADER or src[off] < 1 or src[off] > 2:
        return False
    fill(table, 0, 256, 0)
    pos = off + tglwire.HDELTA_HEADER
    code = 0
    for k in range(1, tglwire.HDELTA_MAX_LEN + 1):
        m = src[off + k]
        if code + m > (1 << k) or pos + m > end:
            return False
        span = 1 << (8 - k)
        for j in range(pos, pos + m):
            if src[j] >= SYMBOLS:
                return False
            fill(table, code * span, span, (k << 8) | src[j])
            code += 1
        pos += m
        code <<= 1
    st[POS] = pos
    st[END] = end
    st[ACC] = 0
    st[NBITS] = 0
    st[P1] = 0
    st[P2] = 0
    st[LAG] = src[off]
    st[LEFT] = npixels
    st[RUN] = 0
    return True


def _check(src, st, table):
    """True if the codes from the state's position make exactly its LEFT pixels and end in the
    stream's last byte (the state is not changed)."""
    pos = st[POS]
    end = st[END]
    left = st[LEFT]
    bits = 8 * (end - pos)
    used = 0
    acc = 0
    nbits = 0
    while left > 0:
        while nbits <= 16:
            acc = ((acc & 0xFFFF) << 8) | (src[pos] if pos < end else 0)
            pos += 1
            nbits += 8
        e = table[(acc >> (nbits - 8)) & 0xFF]
        if not e:
            return False
        nbits -= e >> 8
        used += e >> 8
        c = e & 0xFF
        if c == ESCAPE:
            nbits -= 16  # at least 17 - 8 bits are left; refilled below when short
            if nbits < 0:
                acc = ((acc & 0xFFFF) << 8) | (src[pos] if pos < end else 0)
                pos += 1
                nbits += 8
            used += 16
            left -= 1
        elif c > ESCAPE:
            left -= 4 << (c - ESCAPE - 1)
            if left < 0:
                return False
        else:
            left -= 1
        if used > bits:
            return False
    return (used + 7) >> 3 == bits >> 3


def _expand(src, dst, st, table):
    """Decode from state st into memoryview dst; bytes written (0 = done)."""
    pos = st[POS]
    end = st[END]
    acc = st[ACC]
    nbits = st[NBITS]
    p1 = st[P1]
    p2 = st[P2]
    lag = st[LAG]
    left = st[LEFT]
    run = st[RUN]
    single = SINGLE
    cap = len(dst)
    n = 0
    while left > 0 and n + 2 <= cap:
        if run > 0:
            q = p2 if lag == 2 else p1
            run -= 1
        else:
            while nbits <= 16:
                acc = ((acc & 0xFFFF) << 8) | (src[pos] if pos < end else 0)
                pos += 1
                nbits += 8
            e = table[(acc >> (nbits - 8)) & 0xFF]
            if not e:
                left = 0  # no such code (check rejects such streams): stop
                break
            nbits -= e >> 8
            c = e & 0xFF
            if c == ESCAPE:
                while nbits < 16:
                    acc = ((acc & 0xFFFF) << 8) | (src[pos] if pos < end else 0)
                    pos += 1
                    nbits += 8
                q = (acc >> (nbits - 16)) & 0xFFFF
                nbits -= 16
            elif c > ESCAPE:
                run = 4 << (c - ESCAPE - 1)
                if run > left:
                    run = left
                continue
            else:
                q = ((p2 if lag == 2 else p1) + single[c]) & 0xFFFF
        dst[n] = q >> 8
        dst[n + 1] = q & 0xFF
        n += 2
        p2 = p1
        p1 = q
        left -= 1
    st[POS] = pos
    st[ACC] = acc
    st[NBITS] = nbits
    st[P1] = p1
    st[P2] = p2
    st[LEFT] = left
    st[RUN] = run
    return n


# The self-test: 11 pixels of lag 1 with two steps, an escape and a run of 4 (tglwire.hdelta_encode)
SELFTEST_SRC = b"\x01\x00\x04\x00\x00\x00\x00\x00\x00\x53\x56\x80\x81\xbe\x00\x03\x60\x00\x11"
SELFTEST_WANT = b'\xf8\x00\xf8\x01\xf8\x02\xf8\x02\xf8\x02\xf8\x02\xf8\x02\xf8"\x00\x01\x00\x02\x00"'


def selftest(check_fn, expand_fn, fill_fn):
    """True if these functions decode the self-test stream exactly (in 6-byte chunks) and refuse
    it cut short by one byte."""
    global fill
    saved, fill = fill, fill_fn
    try:
        st, table = new_state(), new_table()
        cut = new_state()
        if not start(cut, table, SELFTEST_SRC, 0, len(SELFTEST_SRC) - 1, 11) or check_fn(SELFTEST_SRC, cut, table):
            return False
        if not start(st, table, SELFTEST_SRC, 0, len(SELFTEST_SRC), 11) or not check_fn(SELFTEST_SRC, st, table):
            return False
        out = bytearray(6)
        got = bytearray()
        while True:
            k = expand_fn(SELFTEST_SRC, memoryview(out), st, table)
            if not k:
                break
            got.extend(out[:k])
        return bytes(got) == SELFTEST_WANT
    finally:
        fill = saved


fill = _fill
_fast = fastpath.fast_module("hdelta_fast", lambda m: selftest(m.check, m.expand, m.fill))
if _fast is None:
    check, expand, EMITTER = _check, _expand, "portable"
else:
    check, expand, fill, EMITTER = _fast.check, _fast.expand, _fast.fill, "viper"
