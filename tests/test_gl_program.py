"""Programs from Python shaders: declarations, linking, locations, uniforms, and the checked shader calls."""
from __future__ import annotations

import numpy as np
import pytest
from gl_helpers import pass_fshader, pass_vshader

import tinygl
from tinygl import ShaderError, fragment_shader, vertex_shader
from tinygl.core import enums as E
from tinygl.gl.program import FragmentBuiltins, LinkError, Program


def builtins(m: int) -> FragmentBuiltins:
    return FragmentBuiltins(FragCoord=np.zeros((m, 4)), FrontFacing=np.ones(m, dtype=bool), PointCoord=None)


@vertex_shader(attributes={"vPosition": "vec4"}, uniforms={"M": "mat4", "tint": "vec3", "n": "int",
                                                           "on": "bool", "s": "float"},
               varyings={"fColor": "vec4", "t": "float"})
def uniform_vshader(a, u):
    return a["vPosition"], {"fColor": a["vPosition"], "t": a["vPosition"][:, 0]}


@fragment_shader(varyings={"fColor": "vec4"}, uniforms={"tint": "vec3", "B": "mat3", "ib": "ivec2", "bv": "bvec2"})
def uniform_fshader(v, u, b):
    return v["fColor"]


# -- declarations and linking --------------------------------------------------------------------

@pytest.mark.parametrize("kwargs,message", [
    (dict(attributes={"vPosition": "vec5"}), "has type 'vec5'"),
    (dict(attributes={"M": "mat4"}), "has type 'mat4'"),
    (dict(uniforms={"gl_Thing": "float"}), "reserved prefix 'gl_'"),
    (dict(varyings={"2x": "vec4"}), "not an identifier"),
    (dict(uniforms=["M"]), "must be a dict"),
])
def test_bad_declarations_are_compile_errors(kwargs, message):
    with pytest.raises(ShaderError, match=message) as info:
        vertex_shader(**kwargs)(lambda a, u: None)
    assert "vertex shader '<lambda>'" in str(info.value)


def test_link_error_names_both_shaders_for_missing_varying():
    @vertex_shader(attributes={"vPosition": "vec4"})
    def vshader(a, u):
        return a["vPosition"]

    @fragment_shader(varyings={"fColor": "vec4"})
    def fshader(v, u, b):
        return v["fColor"]

    gl = tinygl.create_context(4, 4)
    with pytest.raises(LinkError) as info:
        tinygl.create_program(gl, vshader, fshader)
    msg = str(info.value)
    assert "'vshader'" in msg and "'fshader'" in msg and "'fColor'" in msg and "does not write" in msg
    assert isinstance(info.value, ShaderError)


def test_link_error_for_varying_type_mismatch():
    @vertex_shader(varyings={"fColor": "vec3"})
    def vshader(a, u):
        return np.zeros(4), {"fColor": np.zeros(3)}

    with pytest.raises(LinkError, match=r"'fColor' is vec3 in vertex shader 'vshader' but vec4 in fragment "
                                        r"shader 'pass_fshader'"):
        Program(vshader, pass_fshader)


def test_link_error_for_uniform_type_mismatch():
    @fragment_shader(varyings={"fColor": "vec4"}, uniforms={"theta": "vec2"})
    def fshader(v, u, b):
        return v["fColor"]

    with pytest.raises(LinkError, match="uniform 'theta' is float in vertex shader 'pass_vshader' but vec2"):
        Program(pass_vshader, fshader)


def test_create_program_rejects_undecorated_function():
    gl = tinygl.create_context(4, 4)
    with pytest.raises(ShaderError, match="@vertex_shader"):
        tinygl.create_program(gl, lambda a, u: a, pass_fshader)
    with pytest.raises(ShaderError, match="@fragment_shader"):
        tinygl.create_program(gl, pass_vshader, pass_vshader)


