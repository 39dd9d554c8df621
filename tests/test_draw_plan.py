"""The draw plan is never stale: after any change of state between two draws, the second frame equals what a
fresh context draws with that state from the start.

Each case changes one kind of state a plan is made from (uniforms, relinking, the program, every group of
fixed-function state, buffer stores, attribute pointers and current values, the bound VAO, the element buffer,
the bound framebuffer). A context draws once (making its plan), takes the change, and draws again; a fresh
context takes the same change before its only draw. The frames must be equal byte for byte, and the change must
show (the frame differs from the one before it), or the case would prove nothing. Both shader forms run: the
compiled one also reuses its packed uniforms.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np
import pytest
from reference import compiled_scenes as CS
from reference import scenes as S

import tinygl
from tinygl.core import enums as E

W = H = 24
POS, COL = S.cube()  # 36 vertices: 12 triangles, one colour per face


def mvp(angle: float) -> np.ndarray:
    """The cube seen under perspective, turned ``angle`` degrees: column-major float32, as uniformMatrix4fv takes."""
    m = S.perspective(60.0, 1.0, 0.5, 10.0) @ S.translation(0, 0, -5.0) @ S.rotation((1.0, 0.7, 0.2), angle)
    return S.f32(m.T.reshape(-1))


@dataclass
class Scene:
    """What a case needs to reach: the context, its program, buffers and locations."""

    gl: Any
    form: str
    program: Any = None
    pos_buffer: Any = None
    col_buffer: Any = None
    index_buffer: Any = None
    pos: int = 0
    col: int = 0
    extra: dict = field(default_factory=dict)


def shaders(form: str, pair: S.ShaderPair) -> S.ShaderPair:
    """The batch pair, or its compiled twin."""
    return pair if form == "batch" else CS.TWINS[pair.name]


def set_mvp(sc: Scene, program: Any, angle: float) -> None:
    sc.gl.uniformMatrix4fv(sc.gl.getUniformLocation(program, "mvp"), False, mvp(angle))


def setup(form: str) -> Scene:
    """A depth-tested, culled cube on a stencil-bearing 24x24 panel, with an element buffer of its 36 vertices."""
    gl = tinygl.create_context(W, H, stencil=True)
    pair = shaders(form, S.COLOR)
    sc = Scene(gl, form, tinygl.create_program(gl, pair.vertex, pair.fragment))
    gl.useProgram(sc.program)
    sc.pos, sc.col = gl.getAttribLocation(sc.program, "vPosition"), gl.getAttribLocation(sc.program, "vColor")
    for name, data, loc in (("pos_buffer", POS, sc.pos), ("col_buffer", COL, sc.col)):
        buf = gl.createBuffer()
        gl.bindBuffer(gl.ARRAY_BUFFER, buf)
        gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW)
        gl.vertexAttribPointer(loc, data.shape[1], gl.FLOAT, False, 0, 0)
        gl.enableVertexAttribArray(loc)
        setattr(sc, name, buf)
    sc.index_buffer = gl.createBuffer()
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, sc.index_buffer)
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, np.arange(36, dtype=np.uint16), gl.STATIC_DRAW)
    set_mvp(sc, sc.program, 35.0)
    gl.uniform1f(gl.getUniformLocation(sc.program, "pointSize"), 1.0)
    gl.enable(gl.DEPTH_TEST)
    gl.enable(gl.CULL_FACE)
    gl.clearColor(0.1, 0.2, 0.3, 1.0)
    return sc


def frame(sc: Scene, elements: bool) -> np.ndarray:
    """Clear all of every plane (scissor test off and colour mask on meanwhile, so both contexts start from the
    same planes) and draw the cube; the bound framebuffer's RGBA8 read-back."""
    gl = sc.gl
    scissor, mask = gl.isEnabled(gl.SCISSOR_TEST), gl.getParameter(gl.COLOR_WRITEMASK)
    gl.disable(gl.SCISSOR_TEST)
    gl.colorMask(True, True, True, True)
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT)
    gl.colorMask(*mask)
    if scissor:
        gl.enable(gl.SCISSOR_TEST)
    if elements:
        gl.drawElements(gl.TRIANGLES, 36, gl.UNSIGNED_SHORT, 0)
    else:
        gl.drawArrays(gl.TRIANGLES, 0, 36)
    return gl.readPixels(0, 0, W, H, gl.RGBA, gl.UNSIGNED_BYTE)


