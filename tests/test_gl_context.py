"""The context's state machine: constants, getParameter round trips, render-state snapshots, readPixels, clear."""
from __future__ import annotations

import zlib

import numpy as np
import pytest
from gl_helpers import array_buffer, pass_program, pass_vshader, recorder  # noqa: F401 (fixture)

import tinygl
from tinygl.core import enums as E


def test_every_enum_is_a_context_attribute():
    gl = tinygl.create_context(4, 4)
    names = [n for n in dir(E) if n.isupper()]
    assert len(names) > 250
    for name in names:
        assert getattr(gl, name) == getattr(E, name), name
    assert (gl.TRIANGLES, gl.FLOAT, gl.COLOR_BUFFER_BIT, gl.TEXTURE5) == (4, 0x1406, 0x4000, 0x84C5)
    gl.depthMask(gl.FALSE)  # as the book writes it
    assert gl.getParameter(gl.DEPTH_WRITEMASK) is False


def test_context_size_and_framebuffer_identity():
    gl = tinygl.create_context(20, 10)
    assert (gl.drawingBufferWidth, gl.drawingBufferHeight) == (20, 10)
    fb = tinygl.framebuffer(gl)
    assert fb.shape == (10, 20) and fb.dtype == np.uint16
    assert tinygl.framebuffer(gl) is fb
    assert tinygl.frame_crc32(fb) == zlib.crc32(bytes(20 * 10 * 2))
    with pytest.raises(ValueError):
        tinygl.create_context(0, 10)
    with pytest.raises(ValueError):
        tinygl.create_context(10, 5000)


def test_defaults_match_webgl():
    gl = tinygl.create_context(32, 24)
    assert gl.getParameter(gl.VIEWPORT).tolist() == [0, 0, 32, 24]
    assert gl.getParameter(gl.SCISSOR_BOX).tolist() == [0, 0, 32, 24]
    assert gl.getParameter(gl.COLOR_CLEAR_VALUE).tolist() == [0, 0, 0, 0]
    assert gl.getParameter(gl.DEPTH_CLEAR_VALUE) == 1.0
    assert gl.getParameter(gl.DEPTH_RANGE).tolist() == [0.0, 1.0]
    assert gl.getParameter(gl.DEPTH_FUNC) == gl.LESS
    assert gl.getParameter(gl.DEPTH_WRITEMASK) is True
    assert gl.getParameter(gl.COLOR_WRITEMASK) == [True, True, True, True]
    assert gl.getParameter(gl.CULL_FACE_MODE) == gl.BACK
    assert gl.getParameter(gl.FRONT_FACE) == gl.CCW
    assert gl.getParameter(gl.LINE_WIDTH) == 1.0
    assert gl.isEnabled(gl.DITHER) is True  # ES 2.0 section 4.1.6: dither starts enabled
    for cap in (gl.DEPTH_TEST, gl.CULL_FACE, gl.BLEND, gl.SCISSOR_TEST, gl.POLYGON_OFFSET_FILL, gl.STENCIL_TEST):
        assert gl.isEnabled(cap) is False
    assert gl.getParameter(gl.CURRENT_PROGRAM) is None
    assert gl.getVertexAttrib(3, gl.CURRENT_VERTEX_ATTRIB).tolist() == [0, 0, 0, 1]
    assert gl.getError() == gl.NO_ERROR


@pytest.mark.parametrize("pname,expected", [
    (E.SUBPIXEL_BITS, 8), (E.DEPTH_BITS, 16), (E.RED_BITS, 5), (E.GREEN_BITS, 6), (E.BLUE_BITS, 5),
    (E.ALPHA_BITS, 0), (E.STENCIL_BITS, 0), (E.MAX_VERTEX_ATTRIBS, 16),
    (E.IMPLEMENTATION_COLOR_READ_FORMAT, E.RGB), (E.IMPLEMENTATION_COLOR_READ_TYPE, E.UNSIGNED_SHORT_5_6_5),
])
def test_limits(pname, expected):
    assert tinygl.create_context(4, 4).getParameter(pname) == expected


