"""The compiled vertex stage (one loop: shader, validity, float32 rounding, projection) against the batch path's
separate steps, and the clip stage's all-inside fast path."""
from __future__ import annotations

import numpy as np
import pytest

from tinygl.gl.program import Program
from tinygl.pipeline import clip as C
from tinygl.pipeline import fused
from tinygl.pipeline.vertex import MAX_CLIP_COORD, VertexCache, primitive_rows, run_vertex_stage
from tinygl.shaders.compiled import compiled_fragment_shader, compiled_vertex_shader
from tinygl.shaders.scalar import mul

F32_MAX = float(np.finfo(np.float32).max)


@compiled_vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4"}, uniforms={"mvp": "mat4"},
                        varyings={"fColor": "vec4"})
def _transform_vs(a, u):
    return mul(u.mvp, a.vPosition), (a.vColor,)


@compiled_fragment_shader(varyings={"fColor": "vec4"})
def _color_fs(v, u, b):
    return v.fColor


def _program() -> Program:
    return Program(_transform_vs, _color_fs)


def _awkward_positions(rng: np.random.Generator, n: int) -> np.ndarray:
    """Inside, outside, behind the eye, w = 0, NaN, inf, beyond float32 and just past its rounding edge."""
    pos = np.column_stack([rng.uniform(-3, 3, (n, 3)), rng.uniform(-0.5, 2.5, n)])
    pos[::7] *= 1e-3
    pos[1, 3] = 0.0
    pos[2, 0] = np.nan
    pos[3, 1] = np.inf
    pos[4, 2] = 4e38                         # beyond float32: invalid
    pos[5, 0] = F32_MAX * (1 + 2 ** -30)     # > float32's max, rounds to it: invalid all the same
    pos[6] = [1e30, -1e30, 0.0, 1e30]
    return pos


@pytest.mark.parametrize("viewport,depth", [((0, 0, 240, 240), (0.0, 1.0)), ((3, -2, 50, 40), (0.9, 0.1)),
                                            ((-9000, 0, 20000, 64), (0.0, 1.0))])   # past the guard band
def test_compiled_stage_equals_shading_rounding_and_projecting_apart(viewport, depth):
    """One loop gives bit for bit what the batch path computes in steps: the shader's positions (the batch
    contract's run_vertices), the validity test, numpy's float32 rounding and clip.project."""
    rng = np.random.default_rng(5)
    n = 300
    attributes = {"vPosition": _awkward_positions(rng, n), "vColor": rng.uniform(0, 1, (n, 4))}
    mvp = np.eye(4)       # the awkward positions reach the rounding as they are
    mvp[0, 1] = mvp[2, 0] = 0.25
    program = _program()
    module = fused.program_module(program)
    uarr = fused.pack_uniforms(fused.uniform_layout(program.uniform_types), {"mvp": mvp})
    vp = C.Viewport.from_state(viewport, depth)
    verts = run_vertex_stage(program, attributes, {}, n, VertexCache(), (module, uarr), vp)

    raw, table = fused.run_vertices(module, program.vertex, attributes, uarr, n, 4)
    with np.errstate(over="ignore", invalid="ignore"):
        valid = (np.abs(raw) <= MAX_CLIP_COORD).all(axis=1)
        rounded = raw.astype(np.float32).astype(np.float64)
    win, inv_w, inside = C.project(rounded, vp)
    assert np.array_equal(verts.valid, valid) and not valid[2:6].any() and valid.sum() > n // 2
    assert np.array_equal(verts.position, rounded, equal_nan=True)
    assert np.array_equal(verts.varyings, table)
    got = verts.projected
    assert np.array_equal(got.win, win) and np.array_equal(got.inv_w, inv_w) and np.array_equal(got.inside, inside)
    assert got.all_inside is False and inside.any()


def test_compiled_stage_needs_the_viewport():
    program = _program()
    module = fused.program_module(program)
    with pytest.raises(TypeError, match="viewport"):
        run_vertex_stage(program, {"vPosition": np.zeros((3, 4)), "vColor": np.zeros((3, 4))}, {}, 3, VertexCache(),
                         (module, np.zeros(16)))


def test_all_inside_passes_the_primitives_through_untouched():
    """Every vertex inside: the same primitive array comes back, and the window data are project's."""
    rng = np.random.default_rng(2)
    pos = np.column_stack([rng.uniform(-0.5, 0.5, (30, 3)), np.ones(30)])
    tris = rng.integers(0, 30, (40, 3))
    vp = C.Viewport.from_state((0, 0, 64, 48), (0.0, 1.0))
    for kind, prims in (("triangles", tris), ("lines", tris[:, :2]), ("points", tris[:, :1])):
        geo = C.clip_and_project(kind, pos, pos.copy(), prims, vp)
        assert geo.prims is prims
        assert np.array_equal(geo.win, C.project(pos, vp)[0])


def test_one_vertex_outside_takes_the_clipping_path():
    pos = np.array([[0.0, 0.0, 0.0, 1.0], [0.5, 0.0, 0.0, 1.0], [0.0, 0.5, 0.0, 1.0], [3.0, 0.0, 0.0, 1.0]])
    vp = C.Viewport.from_state((0, 0, 64, 64), (0.0, 1.0))
    inner = C.clip_and_project("triangles", pos, np.zeros((4, 0)), np.array([[0, 1, 2]]), vp)
    cut = C.clip_and_project("triangles", pos, np.zeros((4, 0)), np.array([[0, 1, 3]]), vp)
    assert inner.prims.tolist() == [[0, 1, 2]]            # the outside vertex is unused: nothing is cut
    assert cut.prims.shape[0] >= 1 and cut.win.shape[0] > 4 and (cut.win[4:, 0] <= 64).all()


def test_primitive_rows_are_reused_only_for_frozen_primitives():
    row = np.array([0, 1, 0, 2, 1, 2])
    prims = np.arange(6).reshape(2, 3)
    cache = VertexCache()
    writable = primitive_rows(row, prims, cache)
    assert writable.tolist() == [[0, 1, 0], [2, 1, 2]]
    prims[0, 0] = 3
    assert primitive_rows(row, prims, cache).tolist() == [[2, 1, 0], [2, 1, 2]]
    frozen = np.arange(6)
    frozen.flags.writeable = False
    view = frozen.reshape(2, 3)                            # a read-only view of a frozen array qualifies
    first = primitive_rows(row, view, cache)
    assert primitive_rows(row, view, cache) is first and first.tolist() == [[0, 1, 0], [2, 1, 2]]
    assert primitive_rows(row, view, VertexCache()) is not first
