"""State setters called again with the arguments in place (what a frame that sets its whole state does) take a short
check instead of the conversions; these tests hold that short check to the general path.

Two contexts take the same random sequence of setter calls: one with plain Python numbers taken from a small pool
(the same objects come back, and every call is made twice: the second one finds its arguments in place), the other
with numpy scalars of the same values (a numpy scalar fails the short checks' type tests: every call converts).
After every call both must hold the same state (floats by their bits: -0.0 is not 0.0) and have recorded the same
error, and a repeated call must record its error again and change nothing.
"""
from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

import tinygl
from tinygl.core import enums as E

INTS = [0, 1, 2, 3, -1, 4, 8, 255, 256, 1 << 31, -(1 << 31)]
FLOATS = [0.0, -0.0, 0.25, 1.0, 1.5, -0.5, float("nan"), float("inf"), 1e40]
FACES = [E.FRONT, E.BACK, E.FRONT_AND_BACK, E.CCW]
CAPS = [E.DEPTH_TEST, E.CULL_FACE, E.BLEND, E.SCISSOR_TEST, E.POLYGON_OFFSET_FILL, E.STENCIL_TEST, E.DITHER, 0]
FACTORS = [E.ONE, E.ZERO, E.SRC_ALPHA, E.CONSTANT_COLOR, E.CONSTANT_ALPHA, E.SRC_ALPHA_SATURATE, E.FUNC_ADD]
FUNCS = [E.LESS, E.ALWAYS, E.NEVER, E.GREATER, E.KEEP]
OPS = [E.KEEP, E.REPLACE, E.INCR_WRAP, E.INVERT, E.LESS]
EQUATIONS = [E.FUNC_ADD, E.FUNC_SUBTRACT, E.FUNC_REVERSE_SUBTRACT, E.ONE]
BOOLS = [True, False]

# setter -> the pool of each argument
SETTERS = {
    "enable": [CAPS], "disable": [CAPS],
    "viewport": [INTS, INTS, INTS, INTS], "scissor": [INTS, INTS, INTS, INTS],
    "depthFunc": [FUNCS], "depthMask": [BOOLS], "depthRange": [FLOATS, FLOATS],
    "cullFace": [FACES], "frontFace": [[E.CW, E.CCW, E.BACK]],
    "blendFunc": [FACTORS, FACTORS], "blendFuncSeparate": [FACTORS, FACTORS, FACTORS, FACTORS],
    "blendEquation": [EQUATIONS], "blendEquationSeparate": [EQUATIONS, EQUATIONS],
    "blendColor": [FLOATS, FLOATS, FLOATS, FLOATS], "colorMask": [BOOLS, BOOLS, BOOLS, BOOLS],
    "polygonOffset": [FLOATS, FLOATS],
    "stencilFunc": [FUNCS, INTS, INTS], "stencilFuncSeparate": [FACES, FUNCS, INTS, INTS],
    "stencilOp": [OPS, OPS, OPS], "stencilOpSeparate": [FACES, OPS, OPS, OPS],
    "stencilMask": [INTS], "stencilMaskSeparate": [FACES, INTS],
    "clearColor": [FLOATS, FLOATS, FLOATS, FLOATS], "clearDepth": [FLOATS],
}
CALLS = st.lists(st.tuples(st.sampled_from(sorted(SETTERS)), st.lists(st.integers(0, 10), min_size=4, max_size=4)),
                 max_size=40)


def _numpy(value: object) -> object:
    """The same value as a numpy scalar (no short check takes one)."""
    if type(value) is bool:
        return np.bool_(value)
    if type(value) is float:
        return np.float64(value)
    return np.int64(value)


def _state(gl: tinygl.gl.context.WebGLRenderingContext) -> str:
    """Everything the setters write, floats with their sign (repr tells -0.0 from 0.0, and NaN)."""
    return repr((sorted(vars(gl._state).items()), gl._clear_color, gl._clear_depth))


@given(calls=CALLS)
def test_repeated_calls_match_the_general_path(calls: list) -> None:
    """Random setter calls, plain numbers (each call twice) against numpy scalars: the same state and errors."""
    plain, converted = tinygl.create_context(8, 8, stencil=True), tinygl.create_context(8, 8, stencil=True)
    for name, picks in calls:
        pools = SETTERS[name]
        args = [pool[p % len(pool)] for pool, p in zip(pools, picks)]
        getattr(plain, name)(*args)
        getattr(converted, name)(*map(_numpy, args))
        first = plain.getError()
        assert first == converted.getError(), (name, args)
        assert _state(plain) == _state(converted), (name, args)
        before = _state(plain)
        getattr(plain, name)(*args)   # the arguments in place: the short check, if any
        assert plain.getError() == first, (name, args)
        assert _state(plain) == before, (name, args)