def test_range_parameters_and_strings():
    gl = tinygl.create_context(4, 4)
    points = gl.getParameter(gl.ALIASED_POINT_SIZE_RANGE)
    assert points.dtype == np.float32 and points.tolist() == [1.0, 64.0]
    assert gl.getParameter(gl.ALIASED_LINE_WIDTH_RANGE).tolist() == [1.0, 1.0]
    dims = gl.getParameter(gl.MAX_VIEWPORT_DIMS)
    assert dims.dtype == np.int32 and dims.tolist() == [4096, 4096]
    for pname in (gl.VENDOR, gl.RENDERER, gl.VERSION, gl.SHADING_LANGUAGE_VERSION):
        assert isinstance(gl.getParameter(pname), str)
    assert gl.getParameter(gl.VERSION).startswith("WebGL 1.0")


def test_get_parameter_round_trips():
    gl = tinygl.create_context(64, 48)
    gl.viewport(1, 2, 30, 40)
    gl.scissor(3, 4, 5, 6)
    gl.clearColor(0.1, 0.2, 1.5, -1.0)
    gl.clearDepth(0.25)
    gl.depthRange(-0.5, 0.75)
    gl.depthMask(False)
    gl.colorMask(True, False, True, False)
    gl.cullFace(gl.FRONT_AND_BACK)
    gl.frontFace(gl.CW)
    gl.lineWidth(3.0)
    gl.polygonOffset(1.5, -2.0)
    gl.blendFuncSeparate(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA, gl.ONE, gl.ZERO)
    gl.blendEquationSeparate(gl.FUNC_SUBTRACT, gl.FUNC_REVERSE_SUBTRACT)
    gl.blendColor(0.5, 2.0, 0.25, 1.0)
    assert gl.getError() == gl.NO_ERROR
    vp = gl.getParameter(gl.VIEWPORT)
    assert vp.dtype == np.int32 and vp.tolist() == [1, 2, 30, 40]
    assert gl.getParameter(gl.SCISSOR_BOX).tolist() == [3, 4, 5, 6]
    cc = gl.getParameter(gl.COLOR_CLEAR_VALUE)
    assert cc.dtype == np.float32
    np.testing.assert_array_equal(cc, np.array([0.1, 0.2, 1.0, 0.0], dtype=np.float32))  # clamped, float32
    assert gl.getParameter(gl.DEPTH_CLEAR_VALUE) == 0.25
    assert gl.getParameter(gl.DEPTH_RANGE).tolist() == [0.0, 0.75]
    assert gl.getParameter(gl.DEPTH_WRITEMASK) is False
    assert gl.getParameter(gl.COLOR_WRITEMASK) == [True, False, True, False]
    assert gl.getParameter(gl.CULL_FACE_MODE) == gl.FRONT_AND_BACK
    assert gl.getParameter(gl.FRONT_FACE) == gl.CW
    assert gl.getParameter(gl.LINE_WIDTH) == 3.0
    assert (gl.getParameter(gl.POLYGON_OFFSET_FACTOR), gl.getParameter(gl.POLYGON_OFFSET_UNITS)) == (1.5, -2.0)
    assert [gl.getParameter(p) for p in (gl.BLEND_SRC_RGB, gl.BLEND_DST_RGB, gl.BLEND_SRC_ALPHA,
                                         gl.BLEND_DST_ALPHA)] == [gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA, gl.ONE,
                                                                  gl.ZERO]
    assert gl.getParameter(gl.BLEND_EQUATION_RGB) == gl.FUNC_SUBTRACT
    assert gl.getParameter(gl.BLEND_EQUATION) == gl.FUNC_SUBTRACT
    assert gl.getParameter(gl.BLEND_EQUATION_ALPHA) == gl.FUNC_REVERSE_SUBTRACT
    assert gl.getParameter(gl.BLEND_COLOR).tolist() == [0.5, 1.0, 0.25, 1.0]


@pytest.mark.parametrize("func", [E.NEVER, E.LESS, E.EQUAL, E.LEQUAL, E.GREATER, E.NOTEQUAL, E.GEQUAL, E.ALWAYS])
def test_all_depth_funcs(func):
    gl = tinygl.create_context(4, 4)
    gl.depthFunc(func)
    assert gl.getError() == gl.NO_ERROR and gl.getParameter(gl.DEPTH_FUNC) == func


