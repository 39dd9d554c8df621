"""A Pico's per-frame budget, measured on the emulated RP2040 (hostsim.emupico) in emulated time.

    TINYGL_RP2040=... python bench/pico.py [--frames 4] [--case cube_gouraud] [--board pico-st7789]
                                           [--decoders viper,portable] [--portable-cases cube_gouraud,ui_slider]
                                           [--profile] [--heap]

For each animation of bench/link.py (240x240 frames; on the 320x240 board drawn at column 40 of a
dark frame) the host sends the frames through tinygl's LinkDisplay over a SimLink at the USB CDC
rate of bench/link.py to the real MicroPython rp2 firmware, which runs the project's device loop
(as main.py does, plus timing and heap sampling) from the raw REPL. One JSON line per board,
animation and decoder (viper: what the firmware's self-test picks; portable: the fallback loops
forced), means over the frames after the first (a full refresh):

- device_ms: emulated time inside Device.received for the frame's packets (parse, CRC, decode,
  SPI writes, shadow copy); spi_ms: the frame's panel bytes at the SCK the SPI dividers give
  (the SPI writes wait for them); cpu_ms = device_ms - spi_ms;
- link_ms: the frame's wire bytes at the link rate; fps: frames per second the whole stack
  reached (show() to show(), emulated, frames after the first); pico_bound: device_ms > link_ms;
- frame_ends: FRAME_ENDs the device processed (more than ``frames`` when the host re-sent a
  frame after a CRC mismatch; device/SPI means are per FRAME_END after the first);
- heap_*: [gc.mem_alloc(), gc.mem_free()] once the Device and its buffers exist (after a
  collection), after the frames before a collection (garbage included: the most the loop held)
  and after it. Not sampled inside the loop: gc.mem_free() there stalled the emulated device's
  USB reads (not understood yet); shadow: frames were CRC-checked on the device;
- loop_errors / first_error: exceptions the loop survived, as main.py's does, and the first one;
- profile_ms (``--profile``): ms per frame inside ticks_us wrappers around the device's parts
  (decode and validate per encoding, ``stream``: a decoded rectangle with its SPI writes and
  shadow copies, SPI writes, windows, shadow copies and fills, frame and packet CRCs, packet
  framing, and ``handle_all``, every packet's handling, which holds most of them; the bytes are
  read into the parser's buffer, no copy).
A case that fails prints one line with ``error`` and the device's last console bytes.
``--heap`` instead prints one line per board from a raw-REPL probe: gc.mem_free at start, what
each module's import holds (with the modules it imports first), free with every module, the
Device's cost and the free heap and largest free block beside it.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

_REPO = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(_REPO / "bench")]

from link import CASES, LINKS  # noqa: E402
from tinygl.display.base import LinkDisplay  # noqa: E402
from tinygl.hostsim.emupico import EmuPicoBoard  # noqa: E402
from tinygl.hostsim.link import SimLink  # noqa: E402

USB_CDC_BPS = LINKS[1]
BOARDS = ("pico-st7789", "pico-ili9341")

DEVICE_LOOP = """
import gc, io, json, micropython, sys, time
import boards, config, delta, linkio, rle, tdelta
from device import Device
if PORTABLE:
    rle.count, rle.expand = rle._count, rle._expand
    delta.count, delta.expand = delta._count, delta._expand
FORCED = rle.expand is rle._expand
dev = None
gc.collect()
board = boards.load(config.BOARD)
link = linkio.open_link(board.get("link") or {"kind": "usb"})
dev = Device(board, link.write)
PROF = {}
if PROFILE:
    import tglwire

    def timed(key, fn):
        acc = PROF.setdefault(key, [0, 0])

        def wrapper(*a):
            t = time.ticks_us()
            r = fn(*a)
            acc[0] += time.ticks_diff(time.ticks_us(), t)
            acc[1] += 1
            return r
        return wrapper

    dev._crc.frame = timed("frame_crc", dev._crc.frame)
    tglwire.crc32 = timed("packet_crc", tglwire.crc32)
    rle.count, rle.expand = timed("rle_count", rle.count), timed("rle_expand", rle.expand)
    delta.count, delta.expand = timed("delta_count", delta.count), timed("delta_expand", delta.expand)
    tdelta.count, tdelta.expand = timed("tdelta_count", tdelta.count), timed("tdelta_expand", tdelta.expand)
    p = dev.panel
    p.write, p.blit, p.fill = timed("spi_write", p.write), timed("spi_blit", p.blit), timed("spi_fill", p.fill)
    dev._shadow_put, dev._shadow_fill = timed("shadow_put", dev._shadow_put), timed("shadow_fill", dev._shadow_fill)
    dev.parser.next_packet = timed("next_packet", dev.parser.next_packet)
    p.set_window = timed("set_window", p.set_window)
    dev._stream = timed("stream", dev._stream)   # a decoded rectangle: decode, SPI writes, shadow copies
    dev._handle = timed("handle_all", dev._handle)   # every packet's handling: holds the parts above
