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
        if pairs > 0:
            k = (cap - n) >> 2          # whole bytes (two pixels each) that fit the chunk
            if pairs < k:
                k = pairs
            if k == 0:
                break  # no room for two more pixels: the caller sends this chunk, then resumes
            e = pos + k
            while pos < e:
                b = s[pos]
                pos += 1
                p = (p + nib[b >> 4]) & 0xFFFF
                d[n] = p >> 8
                d[n + 1] = p
                p = (p + nib[b & 15]) & 0xFFFF
                d[n + 2] = p >> 8
                d[n + 3] = p
                n += 4
            pairs -= k
        elif rep > 0:
            k = (cap - n) >> 1          # repeated pixels that fit the chunk (>= 1)
            if rep < k:
                k = rep
            hi = p >> 8
            e = n + 2 * k
            while n < e:
                d[n] = hi
                d[n + 1] = p             # a ptr8 store keeps the low byte
                n += 2
            rep -= k
        elif lit > 0:
            k = (cap - n) >> 1
            if lit < k:
                k = lit
            o = pos - n
            e = n + 2 * k
            while n < e:
                d[n] = s[n + o]
                d[n + 1] = s[n + o + 1]
                n += 2
            pos += 2 * k
            lit -= k
            p = (d[n - 2] << 8) | d[n - 1]
        elif pos < end:
            c = s[pos]
            pos += 1
            if c < 0x80:
                p = (p + single[c]) & 0xFFFF
                d[n] = p >> 8
                d[n + 1] = p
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
