"""Buffer objects and vertexAttribPointer decoding, checked against hand-packed struct buffers and hand formulas."""
from __future__ import annotations

import itertools
import struct
import warnings
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from gl_helpers import array_buffer, pass_program, recorder  # noqa: F401 (fixture)

import tinygl
from tinygl.gl import buffers as B
from tinygl.core import enums as E

# type -> (struct code, size in bytes, bits, signed, sample values covering the extremes)
TYPES = {
    E.FLOAT: ("f", 4, None, True, [0.0, 1.5, -2.25, 1e6, -0.125]),
    E.BYTE: ("b", 1, 8, True, [-128, -127, -1, 0, 1, 127, 64]),
    E.UNSIGNED_BYTE: ("B", 1, 8, False, [0, 1, 128, 254, 255]),
    E.SHORT: ("h", 2, 16, True, [-32768, -32767, -1, 0, 1, 32767, 1000]),
    E.UNSIGNED_SHORT: ("H", 2, 16, False, [0, 1, 32768, 65534, 65535]),
}


def expected_value(gl_type: int, raw, normalized: bool) -> float:
    """The hand rule: unsigned c/(2^b-1); signed max(c/(2^(b-1)-1), -1) (ES 3.0 2.1.6.1); floats as stored."""
    code, _, bits, signed, _ = TYPES[gl_type]
    if gl_type == E.FLOAT or not normalized:
        return float(np.float32(raw)) if gl_type == E.FLOAT else float(raw)
    if signed:
        return float(max(Fraction(raw, 2 ** (bits - 1) - 1), Fraction(-1)))
    return float(Fraction(raw, 2 ** bits - 1))


def pack_vertices(gl_type: int, size: int, stride: int, offset: int, n: int):
    """A buffer of n vertices laid out by hand with struct, padding filled with 0xAB; and the raw values."""
    code, item, _, _, samples = TYPES[gl_type]
    step = stride or size * item
    total = offset + (n - 1) * step + size * item + 3  # trailing garbage must not be read
    buf = bytearray(b"\xab" * total)
    raw = []
    cycle = itertools.cycle(samples)
    for i in range(n):
        vals = [next(cycle) for _ in range(size)]
        raw.append(vals)
        struct.pack_into("<" + code * size, buf, offset + i * step, *vals)
    return bytes(buf), raw


CASES = [(t, size, norm, pad, off)
         for t in TYPES for size in (1, 2, 3, 4) for norm in (False, True) for pad in (0, 1, 3) for off in (0, 2)]


@pytest.mark.parametrize("gl_type,size,normalized,pad,off_items", CASES)
def test_decode_matches_struct_packed_buffer(gl_type, size, normalized, pad, off_items):
    item = TYPES[gl_type][1]
    stride = 0 if pad == 0 else (size + pad) * item
    offset = off_items * item
    n = 7
    data, raw = pack_vertices(gl_type, size, stride, offset, n)
    expected = np.array([[expected_value(gl_type, r, normalized) for r in row] for row in raw])
    got = B.decode_attribute(data, size, gl_type, normalized, stride, offset, 0, n)
    assert got.dtype == np.float64 and got.shape == (n, size)
    np.testing.assert_array_equal(got, expected)
    # A sub-range first..first+count-1 is the same rows.
    np.testing.assert_array_equal(B.decode_attribute(data, size, gl_type, normalized, stride, offset, 2, 4),
                                  expected[2:6])
    # The byte count the range check uses is exactly what the hand layout needs.
    assert B.attrib_bytes_needed(size, gl_type, stride, offset, n) == len(data) - 3


def test_normalized_extremes_by_hand():
    data = struct.pack("<4b", -128, -127, 0, 127)
    np.testing.assert_array_equal(B.decode_attribute(data, 4, E.BYTE, True, 0, 0, 0, 1), [[-1.0, -1.0, 0.0, 1.0]])
    data = struct.pack("<2H", 65535, 0)
    np.testing.assert_array_equal(B.decode_attribute(data, 2, E.UNSIGNED_SHORT, True, 0, 0, 0, 1), [[1.0, 0.0]])
    data = struct.pack("<h", -16384)
    assert B.decode_attribute(data, 1, E.SHORT, True, 0, 0, 0, 1)[0, 0] == -16384 / 32767


@pytest.mark.parametrize("k,width,expected", [
    (2, 4, [1.0, 2.0, 0.0, 1.0]),
    (3, 4, [1.0, 2.0, 3.0, 1.0]),
    (1, 4, [1.0, 0.0, 0.0, 1.0]),
    (1, 3, [1.0, 0.0, 0.0]),
    (4, 2, [1.0, 2.0]),
    (4, 4, [1.0, 2.0, 3.0, 4.0]),
])
def test_fill_to_width_defaults(k, width, expected):
    values = np.array([[1.0, 2.0, 3.0, 4.0][:k]] * 2)
    np.testing.assert_array_equal(B.fill_to_width(values, width), [expected] * 2)


