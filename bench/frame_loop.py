"""The fixed cost per frame as a program's loop sees it: small frames drawn back to back, tinygl against llvmpipe.

    python bench/frame_loop.py [--frames 600] [--block 50] [--case tiny_cube]

bench/raster.py interleaves its three renderers frame by frame, so that load changes hit all of them alike; each
renderer then starts every frame with caches the other two have just used, which on a small frame is most of
its cost. A program draws its own frames one after another. Here each renderer draws blocks of ``--block``
frames in a row (tinygl's compiled form, then llvmpipe, alternating until each has drawn ``--frames``), the same
scenes through the same harness (tests/reference) as bench/raster.py, each frame ending with the panel-ready
RGB565 array. Printed per case (one JSON line): the median and fastest frame of each, wall clock, and the ratio
of the medians.

The harness sets a scene's whole state before its clear and before its draw (about 50 calls a frame), which a
program does not; ``*_animated_*`` are the same frames drawn as an animated program draws them (bench/animation.py:
state, program and geometry set once, then per frame the changed uniforms, clear, draw and the panel-ready frame),
in blocks alternating with the others, and ``ratio_animated`` the ratio of their medians.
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
sys.path[:0] = [str(_REPO), str(_REPO / "tests")]  # run from a checkout: the repo's tinygl and tests/reference

import animation as A  # noqa: E402 - beside this file
from reference import compiled_scenes as C  # noqa: E402
from reference import llvmpipe  # noqa: E402
from reference import scenes as S  # noqa: E402

# case -> (scene in the batch form for a rotation angle in degrees); the panels are small: the frame is its fixed cost
CASES = {
    "tiny_cube": lambda a: S.cube_scene("tiny_cube", 16, 16, a),
    "cube_64": lambda a: S.cube_scene("cube_64", 64, 64, a),
}
WARMUP = 5


def run_case(name: str, frames: int, block: int, ref: llvmpipe.Llvmpipe | None) -> dict:
    """Time ``frames`` frames of one case on each renderer, in alternating blocks of ``block`` frames in a row."""
    scenes = [CASES[name](3.0 * i) for i in range(frames + WARMUP)]
    compiled = [C.compiled_twin(s) for s in scenes]
    tiny = S.TinyglRenderer()
    drawers = {"tinygl": lambda i: tiny.render(compiled[i]),
               "tinygl_animated": A.TinyglAnimation(S.TinyglRenderer(), compiled).frame}   # its own context
    if ref is not None:
        drawers.update(llvmpipe=lambda i: ref.render(scenes[i]),
                       llvmpipe_animated=A.LlvmpipeAnimation(ref, scenes).frame)
    for draw in drawers.values():
        for i in range(WARMUP):
            draw(i)
    times: dict[str, list[float]] = {renderer: [] for renderer in drawers}
    for lo in range(WARMUP, WARMUP + frames, block):
        hi = min(lo + block, WARMUP + frames)
        for renderer, draw in drawers.items():
            for i in range(lo, hi):
                start = perf_counter()
                draw(i)
                times[renderer].append(perf_counter() - start)
    result = {"case": name, "size": [scenes[0].width, scenes[0].height], "frames": frames, "block": block}
    for renderer, samples in times.items():
        if samples:
            result[f"{renderer}_ms"] = round(statistics.median(samples) * 1000.0, 3)
            result[f"{renderer}_min_ms"] = round(min(samples) * 1000.0, 3)
    if ref is not None:
        result["ratio"] = round(result["tinygl_ms"] / result["llvmpipe_ms"], 3)
        result["ratio_animated"] = round(result["tinygl_animated_ms"] / result["llvmpipe_animated_ms"], 3)
    result.update(tinygl_threads=1, llvmpipe_threads=os.environ.get("LP_NUM_THREADS", f"default ({os.cpu_count()} cores)"),
                  loadavg_1min=round(os.getloadavg()[0], 2))
    return result


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=600, help="timed frames per renderer (after warm-up)")
    parser.add_argument("--block", type=int, default=50, help="frames each renderer draws in a row")
    parser.add_argument("--case", action="append", choices=list(CASES), help="run only this case (repeatable)")
    args = parser.parse_args(argv)
    reason = llvmpipe.unavailable_reason()
    if reason is not None:
        print(f"# no llvmpipe reference ({reason}); reporting tinygl only", file=sys.stderr)
    ref = None if reason is not None else llvmpipe.reference()
    for name in args.case or list(CASES):
        print(json.dumps(run_case(name, max(args.frames, 1), max(args.block, 1), ref)), flush=True)


if __name__ == "__main__":
    main()
