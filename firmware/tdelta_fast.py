"""Viper versions of tdelta.count / tdelta.expand (same contract, see tdelta.py).

Importing this raises SyntaxError on ports without the viper emitter (the WebAssembly port);
tdelta.py then keeps its portable loops. tdelta.py also self-tests these before using them.
"""

import delta_fast
import micropython
import tglwire

_SINGLE = tglwire.DELTA_SINGLE  # array of u16 (ptr16), shared with the portable loops


def count(src, off, end):
    """Pixels the stream decodes to, or -1: the table checked here, the operations (DELTA's) by
    delta_fast.count."""
    if off >= end or src[off] > 15:
        return -1
    return delta_fast.count(src, off + 1 + src[off], end)


@micropython.viper
def expand(src, dst, st, table, shadow) -> int:
    """The portable loop's output and shadow writes. A nibble run (most of a shaded frame's
    pixels) is cut at the chunk's, the row's and the rectangle's end first, so its inner loop has
    no per-pixel checks or dispatch (on a Cortex-M0+ viper keeps most locals on the stack)."""
    s = ptr8(src)
    d = ptr8(dst)
    t = ptr32(st)
    tab = ptr16(table)
    sh = ptr8(shadow)
    single = ptr16(_SINGLE)
    pos = t[0]
    end = t[1]
    rep = t[2]
    lit = t[3]
    pairs = t[4]
    soff = t[5]
    col = t[6]
    wb = t[7]
    skip = t[8]
    left = t[9]
    cap = int(len(dst))
    n = 0
    while n < cap and left > 0:
        if pairs > 0:
            k = (cap - n) >> 2          # whole bytes (two pixels each) that fit chunk, row, rectangle, stream
            if (wb - col) >> 2 < k:
                k = (wb - col) >> 2
            if pairs < k:
                k = pairs
            if left >> 1 < k:
                k = left >> 1
            if end - pos < k:
                k = end - pos
            if k > 0:
                o = soff - n            # shadow index = chunk index + o along this row
                e = pos + k
                while pos < e:
                    b = s[pos]
                    pos += 1
                    j = n + o
                    q = ((sh[j] << 8) | sh[j + 1]) + tab[b >> 4]
                    d[n] = q >> 8       # a ptr8 store keeps the low byte: q mod 2^16 split
                    d[n + 1] = q
                    sh[j] = q >> 8      # the new pixel replaces its prediction in the shadow
                    sh[j + 1] = q
                    q = ((sh[j + 2] << 8) | sh[j + 3]) + tab[b & 15]
                    d[n + 2] = q >> 8
                    d[n + 3] = q
                    sh[j + 2] = q >> 8
                    sh[j + 3] = q
                    n += 4
                pairs -= k
                left -= 2 * k
                soff += 4 * k
                col += 4 * k
                if col == wb:
                    col = 0
                    soff += skip
                continue
            # one byte whose two pixels straddle a row's end, or no room for two more pixels
            if n + 4 > cap or left < 2 or pos >= end:
                break  # no room: the caller sends this chunk, then resumes
            b = s[pos]
            pos += 1
            pairs -= 1
            h = b >> 4
            i = 0
            while i < 2:                # its two pixels, high nibble first, the row wrapping between
                q = ((sh[soff] << 8) | sh[soff + 1]) + tab[h]
                d[n] = q >> 8
                d[n + 1] = q
                sh[soff] = q >> 8
                sh[soff + 1] = q
                n += 2
                soff += 2
                col += 2
                if col == wb:
                    col = 0
                    soff += skip
                h = b & 15
                i += 1
            left -= 2
        elif rep > 0:
            while rep > 0 and n < cap and left > 0:
                d[n] = sh[soff]
                d[n + 1] = sh[soff + 1]
                n += 2
                soff += 2
                col += 2
                rep -= 1
                left -= 1
                if col == wb:
                    col = 0
                    soff += skip
        elif lit > 0:
            while lit > 0 and n < cap and left > 0 and pos + 1 < end:
                c = s[pos]
                d[n] = c
                sh[soff] = c
                c = s[pos + 1]
                d[n + 1] = c
                sh[soff + 1] = c
                n += 2
                pos += 2
                soff += 2
                col += 2
                lit -= 1
                left -= 1
                if col == wb:
                    col = 0
                    soff += skip
            if lit > 0 and pos + 1 >= end:
                break  # cut off (count rejects such streams): stop
        elif pos < end:
            c = s[pos]
            pos += 1
            if c < 0x80:
                q = ((sh[soff] << 8) | sh[soff + 1]) + single[c]
                d[n] = q >> 8
                d[n + 1] = q
                sh[soff] = q >> 8
                sh[soff + 1] = q
                n += 2
                soff += 2
                col += 2
                left -= 1
                if col == wb:
                    col = 0
                    soff += skip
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
    t[5] = soff
    t[6] = col
    t[9] = left
    return n