@pytest.mark.parametrize("data,expected", [
    (np.array([1.0, -2.0], dtype=np.float32), struct.pack("<2f", 1.0, -2.0)),
    (np.array([1.0], dtype=">f4"), struct.pack("<f", 1.0)),
    (np.array([[1, 2], [3, 4]], dtype=np.uint16), struct.pack("<4H", 1, 2, 3, 4)),
    (np.array([1.0], dtype=np.float64), struct.pack("<d", 1.0)),
    (np.arange(6, dtype=np.int16)[::2], struct.pack("<3h", 0, 2, 4)),
    (b"\x01\x02", b"\x01\x02"),
    (bytearray(b"\x03"), b"\x03"),
    (memoryview(b"\x04\x05"), b"\x04\x05"),
])
def test_as_bytes_accepts_buffer_sources(data, expected):
    assert B.as_bytes(data) == expected


@pytest.mark.parametrize("data", [[1.0, 2.0], (1, 2), "abc", np.array(["a"]), np.array([1 + 2j])])
def test_as_bytes_rejects_non_buffers_with_type_error(data):
    with pytest.raises(TypeError):
        B.as_bytes(data)


def test_buffer_data_sub_data_and_parameters():
    gl = tinygl.create_context(4, 4)
    buf = gl.createBuffer()
    assert not gl.isBuffer(buf)  # WebGL: not a buffer until first bound
    gl.bindBuffer(gl.ARRAY_BUFFER, buf)
    assert gl.isBuffer(buf)
    gl.bufferData(gl.ARRAY_BUFFER, 12, gl.DYNAMIC_DRAW)
    assert buf.data == bytearray(12)
    assert gl.getBufferParameter(gl.ARRAY_BUFFER, gl.BUFFER_SIZE) == 12
    assert gl.getBufferParameter(gl.ARRAY_BUFFER, gl.BUFFER_USAGE) == gl.DYNAMIC_DRAW
    gl.bufferSubData(gl.ARRAY_BUFFER, 4, np.array([7.5], dtype=np.float32))
    assert bytes(buf.data) == b"\0" * 4 + struct.pack("<f", 7.5) + b"\0" * 4
    gl.bufferData(gl.ARRAY_BUFFER, tinygl.mv.flatten([tinygl.mv.vec2(1, 2)]), gl.STATIC_DRAW)
    assert bytes(buf.data) == struct.pack("<2f", 1.0, 2.0)
    assert gl.getError() == gl.NO_ERROR
    gl.deleteBuffer(buf)
    assert not gl.isBuffer(buf)
    assert gl.getParameter(gl.ARRAY_BUFFER_BINDING) is None


def test_draw_gathers_interleaved_attributes_with_first_offset(recorder):
    """drawArrays(first=2, count=3) hands vertices 2..4 of an interleaved buffer, filled to vec4."""
    gl = tinygl.create_context(8, 8)
    pass_program(gl)
    rows = [(i * 1.0, -i * 1.0, 10 + i, 20 + i, 255 - i) for i in range(6)]  # x, y (float) + 3 ubytes + pad byte
    data = b"".join(struct.pack("<2f4B", x, y, r, g, b, 0) for x, y, r, g, b in rows)
    array_buffer(gl, np.frombuffer(data, dtype=np.uint8))
    program = gl.getParameter(gl.CURRENT_PROGRAM)
    pos, col = gl.getAttribLocation(program, "vPosition"), gl.getAttribLocation(program, "vColor")
    gl.vertexAttribPointer(pos, 2, gl.FLOAT, False, 12, 0)
    gl.vertexAttribPointer(col, 3, gl.UNSIGNED_BYTE, True, 12, 8)
    gl.enableVertexAttribArray(pos)
    gl.enableVertexAttribArray(col)
    gl.drawArrays(gl.TRIANGLES, 2, 3)
    assert gl.getError() == gl.NO_ERROR
    (call,) = recorder.draws
    np.testing.assert_array_equal(call["attributes"]["vPosition"], [[i, -i, 0, 1] for i in (2, 3, 4)])
    np.testing.assert_array_equal(call["attributes"]["vColor"],
                                  [[(10 + i) / 255, (20 + i) / 255, (255 - i) / 255, 1] for i in (2, 3, 4)])
    np.testing.assert_array_equal(call["indices"], [0, 1, 2])
    assert call["mode"] == gl.TRIANGLES


def test_draw_elements_relative_indices_and_constant_attribute(recorder):
    """Indices 5, 3, 4 become 2, 0, 1 over vertices 3..5; a disabled attribute reads vertexAttrib's value."""
    gl = tinygl.create_context(8, 8)
    program = pass_program(gl)
    array_buffer(gl, np.arange(16, dtype=np.float32))  # 8 vec2 positions: (2i, 2i+1)
    pos = gl.getAttribLocation(program, "vPosition")
    gl.vertexAttribPointer(pos, 2, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(pos)
    gl.vertexAttrib3f(gl.getAttribLocation(program, "vColor"), 0.25, 0.5, 0.75)
    ebuf = gl.createBuffer()
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ebuf)
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, np.array([9, 5, 3, 4], dtype=np.uint16), gl.STATIC_DRAW)
    gl.drawElements(gl.TRIANGLES, 3, gl.UNSIGNED_SHORT, 2)
    assert gl.getError() == gl.NO_ERROR
    (call,) = recorder.draws
    np.testing.assert_array_equal(call["indices"], [2, 0, 1])
    np.testing.assert_array_equal(call["attributes"]["vPosition"], [[6, 7, 0, 1], [8, 9, 0, 1], [10, 11, 0, 1]])
    np.testing.assert_array_equal(call["attributes"]["vColor"], [[0.25, 0.5, 0.75, 1.0]] * 3)


