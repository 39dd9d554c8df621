"""Viper versions of delta.count / delta.expand (same contract, see delta.py).

Importing this raises SyntaxError on ports without the viper emitter (the WebAssembly port);
delta.py then keeps its portable loops. delta.py also self-tests these before using them.
"""

import micropython
import tglwire

_SINGLE = tglwire.DELTA_SINGLE  # arrays of u16 (ptr16), the objects the portable loops use
_NIBBLE = tglwire.DELTA_NIBBLE


@micropython.viper
def count(src, off: int, end: int) -> int:
    s = ptr8(src)
    total = 0
    while off < end:
        c = s[off]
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


@micropython.viper
def expand(src, dst, st) -> int:
    s = ptr8(src)
    d = ptr8(dst)
    t = ptr32(st)
    single = ptr16(_SINGLE)
    nib = ptr16(_NIBBLE)
    pos = t[0]
    end = t[1]
    rep = t[2]
    lit = t[3]
    pairs = t[4]
    p = t[5]
    cap = int(len(dst))
    n = 0
    while n < cap:
        if rep > 0:
            hi = p >> 8
            lo = p & 0xFF
            while rep > 0 and n < cap:
                d[n] = hi
                d[n + 1] = lo
                n += 2
                rep -= 1
        elif lit > 0:
            while lit > 0 and n < cap:
                d[n] = s[pos]
                d[n + 1] = s[pos + 1]
                n += 2
                pos += 2
                lit -= 1
            p = (d[n - 2] << 8) | d[n - 1]
        elif pairs > 0:
            while pairs > 0 and n + 4 <= cap:
                b = s[pos]
                pos += 1
                p = (p + nib[b >> 4]) & 0xFFFF
                d[n] = p >> 8
                d[n + 1] = p & 0xFF
                p = (p + nib[b & 15]) & 0xFFFF
                d[n + 2] = p >> 8
                d[n + 3] = p & 0xFF
                n += 4
                pairs -= 1
            if pairs > 0:
                break  # no room for two more pixels: the caller sends this chunk, then resumes
        elif pos < end:
            c = s[pos]
            pos += 1
            if c < 0x80:
                p = (p + single[c]) & 0xFFFF
                d[n] = p >> 8
                d[n + 1] = p & 0xFF
                n += 2
            elif c < 0xC0:
                rep = (c & 63) + 1
            elif c < 0xE0:
                lit = (c & 31) + 1
            else:
                pairs = (c & 31) + 1
        else:
            break
    t[0] = pos
    t[2] = rep
    t[3] = lit
    t[4] = pairs
    t[5] = p
    return n