def test_init_shaders_steps_by_hand():
    """The book's Appendix A initShaders sequence works, and a failed link leaves LINK_STATUS false (no raise)."""
    gl = tinygl.create_context(4, 4)
    vs = gl.createShader(gl.VERTEX_SHADER)
    gl.shaderSource(vs, pass_vshader)
    gl.compileShader(vs)
    assert gl.getShaderParameter(vs, gl.COMPILE_STATUS) is True
    fs = gl.createShader(gl.FRAGMENT_SHADER)
    gl.shaderSource(fs, pass_vshader)  # wrong kind
    gl.compileShader(fs)
    assert gl.getShaderParameter(fs, gl.COMPILE_STATUS) is False
    assert "@fragment_shader" in gl.getShaderInfoLog(fs)
    gl.shaderSource(fs, pass_fshader)
    gl.compileShader(fs)
    program = gl.createProgram()
    gl.attachShader(program, vs)
    gl.linkProgram(program)
    assert gl.getProgramParameter(program, gl.LINK_STATUS) is False
    assert "fragment" in gl.getProgramInfoLog(program)
    gl.attachShader(program, fs)
    gl.linkProgram(program)
    assert gl.getProgramParameter(program, gl.LINK_STATUS) is True
    assert gl.getProgramParameter(program, gl.ATTACHED_SHADERS) == 2
    assert gl.getProgramParameter(program, gl.ACTIVE_ATTRIBUTES) == 2
    assert gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS) == 1
    assert gl.getError() == gl.NO_ERROR


def test_attribute_locations_and_bind_attrib_location():
    gl = tinygl.create_context(4, 4)
    program = tinygl.create_program(gl, pass_vshader, pass_fshader)
    assert gl.getAttribLocation(program, "vPosition") == 0
    assert gl.getAttribLocation(program, "vColor") == 1
    assert gl.getAttribLocation(program, "nothing") == -1
    gl.bindAttribLocation(program, 0, "vColor")  # takes effect at the next link
    assert gl.getAttribLocation(program, "vColor") == 1
    gl.linkProgram(program)
    assert gl.getAttribLocation(program, "vColor") == 0
    assert gl.getAttribLocation(program, "vPosition") == 1
    info = gl.getActiveAttrib(program, 0)
    assert (info.name, info.size, info.type) == ("vColor", 1, gl.FLOAT_VEC4)
    gl.bindAttribLocation(program, 0, "vPosition")  # both at 0: aliasing fails the link
    gl.linkProgram(program)
    assert gl.getProgramParameter(program, gl.LINK_STATUS) is False
    assert "same location" in gl.getProgramInfoLog(program)


def test_uniform_locations_none_for_unknown_and_invalidated_by_relink():
    gl = tinygl.create_context(4, 4)
    program = tinygl.create_program(gl, pass_vshader, pass_fshader)
    gl.useProgram(program)
    assert gl.getUniformLocation(program, "nope") is None
    gl.uniform1f(None, 3.0)  # WebGL: a null location is silently ignored
    assert gl.getError() == gl.NO_ERROR
    loc = gl.getUniformLocation(program, "theta")
    gl.uniform1f(loc, 2.5)
    assert gl.getUniform(program, loc) == 2.5
    gl.linkProgram(program)
    assert gl.getUniform(program, gl.getUniformLocation(program, "theta")) == 0.0  # relink resets to zero
    gl.uniform1f(loc, 1.0)
    assert gl.getError() == gl.INVALID_OPERATION


# -- uniform values --------------------------------------------------------------------------------

