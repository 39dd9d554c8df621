"""create_context(antialias=True): four samples per pixel, resolved to the 565 panel when read.

Checked three ways: hand math (a vertical edge at a known x covers a known number of the standard 4x
sample positions, and the resolve of 565 samples is (s0 + s1 + s2 + s3 + 2) // 4 per channel), WebGL's
queries and read points, and Mesa's llvmpipe rendering the conformance scenes into a 4x multisampled
renderbuffer resolved by glBlitFramebuffer (tests/reference/llvmpipe.py).

Tolerance against llvmpipe: one RGB565 step per channel on every pixel, with two stated exemptions:
pixels outside an enabled scissor box (ES 2.0 4.1.2 tests the scissor per pixel, so tinygl leaves them alone;
llvmpipe writes partly covered ones there) and the pixels a conformance scene already exempts (depth ties).
Lines are not compared: under multisampling
GL rasterizes a line as a one-pixel-wide rectangle (llvmpipe does), tinygl runs its single-sample diamond-exit
rule at each sample, which docs/webgl1.md states. gl_PointCoord scenes are not compared either: llvmpipe
evaluates it per sample, tinygl per pixel. Where shading varies fast within a pixel (a lit sphere's
silhouette) partly covered pixels may differ more, by the stated SHADING_LATITUDE: tinygl shades every
sample at its own position, llvmpipe once per pixel; at most 0.2% of the pixels, each one an edge pixel
(where either renderer's multisampled frame differs from its single-sampled one).
"""
import numpy as np
import pytest
from reference import llvmpipe
from reference import scenes as S

import tinygl
from tinygl.core import enums as E
from tinygl.core.multisample import SAMPLE_OFFSETS, coverage_mask, resolve_565
from tinygl.core.targets import ColorImage, RenderTarget
from tinygl.mv import flatten

RED, BLACK = 0xF800, 0x0000
LINE_MODES = (E.LINES, E.LINE_STRIP, E.LINE_LOOP)
NOT_COMPARED = {"points_point_coord"}   # gl_PointCoord: per sample in llvmpipe (see the docstring)
# Lit spheres: at silhouette pixels the lighting changes fast across the pixel; tinygl shades each sample
# where it lies, llvmpipe once per pixel (at the centre, extrapolated), both as ES 2.0 3.2 allows.
SHADING_LATITUDE = {"sphere_lit": 8, "sphere_lit_240x240": 8, "sphere_phong": 8}   # steps, on edge pixels only


class AntialiasedRenderer(S.TinyglRenderer):
    """The conformance scenes' tinygl side on antialiased contexts."""

    def context(self, width, height, target="panel"):
        key = (width, height, target)
        if key not in self._contexts:
            self._contexts[key] = tinygl.create_context(width, height, antialias=True)
        return self._contexts[key]


def channels(fb):
    fb = fb.astype(np.int32)
    return np.stack([fb >> 11, (fb >> 5) & 63, fb & 31], axis=-1)


def colored_context(xy_ndc, colors, *, width=32, height=8, antialias=True, dither=False):
    """A context with these triangles (NDC x, y; RGBA per vertex) drawn over black with the COLOR program."""
    gl = tinygl.create_context(width, height, antialias=antialias)
    program = tinygl.create_program(gl, S.COLOR.vertex, S.COLOR.fragment)
    gl.useProgram(program)
    xy = np.asarray(xy_ndc, np.float64)
    pos = np.column_stack([xy, np.zeros(len(xy)), np.ones(len(xy))])
    for name, data in (("vPosition", pos), ("vColor", np.broadcast_to(colors, (len(xy), 4)))):
        gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer())
        gl.bufferData(gl.ARRAY_BUFFER, flatten(np.asarray(data, np.float32)), gl.STATIC_DRAW)
        loc = gl.getAttribLocation(program, name)
        gl.vertexAttribPointer(loc, 4, gl.FLOAT, False, 0, 0)
        gl.enableVertexAttribArray(loc)
    for name, value in S.FLAT.items():
        S._set_uniform(gl, gl.getUniformLocation(program, name), S.COLOR.uniform_types[name], value)
    (gl.enable if dither else gl.disable)(gl.DITHER)
    gl.clearColor(0, 0, 0, 1)
    gl.clear(gl.COLOR_BUFFER_BIT)
    gl.count = len(xy)
    return gl


def quad_context(x_edge, width=32, height=8):
    """Red drawn left of window x = x_edge over black: a rectangle from the panel's left edge."""
    xn = 2.0 * x_edge / width - 1.0
    gl = colored_context([(-1, -1), (xn, -1), (xn, 1), (-1, -1), (xn, 1), (-1, 1)], (1.0, 0.0, 0.0, 1.0),
                         width=width, height=height)
    gl.drawArrays(gl.TRIANGLES, 0, 6)
    return gl