prof_frames = []
gc.collect()
start_alloc, start_free = gc.mem_alloc(), gc.mem_free()
print("READY")  # Ctrl-C is off now (the link's kbd_intr(-1)): the host may send
busy, frames, per = 0, 0, []
readinto, to_fill, received, tick = link.readinto, dev.to_fill, dev.received, dev.tick
ticks_us, ticks_diff = time.ticks_us, time.ticks_diff
errors, first = 0, None
last = time.ticks_ms()
while not (frames and time.ticks_diff(time.ticks_ms(), last) > IDLE_END_MS):  # the host is done
    try:
        n = readinto(to_fill())            # as Device.receive, with its handling timed alone
        if n:
            last = time.ticks_ms()
            t0 = ticks_us()
            received(n)
            busy += ticks_diff(ticks_us(), t0)
            if dev.frames != frames:
                per.append(busy)
                busy, frames = 0, dev.frames
                if PROFILE:
                    prof_frames.append({k: v[0] for k, v in PROF.items()})
                    for v in PROF.values():
                        v[0] = 0
        tick()
    except Exception as e:  # as main.py: count it and keep serving; keep the first traceback
        errors += 1
        if first is None:
            buf = io.StringIO()
            sys.print_exception(e, buf)
            first = buf.getvalue()
micropython.kbd_intr(3)
end_alloc, end_free = gc.mem_alloc(), gc.mem_free()
gc.collect()
print("\\nSTATS" + json.dumps({"emitter": rle.EMITTER, "forced": FORCED, "busy_us": per,
                               "start": [start_alloc, start_free], "before_collect": [end_alloc, end_free],
                               "after_collect": [gc.mem_alloc(), gc.mem_free()],
                               "shadow": dev.shadow is not None, "errors": errors, "first_error": first,
                               "profile_us": prof_frames}))
"""


HEAP_PROBE = """
import gc, sys
def largest():
    lo, hi = 0, gc.mem_free()
    while lo < hi:                      # the largest bytearray that can be allocated now
        mid = (lo + hi + 1) // 2
        try:
            b = bytearray(mid)
            del b
            lo = mid
        except MemoryError:
            hi = mid - 1
        gc.collect()
    return lo
gc.collect()
out = {"start": gc.mem_free(), "modules": []}
for m in MODULES:
    gc.collect()
    a = gc.mem_free()
    __import__(m)
    gc.collect()
    out["modules"].append([m, a - gc.mem_free()])
out["with_modules"] = gc.mem_free()
import boards, config
from device import Device
board = boards.load(config.BOARD)
gc.collect()
a = gc.mem_free()
dev = Device(board, lambda data: None)
gc.collect()
out.update(device=a - gc.mem_free(), with_device=gc.mem_free(), shadow=dev.shadow is not None,
           largest_block=largest(), rx_buffer=len(dev.parser.buf))