def test_uniform_matrix_column_major_to_mathematical_matrix():
    """flatten(M) is column-major: data[j*4 + i] = M[i][j]; the shader must receive M itself."""
    m = np.array([[1.0, 2.0, 3.0, 4.0],
                  [5.0, 6.0, 7.0, 8.0],
                  [9.0, 10.0, 11.0, 12.0],
                  [13.0, 14.0, 15.0, 16.0]])
    column_major = [1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15, 4, 8, 12, 16]  # written out by hand
    gl = tinygl.create_context(4, 4)
    program = tinygl.create_program(gl, uniform_vshader, uniform_fshader)
    gl.useProgram(program)
    gl.uniformMatrix4fv(gl.getUniformLocation(program, "M"), False, np.array(column_major, dtype=np.float32))
    gl.uniformMatrix3fv(gl.getUniformLocation(program, "B"), False, [1, 4, 7, 2, 5, 8, 3, 6, 9])
    assert gl.getError() == gl.NO_ERROR
    np.testing.assert_array_equal(program.uniform_values["M"], m)
    np.testing.assert_array_equal(program.uniform_values["B"], [[1, 2, 3], [4, 5, 6], [7, 8, 9]])
    # And the same matrix through tinygl.mv.flatten of the row-major mv.mat4.
    gl.uniformMatrix4fv(gl.getUniformLocation(program, "M"), False, tinygl.mv.flatten(tinygl.mv.mat4(*m.ravel())))
    np.testing.assert_array_equal(program.uniform_values["M"], m)
    # What the vertex shader computes with it: M times (1, 0, 0, 0) is M's first column.
    seen = {}

    @vertex_shader(attributes={"p": "vec4"}, uniforms={"M": "mat4"})
    def probe(a, u):
        seen["M"] = u["M"]
        return a["p"]

    p = Program(probe, tinygl.fragment_shader(lambda v, u, b: np.ones(4)))
    p.run_vertex({"p": np.zeros((1, 4))}, program.uniform_values)
    np.testing.assert_array_equal(seen["M"] @ [1, 0, 0, 0], [1, 5, 9, 13])
    # getUniform gives the column-major data back, as WebGL does.
    np.testing.assert_array_equal(gl.getUniform(program, gl.getUniformLocation(program, "M")), column_major)


def test_unflattened_matrix_is_a_type_error():
    gl = tinygl.create_context(4, 4)
    program = tinygl.create_program(gl, uniform_vshader, uniform_fshader)
    gl.useProgram(program)
    with pytest.raises(TypeError, match="flatten"):
        gl.uniformMatrix4fv(gl.getUniformLocation(program, "M"), False, tinygl.mv.mat4())


def test_uniform_kinds_and_defaults():
    gl = tinygl.create_context(4, 4)
    program = tinygl.create_program(gl, uniform_vshader, uniform_fshader)
    gl.useProgram(program)
    vals = program.uniform_values
    assert vals["s"] == 0.0 and vals["n"] == 0 and vals["on"] is False  # GL initialises uniforms to zero
    np.testing.assert_array_equal(vals["M"], np.zeros((4, 4)))
    loc = lambda name: gl.getUniformLocation(program, name)  # noqa: E731
    gl.uniform1f(loc("s"), 0.1)
    gl.uniform3fv(loc("tint"), tinygl.mv.vec3(0.5, 0.25, 1.0))
    gl.uniform1i(loc("n"), -3)
    gl.uniform1f(loc("on"), 2.0)  # bools take either setter; non-zero is true
    gl.uniform2i(loc("ib"), 4, 5)
    gl.uniform2iv(loc("bv"), [0, 7])
    assert gl.getError() == gl.NO_ERROR
    assert vals["s"] == float(np.float32(0.1))  # GLfloat precision, as WebGL's Float32 conversion
    assert isinstance(vals["n"], int) and vals["n"] == -3
    assert vals["on"] is True
    np.testing.assert_array_equal(vals["tint"], [0.5, 0.25, 1.0])
    assert vals["tint"].dtype == np.float64
    np.testing.assert_array_equal(vals["ib"], [4, 5])
    assert gl.getUniform(program, loc("bv")) == [False, True]
    # Each shader sees only its own declared uniforms.
    seen = {}

    @fragment_shader(varyings={"fColor": "vec4"}, uniforms={"tint": "vec3"})
    def fs(v, u, b):
        seen.update(u)
        return v["fColor"]

    Program(uniform_vshader, fs).run_fragment({"fColor": np.zeros((2, 4))}, vals, builtins(2))
    assert set(seen) == {"tint"}


# -- run_vertex / run_fragment validation ------------------------------------------------------------

def test_run_vertex_returns_layout_and_fills_attributes():
    p = Program(uniform_vshader, uniform_fshader)
    assert p.varying_layout == [("fColor", 4)]  # 't' is not read by the fragment shader
    pos, varyings, size = p.run_vertex({"vPosition": np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]])}, {})
    np.testing.assert_array_equal(pos, [[1, 2, 0, 1], [3, 4, 0, 1], [5, 6, 0, 1]])
    assert list(varyings) == ["fColor"] and size is None


