"""Array uniforms: "vec4[3]" declarations, name / name[0] / name[i] locations, uniform*fv filling elements
from the location on, getUniform of one element, getActiveUniform's "name[0]" and size, errors."""
from __future__ import annotations

import numpy as np
import pytest

import tinygl
from tinygl import ShaderError, fragment_shader, vertex_shader


@vertex_shader(attributes={"vPosition": "vec4"}, uniforms={"lights": "vec4[3]", "weights": "float[2]"})
def vs(a, u):
    return a["vPosition"]


seen = {}


@fragment_shader(uniforms={"lights": "vec4[3]"})
def fs(v, u, b):
    seen["lights"] = np.array(u["lights"])
    return np.broadcast_to(u["lights"][1], (len(b.FrontFacing), 4))


def program_context():
    gl = tinygl.create_context(4, 4)
    prog = tinygl.create_program(gl, vs, fs)
    gl.useProgram(prog)
    return gl, prog


def test_locations_and_element_wise_setting():
    gl, prog = program_context()
    whole, second = gl.getUniformLocation(prog, "lights"), gl.getUniformLocation(prog, "lights[1]")
    assert gl.getUniformLocation(prog, "lights[0]").index == 0 and second.index == 1
    assert gl.getUniformLocation(prog, "lights[3]") is None and gl.getUniformLocation(prog, "nope[0]") is None
    gl.uniform4fv(whole, np.arange(12, dtype=np.float32))
    gl.uniform4fv(gl.getUniformLocation(prog, "lights[2]"), [9, 9, 9, 9, 7, 7, 7, 7])  # past the end: ignored
    assert gl.getError() == gl.NO_ERROR
    np.testing.assert_array_equal(gl.getUniform(prog, second), [4, 5, 6, 7])
    np.testing.assert_array_equal(gl.getUniform(prog, gl.getUniformLocation(prog, "lights[2]")), [9, 9, 9, 9])
    gl.uniform1fv(gl.getUniformLocation(prog, "weights[1]"), [0.5])
    assert gl.getUniform(prog, gl.getUniformLocation(prog, "weights")) == 0.0
    assert gl.getUniform(prog, gl.getUniformLocation(prog, "weights[1]")) == 0.5


def test_the_shader_receives_the_whole_array():
    gl, prog = program_context()
    gl.uniform4fv(gl.getUniformLocation(prog, "lights"), [0, 0, 0, 1, 1, 0, 0, 1, 0, 0, 1, 1])
    buf = gl.createBuffer()
    gl.bindBuffer(gl.ARRAY_BUFFER, buf)
    gl.bufferData(gl.ARRAY_BUFFER, np.array([[-1, -1, 0, 1], [3, -1, 0, 1], [-1, 3, 0, 1]], np.float32), gl.STATIC_DRAW)
    gl.vertexAttribPointer(0, 4, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(0)
    gl.drawArrays(gl.TRIANGLES, 0, 3)
    assert gl.getError() == gl.NO_ERROR
    assert seen["lights"].shape == (3, 4) and (tinygl.framebuffer(gl) == 0xF800).all()  # element 1 is red


def test_active_uniform_reports_name0_and_size_and_errors():
    gl, prog = program_context()
    infos = {gl.getActiveUniform(prog, i).name: gl.getActiveUniform(prog, i) for i in range(2)}
    assert infos["lights[0]"].size == 3 and infos["lights[0]"].type == gl.FLOAT_VEC4
    assert infos["weights[0]"].size == 2 and infos["weights[0]"].type == gl.FLOAT
    gl.uniform3fv(gl.getUniformLocation(prog, "lights"), [1, 2, 3])
    assert gl.getError() == gl.INVALID_OPERATION  # vec3 setter on a vec4 array
    gl.uniform4fv(gl.getUniformLocation(prog, "lights"), [1, 2, 3])
    assert gl.getError() == gl.INVALID_VALUE  # not a multiple of 4


def test_bad_array_declarations_are_shader_errors():
    for decl in ("mat4[2]", "vec4[0]", "sampler2D[2]", "vec5[2]"):
        with pytest.raises(ShaderError):
            vertex_shader(uniforms={"x": decl})(lambda a, u: a)
