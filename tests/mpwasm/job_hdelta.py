# MicroPython job: every HDELTA case of cases.bin (pixels, a stream) decoded by the selected
# (viper where it exists) and the portable functions of hdelta.py, chunk by chunk; prints whether
# each was accepted, the CRC of the decoded bytes, and how many cases the two paths disagreed on.
import binascii
import json

import hdelta

cfg = json.loads(open("config.json").read())
data = open("cases.bin", "rb").read()
res = {"emitter": hdelta.EMITTER, "accepted": [], "crcs": [], "mismatches": 0}


def decode(check_fn, expand_fn, fill_fn, src, npx, chunk):
    """(accepted, CRC of the decoded bytes) as device._draw / _stream do."""
    st = hdelta.new_state()
    table = hdelta.new_table()
    saved = hdelta.fill
    hdelta.fill = fill_fn
    ok = hdelta.start(st, table, src, 0, len(src), npx)
    hdelta.fill = saved
    if not ok or not check_fn(src, st, table):
        return False, 0
    out = bytearray(chunk)
    mv = memoryview(out)
    crc = 0
    while True:
        k = expand_fn(src, mv, st, table)
        if not k:
            break
        crc = binascii.crc32(mv[:k], crc)
    return True, crc


pos = 0
while pos < len(data):
    npx = data[pos] | (data[pos + 1] << 8)
    n = data[pos + 2] | (data[pos + 3] << 8)
    src = data[pos + 4:pos + 4 + n]
    pos += 4 + n
    for chunk in cfg["chunks"]:
        fast = decode(hdelta.check, hdelta.expand, hdelta.fill, src, npx, chunk)
        slow = decode(hdelta._check, hdelta._expand, hdelta._fill, src, npx, chunk)
        if fast != slow:
            res["mismatches"] += 1
    res["accepted"].append(fast[0])
    res["crcs"].append(fast[1])
print(json.dumps(res))
