"""WebGL's error model: each misuse records its error code for getError, draws nothing and raises nothing."""
from __future__ import annotations

import sys
import types
from types import SimpleNamespace

import numpy as np
import pytest
from gl_helpers import PipelineRecorder, array_buffer, pass_program, recorder  # noqa: F401 (fixture)
from hypothesis import given
from hypothesis import strategies as st

import tinygl
from tinygl.core import enums as E

INVALID_ENUM, INVALID_VALUE, INVALID_OPERATION = E.INVALID_ENUM, E.INVALID_VALUE, E.INVALID_OPERATION


def scene():
    """A context ready to draw 3 vertices: pass-through program, vec2 FLOAT positions, 3 UNSIGNED_BYTE indices."""
    gl = tinygl.create_context(8, 8)
    program = pass_program(gl)
    vbuf = array_buffer(gl, np.array([-1, -1, 0, 1, 1, -1], dtype=np.float32))
    pos = gl.getAttribLocation(program, "vPosition")
    gl.vertexAttribPointer(pos, 2, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(pos)
    ebuf = gl.createBuffer()
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ebuf)
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, np.array([0, 1, 2, 3], dtype=np.uint8), gl.STATIC_DRAW)
    theta = gl.getUniformLocation(program, "theta")
    assert gl.getError() == gl.NO_ERROR
    return SimpleNamespace(gl=gl, program=program, vbuf=vbuf, ebuf=ebuf, pos=pos, theta=theta)


def other_program(s):
    p = tinygl.create_program(s.gl, tinygl.gl.program.VertexShader(lambda a, u: a, {}, {"m": "mat4"}, {}),
                              tinygl.gl.program.FragmentShader(lambda v, u, b: v, None, {}, {}))
    return p