print("HEAP" + repr(out).replace("'", '"').replace("True", "true").replace("False", "false"))
"""
# the modules main.py imports for a Pico board, each with what it imports first (its cost includes those)
HEAP_MODULES = ("tglwire", "fastpath", "panels", "rle", "delta", "tdelta", "shadowcrc", "bus", "panel",
                "inputs", "device", "boards", "config", "linkio")


def heap_probe(board: EmuPicoBoard) -> dict:
    """Heap facts from the raw REPL (a fresh interpreter): free at start, what each module's import
    holds, free with the modules, the Device's cost (its buffers, after it dropped what it does not
    use) and the free heap and largest free block beside it."""
    board.reset()
    board.enter_raw_repl()
    out = board.exec_raw("MODULES = %r\n" % (HEAP_MODULES,) + HEAP_PROBE)
    board.console = None
    return {"board": board.name, "heap": json.loads(out.split(b"HEAP")[-1].decode())}


def frames_for(case: str, n: int, width: int, height: int) -> list[np.ndarray]:
    out = []
    for f in CASES[case](n):
        fb = np.full((height, width), 0x0008, np.uint16)
        x = (width - 240) // 2
        fb[:240, x:x + 240] = f
        out.append(fb)
    return out


def run_case(board: EmuPicoBoard, case: str, n: int, portable: bool, profile: bool = False) -> dict:
    """One animation through the whole stack; the device loop runs from the raw REPL."""
    board.reset()
    board.enter_raw_repl()
    board.paste_raw("PORTABLE = %r\nPROFILE = %r\nIDLE_END_MS = 300\n" % (portable, profile) + DEVICE_LOOP)
    # a HELLO sent while the script still starts could carry a 0x03 (Ctrl-C) and stop it
    board.repl.read_until(b"READY")
    board.console = None
    board.upstream_log = bytearray()
    link = SimLink(board, bytes_per_s=USB_CDC_BPS, latency_s=0.001)
    bus = board.hw.spi_bus(board.config["panel"]["spi"]["id"])
    done_at: list[tuple[int, int]] = []
    listener = lambda frame_no, status: done_at.append((board.clock.now_us, bus.bytes_moved))  # noqa: E731
    board.frame_listeners.append(listener)
    try:
        d = LinkDisplay(link, "emu", 0.5, 6, None, (16, 8), None)
        frames = frames_for(case, n, d.width, d.height)
        sent, statuses, shown_at = [], [], []
        for fb in frames:
            st = d.show(fb)
            sent.append(st["bytes_sent"])
            statuses.append(st["status"])
            shown_at.append(board.clock.now_us)
        while b"}\r\n" not in board.upstream_log.split(b"STATS")[-1] or b"STATS" not in board.upstream_log:
            board.run_for(20)             # the device prints STATS{...}\r\n once the host is idle
        stats = json.loads(bytes(board.upstream_log).split(b"STATS")[-1].split(b"\r\n")[0])
        link.close()
    finally:
        board.frame_listeners.remove(listener)
        board.upstream_log = None
    if stats["emitter"] != "viper" or stats["forced"] != portable:
        raise RuntimeError(f"the Pico's decoders: {stats['emitter']}, portable forced {stats['forced']}")
    hz = board.spi_hz[board.config["panel"]["spi"]["id"]]
    spi_bytes = np.diff([b for _t, b in done_at])
    busy = np.array(stats["busy_us"][1:]) / 1000
    k = min(len(spi_bytes), len(busy))       # one FRAME_DONE per FRAME_END; a lost one shortens both
    spi_bytes, busy = spi_bytes[:k], busy[:k]
    spi_ms = spi_bytes * 8 / hz * 1000
    link_ms = np.array(sent[1:]) / USB_CDC_BPS * 1000
    span_s = (shown_at[-1] - shown_at[0]) / 1e6
    out = {"board": board.name, "case": case, "decoder": "portable" if portable else "viper",
            "frames": n, "device_ms": round(float(busy.mean()), 2), "spi_ms": round(float(spi_ms.mean()), 2),
            "cpu_ms": round(float((busy - spi_ms).mean()), 2), "link_ms": round(float(link_ms.mean()), 2),
            "bytes_per_frame": int(np.mean(sent[1:])), "fps": round((n - 1) / span_s, 2),
            "pico_bound": bool(busy.mean() > link_ms.mean()), "sck_hz": hz,
            "heap_with_device": stats["start"], "heap_end_before_gc": stats["before_collect"],
            "heap_end_after_gc": stats["after_collect"],
            "shadow": stats["shadow"], "statuses": sorted(set(statuses)), "loop_errors": stats["errors"],
            "first_error": stats["first_error"], "frame_ends": len(stats["busy_us"])}
    if profile:
        later = stats["profile_us"][1:]
        out["profile_ms"] = {k: round(sum(f.get(k, 0) for f in later) / max(len(later), 1) / 1000, 2)
                             for k in sorted(stats["profile_us"][0]) if any(f.get(k) for f in later)}
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=4)
    ap.add_argument("--case", action="append", choices=sorted(CASES))
    ap.add_argument("--board", action="append", choices=BOARDS)
    ap.add_argument("--portable-cases", default="cube_gouraud,ui_slider",
                    help="comma-separated cases also run with the portable decoders ('all' for every one)")
    ap.add_argument("--profile", action="store_true",
                    help="also time the device's parts (decode, SPI, shadow, CRCs) with ticks_us wrappers")
    ap.add_argument("--heap", action="store_true",
                    help="only the heap probe: each module's import, the Device, the largest free block")
    ap.add_argument("--decoders", default="viper,portable",
                    help="viper, portable or both (comma-separated): every viper case runs before any portable one")
    args = ap.parse_args(argv)
    cases = args.case or list(CASES)
    portable = cases if args.portable_cases == "all" else args.portable_cases.split(",")
    passes = [(False, cases)] * ("viper" in args.decoders) + \
        [(True, [c for c in cases if c in portable])] * ("portable" in args.decoders)
    for name in args.board or BOARDS:
        # any stored calibration skips the boot-time 3-point routine; touch is not measured here
        cal = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0) if name == "pico-ili9341" else None
        board = EmuPicoBoard(name, calibration=cal, boot=False)
        try:
            board.power_on()
            if args.heap:
                print(json.dumps(heap_probe(board)), flush=True)
                continue
            for port, pass_cases in passes:
                for case in pass_cases:
                    try:
                        out = run_case(board, case, args.frames, port, args.profile)
                    except Exception as e:   # one JSON line saying what failed; the next case resets the board
                        out = {"board": name, "case": case, "decoder": "portable" if port else "viper",
                               "error": f"{type(e).__name__}: {e}"[:300],
                               "device_said": bytes(board.boot_output[-300:]).decode(errors="replace")}
                    print(json.dumps(out), flush=True)
        finally:
            board.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
