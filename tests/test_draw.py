"""draw() end to end on tiny scenes: pixels and shader inputs checked against hand-computed expectations."""
import os
import subprocess
import sys

import numpy as np
import pytest

from tinygl.core import enums as E
from tinygl.gl.framebuffer import Framebuffer
from tinygl.gl.program import Program, ShaderError, fragment_shader, vertex_shader
from tinygl.pipeline import draw as D
from tinygl.core.state import RenderState

RED = 0xF800


@vertex_shader(attributes={"vPosition": "vec4"}, varyings={"vClip": "vec4"})
def clip_vs(a, u):
    return a["vPosition"], {"vClip": a["vPosition"]}


def recording_fs(log):
    """A fragment shader that paints red and records what it was given."""
    @fragment_shader(varyings={"vClip": "vec4"})
    def fs(v, u, b):
        log.append((v["vClip"].copy(), b.FragCoord.copy(), b.FrontFacing.copy()))
        return np.tile([1.0, 0.0, 0.0, 1.0], (len(b.FragCoord), 1))
    return fs


def setup(n=8, **state):
    fb = Framebuffer(n, n)
    return fb, RenderState(viewport=(0, 0, n, n), dither=False, **state)


def ndc(win_xy, n=8):
    """Window pixel coordinates -> clip positions (w = 1) for an n x n viewport at the origin."""
    xy = np.asarray(win_xy, dtype=float) / (n / 2) - 1
    return np.column_stack([xy, np.zeros(len(xy)), np.ones(len(xy))])


def lit(fb):
    """Window (x, y) of every non-black pixel, bottom-left origin."""
    rows, cols = np.nonzero(fb.color)
    return sorted(zip(cols.tolist(), (fb.height - 1 - rows).tolist()))


def run(program, pos, mode=E.TRIANGLES, indices=None, fb_state=None, context=None, **uniforms):
    fb, state = fb_state or setup()
    pos = np.asarray(pos, dtype=float)
    idx = np.arange(len(pos)) if indices is None else np.asarray(indices)
    D.draw(program, {"vPosition": pos}, uniforms, mode, idx, state, fb, context=context)
    return fb


# The triangle (0,0), (7.875,0), (0,7.875) covers the pixel centres with x + y + 1 < 7.875: x + y <= 6.
# (Corners on the 1/256 snap grid, so the rasterizer's weights are exact for the unsnapped triangle too.)
CORNER = [(0, 0), (7.875, 0), (0, 7.875)]
CORNER_PIXELS = sorted((x, y) for x in range(8) for y in range(8) if x + y <= 6)


def test_triangle_pixels_and_colour():
    fb = run(Program(clip_vs, recording_fs([])), ndc(CORNER))
    assert lit(fb) == CORNER_PIXELS
    assert set(fb.color[fb.color != 0].tolist()) == {RED}


def test_varyings_are_perspective_correct_and_fragcoord_matches():
    """Varying = clip position, with a different w per vertex: interpolated v projects onto the pixel centre."""
    log = []
    pos = ndc(CORNER) * np.array([[1.0], [3.0], [0.5]])        # same window triangle, w = 1, 3, 0.5
    pos[:, 2] = [0.2, -0.6, 0.1]
    fb, state = setup(depth_range=(0.25, 0.75))
    run(Program(clip_vs, recording_fs(log)), pos, fb_state=(fb, state))
    v, coord, facing = (np.concatenate(p) for p in zip(*log))
    assert len(v) == len(CORNER_PIXELS)
    assert np.allclose(v[:, 0] / v[:, 3], coord[:, 0] / 4 - 1, atol=1e-12)
    assert np.allclose(v[:, 1] / v[:, 3], coord[:, 1] / 4 - 1, atol=1e-12)
    assert np.allclose(1 / v[:, 3], coord[:, 3], atol=1e-12)
    assert np.allclose(0.5 + 0.25 * (v[:, 2] / v[:, 3]), coord[:, 2], atol=1e-12)   # depth range (0.25, 0.75)
    assert sorted(zip((coord[:, 0] - 0.5).astype(int), (coord[:, 1] - 0.5).astype(int))) == CORNER_PIXELS
    assert facing.all()


