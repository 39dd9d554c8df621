"""Band-parallel fused draws (create_context(threads=N)): every compiled scene draws the one-thread frame bit for bit
on 3 threads, the bands really run on several threads, and the bands cover the clip rows exactly."""
from __future__ import annotations

import os
import subprocess
import sys
import threading
from functools import partial
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from reference import compiled_scenes as C
from reference import compiled_textures as CT
from reference import scenes as S
from test_conformance_compiled_textures import _draw_floor
from test_conformance_textures import SCENES as TEXTURED

import tinygl
from tinygl.core import enums as E
from tinygl.core.state import RenderState
from tinygl.gl.framebuffer import Framebuffer
from tinygl.gl.program import Program, ShaderError
from tinygl.pipeline import band_threads as B
from tinygl.pipeline import draw as D
from tinygl.pipeline import fused
from tinygl.shaders.compiled import compiled_fragment_shader

TWINS = {s.name: s for s in C.compiled_scenes()}
TEXTURED_TWINS = {name: twin for name, twin in ((n, CT.compiled_twin(s)) for n, s in TEXTURED.items())
                  if twin is not None}
BIG_SPHERE = S.sphere_scene("sphere_bands", 160, 128, 3, 40.0, C.LIT_COMPILED, cull=True)
# A full-viewport quad in four colours, drawn into 64x64 (64 clip rows: band threads may split it).
QUAD = {"vPosition": np.array([[-1, -1, 0, 1], [1, -1, 0, 1], [1, 1, 0, 1], [-1, 1, 0, 1]], np.float64),
        "vColor": np.array([[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [1, 1, 0, 1]], np.float64)}
STATE64 = RenderState(viewport=(0, 0, 64, 64))


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a)
    a.flags.writeable = False
    return a


@pytest.fixture(scope="module")
def one() -> S.TinyglRenderer:
    return S.TinyglRenderer()


@pytest.fixture(scope="module")
def banded() -> S.TinyglRenderer:
    return S.TinyglRenderer(threads=3)   # two inner band edges


@pytest.mark.parametrize("name", list(TWINS))
def test_compiled_scene_on_band_threads_is_the_one_thread_frame(name: str, one: S.TinyglRenderer,
                                                                banded: S.TinyglRenderer) -> None:
    assert np.array_equal(banded.render(TWINS[name]), one.render(TWINS[name])), f"{name}: the bands differ"


@pytest.mark.parametrize("name", list(TEXTURED_TWINS))
def test_textured_scene_on_band_threads_is_the_one_thread_frame(name: str, one: S.TinyglRenderer,
                                                                banded: S.TinyglRenderer) -> None:
    """Mipmapped lookups take their level of detail from 2x2 quads: a band edge must not cut one."""
    twin = TEXTURED_TWINS[name]
    assert np.array_equal(banded.render(twin), one.render(twin)), f"{name}: the bands differ"


def test_the_bands_run_on_several_threads(one: S.TinyglRenderer, monkeypatch: pytest.MonkeyPatch) -> None:
    """Each band waits for the other two before it draws: drawn one after another, they would time out. The draw is
    one compiled call, the bands handed out from inside it: the Python vertex stage and clipping never run."""
    calls: list[tuple[int, int, int]] = []
    draw_band = fused._draw_band
    together = threading.Barrier(3, timeout=30)

    def spy(module, args, params, *rest):
        calls.append((threading.get_ident(), int(params[1]), int(params[3])))
        together.wait()
        return draw_band(module, args, params, *rest)

    def not_here(*args, **kwargs):
        raise AssertionError("a banded draw of compiled shaders left the one compiled call")

    monkeypatch.setattr(fused, "_draw_band", spy)
    monkeypatch.setattr(D, "run_vertex_stage", not_here)
    monkeypatch.setattr(fused, "draw_triangles", not_here)
    frame = S.TinyglRenderer(threads=3).render(BIG_SPHERE)
    monkeypatch.undo()
    assert np.array_equal(frame, one.render(BIG_SPHERE)) and (frame != frame[0, 0]).sum() > 3000
    bands = sorted(calls, key=lambda call: call[1])
    assert len(bands) == 3 and len({ident for ident, _, _ in bands}) == 3, calls
    assert bands[0][1] == 0 and bands[-1][2] == 128 and all(a[2] == b[1] for a, b in zip(bands, bands[1:]))


