"""Soak: an animation through hostsim for N simulated minutes with faults, one JSON line per run.

    python bench/soak.py                                  # 1 min of sphere_lit at 1 MB/s, 1e-5 faults/byte
    python bench/soak.py --minutes 3 --rate 1e-5 --stall 1e-4 --resets 0.05 --unplugs 0.02
    python bench/soak.py --case cube_gouraud --link 180000 --rate 1e-4

The host (SimDisplay: LinkDisplay, Session, encoder) drives the pico-st7789 firmware in hostsim
over a SimLink in simulated time, first ``--baseline-minutes`` without faults, then ``--minutes``
with: ``--rate`` faults per byte both ways (half bit flips, half dropped bytes), ``--stall``
(probability per 64-byte chunk of a 20 ms stall), ``--resets`` and ``--unplugs`` per simulated
second (an unplug loses 0.2 s of bytes both ways, then the device powers up afresh). Printed:
frames shown, faults injected, retransmissions, timeouts, recoveries (device resets survived),
LinkTimeouts, wrong_good (frames reported "match" whose glass at FRAME_DONE differed from the
host's frame: must be 0), the peak of what each side holds (sampled every 200 frames: the host's
encoder arrays, unacknowledged packets, parser and queues; the firmware Device's receive buffer,
shadow frame, chunks and pending events), the process's max RSS (both sides share it), and
goodput (frames per simulated second) against the fault-free run. Simulated time runs about
20x slower than real time on a loaded 2-core machine.
"""
from __future__ import annotations

import argparse
import json
import sys
import resource
import time
from pathlib import Path

_REPO = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(_REPO / "bench")]

from link import CASES  # noqa: E402
from tinygl.display.sim import SimDisplay  # noqa: E402
from tinygl.gl.framebuffer import frame_crc32  # noqa: E402
from tinygl.hostsim.link import Faults  # noqa: E402
from tinygl.link.errors import LinkError, LinkTimeout  # noqa: E402

MEMORY_EVERY = 200  # frames between memory samples


def host_bytes(d: SimDisplay) -> int:
    """What the host side holds: the encoder's arrays, packets awaiting ACK, parser, events."""
    s, e = d.session, d.encoder
    arrays = (e.shadow, e.stale, e.age, e._out, e._tab)
    return (sum(a.nbytes for a in arrays) + sum(len(o.pkt) for o in s._queue) + len(s.parser.buf)
            + 64 * (len(s.events) + len(s._frame_done) + len(s._pongs) + len(s.device_errors)))


def device_bytes(d: SimDisplay) -> int:
    """What the firmware's Device holds: receive buffer, shadow frame, output and decode chunks,
    unacknowledged events (the figure that matters on a microcontroller's heap)."""
    dev = d.board.device
    shadow = len(dev.shadow) if dev.shadow is not None else 0
    return (len(dev.parser.buf) + shadow + len(dev._out) + len(dev._chunk)
            + sum(len(ev[2]) for ev in dev.pending))


def run(frames, seconds: float, link_bps: int, down: Faults, up: Faults, seed: int) -> dict:
    """Show ``frames`` in a loop for ``seconds`` of simulated time; counts and checks every frame."""
    shown = wrong_good = timeouts = link_errors = 0
    peak_host = peak_device = 0
    wall0 = time.perf_counter()
    with SimDisplay("pico-st7789", seed=seed, bytes_per_s=link_bps, down=down, up=up) as d:
        glass_at_done: dict[int, int] = {}
        d.board.frame_listeners.append(lambda n, status: glass_at_done.__setitem__(n, d.board.crc32()))
        t0 = d.link.clock()
        k = 0
        while d.link.clock() - t0 < seconds:
            fb = frames[k % len(frames)]
            k += 1
            try:
                st = d.show(fb)
            except LinkTimeout:
                timeouts += 1
                continue
            except LinkError:
                link_errors += 1
                continue
            shown += 1
            if st["status"] == "match" and glass_at_done.get(st["frame"]) != frame_crc32(fb):
                wrong_good += 1
            glass_at_done.clear()
            if shown % MEMORY_EVERY == 1:
                peak_host, peak_device = max(peak_host, host_bytes(d)), max(peak_device, device_bytes(d))
        elapsed = d.link.clock() - t0
        c, down_stats, up_stats = d.session.counters, d.link.stats["down"], d.link.stats["up"]
        return {"frames": shown, "sim_s": round(elapsed, 2), "fps": round(shown / elapsed, 2),
                "wall_s": round(time.perf_counter() - wall0, 1),
                "faults": {"flipped": down_stats.flipped + up_stats.flipped,
                           "dropped": down_stats.dropped + up_stats.dropped,
                           "stalls": down_stats.stalls + up_stats.stalls, "resets": down_stats.resets,
                           "unplugs": down_stats.unplugs},
                "retransmits": c["retransmits"], "timeouts": c["timeouts"], "naks": c["naks"],
                "recoveries": c["resets"], "link_timeouts": timeouts, "other_link_errors": link_errors,
                "wrong_good": wrong_good, "bytes_sent": c["bytes_sent"],
                "peak_host_bytes": peak_host, "peak_device_bytes": peak_device,
                "max_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--case", default="sphere_lit", choices=sorted(CASES))
    p.add_argument("--frames", type=int, default=60, help="frames of the animation, shown in a loop")
    p.add_argument("--minutes", type=float, default=1.0, help="simulated minutes with faults")
    p.add_argument("--baseline-minutes", type=float, default=0.25, help="simulated minutes without faults")
    p.add_argument("--link", type=int, default=1_000_000, help="bytes per second")
    p.add_argument("--rate", type=float, default=1e-5, help="faults per byte, both ways")
    p.add_argument("--stall", type=float, default=0.0, help="stall probability per 64-byte chunk")
    p.add_argument("--resets", type=float, default=0.0, help="device resets per simulated second")
    p.add_argument("--unplugs", type=float, default=0.0, help="unplugs per simulated second")
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args(argv)
    frames = CASES[args.case](args.frames)
    base = run(frames, 60 * args.baseline_minutes, args.link, Faults(), Faults(), args.seed)
    both = dict(flip_rate=args.rate / 2, drop_rate=args.rate / 2, stall_prob=args.stall, stall_s=0.02)
    down = Faults(**both, reset_rate=args.resets, unplug_rate=args.unplugs)
    soak = run(frames, 60 * args.minutes, args.link, down, Faults(**both), args.seed)
    print(json.dumps({"case": args.case, "link_bps": args.link, "rate": args.rate, "stall": args.stall,
                      "resets_per_s": args.resets, "unplugs_per_s": args.unplugs,
                      "goodput_vs_fault_free": round(soak["fps"] / base["fps"], 3),
                      "fault_free": base, "soak": soak}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
