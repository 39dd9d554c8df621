"""The compiled shader form and the fused loop: frames bit-identical to the batch path, with numba or without."""
from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from reference import compiled_scenes as C
from reference import scenes as S

from tinygl import fragment_shader
from tinygl.core import enums as E
from tinygl.core.state import RenderState
from tinygl.gl.framebuffer import Framebuffer
from tinygl.gl.program import Program, ShaderError, glsl_type
from tinygl.pipeline import draw as D
from tinygl.pipeline import fused
from tinygl.shaders import book_compiled, libm
from tinygl.shaders.compiled import compiled_fragment_shader, compiled_vertex_shader

BATCH = {s.name: s for s in S.conformance_scenes()}
TWINS = {s.name: s for s in C.compiled_scenes()}


@pytest.fixture(scope="module")
def tiny() -> S.TinyglRenderer:
    return S.TinyglRenderer()


@pytest.mark.parametrize("name", list(TWINS))
def test_compiled_twin_draws_the_batch_frame_bit_for_bit(name: str, tiny: S.TinyglRenderer) -> None:
    twin = TWINS[name]
    batch = tiny.render(BATCH[name[:-len("_compiled")]])
    assert np.array_equal(tiny.render(twin), batch), f"{name}: the fused path differs from the batch path"


def test_twins_cover_the_shader_kinds() -> None:
    """Triangles with every built-in the fused loop passes, discard, lines (batch fallback) and both lit spheres."""
    names = set(TWINS)
    for wanted in ("discard_compiled", "sphere_lit_compiled", "sphere_phong_compiled", "facing_no_cull_compiled"):
        assert wanted in names
    assert any(n.startswith("line") for n in names) and len(names) >= 40


def test_sphere_is_counter_clockwise_seen_from_outside() -> None:
    p = S.sphere(2).reshape(-1, 3, 3).astype(np.float64)
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    assert (np.sum(normal * p.mean(axis=1), axis=1) > 0).all()


def test_culled_sphere_draws_what_the_unculled_one_shows(tiny: S.TinyglRenderer) -> None:
    """Back faces are hidden by the depth test anyway: culling them (correct winding) changes no pixel."""
    for shaders in (S.LIT, C.LIT_COMPILED):
        plain = tiny.render(S.sphere_scene("s", 96, 96, 3, 40.0, shaders))
        culled = tiny.render(S.sphere_scene("s", 96, 96, 3, 40.0, shaders, cull=True))
        assert np.array_equal(plain, culled) and (plain != 0).sum() > 2000


def test_uniforms_pack_at_their_offsets_matrices_row_major() -> None:
    types = {"m": glsl_type("mat3"), "s": glsl_type("float"), "v": glsl_type("vec2"), "flag": glsl_type("bool")}
    layout = fused.uniform_layout(types)
    assert {n: off for n, (off, _) in layout.items()} == {"m": 0, "s": 9, "v": 10, "flag": 12}
    m = np.arange(9.0).reshape(3, 3)
    packed = fused.pack_uniforms(layout, {"m": m, "s": 2.5, "flag": True})
    assert packed.tolist() == [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 2.5, 0.0, 0.0, 1.0]   # v unset: zero


@compiled_vertex_shader(attributes={"vPosition": "vec4"})
def _position_vs(a, u):
    return a.vPosition, ()


@compiled_fragment_shader()
def _nan_fs(v, u, b):
    return (b.FragCoord[0] * 0.0 + np.nan, 0.0, 0.0, 1.0)


def test_nan_colours_are_a_shader_error() -> None:
    fb = Framebuffer(8, 8)
    pos = np.array([[-1, -1, 0, 1], [1, -1, 0, 1], [-1, 1, 0, 1]], np.float64)
    with pytest.raises(ShaderError, match="NaN"):
        D.draw(Program(_position_vs, _nan_fs), {"vPosition": pos}, {}, E.TRIANGLES, np.arange(3),
               RenderState(viewport=(0, 0, 8, 8)), fb)


def test_batch_contract_calls_run_the_compiled_functions() -> None:
    """Program.run_vertex / run_fragment (what points and lines use) give the compiled functions' values."""
    program = Program(C.LIT_COMPILED.vertex, C.LIT_COMPILED.fragment)
    uniforms = S.lit_uniforms(np.eye(4), np.eye(4))
    pos = np.array([[0.0, 0.0, -2.0, 1.0], [0.5, 0.5, -2.0, 1.0]])
    position, varyings, _ = program.run_vertex({"vPosition": pos, "vNormal": np.array([[0, 0, 1, 0.0]] * 2)},
                                               uniforms, 2)
    assert position.tolist() == pos.tolist()                  # identity matrices
    assert varyings["fColor"][:, 3].tolist() == [1.0, 1.0] and (varyings["fColor"][:, :3] > 0.2).all()