@pytest.mark.parametrize("cap", [E.DEPTH_TEST, E.CULL_FACE, E.SCISSOR_TEST, E.DITHER, E.BLEND,
                                 E.POLYGON_OFFSET_FILL, E.STENCIL_TEST, E.SAMPLE_COVERAGE,
                                 E.SAMPLE_ALPHA_TO_COVERAGE])
def test_enable_disable_is_enabled(cap):
    gl = tinygl.create_context(4, 4)
    gl.enable(cap)
    assert gl.isEnabled(cap) is True and gl.getParameter(cap) is True
    gl.disable(cap)
    assert gl.isEnabled(cap) is False
    assert gl.getError() == gl.NO_ERROR


def test_viewport_clamps_to_limits():
    gl = tinygl.create_context(8, 8)
    gl.viewport(-100000, 100000, 10000, 5)
    assert gl.getParameter(gl.VIEWPORT).tolist() == [-4096, 4095, 4096, 5]


def test_vertex_attrib_state_queries():
    gl = tinygl.create_context(4, 4)
    buf = array_buffer(gl, np.zeros(8, dtype=np.int16))
    gl.vertexAttribPointer(2, 3, gl.SHORT, True, 8, 2)
    gl.enableVertexAttribArray(2)
    gl.vertexAttrib2fv(5, [0.5, 0.25])
    assert gl.getVertexAttrib(2, gl.VERTEX_ATTRIB_ARRAY_BUFFER_BINDING) is buf
    assert gl.getVertexAttrib(2, gl.VERTEX_ATTRIB_ARRAY_ENABLED) is True
    assert gl.getVertexAttrib(2, gl.VERTEX_ATTRIB_ARRAY_SIZE) == 3
    assert gl.getVertexAttrib(2, gl.VERTEX_ATTRIB_ARRAY_TYPE) == gl.SHORT
    assert gl.getVertexAttrib(2, gl.VERTEX_ATTRIB_ARRAY_NORMALIZED) is True
    assert gl.getVertexAttrib(2, gl.VERTEX_ATTRIB_ARRAY_STRIDE) == 8
    assert gl.getVertexAttribOffset(2, gl.VERTEX_ATTRIB_ARRAY_POINTER) == 2
    assert gl.getVertexAttrib(5, gl.CURRENT_VERTEX_ATTRIB).tolist() == [0.5, 0.25, 0.0, 1.0]
    assert gl.getError() == gl.NO_ERROR


# -- readPixels -------------------------------------------------------------------------------------

def test_read_pixels_bottom_left_origin_and_bit_replication():
    gl = tinygl.create_context(3, 2)
    fb = tinygl.framebuffer(gl)
    fb[0, 0] = 0xF800  # panel top-left: pure red -> window (0, 1)
    fb[1, 2] = 0x07E0  # panel bottom-right: pure green -> window (2, 0)
    fb[1, 0] = (0b10000 << 11) | (0b100000 << 5) | 0b00001  # r5=16, g6=32, b5=1
    px = gl.readPixels(0, 0, 3, 2, gl.RGBA, gl.UNSIGNED_BYTE)
    assert px.shape == (2, 3, 4) and px.dtype == np.uint8
    # row 0 of the result is window y = 0, the panel's bottom row
    assert px[0, 2].tolist() == [0, 255, 0, 255]
    assert px[1, 0].tolist() == [255, 0, 0, 255]
    # 16 -> 10000 100 = 132; 32 -> 100000 10 = 130; 1 -> 00001 000 = 8
    assert px[0, 0].tolist() == [132, 130, 8, 255]
    assert px[1, 1].tolist() == [0, 0, 0, 255]


