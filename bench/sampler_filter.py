"""The texture filter alone: ns per 2D lookup of tinygl.pipeline.sampler against its scalar form, in one process.

    python bench/sampler_filter.py [--repeats 41]

The lookups are textured_quad_trilinear's floor (bench/texture_cases.py): every covered pixel of the 240x240 panel,
its (s, t) from the ray through the pixel centre onto the floor, its LOD per 2x2 quad (sampler.quad_lods_2d), in
quad order, on the case's 256x256 random texture with its mip chain. Each filter setting times the sampler's array
form (``sample_2d_rows``, filter_2d inlined into a loop) and the same loop over the scalar form kept as the reference
of tests/test_sampler_bits.py, alternating, thread CPU time; one JSON line per setting (min and median ns per
lookup, their ratio, whether every output bit matched, the load average).
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

_REPO = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(_REPO), str(_REPO / "tests")]

from reference import scenes as SC  # noqa: E402
from reference.textures import mip_chain  # noqa: E402
from test_sampler_bits import reference_2d_rows  # noqa: E402

from tinygl.pipeline import sampler as S  # noqa: E402

SIZE = 240
TEXTURE = 256   # texture_cases' image: default_rng(5) bytes, alpha 255
SETTINGS = {   # name -> (min filter, mag filter, wrap)
    "trilinear_repeat": (S.LINEAR_MIPMAP_LINEAR, S.LINEAR, S.REPEAT),
    "trilinear_clamp": (S.LINEAR_MIPMAP_LINEAR, S.LINEAR, S.CLAMP_TO_EDGE),
    "trilinear_mirror": (S.LINEAR_MIPMAP_LINEAR, S.LINEAR, S.MIRRORED_REPEAT),
    "bilinear_mipmap_nearest": (S.LINEAR_MIPMAP_NEAREST, S.LINEAR, S.REPEAT),
    "bilinear_no_mipmaps": (S.LINEAR, S.LINEAR, S.REPEAT),
    "nearest_mipmap_linear": (S.NEAREST_MIPMAP_LINEAR, S.NEAREST, S.REPEAT),
    "nearest": (S.NEAREST, S.NEAREST, S.REPEAT),
}


def floor_lookups(size: int = SIZE) -> np.ndarray:
    """(s, t) of the floor under each pixel of every fully covered 2x2 quad (TL, TR, BL, BR), the first frame's
    view of texture_cases.textured_quad_scene (floor y = -1, x in [-8, 8] -> s in [0, 16], z in [-0.6, -30] ->
    t in [0, 30])."""
    mvp = SC.perspective(60.0, 1.0, 0.5, 40.0) @ SC.rotation((1.0, 0.0, 0.0), 30.0)
    inverse = np.linalg.inv(mvp)
    ys, xs = np.mgrid[0:size, 0:size]
    ndc_x, ndc_y = (xs + 0.5) / (size / 2) - 1.0, (ys + 0.5) / (size / 2) - 1.0
    ends = []
    for depth in (-1.0, 1.0):
        p = np.stack([ndc_x, ndc_y, np.full_like(ndc_x, depth), np.ones_like(ndc_x)], -1) @ inverse.T
        ends.append(p[..., :3] / p[..., 3:])
    near, far = ends
    k = (-1.0 - near[..., 1]) / (far[..., 1] - near[..., 1])
    hit = near + k[..., None] * (far - near)
    s, t = hit[..., 0] + 8.0, (-0.6 - hit[..., 2]) * 30.0 / 29.4
    inside = (k > 0) & (k < 1) & (s >= 0) & (s <= 16) & (t >= 0) & (t <= 30)
    quads = []
    for y in range(size - 1, 0, -2):          # TL, TR of the upper row, BL, BR of the lower (window y up)
        for x in range(0, size - 1, 2):
            pixels = [(y, x), (y, x + 1), (y - 1, x), (y - 1, x + 1)]
            if all(inside[p] for p in pixels):
                quads.extend((s[p], t[p]) for p in pixels)
    return np.array(quads, np.float64)


def _time(fn, *args) -> int:
    start = time.thread_time_ns()
    fn(*args)
    return time.thread_time_ns() - start


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=41, help="timed passes over the lookups per form")
    args = parser.parse_args(argv)
    coords = floor_lookups()
    image = np.random.default_rng(5).integers(0, 256, (TEXTURE, TEXTURE, 4)).astype(np.uint8)
    image[..., 3] = 255
    chain = list(mip_chain(image))
    n = len(coords)
    for name, (min_filter, mag_filter, wrap) in SETTINGS.items():
        texels, levels, params = S.pack([chain], S.KIND_2D, min_filter, mag_filter, wrap, wrap)
        lods = np.empty(n)
        S.quad_lods_2d(levels, coords, lods)
        new, old = np.empty((n, 4)), np.empty((n, 4))
        S.sample_2d_rows(texels, levels, params, coords, lods, new)     # compiled or loaded before timing
        reference_2d_rows(texels, levels, params, coords, lods, old)
        times: dict[str, list[int]] = {"sampler": [], "scalar_reference": []}
        for _ in range(args.repeats):
            times["sampler"].append(_time(S.sample_2d_rows, texels, levels, params, coords, lods, new))
            times["scalar_reference"].append(_time(reference_2d_rows, texels, levels, params, coords, lods, old))
        ns = {k: (min(v) / n, statistics.median(v) / n) for k, v in times.items()}
        print(json.dumps({
            "case": f"filter_{name}", "lookups": n, "lod_median": round(float(np.median(lods)), 3),
            "sampler_ns": round(ns["sampler"][1], 1), "sampler_min_ns": round(ns["sampler"][0], 1),
            "reference_ns": round(ns["scalar_reference"][1], 1),
            "reference_min_ns": round(ns["scalar_reference"][0], 1),
            "ratio": round(ns["sampler"][1] / ns["scalar_reference"][1], 3),
            "ratio_min": round(ns["sampler"][0] / ns["scalar_reference"][0], 3),
            "bits_equal": bool((new.view(np.uint64) == old.view(np.uint64)).all()),
            "loadavg_1min": round(os.getloadavg()[0], 2)}))


if __name__ == "__main__":
    main()
