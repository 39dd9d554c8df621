# MicroPython job: every TDELTA case of cases.bin (a shadow frame, a rectangle, a stream) decoded
# by the selected (viper where it exists) and the portable loops of tdelta.py, chunk by chunk, as
# device.py does (expand itself writes the new pixels into the shadow); prints counts, CRCs of the decoded pixels and of
# the whole shadow after, and how many cases the two paths disagreed on.
import binascii
import json

import tdelta

cfg = json.loads(open("config.json").read())
data = open("cases.bin", "rb").read()
res = {"emitter": tdelta.EMITTER, "counts": [], "crcs": [], "shadow_crcs": [], "mismatches": 0}


def u16(b, i):
    return b[i] | (b[i + 1] << 8)


def decode(count_fn, expand_fn, src, shadow, x, y, rw, rh, sw, chunk):
    """(count, CRC of the decoded bytes, CRC of the shadow after) as device._stream decodes TDELTA."""
    n = count_fn(src, 0, len(src))
    if n != rw * rh:
        return n, 0, binascii.crc32(shadow)
    st = tdelta.new_state()
    table = tdelta.new_table()
    stride = 2 * sw
    tdelta.start(st, table, src, 0, len(src), y * stride + 2 * x, rw, rh, stride)
    out = bytearray(chunk)
    mv = memoryview(out)
    crc = 0
    while True:   # no copy into the shadow: expand writes each new pixel there itself
        k = expand_fn(src, mv, st, table, shadow)
        if not k:
            break
        crc = binascii.crc32(mv[:k], crc)
    return n, crc, binascii.crc32(shadow)


pos = 0
while pos < len(data):
    sw, sh, x, y, rw, rh, n = [u16(data, pos + 2 * i) for i in range(7)]
    pos += 14
    shadow0 = data[pos:pos + 2 * sw * sh]
    pos += 2 * sw * sh
    src = data[pos:pos + n]
    pos += n
    for chunk in cfg["chunks"]:
        fast = decode(tdelta.count, tdelta.expand, src, bytearray(shadow0), x, y, rw, rh, sw, chunk)
        slow = decode(tdelta._count, tdelta._expand, src, bytearray(shadow0), x, y, rw, rh, sw, chunk)
        if fast != slow:
            res["mismatches"] += 1
    res["counts"].append(fast[0])
    res["crcs"].append(fast[1])
    res["shadow_crcs"].append(fast[2])
print(json.dumps(res))