# -- the changes: (made in both contexts before the first frame, the change itself, draw with drawElements) -----

def _fbo(sc: Scene) -> None:
    gl = sc.gl
    fbo = gl.createFramebuffer()
    gl.bindFramebuffer(gl.FRAMEBUFFER, fbo)
    for fmt, point in ((gl.RGBA4, gl.COLOR_ATTACHMENT0), (gl.DEPTH_COMPONENT16, gl.DEPTH_ATTACHMENT)):
        rb = gl.createRenderbuffer()
        gl.bindRenderbuffer(gl.RENDERBUFFER, rb)
        gl.renderbufferStorage(gl.RENDERBUFFER, fmt, W, H)
        gl.framebufferRenderbuffer(gl.FRAMEBUFFER, point, gl.RENDERBUFFER, rb)
    gl.bindFramebuffer(gl.FRAMEBUFFER, None)
    sc.extra["fbo"] = fbo


def _vao(sc: Scene) -> None:
    """A vertex array object reading the colour from the position buffer (size 3: alpha 1)."""
    gl = sc.gl
    ext = gl.getExtension("OES_vertex_array_object")
    vao = ext.createVertexArrayOES()
    ext.bindVertexArrayOES(vao)
    gl.bindBuffer(gl.ARRAY_BUFFER, sc.pos_buffer)
    gl.vertexAttribPointer(sc.pos, 3, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(sc.pos)
    gl.vertexAttribPointer(sc.col, 3, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(sc.col)
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, sc.index_buffer)
    ext.bindVertexArrayOES(None)
    sc.extra["vao"] = (ext, vao)


def _other_program(sc: Scene) -> None:
    pair = shaders(sc.form, S.FRAG_COORD)
    program = tinygl.create_program(sc.gl, pair.vertex, pair.fragment)
    sc.gl.useProgram(program)
    set_mvp(sc, program, 35.0)
    sc.gl.uniform2f(sc.gl.getUniformLocation(program, "size"), float(W), float(H))


def _disabled_colour(sc: Scene) -> None:
    sc.gl.disableVertexAttribArray(sc.col)
    sc.gl.vertexAttrib4f(sc.col, 0.9, 0.1, 0.1, 1.0)


def _nothing(sc: Scene) -> None:
    del sc


Change = tuple[Callable[[Scene], None], Callable[[Scene], None], bool]
CHANGES: dict[str, Change] = {
    "uniformMatrix4fv": (_nothing, lambda sc: set_mvp(sc, sc.program, 65.0), False),
    "relink (uniforms back to zero)": (_nothing, lambda sc: sc.gl.linkProgram(sc.program), False),
    "useProgram": (_nothing, _other_program, False),
    "blend": (_nothing, lambda sc: (sc.gl.enable(E.BLEND), sc.gl.blendFunc(E.CONSTANT_COLOR, E.ONE),
                                    sc.gl.blendColor(0.5, 0.25, 0.0, 1.0)), False),
    "blendColor": (lambda sc: (sc.gl.enable(E.BLEND), sc.gl.blendFunc(E.CONSTANT_COLOR, E.ONE)),
                   lambda sc: sc.gl.blendColor(0.5, 0.25, 0.0, 1.0), False),
    "blendEquation": (lambda sc: (sc.gl.enable(E.BLEND), sc.gl.blendFunc(E.ONE, E.ONE)),
                      lambda sc: sc.gl.blendEquation(E.FUNC_REVERSE_SUBTRACT), False),
    "cullFace": (_nothing, lambda sc: sc.gl.cullFace(E.FRONT), False),
    "frontFace": (_nothing, lambda sc: sc.gl.frontFace(E.CW), False),
    "disable CULL_FACE": (lambda sc: sc.gl.cullFace(E.FRONT), lambda sc: sc.gl.disable(E.CULL_FACE), False),
    "depthFunc": (_nothing, lambda sc: sc.gl.depthFunc(E.GREATER), False),
    "depthMask": (lambda sc: (sc.gl.disable(E.CULL_FACE), sc.gl.clearDepth(0.0), sc.gl.depthFunc(E.GREATER)),
                  lambda sc: sc.gl.depthMask(False), False),
    "depthRange": (_nothing, lambda sc: sc.gl.depthRange(1.0, 1.0), False),
    "polygonOffset": (lambda sc: sc.gl.enable(E.POLYGON_OFFSET_FILL), lambda sc: sc.gl.polygonOffset(0.0, 1e5), False),
    "viewport": (_nothing, lambda sc: sc.gl.viewport(2, 3, 12, 14), False),
    "scissor": (lambda sc: sc.gl.enable(E.SCISSOR_TEST), lambda sc: sc.gl.scissor(4, 4, 9, 13), False),
    "colorMask": (_nothing, lambda sc: sc.gl.colorMask(False, True, True, True), False),
    "dither": (_nothing, lambda sc: sc.gl.disable(E.DITHER), False),
    "stencilFunc": (lambda sc: sc.gl.enable(E.STENCIL_TEST), lambda sc: sc.gl.stencilFunc(E.NEVER, 0, 0xFF), False),
    "stencilOp and ref": (lambda sc: (sc.gl.enable(E.STENCIL_TEST), sc.gl.stencilFunc(E.ALWAYS, 1, 0xFF)),
                          lambda sc: (sc.gl.stencilOp(E.KEEP, E.KEEP, E.REPLACE), sc.gl.disable(E.CULL_FACE),
                                      sc.gl.depthFunc(E.ALWAYS), sc.gl.stencilFunc(E.NOTEQUAL, 1, 0xFF)), False),
    "bufferData": (_nothing, lambda sc: (sc.gl.bindBuffer(E.ARRAY_BUFFER, sc.pos_buffer),
                                         sc.gl.bufferData(E.ARRAY_BUFFER, S.f32(POS * 0.5), E.STATIC_DRAW)), False),
    "bufferSubData": (_nothing, lambda sc: (sc.gl.bindBuffer(E.ARRAY_BUFFER, sc.col_buffer),
                                            sc.gl.bufferSubData(E.ARRAY_BUFFER, 16, S.f32(np.ones((35, 4))))), False),
    "vertexAttribPointer": (_nothing, lambda sc: (sc.gl.bindBuffer(E.ARRAY_BUFFER, sc.pos_buffer),
                                                  sc.gl.vertexAttribPointer(sc.col, 3, E.FLOAT, False, 0, 0)), False),
    "disableVertexAttribArray": (lambda sc: sc.gl.vertexAttrib4f(sc.col, 0.9, 0.1, 0.1, 1.0),
                                 lambda sc: sc.gl.disableVertexAttribArray(sc.col), False),
    "vertexAttrib4f (disabled array)": (_disabled_colour, lambda sc: sc.gl.vertexAttrib4f(sc.col, 0.1, 0.9, 0.1, 1.0),
                                        False),
    "enableVertexAttribArray": (_disabled_colour, lambda sc: sc.gl.enableVertexAttribArray(sc.col), False),
    "deleteBuffer": (_nothing, lambda sc: sc.gl.deleteBuffer(sc.pos_buffer), False),
    "bindVertexArrayOES": (_vao, lambda sc: sc.extra["vao"][0].bindVertexArrayOES(sc.extra["vao"][1]), False),
    "bindFramebuffer": (_fbo, lambda sc: sc.gl.bindFramebuffer(E.FRAMEBUFFER, sc.extra["fbo"]), False),
    "element bufferSubData": (_nothing, lambda sc: sc.gl.bufferSubData(E.ELEMENT_ARRAY_BUFFER, 12,
                                                                      np.zeros(30, dtype=np.uint16)), True),
    "bind another element buffer": (
        _nothing, lambda sc: (sc.gl.bindBuffer(E.ELEMENT_ARRAY_BUFFER, sc.gl.createBuffer()),
                              sc.gl.bufferData(E.ELEMENT_ARRAY_BUFFER, np.arange(18, 36, dtype=np.uint16),
                                               E.STATIC_DRAW)), True),
}


@pytest.mark.parametrize("form", ["batch", "compiled"])
@pytest.mark.parametrize("name", list(CHANGES))
def test_a_change_between_two_draws_is_drawn_like_a_fresh_context(form: str, name: str) -> None:
    before, change, elements = CHANGES[name]
    drawn = setup(form)
    before(drawn)
    first = frame(drawn, elements)
    assert drawn.gl.getError() == E.NO_ERROR
    change(drawn)
    second = frame(drawn, elements)
    fresh = setup(form)
    before(fresh)
    change(fresh)
    expected = frame(fresh, elements)
    assert drawn.gl.getError() == fresh.gl.getError()
    assert not np.array_equal(first, expected), f"{name}: the change does not show, the case proves nothing"
    np.testing.assert_array_equal(second, expected)


def test_an_unchanged_draw_reuses_its_plan() -> None:
    """With nothing changed, the pipeline gets the very same state, uniform table and attribute arrays again;
    a uniform set gives a new table (and a new one is made only then)."""
    from tinygl.pipeline import draw as D

    calls = []
    sc = setup("batch")
    real = D.draw

    def spy(*args: Any, **kwargs: Any) -> None:
        calls.append(args)
        real(*args, **kwargs)

    D.draw = spy
    try:
        frame(sc, False)
        frame(sc, False)
        set_mvp(sc, sc.program, 30.0)
        frame(sc, False)
    finally:
        D.draw = real
    (_, attrs1, uni1, _, idx1, state1, _), (_, attrs2, uni2, _, idx2, state2, _), (_, attrs3, uni3, *_) = calls
    assert attrs1 is attrs2 and uni1 is uni2 and idx1 is idx2 and state1 is state2
    assert attrs3 is attrs1 and uni3 is not uni1
    with pytest.raises(TypeError):
        uni1["mvp"] = None  # the table a plan hands out cannot be changed
    with pytest.raises(ValueError):
        uni1["mvp"][0, 0] = 2.0  # nor its arrays (GLSL uniforms are read-only)


def test_packing_a_context_table_equals_pack_uniforms() -> None:
    """The pipeline packs the context's (already coerced) uniform tables without coercing again: bit for bit
    what fused.pack_uniforms gives for every uniform kind."""
    from tinygl.core.state import FrozenUniforms
    from tinygl.gl.program import glsl_type
    from tinygl.pipeline import fused
    from tinygl.pipeline.draw import _pack_coerced

    types = {n: glsl_type(t) for n, t in dict(a="float", b="vec3", c="mat4", d="int", e="bvec2", f="bool",
                                              m="mat3", i="ivec4", z="mat2").items()}   # samplers: pack_uniforms
    rng = np.random.default_rng(1)
    values = {n: t.coerce(rng.integers(0, 2, t.components) if t.kind == "bool" else rng.standard_normal(t.components)
                          * 10) for n, t in types.items()}
    layout = fused.uniform_layout(types)
    expected = fused.pack_uniforms(layout, values)
    assert expected.shape == (1 + 3 + 16 + 1 + 2 + 1 + 9 + 4 + 4,)
    np.testing.assert_array_equal(_pack_coerced(layout, FrozenUniforms(values)).view(np.int64),
                                  expected.view(np.int64))


@pytest.mark.parametrize("form", ["batch", "compiled"])
@pytest.mark.parametrize("name", [n for n in CHANGES if not CHANGES[n][2] and n not in (
    "relink (uniforms back to zero)", "deleteBuffer", "bindFramebuffer", "bindVertexArrayOES", "useProgram")])
def test_a_change_and_back_draws_like_a_fresh_context(form: str, name: str) -> None:
    """A frame drawn after a change, and the frame after undoing it (the context's recent snapshots and plans
    come back into use), each equal a fresh context's frame with that state."""
    before, change, _ = CHANGES[name]
    drawn = setup(form)
    before(drawn)
    start = frame(drawn, False)
    change(drawn)
    changed = frame(drawn, False)
    _undo(drawn, name)
    back = frame(drawn, False)
    fresh = setup(form)
    before(fresh)
    np.testing.assert_array_equal(back, frame(fresh, False))
    np.testing.assert_array_equal(back, start)
    assert not np.array_equal(changed, start), f"{name}: the change does not show"
    assert drawn.gl.getError() == E.NO_ERROR


def _undo(sc: Scene, name: str) -> None:
    """Set back what CHANGES[name]'s change set, by the same calls with the values setup() and ``before`` gave."""
    gl = sc.gl
    undo = {
        "uniformMatrix4fv": lambda: set_mvp(sc, sc.program, 35.0),
        "blend": lambda: (gl.disable(E.BLEND), gl.blendFunc(E.ONE, E.ZERO), gl.blendColor(0.0, 0.0, 0.0, 0.0)),
        "blendColor": lambda: gl.blendColor(0.0, 0.0, 0.0, 0.0),
        "blendEquation": lambda: gl.blendEquation(E.FUNC_ADD),
        "cullFace": lambda: gl.cullFace(E.BACK),
        "frontFace": lambda: gl.frontFace(E.CCW),
        "disable CULL_FACE": lambda: gl.enable(E.CULL_FACE),
        "depthFunc": lambda: gl.depthFunc(E.LESS),
        "depthMask": lambda: gl.depthMask(True),
        "depthRange": lambda: gl.depthRange(0.0, 1.0),
        "polygonOffset": lambda: gl.polygonOffset(0.0, 0.0),
        "viewport": lambda: gl.viewport(0, 0, W, H),
        "scissor": lambda: gl.scissor(0, 0, W, H),
        "colorMask": lambda: gl.colorMask(True, True, True, True),
        "dither": lambda: gl.enable(E.DITHER),
        "stencilFunc": lambda: gl.stencilFunc(E.ALWAYS, 0, 0xFFFFFFFF),
        "stencilOp and ref": lambda: (gl.stencilOp(E.KEEP, E.KEEP, E.KEEP), gl.enable(E.CULL_FACE),
                                      gl.depthFunc(E.LESS), gl.stencilFunc(E.ALWAYS, 1, 0xFF)),
        "bufferData": lambda: (gl.bindBuffer(E.ARRAY_BUFFER, sc.pos_buffer),
                               gl.bufferData(E.ARRAY_BUFFER, POS, E.STATIC_DRAW)),
        "bufferSubData": lambda: (gl.bindBuffer(E.ARRAY_BUFFER, sc.col_buffer),
                                  gl.bufferSubData(E.ARRAY_BUFFER, 16, COL[1:])),
        "vertexAttribPointer": lambda: (gl.bindBuffer(E.ARRAY_BUFFER, sc.col_buffer),
                                        gl.vertexAttribPointer(sc.col, 4, E.FLOAT, False, 0, 0)),
        "disableVertexAttribArray": lambda: gl.enableVertexAttribArray(sc.col),
        "vertexAttrib4f (disabled array)": lambda: gl.vertexAttrib4f(sc.col, 0.9, 0.1, 0.1, 1.0),
        "enableVertexAttribArray": lambda: gl.disableVertexAttribArray(sc.col),
    }
    undo[name]()


def test_a_state_that_comes_back_gets_its_snapshot_again_but_not_one_with_another_zero() -> None:
    """The context hands out a recent snapshot again when every field is equal; a float field that differs only in
    the sign of a zero (== would call them equal) gets a snapshot of its own, which the pipeline then sees."""
    gl = tinygl.create_context(4, 4)
    first = gl._render_state()
    gl.enable(E.DEPTH_TEST)
    depth = gl._render_state()
    gl.disable(E.DEPTH_TEST)
    assert gl._render_state() is first and depth is not first
    for set_zero, unset, read in (
            (lambda: gl.depthRange(-0.0, 1.0), lambda: gl.depthRange(0.0, 1.0), lambda s: s.depth_range[0]),
            (lambda: gl.blendColor(-0.0, 0.0, 0.0, 0.0), lambda: gl.blendColor(0.0, 0.0, 0.0, 0.0),
             lambda s: s.blend_color[0]),
            (lambda: gl.polygonOffset(-0.0, 0.0), lambda: gl.polygonOffset(0.0, 0.0),
             lambda s: s.polygon_offset_factor),
            (lambda: gl.polygonOffset(0.0, -0.0), lambda: gl.polygonOffset(0.0, 0.0),
             lambda s: s.polygon_offset_units),
            (lambda: gl.sampleCoverage(-0.0, False), lambda: gl.sampleCoverage(1.0, False),
             lambda s: s.sample_coverage_value)):
        set_zero()
        negative = gl._render_state()
        assert negative is not first and np.copysign(1.0, read(negative)) == -1.0
        unset()
        if read(first) == 0.0:
            assert gl._render_state() is first
        gl.getError()
    fields = {f for f, v in vars(first).items() if isinstance(v, float) or (
        isinstance(v, tuple) and v and all(isinstance(x, float) for x in v))}
    assert fields == {"depth_range", "blend_color", "polygon_offset_factor", "polygon_offset_units", "line_width",
                      "sample_coverage_value", "sample_offset"}  # every float field is compared by its bits


def test_a_new_table_packs_like_a_fresh_packing() -> None:
    """DrawContext.packed_uniforms packs a new table of the same layout by writing only its new values into the
    last packing: after every change (one value, several, back to an earlier object) it equals
    fused.pack_uniforms of that table, bit for bit."""
    from tinygl.core.state import FrozenUniforms
    from tinygl.gl.program import glsl_type
    from tinygl.pipeline import fused
    from tinygl.pipeline.draw import DrawContext

    types = {n: glsl_type(t) for n, t in dict(a="float", b="vec3", c="mat4", d="int", e="bvec2").items()}
    layout = fused.uniform_layout(types)
    rng = np.random.default_rng(4)

    def value(name: str) -> Any:
        t = types[name]
        return t.coerce(rng.integers(0, 2, t.components) if t.kind == "bool" else rng.standard_normal(t.components))

    context = DrawContext()
    values = {n: value(n) for n in types}
    first = dict(values)
    for step in range(12):
        changed = [list(types)[step % 5]] if step < 8 else list(types)[:step - 6]
        values.update({n: value(n) for n in changed})
        if step == 10:
            values["c"] = first["c"]  # an object of an earlier table again
        table = FrozenUniforms(values)
        packed = context.packed_uniforms(layout, table)
        expected = fused.pack_uniforms(layout, dict(values))
        np.testing.assert_array_equal(packed.view(np.int64), expected.view(np.int64))
        assert context.packed_uniforms(layout, table) is packed


@pytest.mark.parametrize("form", ["batch", "compiled"])
def test_two_programs_taking_turns_draw_like_fresh_contexts(form: str) -> None:
    """Two programs drawn in turn, each with a new mvp every time (the pipeline keeps one program's plan and
    packing at a time): every frame equals a fresh context's drawing that program with that mvp."""
    drawn = setup(form)
    other = shaders(form, S.FRAG_COORD)
    programs = [drawn.program, tinygl.create_program(drawn.gl, other.vertex, other.fragment)]
    drawn.gl.useProgram(programs[1])
    drawn.gl.uniform2f(drawn.gl.getUniformLocation(programs[1], "size"), float(W), float(H))
    frames = []
    for step in range(6):
        program = programs[step % 2]
        drawn.gl.useProgram(program)
        set_mvp(drawn, program, 20.0 + 9.0 * step)
        got = frame(drawn, False)
        fresh = setup(form)
        if step % 2:
            _other_program(fresh)
        set_mvp(fresh, fresh.gl.getParameter(E.CURRENT_PROGRAM), 20.0 + 9.0 * step)
        np.testing.assert_array_equal(got, frame(fresh, False), err_msg=f"step {step}")
        assert drawn.gl.getError() == fresh.gl.getError() == E.NO_ERROR
        frames.append(got)
    assert len({f.tobytes() for f in frames}) == 6


# Calls a random frame sequence picks from: (name, function of (scene, random generator)); every value drawn from a
# few, so states come back (the context's recent snapshots and the pipeline's plans are reused), -0.0 included.
RANDOM_CALLS: list[tuple[str, Callable[[Scene, np.random.Generator], None]]] = [
    ("depth test", lambda sc, r: (sc.gl.enable if r.integers(2) else sc.gl.disable)(E.DEPTH_TEST)),
    ("cull", lambda sc, r: (sc.gl.enable if r.integers(2) else sc.gl.disable)(E.CULL_FACE)),
    ("cull face", lambda sc, r: sc.gl.cullFace([E.BACK, E.FRONT][r.integers(2)])),
    ("depth func", lambda sc, r: sc.gl.depthFunc([E.LESS, E.GREATER, E.ALWAYS][r.integers(3)])),
    ("depth range", lambda sc, r: sc.gl.depthRange([0.0, -0.0, 0.25][r.integers(3)], 1.0)),
    ("blend", lambda sc, r: (sc.gl.enable if r.integers(2) else sc.gl.disable)(E.BLEND)),
    ("blend func", lambda sc, r: sc.gl.blendFunc(E.CONSTANT_COLOR, [E.ONE, E.ZERO][r.integers(2)])),
    ("blend colour", lambda sc, r: sc.gl.blendColor([0.0, -0.0, 0.5][r.integers(3)], 0.25, 0.0, 1.0)),
    ("colour mask", lambda sc, r: sc.gl.colorMask(bool(r.integers(2)), True, True, True)),
    ("dither", lambda sc, r: (sc.gl.enable if r.integers(2) else sc.gl.disable)(E.DITHER)),
    ("viewport", lambda sc, r: sc.gl.viewport(*[(0, 0, W, H), (2, 3, 12, 14)][r.integers(2)])),
    ("polygon offset", lambda sc, r: (sc.gl.enable(E.POLYGON_OFFSET_FILL),
                                      sc.gl.polygonOffset(0.0, [0.0, 1e5, -0.0][r.integers(3)]))),
    ("stencil", lambda sc, r: (sc.gl.enable(E.STENCIL_TEST), sc.gl.stencilFunc(E.ALWAYS, 1, 0xFF),
                               sc.gl.stencilOp(E.KEEP, E.KEEP, [E.KEEP, E.REPLACE][r.integers(2)]))),
    ("mvp", lambda sc, r: set_mvp(sc, sc.program, [35.0, 65.0][r.integers(2)])),
    ("colour array", lambda sc, r: (sc.gl.disableVertexAttribArray if r.integers(2)
                                    else sc.gl.enableVertexAttribArray)(sc.col)),
    ("current colour", lambda sc, r: sc.gl.vertexAttrib4f(sc.col, [0.9, 0.1][r.integers(2)], 0.5, 0.1, 1.0)),
    ("colour buffer", lambda sc, r: (sc.gl.bindBuffer(E.ARRAY_BUFFER, sc.col_buffer), sc.gl.bufferData(
        E.ARRAY_BUFFER, [COL, S.f32(COL[::-1].copy())][r.integers(2)], E.STATIC_DRAW))),
]


@pytest.mark.parametrize("form", ["batch", "compiled"])
@pytest.mark.parametrize("seed", range(2))
def test_random_frame_sequences_draw_like_fresh_contexts(form: str, seed: int) -> None:
    """Sixteen frames, each after a few random calls of RANDOM_CALLS, equal what a fresh context draws after the
    same calls from the start, so no plan, snapshot or packing survives a change it depends on."""
    rng = np.random.default_rng(seed)
    drawn = setup(form)
    history: list[tuple[int, int]] = []
    changed = 0
    previous = frame(drawn, False)
    for _ in range(16):
        for _ in range(int(rng.integers(2, 5))):
            pick, value_seed = int(rng.integers(len(RANDOM_CALLS))), int(rng.integers(1 << 30))
            RANDOM_CALLS[pick][1](drawn, np.random.default_rng(value_seed))
            history.append((pick, value_seed))
        got = frame(drawn, False)
        fresh = setup(form)
        for pick, value_seed in history:
            RANDOM_CALLS[pick][1](fresh, np.random.default_rng(value_seed))
        np.testing.assert_array_equal(got, frame(fresh, False), err_msg=str([RANDOM_CALLS[p][0] for p, _ in history]))
        assert drawn.gl.getError() == fresh.gl.getError() == E.NO_ERROR
        changed += not np.array_equal(got, previous)
        previous = got
    assert changed >= 5  # the calls changed what was drawn, or the sequence would prove little


def test_arrays_disabled_and_enabled_again_keep_the_plan() -> None:
    """A frame that disables its arrays after drawing and enables them before the next draw (what the reference
    harness does) hands the pipeline the very same attribute table; a real change in between (another pointer)
    does not."""
    from tinygl.pipeline import draw as D

    calls = []
    sc = setup("batch")
    real = D.draw

    def spy(*args: Any, **kwargs: Any) -> None:
        calls.append(args[1])
        real(*args, **kwargs)

    D.draw = spy
    try:
        frame(sc, False)
        for loc in (sc.pos, sc.col):
            sc.gl.disableVertexAttribArray(loc)
        for loc in (sc.pos, sc.col):
            sc.gl.enableVertexAttribArray(loc)
        frame(sc, False)
        sc.gl.disableVertexAttribArray(sc.col)
        frame(sc, False)
        sc.gl.enableVertexAttribArray(sc.col)
        sc.gl.bindBuffer(E.ARRAY_BUFFER, sc.pos_buffer)
        sc.gl.vertexAttribPointer(sc.col, 3, E.FLOAT, False, 0, 0)
        frame(sc, False)
    finally:
        D.draw = real
    first, again, disabled, repointed = calls
    assert again is first and disabled is not first and repointed is not first
    assert not np.array_equal(repointed["vColor"], first["vColor"])
