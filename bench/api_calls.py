"""Microseconds per GL call of bench/raster.py's harness frame, one JSON line per call and case (and a total).

    python bench/api_calls.py [--frames 200] [--case tiny_cube] [--against /path/to/other/checkout]

The harness (tests/reference/scenes.py TinyglRenderer.render) draws each frame of a bench/raster.py case through
the public API: the clear's state, clearColor/clearDepth, clear, useProgram, the attribute locations and pointers,
every uniform, the draw's state, drawArrays, getError. Those calls are recorded once (the context's methods, as
the harness called them, with its arguments: nested calls such as blendEquation -> blendEquationSeparate count
once, in the outer one), then replayed frame after frame with each call timed by itself (perf_counter around it;
the timer's own cost, measured here, is subtracted). The replayed frames are the harness's (checked against its
last frame). The harness's own Python (uniform conversions, location loops) is not in these figures; raster.py's
``stages.api`` includes it.

``--against PATH`` runs the same measurement for the tinygl of another checkout (its tinygl and tests/reference,
in a child process, alternating with this checkout's child, ``--rounds`` times each) and reports both with the
ratio this / that of the summed medians.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from collections import defaultdict
from pathlib import Path
from time import perf_counter
from typing import Any

import numpy as np

_REPO = Path(__file__).resolve().parent.parent
CASES = ("tiny_cube", "sphere4096_lit", "phong_sphere4096")
WARMUP = 5


def _record(gl: Any, render: Any) -> list[tuple[str, Any, tuple]]:
    """The (name, bound method, arguments) of every context method ``render()`` calls from outside the context."""
    calls: list[tuple[str, Any, tuple]] = []
    depth = [0]
    names = [n for n in dir(type(gl)) if n[:1].islower() and callable(getattr(type(gl), n))]
    for name in names:
        method = getattr(gl, name)

        def recorder(*args: Any, _name: str = name, _method: Any = method) -> Any:
            if depth[0] == 0:
                calls.append((_name, _method, args))
            depth[0] += 1
            try:
                return _method(*args)
            finally:
                depth[0] -= 1
        setattr(gl, name, recorder)
    try:
        render()
    finally:
        for name in names:
            delattr(gl, name)
    return calls


def measure(case: str, frames: int) -> dict:
    """Per call name: the median and minimum microseconds of one call, calls per frame; the frame's sum."""
    sys.path[:0] = [str(_REPO), str(_REPO / "tests"), str(_REPO / "bench")]   # that tree's raster.py
    import tinygl
    import raster as R   # the tree's bench/raster.py: the cases
    from reference import compiled_scenes as C
    from reference import scenes as S

    make = R.CASES[case][0]
    scenes = [C.compiled_twin(make(3.0 * i)) for i in range(frames + WARMUP)]
    renderer = S.TinyglRenderer()
    for scene in scenes[:WARMUP]:
        renderer.render(scene)
    gl = renderer.context(scenes[0].width, scenes[0].height)
    recorded = [_record(gl, lambda s=s: renderer.render_context(s)) for s in scenes[WARMUP:]]
    expected = np.array(tinygl.framebuffer(gl), dtype=np.uint16)
    timer = []
    for _ in range(2000):
        t0 = perf_counter()
        timer.append(perf_counter() - t0)
    overhead = statistics.median(timer)
    times: dict[str, list[float]] = defaultdict(list)
    counts: dict[str, int] = defaultdict(int)
    frame_sums = []
    for calls in recorded:
        total = 0.0
        for name, method, args in calls:
            t0 = perf_counter()
            method(*args)
            dt = perf_counter() - t0 - overhead
            times[name].append(dt)
            counts[name] += 1
            total += dt
        frame_sums.append(total)
    if not np.array_equal(np.array(tinygl.framebuffer(gl), dtype=np.uint16), expected):
        raise AssertionError(f"{case}: the replayed frame is not the harness's")
    per_call = {name: {"median_us": round(statistics.median(v) * 1e6, 3), "min_us": round(min(v) * 1e6, 3),
                       "per_frame": counts[name] / frames} for name, v in times.items()}
    return {"case": case, "frames": frames, "calls": per_call,
            "frame_median_us": round(statistics.median(frame_sums) * 1e6, 1),
            "frame_min_us": round(min(frame_sums) * 1e6, 1), "timer_overhead_us": round(overhead * 1e6, 3),
            "loadavg_1min": round(os.getloadavg()[0], 2)}


