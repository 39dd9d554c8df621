"""Triangle interpolation: perspective-correct weights, screen-linear depth, 16-bit quantization, polygon offset,
early depth rejection, and bit-identical results with NUMBA_DISABLE_JIT=1."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tinygl.core import enums as E
from tinygl.gl.framebuffer import Framebuffer, frame_crc32
from tinygl.pipeline.ops import write_fragments
from tinygl.pipeline.raster import rasterize_lines, rasterize_points, rasterize_triangles
from tinygl.core.state import RenderState

W = H = 32
ST = RenderState(viewport=(0, 0, W, H))


def screen_weights(verts_xy: np.ndarray, px: np.ndarray) -> np.ndarray:
    """Screen-space barycentrics of points px (M, 2) by solving [x; y; 1] systems (numpy, independent)."""
    A = np.vstack([verts_xy.T, np.ones(3)])
    rhs = np.vstack([px.T, np.ones(px.shape[0])])
    return np.linalg.solve(A, rhs).T


def test_perspective_correct_weights_and_one_over_w():
    # Vertices on the 1/256 grid so snapping does not move them.
    xy = np.array([[1.0, 2.0], [29.0, 5.0], [7.0, 30.0]])
    iw = np.array([1.0, 0.25, 0.5])
    win = np.concatenate([xy, [[0.1], [0.9], [0.5]]], 1)[None]
    f = rasterize_triangles(win, iw[None], ST, W, H)
    assert len(f) > 200
    lam = screen_weights(xy, np.stack([f.x + 0.5, f.y + 0.5], 1))
    p = lam * iw
    np.testing.assert_allclose(f.bary, p / p.sum(1, keepdims=True), rtol=0, atol=1e-12)
    np.testing.assert_allclose(f.frag_w, p.sum(1), rtol=1e-12)
    z = lam @ np.array([0.1, 0.9, 0.5])  # window z is linear in screen space
    np.testing.assert_allclose(f.frag_z, z, atol=1e-12)
    np.testing.assert_array_equal(f.depth, np.floor(z * 65535 + 0.5).astype(np.uint16))


def test_weights_follow_the_callers_vertex_order_for_both_windings():
    xy = np.array([[2.0, 2.0], [20.0, 3.0], [4.0, 25.0]])
    iw = np.array([1.0, 2.0, 4.0])
    for order in ([0, 1, 2], [0, 2, 1], [2, 1, 0]):
        win = np.concatenate([xy[order], np.zeros((3, 1))], 1)[None]
        f = rasterize_triangles(win, iw[order][None], ST, W, H)
        lam = screen_weights(xy[order], np.stack([f.x + 0.5, f.y + 0.5], 1))
        p = lam * iw[order]
        np.testing.assert_allclose(f.bary, p / p.sum(1, keepdims=True), atol=1e-12)


def test_depth_quantization_and_clamping():
    def depth_of(z):
        win = np.array([[[0, 0, z], [32, 0, z], [0, 32, z]]], np.float64)
        return rasterize_triangles(win, np.ones((1, 3)), ST, W, H).depth

    assert (depth_of(0.5) == 32768).all()  # 0.5 * 65535 = 32767.5 rounds up
    assert (depth_of(0.0) == 0).all()
    assert (depth_of(1.0) == 65535).all()
    assert (depth_of(1.5) == 65535).all()  # clamped to [0, 1]
    assert (depth_of(-0.5) == 0).all()
    assert (depth_of(1.0 / 65535 * 7) == 7).all()


def _offset_state(factor, units, on=True):
    return RenderState(viewport=(0, 0, W, H), polygon_offset_fill=on, polygon_offset_factor=factor,
                       polygon_offset_units=units)


def test_polygon_offset_units_add_whole_depth_steps():
    win = np.array([[[0, 0, 0.25], [32, 0, 0.25], [0, 32, 0.25]]], np.float64)
    base = rasterize_triangles(win, np.ones((1, 3)), _offset_state(0, 0, on=False), W, H).depth.astype(int)
    assert (base == 16384).all()
    for units in (3.0, -5.0):
        off = rasterize_triangles(win, np.ones((1, 3)), _offset_state(0.0, units), W, H).depth.astype(int)
        np.testing.assert_array_equal(off, base + int(units))
    # Disabled: factor and units are ignored.
    same = rasterize_triangles(win, np.ones((1, 3)), _offset_state(4.0, 9.0, on=False), W, H).depth
    np.testing.assert_array_equal(same, base)


def test_polygon_offset_factor_uses_max_slope():
    # z = x / 64 across the triangle: dz/dx = 1/64 per pixel, dz/dy = 0, so m = 1/64.
    win = np.array([[[0, 0, 0.0], [32, 0, 0.5], [0, 32, 0.0]]], np.float64)
    f = rasterize_triangles(win, np.ones((1, 3)), _offset_state(2.0, 3.0), W, H)
    z = (f.x + 0.5) / 64 + 2.0 / 64 + 3.0 / 65535
    np.testing.assert_array_equal(f.depth, np.floor(np.clip(z, 0, 1) * 65535 + 0.5).astype(np.uint16))
    # Same slope along y (swap the roles of x and y): m is the max of |dz/dx|, |dz/dy|.
    win_y = np.array([[[0, 0, 0.0], [32, 0, 0.0], [0, 32, 0.5]]], np.float64)
    g = rasterize_triangles(win_y, np.ones((1, 3)), _offset_state(-2.0, 0.0), W, H)
    zy = (g.y + 0.5) / 64 - 2.0 / 64
    np.testing.assert_array_equal(g.depth, np.floor(np.clip(zy, 0, 1) * 65535 + 0.5).astype(np.uint16))


def _scene(seed=5, n=60):
    """Random overlapping triangles with random depths (a small scene for ordering/early-depth tests)."""
    rng = np.random.default_rng(seed)
    centres = rng.uniform(0, W, (n, 1, 2))
    xy = centres + rng.uniform(-8, 8, (n, 3, 2))
    z = rng.uniform(0, 1, (n, 3, 1))
    return np.concatenate([xy, z], 2), rng.uniform(0.2, 2.0, (n, 3)), rng.uniform(0, 1, (n, 4))


@pytest.mark.parametrize("func", [E.LESS, E.LEQUAL, E.GREATER, E.GEQUAL, E.EQUAL, E.NEVER, E.ALWAYS, E.NOTEQUAL])
@pytest.mark.parametrize("depth_mask", [True, False])
def test_early_depth_changes_no_pixel(func, depth_mask):
    """The rasterizer's early depth test (against fb.depth, and with the no-discard hint on a private copy of it)
    drops only fragments write_fragments would drop: every mode gives the same framebuffer."""
    win, iw, rgb = _scene()
    results = {}
    for mode, hint in (("off", False), ("reject", False), ("simulate", True)):
        fb = Framebuffer(W, H)
        fb.depth[:] = np.random.default_rng(1).integers(0, 65536, (H, W), dtype=np.uint16)
        st = RenderState(viewport=(0, 0, W, H), depth_test=True, depth_func=func, depth_mask=depth_mask,
                         dither=False, fragment_never_discards=hint)
        count = 0
        for half in (win[:30], win[30:]):  # two draws, so the second sees the first's depth writes
            before = fb.depth.copy()
            f = rasterize_triangles(half, np.ones(half.shape[:2]), st, W, H, None if mode == "off" else fb.depth)
            np.testing.assert_array_equal(fb.depth, before)  # the rasterizer never writes fb.depth itself
            write_fragments(fb, f, rgb[f.prim], None, st)
            count += len(f)
        results[mode] = (fb.color.copy(), fb.depth.copy(), count)
    for mode in ("reject", "simulate"):
        np.testing.assert_array_equal(results[mode][0], results["off"][0])
        np.testing.assert_array_equal(results[mode][1], results["off"][1])
    # Rejecting against the pre-draw buffer stays exact when the shader discards (here by window position).
    discarded = []
    for early in (None, "fb"):
        fb = Framebuffer(W, H)
        st = RenderState(viewport=(0, 0, W, H), depth_test=True, depth_func=func, depth_mask=depth_mask)
        for half in (win[:30], win[30:]):
            f = rasterize_triangles(half, np.ones(half.shape[:2]), st, W, H, fb.depth if early else None)
            write_fragments(fb, f, rgb[f.prim], (f.x + 2 * f.y) % 3 != 0, st)
        discarded.append((fb.color.copy(), fb.depth.copy()))
    np.testing.assert_array_equal(discarded[0][0], discarded[1][0])
    np.testing.assert_array_equal(discarded[0][1], discarded[1][1])
    if func == E.LESS:  # fragments were dropped; simulation also drops those hidden by this draw's own writes
        assert results["reject"][2] < results["off"][2]
        assert (results["simulate"][2] < results["reject"][2]) == depth_mask


@pytest.mark.parametrize("kind", ["lines", "points"])
def test_early_depth_simulation_for_lines_and_points(kind):
    win, iw, rgb = _scene(seed=8, n=80)
    outs = []
    for early, hint in ((False, False), (True, True)):
        fb = Framebuffer(W, H)
        st = RenderState(viewport=(0, 0, W, H), depth_test=True, depth_func=E.LEQUAL, fragment_never_discards=hint)
        dep = fb.depth if early else None
        if kind == "lines":
            f = rasterize_lines(win[:, :2], iw[:, :2], st, W, H, dep)
        else:
            f = rasterize_points(win[:, 0], iw[:, 0], np.full(80, 6.0), st, W, H, dep)
        write_fragments(fb, f, rgb[f.prim], None, st)
        outs.append((fb.color.copy(), fb.depth.copy(), len(f)))
    np.testing.assert_array_equal(outs[0][0], outs[1][0])
    np.testing.assert_array_equal(outs[0][1], outs[1][1])
    assert outs[1][2] < outs[0][2]


_DETERMINISM_SCRIPT = r"""
import numpy as np
from tinygl.core import enums as E
from tinygl.gl.framebuffer import Framebuffer, frame_crc32
from tinygl.pipeline.ops import clear, write_fragments
from tinygl.pipeline.raster import rasterize_lines, rasterize_points, rasterize_triangles
from tinygl.core.state import RenderState