def test_read_pixels_outside_untouched_or_zero_and_raw565():
    gl = tinygl.create_context(2, 2)
    fb = tinygl.framebuffer(gl)
    fb[:] = 0xFFFF
    out = np.full(3 * 3 * 4, 7, dtype=np.uint8)
    assert gl.readPixels(1, 1, 3, 3, gl.RGBA, gl.UNSIGNED_BYTE, out) is out
    img = out.reshape(3, 3, 4)
    assert img[0, 0].tolist() == [255, 255, 255, 255]  # window (1, 1) is inside
    assert (img[0, 1:] == 7).all() and (img[1:] == 7).all()  # the rest lies outside: left untouched
    fresh = gl.readPixels(1, 1, 3, 3, gl.RGBA, gl.UNSIGNED_BYTE)
    assert fresh[0, 0].tolist() == [255, 255, 255, 255] and not fresh[0, 1:].any() and not fresh[1:].any()
    fb[1, 0] = 0x1234
    raw = gl.readPixels(0, 0, 1, 1, gl.RGB, gl.UNSIGNED_SHORT_5_6_5)
    assert raw.tolist() == [[0x1234]]
    assert gl.getError() == gl.NO_ERROR


# -- clear and draw hand the pipeline the right state -------------------------------------------------

def test_clear_passes_colour_depth_and_state(recorder):
    gl = tinygl.create_context(8, 8)
    gl.clearColor(1.0, 0.5, 0.0, 1.0)
    gl.clearDepth(0.5)
    gl.enable(gl.SCISSOR_TEST)
    gl.scissor(1, 1, 2, 2)
    gl.clear(gl.COLOR_BUFFER_BIT)
    gl.clear(gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT)
    gl.clear(gl.STENCIL_BUFFER_BIT)  # no stencil buffer: nothing to do
    first, second = recorder.clears
    assert first["color"] == (1.0, 0.5, 0.0, 1.0) and first["depth"] is None
    assert second["color"] is None and second["depth"] == 0.5
    assert first["state"].scissor_test is True and first["state"].scissor_box == (1, 1, 2, 2)
    assert first["fb"] is gl.default_framebuffer
    assert len(recorder.clears) == 2