CASES = [
    # draws
    ("drawArrays bad mode", lambda s: s.gl.drawArrays(0x0007, 0, 3), INVALID_ENUM),
    ("drawArrays negative count", lambda s: s.gl.drawArrays(E.TRIANGLES, 0, -1), INVALID_VALUE),
    ("drawArrays negative first", lambda s: s.gl.drawArrays(E.TRIANGLES, -1, 3), INVALID_VALUE),
    ("drawArrays past buffer end", lambda s: s.gl.drawArrays(E.TRIANGLES, 1, 3), INVALID_OPERATION),
    ("drawArrays no program", lambda s: (s.gl.useProgram(None), s.gl.drawArrays(E.TRIANGLES, 0, 3)),
     INVALID_OPERATION),
    ("drawArrays enabled attrib without buffer",
     lambda s: (s.gl.bindBuffer(E.ARRAY_BUFFER, None), s.gl.vertexAttribPointer(5, 4, E.FLOAT, False, 0, 0),
                s.gl.enableVertexAttribArray(5), s.gl.drawArrays(E.TRIANGLES, 0, 3)), INVALID_OPERATION),
    ("drawArrays after deleting the vertex buffer",
     lambda s: (s.gl.deleteBuffer(s.vbuf), s.gl.drawArrays(E.TRIANGLES, 0, 3)), INVALID_OPERATION),
    ("drawElements bad mode", lambda s: s.gl.drawElements(0x0100, 3, E.UNSIGNED_BYTE, 0), INVALID_ENUM),
    ("drawElements UNSIGNED_INT", lambda s: s.gl.drawElements(E.TRIANGLES, 3, E.UNSIGNED_INT, 0), INVALID_ENUM),
    ("drawElements FLOAT indices", lambda s: s.gl.drawElements(E.TRIANGLES, 3, E.FLOAT, 0), INVALID_ENUM),
    ("drawElements negative count", lambda s: s.gl.drawElements(E.TRIANGLES, -3, E.UNSIGNED_BYTE, 0),
     INVALID_VALUE),
    ("drawElements negative offset", lambda s: s.gl.drawElements(E.TRIANGLES, 3, E.UNSIGNED_BYTE, -1),
     INVALID_VALUE),
    ("drawElements misaligned offset", lambda s: s.gl.drawElements(E.TRIANGLES, 1, E.UNSIGNED_SHORT, 1),
     INVALID_OPERATION),
    ("drawElements past index buffer end", lambda s: s.gl.drawElements(E.TRIANGLES, 5, E.UNSIGNED_BYTE, 0),
     INVALID_OPERATION),
    ("drawElements index out of vertex range", lambda s: s.gl.drawElements(E.TRIANGLES, 3, E.UNSIGNED_BYTE, 1),
     INVALID_OPERATION),
    ("drawElements no element buffer",
     lambda s: (s.gl.bindBuffer(E.ELEMENT_ARRAY_BUFFER, None), s.gl.drawElements(E.TRIANGLES, 3, E.UNSIGNED_BYTE, 0)),
     INVALID_OPERATION),
    ("drawElements no program",
     lambda s: (s.gl.useProgram(None), s.gl.drawElements(E.TRIANGLES, 3, E.UNSIGNED_BYTE, 0)), INVALID_OPERATION),
    ("drawArrays more vertices than the implementation limit",
     lambda s: (s.gl.disableVertexAttribArray(s.pos), s.gl.drawArrays(E.POINTS, 0, 1 << 23)), E.OUT_OF_MEMORY),
    # buffers
    ("bufferData beyond the implementation limit", lambda s: s.gl.bufferData(E.ARRAY_BUFFER, 1 << 29, E.STATIC_DRAW),
     E.OUT_OF_MEMORY),
    ("bindBuffer bad target", lambda s: s.gl.bindBuffer(E.TEXTURE_2D, s.vbuf), INVALID_ENUM),
    ("bindBuffer array buffer as elements", lambda s: s.gl.bindBuffer(E.ELEMENT_ARRAY_BUFFER, s.vbuf),
     INVALID_OPERATION),
    ("bindBuffer deleted buffer", lambda s: (s.gl.deleteBuffer(s.vbuf), s.gl.bindBuffer(E.ARRAY_BUFFER, s.vbuf)),
     INVALID_OPERATION),
    ("bindBuffer other context's buffer",
     lambda s: s.gl.bindBuffer(E.ARRAY_BUFFER, tinygl.create_context(2, 2).createBuffer()), INVALID_OPERATION),
    ("bufferData bad target", lambda s: s.gl.bufferData(E.FRAMEBUFFER, 4, E.STATIC_DRAW), INVALID_ENUM),
    ("bufferData bad usage", lambda s: s.gl.bufferData(E.ARRAY_BUFFER, 4, E.FLOAT), INVALID_ENUM),
    ("bufferData negative size", lambda s: s.gl.bufferData(E.ARRAY_BUFFER, -4, E.STATIC_DRAW), INVALID_VALUE),
    ("bufferData None", lambda s: s.gl.bufferData(E.ARRAY_BUFFER, None, E.STATIC_DRAW), INVALID_VALUE),
    ("bufferData nothing bound",
     lambda s: (s.gl.bindBuffer(E.ARRAY_BUFFER, None), s.gl.bufferData(E.ARRAY_BUFFER, 4, E.STATIC_DRAW)),
     INVALID_OPERATION),
    ("bufferSubData past end", lambda s: s.gl.bufferSubData(E.ARRAY_BUFFER, 20, b"\0" * 8), INVALID_VALUE),
    ("bufferSubData negative offset", lambda s: s.gl.bufferSubData(E.ARRAY_BUFFER, -1, b"\0"), INVALID_VALUE),
    ("getBufferParameter bad pname", lambda s: s.gl.getBufferParameter(E.ARRAY_BUFFER, E.BUFFER_USAGE + 7),
     INVALID_ENUM),
    # vertex attributes
    ("vertexAttribPointer index -1", lambda s: s.gl.vertexAttribPointer(-1, 2, E.FLOAT, False, 0, 0), INVALID_VALUE),
    ("vertexAttribPointer index too big", lambda s: s.gl.vertexAttribPointer(16, 2, E.FLOAT, False, 0, 0),
     INVALID_VALUE),
    ("vertexAttribPointer size 0", lambda s: s.gl.vertexAttribPointer(0, 0, E.FLOAT, False, 0, 0), INVALID_VALUE),
    ("vertexAttribPointer size 5", lambda s: s.gl.vertexAttribPointer(0, 5, E.FLOAT, False, 0, 0), INVALID_VALUE),
    ("vertexAttribPointer INT type", lambda s: s.gl.vertexAttribPointer(0, 2, E.INT, False, 0, 0), INVALID_ENUM),
    ("vertexAttribPointer stride 256", lambda s: s.gl.vertexAttribPointer(0, 1, E.BYTE, False, 256, 0),
     INVALID_VALUE),
    ("vertexAttribPointer negative stride", lambda s: s.gl.vertexAttribPointer(0, 2, E.FLOAT, False, -4, 0),
     INVALID_VALUE),
    ("vertexAttribPointer negative offset", lambda s: s.gl.vertexAttribPointer(0, 2, E.FLOAT, False, 0, -4),
     INVALID_VALUE),
    ("vertexAttribPointer misaligned offset", lambda s: s.gl.vertexAttribPointer(0, 2, E.FLOAT, False, 0, 2),
     INVALID_OPERATION),
    ("vertexAttribPointer misaligned stride", lambda s: s.gl.vertexAttribPointer(0, 2, E.SHORT, False, 5, 0),
     INVALID_OPERATION),
    ("vertexAttribPointer offset without buffer",
     lambda s: (s.gl.bindBuffer(E.ARRAY_BUFFER, None), s.gl.vertexAttribPointer(0, 2, E.FLOAT, False, 0, 8)),
     INVALID_OPERATION),
    ("enableVertexAttribArray 16", lambda s: s.gl.enableVertexAttribArray(16), INVALID_VALUE),
    ("disableVertexAttribArray -1", lambda s: s.gl.disableVertexAttribArray(-1), INVALID_VALUE),
    ("vertexAttrib4fv too short", lambda s: s.gl.vertexAttrib4fv(0, [1.0, 2.0, 3.0]), INVALID_VALUE),
    ("vertexAttrib1f bad index", lambda s: s.gl.vertexAttrib1f(99, 1.0), INVALID_VALUE),
    ("getVertexAttrib bad pname", lambda s: s.gl.getVertexAttrib(0, E.BUFFER_SIZE), INVALID_ENUM),
    # programs and uniforms
    ("useProgram unlinked", lambda s: s.gl.useProgram(s.gl.createProgram()), INVALID_OPERATION),
    ("getAttribLocation unlinked", lambda s: s.gl.getAttribLocation(s.gl.createProgram(), "x"), INVALID_OPERATION),
    ("bindAttribLocation gl_ prefix", lambda s: s.gl.bindAttribLocation(s.program, 0, "gl_Vertex"),
     INVALID_OPERATION),
    ("bindAttribLocation index too big", lambda s: s.gl.bindAttribLocation(s.program, 16, "a"), INVALID_VALUE),
    ("createShader bad type", lambda s: s.gl.createShader(E.FLOAT), INVALID_ENUM),
    ("attachShader twice",
     lambda s: (lambda p, sh: (s.gl.attachShader(p, sh), s.gl.attachShader(p, sh)))(
         s.gl.createProgram(), s.gl.createShader(E.VERTEX_SHADER)), INVALID_OPERATION),
    ("uniform1i on float", lambda s: s.gl.uniform1i(s.theta, 1), INVALID_OPERATION),
    ("uniform2f on float", lambda s: s.gl.uniform2f(s.theta, 1.0, 2.0), INVALID_OPERATION),
    ("uniform1fv two values on non-array", lambda s: s.gl.uniform1fv(s.theta, [1.0, 2.0]), INVALID_OPERATION),
    ("uniform1fv empty", lambda s: s.gl.uniform1fv(s.theta, []), INVALID_VALUE),
    ("uniformMatrix4fv on float", lambda s: s.gl.uniformMatrix4fv(s.theta, False, np.zeros(16)), INVALID_OPERATION),
    ("uniform with no program", lambda s: (s.gl.useProgram(None), s.gl.uniform1f(s.theta, 1.0)), INVALID_OPERATION),
    ("uniform location of another program",
     lambda s: (s.gl.useProgram(other_program(s)), s.gl.uniform1f(s.theta, 1.0)), INVALID_OPERATION),
    ("uniformMatrix4fv transpose true",
     lambda s: (lambda p: (s.gl.useProgram(p), s.gl.uniformMatrix4fv(s.gl.getUniformLocation(p, "m"), True,
                                                                    np.zeros(16))))(other_program(s)),
     INVALID_VALUE),
    ("uniformMatrix4fv 15 values",
     lambda s: (lambda p: (s.gl.useProgram(p), s.gl.uniformMatrix4fv(s.gl.getUniformLocation(p, "m"), False,
                                                                    np.zeros(15))))(other_program(s)),
     INVALID_VALUE),
    ("uniformMatrix3fv on mat4",
     lambda s: (lambda p: (s.gl.useProgram(p), s.gl.uniformMatrix3fv(s.gl.getUniformLocation(p, "m"), False,
                                                                    np.zeros(9))))(other_program(s)),
     INVALID_OPERATION),
    ("getProgramParameter bad pname", lambda s: s.gl.getProgramParameter(s.program, E.BUFFER_SIZE), INVALID_ENUM),
    ("getActiveAttrib past end", lambda s: s.gl.getActiveAttrib(s.program, 5), INVALID_VALUE),
    # fixed-function state
    ("enable bad cap", lambda s: s.gl.enable(E.TEXTURE_2D), INVALID_ENUM),
    ("disable bad cap", lambda s: s.gl.disable(E.LINE_WIDTH), INVALID_ENUM),
    ("isEnabled bad cap", lambda s: s.gl.isEnabled(E.FLOAT), INVALID_ENUM),
    ("depthFunc bad", lambda s: s.gl.depthFunc(E.KEEP), INVALID_ENUM),
    ("depthRange near > far", lambda s: s.gl.depthRange(0.8, 0.2), INVALID_OPERATION),
    ("cullFace bad", lambda s: s.gl.cullFace(E.CCW), INVALID_ENUM),
    ("frontFace bad", lambda s: s.gl.frontFace(E.BACK), INVALID_ENUM),
    ("lineWidth 0", lambda s: s.gl.lineWidth(0.0), INVALID_VALUE),
    ("lineWidth NaN", lambda s: s.gl.lineWidth(float("nan")), INVALID_VALUE),
    ("viewport negative width", lambda s: s.gl.viewport(0, 0, -1, 4), INVALID_VALUE),
    ("scissor negative height", lambda s: s.gl.scissor(0, 0, 4, -1), INVALID_VALUE),
    ("clear bad bit", lambda s: s.gl.clear(E.COLOR_BUFFER_BIT | 0x1), INVALID_VALUE),
    ("blendFunc bad factor", lambda s: s.gl.blendFunc(E.ONE, E.FLOAT), INVALID_ENUM),
    ("blendFunc SRC_ALPHA_SATURATE as destination", lambda s: s.gl.blendFunc(E.ONE, E.SRC_ALPHA_SATURATE),
     INVALID_ENUM),
    ("blendFunc constant colour with constant alpha", lambda s: s.gl.blendFunc(E.CONSTANT_COLOR, E.CONSTANT_ALPHA),
     INVALID_OPERATION),
    ("blendEquation bad", lambda s: s.gl.blendEquation(0x8007), INVALID_ENUM),  # MIN_EXT needs an extension
    ("blendEquationSeparate bad alpha", lambda s: s.gl.blendEquationSeparate(E.FUNC_ADD, E.ONE), INVALID_ENUM),
    ("getParameter bad pname", lambda s: s.gl.getParameter(E.FLOAT), INVALID_ENUM),
    ("hint bad target", lambda s: s.gl.hint(E.TEXTURE_2D, E.NICEST), INVALID_ENUM),
    ("hint bad mode", lambda s: s.gl.hint(E.GENERATE_MIPMAP_HINT, E.NEAREST), INVALID_ENUM),
    ("pixelStorei bad pname", lambda s: s.gl.pixelStorei(E.TEXTURE_2D, 1), INVALID_ENUM),
    ("pixelStorei bad alignment", lambda s: s.gl.pixelStorei(E.PACK_ALIGNMENT, 3), INVALID_VALUE),
    ("readPixels beyond the implementation limit",
     lambda s: s.gl.readPixels(0, 0, 1 << 13, 1 << 13, E.RGBA, E.UNSIGNED_BYTE), E.OUT_OF_MEMORY),
    ("readPixels negative width", lambda s: s.gl.readPixels(0, 0, -1, 1, E.RGBA, E.UNSIGNED_BYTE), INVALID_VALUE),
    ("readPixels bad format", lambda s: s.gl.readPixels(0, 0, 1, 1, E.FLOAT, E.UNSIGNED_BYTE), INVALID_ENUM),
    ("readPixels RGB UNSIGNED_BYTE", lambda s: s.gl.readPixels(0, 0, 1, 1, E.RGB, E.UNSIGNED_BYTE),
     INVALID_OPERATION),
    ("readPixels wrong array type",
     lambda s: s.gl.readPixels(0, 0, 1, 1, E.RGBA, E.UNSIGNED_BYTE, np.zeros(4, dtype=np.float32)),
     INVALID_OPERATION),
    ("readPixels array too small",
     lambda s: s.gl.readPixels(0, 0, 2, 2, E.RGBA, E.UNSIGNED_BYTE, np.zeros(15, dtype=np.uint8)),
     INVALID_OPERATION),
]


