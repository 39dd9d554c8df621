# MicroPython job: run firmware/device.py on the packet stream the host test wrote to the job directory (the cwd).
import json

import boards
import delta
import device
import machine
import rle
import shadowcrc
import tdelta
import tglwire as w

cfg = json.loads(open("config.json").read())
board = boards.load(cfg["board"])
for k, v in cfg.get("override", {}).items():
    board[k] = v
machine.BUS.panel_cs = board["panel"]["cs"]
machine.BUS.panel_dc = board["panel"]["dc"]
out = []
dev = device.Device(board, out.append)
boot_windows, boot_cmds = machine.BUS.take()

data = open("stream.bin", "rb").read()
step = cfg["chunk"]
for i in range(0, len(data), step):
    dev.feed(data[i:i + step])
    dev.tick()
windows, cmds = machine.BUS.take()

up = []
parser = w.Parser()
for d in out:
    for ptype, flags, seq, payload in parser.packets(d):
        up.append([ptype, flags, seq, bytes(payload).hex()])

print(json.dumps({"emitter": rle.EMITTER, "delta_emitter": delta.EMITTER, "crc_emitter": shadowcrc.EMITTER, "boot_windows": boot_windows, "boot_cmds": [[c, p.hex()] for c, p in boot_cmds],
                  "windows": windows, "cmds": [[c, p.hex()] for c, p in cmds], "up": up,
                  "crc_errors": dev.parser.crc_errors,
                  "left": sorted(m.__name__ + "." + k for m in (rle, delta, tdelta, shadowcrc) for k in dir(m)
                                 if k.startswith("_") and k[1:] in ("count", "expand", "fold") or "SELFTEST" in k.upper()), "header_errors": dev.parser.header_errors}))