def test_draw_state_snapshot(recorder):
    gl = tinygl.create_context(8, 8)
    program = pass_program(gl)
    array_buffer(gl, np.zeros(8, dtype=np.float32))
    gl.vertexAttribPointer(0, 2, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(0)
    gl.enable(gl.DEPTH_TEST)
    gl.depthFunc(gl.LEQUAL)
    gl.enable(gl.CULL_FACE)
    gl.cullFace(gl.FRONT)
    gl.disable(gl.DITHER)
    gl.viewport(0, 0, 4, 4)
    gl.uniform1f(gl.getUniformLocation(program, "theta"), 0.5)
    gl.drawArrays(gl.LINE_LOOP, 0, 4)
    gl.depthFunc(gl.GREATER)  # after the draw: the snapshot must not change
    gl.uniform1f(gl.getUniformLocation(program, "theta"), 0.75)
    (call,) = recorder.draws
    st = call["state"]
    assert (st.depth_test, st.depth_func, st.cull_face, st.cull_face_mode, st.dither) == \
        (True, gl.LEQUAL, True, gl.FRONT, False)
    assert st.viewport == (0, 0, 4, 4)
    assert call["uniforms"] == {"theta": 0.5}
    assert call["program"] is program and call["mode"] == gl.LINE_LOOP
    assert call["fb"] is gl.default_framebuffer
    np.testing.assert_array_equal(call["indices"], [0, 1, 2, 3])


@pytest.mark.parametrize("mode", [E.POINTS, E.LINES, E.LINE_LOOP, E.LINE_STRIP, E.TRIANGLES, E.TRIANGLE_STRIP,
                                  E.TRIANGLE_FAN])
def test_all_modes_reach_the_pipeline(recorder, mode):
    gl = tinygl.create_context(4, 4)
    pass_program(gl)
    gl.drawArrays(mode, 0, 5)  # no arrays enabled: every attribute is its current value
    assert gl.getError() == gl.NO_ERROR
    (call,) = recorder.draws
    assert call["mode"] == mode
    np.testing.assert_array_equal(call["attributes"]["vPosition"], [[0, 0, 0, 1]] * 5)


def test_zero_count_draws_nothing(recorder):
    gl = tinygl.create_context(4, 4)
    pass_program(gl)
    gl.drawArrays(gl.TRIANGLES, 0, 0)
    assert recorder.draws == [] and gl.getError() == gl.NO_ERROR


# -- through the real pipeline ---------------------------------------------------------------------

def quad_scene(w: int = 8, h: int = 6):
    """A context with the pass-through program and a unit-colour quad buffer: 4 vec2 per quad, 3 quads:
    top half of clip space, left half, and the whole of it."""
    gl = tinygl.create_context(w, h)
    program = pass_program(gl)
    quads = [(-1, 0, 1, 1), (-1, -1, 0, 1), (-1, -1, 1, 1)]  # x0, y0, x1, y1
    verts = [v for x0, y0, x1, y1 in quads for v in ((x0, y0), (x1, y0), (x0, y1), (x1, y1))]
    array_buffer(gl, np.array(verts, dtype=np.float32))
    gl.vertexAttribPointer(gl.getAttribLocation(program, "vPosition"), 2, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(gl.getAttribLocation(program, "vPosition"))
    gl.vertexAttrib4f(gl.getAttribLocation(program, "vColor"), 1.0, 0.0, 0.0, 1.0)
    gl.disable(gl.DITHER)
    return gl


def test_real_draw_top_half_reads_back_at_high_window_y():
    """Clip y in [0, 1] is window y in [H/2, H): the panel's top rows, readPixels' last rows."""
    gl = quad_scene()
    gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4)
    assert gl.getError() == gl.NO_ERROR
    fb = tinygl.framebuffer(gl)
    assert (fb[:3] == 0xF800).all() and (fb[3:] == 0).all()
    px = gl.readPixels(0, 0, 8, 6, gl.RGBA, gl.UNSIGNED_BYTE)
    assert (px[3:] == [255, 0, 0, 255]).all()
    assert (px[:3] == [0, 0, 0, 255]).all()


def test_real_draw_elements_picks_the_left_quad():
    gl = quad_scene()
    ebuf = gl.createBuffer()
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ebuf)
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, np.array([0, 4, 5, 6, 6, 5, 7], dtype=np.uint8), gl.STATIC_DRAW)
    gl.drawElements(gl.TRIANGLES, 6, gl.UNSIGNED_BYTE, 1)  # indices 4 5 6 / 6 5 7: the left half
    assert gl.getError() == gl.NO_ERROR
    fb = tinygl.framebuffer(gl)
    assert (fb[:, :4] == 0xF800).all() and (fb[:, 4:] == 0).all()


def test_real_draw_clear_then_invalid_draw_changes_nothing():
    gl = quad_scene()
    fb = tinygl.framebuffer(gl)  # taken before drawing: the pipeline updates this very array
    gl.clearColor(0.0, 0.0, 1.0, 1.0)
    gl.clear(gl.COLOR_BUFFER_BIT)
    assert (fb == 0x001F).all()
    gl.drawArrays(gl.TRIANGLE_STRIP, 10, 4)  # past the end of the 12-vertex buffer
    assert gl.getError() == gl.INVALID_OPERATION
    assert (fb == 0x001F).all()


def test_real_draw_uniform_matrix_moves_geometry():
    """uniformMatrix4fv(flatten(translate(1, 0, 0))) moves the left-half quad to the right half."""

    @tinygl.vertex_shader(attributes={"vPosition": "vec4"}, uniforms={"M": "mat4"})
    def moved(a, u):
        m, p = u["M"], a["vPosition"]
        return np.stack([sum(m[i, j] * p[:, j] for j in range(4)) for i in range(4)], axis=1)

    @tinygl.fragment_shader
    def white(v, u, b):
        return np.ones(4)

    gl = tinygl.create_context(8, 6)
    program = tinygl.create_program(gl, moved, white)
    gl.useProgram(program)
    array_buffer(gl, np.array([-1, -1, 0, -1, -1, 1, 0, 1], dtype=np.float32))
    gl.vertexAttribPointer(0, 2, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(0)
    gl.uniformMatrix4fv(gl.getUniformLocation(program, "M"), False, tinygl.mv.flatten(tinygl.mv.translate(1, 0, 0)))
    gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4)
    assert gl.getError() == gl.NO_ERROR
    fb = tinygl.framebuffer(gl)
    assert (fb[:, 4:] == 0xFFFF).all() and (fb[:, :4] == 0).all()