def test_resolve_is_the_rounded_mean_of_each_channel():
    samples = [np.array([[(31 << 11) | (63 << 5) | 31]], np.uint16), np.array([[0]], np.uint16),
               np.array([[(1 << 11) | (2 << 5) | 3]], np.uint16), np.array([[(1 << 11) | (1 << 5)]], np.uint16)]
    out = np.zeros((1, 1), np.uint16)
    resolve_565(samples, out)
    # r (31 + 0 + 1 + 1 + 2) // 4 = 8, g (63 + 0 + 2 + 1 + 2) // 4 = 17, b (31 + 0 + 3 + 0 + 2) // 4 = 9
    assert int(out[0, 0]) == (8 << 11) | (17 << 5) | 9


def test_sample_coverage_masks_round_value_times_four_samples():
    assert coverage_mask(False, 0.3, False) == (True,) * 4
    assert coverage_mask(True, 0.5, False) == (True, True, False, False)
    assert coverage_mask(True, 0.5, True) == (False, False, True, True)
    assert coverage_mask(True, 0.6, False) == (True, True, False, False)   # round(2.4) = 2
    assert coverage_mask(True, 1.0, False) == (True,) * 4


def test_the_context_reports_what_it_has():
    plain, aa = tinygl.create_context(8, 8), tinygl.create_context(8, 8, antialias=True)
    assert plain.getContextAttributes()["antialias"] is False
    assert (plain.getParameter(plain.SAMPLES), plain.getParameter(plain.SAMPLE_BUFFERS)) == (0, 0)
    assert aa.getContextAttributes()["antialias"] is True
    assert (aa.getParameter(aa.SAMPLES), aa.getParameter(aa.SAMPLE_BUFFERS)) == (4, 1)
    aa.bindFramebuffer(aa.FRAMEBUFFER, aa.createFramebuffer())        # objects are single-sampled
    rb = aa.createRenderbuffer()
    aa.bindRenderbuffer(aa.RENDERBUFFER, rb)
    aa.renderbufferStorage(aa.RENDERBUFFER, aa.RGBA4, 8, 8)
    aa.framebufferRenderbuffer(aa.FRAMEBUFFER, aa.COLOR_ATTACHMENT0, aa.RENDERBUFFER, rb)
    assert (aa.getParameter(aa.SAMPLES), aa.getParameter(aa.SAMPLE_BUFFERS)) == (0, 0)
    assert RenderTarget(2, 2, color8=ColorImage(2, 2)).samples == 0
    assert tinygl.create_context(8, 8, antialias=True, debug=True).getParameter(E.SAMPLES) == 4


