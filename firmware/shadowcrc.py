"""The shadow frame's CRC-32 at FRAME_END without re-reading unchanged rows.

Each row's CRC-32 is kept and recomputed only for rows a rectangle touched since the last
frame; the frame's CRC-32 (binascii.crc32 of the whole shadow, what the host's
tinygl.frame_crc32 computes) is then folded from the row CRCs with the combination rule zlib's
crc32_combine uses: crc(A + B) = Z(crc(A)) ^ crc(B), where Z is the linear map "feed len(B) zero
bytes to the CRC register", a 32x32 bit matrix (one word per input bit) found once per row
length from binascii.crc32 itself. The fold is viper code (shadowcrc_fast.py) where a real
MicroPython has the emitter and passes a self-test against binascii.crc32; portable elsewhere.
"""
import array
import binascii
import sys

import fastpath

MASK = 0xFFFFFFFF


def zeros_operator(op, zeros):
    """Fill ``op`` (array of 32 words) with Z for len(zeros) bytes: word i is Z(1 << i). Z(x) is
    ~crc32(zeros, ~x), since crc32(data, v) runs the register from ~v and complements the result."""
    for i in range(32):
        op[i] = binascii.crc32(zeros, (1 << i) ^ MASK) ^ MASK


def _fold(crcs, rows, op):
    """crc32 of the rows' concatenation from their CRCs ``crcs[0:rows]`` (all rows the same length, ``op`` its Z)."""
    acc = crcs[0]
    for r in range(1, rows):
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
    """True if ``fold`` gives binascii.crc32 of three 8-byte rows from their row CRCs."""
    data = bytes(range(1, 25))
    crcs = array.array("I", [binascii.crc32(data[i:i + 8]) for i in (0, 8, 16)])
    op = array.array("I", bytes(128))
    zeros_operator(op, bytes(8))
    return fold(crcs, 3, op) & MASK == binascii.crc32(data) & MASK


def _choose():
    if sys.implementation.name == "micropython" and not fastpath.emulated_viper():
        try:
            import shadowcrc_fast
            if _selftest(shadowcrc_fast.fold):
                return shadowcrc_fast.fold, "viper"
        except Exception:  # SyntaxError where viper is not compiled in, MemoryError, ...
            pass
    return _fold, "portable"


fold, EMITTER = _choose()


class RowCrc:
    """Row CRCs of a shadow frame: ``touch(y, h)`` when rows y..y+h-1 change, ``frame()`` for
    the CRC-32 of the whole shadow. ``max_rows``: the most rows any rotation gives."""

    def __init__(self, max_rows):
        self.crcs = array.array("I", bytes(4 * max_rows))
        self.dirty = bytearray(max_rows)
        self._dirty_mv = memoryview(self.dirty)
        self._ones = memoryview(b"\x01" * max_rows)
        self.op = array.array("I", bytes(128))
        self.shadow = None
        self.rows = self.stride = 0

    def reset(self, shadow, stride, rows):
        """The shadow holds ``rows`` rows of ``stride`` bytes (after a rotation, or at start):
        every row to be recomputed; Z for that row length from the shadow's first row, which the
        caller has just cleared to zeros."""
        self.shadow = memoryview(shadow)
        self.stride = stride
        self.rows = rows
        zeros_operator(self.op, self.shadow[0:stride])
        self.touch(0, rows)

    def touch(self, y, h):
        """Rows y..y+h-1 of the shadow changed."""
        self._dirty_mv[y:y + h][:] = self._ones[:h]   # into an exact view (see device._shadow_put)

    def frame(self):
        """binascii.crc32 of the shadow's rows (unsigned), reading only the rows touched since the last call."""
        dirty = self.dirty
        sh = self.shadow
        stride = self.stride
        crcs = self.crcs
        crc32 = binascii.crc32
        r = dirty.find(b"\x01", 0, self.rows)
        while r >= 0:
            dirty[r] = 0
            o = r * stride
            crcs[r] = crc32(sh[o:o + stride])
            r = dirty.find(b"\x01", r + 1, self.rows)
        return fold(crcs, self.rows, self.op) & MASK
