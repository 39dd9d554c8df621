"""The compiled book fragment shaders alone: ns per fragment over rows of varyings, one JSON line per shader.

    python bench/fragment_shaders.py [--rows 4000] [--runs 1000]

Each shader runs through fused.shade_rows (the compiled per-row loop of the batch contract, the same shader code the
fused triangle loop inlines) over ``--rows`` fragments of the lit sphere's eye-space N, L, E (front-facing points of
phong_sphere4096's sphere at 30 degrees), ``--runs`` times; min and median ns per fragment, and the CRC-32 of the
colours (an A/B of a built-in must keep it). ``interpolated_color`` is the cheap shader of the Gouraud sphere: the
difference is what a Phong fragment costs beyond a Gouraud one in the shader itself. ``fragments_per_frame`` is
phong_sphere4096's first frame's lit pixels, to turn ns per fragment into ms per frame.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import zlib
from pathlib import Path
from typing import Any
from time import perf_counter

import numpy as np

_REPO = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(_REPO), str(_REPO / "tests")]  # run from a checkout: the repo's tinygl and tests/reference

from reference import scenes as S  # noqa: E402

from tinygl.gl.program import PER_VERTEX_WIDTHS, glsl_type  # noqa: E402
from tinygl.pipeline import fused  # noqa: E402
from tinygl.shaders import book_compiled as BC  # noqa: E402

ANGLE = 30.0


def sphere_varyings(rows: int) -> np.ndarray:
    """(rows, 9) N, L, E in eye space of random front-facing points of the unit sphere, as _phong_vs makes them."""
    rng = np.random.default_rng(1)
    p = rng.normal(size=(4 * rows, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    mv = S.translation(0, 0, -3.0) @ S.rotation((0.3, 1.0, 0.2), ANGLE)
    eye = p @ mv[:3, :3].T + mv[:3, 3]
    n = p @ np.linalg.inv(mv[:3, :3])          # normalMatrix = inverse(mv)^T
    front = n[:, 2] > 0
    n, eye = n[front][:rows], eye[front][:rows]
    return np.ascontiguousarray(np.concatenate([n, np.array([1.0, 1.0, 2.0]) - eye, -eye], axis=1))


def time_shader(fs: Any, values: np.ndarray, uniforms: dict, runs: int) -> dict:
    """min / median ns per fragment of ``fs`` over the rows ``values`` (after one warm-up call), colours' CRC."""
    layout = [(n, PER_VERTEX_WIDTHS[t]) for n, t in fs.varyings.items()]
    types = {n: glsl_type(t) for n, t in fs.uniforms.items()}
    module = fused.kernel_module(None, fs, layout, types)
    uarr = fused.kernel_uniforms(fused.pack_uniforms(fused.uniform_layout(types), uniforms))
    m = values.shape[0]
    colors, discard = np.empty((m, 4)), np.empty(m, np.bool_)
    args = (values, np.zeros((m, 4)), np.ones(m, np.bool_), np.zeros((m, 2)), uarr, colors, discard)
    module.shade_rows(*args)
    samples = []
    for _ in range(runs):
        t = perf_counter()
        module.shade_rows(*args)
        samples.append(perf_counter() - t)
    return {"ns_min": round(min(samples) / m * 1e9, 2), "ns_median": round(statistics.median(samples) / m * 1e9, 2),
            "colors_crc32": zlib.crc32(colors.tobytes())}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=4000)
    parser.add_argument("--runs", type=int, default=1000)
    args = parser.parse_args()
    scene = S.sphere_scene("phong_sphere4096", 240, 240, 5, ANGLE, S.PHONG, cull=True)
    lit = int(np.count_nonzero(S.TinyglRenderer().render(scene)))
    uniforms = S.lit_uniforms(S.translation(0, 0, -3.0) @ S.rotation((0.3, 1.0, 0.2), ANGLE),
                              S.perspective(45.0, 1.0, 1.0, 10.0))
    nle = sphere_varyings(args.rows)
    colours = np.random.default_rng(2).random((nle.shape[0], 4))
    for name, fs, values in (("phong_per_fragment", BC._phong_fs, nle), ("toon", BC._toon_fs, nle),
                             ("interpolated_color", BC._interpolated_color, colours)):
        print(json.dumps({"shader": name, "rows": values.shape[0], **time_shader(fs, values, uniforms, args.runs),
                          "fragments_per_frame": lit, "loadavg_1min": round(os.getloadavg()[0], 2)}), flush=True)


if __name__ == "__main__":
    main()