def test_a_batch_vertex_shader_with_a_compiled_fragment_shader_bands_too(monkeypatch: pytest.MonkeyPatch) -> None:
    """The other fused draw (clipped in Python, then fused.draw_triangles) cuts its bands with the same
    band_threads.split_bands: three bands, and the one-thread frame."""
    program = Program(S.COLOR.vertex, C.COLOR_COMPILED.fragment)
    frames, bands = [], []
    draw_band = fused._draw_band
    monkeypatch.setattr(fused, "_draw_band", lambda module, args, params, *rest: (
        bands.append((int(params[1]), int(params[3]))), draw_band(module, args, params, *rest))[1])
    for pool in (None, B.BandPool(3)):
        fb = Framebuffer(64, 64)
        D.draw(program, QUAD, {"mvp": np.eye(4), "pointSize": 1.0}, E.TRIANGLES, np.array([0, 1, 2, 0, 2, 3]),
               RenderState(viewport=(0, 0, 64, 64)), fb, D.DrawContext(band_pool=pool))
        frames.append(fb.color565.copy())
    assert np.array_equal(frames[0], frames[1]) and len(np.unique(frames[0])) > 10
    assert bands[0] == (0, 64) and sorted(bands[1:]) == [(0, 20), (20, 42), (42, 64)], bands


def test_a_banded_plan_is_reused_and_draws_the_one_thread_frame() -> None:
    """A draw of frozen inputs on a banded context keeps its plan (draw.CompiledDraw, with the pool): the next draw
    of the same inputs uses it, and both draw the one-thread frame."""
    program = Program(C.COLOR_COMPILED.vertex, C.COLOR_COMPILED.fragment)
    frozen = {name: _frozen(a) for name, a in QUAD.items()}
    indices = _frozen(np.array([0, 1, 2, 0, 2, 3]))
    pool = B.BandPool(2)
    context = D.DrawContext(band_pool=pool)
    frames, banded_fb = [], Framebuffer(64, 64)
    for ctx, fb in ((D.DrawContext(), Framebuffer(64, 64)), (context, banded_fb), (context, banded_fb)):
        fb.color565[...] = 0
        D.draw(program, frozen, {"mvp": np.eye(4), "pointSize": 1.0}, E.TRIANGLES, indices, STATE64, fb, ctx)
        frames.append(fb.color565.copy())
        if len(frames) == 2:
            plan = context.compiled_draw
    assert plan is not None and plan.bands is pool and context.compiled_draw is plan
    assert all(np.array_equal(frames[0], f) for f in frames[1:]) and len(np.unique(frames[0])) > 10


def test_a_band_no_worker_has_started_is_drawn_by_the_calling_thread() -> None:
    """With the pool's one worker busy, the second call runs on the calling thread once the first has returned; when
    the first raises, the second (not started) never runs, and the exception comes out."""
    pool = B.BandPool(2)
    busy = threading.Event()
    pool._workers.submit(busy.wait, 30)
    ran: list[int] = []

    def fails() -> int:
        raise ValueError("band")

    try:
        assert pool.run([lambda: 1, threading.get_ident]) == [1, threading.get_ident()]
        with pytest.raises(ValueError, match="band"):
            pool.run([fails, lambda: ran.append(1) or 0])
    finally:
        busy.set()
    assert ran == []


def test_a_texture_misuse_in_a_band_is_the_one_thread_error(monkeypatch: pytest.MonkeyPatch) -> None:
    """A band's exception (a dependent texture read, found after its band call) leaves the compiled call as the
    one-thread draw's ValueError."""
    bands = []
    draw_band = fused._draw_band
    monkeypatch.setattr(fused, "_draw_band", lambda *args: (bands.append(1), draw_band(*args))[1])
    monkeypatch.setattr(D, "DrawContext", partial(D.DrawContext, band_pool=B.BandPool(2)))
    with pytest.raises(ValueError, match="depend on an earlier lookup"):
        _draw_floor(0)
    assert len(bands) == 2


def test_a_pool_has_at_least_two_threads() -> None:
    """One thread draws without a pool (a context with threads=1 makes none)."""
    with pytest.raises(ValueError, match="at least 2 threads"):
        B.BandPool(1)
    assert tinygl.create_context(16, 16, threads=1)._band_pool() is None


