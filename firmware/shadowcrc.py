"""The shadow frame's CRC-32 at FRAME_END without re-reading unchanged bands of rows.

The shadow is cut into bands of BAND rows; each band's CRC-32 is kept and recomputed only if a
rectangle touched the band since the last frame. The frame's CRC-32 (binascii.crc32 of the whole
shadow, what the host's tinygl.frame_crc32 computes) is folded from the band CRCs with the rule
zlib's crc32_combine uses: crc(A + B) = Z(crc(A)) ^ crc(B), Z being the linear map "feed len(B)
zero bytes to the CRC register", a 32x32 bit matrix (one word per input bit) found once per
band length from binascii.crc32 itself. Bands, not rows: one crc32 call per 8 rows costs less
than the per-call overhead of eight (measured on the emulated Pico), and the tables stay small.
The fold is viper code (shadowcrc_fast.py) where a real MicroPython has the emitter and it
passes a self-test against binascii.crc32; portable elsewhere.
"""
import array
import binascii

import fastpath

MASK = 0xFFFFFFFF
BAND = 8  # rows per band (the host's tiles are 8 rows high)


def zeros_operator(op, zeros):
    """Fill ``op`` (array of 32 words) with Z for len(zeros) bytes: word i is Z(1 << i). Z(x) is
    ~crc32(zeros, ~x), since crc32(data, v) runs the register from ~v and complements the result."""
    for i in range(32):
        op[i] = binascii.crc32(zeros, (1 << i) ^ MASK) ^ MASK


def _fold(crcs, n, op):
    """crc32 of the concatenation of n equally long blocks from their CRCs ``crcs[0:n]`` (``op``: Z of the block length)."""
    acc = crcs[0]
    for r in range(1, n):
        x = acc
        acc = 0
        j = 0
        while x:
            if x & 1:
                acc ^= op[j]
            x >>= 1
            j += 1
        acc ^= crcs[r]
    return acc


def _selftest(fold):
    """True if ``fold`` gives binascii.crc32 of three 8-byte blocks from their CRCs."""
    data = bytes(range(1, 25))
    crcs = array.array("I", [binascii.crc32(data[i:i + 8]) for i in (0, 8, 16)])
    op = array.array("I", bytes(128))
    zeros_operator(op, bytes(8))
    return fold(crcs, 3, op) & MASK == binascii.crc32(data) & MASK


_fast = fastpath.fast_module("shadowcrc_fast", lambda m: _selftest(m.fold))
fold, EMITTER = (_fast.fold, "viper") if _fast is not None else (_fold, "portable")
del _fast


class BandCrc:
    """Band CRCs of a shadow frame: ``touch(y, h)`` when rows y..y+h-1 change, ``frame()`` for
    the CRC-32 of the whole shadow. ``max_rows``: the most rows any rotation gives."""

    def __init__(self, max_rows):
        bands = (max_rows + BAND - 1) // BAND
        self.crcs = array.array("I", bytes(4 * bands))
        self.dirty = bytearray(bands)
        self.op = array.array("I", bytes(128))     # Z of a full band
        self.op_last = self._pair = None  # Z of a shorter last band and a fold's two words, if needed
        self.shadow = None
        self.rows = self.stride = self.bands = 0

    def reset(self, shadow, stride, rows):
        """The shadow holds ``rows`` rows of ``stride`` bytes (at start, after a rotation) and the
        caller has just cleared it to zeros: every band to be recomputed; Z from its zero rows."""
        self.shadow = memoryview(shadow)
        self.stride = stride
        self.rows = rows
        self.bands = (rows + BAND - 1) // BAND
        zeros_operator(self.op, self.shadow[0:stride * min(BAND, rows)])
        if rows % BAND:
            if self.op_last is None:
                self.op_last = array.array("I", bytes(128))
                self._pair = array.array("I", bytes(8))
            zeros_operator(self.op_last, self.shadow[0:stride * (rows % BAND)])
        self.touch(0, rows)

    def touch(self, y, h):
        """Rows y..y+h-1 of the shadow changed (a loop: most rectangles span one or two bands, and
        a slice store would allocate two views per rectangle)."""
        dirty = self.dirty
        b = y // BAND
        last = (y + h - 1) // BAND
        while b <= last:
            dirty[b] = 1
            b += 1

    def frame(self):
        """binascii.crc32 of the shadow (unsigned), reading only the bands touched since the last call."""
        dirty = self.dirty
        sh = self.shadow
        span = self.stride * BAND
        end = self.stride * self.rows
        crcs = self.crcs
        n = self.bands
        crc32 = binascii.crc32
        b = dirty.find(b"\x01", 0, n)
        while b >= 0:
            dirty[b] = 0
            o = b * span
            crcs[b] = crc32(sh[o:o + span if o + span < end else end])
            b = dirty.find(b"\x01", b + 1, n)
        if not self.rows % BAND:
            return fold(crcs, n, self.op) & MASK
        pair = self._pair
        pair[0] = fold(crcs, n - 1, self.op) & MASK if n > 1 else 0
        pair[1] = crcs[n - 1]
        return (fold(pair, 2, self.op_last) & MASK) if n > 1 else pair[1]