def _child(tree: Path, case: str, frames: int) -> dict:
    """measure() run by this script in a new process, over the tinygl of ``tree``."""
    python = tree / ".venv" / "bin" / "python"
    script = tree / "bench" / "api_calls.py"
    if not script.exists():   # a checkout without this script: this file, pointed at that tree
        script = Path(__file__).resolve()
    env = {**os.environ, "TINYGL_API_CALLS_TREE": str(tree)}
    out = subprocess.run([str(python if python.exists() else sys.executable), str(script), "--measure", case,
                          "--frames", str(frames)], env=env, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def _lines(result: dict, tree: str) -> list[dict]:
    """One line per call (frame order of first use kept by dict order) and one for the frame."""
    lines = [{"case": result["case"], "tree": tree, "call": name, **figures}
             for name, figures in result["calls"].items()]
    lines.append({"case": result["case"], "tree": tree, "call": "FRAME", "median_us": result["frame_median_us"],
                  "min_us": result["frame_min_us"], "timer_overhead_us": result["timer_overhead_us"],
                  "loadavg_1min": result["loadavg_1min"]})
    return lines


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=200, help="replayed frames per case")
    parser.add_argument("--case", action="append", choices=CASES, help="run only this case (repeatable)")
    parser.add_argument("--against", type=Path, help="another checkout to measure alternately, for ratios")
    parser.add_argument("--rounds", type=int, default=2, help="alternating child runs per tree with --against")
    parser.add_argument("--measure", help=argparse.SUPPRESS)   # a child's one case
    args = parser.parse_args(argv)
    if args.measure:
        print(json.dumps(measure(args.measure, args.frames)))
        return
    for case in args.case or CASES:
        if args.against is None:
            for line in _lines(measure(case, args.frames), str(_REPO)):
                print(json.dumps(line), flush=True)
            continue
        runs: dict[str, list[dict]] = {"this": [], "against": []}
        for _ in range(args.rounds):
            runs["against"].append(_child(args.against.resolve(), case, args.frames))
            runs["this"].append(_child(_REPO, case, args.frames))
        best = {k: min(v, key=lambda r: r["frame_median_us"]) for k, v in runs.items()}
        names = list(dict.fromkeys([*best["against"]["calls"], *best["this"]["calls"]]))
        for name in names:
            this, that = best["this"]["calls"].get(name), best["against"]["calls"].get(name)
            print(json.dumps({"case": case, "call": name, "this": this, "against": that,
                              "ratio": round(this["median_us"] / that["median_us"], 3) if this and that and
                              that["median_us"] > 0 else None}), flush=True)
        print(json.dumps({"case": case, "call": "FRAME",
                          "this_median_us": [r["frame_median_us"] for r in runs["this"]],
                          "against_median_us": [r["frame_median_us"] for r in runs["against"]],
                          "this_min_us": [r["frame_min_us"] for r in runs["this"]],
                          "against_min_us": [r["frame_min_us"] for r in runs["against"]],
                          "ratio_best_medians": round(best["this"]["frame_median_us"]
                                                      / best["against"]["frame_median_us"], 3),
                          "against": str(args.against), "loadavg_1min": round(os.getloadavg()[0], 2)}), flush=True)


if __name__ == "__main__":
    if os.environ.get("TINYGL_API_CALLS_TREE"):   # a child measuring another checkout's tinygl
        _REPO = Path(os.environ["TINYGL_API_CALLS_TREE"])
    main()
