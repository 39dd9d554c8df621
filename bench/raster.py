"""Rasterizer benchmark: ms per frame through tinygl (compiled and batch shaders) vs Mesa's llvmpipe, one JSON line per case.

    python bench/raster.py [--frames 30] [--case sphere4096_lit] [--model]

Every case draws a scene of tests/reference/scenes.py, rotating a little every frame, three ways in turn:
tinygl with the shaders in the compiled form (tests/reference/compiled_scenes.py: the fused loop), tinygl
with the same shaders in the batch form, and llvmpipe (moderngl, headless EGL) into an RGBA8 + DEPTH16
framebuffer including glReadPixels and the numpy RGB565 conversion, so all end with the same panel-ready
frame. Each is warmed up first (numba compiles or loads its cache, llvmpipe JIT-compiles its shaders),
then the median of the timed frames is reported: wall clock (``*_ms``), and for tinygl also CPU time of
the process (``tinygl_cpu_ms``, steadier on a shared machine). ``ratio`` is compiled tinygl / llvmpipe,
``ratio_batch`` batch tinygl / llvmpipe. ``stages`` are the compiled run's median ms per pipeline stage
(DrawContext.stage_times); "api" is the rest of the frame (state, buffer upload, clear, uniforms). These frames go
through the conformance harness, which sets the scene's whole state before its clear and its draw and every uniform
each frame; ``tinygl_animated_*``, ``llvmpipe_animated_*`` and ``ratio_animated`` are the same frames (compiled form)
drawn as an animated program draws them (bench/animation.py: per frame the changed uniforms, clear, draw, the
panel-ready frame), interleaved with the others.

``--compile`` instead measures what a program's first frame costs to compile: in a new process with a temporary numba
cache, every case's first frame is drawn once (compiling the kernels every program shares), then the cache entries
of the programs (the generated modules and the shader functions) are deleted and each case's first frame is drawn
again in a new process: its CPU seconds, and the CPU seconds of each top-level numba compilation in it.

``--model`` instead sweeps the culled lit sphere (subdivision levels MODEL_LEVELS on the panel sizes
MODEL_SIZES, 16x16 to 480x320, at MODEL_DISTANCES from the eye), each point's frames drawn back to back as an
animated program draws them (bench/animation.py: uniforms, clear, draw, the panel-ready frame; no state calls),
and fits ms = fixed + per_triangle * triangles + per_fragment * fragments, the same + per_pixel * panel pixels, and
that + per_row * the rows the front triangles span (least squares of the relative residuals over the median of each point's
fastest fifth of frames) for tinygl (compiled Gouraud) and llvmpipe, with each coefficient's standard error and the
residuals: a large residual says the frame time is not that model.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from time import perf_counter, process_time

import numpy as np

_REPO = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(_REPO), str(_REPO / "tests")]  # run from a checkout: the repo's tinygl and tests/reference

from reference import compiled_scenes as C  # noqa: E402
from reference import llvmpipe  # noqa: E402
from reference import scenes as S  # noqa: E402

from tinygl.pipeline.draw import DrawContext  # noqa: E402

import animation as A  # noqa: E402 - beside this file
import texture_cases  # noqa: E402 - beside this file

SIZE = 240
WARMUP = 3

# case -> (scene in the batch form for a rotation angle in degrees, triangles per frame)
CASES: dict[str, tuple[Callable[[float], S.Scene], int]] = {
    # tetrahedron subdivided 5 times: 4 * 4**5 = 4096 triangles, back faces culled, per-vertex Blinn-Phong
    "sphere4096_lit": (lambda a: S.sphere_scene("sphere4096_lit", SIZE, SIZE, 5, a, cull=True), 4096),
    # the same sphere with per-fragment Blinn-Phong (Phong shading)
    "phong_sphere4096": (lambda a: S.sphere_scene("phong_sphere4096", SIZE, SIZE, 5, a, S.PHONG, cull=True), 4096),
    # 4**4 tetrahedra x 4 faces = 1024 triangles in the book's four colours
    "gasket4_l5": (lambda a: S.gasket_scene("gasket4_l5", SIZE, SIZE, 4, a), 1024),
    "cube_fullscreen": (lambda a: S.cube_scene("cube_fullscreen", SIZE, SIZE, a), 12),
    # a full-panel perspective floor, 256x256 texture with mipmaps, LINEAR_MIPMAP_LINEAR
    "textured_quad_trilinear": (lambda a: texture_cases.textured_quad_scene(SIZE, a), 2),
    # 12 triangles on a 16x16 panel: what a frame costs besides its pixels
    "tiny_cube": (lambda a: S.cube_scene("tiny_cube", 16, 16, a), 12),
}
# cases with their own two-renderer timing loop (bench/texture_cases.py)
OWN_LOOP_CASES = {"render_to_texture": texture_cases.run_render_to_texture}


def _median_ms(samples: list[float]) -> float:
    return round(statistics.median(samples) * 1000.0, 3)


def _timed(render: Callable[[], object]) -> tuple[float, float]:
    """(wall seconds, CPU seconds of this process) of one call."""
    wall, cpu = perf_counter(), process_time()
    render()
    return perf_counter() - wall, process_time() - cpu


def _check_animations(harness: S.TinyglRenderer, animated: A.TinyglAnimation, scene: S.Scene,
                      ref: llvmpipe.Llvmpipe | None, ref_animated: A.LlvmpipeAnimation | None,
                      ref_scene: S.Scene) -> np.ndarray:
    """The animations' last frames against the harness's frames of the same scenes (AssertionError if they differ: the
    timed frames would not be the scene's); tinygl's frame."""
    frame = animated.frame(len(animated.uniforms) - 1).copy()
    if not np.array_equal(frame, harness.render(scene)) or (
            ref_animated is not None and not np.array_equal(ref_animated.frame(len(ref_animated.uniforms) - 1),
                                                             ref.render(ref_scene))):
        raise AssertionError(f"{scene.name}: an animation's frame is not the scene's")
    return frame


def run_case(name: str, frames: int, ref: llvmpipe.Llvmpipe | None, threads: int = 1) -> dict:
    """Time ``frames`` frames of one case on the three renderers (four with ``threads`` > 1: the compiled form on
    that many band threads too); the JSON-ready result."""
    make, triangles = CASES[name]
    batch_scenes = [make(3.0 * i) for i in range(frames + WARMUP)]
    # a case without a compiled twin (none today) would time the batch form in both columns and say so
    twins = [C.compiled_twin(s) for s in batch_scenes]
    compiled_form = all(t is not None for t in twins)
    compiled_scenes = twins if compiled_form else batch_scenes
    compiled, batch = S.TinyglRenderer(), S.TinyglRenderer()
    banded = S.TinyglRenderer(threads=threads) if threads > 1 else None
    # the compiled form and llvmpipe as an animated program draws (bench/animation.py), beside the harness's frames
    animated = A.TinyglAnimation(S.TinyglRenderer(), compiled_scenes)
    ref_animated = A.LlvmpipeAnimation(ref, batch_scenes) if ref is not None else None
    first = batch_scenes[0]
    gl = compiled.context(first.width, first.height)
    times: dict[str, list[float]] = {k: [] for k in ("compiled", "compiled_cpu", "batch", "batch_cpu", "llvmpipe",
                                                     "banded", "animated", "llvmpipe_animated")}
    stage_samples = []
    for i in range(frames + WARMUP):  # frames alternate between the renderers, so load changes hit all three
        if gl.pipeline is None:  # kept across frames, as a program keeps its context (and the caches in it)
            gl.pipeline = DrawContext()
        gl.pipeline.stage_times = {}
        wall, cpu = _timed(lambda: compiled.render(compiled_scenes[i]))
        stages = gl.pipeline.stage_times
        b_wall, b_cpu = _timed(lambda: batch.render(batch_scenes[i]))
        r_wall = _timed(lambda: ref.render(batch_scenes[i]))[0] if ref is not None else None
        t_wall = _timed(lambda: banded.render(compiled_scenes[i]))[0] if banded is not None else None
        a_wall = _timed(lambda: animated.frame(i))[0]
        ra_wall = _timed(lambda: ref_animated.frame(i))[0] if ref_animated is not None else None
        if i >= WARMUP:
            times["animated"].append(a_wall)
            if ra_wall is not None:
                times["llvmpipe_animated"].append(ra_wall)
            times["compiled"].append(wall)
            times["compiled_cpu"].append(cpu)
            times["batch"].append(b_wall)
            times["batch_cpu"].append(b_cpu)
            stage_samples.append({**stages, "api": wall - sum(stages.values())})
            if r_wall is not None:
                times["llvmpipe"].append(r_wall)
            if t_wall is not None:
                times["banded"].append(t_wall)
    stages = {k: _median_ms([s.get(k, 0.0) for s in stage_samples]) for k in stage_samples[0]}
    tiny_ms, batch_ms = _median_ms(times["compiled"]), _median_ms(times["batch"])
    ref_ms = _median_ms(times["llvmpipe"]) if times["llvmpipe"] else None
    result = {"case": name, "compiled_form": compiled_form, "tinygl_ms": tiny_ms, "tinygl_batch_ms": batch_ms,
            "llvmpipe_ms": ref_ms,
            "ratio": round(tiny_ms / ref_ms, 3) if ref_ms else None,
            "ratio_batch": round(batch_ms / ref_ms, 3) if ref_ms else None,
            "tinygl_cpu_ms": _median_ms(times["compiled_cpu"]), "tinygl_batch_cpu_ms": _median_ms(times["batch_cpu"]),
            # fastest frames: what each renderer does undisturbed when the machine is busy
            "tinygl_min_ms": round(min(times["compiled"]) * 1000.0, 3),
            "tinygl_batch_min_ms": round(min(times["batch"]) * 1000.0, 3),
            "llvmpipe_min_ms": round(min(times["llvmpipe"]) * 1000.0, 3) if times["llvmpipe"] else None,
            "tinygl_animated_ms": _median_ms(times["animated"]),
            "tinygl_animated_min_ms": round(min(times["animated"]) * 1000.0, 3),
            "llvmpipe_animated_ms": _median_ms(times["llvmpipe_animated"]) if ref is not None else None,
            "llvmpipe_animated_min_ms": round(min(times["llvmpipe_animated"]) * 1000.0, 3) if ref is not None else None,
            "ratio_animated": (round(_median_ms(times["animated"]) / _median_ms(times["llvmpipe_animated"]), 3)
                               if ref is not None else None),
            "stages": stages, "frames": frames, "triangles": triangles, "size": [first.width, first.height],
            "tinygl_threads": 1,
            "llvmpipe_threads": os.environ.get("LP_NUM_THREADS", f"default ({os.cpu_count()} cores)"),
            "loadavg_1min": round(os.getloadavg()[0], 2)}
    _check_animations(compiled, animated, compiled_scenes[-1], ref, ref_animated, batch_scenes[-1])
    if ref_animated is not None:
        ref_animated.release()
    if banded is not None:   # the band threads' figures, beside the one-thread ones above
        banded_ms = _median_ms(times["banded"])
        result.update({"banded_threads": threads, "tinygl_banded_ms": banded_ms,
                       "tinygl_banded_min_ms": round(min(times["banded"]) * 1000.0, 3),
                       "ratio_banded": round(banded_ms / ref_ms, 3) if ref_ms else None})
    return result


# --model's sweep: the culled lit sphere at these subdivision levels on these panel sizes, its centre at these
# distances from the eye (it covers about 57 % and 13 % of a square panel: fragments and panel pixels vary apart, so
# a fit can tell their costs apart). The small panels pin the fixed cost (the intercept is not an extrapolation from
# 30,000 fragments and more).
MODEL_LEVELS = (2, 3, 4, 5, 6)
MODEL_SIZES = ((16, 16), (120, 120), (240, 240), (480, 320))
MODEL_DISTANCES = (3.0, 6.0)
MODEL_TERMS = {3: ("fixed_ms", "per_triangle_us", "per_fragment_us"),
               4: ("fixed_ms", "per_triangle_us", "per_fragment_us", "per_pixel_us"),
               5: ("fixed_ms", "per_triangle_us", "per_fragment_us", "per_pixel_us", "per_row_us")}


def _triangle_rows(scene: S.Scene) -> int:
    """The pixel rows the scene's front-facing triangles span (each one's rows whose centres lie in its window-space
    y range: the rasterizer sets up each such row, its edge crossings and run), counted from the vertices the draw
    projects (float64; no clipping: the sweep's sphere lies inside the panel)."""
    draw = scene.steps[1]
    pos = draw.attributes["vPosition"].astype(np.float64)
    mvp = np.asarray(draw.uniforms["projectionMatrix"]) @ np.asarray(draw.uniforms["modelViewMatrix"])
    clip = np.c_[pos, np.ones(len(pos))] @ mvp.T
    x = ((clip[:, 0] / clip[:, 3] + 1.0) * (scene.width / 2.0)).reshape(-1, 3)
    y = ((clip[:, 1] / clip[:, 3] + 1.0) * (scene.height / 2.0)).reshape(-1, 3)
    front = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0]) > 0.0   # CCW
    rows = np.ceil(y.max(axis=1) - 0.5) - np.ceil(y.min(axis=1) - 0.5)
    return int(np.maximum(rows[front], 0).sum())