def test_a_field_changed_by_another_setter_is_set_again() -> None:
    """The short checks read the state, not the call's history: after other calls (some through another setter of the
    same fields) changed them, the first calls' arguments set their values again, as on a context that never had
    them."""
    gl = tinygl.create_context(8, 8, stencil=True)
    calls = [("stencilFuncSeparate", (E.FRONT, E.LESS, 1, 0xFF)),
             ("stencilOpSeparate", (E.BACK, E.KEEP, E.KEEP, E.INCR)),
             ("stencilMaskSeparate", (E.FRONT, 0x0F)), ("blendFuncSeparate", (E.ONE, E.ONE, E.ZERO, E.ONE)),
             ("blendEquation", (E.FUNC_SUBTRACT,)), ("depthRange", (0.25, 0.75)), ("polygonOffset", (1.0, 2.0)),
             ("blendColor", (0.5, 0.25, 0.0, 1.0)), ("viewport", (1, 2, 3, 4)), ("scissor", (1, 2, 3, 4)),
             ("depthFunc", (E.GREATER,)), ("cullFace", (E.FRONT,)), ("frontFace", (E.CW,))]
    others = [("stencilFunc", (E.ALWAYS, 0, 0xFF)), ("stencilOp", (E.KEEP, E.KEEP, E.KEEP)), ("stencilMask", (0xFF,)),
              ("blendFunc", (E.ONE, E.ZERO)), ("blendEquationSeparate", (E.FUNC_ADD, E.FUNC_ADD)),
              ("depthRange", (0.0, 1.0)), ("polygonOffset", (0.0, 0.0)), ("blendColor", (0.0, 0.0, 0.0, 0.0)),
              ("viewport", (0, 0, 8, 8)), ("scissor", (0, 0, 8, 8)), ("depthFunc", (E.LESS,)),
              ("cullFace", (E.BACK,)), ("frontFace", (E.CCW,))]
    fresh = tinygl.create_context(8, 8, stencil=True)   # the others, then the calls once: nothing in place
    for name, args in [*others, *calls]:
        getattr(fresh, name)(*args)
    for name, args in calls:
        getattr(gl, name)(*args)
    first = _state(gl)
    for name, args in others:
        getattr(gl, name)(*args)
    assert _state(gl) != first
    for name, args in calls:
        getattr(gl, name)(*args)
    assert _state(gl) == _state(fresh) and gl.getError() == E.NO_ERROR


# setter -> (arguments, another valid value for each argument)
ONE_CHANGE = {
    "viewport": ((1, 2, 3, 4), (0, 0, 5, 6)), "scissor": ((1, 2, 3, 4), (0, 0, 5, 6)),
    "depthFunc": ((E.GREATER,), (E.LESS,)), "depthRange": ((0.25, 0.75), (0.0, 1.0)),
    "cullFace": ((E.FRONT,), (E.BACK,)), "frontFace": ((E.CW,), (E.CCW,)),
    "blendFuncSeparate": ((E.ONE, E.ONE, E.ZERO, E.ONE), (E.SRC_ALPHA, E.ZERO, E.ONE, E.ZERO)),
    "blendEquation": ((E.FUNC_SUBTRACT,), (E.FUNC_ADD,)),
    "blendColor": ((0.5, 0.25, 0.0, 1.0), (0.75, 0.5, -0.0, 0.0)), "polygonOffset": ((1.0, 2.0), (-0.0, 0.5)),
    "stencilFuncSeparate": ((E.FRONT, E.LESS, 1, 0xFF), (E.BACK, E.GREATER, 2, 0x0F)),
    "stencilOpSeparate": ((E.BACK, E.KEEP, E.KEEP, E.INCR), (E.FRONT, E.REPLACE, E.ZERO, E.KEEP)),
    "stencilMaskSeparate": ((E.FRONT, 0x0F), (E.BACK, 0xF0)), "colorMask": ((True, False, True, False),
                                                                          (False, True, False, True)),
    "enable": ((E.BLEND,), (E.CULL_FACE,)), "disable": ((E.DITHER,), (E.BLEND,)),
    "clearColor": ((0.5, 0.25, 0.0, 1.0), (0.75, 0.5, -0.0, 0.0)), "clearDepth": ((0.5,), (-0.0,)),
}


def test_a_call_that_differs_in_one_argument_is_no_repeat() -> None:
    """After a call, the same call with any one argument changed sets what the general path sets."""
    for name, (base, other) in ONE_CHANGE.items():
        for i in range(len(base)):
            changed = (*base[:i], other[i], *base[i + 1:])
            plain, converted = tinygl.create_context(8, 8, stencil=True), tinygl.create_context(8, 8, stencil=True)
            for args in (base, base, changed):
                getattr(plain, name)(*args)
                getattr(converted, name)(*map(_numpy, args))
            assert _state(plain) == _state(converted) and plain.getError() == converted.getError(), (name, changed)


POINTER_ARGS = {"size": [1, 2, 3, 4, 5, 0], "type": [E.FLOAT, E.UNSIGNED_BYTE, E.SHORT, E.INT],
                "normalized": [False, True], "stride": [0, 4, 8, 6, 256], "offset": [0, 4, 2, 12]}
VERTEX_CALLS = st.lists(st.tuples(st.sampled_from(["bind", "pointer", "enable", "disable", "delete", "data"]),
                                  st.lists(st.integers(0, 9), min_size=6, max_size=6)), max_size=30)