def test_triangle_clipped_by_the_near_plane():
    """Orthographic (w = 1), z = -3.1 at one corner: the near plane keeps pixel centres with px + py >= 4 (hand math)."""
    log = []
    pos = np.array([[-1, -1, -3.1, 1], [0.99, -1, 0.9, 1], [-1, 0.99, 0.9, 1]])
    fb = run(Program(clip_vs, recording_fs(log)), pos)
    assert lit(fb) == sorted((x, y) for x in range(8) for y in range(8) if 4 <= x + y <= 6)
    v, coord, _ = (np.concatenate(p) for p in zip(*log))
    assert (v[:, 2] >= -1 - 1e-12).all() and (coord[:, 2] >= 0).all()
    assert np.allclose(coord[:, 2], 0.5 + 0.5 * v[:, 2], atol=1e-12)


def test_bad_vertex_drops_only_its_primitives():
    # Strip triangles: (0,1,2) = CORNER, (2,1,3) uses the bad vertex.
    for bad in (np.nan, np.inf, -np.inf):
        pos = np.vstack([ndc(CORNER), [[bad, 0.0, 0.0, 1.0]]])
        fb = run(Program(clip_vs, recording_fs([])), pos, E.TRIANGLE_STRIP)
        assert lit(fb) == CORNER_PIXELS


def test_huge_coordinates_clip_without_overflow():
    """A vertex at x = 1e30: the triangle's top edge runs from (-1, 1) to (1e30, -1), essentially y = 1."""
    pos = np.array([[-1.0, -1.0, 0.0, 1.0], [1e30, -1.0, 0.0, 1.0], [-1.0, 1.0, 0.0, 1.0]])
    fb = run(Program(clip_vs, recording_fs([])), pos)
    assert len(lit(fb)) == 64


def test_points_honour_gl_point_size_and_are_culled_by_centre():
    @vertex_shader(attributes={"vPosition": "vec4"}, varyings={"vClip": "vec4"})
    def sized(a, u):
        return a["vPosition"], {"vClip": a["vPosition"], "gl_PointSize": np.full(len(a["vPosition"]), 3.0)}

    fb = run(Program(sized, recording_fs([])), ndc([(4.5, 4.5)]), E.POINTS)
    assert lit(fb) == [(x, y) for x in (3, 4, 5) for y in (3, 4, 5)]
    fb = run(Program(clip_vs, recording_fs([])), ndc([(4.5, 4.5)]), E.POINTS)      # default size 1
    assert lit(fb) == [(4, 4)]
    fb = run(Program(sized, recording_fs([])), ndc([(8.3, 4.5)]), E.POINTS)        # centre outside: culled
    assert lit(fb) == []


def test_lines_interpolate_along_the_segment():
    log = []
    pos = ndc([(0.5, 2.5), (7.5, 2.5), (7.5, 6.5)])
    fb = run(Program(clip_vs, recording_fs(log)), pos, E.LINE_STRIP)
    v, coord, _ = (np.concatenate(p) for p in zip(*log))
    assert np.allclose(v[:, 0] / v[:, 3], coord[:, 0] / 4 - 1, atol=1e-12)
    assert np.allclose(v[:, 1] / v[:, 3], coord[:, 1] / 4 - 1, atol=1e-12)
    assert {(x, 2) for x in range(7)} <= set(lit(fb))


def test_empty_draws_do_not_run_the_vertex_shader():
    @vertex_shader(attributes={"vPosition": "vec4"}, varyings={"vClip": "vec4"})
    def boom(a, u):
        raise AssertionError("vertex shader ran")

    program = Program(boom, recording_fs([]))
    for mode, count in ((E.TRIANGLES, 2), (E.LINES, 1), (E.TRIANGLE_STRIP, 2), (E.POINTS, 0)):
        fb = run(program, ndc(CORNER)[:count], mode)
        assert lit(fb) == []
    with pytest.raises(ShaderError):
        run(program, ndc(CORNER))


def test_vertex_ids_out_of_range_are_a_clear_error():
    for bad in ([0, 1, 3], [0, -1, 2]):
        with pytest.raises(ValueError, match="vertex ids"):
            run(Program(clip_vs, recording_fs([])), ndc(CORNER), indices=bad)


