"""Streaming TDELTA (encoding 4, docs/protocol.md) decoder: pixels coded over the shadow frame.

Same shape as delta.py: ``count`` validates a stream (pixels it decodes to) before anything is
drawn; ``start`` reads the stream's nibble table and points the state at the rectangle's first
pixel in the shadow frame; ``expand`` decodes into a preallocated chunk (even length, at least
4 bytes), reading each pixel's prediction from the shadow and writing the new pixel in its place
(so the caller copies nothing into the shadow: each position is read once, before it is written,
and every prediction is the previous frame's pixel), resuming from the state, and never decodes
more than the rectangle's pixels. Viper versions
(tdelta_fast.py) are chosen at import where the emitter exists and pass a self-test.
"""
import array
import delta
import fastpath

import tglwire

# state array indices (array('i', STATE_LEN))
POS = 0  # next source byte
END = 1  # end of the source stream
REP = 2  # unchanged pixels still to copy from the shadow
LIT = 3  # pixels of the current literal still to copy
PAIRS = 4  # bytes (two pixels each) of the current nibble run still to decode
SOFF = 5  # shadow byte offset of the next pixel
COL = 6  # bytes of the current rectangle row already decoded
WB = 7  # bytes per rectangle row
SKIP = 8  # shadow bytes from the end of one rectangle row to the start of the next
LEFT = 9  # pixels of the rectangle still to decode
STATE_LEN = 10

SINGLE = tglwire.DELTA_SINGLE  # 0rrgggbb byte -> addend (mod 2^16), array of u16 (shared)


def new_state():
    """A zeroed decoder state (allocate once, reuse per rectangle)."""
    return array.array("i", [0] * STATE_LEN)


def new_table():
    """A nibble -> addend table (allocate once; ``start`` fills it per rectangle)."""
    return array.array("H", [0] * 16)


def start(st, table, src, off, end, soff, rw, rh, stride):
    """Point the state at the validated stream src[off:end] for a rw x rh rectangle whose first
    pixel is at byte ``soff`` of a shadow frame of ``stride`` bytes per row; fill ``table``."""
    t = src[off]
    for k in range(16):
        table[k] = SINGLE[src[off + k] & 0x7F] if 1 <= k <= t else 0
    st[POS] = off + 1 + t
    st[END] = end
    st[REP] = 0
    st[LIT] = 0
    st[PAIRS] = 0
    st[SOFF] = soff
    st[COL] = 0
    st[WB] = 2 * rw
    st[SKIP] = stride - 2 * rw
    st[LEFT] = rw * rh


def _count(src, off, end):
    """Pixels the stream src[off:end] decodes to, or -1 if its table or an operation is cut off
    (the operations are DELTA's, only their meaning differs: delta.count counts them, the loop
    delta chose, since a running device drops the other, see fastpath.release)."""
    if off >= end or src[off] > tglwire.TDELTA_MAX_TABLE:
        return -1
    return delta.count(src, off + 1 + src[off], end)


def _expand(src, dst, st, table, sh):
    """Decode from state st into memoryview dst, predicting from the shadow sh (a writable
    memoryview or bytearray) and storing each new pixel there; bytes written (0 = done)."""
    pos = st[POS]
    end = st[END]
    rep = st[REP]
    lit = st[LIT]
    pairs = st[PAIRS]
    soff = st[SOFF]
    col = st[COL]
    wb = st[WB]
    skip = st[SKIP]
    left = st[LEFT]
    single = SINGLE
    cap = len(dst)
    n = 0
    while n < cap and left:
        if rep:
            k = cap - n
            if 2 * rep < k:
                k = 2 * rep
            if wb - col < k:
                k = wb - col  # an unchanged stretch is copied one rectangle row at a time
            if 2 * left < k:
                k = 2 * left
            dst[n:n + k] = sh[soff:soff + k]
            n += k
            soff += k
            col += k
            rep -= k >> 1
            left -= k >> 1
        elif lit:
            k = cap - n
            if 2 * lit < k:
                k = 2 * lit
            if wb - col < k:
                k = wb - col
            if 2 * left < k:
                k = 2 * left
            dst[n:n + k] = src[pos:pos + k]
            memoryview(sh)[soff:soff + k][:] = src[pos:pos + k]  # an exact view (device._shadow_put)
            pos += k
            n += k
            soff += k
            col += k
            lit -= k >> 1
            left -= k >> 1
        elif pairs:
            if n + 4 > cap or left < 2:
                break  # no room for two more pixels: the caller sends this chunk, then resumes
            b = src[pos]
            pos += 1
            pairs -= 1
            for a in (table[b >> 4], table[b & 15]):
                q = (((sh[soff] << 8) | sh[soff + 1]) + a) & 0xFFFF
                dst[n] = sh[soff] = q >> 8
                dst[n + 1] = sh[soff + 1] = q & 0xFF
                n += 2
                soff += 2
                col += 2
                left -= 1
                if col == wb:
                    col = 0
                    soff += skip
            continue
        elif pos < end:
            c = src[pos]
            pos += 1
            if c < 0x80:
                q = (((sh[soff] << 8) | sh[soff + 1]) + single[c]) & 0xFFFF
                dst[n] = sh[soff] = q >> 8
                dst[n + 1] = sh[soff + 1] = q & 0xFF
                n += 2
                soff += 2
                col += 2
                left -= 1
            elif c < 0xC0:
                rep = (c & 63) + 1
            elif c < 0xE0:
                lit = (c & 31) + 1
            else:
                pairs = (c & 31) + 1
        else:
            break
        if col == wb:
            col = 0
            soff += skip
    st[POS] = pos
    st[REP] = rep
    st[LIT] = lit
    st[PAIRS] = pairs
    st[SOFF] = soff
    st[COL] = col
    st[LEFT] = left
    return n


# The self-test: a 3x3 rectangle at (1, 0) of a 4-pixel-wide shadow, its table [+1 blue, -1 red]:
# unchanged x2, single +1 green, a nibble pair (table 1, table 2), a literal 0xffff, nibble pair
# (0: unchanged, 1), a literal (its last byte cut off, the stream is short)
SELFTEST_SHADOW = bytearray(32)  # bytes(range(32)) again at each self-test's start (expand writes it)
SELFTEST_SRC = b"\x02\x53\x32\x81\x56\xe0\x12\xc0\xff\xff\xe0\x01\xc0\x16\x17"
SELFTEST_WANT = (b"\x02\x03\x04\x05\x06\x27" + b"\x0a\x0c\x04\x0d\xff\xff"
                 + b"\x12\x13\x14\x16\x16\x17")


def _selftest_start(st, off, end):
    SELFTEST_SHADOW[:] = bytes(range(32))
    start(st, _SELFTEST_TABLE, SELFTEST_SRC, off, end, 2, 3, 3, 8)


_SELFTEST_TABLE = new_table()
count, expand, EMITTER = fastpath.choose(_count, _expand, new_state, _selftest_start, "tdelta_fast",
                                         SELFTEST_SRC, SELFTEST_WANT, 9, 6,
                                         (_SELFTEST_TABLE, SELFTEST_SHADOW))