def _frame_crcs() -> list[int]:
    """CRC-32s of small frames through the fused loop: both lit spheres, culled and not, discard, and the cube at two
    angles where its corners leave the clip volume (clipping inside the fused call)."""
    import zlib
    r = S.TinyglRenderer()
    discard = S.Scene("discard", 40, 32, [S.Clear(S.BLACK), S.win_draw([(1.5, 0.75), (38.0, 5.5), (17.25, 31.5)],
                                                                       (0.3, 0.9, 0.5, 1), shaders=S.DISCARD,
                                                                       width=40, height=32)])
    return [zlib.crc32(r.render(s).tobytes()) for s in (
        S.sphere_scene("a", 32, 32, 1, 30.0, C.LIT_COMPILED, cull=True), S.sphere_scene("b", 32, 32, 1, 60.0, C.PHONG_COMPILED),
        C.compiled_twin(discard), C.compiled_twin(S.cube_scene("c", 16, 16, 33.0)),
        C.compiled_twin(S.cube_scene("d", 16, 16, 60.0)))]


@compiled_vertex_shader(attributes={"vPosition": "vec4"})
def _gasket_vs(a, u):
    return a.vPosition, ()                        # docs/shaders.md's compiled gasket


@compiled_fragment_shader
def _gasket_fs(v, u, b):
    return (1.0, 0.0, 0.0, 1.0)


def _gasket_frames() -> tuple[list, list]:
    """The docs' compiled gasket and the batch one (book.uniform_color), as lists of pixel rows."""
    from tinygl.shaders import book

    def frame(vs, fs):
        pos = np.array([[-0.9, -0.8, 0, 1], [0.85, -0.7, 0, 1], [0.1, 0.9, 0, 1], [-0.5, 0.5, 0, 1]], np.float64)
        fb = Framebuffer(24, 20)
        D.draw(Program(vs, fs), {"vPosition": pos}, {"fColor": np.array([1.0, 0.0, 0.0, 1.0])}, E.TRIANGLE_STRIP,
               np.arange(4), RenderState(viewport=(0, 0, 24, 20)), fb)
        return fb.color.tolist()
    return frame(_gasket_vs, _gasket_fs), frame(book.uniform_color.vertex, book.uniform_color.fragment)


@compiled_vertex_shader(attributes={"vPosition": "vec4"}, varyings={"p": "vec2"})
def _ndc_vs(a, u):
    return a.vPosition, ((a.vPosition[0], a.vPosition[1]),)


@compiled_fragment_shader(varyings={"p": "vec2"}, derivatives=True)
def _slope_fs(v, u, b):
    return (b.dFdx.p[0] * 6.4, b.dFdy.p[1] * 3.2, abs(b.dFdx.p[1]) + abs(b.dFdy.p[0]), 1.0)


def _derivative_frame() -> list:
    """A triangle covering a 32x16 panel, coloured by the derivatives of NDC x, y (_slope_fs)."""
    fb = Framebuffer(32, 16)
    pos = np.array([[-1, -1, 0, 1], [3, -1, 0, 1], [-1, 3, 0, 1]], np.float64)   # covers the whole panel
    D.draw(Program(_ndc_vs, _slope_fs), {"vPosition": pos}, {}, E.TRIANGLES, np.arange(3),
           RenderState(viewport=(0, 0, 32, 16), dither=False), fb)
    return fb.color.tolist()


def _python_results() -> dict:
    """What the checks below compute, as JSON (the subprocess's output)."""
    return {"crcs": _frame_crcs(), "gasket": _gasket_frames(), "derivatives": _derivative_frame()}


@pytest.fixture(scope="module")
def as_python() -> dict:
    """_python_results() with NUMBA_DISABLE_JIT=1: every kernel, the fused loop included, runs as plain Python.
    One subprocess for the checks below; the docs' gasket and the derivative shader run only here (as Python their
    frames cost no compilation; the NaN test compiles the same kind of program as the gasket, records without
    fields, and the loop's derivative code is the one the compiled texture shaders use)."""
    import json
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    script = "import json, sys; sys.path[:0] = ['tests']; import test_fused; print(json.dumps(test_fused._python_results()))"
    out = subprocess.run([sys.executable, "-c", script], env=env, cwd=Path(__file__).resolve().parent.parent,
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out.splitlines()[-1])


def test_same_frames_with_numba_disabled(as_python: dict) -> None:
    assert as_python["crcs"] == _frame_crcs()


def test_the_docs_compiled_gasket_draws_the_batch_gasket(as_python: dict) -> None:
    compiled, batch = (np.array(f) for f in as_python["gasket"])
    assert (batch == 0xF800).sum() > 100 and np.array_equal(compiled, batch)