def test_small_queries_and_pixel_store():
    gl = tinygl.create_context(4, 4)
    gl.hint(gl.GENERATE_MIPMAP_HINT, gl.NICEST)
    gl.sampleCoverage(2.0, True)
    gl.pixelStorei(gl.PACK_ALIGNMENT, 1)
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, True)
    assert gl.getParameter(gl.GENERATE_MIPMAP_HINT) == gl.NICEST
    assert gl.getParameter(gl.SAMPLE_COVERAGE_VALUE) == 1.0 and gl.getParameter(gl.SAMPLE_COVERAGE_INVERT) is True
    assert gl.getParameter(gl.PACK_ALIGNMENT) == 1 and gl.getParameter(gl.UNPACK_ALIGNMENT) == 4
    assert gl.getParameter(gl.UNPACK_FLIP_Y_WEBGL) is True
    assert gl.isContextLost() is False
    assert gl.getContextAttributes()["alpha"] is False and gl.getContextAttributes()["depth"] is True
    assert gl.getSupportedExtensions() == ["OES_element_index_uint", "OES_vertex_array_object", "ANGLE_instanced_arrays",
                                           "OES_standard_derivatives"]
    assert gl.getExtension("WEBGL_depth_texture") is None
    assert gl.getError() == gl.NO_ERROR


def test_nan_state_values_become_zero():
    """GL leaves NaN clamped values undefined; tinygl picks 0 so frames stay deterministic."""
    gl = tinygl.create_context(4, 4)
    nan = float("nan")
    gl.clearColor(nan, 0.5, nan, 1.0)
    gl.blendColor(nan, nan, nan, nan)
    gl.polygonOffset(nan, 2.0)
    assert gl.getParameter(gl.COLOR_CLEAR_VALUE).tolist() == [0.0, 0.5, 0.0, 1.0]
    assert gl.getParameter(gl.BLEND_COLOR).tolist() == [0.0, 0.0, 0.0, 0.0]
    assert gl.getParameter(gl.POLYGON_OFFSET_FACTOR) == 0.0
    gl.clearColor(1e300, -1e300, 0.25, 1 << 2000)
    assert gl.getParameter(gl.COLOR_CLEAR_VALUE).tolist() == [1.0, 0.0, 0.25, 1.0]
    assert gl.getError() == gl.NO_ERROR


def test_real_draw_discard_and_frag_coord():
    """A fragment shader discarding where gl_FragCoord.x < 4 leaves the left half untouched."""
    gl = quad_scene()

    @tinygl.fragment_shader(varyings={"fColor": "vec4"}, discard=True)
    def right_only(v, u, b):
        return v["fColor"], b.FragCoord[:, 0] < 4.0

    program = tinygl.create_program(gl, pass_vshader, right_only)
    gl.useProgram(program)
    gl.vertexAttrib4f(1, 0.0, 1.0, 0.0, 1.0)
    gl.drawArrays(gl.TRIANGLE_STRIP, 8, 4)  # the whole-viewport quad
    assert gl.getError() == gl.NO_ERROR
    fb = tinygl.framebuffer(gl)
    assert (fb[:, 4:] == 0x07E0).all() and (fb[:, :4] == 0).all()


