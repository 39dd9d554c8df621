"""Streaming RLE (encoding 1, docs/protocol.md section 2) decoder for the device's hot path.

``count`` validates a stream (pixels it decodes to) before anything is drawn; ``expand`` decodes
into a preallocated chunk buffer, resuming from a small state array, so a rectangle of any size
goes to the panel chunk by chunk with no buffer allocation (the viper loops allocate nothing; the
portable ones only small temporaries for their C-speed slice copies and fills). Viper versions (rle_fast.py) are chosen at
import where the emitter exists and pass a self-test; the portable loops below are used elsewhere
(CPython, the WebAssembly port, ports built without viper). tglwire holds the reference codec.
"""
import array
import fastpath

# state array indices (array('i', STATE_LEN))
POS = 0  # next source byte
END = 1  # end of the source stream
REP = 2  # pixels of the current repeat run still to write
LIT = 3  # pixels of the current literal run still to copy
HI = 4  # repeat pixel, high byte
LO = 5  # repeat pixel, low byte
STATE_LEN = 6


def new_state():
    """A zeroed decoder state (allocate once, reuse per rectangle)."""
    return array.array("i", [0] * STATE_LEN)


def start(st, off, end):
    """Point the state at the stream src[off:end]."""
    st[POS] = off
    st[END] = end
    st[REP] = 0
    st[LIT] = 0
    st[HI] = 0
    st[LO] = 0


def _count(src, off, end):
    """Pixels the stream src[off:end] decodes to, or -1 if a run is cut off by end."""
    total = 0
    while off < end:
        c = src[off]
        if c < 0x80:
            k = c + 1
            off += 1 + 2 * k
        else:
            k = c - 0x7E
            off += 3
        if off > end:
            return -1
        total += k
    return total


def _expand(src, dst, st):
    """Decode from state st into memoryview dst (even length); return bytes written (0 = done)."""
    pos = st[POS]
    end = st[END]
    rep = st[REP]
    lit = st[LIT]
    pixel = bytes((st[HI], st[LO]))
    cap = len(dst)
    n = 0
    while n < cap:
        if rep:
            k = cap - n
            if 2 * rep < k:
                k = 2 * rep
            dst[n:n + k] = pixel * (k >> 1)  # one C-speed fill (a small temporary)
            n += k
            rep -= k >> 1
        elif lit:
            k = cap - n
            if 2 * lit < k:
                k = 2 * lit
            dst[n:n + k] = src[pos:pos + k]
            pos += k
            n += k
            lit -= k >> 1
        elif pos < end:
            c = src[pos]
            if c < 0x80:
                lit = c + 1
                pos += 1
            else:
                rep = c - 0x7E
                pixel = bytes(src[pos + 1:pos + 3])
                pos += 3
        else:
            break
    st[POS] = pos
    st[REP] = rep
    st[LIT] = lit
    st[HI] = pixel[0]
    st[LO] = pixel[1]
    return n


# The self-test stream for a fast path: 3 literal pixels, a run of 5 x 0xABCD, a literal of 1: 9 pixels
SELFTEST_SRC = b"\x02\x00\x01\x00\x02\x00\x03\x83\xab\xcd\x00\x12\x34"
SELFTEST_WANT = b"\x00\x01\x00\x02\x00\x03" + b"\xab\xcd" * 5 + b"\x12\x34"


count, expand, EMITTER = fastpath.choose(_count, _expand, new_state, start, "rle_fast",
                                         SELFTEST_SRC, SELFTEST_WANT, 9, 8)
