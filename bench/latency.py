"""Touch-to-photon latency on the simulator: from a finger landing on the simulated glass to the
first completed frame whose pixels on the glass show its effect, over the modelled link.

The app is the book's rotating square (every frame changes much of the panel, so the link is
busy) turned at 30 frames per second by tinygl.loop with a 1/30 s fixed timestep, plus a white
marker drawn where the last touchstart was. Taps land at seeded random moments, so they fall in
every phase of the frame cycle. The chain measured: touch chip -> firmware poll (10 ms) -> EVENT
up the link -> the loop's next turn -> render -> encode -> RECTs down the link -> the panel ->
FRAME_DONE, all on the simulated clock (sim time; wall time is not involved).

Prints one JSON line per link of bench/link.py (UART 921600, MicroPython USB CDC, 1 MB/s):
median and worst latency in ms and in frame times at 30 fps, and the frames per second reached.

    .venv/bin/python bench/latency.py [--taps 12]
"""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np

LINKS = (92_000, 180_000, 1_000_000)   # bytes/s, as bench/link.py
FPS = 30.0
MARK = 0xFFFF
HALF = 3                                # marker: a 7x7 white square


def measure(link_bps: int, taps: int, seed: int = 1) -> dict:
    import tinygl
    from tinygl.app import load_example
    from tinygl.display.sim import SimDisplay
    from tinygl.draw2d import Canvas

    Square = load_example("rotatingSquare1").Square
    rng = np.random.default_rng(seed)
    with SimDisplay("pico-st7789", bytes_per_s=link_bps, latency_s=0.001, target_fps=FPS) as d:
        board = d.board
        spots = [(int(x), int(y)) for x, y in rng.integers(20, 220, size=(taps, 2))]
        pending: list[tuple[int, tuple[int, int]]] = []   # (finger down us, spot) not yet on the glass
        latencies: list[float] = []

        def on_frame(_frame_no: int, _status: int) -> None:
            glass = board.panel.visible()
            while pending and np.all(glass[pending[0][1][1] - 1:pending[0][1][1] + 2,
                                           pending[0][1][0] - 1:pending[0][1][0] + 2] == MARK):
                t_down, _ = pending.pop(0)
                latencies.append((board.clock.now_us - t_down) / 1000.0)
        board.frame_listeners.append(on_frame)

        def start(window):
            square = Square(window)
            mark = {"at": None}
            window.addEventListener("touchstart", lambda e: mark.update(at=(int(e.clientX), int(e.clientY))))

            def render(_t):
                square.draw()
                if mark["at"] is not None:
                    x, y = mark["at"]
                    Canvas(window.gl).fill_rect(x - HALF, y - HALF, 2 * HALF + 1, 2 * HALF + 1, MARK)
                window.requestAnimFrame(render)
            window.requestAnimFrame(render)

        t = board.clock.now_us + 500_000
        for x, y in spots:
            t += int(rng.uniform(350_000, 650_000))

            def press(x=x, y=y) -> None:
                pending.append((board.clock.now_us, (x, y)))
                board.touch_surface.press(x, y)
            board.clock.call_at(t, press)
            board.clock.call_at(t + 120_000, board.touch_surface.release)
        end_s = (t + 400_000) / 1e6
        window = tinygl.run(type("App", (), {"start": staticmethod(start)}), d, fixed_dt=1 / FPS,
                            until=lambda: d.clock() >= end_s)
        frames_s = window.frames / max(1e-9, d.clock() - 0.5)
    lat = np.array(latencies)
    frame_ms = 1000.0 / FPS
    return {"link_bps": link_bps, "taps": taps, "seen": len(lat),
            "median_ms": round(float(np.median(lat)), 1), "worst_ms": round(float(lat.max()), 1),
            "median_frames": round(float(np.median(lat)) / frame_ms, 2), "worst_frames": round(float(lat.max()) / frame_ms, 2),
            "fps": round(frames_s, 1), "target": "within 2 frame times (66.7 ms) at 30 fps on the 1 MB/s link"}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--taps", type=int, default=12)
    parser.add_argument("--link", type=int, action="append", help="bytes/s (default: the three of bench/link.py)")
    args = parser.parse_args(argv)
    for bps in args.link or LINKS:
        print(json.dumps(measure(bps, args.taps)))
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