def test_float_state_arguments_round_to_float32_as_numpy_does():
    """blendColor / clearColor (clamped), depthRange and polygonOffset store what numpy's float32 cast of each
    argument gives (the setters convert several at once), signs of zero and infinities included; NaN offsets -> 0."""
    rng = np.random.default_rng(3)
    pool = [0.0, -0.0, 1.0, 0.5, 1 / 3, 0.1, -0.25, 2.0, 1e39, -1e39, float("inf"), float("-inf"), float("nan"),
            3.4028235677973366e38, 3.4028235e38, 1e-46, -1e-46, 0, 1, 2, True, np.float64(0.7), "0.25"]

    def f32(x):
        with np.errstate(over="ignore"):
            return float(np.float32(float(x)))

    def clamp(v):
        return 1.0 if v > 1.0 else (v if v >= 0.0 else 0.0)

    def bits(values):
        return np.array(values, dtype=np.float64).view(np.uint64).tolist()

    gl = tinygl.create_context(4, 4)
    for _ in range(300):
        c = [pool[i] for i in rng.integers(0, len(pool), 4)]
        gl.blendColor(*c)
        gl.clearColor(*c)
        expected = [clamp(f32(x)) for x in c]
        assert bits(gl._state.blend_color) == bits(gl._clear_color) == bits(expected), c
        near, far = pool[rng.integers(0, len(pool))], pool[rng.integers(0, len(pool))]
        before = gl._state.depth_range
        gl.depthRange(near, far)
        n, f = f32(near), f32(far)
        if n > f:
            assert gl.getError() == E.INVALID_OPERATION and gl._state.depth_range == before
        else:
            assert bits(gl._state.depth_range) == bits([clamp(n), clamp(f)]), (near, far)
        gl.polygonOffset(near, far)
        assert bits([gl._state.polygon_offset_factor, gl._state.polygon_offset_units]) == bits(
            [v if v == v else 0.0 for v in (n, f)]), (near, far)
    assert gl.getError() == E.NO_ERROR


def test_a_float_setter_called_again_with_the_same_arguments_changes_nothing_and_nothing_stale() -> None:
    """depthRange, polygonOffset and blendColor skip a call whose argument bits equal their last successful call's
    while their fields still hold what it left: a repeated call keeps the values (and the snapshot), -0.0 after 0.0
    is a change, an invalid call records its error every time, and a field holding another value (written behind
    the setter's back, as a context reset would) is set again."""
    gl = tinygl.create_context(4, 4)
    calls = [(gl.depthRange, (0.25, 0.75), ("depth_range",)),
             (gl.polygonOffset, (1.5, -2.0), ("polygon_offset_factor", "polygon_offset_units")),
             (gl.blendColor, (0.0, 0.5, 0.25, 1.0), ("blend_color",))]
    for setter, args, fields in calls:
        setter(*args)
        values = [getattr(gl._state, f) for f in fields]
        snap = gl._render_state()
        setter(*args)
        assert [getattr(gl._state, f) for f in fields] == values and gl._render_state() is snap
        setter(*[int(a) if a == int(a) else a for a in args])     # ints of the same values: the same state
        assert gl._render_state() is snap
        signed = (-0.0,) + args[1:] if args[0] == 0.0 else args
        for f in fields:
            setattr(gl._state, f, 0.0 if f.startswith("polygon") else (0.0, 1.0) if f == "depth_range"
                    else (1.0, 1.0, 1.0, 1.0))
        gl._state_changed()
        setter(*signed)
        assert np.array_equal(np.array([getattr(gl._state, f) for f in fields], dtype=object).astype(float),
                              np.array(values, dtype=object).astype(float))
        if signed is not args:
            assert np.copysign(1.0, gl._state.blend_color[0]) == -1.0   # the sign of a zero is a change
    for _ in range(2):
        gl.depthRange(0.9, 0.1)
        assert gl.getError() == E.INVALID_OPERATION
    assert gl._state.depth_range == (0.25, 0.75)


def test_vertex_key_follows_enabled_arrays_however_they_are_switched() -> None:
    """vertex_key's enabled-array mask, updated by each enable/disable when it was current and recomputed when not,
    equals the mask read from the attributes after random switches (invalid indices included)."""
    gl = tinygl.create_context(4, 4)
    rng = np.random.default_rng(11)
    for _ in range(400):
        index = int(rng.integers(-1, 18))
        (gl.enableVertexAttribArray if rng.integers(2) else gl.disableVertexAttribArray)(index)
        gl.getError()
        if rng.integers(3) == 0:
            expected = sum(1 << i for i, a in enumerate(gl._attribs) if a.enabled)
            assert gl.vertex_key() == (gl.pointer_version, expected)
        if rng.integers(10) == 0:
            gl.vertexAttrib1f(0, float(rng.integers(4)))     # a pointer-version change in between