rng = np.random.default_rng(11)
W = H = 24
fb = Framebuffer(W, H)
st = RenderState(viewport=(0, 0, W, H), depth_test=True, blend=True, blend_src_rgb=E.SRC_ALPHA,
                 blend_dst_rgb=E.ONE_MINUS_SRC_ALPHA, dither=True, polygon_offset_fill=True,
                 polygon_offset_factor=1.5, polygon_offset_units=2.0)
clear(fb, st, (0.3, 0.2, 0.7, 1.0), 1.0)
win = np.concatenate([rng.uniform(-4, 28, (12, 3, 2)), rng.uniform(0, 1, (12, 3, 1))], 2)
iw = rng.uniform(0.3, 3.0, (12, 3))
f = rasterize_triangles(win, iw, st, W, H, fb.depth)
write_fragments(fb, f, (f.bary @ rng.uniform(0, 1, (3, 4))) * f.frag_w[:, None] % 1.0, f.x % 5 != 0, st)
hint = RenderState(**{**vars(st), "fragment_never_discards": True})
g = rasterize_lines(win[:, :2], iw[:, :2], hint, W, H, fb.depth)
write_fragments(fb, g, np.tile([0.9, 0.1, 0.4, 0.6], (len(g), 1)), None, hint)
p = rasterize_points(win[:, 0], iw[:, 0], np.linspace(1, 7, 12), st, W, H)
write_fragments(fb, p, np.concatenate([p.point_coord, p.point_coord], 1), None, st)
parts = [f.bary, f.frag_z, f.frag_w, f.depth, g.bary, p.point_coord, fb.color, fb.depth]
import zlib
print(frame_crc32(fb.color), zlib.crc32(b"".join(np.ascontiguousarray(a).tobytes() for a in parts)))
"""


def test_identical_bytes_with_numba_jit_disabled():
    root = Path(__file__).resolve().parent.parent
    outs = []
    for disable in ("0", "1"):
        env = dict(os.environ, NUMBA_DISABLE_JIT=disable)
        r = subprocess.run([sys.executable, "-c", _DETERMINISM_SCRIPT], capture_output=True, text=True, env=env,
                           cwd=root, timeout=300)
        assert r.returncode == 0, r.stderr
        outs.append(r.stdout.strip())
    assert outs[0] == outs[1]
    assert outs[0].split()[0] != str(frame_crc32(Framebuffer(24, 24).color))  # the scene drew something
