"""Streaming DELTA (encoding 3, docs/protocol.md) decoder for the device's hot path.

Same shape as rle.py: ``count`` validates a stream (pixels it decodes to) before anything is
drawn; ``expand`` decodes into a preallocated chunk buffer (even length, at least 4 bytes),
resuming from a small state array, so a rectangle of any size goes to the panel chunk by chunk.
Viper versions (delta_fast.py) are chosen at import where the emitter exists and pass a
self-test; the portable loops below run elsewhere (CPython, the WebAssembly port).
tglwire holds the reference codec and the delta tables.
"""
import array
import fastpath

import tglwire

# state array indices (array('i', STATE_LEN))
POS = 0  # next source byte
END = 1  # end of the source stream
REP = 2  # pixels of the current repeat still to write
LIT = 3  # pixels of the current literal still to copy
PAIRS = 4  # bytes (two pixels each) of the current nibble run still to decode
PIX = 5  # the predictor: the last pixel decoded
STATE_LEN = 6

SINGLE = tglwire.DELTA_SINGLE  # 0rrgggbb byte -> addend (mod 2^16), array of u16 (shared, not copied)
NIBBLE = tglwire.DELTA_NIBBLE  # nibble -> addend (mod 2^16)


def new_state():
    """A zeroed decoder state (allocate once, reuse per rectangle)."""
    return array.array("i", [0] * STATE_LEN)


def start(st, off, end):
    """Point the state at the stream src[off:end]; the predictor starts at 0x0000."""
    st[POS] = off
    st[END] = end
    st[REP] = 0
    st[LIT] = 0
    st[PAIRS] = 0
    st[PIX] = 0


def _count(src, off, end):
    """Pixels the stream src[off:end] decodes to, or -1 if an operation is cut off by end."""
    total = 0
    while off < end:
        c = src[off]
        off += 1
        if c < 0x80:
            total += 1
        elif c < 0xC0:
            total += (c & 63) + 1
        elif c < 0xE0:
            k = (c & 31) + 1
            off += 2 * k
            total += k
        else:
            k = (c & 31) + 1
            off += k
            total += 2 * k
    if off > end:
        return -1
    return total


def _expand(src, dst, st):
    """Decode from state st into memoryview dst; return bytes written (0 = done)."""
    pos = st[POS]
    end = st[END]
    rep = st[REP]
    lit = st[LIT]
    pairs = st[PAIRS]
    p = st[PIX]
    single = SINGLE
    nibble = NIBBLE
    cap = len(dst)
    n = 0
    while n < cap:
        if rep:
            k = (cap - n) >> 1
            if rep < k:
                k = rep
            dst[n:n + 2 * k] = bytes((p >> 8, p & 0xFF)) * k  # one C-speed fill (a small temporary)
            n += 2 * k
            rep -= k
        elif lit:
            k = cap - n
            if 2 * lit < k:
                k = 2 * lit
            dst[n:n + k] = src[pos:pos + k]
            pos += k
            n += k
            lit -= k >> 1
            p = (dst[n - 2] << 8) | dst[n - 1]
        elif pairs:
            while pairs and n + 4 <= cap:
                b = src[pos]
                pos += 1
                p = (p + nibble[b >> 4]) & 0xFFFF
                dst[n] = p >> 8
                dst[n + 1] = p & 0xFF
                p = (p + nibble[b & 15]) & 0xFFFF
                dst[n + 2] = p >> 8
                dst[n + 3] = p & 0xFF
                n += 4
                pairs -= 1
            if pairs:
                break  # no room for two more pixels: the caller sends this chunk, then resumes
        elif pos < end:
            c = src[pos]
            pos += 1
            if c < 0x80:
                p = (p + single[c]) & 0xFFFF
                dst[n] = p >> 8
                dst[n + 1] = p & 0xFF
                n += 2
            elif c < 0xC0:
                rep = (c & 63) + 1
            elif c < 0xE0:
                lit = (c & 31) + 1
            else:
                pairs = (c & 31) + 1
        else:
            break
    st[POS] = pos
    st[REP] = rep
    st[LIT] = lit
    st[PAIRS] = pairs
    st[PIX] = p
    return n


# The self-test stream for a fast path: literal 0x1234, single (+1, +3, -2), repeat x3, nibble pair (+1 g, -1 r), literal 2 pixels
SELFTEST_SRC = b"\xc0\x12\x34\x7c\x82\xe0\x36\xc1\xff\xff\x00\x00"
SELFTEST_WANT = b"\x12\x34" + b"\x1a\x92" * 4 + b"\x1a\xb2\x12\xb2\xff\xff\x00\x00"


count, expand, EMITTER = fastpath.choose(_count, _expand, new_state, start, "delta_fast",
                                         SELFTEST_SRC, SELFTEST_WANT, 9, 6)