@pytest.mark.parametrize("action,expected", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_misuse_records_error_and_draws_nothing(recorder, action, expected):
    s = scene()
    action(s)
    assert s.gl.getError() == expected
    assert s.gl.getError() == E.NO_ERROR  # reading clears it
    assert recorder.draws == []
    assert not s.gl.default_framebuffer.color.any()


def test_valid_scene_draws(recorder):
    """The scene itself is valid: both draw calls reach the pipeline (so the table above can fail)."""
    s = scene()
    s.gl.drawArrays(E.TRIANGLES, 0, 3)
    s.gl.drawElements(E.TRIANGLES, 3, E.UNSIGNED_BYTE, 0)
    assert s.gl.getError() == E.NO_ERROR
    assert len(recorder.draws) == 2


def test_first_error_is_kept_until_read(recorder):
    s = scene()
    s.gl.enable(E.FLOAT)  # INVALID_ENUM
    s.gl.lineWidth(-1)  # INVALID_VALUE, not recorded over the first
    assert s.gl.getError() == E.INVALID_ENUM
    assert s.gl.getError() == E.NO_ERROR
    s.gl.lineWidth(-1)
    assert s.gl.getError() == E.INVALID_VALUE


def test_state_unchanged_by_failed_calls():
    gl = tinygl.create_context(8, 8)
    gl.depthFunc(E.KEEP)
    gl.cullFace(E.CCW)
    gl.viewport(1, 1, -2, 2)
    gl.blendFunc(E.CONSTANT_COLOR, E.CONSTANT_ALPHA)
    assert gl.getParameter(E.DEPTH_FUNC) == E.LESS
    assert gl.getParameter(E.CULL_FACE_MODE) == E.BACK
    assert list(gl.getParameter(E.VIEWPORT)) == [0, 0, 8, 8]
    assert gl.getParameter(E.BLEND_SRC_RGB) == E.ONE and gl.getParameter(E.BLEND_DST_RGB) == E.ZERO


@pytest.mark.parametrize("action", [
    lambda gl: gl.bindBuffer(E.ARRAY_BUFFER, 3),
    lambda gl: gl.bufferData(E.ARRAY_BUFFER, [1.0, 2.0], E.STATIC_DRAW),
    lambda gl: gl.useProgram("program"),
    lambda gl: gl.uniform1f("loc", 1.0),
    lambda gl: gl.enable("DEPTH_TEST"),
])
def test_wrong_python_types_raise_type_error(action):
    """Where WebGL's bindings throw TypeError (not a GL error), so does tinygl."""
    gl = tinygl.create_context(4, 4)
    buf = gl.createBuffer()
    gl.bindBuffer(E.ARRAY_BUFFER, buf)
    with pytest.raises(TypeError):
        action(gl)


# -- any sequence of calls with any arguments: WebGL errors or TypeError, never a crash --------------------
METHODS = {
    "bindBuffer": 2, "bufferData": 3, "bufferSubData": 3, "deleteBuffer": 1, "getBufferParameter": 2,
    "vertexAttribPointer": 6, "enableVertexAttribArray": 1, "disableVertexAttribArray": 1, "vertexAttrib4f": 5,
    "vertexAttrib2fv": 2, "getVertexAttrib": 2, "useProgram": 1, "getAttribLocation": 2, "getUniformLocation": 2,
    "uniform1f": 2, "uniform4fv": 2, "uniform1i": 2, "uniformMatrix4fv": 3, "drawArrays": 3, "drawElements": 4,
    "viewport": 4, "scissor": 4, "clearColor": 4, "clearDepth": 1, "clear": 1, "enable": 1, "disable": 1,
    "isEnabled": 1, "depthFunc": 1, "depthMask": 1, "depthRange": 2, "colorMask": 4, "cullFace": 1,
    "frontFace": 1, "lineWidth": 1, "polygonOffset": 2, "blendFunc": 2, "blendFuncSeparate": 4,
    "blendEquation": 1, "blendColor": 4, "getParameter": 1, "readPixels": 6, "pixelStorei": 2, "hint": 2,
}
ENUMS = sorted({v for k, v in vars(E).items() if k.isupper() and isinstance(v, int)})
NUMBERS = st.one_of(
    st.sampled_from([-1, 0, 1, 2, 3, 4, 5, 7, 8, 16, 255, 256, 1 << 31, -(1 << 31), 1 << 70]),
    st.sampled_from(ENUMS),
    st.sampled_from([0.5, -0.25, 2.0, float("nan"), float("inf"), float("-inf")]),
)


@given(calls=st.lists(st.tuples(st.sampled_from(sorted(METHODS)), st.lists(st.integers(0, 9), min_size=6,
                                                                             max_size=6),
                                st.lists(NUMBERS, min_size=6, max_size=6)), max_size=25))
def test_random_call_sequences_never_crash(calls):
    with pytest.MonkeyPatch.context() as mp:
        rec = PipelineRecorder()
        mp.setitem(sys.modules, "tinygl.pipeline.draw", types.SimpleNamespace(draw=rec.draw))
        mp.setitem(sys.modules, "tinygl.pipeline.ops", types.SimpleNamespace(clear=rec.clear))
        s = scene()
        objects = [None, s.vbuf, s.ebuf, s.program, s.theta, np.zeros(6, dtype=np.float32), b"\0" * 8,
                   np.zeros(64, dtype=np.uint8), "vPosition", True]
        for name, picks, numbers in calls:
            args = [objects[p] if p < len(objects) else numbers[i] for i, p in enumerate(picks)]
            try:
                getattr(s.gl, name)(*args[:METHODS[name]])
            except TypeError:
                pass  # WebGL's bindings throw TypeError for wrong argument types too
            assert s.gl.getError() in (E.NO_ERROR, E.INVALID_ENUM, E.INVALID_VALUE, E.INVALID_OPERATION,
                                       E.OUT_OF_MEMORY)
        for call in rec.draws:  # whatever reached the pipeline is well formed
            n = next(iter(call["attributes"].values())).shape[0]
            assert call["indices"].min() >= 0 and call["indices"].max() < n
            assert all(a.shape == (n, 4) and a.dtype == np.float64 for a in call["attributes"].values())