def test_point_size_and_broadcast_constant_color():
    @vertex_shader(attributes={"p": "vec2"})
    def vs(a, u):
        return np.concatenate([a["p"], np.zeros((len(a["p"]), 1)), np.ones((len(a["p"]), 1))], axis=1), \
            {"gl_PointSize": 3.0}

    @fragment_shader
    def red(v, u, b):
        return np.array([1.0, 0.0, 0.0, 1.0])  # gl_FragColor = vec4(1, 0, 0, 1): same for every fragment

    p = Program(vs, red)
    _, _, size = p.run_vertex({"p": np.zeros((2, 2))}, {})
    np.testing.assert_array_equal(size, [3.0, 3.0])
    colors, discard = p.run_fragment({}, {}, builtins(3))
    np.testing.assert_array_equal(colors, [[1, 0, 0, 1]] * 3)
    assert discard is None


@pytest.mark.parametrize("body,message", [
    (lambda a, u: a["vPosition"][:, :3],
     "vertex shader 'vshader' returned position of shape (3, 3), expected (N, 4) with N=3"),
    (lambda a, u: 1 / 0, "vertex shader 'vshader' raised ZeroDivisionError"),
    (lambda a, u: u["missing"], "vertex shader 'vshader' raised KeyError: 'missing'"),
    (lambda a, u: (a["vPosition"], {"fColor": np.zeros((3, 3))}),
     "returned varying 'fColor' of shape (3, 3), expected (N, 4) with N=3"),
    (lambda a, u: (a["vPosition"], {}), "did not return declared varying(s) ['fColor']"),
    (lambda a, u: (a["vPosition"], {"fColor": a["vPosition"], "extra": 1}), "undeclared varying(s) ['extra']"),
    (lambda a, u: np.array([["a"] * 4] * 3), "dtype <U1"),
    (lambda a, u: (a["vPosition"], {"fColor": a["vPosition"]}, 1), "tuple of 3 items"),
])
def test_vertex_shader_errors_name_the_shader(body, message):
    body.__name__ = "vshader"
    vs = vertex_shader(attributes={"vPosition": "vec4"}, varyings={"fColor": "vec4"})(body)
    p = Program(vs, pass_fshader)
    with pytest.raises(ShaderError) as info:
        p.run_vertex({"vPosition": np.zeros((3, 4))}, {})
    assert message in str(info.value)


@pytest.mark.parametrize("body,message", [
    (lambda v, u, b: v["fColor"][:, :3], "fragment shader 'fshader' returned colors of shape (5, 3)"),
    (lambda v, u, b: np.full((5, 4), np.nan), "NaN colour components for 5 of 5 fragments"),
    (lambda v, u, b: (v["fColor"], np.zeros(5)), "discard mask of shape (5,) and dtype float64"),
    (lambda v, u, b: (v["fColor"], np.zeros(4, dtype=bool)), "expected (M,) bool with M=5"),
    (lambda v, u, b: b.Nope, "fragment shader 'fshader' raised AttributeError"),
])
def test_fragment_shader_errors_name_the_shader(body, message):
    body.__name__ = "fshader"
    fs = fragment_shader(varyings={"fColor": "vec4"}, discard=True)(body)
    p = Program(pass_vshader, fs)
    with pytest.raises(ShaderError) as info:
        p.run_fragment({"fColor": np.zeros((5, 4))}, {}, builtins(5))
    assert message in str(info.value)


def test_nan_in_discarded_fragment_is_fine():
    @fragment_shader(varyings={"fColor": "vec4"}, discard=True)
    def fs(v, u, b):
        colors = v["fColor"].copy()
        colors[1] = np.nan
        return colors, np.array([False, True, False])

    colors, discard = Program(pass_vshader, fs).run_fragment({"fColor": np.zeros((3, 4))}, {}, builtins(3))
    np.testing.assert_array_equal(discard, [False, True, False])
    assert colors.shape == (3, 4)