def _vertex_state(gl: tinygl.gl.context.WebGLRenderingContext, buffers: list) -> list:
    """Every attribute's pointer (its buffer by position in ``buffers``), enabled flag; the ARRAY_BUFFER binding."""
    def which(buffer: object) -> int | None:
        return None if buffer is None else next(i for i, b in enumerate(buffers) if b is buffer)
    return [[(which(a.buffer), a.size, a.type, a.normalized, a.stride, a.offset, a.enabled) for a in gl._attribs],
            which(gl._bindings[E.ARRAY_BUFFER])]


def _vertex_call(gl: tinygl.gl.context.WebGLRenderingContext, buffers: list, kind: str, picks: list,
                 convert: object) -> None:
    """One vertex-array call of the random sequence, its numbers passed through ``convert`` (TypeError ignored)."""
    index = convert([0, 1, 15, 16, -1][picks[0] % 5])
    pointer = [convert(pool[p % len(pool)]) for pool, p in zip(POINTER_ARGS.values(), picks[1:])]
    calls = {"bind": lambda: gl.bindBuffer(E.ARRAY_BUFFER, [*buffers, None][picks[1] % 3]),
             "pointer": lambda: gl.vertexAttribPointer(index, *pointer),
             "enable": lambda: gl.enableVertexAttribArray(index),
             "disable": lambda: gl.disableVertexAttribArray(index),
             "delete": lambda: gl.deleteBuffer(buffers[picks[1] % 2]),
             "data": lambda: gl.bufferData(E.ARRAY_BUFFER, np.zeros(8 * picks[1], np.float32), E.STATIC_DRAW)}
    try:
        calls[kind]()
    except TypeError:
        pass


@given(calls=VERTEX_CALLS)
def test_repeated_vertex_array_calls_match_the_general_path(calls: list) -> None:
    """bindBuffer, vertexAttribPointer, enable/disableVertexAttribArray (deleteBuffer and bufferData between):
    plain numbers, each call twice, against numpy scalars, as for the state setters above."""
    plain, converted = tinygl.create_context(4, 4), tinygl.create_context(4, 4)
    plain_buffers, converted_buffers = [plain.createBuffer(), plain.createBuffer()], [converted.createBuffer(),
                                                                                      converted.createBuffer()]
    for kind, picks in calls:
        _vertex_call(plain, plain_buffers, kind, picks, lambda v: v)
        _vertex_call(converted, converted_buffers, kind, picks, _numpy)
        error, state = plain.getError(), _vertex_state(plain, plain_buffers)
        assert error == converted.getError() and state == _vertex_state(converted, converted_buffers), (kind, picks)
        if kind in ("bind", "pointer", "enable", "disable"):
            _vertex_call(plain, plain_buffers, kind, picks, lambda v: v)   # in place: the short check, if any
            assert plain.getError() == error and _vertex_state(plain, plain_buffers) == state, (kind, picks)


def test_a_uniform_location_is_the_same_within_a_link_and_new_after_relinking() -> None:
    """getUniformLocation answers a name asked again with the location it gave; after a relink that location is
    stale (INVALID_OPERATION when set) and the name gets a new one."""
    from reference import scenes as S
    gl = tinygl.create_context(4, 4)
    program = tinygl.create_program(gl, S.COLOR.vertex, S.COLOR.fragment)
    gl.useProgram(program)
    first = gl.getUniformLocation(program, "pointSize")
    assert gl.getUniformLocation(program, "pointSize") is first and gl.getUniformLocation(program, "nothing") is None
    gl.linkProgram(program)
    again = gl.getUniformLocation(program, "pointSize")
    assert again is not first
    gl.uniform1f(first, 2.0)
    assert gl.getError() == E.INVALID_OPERATION
    gl.uniform1f(again, 2.0)
    assert gl.getError() == E.NO_ERROR and gl.getUniform(program, again) == 2.0


def test_the_pointer_of_a_deleted_buffer_is_no_pointer_in_place() -> None:
    """deleteBuffer leaves a pointer with no buffer (its offset kept): the same vertexAttribPointer call with nothing
    bound is INVALID_OPERATION (non-zero offset), with another buffer bound it points there."""
    gl = tinygl.create_context(4, 4)
    first, second = gl.createBuffer(), gl.createBuffer()
    gl.bindBuffer(E.ARRAY_BUFFER, first)
    gl.vertexAttribPointer(0, 2, E.FLOAT, False, 8, 4)
    gl.deleteBuffer(first)
    assert gl.getVertexAttrib(0, E.VERTEX_ATTRIB_ARRAY_BUFFER_BINDING) is None
    gl.vertexAttribPointer(0, 2, E.FLOAT, False, 8, 4)
    assert gl.getError() == E.INVALID_OPERATION
    gl.bindBuffer(E.ARRAY_BUFFER, second)
    gl.vertexAttribPointer(0, 2, E.FLOAT, False, 8, 4)
    assert gl.getError() == E.NO_ERROR and gl.getVertexAttrib(0, E.VERTEX_ATTRIB_ARRAY_BUFFER_BINDING) is second
