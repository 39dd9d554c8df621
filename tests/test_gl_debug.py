"""create_context(debug=True): the first GL error raises with the call and the reason; the default stays silent."""
import numpy as np
import pytest

import tinygl
from tinygl import fragment_shader, vertex_shader
from tinygl.gl.debug import GLDebugError
from tinygl.mv import flatten, vec2


@vertex_shader(attributes={"vPosition": "vec4"})
def vshader(a, u):
    return a["vPosition"]


@fragment_shader
def fshader(v, u, b):
    return np.array([1.0, 0.0, 0.0, 1.0])


def triangle_context(debug: bool, data) -> tinygl.WebGLRenderingContext:
    gl = tinygl.create_context(16, 16, debug=debug)
    program = tinygl.create_program(gl, vshader, fshader)
    gl.useProgram(program)
    gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer())
    gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW)
    loc = gl.getAttribLocation(program, "vPosition")
    gl.vertexAttribPointer(loc, 2, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(loc)
    return gl


TRIANGLE = flatten([vec2(-1, -1), vec2(0, 1), vec2(1, -1)])  # 3 vertices, 24 bytes of float32


def test_count_past_the_buffer_raises_with_the_call_and_the_attribute():
    gl = triangle_context(True, TRIANGLE)
    with pytest.raises(GLDebugError) as info:
        gl.drawArrays(gl.TRIANGLES, 0, 6)
    e = info.value
    assert e.code == gl.INVALID_OPERATION and e.call == "drawArrays(4, 0, 6)"
    # 24 bytes of 2 x FLOAT hold 3 vertices (hand count), and the message says which attribute
    assert "'vPosition' (location 0) buffer holds 3 vertices (24 bytes" in e.reason
    assert gl.getError() == gl.INVALID_OPERATION  # recorded as well, as WebGL would


def test_the_same_mistake_is_silent_by_default():
    gl = triangle_context(False, TRIANGLE)
    gl.drawArrays(gl.TRIANGLES, 0, 6)
    assert gl.getError() == gl.INVALID_OPERATION
    assert not tinygl.framebuffer(gl).any()  # nothing drawn, nothing raised


def test_float64_vertex_data_is_refused_in_debug_and_draws_nothing_by_default():
    data = np.array([-1, -1, 0, 1, 1, -1], dtype=np.float64)
    with pytest.raises(GLDebugError, match="float64 data"):
        triangle_context(True, data)
    gl = triangle_context(False, data)  # WebGL-silent: 48 bytes read as float32 garbage
    gl.drawArrays(gl.TRIANGLES, 0, 3)
    assert gl.getError() == gl.NO_ERROR
    assert np.count_nonzero(tinygl.framebuffer(gl) == 0xF800) == 0  # the "triangle" is not on the panel


def test_other_errors_name_the_failed_check():
    gl = tinygl.create_context(16, 16, debug=True)
    with pytest.raises(GLDebugError) as info:
        gl.drawArrays(0x1234, 0, 3)
    assert info.value.code == gl.INVALID_ENUM and info.value.call == "drawArrays(4660, 0, 3)"
    assert "mode not in MODES" in info.value.reason
    with pytest.raises(GLDebugError, match=r"drawArrays\(4, 0, 3\): INVALID_OPERATION: failed check `self._program is None"):
        gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer())
        gl.drawArrays(gl.TRIANGLES, 0, 3)


def test_a_correct_program_runs_unchanged_in_debug():
    gl = triangle_context(True, TRIANGLE)
    gl.drawArrays(gl.TRIANGLES, 0, 3)
    plain = triangle_context(False, TRIANGLE)
    plain.drawArrays(plain.TRIANGLES, 0, 3)
    assert tinygl.frame_crc32(tinygl.framebuffer(gl)) == tinygl.frame_crc32(tinygl.framebuffer(plain))
    assert np.count_nonzero(tinygl.framebuffer(gl) == 0xF800) > 0
