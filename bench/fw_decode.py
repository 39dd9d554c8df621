"""Firmware decode benchmark: ms per full 240x240 frame inside firmware/device.py, one JSON line per case.

    python bench/fw_decode.py [--frames 5] [--no-wasm] [--no-unix]

The host's band encoder (tinygl.link.bands, as the encoder uses it for a full refresh) turns each
test image into RECT packets plus FRAME_END (``*_delta`` cases: with DELTA announced, so DELTA
bands where they are smaller; the others as for a device without DELTA);
the device (pico_st7789 board, shadow frame on) parses, CRC-checks, decodes and mirrors them
into its shadow frame, with the panel bus writes dropped, so only the firmware's own work is
timed. Runs under CPython (tests/firmware_fakes.py stand-ins, the portable decode loops), when
Node is available under the MicroPython WebAssembly port (tests/mpwasm/, the portable loops), and
when TINYGL_MICROPYTHON names the unix port's binary under it twice: with the viper loops the
firmware's self-test picks (``micropython-unix-viper``) and with the portable loops forced
(``micropython-unix-portable``); MicroPython runs are timed with time.ticks_us inside it. None is
an RP2040 (bench/pico.py times the emulated Pico): these numbers compare cases, code changes and
viper against portable on one CPU.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
import zlib
from pathlib import Path
from time import perf_counter

import numpy as np

_REPO = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(_REPO), str(_REPO / "tests"), str(_REPO / "bench")]

from tinygl.firmware import tglwire as w  # noqa: E402
from firmware_fakes import Board, Firmware  # noqa: E402
from link import CASES, cube_frames  # noqa: E402
from tinygl.link.encoder import Encoder  # noqa: E402
from micropython_runtimes import Runtime, UnixRuntime, unix_binary, wasm_runtime  # noqa: E402
from tinygl.link import bands  # noqa: E402

SIZE = 240


def images() -> dict[str, tuple[np.ndarray, bool]]:
    """name -> (image, DELTA announced)."""
    rng = np.random.default_rng(1)
    stripes = np.repeat((np.arange(SIZE, dtype=np.uint16) // 6 * 0x0841)[None, :], SIZE, 0)
    mixed = stripes.copy()
    mixed[60:120, 30:200] = rng.integers(0, 65536, (60, 170), dtype=np.uint16)
    mixed[150:, :] = 0x001F
    cube = cube_frames(1, flat=False)[0]  # the book's Gouraud-shaded, dithered colour cube
    return {"solid": (np.full((SIZE, SIZE), 0xF800, np.uint16), False), "rle_stripes": (stripes, False),
            "raw_noise": (rng.integers(0, 65536, (SIZE, SIZE), dtype=np.uint16), False),
            "mixed": (mixed, False), "cube_gouraud": (cube, False), "cube_gouraud_delta": (cube, True)}


def stream(img: np.ndarray, frames: int, use_delta: bool) -> tuple[bytes, int]:
    """HELLO, then `frames` full refreshes of img; returns the bytes and the RECT count per frame."""
    out = bytearray(w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 1)))
    crc = zlib.crc32(np.ascontiguousarray(img, ">u2").tobytes())
    buf = np.empty(3 * SIZE * SIZE + 16, np.uint8)
    tab = np.empty((SIZE * SIZE + 1, 7), np.int64)
    whole = np.array([[0, 0, SIZE - 1, SIZE - 1]], np.int32)
    nb, _ = bands.encode_rects(img, whole, w.DEFAULT_MAX_PAYLOAD - w.RECT_HEADER_SIZE, True, True,
                               buf, tab, use_delta, bands.NO_PREV, False, False)
    packets = [w.pack_rect_header(x, y, bw, bh, enc) + buf[off:off + n].tobytes()
               for x, y, bw, bh, enc, off, n in tab[:nb].tolist()]
    seq = 0
    rects = nb
    for n in range(frames):
        for payload in packets:
            out += w.build_packet(w.RECT, seq, payload)
            seq += 1
        out += w.build_packet(w.FRAME_END, seq, w.pack_frame_end(n, crc))
        seq += 1
    return bytes(out), rects


def animation_stream(case: str, frames: int, version: int) -> tuple[bytes, int]:
    """HELLO offering ``version``, then the delta frames of a bench/link.py animation as the host
    encoder sends them (RECT packets for v1, RECTS for v2); returns the stream and the length of
    its part up to the first (full) frame's FRAME_END, which is fed untimed. In v2 the encoder
    uses TDELTA (the board keeps a shadow frame) where it is smallest; HDELTA in both."""
    out = bytearray(w.build_packet(w.HELLO, 0, w.pack_hello(1, version, 1)))
    enc = Encoder(SIZE, SIZE, encodings=w.ENCMASK_RAW | w.ENCMASK_RLE | w.ENCMASK_SOLID | w.ENCMASK_DELTA
                  | w.ENCMASK_TDELTA | w.ENCMASK_HDELTA, version=version)   # what pico_st7789 (shadow on) announces
    seq = 0
    first = 0
    for n, img in enumerate(CASES[case](frames + 1)):
        ef = enc.encode(img)
        for ptype, payload in ef.packets:
            out += w.build_packet(ptype, seq, payload)
            seq += 1
        out += w.build_packet(w.FRAME_END, seq, w.pack_frame_end(n, ef.crc))
        seq += 1
        if n == 0:
            first = len(out)
    return bytes(out), first


def run_cpython(data: bytes, untimed: int = 0) -> float:
    fw = Firmware(Board(panel_cs=-1, panel_dc=-1))  # CS never low: bus writes are dropped
    dev = fw.module("device").Device(fw.module("boards").load("pico_st7789"), lambda b: None)
    dev.feed(data[:untimed])
    t0 = perf_counter()
    for i in range(untimed, len(data), 4096):
        dev.feed(data[i:i + 4096])
    return (perf_counter() - t0) * 1e3


MP_JOB = """
import boards, delta, device, hdelta, rle, tdelta, time
if PORTABLE:
    rle.count, rle.expand = rle._count, rle._expand
    delta.count, delta.expand = delta._count, delta._expand
    tdelta.count, tdelta.expand = tdelta._count, tdelta._expand
    hdelta.check, hdelta.expand, hdelta.fill = hdelta._check, hdelta._expand, hdelta._fill