def _least_squares(rows: list[tuple[int, int, int, int, float]], terms: int) -> dict:
    """ms = fixed + per_triangle * triangles + per_fragment * fragments (+ per_pixel * panel pixels with ``terms``
    4, + per_row * triangle rows with 5) over (triangles, fragments, pixels, triangle rows, ms) rows, each row
    weighted by 1 / ms (least squares of the relative residuals: a frame's noise grows with its length, and
    unweighted the 20 ms points would decide the intercept of the 0.2 ms ones): the coefficients with their standard
    errors, and the relative residuals (what the model does not explain)."""
    ms = np.array([m for *_, m in rows])
    design = np.array([[1.0, t, f, p, r][:terms] for t, f, p, r, _ in rows]) / ms[:, None]
    coef, *_ = np.linalg.lstsq(design, np.ones(len(rows)), rcond=None)
    residual = 1.0 - design @ coef   # (measured - modelled) / measured
    dof = max(len(rows) - terms, 1)
    stderr = np.sqrt(np.diag(float(residual @ residual) / dof * np.linalg.inv(design.T @ design)))
    fit = {}
    for name, c, e in zip(MODEL_TERMS[terms], coef, stderr):
        scale = 1.0 if name == "fixed_ms" else 1000.0   # ms per frame; us per triangle, fragment, pixel
        fit[name], fit[name.replace("_ms", "_stderr_ms").replace("_us", "_stderr_us")] = (
            round(float(c * scale), 5), round(float(e * scale), 5))
    fit["residual_rms_rel"] = round(float(np.sqrt(np.mean(residual ** 2))), 3)
    fit["residual_max_rel"] = round(float(np.max(np.abs(residual))), 3)
    fit["residuals_rel"] = [round(float(e), 3) for e in residual]
    return fit


