# MicroPython job: every stream of streams.bin decoded by the selected (viper where it exists)
# and the portable loops of rle.py / delta.py, in chunks of several sizes; prints CRCs and counts.
import binascii
import json

import delta
import rle

cfg = json.loads(open("config.json").read())
data = open("streams.bin", "rb").read()
res = {"rle_emitter": rle.EMITTER, "delta_emitter": delta.EMITTER, "crcs": [], "counts": [],
       "mismatches": 0}


def decode(mod, count_fn, expand_fn, src, chunk):
    """(pixels counted, CRC-32 of the decoded bytes) resuming across `chunk`-byte outputs."""
    st = mod.new_state()
    mod.start(st, 0, len(src))
    out = bytearray(chunk)
    mv = memoryview(out)
    crc = 0
    while True:
        n = expand_fn(src, mv, st)
        if not n:
            break
        crc = binascii.crc32(mv[:n], crc)
    return count_fn(src, 0, len(src)), crc


pos = 0
while pos < len(data):
    kind = data[pos]
    n = int.from_bytes(data[pos + 1:pos + 5], "little")
    src = data[pos + 5:pos + 5 + n]
    pos += 5 + n
    mod = rle if kind == 1 else delta
    for chunk in cfg["chunks"]:
        fast = decode(mod, mod.count, mod.expand, src, chunk)
        slow = decode(mod, mod._count, mod._expand, src, chunk)
        if fast != slow:
            res["mismatches"] += 1
    res["counts"].append(fast[0])
    res["crcs"].append(fast[1])
print(json.dumps(res))
