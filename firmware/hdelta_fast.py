"""Viper versions of hdelta.check / hdelta.expand and the table fill (same contract, see hdelta.py).

Importing this raises SyntaxError on ports without the viper emitter (the WebAssembly port);
hdelta.py then keeps its portable loops. hdelta.py also self-tests these before using them.
"""
import array

import micropython
import tglwire

_SINGLE = array.array("H", list(tglwire.DELTA_SINGLE) + [0] * (tglwire.HDELTA_SYMBOLS - 128))


@micropython.viper
def fill(table, a: int, n: int, v: int):
    t = ptr16(table)
    for i in range(a, a + n):
        t[i] = v


@micropython.viper
def check(src, st, table) -> int:
    s = ptr8(src)
    t = ptr32(st)
    tab = ptr16(table)
    pos = t[0]
    end = t[1]
    left = t[7]
    bits = 8 * (end - pos)
    used = 0
    acc = 0
    nbits = 0
    while left > 0:
        while nbits <= 16:
            b = 0
            if pos < end:
                b = s[pos]
            acc = ((acc & 0xFFFF) << 8) | b
            pos += 1
            nbits += 8
        e = tab[(acc >> (nbits - 8)) & 0xFF]
        if e == 0:
            return 0
        k = e >> 8
        c = e & 0xFF
        nbits -= k
        used += k
        if c == 128:
            nbits -= 16
            if nbits < 0:
                b = 0
                if pos < end:
                    b = s[pos]
                acc = ((acc & 0xFFFF) << 8) | b
                pos += 1
                nbits += 8
            used += 16
            left -= 1
        elif c > 128:
            left -= 4 << (c - 129)
            if left < 0:
                return 0
        else:
            left -= 1
        if used > bits:
            return 0
    if (used + 7) >> 3 == bits >> 3:
        return 1
    return 0


@micropython.viper
def expand(src, dst, st, table) -> int:
    s = ptr8(src)
    d = ptr8(dst)
    t = ptr32(st)
    tab = ptr16(table)
    single = ptr16(_SINGLE)
    pos = t[0]
    end = t[1]
    acc = t[2]
    nbits = t[3]
    p1 = t[4]
    p2 = t[5]
    lag = t[6]
    left = t[7]
    run = t[8]
    cap = int(len(dst))
    n = 0
    while left > 0 and n + 2 <= cap:
        q = 0
        if run > 0:
            q = p1
            if lag == 2:
                q = p2
            run -= 1
        else:
            while nbits <= 16:
                b = 0
                if pos < end:
                    b = s[pos]
                acc = ((acc & 0xFFFF) << 8) | b
                pos += 1
                nbits += 8
            e = tab[(acc >> (nbits - 8)) & 0xFF]
            if e == 0:
                left = 0  # no such code (check rejects such streams): stop
                break
            nbits -= e >> 8
            c = e & 0xFF
            if c == 128:
                while nbits < 16:
                    b = 0
                    if pos < end:
                        b = s[pos]
                    acc = ((acc & 0xFFFF) << 8) | b
                    pos += 1
                    nbits += 8
                q = (acc >> (nbits - 16)) & 0xFFFF
                nbits -= 16
            elif c > 128:
                run = 4 << (c - 129)
                if run > left:
                    run = left
                continue
            else:
                q = p1
                if lag == 2:
                    q = p2
                q = (q + single[c]) & 0xFFFF
        d[n] = q >> 8
        d[n + 1] = q & 0xFF
        n += 2
        p2 = p1
        p1 = q
        left -= 1
    t[0] = pos
    t[2] = acc
    t[3] = nbits
    t[4] = p1
    t[5] = p2
    t[7] = left
    t[8] = run
    return n