def _fastest_median_ms(seconds: list[float]) -> float:
    """The median of the fastest fifth of the frames (at least 3), in ms: what the renderer does undisturbed, less
    noisy than the single fastest frame."""
    fastest = sorted(seconds)[:max(3, len(seconds) // 5)]
    return statistics.median(fastest) * 1000.0


def fit_model(frames: int, ref: llvmpipe.Llvmpipe | None) -> list[dict]:
    """Sweep the culled lit sphere (MODEL_LEVELS x MODEL_SIZES x MODEL_DISTANCES), each point's frames drawn as an
    animated program draws them (bench/animation.py), and fit ms per frame, triangle, fragment (and panel pixel)."""
    rows: dict[str, list[tuple[int, int, int, int, float]]] = {"tinygl": [], "llvmpipe": []}
    harness = S.TinyglRenderer()
    for width, height in MODEL_SIZES:
        for level in MODEL_LEVELS:
            for distance in MODEL_DISTANCES:
                scenes = [C.compiled_twin(S.sphere_scene("model", width, height, level, 3.0 * i, cull=True,
                                                         distance=distance)) for i in range(frames + WARMUP)]
                animations = {"tinygl": A.TinyglAnimation(harness, scenes)}
                if ref is not None:
                    animations["llvmpipe"] = A.LlvmpipeAnimation(ref, scenes)
                seconds: dict[str, list[float]] = {name: [] for name in animations}
                for name, animation in animations.items():
                    for i in range(WARMUP):
                        animation.frame(i)
                half = WARMUP + frames // 2
                for lo, hi in ((WARMUP, half), (half, WARMUP + frames)):   # blocks of frames back to back
                    for name, animation in animations.items():
                        for i in range(lo, hi):
                            seconds[name].append(_timed(lambda: animation.frame(i))[0])
                frame = _check_animations(harness, animations["tinygl"], scenes[-1], ref, animations.get("llvmpipe"),
                                          scenes[-1])
                if ref is not None:
                    animations["llvmpipe"].release()
                covered = int((frame != 0).sum())   # culled convex sphere: one fragment per pixel
                for name, samples in seconds.items():
                    rows[name].append((4 * 4 ** level, covered, width * height, _triangle_rows(scenes[-1]),
                                       _fastest_median_ms(samples)))
    lines = []
    for renderer, points in rows.items():
        if not points:
            continue
        line = {"model": renderer, "three_terms": _least_squares(points, 3), "four_terms": _least_squares(points, 4),
                "five_terms": _least_squares(points, 5),
                "sweep": [{"triangles": t, "fragments": f, "pixels": p, "rows": r, "ms": round(m, 3)}
                          for t, f, p, r, m in points],
                "frames_per_point": frames, "loadavg_1min": round(os.getloadavg()[0], 2)}
        lines.append(line)
    return lines


# cache entries of a program's own code: the generated modules and the modules defining the cases' shader functions
PROGRAM_CACHE_PREFIXES = ("tinygl_fused_", "book_compiled.", "compiled_scenes.", "compiled_textures.",
                          "texture_cases.", "textures.")


def first_frame(name: str) -> dict:
    """Draw one compiled-form frame of case ``name`` in this process: its CPU seconds and those of each top-level
    numba compilation in it (process CPU time, nested compilations included in their caller's)."""
    from numba.core import event
    depth, compiles = [0], {}

    class Compiles(event.Listener):
        def on_start(self, ev):
            depth[0] += 1
            if depth[0] == 1:
                compiles["_t0"] = process_time()

        def on_end(self, ev):
            depth[0] -= 1
            if depth[0] == 0:
                fn = getattr(getattr((ev.data or {}).get("dispatcher"), "py_func", None), "__qualname__", "?")
                compiles[fn] = compiles.get(fn, 0.0) + process_time() - compiles.pop("_t0")

    scene = C.compiled_twin(CASES[name][0](0.0))
    with event.install_listener("numba:compile", Compiles()):
        cpu = process_time()
        S.TinyglRenderer().render(scene)
        cpu = process_time() - cpu
    return {"compile_case": name, "first_frame_cpu_s": round(cpu, 2),
            "compiles_cpu_s": {k: round(v, 2) for k, v in sorted(compiles.items(), key=lambda kv: -kv[1])},
            "loadavg_1min": round(os.getloadavg()[0], 2)}


def compile_times(names: list[str]) -> list[dict]:
    """--compile: each case's first frame in a new process whose numba cache holds the shared kernels only."""
    results = []
    with tempfile.TemporaryDirectory(prefix="tinygl-compile-") as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        child = [sys.executable, __file__, "--first-frame"]
        subprocess.run([*child, *names], env=env, check=True, stdout=subprocess.DEVNULL)   # the shared kernels
        for name in names:
            for root, _, files in os.walk(cache):
                for f in files:
                    if f.startswith(PROGRAM_CACHE_PREFIXES):
                        os.remove(os.path.join(root, f))
            out = subprocess.run([*child, name], env=env, check=True, capture_output=True, text=True).stdout
            results.append(json.loads(out.strip().splitlines()[-1]))
    return results


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=30, help="timed frames per case (after warm-up)")
    parser.add_argument("--case", action="append", choices=[*CASES, *OWN_LOOP_CASES],
                        help="run only this case (repeatable)")
    parser.add_argument("--model", action="store_true", help="fit ms per frame / triangle / fragment from a sweep")
    parser.add_argument("--compile", action="store_true", help="CPU seconds of each case's program's first compile")
    parser.add_argument("--first-frame", nargs="+", metavar="CASE", help=argparse.SUPPRESS)   # --compile's child
    parser.add_argument("--threads", type=int, default=1,
                        help="also time the compiled form on this many band threads (create_context(threads=N))")
    parser.add_argument("--llvmpipe-threads", type=int, default=None,
                        help="LP_NUM_THREADS for llvmpipe (default: Mesa's, one per core); 0 = rasterize in the caller")
    args = parser.parse_args(argv)
    if args.first_frame:
        for name in args.first_frame:
            print(json.dumps(first_frame(name)), flush=True)
        return
    if args.compile:
        for line in compile_times(args.case or list(CASES)):
            print(json.dumps(line), flush=True)
        return
    if args.llvmpipe_threads is not None:
        os.environ["LP_NUM_THREADS"] = str(args.llvmpipe_threads)  # read when the context is created
    reason = llvmpipe.unavailable_reason()
    if reason is not None:
        print(f"# no llvmpipe reference ({reason}); reporting tinygl only", file=sys.stderr)
    ref = None if reason is not None else llvmpipe.reference()
    if args.model:
        for line in fit_model(max(args.frames, 1), ref):
            print(json.dumps(line), flush=True)
        return
    for name in args.case or [*CASES, *OWN_LOOP_CASES]:
        if name in OWN_LOOP_CASES:
            result = OWN_LOOP_CASES[name](SIZE, max(args.frames, 1), WARMUP, ref)
        else:
            result = run_case(name, max(args.frames, 1), ref, args.threads)
        print(json.dumps(result), flush=True)


if __name__ == "__main__":
    main()