@pytest.mark.parametrize("x_edge", [10.3, 10.5, 10.7, 10.9, 10.0])
def test_an_edge_covers_the_samples_hand_math_says(x_edge):
    """Pixel 10's samples lie at x = 10.5 + dx (10.375, 10.875, 10.125, 10.625); red covers those left of the
    edge (a sample exactly on this right edge is not covered); the resolve is (31 k + 2) // 4 red."""
    gl = quad_context(x_edge)
    fb = tinygl.framebuffer(gl)
    k = sum(10.5 + dx < x_edge for dx, _ in SAMPLE_OFFSETS)
    assert np.all(fb[:, 10] == ((31 * k + 2) // 4) << 11)
    assert np.all(fb[:, :10] == RED) and np.all(fb[:, 11:] == BLACK)
    assert gl.getError() == gl.NO_ERROR


def test_every_read_point_sees_the_resolved_pixels():
    gl = quad_context(10.3)
    want = (8 << 11)                                       # one sample of four: (31 + 2) // 4 = 8
    px = gl.readPixels(10, 3, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE)[0, 0]
    assert tuple(px) == ((8 << 3) | (8 >> 2), 0, 0, 255)   # 5 bits expanded by replication
    assert gl.readPixels(10, 3, 1, 1, gl.RGB, gl.UNSIGNED_SHORT_5_6_5)[0, 0] == want
    tex = gl.createTexture()
    gl.bindTexture(gl.TEXTURE_2D, tex)
    gl.copyTexImage2D(gl.TEXTURE_2D, 0, gl.RGB, 8, 2, 4, 4, 0)     # window x 8..11 from y 2
    fbo = gl.createFramebuffer()
    gl.bindFramebuffer(gl.FRAMEBUFFER, fbo)
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0)
    copied = gl.readPixels(0, 0, 4, 4, gl.RGBA, gl.UNSIGNED_BYTE)
    assert [tuple(p) for p in copied[0]] == [(255, 0, 0, 255), (255, 0, 0, 255), (66, 0, 0, 255), (0, 0, 0, 255)]
    assert gl.getError() == gl.NO_ERROR


def test_sample_coverage_writes_half_the_samples():
    gl = quad_context(20.0)
    gl.enable(gl.SAMPLE_COVERAGE)
    gl.sampleCoverage(0.5, False)
    gl.clear(gl.COLOR_BUFFER_BIT)                          # clears ignore the coverage mask: all black
    assert not tinygl.framebuffer(gl).any()
    gl.drawArrays(gl.TRIANGLES, 0, 6)
    assert np.all(tinygl.framebuffer(gl)[:, :20] == ((31 * 2 + 2) // 4) << 11)


@pytest.mark.parametrize("gouraud", [False, True])
def test_a_frame_without_edges_is_the_single_sampled_frame(gouraud):
    """A square covering the whole panel, dithered. Flat colour: every sample of a pixel agrees, so the
    resolve gives the single-sampled bytes. Gouraud: each sample interpolates at its own position, 3/8 pixel
    at most from the centre, so a pixel stays within one step of the single-sampled one."""
    colors = ([(1, 0, 0, 1), (0, 1, 0, 1), (0, 0, 1, 1), (1, 0, 0, 1), (0, 0, 1, 1), (1, 1, 1, 1)] if gouraud
              else (0.3, 0.6, 0.2, 1.0))
    frames = []
    for antialias in (False, True):
        gl = colored_context([(-1.1, -1.1), (1.1, -1.1), (1.1, 1.1), (-1.1, -1.1), (1.1, 1.1), (-1.1, 1.1)], colors,
                             width=48, height=40, antialias=antialias, dither=True)
        gl.drawArrays(gl.TRIANGLES, 0, 6)
        frames.append(tinygl.framebuffer(gl).copy())
    if gouraud:
        assert np.abs(channels(frames[0]) - channels(frames[1])).max() <= 1 and len(np.unique(frames[0])) > 100
    else:
        assert np.array_equal(frames[0], frames[1]) and len(np.unique(frames[0])) > 1   # dithered: several words


def _scissor_outside(scene):
    """Pixels (row 0 at the top) outside the scissor box of any draw that enables the scissor test."""
    outside = np.zeros((scene.height, scene.width), bool)
    for step in scene.steps:
        if not step.is_clear and E.SCISSOR_TEST in step.state.enable and step.state.scissor:
            x, y, w, h = step.state.scissor
            inside = np.zeros_like(outside)
            inside[scene.height - (y + h):scene.height - y, x:x + w] = True
            outside |= ~inside
    return outside


def _compared_scenes():
    return [s for s in S.conformance_scenes()
            if s.target == "panel" and s.name not in NOT_COMPARED
            and not any(not step.is_clear and step.mode in LINE_MODES for step in s.steps)]


@pytest.fixture(scope="module")
def ref():
    return llvmpipe.required()


@pytest.fixture(scope="module")
def tiny():
    return AntialiasedRenderer()


@pytest.mark.parametrize("scene", _compared_scenes(), ids=lambda s: s.name)
def test_matches_llvmpipe_4x_multisampling(scene, ref, tiny):
    got = tiny.render(scene)
    want = ref.render_multisampled(scene)
    exempt = _scissor_outside(scene) | (scene.exempt if scene.exempt is not None else False)
    steps = np.abs(channels(got) - channels(want)).max(axis=-1)
    plain = S.TinyglRenderer().render(scene)
    latitude = SHADING_LATITUDE.get(scene.name)
    if latitude is not None:
        edge = (got != plain) | (want != ref.render(scene))
        assert steps[edge].max() <= latitude and np.count_nonzero(steps > 1) <= 0.002 * steps.size
        exempt = exempt | edge
    bad = np.argwhere((steps > 1) & ~exempt)
    assert not len(bad), f"{scene.name}: {len(bad)} pixels off by more than one step, first (row, col) {bad[0]}"
    outside = _scissor_outside(scene)                                 # outside the scissor: untouched
    assert np.array_equal(got[outside], plain[outside])


def test_the_antialiased_colour_cube_golden():
    """The book's colour cube (examples/cube.py, frame 0) on an antialiased 240x240 context: interiors as the
    single-sampled golden's (up to the per-sample Gouraud rounding), the silhouette's stair steps blended."""
    from golden import check_golden

    from tinygl.app import frames, load_example

    fbs = []
    for antialias in (False, True):
        gl = tinygl.create_context(240, 240, antialias=antialias)
        fbs.append(next(iter(frames(load_example("cube"), gl, 1))).copy())
        assert gl.getError() == gl.NO_ERROR
    plain, aa = fbs
    changed = plain != aa
    assert 0.005 < changed.mean() < 0.1                       # the edges, not the faces
    assert np.abs(channels(plain) - channels(aa)).max(axis=-1)[changed].mean() > 1.5
    check_golden("antialias-cube-000", aa)
