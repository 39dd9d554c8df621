"""Rasterizer benchmark: ms per frame through tinygl vs the same scene through Mesa's llvmpipe, one JSON line per case.

    python bench/raster.py [--frames 30] [--case sphere4096_lit]

Both sides draw the scenes of tests/reference/scenes.py at 240x240, rotating a little every frame:
tinygl through its WebGL-style API into its RGB565 framebuffer; llvmpipe (moderngl, headless EGL)
into an RGBA8 + DEPTH16 framebuffer, including glReadPixels and the numpy RGB565 conversion, so
both end with the same panel-ready frame. Each side is warmed up first (numba compiles, llvmpipe
JIT-compiles its shaders), then the median of the timed frames is reported. ``stages`` is the
median ms per pipeline stage from tinygl.pipeline.draw.stage_times; "api" is the rest of the
frame (state, buffer upload, clear, uniforms).
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
from collections.abc import Callable
from pathlib import Path
from time import perf_counter

_REPO = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(_REPO), str(_REPO / "tests")]  # run from a checkout: the repo's tinygl and tests/reference

from reference import llvmpipe
from reference import scenes as S

from tinygl.pipeline import draw as pipeline_draw

import texture_cases  # noqa: E402 - beside this file

SIZE = 240
WARMUP = 3

# case -> (scene for a rotation angle in degrees, triangles per frame)
CASES: dict[str, tuple[Callable[[float], S.Scene], int]] = {
    # tetrahedron subdivided 5 times: 4 * 4**5 = 4096 triangles, per-vertex Blinn-Phong (book.py's Gouraud)
    "sphere4096_lit": (lambda a: S.sphere_scene("sphere4096_lit", SIZE, SIZE, 5, a), 4096),
    # 4**4 tetrahedra x 4 faces = 1024 triangles in the book's four colours
    "gasket4_l5": (lambda a: S.gasket_scene("gasket4_l5", SIZE, SIZE, 4, a), 1024),
    "cube_fullscreen": (lambda a: S.cube_scene("cube_fullscreen", SIZE, SIZE, a), 12),
    # a full-panel perspective floor, 256x256 texture with mipmaps, LINEAR_MIPMAP_LINEAR
    "textured_quad_trilinear": (lambda a: texture_cases.textured_quad_scene(SIZE, a), 2),
}
# cases with their own two-renderer timing loop (bench/texture_cases.py)
OWN_LOOP_CASES = {"render_to_texture": texture_cases.run_render_to_texture}


def _median_ms(samples: list[float]) -> float:
    return round(statistics.median(samples) * 1000.0, 3)


def run_case(name: str, frames: int, ref: llvmpipe.Llvmpipe | None) -> dict:
    """Time ``frames`` frames of one case on both renderers; the JSON-ready result."""
    make, triangles = CASES[name]
    scenes = [make(3.0 * i) for i in range(frames + WARMUP)]
    tiny = S.TinyglRenderer()
    tiny_times, ref_times, stage_samples = [], [], []
    for i, scene in enumerate(scenes):  # frames alternate between the renderers, so load changes hit both
        pipeline_draw.stage_times = {}
        start = perf_counter()
        tiny.render(scene)
        elapsed = perf_counter() - start
        stages = pipeline_draw.stage_times
        pipeline_draw.stage_times = None
        if ref is not None:
            ref_start = perf_counter()
            ref.render(scene)
            ref_elapsed = perf_counter() - ref_start
        if i >= WARMUP:
            tiny_times.append(elapsed)
            stage_samples.append({**stages, "api": elapsed - sum(stages.values())})
            if ref is not None:
                ref_times.append(ref_elapsed)
    stages = {k: _median_ms([s.get(k, 0.0) for s in stage_samples]) for k in stage_samples[0]}
    tiny_ms = _median_ms(tiny_times)
    ref_ms = _median_ms(ref_times) if ref_times else None
    return {"case": name, "tinygl_ms": tiny_ms, "llvmpipe_ms": ref_ms,
            "ratio": round(tiny_ms / ref_ms, 3) if ref_ms else None,
            # fastest frames: what each renderer does undisturbed when the machine is busy
            "tinygl_min_ms": round(min(tiny_times) * 1000.0, 3),
            "llvmpipe_min_ms": round(min(ref_times) * 1000.0, 3) if ref_times else None,
            "stages": stages, "frames": frames, "triangles": triangles, "size": [SIZE, SIZE],
            "llvmpipe_threads": os.environ.get("LP_NUM_THREADS", f"default ({os.cpu_count()} cores)"),
            "loadavg_1min": round(os.getloadavg()[0], 2)}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=30, help="timed frames per case (after warm-up)")
    parser.add_argument("--case", action="append", choices=[*CASES, *OWN_LOOP_CASES],
                        help="run only this case (repeatable)")
    parser.add_argument("--llvmpipe-threads", type=int, default=None,
                        help="LP_NUM_THREADS for llvmpipe (default: Mesa's, one per core); 0 = rasterize in the caller")
    args = parser.parse_args(argv)
    if args.llvmpipe_threads is not None:
        os.environ["LP_NUM_THREADS"] = str(args.llvmpipe_threads)  # read when the context is created
    reason = llvmpipe.unavailable_reason()
    if reason is not None:
        print(f"# no llvmpipe reference ({reason}); reporting tinygl only", file=sys.stderr)
    ref = None if reason is not None else llvmpipe.reference()
    for name in args.case or [*CASES, *OWN_LOOP_CASES]:
        if name in OWN_LOOP_CASES:
            result = OWN_LOOP_CASES[name](SIZE, max(args.frames, 1), WARMUP, ref)
        else:
            result = run_case(name, max(args.frames, 1), ref)
        print(json.dumps(result), flush=True)


if __name__ == "__main__":
    main()
