"""Array uniforms: "vec4[3]" declarations, name / name[0] / name[i] locations, uniform*fv filling elements
from the location on, getUniform of one element, getActiveUniform's "name[0]" and size, errors; matrix arrays
("mat4[4]", uniformMatrix4fv with several matrices) and sampler arrays ("sampler2D[2]", uniform1iv)."""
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


def _full_panel_triangle(gl):
    """One triangle covering the whole panel, vPosition at location 0."""
    buf = gl.createBuffer()
    gl.bindBuffer(gl.ARRAY_BUFFER, buf)
    gl.bufferData(gl.ARRAY_BUFFER, np.array([[-1, -1, 0, 1], [3, -1, 0, 1], [-1, 3, 0, 1]], np.float32), gl.STATIC_DRAW)
    gl.vertexAttribPointer(0, 4, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(0)
    gl.drawArrays(gl.TRIANGLES, 0, 3)


def test_the_shader_receives_the_whole_array():
    gl, prog = program_context()
    gl.uniform4fv(gl.getUniformLocation(prog, "lights"), [0, 0, 0, 1, 1, 0, 0, 1, 0, 0, 1, 1])
    _full_panel_triangle(gl)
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
    for decl in ("vec4[0]", "vec5[2]", "mat5[2]", "sampler3D[2]", "mat4[2][2]"):
        with pytest.raises(ShaderError):
            vertex_shader(uniforms={"x": decl})(lambda a, u: a)


@vertex_shader(attributes={"vPosition": "vec4"},
               uniforms={"light": {"position": "vec4", "intensity": "float"},
                         "spots": ({"color": "vec4", "cutoff": "float"}, 2)})
def struct_vs(a, u):
    seen["light"], seen["spots"] = u["light"], u["spots"]
    return a["vPosition"]


@fragment_shader
def white_fs(v, u, b):
    return np.ones((len(b.FrontFacing), 4))


def test_struct_uniforms_have_leaf_locations_and_reach_the_shader_as_fields():
    gl = tinygl.create_context(4, 4)
    prog = tinygl.create_program(gl, struct_vs, white_fs)
    gl.useProgram(prog)
    names = sorted(gl.getActiveUniform(prog, i).name for i in range(gl.getProgramParameter(prog, gl.ACTIVE_UNIFORMS)))
    assert names == ["light.intensity", "light.position", "spots[0].color", "spots[0].cutoff", "spots[1].color",
                     "spots[1].cutoff"]
    gl.uniform4f(gl.getUniformLocation(prog, "light.position"), 1, 2, 3, 1)
    gl.uniform1f(gl.getUniformLocation(prog, "light.intensity"), 0.5)
    gl.uniform4fv(gl.getUniformLocation(prog, "spots[1].color"), [0, 1, 0, 1])
    gl.uniform1f(gl.getUniformLocation(prog, "spots[0].cutoff"), 0.25)
    assert gl.getUniformLocation(prog, "light") is None and gl.getUniformLocation(prog, "spots[2].color") is None
    buf = gl.createBuffer()
    gl.bindBuffer(gl.ARRAY_BUFFER, buf)
    gl.bufferData(gl.ARRAY_BUFFER, np.array([[-1, -1, 0, 1], [1, -1, 0, 1], [-1, 1, 0, 1]], np.float32), gl.STATIC_DRAW)
    gl.vertexAttribPointer(0, 4, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(0)
    gl.drawArrays(gl.TRIANGLES, 0, 3)
    assert gl.getError() == gl.NO_ERROR
    np.testing.assert_array_equal(seen["light"]["position"], [1, 2, 3, 1])
    assert seen["light"]["intensity"] == 0.5
    np.testing.assert_array_equal(seen["spots"]["color"], [[0, 0, 0, 0], [0, 1, 0, 1]])  # (2, 4): stacked
    np.testing.assert_array_equal(seen["spots"]["cutoff"], [0.25, 0.0])


def test_bad_struct_declarations_and_dotted_attributes_are_shader_errors():
    for decl in (({"a": "vec4"}, 0), {}, {"1x": "vec4"}, {"a": "vec9"}):
        with pytest.raises(ShaderError):
            vertex_shader(uniforms={"s": decl})(lambda a, u: a)
    with pytest.raises(ShaderError):
        vertex_shader(attributes={"a.b": "vec4"})(lambda a, u: a)


@vertex_shader(attributes={"vPosition": "vec4"}, uniforms={"m": "mat4[4]"})
def matrix_vs(a, u):
    seen["m"] = np.array(u["m"])
    return a["vPosition"]


def matrix_context():
    gl = tinygl.create_context(4, 4)
    prog = tinygl.create_program(gl, matrix_vs, white_fs)
    gl.useProgram(prog)
    return gl, prog


def _column_major(matrices):
    """What mv.flatten gives for each matrix: its columns one after the other."""
    return np.concatenate([np.asarray(m, np.float32).T.reshape(-1) for m in matrices])


def test_matrix_arrays_take_several_matrices_from_the_location_on():
    gl, prog = matrix_context()
    mats = [np.arange(16.0).reshape(4, 4) + 100 * k for k in range(4)]          # row-major, mathematical
    gl.uniformMatrix4fv(gl.getUniformLocation(prog, "m[0]"), False, _column_major(mats))
    assert gl.getError() == gl.NO_ERROR
    np.testing.assert_array_equal(gl.getUniform(prog, gl.getUniformLocation(prog, "m[2]")), mats[2].T.reshape(-1))
    later = [np.eye(4) * 7, np.eye(4) * 8, np.eye(4) * 9]                       # from m[2]: the third is ignored
    gl.uniformMatrix4fv(gl.getUniformLocation(prog, "m[2]"), False, _column_major(later))
    assert gl.getUniformLocation(prog, "m[4]") is None
    _full_panel_triangle(gl)
    assert gl.getError() == gl.NO_ERROR
    want = np.stack([mats[0], mats[1], later[0], later[1]])
    assert seen["m"].shape == (4, 4, 4)
    np.testing.assert_array_equal(seen["m"], want)
    info = gl.getActiveUniform(prog, 0)
    assert (info.name, info.size, info.type) == ("m[0]", 4, gl.FLOAT_MAT4)


def test_matrix_array_errors_are_webgls():
    gl, prog = matrix_context()
    loc = gl.getUniformLocation(prog, "m")
    before = gl.getUniform(prog, loc)
    gl.uniformMatrix4fv(loc, True, np.zeros(32, np.float32))
    assert gl.getError() == gl.INVALID_VALUE                                    # transpose must be false (WebGL 1)
    gl.uniformMatrix4fv(loc, False, np.zeros(20, np.float32))
    assert gl.getError() == gl.INVALID_VALUE                                    # not a whole number of matrices
    gl.uniformMatrix4fv(loc, False, np.zeros(0, np.float32))
    assert gl.getError() == gl.INVALID_VALUE
    gl.uniformMatrix3fv(loc, False, np.zeros(18, np.float32))
    assert gl.getError() == gl.INVALID_OPERATION                                # mat3 setter on a mat4 array
    gl.uniform4fv(loc, np.zeros(16, np.float32))
    assert gl.getError() == gl.INVALID_OPERATION                                # a vector setter on matrices
    np.testing.assert_array_equal(gl.getUniform(prog, loc), before)             # nothing changed


@fragment_shader(uniforms={"tex": "sampler2D[2]", "pick": "int"})
def sampler_array_fs(v, u, b):
    from tinygl.shaders.glsl import texture2D

    seen["tex"] = u["tex"]
    coord = np.full((len(b.FrontFacing), 2), 0.5)
    return texture2D(u["tex"][int(u["pick"])], coord)


def sampler_context():
    """Unit 0 holds a red 1x1 texture, unit 1 a green one."""
    gl = tinygl.create_context(4, 4)
    prog = tinygl.create_program(gl, vs, sampler_array_fs)
    gl.useProgram(prog)
    for unit, rgba in ((0, (255, 0, 0, 255)), (1, (0, 255, 0, 255))):
        gl.activeTexture(gl.TEXTURE0 + unit)
        gl.bindTexture(gl.TEXTURE_2D, gl.createTexture())
        gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, 1, 1, 0, gl.RGBA, gl.UNSIGNED_BYTE, np.array(rgba, np.uint8))
        gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST)
    return gl, prog