@given(gl_type=st.sampled_from(sorted(TYPES)), size=st.integers(1, 4), normalized=st.booleans(),
       pad_items=st.integers(0, 5), off_items=st.integers(0, 6), n=st.integers(1, 9),
       data=st.data())
def test_decode_matches_struct_unpack_on_random_bytes(gl_type, size, normalized, pad_items, off_items, n, data):
    """Any byte pattern decodes as struct.unpack_from reads it vertex by vertex (NaN floats compare as NaN)."""
    code, item, _, _, _ = TYPES[gl_type]
    stride = 0 if pad_items == 0 else (size + pad_items) * item
    if stride > 255:
        stride = 0
    offset = off_items * item
    need = B.attrib_bytes_needed(size, gl_type, stride, offset, n)
    raw = data.draw(st.binary(min_size=need, max_size=need + 8))
    step = stride or size * item
    expected = np.array([[expected_value(gl_type, c, normalized)
                          for c in struct.unpack_from("<" + code * size, raw, offset + i * step)] for i in range(n)])
    got = B.decode_attribute(raw, size, gl_type, normalized, stride, offset, 0, n)
    np.testing.assert_array_equal(got, expected)


# -- conformance: the same pointers through Mesa llvmpipe (transform feedback reads back what GL decoded) --

@pytest.fixture(scope="module")
def llvmpipe_attribs():
    """A moderngl context, a pass-through transform-feedback program and raw vertexAttribPointer."""
    import ctypes

    from reference.llvmpipe import _RawGL, require_or_skip

    class AttribGL(_RawGL):
        _SIGNATURES = {
            "glBindVertexArray": (None, ctypes.c_uint),
            "glBindBuffer": (None, ctypes.c_uint, ctypes.c_uint),
            "glVertexAttribPointer": (None, ctypes.c_uint, ctypes.c_int, ctypes.c_uint, ctypes.c_ubyte,
                                      ctypes.c_int, ctypes.c_void_p),
            "glEnableVertexAttribArray": (None, ctypes.c_uint),
        }

    try:
        import moderngl

        ctx = moderngl.create_standalone_context(backend="egl")
        raw = AttribGL()
    except Exception as exc:  # noqa: BLE001 - no moderngl/EGL/Mesa on this machine
        require_or_skip(f"{type(exc).__name__}: {exc}")
    ctx.simple_framebuffer((1, 1)).use()
    prog = ctx.program(vertex_shader="#version 330\nin vec4 a; out vec4 o; void main() { o = a; }", varyings=["o"])
    return moderngl, ctx, raw, prog


@pytest.mark.parametrize("gl_type,size,normalized,pad,off_items", CASES)
def test_decode_matches_llvmpipe(llvmpipe_attribs, gl_type, size, normalized, pad, off_items):
    moderngl, ctx, raw, prog = llvmpipe_attribs
    item = TYPES[gl_type][1]
    stride = 0 if pad == 0 else (size + pad) * item
    offset = off_items * item
    n = 7
    data, _ = pack_vertices(gl_type, size, stride, offset, n)
    vbo = ctx.buffer(data)
    vao = ctx.vertex_array(prog, [(vbo, "4f", "a")])  # replaced below by the pointer under test
    raw.BindVertexArray(vao.glo)
    raw.BindBuffer(E.ARRAY_BUFFER, vbo.glo)
    raw.VertexAttribPointer(prog["a"].location, size, gl_type, int(normalized), stride, offset)
    raw.EnableVertexAttribArray(prog["a"].location)
    raw.BindVertexArray(0)
    out = ctx.buffer(reserve=n * 16)
    vao.transform(out, moderngl.POINTS, vertices=n)
    expected = np.frombuffer(out.read(), dtype=np.float32).reshape(n, 4)
    got = B.fill_to_width(B.decode_attribute(data, size, gl_type, normalized, stride, offset, 0, n), 4)
    np.testing.assert_allclose(got, expected, rtol=1e-6, atol=0)
    for obj in (vao, vbo, out):
        obj.release()


def test_a_signalling_nan_float_decodes_to_nan_without_a_warning():
    """Random buffer bytes can hold a float32 signalling NaN (0x7f800001); widening it raised numpy's 'invalid value
    in cast' RuntimeWarning. It reads as NaN, quietly."""
    data = struct.pack("<I", 0x7F800001) * 3
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        values = B.decode_attribute(data, 3, E.FLOAT, False, 0, 0, 0, 1)
    assert values.shape == (1, 3) and np.isnan(values).all()