def test_derivatives_are_the_quad_differences_of_the_varyings(as_python: dict) -> None:
    """NDC x across a 32-pixel viewport changes by 2/32 per pixel, y by 2/16 over 16 rows: r = g = 0.4."""
    r8 = g8 = 102                                                  # round(0.4 * 255)
    expected = (((r8 * 31 + 127) // 255) << 11) | (((g8 * 63 + 127) // 255) << 5)
    assert (np.array(as_python["derivatives"]) == expected).all()


@pytest.mark.parametrize("mask", [(True, True, True, True), (True, False, True, True)])
def test_direct_stores_dither_and_mask_as_the_batch_path(mask: tuple) -> None:
    """The fused loop's direct 565 stores (no stencil, no blending) with dithering and a colour mask, which the
    conformance scenes leave off: the batch path's frame and depth plane bit for bit (with the colour twin the
    conformance scenes compiled already)."""
    pos = np.array([[-0.9, -0.8, 0.2, 1], [0.85, -0.7, -0.3, 1], [-0.6, 0.9, 0.5, 1], [0.7, 0.8, 0.1, 1]], np.float64)
    col = np.array([[1.0, 0.2, 0.0, 1], [0.1, 0.9, 0.3, 1], [0.0, 0.4, 1.0, 1], [0.6, 0.6, 0.6, 1]], np.float64)

    def frame(pair, dither: bool):
        fb = Framebuffer(27, 21)
        fb.color[...] = 0x39E7
        state = RenderState(viewport=(0, 0, 27, 21), dither=dither, depth_test=True, color_mask=mask)
        D.draw(Program(pair.vertex, pair.fragment), {"vPosition": pos, "vColor": col},
               {"mvp": np.eye(4), "pointSize": 1.0}, E.TRIANGLE_STRIP, np.arange(4), state, fb)
        return fb.color.copy(), fb.depth.copy()
    batch = frame(S.COLOR, True)
    compiled = frame(C.COLOR_COMPILED, True)
    assert np.array_equal(batch[0], compiled[0]) and np.array_equal(batch[1], compiled[1])
    assert not np.array_equal(batch[0], frame(C.COLOR_COMPILED, False)[0])  # dithering shows


@compiled_fragment_shader(varyings={"fColor": "vec4"}, discard=True)
def _libm_discard_fs(v, u, b):
    """C.discard_fs with its red through libm's pow: a shader fused.calls_libm finds, so shade_run stores each
    fragment in the loop that shades it (SHADE_AND_STORE)."""
    fc = b.FragCoord
    cell = (math.floor(fc[0] / 4.0) + math.floor(fc[1] / 4.0)) % 2.0
    c = v.fColor
    return (libm.pow(c[0], 1.5), c[1], c[2], c[3]), cell == 1.0


@fragment_shader(varyings={"fColor": "vec4"}, discard=True)
def _libm_discard_batch_fs(v: dict, u: dict, b: object) -> tuple:
    """_libm_discard_fs in the batch form (libm's compiled ufunc: the same bits as its scalar)."""
    fc = np.asarray(b.FragCoord, dtype=np.float64)
    cell = (np.floor(fc[:, 0] / 4.0) + np.floor(fc[:, 1] / 4.0)) % 2.0
    c = np.array(v["fColor"], dtype=np.float64)
    c[:, 0] = libm.UPOW(c[:, 0], 1.5)
    return c, cell == 1.0


LIBM_DISCARD = S.ShaderPair("libm_discard", S.COLOR.vertex, _libm_discard_batch_fs, "", "")
LIBM_DISCARD_COMPILED = S.ShaderPair("libm_discard_compiled", C.COLOR_COMPILED.vertex, _libm_discard_fs, "", "")


def test_calls_libm_tells_the_shaders_calling_libm() -> None:
    """fused.calls_libm, which picks shade_run's direct loop: pow with a shininess reaches libm.pow (the per-fragment
    Phong), pass-through colour, floor and the toon shader's normalize and dot do not."""
    assert fused.calls_libm(_libm_discard_fs.kernel_py)
    assert fused.calls_libm(C.PHONG_COMPILED.fragment.kernel_py)
    assert not fused.calls_libm(C.LIT_COMPILED.fragment.kernel_py)
    assert not fused.calls_libm(C.TWINS[S.DISCARD.name].fragment.kernel_py)
    assert not fused.calls_libm(book_compiled.toon.fragment.kernel_py)


def _straddling_triangles(width: int, height: int, count: int) -> tuple[np.ndarray, np.ndarray, float]:
    """A tilted full-panel plane (two triangles, NDC depth rising from -0.8 at the left edge to 0.8 at the right) and
    ``count`` small triangles (5-14 pixels across) at depth 0, each centred on the line x = 0 (NDC) where the plane
    crosses depth 0: under LESS the plane hides every small triangle's left half and not its right. Positions
    (N, 4) and colours (N, 4), and the NDC size of a pixel."""
    rng = np.random.default_rng(8)
    plane = [[-1, -1, -0.8], [1, -1, 0.8], [-1, 1, -0.8], [1, -1, 0.8], [1, 1, 0.8], [-1, 1, -0.8]]
    pos = [[*p, 1.0] for p in plane]
    col = [[0.2, 0.3, 0.9, 1.0]] * 6
    pixel = 2.0 / width
    for k in range(count):
        cy = -0.9 + 1.8 * (k + 0.5) / count
        r = pixel * rng.uniform(2.5, 7.0)
        for angle in rng.uniform(0.0, 2 * np.pi) + np.array([0.0, 2.1, 4.2]):   # counter-clockwise
            pos.append([r * np.cos(angle), cy + r * np.sin(angle) * width / height, 0.0, 1.0])
            col.append([*rng.uniform(0.1, 1.0, 3), 1.0])
    return np.array(pos, np.float64), np.array(col, np.float64), pixel


@pytest.mark.parametrize("variant", ["plain", "discard", "mask", "no_depth_write", "blend", "frag_coord", "greater",
                                     "libm"])
def test_small_triangles_partly_hidden_draw_the_batch_frame(variant: str) -> None:
    """Small triangles (the fused loop scans their boxes whole, fused_raster.box_pixels) of which the early depth
    test passes only a part (fused_raster.early_fragments moves the passing ones to the front before the shading
    loop): the batch path's frame and depth plane bit for bit, with discard, a colour mask, the depth mask off,
    blending (the stores through ops.store_fragments), gl_FragCoord, another depth func, and a shader calling libm
    with discard and a colour mask (shade_run's other direct loop, SHADE_AND_STORE). The scene's geometry
    says which halves are hidden (hand math), and the frame shows it: a wrong compaction shades or stores the
    wrong pixels."""
    width, height = 64, 48
    pos, col, _ = _straddling_triangles(width, height, 12)
    pair = {"discard": S.DISCARD, "frag_coord": S.FRAG_COORD, "libm": LIBM_DISCARD}.get(variant, S.COLOR)
    state = dict(viewport=(0, 0, width, height), depth_test=True)
    if variant in ("mask", "libm"):
        state["color_mask"] = (True, False, True, True)
    if variant == "no_depth_write":
        state["depth_mask"] = False
    if variant == "blend":
        state.update(blend=True, blend_src_rgb=E.SRC_ALPHA, blend_dst_rgb=E.ONE_MINUS_SRC_ALPHA)
        col = col.copy()
        col[6:, 3] = 0.6
    if variant == "greater":   # cleared to 0: the plane's pixels all pass, then the triangles' left halves fail
        state["depth_func"] = E.GREATER

    def frame(shaders):
        fb = Framebuffer(width, height)
        fb.color[...] = 0x39E7
        fb.depth[...] = 0 if variant == "greater" else 0xFFFF
        D.draw(Program(shaders.vertex, shaders.fragment), {"vPosition": pos, "vColor": col},
               {"mvp": np.eye(4), "pointSize": 1.0, "size": np.array([width, height], np.float64)}, E.TRIANGLES,
               np.arange(len(pos)), RenderState(**state), fb)
        return fb.color.copy(), fb.depth.copy()
    batch = frame(pair)
    compiled = frame(LIBM_DISCARD_COMPILED if variant == "libm" else C.TWINS[pair.name])
    assert np.array_equal(batch[0], compiled[0]) and np.array_equal(batch[1], compiled[1])
    # the hand math: window depth 0.5 for the small triangles, the plane's 0.1 at the left edge to 0.9 at the right,
    # so under LESS their pixels right of the centre column show and those left of it do not (GREATER: the reverse)
    plane = Framebuffer(width, height)
    plane.color[...] = 0x39E7
    plane.depth[...] = 0 if variant == "greater" else 0xFFFF
    D.draw(Program(pair.vertex, pair.fragment), {"vPosition": pos[:6], "vColor": col[:6]},
           {"mvp": np.eye(4), "pointSize": 1.0, "size": np.array([width, height], np.float64)}, E.TRIANGLES,
           np.arange(6), RenderState(**state), plane)
    changed = compiled[0] != plane.color
    left, right = changed[:, :width // 2 - 1].sum(), changed[:, width // 2 + 1:].sum()
    shown, hidden = (left, right) if variant == "greater" else (right, left)
    if variant == "no_depth_write":   # the plane wrote no depth, so it hides nothing
        assert shown > 20 and hidden > 20 and (compiled[1] == 0xFFFF).all(), (shown, hidden)
    else:
        assert shown > 20 and hidden == 0, (variant, shown, hidden)