@pytest.mark.parametrize("units,pick,want", [([1, 0], 0, 0x07E0), ([1, 0], 1, 0xF800), ([0, 0], 1, 0xF800)])
def test_sampler_arrays_bind_one_unit_per_element(units, pick, want):
    gl, prog = sampler_context()
    gl.uniform1iv(gl.getUniformLocation(prog, "tex[0]"), units)
    gl.uniform1i(gl.getUniformLocation(prog, "pick"), pick)
    _full_panel_triangle(gl)
    assert gl.getError() == gl.NO_ERROR
    assert len(seen["tex"]) == 2 and [t.unit for t in seen["tex"]] == units
    assert np.all(tinygl.framebuffer(gl) == want)
    assert gl.getUniform(prog, gl.getUniformLocation(prog, "tex[1]")) == units[1]


def test_sampler_array_errors_are_webgls():
    gl, prog = sampler_context()
    loc = gl.getUniformLocation(prog, "tex")
    gl.uniform1iv(loc, [1, 1])
    gl.uniform1iv(loc, [0, 8])
    assert gl.getError() == gl.INVALID_VALUE                                    # unit 8 of 8: out of range
    gl.uniform1iv(gl.getUniformLocation(prog, "tex[1]"), [-1])
    assert gl.getError() == gl.INVALID_VALUE
    gl.uniform1fv(loc, [0.0, 1.0])
    assert gl.getError() == gl.INVALID_OPERATION                                # samplers take uniform1i(v) only
    gl.uniform2iv(loc, [0, 1])
    assert gl.getError() == gl.INVALID_OPERATION
    assert [gl.getUniform(prog, gl.getUniformLocation(prog, f"tex[{i}]")) for i in range(2)] == [1, 1]
    info = [gl.getActiveUniform(prog, i) for i in range(gl.getProgramParameter(prog, gl.ACTIVE_UNIFORMS))]
    assert ("tex[0]", 2, gl.SAMPLER_2D) in [(i.name, i.size, i.type) for i in info]
