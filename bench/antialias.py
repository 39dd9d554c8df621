"""What create_context(antialias=True) costs: ms per frame with and without it, in the same run, one JSON line per case.

    python bench/antialias.py [--frames 20] [--case sphere4096_lit]

Each case is one of bench/raster.py's scenes (shaders in the compiled form, so the fused loop runs), drawn on
a single-sampled context and on an antialiased one (four samples: every draw runs four times, then one resolve
when the frame is read), frames alternating between the two so load changes hit both. Reported: median and
minimum wall-clock ms per frame including tinygl.framebuffer (where the resolve happens), ``ratio`` =
antialiased / single-sampled (medians; ``ratio_min`` of the minima), and the 1-minute load average.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
from pathlib import Path
from time import perf_counter

_REPO = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(_REPO), str(_REPO / "tests"), str(_REPO / "bench")]

from raster import CASES  # noqa: E402 - bench/raster.py's scenes
from reference import compiled_scenes as C  # noqa: E402
from reference import scenes as S  # noqa: E402

import tinygl  # noqa: E402

WARMUP = 2


class _Renderer(S.TinyglRenderer):
    """The scenes' tinygl renderer on contexts made with or without antialias."""

    def __init__(self, antialias: bool) -> None:
        super().__init__()
        self.antialias = antialias

    def context(self, width: int, height: int, target: str = "panel"):
        key = (width, height, target)
        if key not in self._contexts:
            self._contexts[key] = tinygl.create_context(width, height, antialias=self.antialias)
        return self._contexts[key]


def run_case(name: str, frames: int) -> dict:
    make, triangles = CASES[name]
    scenes = [C.compiled_twin(make(3.0 * i)) for i in range(frames + WARMUP)]
    times: dict[bool, list[float]] = {False: [], True: []}
    renderers = {aa: _Renderer(aa) for aa in times}
    for i, scene in enumerate(scenes):
        for aa, renderer in renderers.items():
            t0 = perf_counter()
            tinygl.framebuffer(renderer.render_context(scene))
            if i >= WARMUP:
                times[aa].append((perf_counter() - t0) * 1000)
    plain, aa = times[False], times[True]
    return {"case": name, "triangles": triangles, "frames": frames,
            "single_ms": round(statistics.median(plain), 2), "single_min_ms": round(min(plain), 2),
            "antialias_ms": round(statistics.median(aa), 2), "antialias_min_ms": round(min(aa), 2),
            "ratio": round(statistics.median(aa) / statistics.median(plain), 2),
            "ratio_min": round(min(aa) / min(plain), 2), "loadavg_1min": round(os.getloadavg()[0], 2)}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--case", action="append", choices=sorted(CASES))
    args = parser.parse_args(argv)
    for name in args.case or ["sphere4096_lit", "gasket4_l5", "cube_fullscreen", "tiny_cube"]:
        print(json.dumps(run_case(name, args.frames)), flush=True)


if __name__ == "__main__":
    main()
