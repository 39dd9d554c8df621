"""One draw repeated in isolation, on one thread and on band threads: ms per draw, one JSON line per case.

    python bench/band_draw.py [--threads 2] [--draws 100] [--rounds 4] [--case sphere4096_lit]

bench/raster.py times whole frames interleaved with other renderers, whose caches and idle threads a banded draw
inherits. Here each case's scene (bench/raster.py's CASES, compiled form) is drawn once on a one-thread context and
once on a context of ``--threads`` band threads, the last draw of each captured (tinygl.pipeline.draw.draw's
arguments), and then each captured draw is repeated ``--draws`` times in a row into its own target, the two
alternating for ``--rounds`` rounds. The target's colour and depth are reset before each draw, outside the timing,
so every draw stores what the first did. Printed: median and fastest wall ms per draw of each, the ratio of the
medians (banded / one thread), the median CPU ms of the process per draw (all its threads: what the split and the
hand-over add, whatever else the cores run) and the load average (other processes share the cores).
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
from pathlib import Path
from time import perf_counter, process_time

_REPO = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(_REPO), str(_REPO / "tests"), str(Path(__file__).resolve().parent)]

from raster import CASES  # noqa: E402 - bench/raster.py, beside this file
from reference import compiled_scenes as C  # noqa: E402
from reference import scenes as S  # noqa: E402

import tinygl.pipeline.draw as D  # noqa: E402


def captured_draw(threads: int, scene: S.Scene) -> tuple:
    """The arguments of the last tinygl.pipeline.draw.draw call of ``scene`` rendered on a context of ``threads``
    (its DrawContext last)."""
    calls = []
    draw = D.draw

    def capture(*args, context=None):
        calls.append((*args, context))
        return draw(*args, context)

    D.draw = capture
    try:
        S.TinyglRenderer(threads=threads).render(scene)
    finally:
        D.draw = draw
    return calls[-1]


def repeat(args: tuple, draws: int) -> tuple[list[float], list[float]]:
    """(wall seconds, CPU seconds of the process: all its threads) of each of ``draws`` calls of draw(*args), the
    target's colour and depth reset before each."""
    fb = args[6]
    color, depth = fb.color565.copy(), fb.depth.copy()
    wall, cpu = [], []
    for _ in range(draws):
        fb.color565[...] = color
        fb.depth[...] = 0xFFFF
        start, start_cpu = perf_counter(), process_time()
        D.draw(*args)
        wall.append(perf_counter() - start)
        cpu.append(process_time() - start_cpu)
    fb.depth[...] = depth
    return wall, cpu


def run_case(name: str, threads: int, draws: int, rounds: int) -> dict:
    scene = C.compiled_twin(CASES[name][0](20.0))
    captured = {1: captured_draw(1, scene), threads: captured_draw(threads, scene)}
    times: dict[int, list[float]] = {1: [], threads: []}
    cpu: dict[int, list[float]] = {1: [], threads: []}
    for _ in range(rounds):
        for t, args in captured.items():
            wall, used = repeat(args, draws)
            times[t] += wall
            cpu[t] += used
    one, banded = (statistics.median(times[t]) * 1000.0 for t in (1, threads))
    return {"case": name, "draws": draws * rounds, "threads": threads, "one_ms": round(one, 3),
            "one_min_ms": round(min(times[1]) * 1000.0, 3), "banded_ms": round(banded, 3),
            "banded_min_ms": round(min(times[threads]) * 1000.0, 3), "ratio_banded": round(banded / one, 3),
            "one_cpu_ms": round(statistics.median(cpu[1]) * 1000.0, 3),
            "banded_cpu_ms": round(statistics.median(cpu[threads]) * 1000.0, 3),
            "loadavg_1min": round(os.getloadavg()[0], 2)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--draws", type=int, default=100)
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--case", action="append", choices=sorted(CASES))
    args = parser.parse_args()
    for name in args.case or ["sphere4096_lit", "phong_sphere4096", "cube_fullscreen", "textured_quad_trilinear"]:
        print(json.dumps(run_case(name, args.threads, args.draws, args.rounds)), flush=True)


if __name__ == "__main__":
    main()