def test_float_varying_arrives_as_column():
    @vertex_shader(attributes={"p": "vec4"}, varyings={"t": "float"})
    def vs(a, u):
        return a["p"], {"t": a["p"][:, 0]}  # (N,) accepted for a float

    @fragment_shader(varyings={"t": "float"})
    def fs(v, u, b):
        assert v["t"].shape == (2, 1)
        return v["t"] * np.ones(4)  # (M,1) broadcasts like GLSL's float * vec4

    p = Program(vs, fs)
    _, varyings, _ = p.run_vertex({"p": np.array([[0.5, 0, 0, 1], [0.25, 0, 0, 1]])}, {})
    np.testing.assert_array_equal(varyings["t"], [[0.5], [0.25]])
    colors, _ = p.run_fragment(varyings, {}, builtins(2))
    np.testing.assert_array_equal(colors, [[0.5] * 4, [0.25] * 4])


def test_shader_stays_callable_and_unlinked_program_refuses_to_run():
    np.testing.assert_array_equal(pass_fshader({"fColor": np.ones((1, 4))}, {}, None), np.ones((1, 4)))
    with pytest.raises(ShaderError, match="not linked"):
        Program().run_vertex({}, {}, n=1)
    assert E.LINK_STATUS == 0x8B82


def test_docs_shaders_examples_run():
    """The Python blocks of docs/shaders.md, run in order in one namespace, work as printed."""
    import re
    from pathlib import Path

    text = (Path(__file__).parent.parent / "docs" / "shaders.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) >= 4
    namespace: dict = {}
    exec(compile("\n".join(blocks), "docs/shaders.md", "exec"), namespace)  # noqa: S102 - our own docs
    frame = namespace["frame"]
    assert frame.shape == (240, 320)
    # Last drawn: the white clear, the interpolated-colour triangle, the rotated red one over it.
    values = set(np.unique(frame).tolist())
    assert {0xFFFF, 0xF800} <= values and len(values - {0xFFFF, 0xF800}) > 100


def test_relinking_a_directly_made_program_keeps_its_shaders():
    gl = tinygl.create_context(4, 4)
    program = Program(pass_vshader, pass_fshader)
    gl.bindAttribLocation(program, 3, "vPosition")
    gl.linkProgram(program)
    assert gl.getProgramParameter(program, gl.LINK_STATUS) is True
    assert gl.getAttribLocation(program, "vPosition") == 3
    assert gl.getAttachedShaders(program) == []


def test_shader_and_program_object_lifecycle():
    gl = tinygl.create_context(4, 4)
    vs, fs = gl.createShader(gl.VERTEX_SHADER), gl.createShader(gl.FRAGMENT_SHADER)
    assert gl.getShaderParameter(vs, gl.SHADER_TYPE) == gl.VERTEX_SHADER
    gl.shaderSource(vs, pass_vshader)
    gl.shaderSource(fs, pass_fshader)
    assert gl.getShaderSource(vs) is pass_vshader
    gl.compileShader(vs)
    gl.compileShader(fs)
    program = gl.createProgram()
    assert gl.isProgram(program) and gl.isShader(vs)
    gl.attachShader(program, vs)
    gl.attachShader(program, fs)
    assert gl.getAttachedShaders(program) == [vs, fs]
    gl.linkProgram(program)
    gl.validateProgram(program)
    assert gl.getProgramParameter(program, gl.VALIDATE_STATUS) is True
    info = gl.getActiveUniform(program, 0)
    assert (info.name, info.size, info.type) == ("theta", 1, gl.FLOAT)
    gl.detachShader(program, fs)
    assert gl.getAttachedShaders(program) == [vs]
    gl.detachShader(program, fs)  # not attached any more
    assert gl.getError() == gl.INVALID_OPERATION
    gl.deleteShader(vs)
    assert not gl.isShader(vs) and gl.getShaderParameter(vs, gl.DELETE_STATUS) is None
    assert gl.getError() == gl.INVALID_OPERATION  # a deleted object
    gl.useProgram(program)
    gl.deleteProgram(program)
    assert not gl.isProgram(program)
    assert gl.getParameter(gl.CURRENT_PROGRAM) is program  # still current until replaced
    assert gl.getError() == gl.NO_ERROR


def test_float32_vector_uniforms_store_what_a_list_of_the_same_numbers_stores():
    gl = tinygl.create_context(4, 4)
    program = tinygl.create_program(gl, uniform_vshader, uniform_fshader)
    gl.useProgram(program)
    loc = lambda name: gl.getUniformLocation(program, name)  # noqa: E731
    values = [0.1, -2.5e38, float("nan")]   # rounded to float32 from a list; a float32 array already is
    gl.uniform3fv(loc("tint"), values)
    from_list = program.uniform_values["tint"]
    gl.uniform3fv(loc("tint"), np.array(values, np.float32))
    from_f32 = program.uniform_values["tint"]
    assert from_f32.dtype == np.float64 and from_f32.shape == (3,) and not from_f32.flags.writeable
    assert from_f32.view(np.int64).tolist() == from_list.view(np.int64).tolist()
    gl.uniform1fv(loc("s"), np.array([0.1], np.float32))
    assert program.uniform_values["s"] == float(np.float32(0.1)) and type(program.uniform_values["s"]) is float
    assert gl.getError() == gl.NO_ERROR
    gl.uniform2fv(loc("ib"), np.array([1, 2], np.float32))   # a float setter on an ivec2: as WebGL
    assert gl.getError() == gl.INVALID_OPERATION
    gl.uniform2fv(loc("bv"), np.array([0, 3], np.float32))   # bools take either setter
    assert gl.getError() == gl.NO_ERROR and gl.getUniform(program, loc("bv")) == [False, True]


@pytest.mark.parametrize("name,setter,size,transpose", [
    ("M", "uniformMatrix4fv", 16, False), ("B", "uniformMatrix3fv", 9, False), ("M", "uniformMatrix3fv", 9, False),
    ("M", "uniformMatrix4fv", 16, True), ("M", "uniformMatrix4fv", 15, False), ("tint", "uniformMatrix4fv", 16, False),
    ("B", "uniformMatrix3fv", 18, False), ("stale M", "uniformMatrix4fv", 16, False), (None, "uniformMatrix4fv", 16,
                                                                                          False)])
def test_float32_matrix_uniforms_store_and_fail_as_a_list_of_the_same_numbers(name, setter, size, transpose):
    """uniformMatrix{3,4}fv with a float32 array stores the bits a list of the same (float32) numbers stores, and
    records the same error for a wrong size, type, transpose, a stale or no location."""
    values = np.float32(np.arange(1, size + 1) / 7.0)
    results = []
    for data in (values.tolist(), values):
        gl = tinygl.create_context(4, 4)
        program = tinygl.create_program(gl, uniform_vshader, uniform_fshader)
        gl.useProgram(program)
        location = None
        if name == "stale M":
            location = gl.getUniformLocation(program, "M")
            gl.linkProgram(program)
        elif name is not None:
            location = gl.getUniformLocation(program, name)
        getattr(gl, setter)(location, transpose, data)
        results.append((gl.getError(), {k: np.asarray(v, np.float64).view(np.int64).tolist()
                                        for k, v in program.uniform_values.items()}))
    assert results[0] == results[1]
    valid = (name, size, transpose) in (("M", 16, False), ("B", 9, False))
    assert (results[0][0] == E.NO_ERROR) == (valid or name is None)   # a None location is ignored, as in WebGL
    if valid:   # stored: the matrix, column-major data transposed
        stored = np.array(results[0][1][name], np.int64).view(np.float64).reshape(-1)
        n = 4 if size == 16 else 3
        assert stored.tolist() == values.astype(np.float64).reshape(n, n).T.reshape(-1).tolist()


def test_get_uniform_return_types():
    gl = tinygl.create_context(4, 4)
    program = tinygl.create_program(gl, uniform_vshader, uniform_fshader)
    gl.useProgram(program)
    loc = lambda name: gl.getUniformLocation(program, name)  # noqa: E731
    gl.uniform3f(loc("tint"), 0.1, 0.2, 0.3)
    gl.uniform2i(loc("ib"), -7, 9)
    tint, ib = gl.getUniform(program, loc("tint")), gl.getUniform(program, loc("ib"))
    assert tint.dtype == np.float32 and tint.tolist() == np.array([0.1, 0.2, 0.3], dtype=np.float32).tolist()
    assert ib.dtype == np.int32 and ib.tolist() == [-7, 9]
    assert gl.getUniform(program, loc("n")) == 0 and gl.getUniform(program, loc("on")) is False