def reference_band_edges(y0: int, y1: int, lo: int, hi: int, bands: int) -> list[tuple[int, int]]:
    """band_edges' rule written out in plain Python (an independent statement of it): inner edges at even rows
    splitting [lo, hi) clamped to the clip rows into min(bands, rows // MIN_BAND_ROWS) parts."""
    lo, hi = max(lo, y0), min(hi, y1)
    count = max(1, min(bands, (hi - lo) // B.MIN_BAND_ROWS))
    inner = [(lo + (hi - lo) * k // count) & ~1 for k in range(1, count)]
    edges = [y0, *(e for e in inner if y0 < e < y1), y1]
    return [(a, b) for a, b in zip(edges, edges[1:]) if a < b]


def edge_pairs(edges: np.ndarray) -> list[tuple[int, int]]:
    return [(int(a), int(b)) for a, b in zip(edges, edges[1:])]


@given(st.integers(-50, 300), st.integers(0, 300), st.integers(-400, 400), st.integers(-400, 400),
       st.integers(1, B.MAX_THREADS))
def test_bands_cover_the_clip_rows_exactly_on_even_inner_edges(y0: int, rows: int, lo: int, hi: int,
                                                               threads: int) -> None:
    y1 = y0 + rows
    bands = edge_pairs(B.band_edges(y0, y1, lo, hi, threads))
    assert bands == reference_band_edges(y0, y1, lo, hi, threads)
    assert 1 <= len(bands) <= threads or (rows == 0 and bands == [])
    if rows:
        assert bands[0][0] == y0 and bands[-1][1] == y1
    assert all(a < b for a, b in bands) and all(a[1] == b[0] for a, b in zip(bands, bands[1:]))
    assert all(b[0] % 2 == 0 for b in bands[1:])


def test_bands_split_the_touched_rows_evenly() -> None:
    assert edge_pairs(B.band_edges(0, 240, 60, 180, 2)) == [(0, 120), (120, 240)]
    assert edge_pairs(B.band_edges(0, 240, 0, 240, 3)) == [(0, 80), (80, 160), (160, 240)]
    assert edge_pairs(B.band_edges(0, 240, 100, 110, 4)) == [(0, 240)]   # under 2 x MIN_BAND_ROWS rows: one band
    win = np.array([[0.0, 10.2, 0.0], [5.0, np.nan, 0.0], [3.0, 99.5, 0.0], [1.0, 30.0, 0.0]])
    assert B.touched_rows(win, np.array([[0, 1, 2], [0, 2, 3]])) == (9, 102)
    assert B.touched_rows(win, np.array([[1, 1, 1]])) == (0, 0)


def test_a_band_gets_the_triangles_that_reach_its_rows_in_draw_order() -> None:
    win = np.array([[0, y, 0] for y in (2.0, 20.0, 40.0, 60.0, 100.0, np.nan)], np.float64)
    prims = np.array([[0, 1, 1], [3, 4, 4], [1, 2, 2], [5, 0, 1], [0, 4, 4]])   # rows 2-20, 60-100, 20-40, NaN, 2-100
    edges, out, counts = B.split_bands(win, prims, 0, 128, 2)
    assert edge_pairs(edges) == [(0, 50), (50, 128)]
    assert out[0, :counts[0]].tolist() == [[0, 1, 1], [1, 2, 2], [0, 4, 4]]
    assert out[1, :counts[1]].tolist() == [[3, 4, 4], [0, 4, 4]]
    edges, out, counts = B.split_bands(win, np.array([[0, 0, 0]]), 0, 128, 2)   # rows 1-4: one band
    assert edges.tolist() == [0, 128] and counts.shape == (0,)


@compiled_fragment_shader(varyings={"fColor": "vec4"})
def _nan_above_fs(v, u, b):
    """NaN red above window row 40 (in the upper bands only)."""
    return (np.nan if b.FragCoord[1] > 40.0 else v.fColor[0], v.fColor[1], v.fColor[2], 1.0)


def test_a_shader_error_in_a_band_is_the_one_thread_error() -> None:
    """NaN colours count in whichever band they are: the draw raises the one-thread draw's error, same count."""
    errors = []
    for vertex, pool in ((C.COLOR_COMPILED.vertex, None), (C.COLOR_COMPILED.vertex, B.BandPool(3)),
                         (S.COLOR.vertex, B.BandPool(3))):   # the one compiled call's bands, and draw_triangles'
        with pytest.raises(ShaderError, match="NaN") as raised:
            D.draw(Program(vertex, _nan_above_fs), QUAD, {"mvp": np.eye(4), "pointSize": 1.0}, E.TRIANGLES,
                   np.array([0, 1, 2, 0, 2, 3]), STATE64, Framebuffer(64, 64), D.DrawContext(band_pool=pool))
        errors.append(str(raised.value))
    assert errors[0] == errors[1] == errors[2] and str(24 * 64) in errors[0]


@pytest.mark.parametrize("threads", [0, 17, True, 1.5, "2"])
def test_threads_out_of_range_is_a_clear_error(threads) -> None:
    with pytest.raises(ValueError, match="threads must be an int 1..16"):
        tinygl.create_context(16, 16, threads=threads)


SMALL_SPHERE = ("import sys; sys.path[:0] = ['tests']; import tinygl; from reference import scenes as S, "
                "compiled_scenes as C; print(tinygl.frame_crc32(S.TinyglRenderer(threads=3).render("
                "S.sphere_scene('small_sphere_bands', 32, 32, 1, 40.0, C.LIT_COMPILED, cull=True))))")


def test_band_threads_give_the_same_frame_with_numba_disabled(one: S.TinyglRenderer) -> None:
    """A 32x32 culled lit sphere on 3 band threads with NUMBA_DISABLE_JIT=1 (the kernels run as Python on the threads,
    the GIL taking turns) is the compiled one-thread frame."""
    out = subprocess.run([sys.executable, "-c", SMALL_SPHERE], env={**os.environ, "NUMBA_DISABLE_JIT": "1"},
                         cwd=Path(__file__).resolve().parent.parent, capture_output=True, text=True, check=True).stdout
    scene = S.sphere_scene("small_sphere_bands", 32, 32, 1, 40.0, C.LIT_COMPILED, cull=True)
    assert int(out.split()[-1]) == tinygl.frame_crc32(one.render(scene))