def test_discard_and_front_facing():
    log = []

    @fragment_shader(varyings={"vClip": "vec4"}, discard=True)
    def half(v, u, b):
        log.append(b.FrontFacing.copy())
        return np.tile([1.0, 0.0, 0.0, 1.0], (len(b.FragCoord), 1)), b.FragCoord[:, 0] < 4

    cw = ndc([CORNER[0], CORNER[2], CORNER[1]])                 # clockwise: a back face
    fb = run(Program(clip_vs, half), cw)
    assert lit(fb) == [p for p in CORNER_PIXELS if p[0] >= 4]
    assert not np.concatenate(log).any()


def test_later_primitives_win_without_depth_test_and_depth_test_keeps_nearer():
    @vertex_shader(attributes={"vPosition": "vec4"}, varyings={"vColor": "vec4"})
    def vs(a, u):
        n = len(a["vPosition"])
        colors = np.repeat([[1.0, 0, 0, 1], [0, 0, 1.0, 1]], n // 2, axis=0)
        return a["vPosition"], {"vColor": colors}

    @fragment_shader(varyings={"vColor": "vec4"})
    def fs(v, u, b):
        return v["vColor"]

    pos = np.vstack([ndc(CORNER), ndc(CORNER)])
    pos[:3, 2], pos[3:, 2] = -0.5, 0.5                          # red nearer, blue drawn second
    fb = run(Program(vs, fs), pos)
    assert set(fb.color[fb.color != 0].tolist()) == {0x001F}
    fb = run(Program(vs, fs), pos, fb_state=setup(depth_test=True))
    assert set(fb.color[fb.color != 0].tolist()) == {RED}


def test_batches_give_the_same_frame(monkeypatch):
    """Shading in batches of 5 fragments (in order) writes the same pixels as one batch."""
    from tinygl.pipeline import fragment as F

    @vertex_shader(attributes={"vPosition": "vec4"}, varyings={"vColor": "vec4"})
    def vs(a, u):
        p = a["vPosition"]
        return p, {"vColor": np.column_stack([p[:, 0] * 0.5 + 0.5, p[:, 1] * 0.5 + 0.5, p[:, 2], np.ones(len(p))])}

    @fragment_shader(varyings={"vColor": "vec4"})
    def fs(v, u, b):
        return v["vColor"]

    pos = np.vstack([ndc(CORNER), ndc([(8, 8), (1, 7), (7, 1)])])
    pos[3:, 2] = 0.5
    whole = run(Program(vs, fs), pos)
    monkeypatch.setattr(F, "BATCH_FRAGMENTS", 5)
    batched = run(Program(vs, fs), pos)
    assert np.array_equal(whole.color, batched.color) and (whole.color != 0).sum() > 40


def test_repeated_vertices_are_shaded_once_with_the_same_frame(monkeypatch):
    from tinygl.pipeline import vertex as V
    calls = []

    @vertex_shader(attributes={"vPosition": "vec4"}, varyings={"vColor": "vec4"})
    def vs(a, u):
        calls.append(len(a["vPosition"]))
        p = a["vPosition"]
        return p, {"vColor": np.column_stack([np.abs(p[:, :3]), np.ones(len(p))])}

    @fragment_shader(varyings={"vColor": "vec4"})
    def fs(v, u, b):
        return v["vColor"]

    rng = np.random.default_rng(3)
    corners = np.column_stack([rng.uniform(-1.2, 1.2, (40, 2)), rng.uniform(-1, 1, 40), np.ones(40)])
    pos = corners[rng.integers(0, 40, 600)]                     # 200 triangles over 40 distinct vertices
    fb, state = setup(16, depth_test=True)
    run(Program(vs, fs), pos, fb_state=(fb, state))
    assert calls == [40]
    monkeypatch.setattr(V, "DEDUP_MIN_VERTICES", 10**9)         # shade every vertex
    ref, state = setup(16, depth_test=True)
    run(Program(vs, fs), pos, fb_state=(ref, state))
    assert calls == [40, 600]
    assert np.array_equal(fb.color, ref.color) and np.array_equal(fb.depth, ref.depth)


def test_redrawing_changed_vertices_in_place_is_not_stale(monkeypatch):
    """The vertex stage remembers the previous draw's repeats; changing the array in place must count."""
    from tinygl.pipeline import vertex as V

    rng = np.random.default_rng(5)
    corners = np.column_stack([rng.uniform(-1, 1, (30, 2)), np.zeros(30), np.ones(30)])
    pos = corners[rng.integers(0, 30, 300)]
    program = Program(clip_vs, recording_fs([]))
    first = run(program, pos, fb_state=setup(16))
    pos[0, :2] = (0.9, -0.9)                                   # one occurrence of a repeated vertex moves
    again = run(program, pos, fb_state=setup(16))
    monkeypatch.setattr(V, "DEDUP_MIN_VERTICES", 10**9)         # reference: every vertex shaded
    fresh = run(program, pos, fb_state=setup(16))
    assert not np.array_equal(first.color, again.color)
    assert np.array_equal(again.color, fresh.color)


def test_stage_times_are_collected_when_asked():
    context = D.DrawContext(stage_times={})
    run(Program(clip_vs, recording_fs([])), ndc(CORNER), context=context)
    times = context.stage_times
    assert {"vertex", "clip", "raster", "fragment", "ops"} <= set(times)
    assert all(t >= 0 for t in times.values())


SCENE = """
import numpy as np
from tinygl.core import enums as E
from tinygl.gl.framebuffer import Framebuffer, frame_crc32
from tinygl.gl.program import Program, fragment_shader, vertex_shader
from tinygl.pipeline.draw import draw
from tinygl.pipeline.fixed import GUARD_BAND_PX
from tinygl.core.state import RenderState

@vertex_shader(attributes={"p": "vec4", "c": "vec4"}, varyings={"fc": "vec4"})
def vs(a, u):
    return a["p"], {"fc": a["c"]}

@fragment_shader(varyings={"fc": "vec4"})
def fs(v, u, b):
    return v["fc"]

rng = np.random.default_rng(7)
p = rng.uniform(-1.6, 1.6, (60, 4)); p[:, 3] = rng.uniform(0.3, 2.0, 60); p[:, 2] *= 1.5
c = rng.uniform(0, 1, (60, 4))
fb = Framebuffer(24, 20)
draw(Program(vs, fs), {"p": p, "c": c}, {}, E.TRIANGLES, np.arange(60), RenderState(viewport=(1, 2, 21, 17), depth_test=True), fb)
print(frame_crc32(fb.color), int((fb.color != 0).sum()))
"""


def test_same_bytes_with_and_without_the_jit():
    """Clipping, projection and interpolation give the same frame compiled and as plain Python."""
    env = dict(os.environ)
    out = []
    for jit_off in ("0", "1"):
        env["NUMBA_DISABLE_JIT"] = jit_off
        res = subprocess.run([sys.executable, "-c", SCENE], env=env, capture_output=True, text=True, timeout=300)
        assert res.returncode == 0, res.stderr
        out.append(res.stdout.split())
    assert out[0] == out[1]
    assert int(out[0][1]) > 50                                  # the scene really draws something


@pytest.mark.parametrize("far_corner", [(182.0, 121.5), (2804.0, 1201.5)])
@pytest.mark.parametrize("side", ["above", "below"])
def test_edge_cut_at_the_viewport_matches_llvmpipe(far_corner, side):
    """A triangle reaching past the viewport edge, with pixel centres exactly on its long edge: llvmpipe
    (with a depth buffer) cuts it at the viewport, which decides those centres; tinygl must agree."""
    from reference import llvmpipe, scenes as S

    llvmpipe.required()
    a = (0.5, 0.5)                          # the edge a -> far_corner passes through centres (0.5 + 3k, 0.5 + 2k)
    tri = [a, far_corner, (0.5, 120.0)] if side == "above" else [a, (150.0, 1.0), far_corner]
    scene = S.Scene("edge_cut", S.W, S.H, [S.Clear(S.BLACK), S.win_draw(tri, (1.0, 1.0, 1.0, 1.0))])
    got, expected = S.TinyglRenderer().render(scene), llvmpipe.reference().render(scene)
    assert ((got != 0) == (expected != 0)).all()
    assert (got != 0).sum() > 1000


def test_viewport_larger_than_the_guard_band():
    """A 40000-pixel viewport: the guard band planes cut, the rasterizer stays in range, coverage is right."""
    fb = Framebuffer(16, 16)
    state = RenderState(viewport=(-20000, -20000, 40000, 40000), dither=False)
    # Window (x, y) = 20000 * ndc here; corners far past the guard band, long edge x + y = 12.5.
    win = np.array([(-30000.0, -30000.0), (30012.5, -30000.0), (-30000.0, 30012.5)])
    pos = np.column_stack([win / 20000.0, np.zeros(3), np.ones(3)])
    D.draw(Program(clip_vs, recording_fs([])), {"vPosition": pos}, {}, E.TRIANGLES, np.arange(3), state, fb)
    assert lit(fb) == sorted((x, y) for x in range(16) for y in range(16) if x + y + 1 < 12.5)


def test_random_clipped_triangles_match_llvmpipe():
    """Clip-space triangles crossing every plane (w from -1 to 2: some corners behind the eye) render with
    llvmpipe's coverage exactly and its colours within one RGB565 step."""
    from reference import llvmpipe, scenes as S

    ref, tiny = llvmpipe.required(), S.TinyglRenderer()
    rng = np.random.default_rng(20261213)

    def channels(f):
        f = f.astype(np.int32)
        return np.stack([f >> 11, (f >> 5) & 63, f & 31], axis=-1)

    drawn = 0
    for _ in range(40):
        pos = np.column_stack([rng.uniform(-3, 3, (3, 2)), rng.uniform(-2.5, 2.5, 3), rng.uniform(-1.0, 2.0, 3)])
        col = np.column_stack([rng.uniform(0.1, 1, (3, 3)), np.ones(3)])
        draw = S.Draw(S.COLOR, {"vPosition": S.f32(pos), "vColor": S.f32(col)}, E.TRIANGLES,
                      {"mvp": S.IDENTITY, "pointSize": 1.0})
        scene = S.Scene("clipped", S.W, S.H, [S.Clear(S.BLACK), draw])
        got, expected = tiny.render(scene), ref.render(scene)
        assert ((got != 0) == (expected != 0)).all(), pos
        assert (np.abs(channels(got) - channels(expected)) <= 1).all(), pos
        drawn += int((expected != 0).any())
    assert drawn >= 20


def test_kernels_give_the_same_bits_compiled_and_interpreted(monkeypatch):
    """The numba loops of the geometry stages against their own Python source run by CPython: bit-equal
    (no FMA contraction, no reassociation, float32 kept float32), so NUMBA_DISABLE_JIT=1 renders the
    same frames."""
    from tinygl.pipeline import clip as C
    from tinygl.pipeline import fragment as F

    if not hasattr(C._project, "py_func"):
        pytest.skip("numba JIT disabled: the kernels are plain Python already")
    compiled_kernel = C._clip_triangles_kernel
    monkeypatch.setattr(C, "_dist", C._dist.py_func)          # the interpreted kernel calls interpreted helpers
    rng = np.random.default_rng(11)
    pos = np.column_stack([rng.uniform(-3, 3, (300, 3)), rng.uniform(-0.5, 2, 300)])
    var = rng.uniform(-1, 1, (300, 5))
    vp = C.Viewport.from_state((3, -2, 50, 40), (0.1, 0.9))
    projected = {fused: C._project(pos, vp.kernel_params(), fused) for fused in (True, False)}
    monkeypatch.setattr(C, "project_vertex", C.project_vertex.py_func)
    for fused, results in projected.items():
        for got, want in zip(results, C._project.py_func(pos, vp.kernel_params(), fused)):
            assert np.array_equal(got, want)
    tris = np.arange(300).reshape(100, 3)
    need = ~C.project(pos, vp)[2][tris].all(axis=1)
    kargs = (pos.astype(np.float32), var, tris, need, vp.clip_planes().astype(np.float32))
    for got, want in zip(compiled_kernel(*kargs), compiled_kernel.py_func(*kargs)):
        assert np.array_equal(got, want)
    m = 500
    prim = rng.integers(0, 100, m).astype(np.int32)
    bary = rng.dirichlet([1, 1, 1], m)
    x, y = rng.integers(0, 50, m).astype(np.int32), rng.integers(0, 40, m).astype(np.int32)
    z, w = rng.uniform(0, 1, m), rng.uniform(0.5, 2, m)
    for k in (1, 2, 3):
        fargs = (var, tris[:, :k], prim, bary, x, y, z, w, 7, m)
        got = (np.empty((m - 7, 5)), np.empty((m - 7, 4)))
        want = (np.empty((m - 7, 5)), np.empty((m - 7, 4)))
        F._fragment_inputs(*fargs, *got)
        F._fragment_inputs.py_func(*fargs, *want)
        assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