board = boards.load("pico_st7789")
dev = device.Device(board, lambda b: None)
data = open("stream.bin", "rb").read()
untimed = int(open("untimed.txt").read())
dev.feed(data[:untimed])
t0 = time.ticks_us()
for i in range(untimed, len(data), 4096):
    dev.feed(data[i:i + 4096])
print(rle.EMITTER, delta.EMITTER, tdelta.EMITTER, hdelta.EMITTER, time.ticks_diff(time.ticks_us(), t0) / 1000)
"""


def run_micropython(rt: Runtime, data: bytes, portable: bool, untimed: int = 0) -> float:
    """ms to feed ``data`` to the firmware's Device under MicroPython ``rt`` (checking which
    decode loops ran: viper unless ``portable`` or the port has no viper)."""
    with tempfile.TemporaryDirectory() as d:
        out = rt.run_source(Path(d), "PORTABLE = %r\n" % portable + MP_JOB, {"stream.bin": data, "untimed.txt": str(untimed).encode()})
        *emitters, ms = out.split()[-5:]
        want = "viper" if rt.viper and not portable else "portable"
        if not portable and emitters != [want] * 4:
            raise RuntimeError(f"{rt.name}: the self-tests picked {'/'.join(emitters)}, not {want}")
        return float(ms)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--no-wasm", action="store_true")
    ap.add_argument("--no-unix", action="store_true", help="skip the unix port even if TINYGL_MICROPYTHON is set")
    ap.add_argument("--animation", action="append", choices=sorted(CASES),
                    help="instead of full frames: the delta frames of a bench/link.py animation, v1 and v2")
    args = ap.parse_args()
    wasm = None if args.no_wasm else wasm_runtime()
    unix = None if args.no_unix or unix_binary() is None else UnixRuntime(unix_binary())
    if args.animation:
        for case in args.animation:
            for version in (1, 2):
                data, first = animation_stream(case, args.frames, version)
                runs = [("cpython", run_cpython(data, first))]
                if wasm is not None:
                    runs.append(("micropython-wasm", run_micropython(wasm, data, True, first)))
                if unix is not None:
                    runs.append(("micropython-unix-viper", run_micropython(unix, data, False, first)))
                    runs.append(("micropython-unix-portable", run_micropython(unix, data, True, first)))
                for runtime, ms in runs:
                    print(json.dumps({"case": case, "protocol": version, "runtime": runtime, "frames": args.frames,
                                      "wire_bytes_per_frame": (len(data) - first) // args.frames,
                                      "ms_per_frame": round(ms / args.frames, 2)}), flush=True)
        return
    for name, (img, use_delta) in images().items():
        data, rects = stream(img, args.frames, use_delta)
        runs = [("cpython", run_cpython(data))]
        if wasm is not None:
            runs.append(("micropython-wasm", run_micropython(wasm, data, portable=True)))
        if unix is not None:
            runs.append(("micropython-unix-viper", run_micropython(unix, data, portable=False)))
            runs.append(("micropython-unix-portable", run_micropython(unix, data, portable=True)))
        by_runtime = dict(runs)
        for runtime, ms in runs:
            per = ms / args.frames
            row = {"case": name, "runtime": runtime, "frames": args.frames,
                   "rects_per_frame": rects, "wire_bytes_per_frame": len(data) // args.frames,
                   "ms_per_frame": round(per, 2), "mpix_per_s": round(SIZE * SIZE / per / 1e3, 3)}
            if runtime == "micropython-unix-viper":
                row["portable_over_viper"] = round(by_runtime["micropython-unix-portable"] / ms, 2)
            print(json.dumps(row))


if __name__ == "__main__":
    main()
