"""OES_vertex_array_object and ANGLE_instanced_arrays, for real: VAOs hold pointers and the element binding
(not current values), instanced draws give each instance its divisor element, WebGL's errors."""
from __future__ import annotations

import numpy as np

import tinygl
from gl_helpers import array_buffer, pass_program

TRI = np.array([[-1, -1, 0, 1], [-0.5, -1, 0, 1], [-1, -0.5, 0, 1]], np.float32)  # lower-left corner


def setup(gl):
    prog = pass_program(gl)
    return prog, gl.getAttribLocation(prog, "vPosition"), gl.getAttribLocation(prog, "vColor")


def instanced_arrays(gl, ext, colors, divisor):
    """The pass-through program with TRI per vertex and ``colors`` per ``divisor`` instances."""
    prog, pos, col = setup(gl)
    for loc, data in ((pos, TRI), (col, np.array(colors, np.float32))):
        array_buffer(gl, data)
        gl.vertexAttribPointer(loc, 4, gl.FLOAT, False, 0, 0)
        gl.enableVertexAttribArray(loc)
    ext.vertexAttribDivisorANGLE(col, divisor)
    return pos, col


def test_vao_keeps_pointer_and_element_state_but_not_current_values():
    gl = tinygl.create_context(8, 8)
    ext = gl.getExtension("OES_vertex_array_object")
    prog, pos, col = setup(gl)
    vao = ext.createVertexArrayOES()
    assert not ext.isVertexArrayOES(vao)
    ext.bindVertexArrayOES(vao)
    assert ext.isVertexArrayOES(vao) and gl.getParameter(ext.VERTEX_ARRAY_BINDING_OES) is vao
    array_buffer(gl, TRI)
    gl.vertexAttribPointer(pos, 4, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(pos)
    elements = gl.createBuffer()
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, elements)
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, np.array([0, 1, 2], np.uint16), gl.STATIC_DRAW)
    gl.vertexAttrib4f(col, 1, 0, 0, 1)  # context state: survives the VAO switch
    ext.bindVertexArrayOES(None)
    assert not gl.getVertexAttrib(pos, gl.VERTEX_ATTRIB_ARRAY_ENABLED)
    assert gl.getParameter(gl.ELEMENT_ARRAY_BUFFER_BINDING) is None
    np.testing.assert_array_equal(gl.getVertexAttrib(col, gl.CURRENT_VERTEX_ATTRIB), [1, 0, 0, 1])
    gl.drawElements(gl.TRIANGLES, 3, gl.UNSIGNED_SHORT, 0)
    assert gl.getError() == gl.INVALID_OPERATION  # the default VAO has no element buffer
    ext.bindVertexArrayOES(vao)
    assert gl.getParameter(gl.ELEMENT_ARRAY_BUFFER_BINDING) is elements
    gl.drawElements(gl.TRIANGLES, 3, gl.UNSIGNED_SHORT, 0)
    assert gl.getError() == gl.NO_ERROR
    panel = tinygl.framebuffer(gl)
    assert panel[7, 0] == 0xF800 and set(panel[panel != 0].tolist()) == {0xF800}  # red: the current value
    ext.deleteVertexArrayOES(vao)
    assert gl.getParameter(ext.VERTEX_ARRAY_BINDING_OES) is None and not ext.isVertexArrayOES(vao)


def test_vao_binding_query_needs_the_extension():
    gl = tinygl.create_context(2, 2)
    assert gl.getParameter(0x85B5) is None and gl.getError() == gl.INVALID_ENUM


def test_instanced_draw_gives_each_instance_its_divisor_element():
    gl = tinygl.create_context(8, 8)
    gl.disable(gl.DITHER)
    ext = gl.getExtension("ANGLE_instanced_arrays")
    # two instances in the same place, one colour each: the last one drawn wins
    pos, col = instanced_arrays(gl, ext, [[1, 0, 0, 1], [0, 0, 1, 1]], 1)
    assert gl.getVertexAttrib(col, ext.VERTEX_ATTRIB_ARRAY_DIVISOR_ANGLE) == 1
    ext.drawArraysInstancedANGLE(gl.TRIANGLES, 0, 3, 2)
    assert gl.getError() == gl.NO_ERROR
    assert tinygl.framebuffer(gl)[7, 0] == 0x001F  # instance 1 (blue) drawn after instance 0 (red)
    ext.drawArraysInstancedANGLE(gl.TRIANGLES, 0, 3, 3)
    assert gl.getError() == gl.INVALID_OPERATION  # 3 instances need 3 colours
    ext.drawArraysInstancedANGLE(gl.TRIANGLES, 0, 3, -1)
    assert gl.getError() == gl.INVALID_VALUE
    ext.vertexAttribDivisorANGLE(pos, 1)
    ext.drawArraysInstancedANGLE(gl.TRIANGLES, 0, 1, 1)
    assert gl.getError() == gl.INVALID_OPERATION  # no per-vertex array left
    ext.vertexAttribDivisorANGLE(99, 1)
    assert gl.getError() == gl.INVALID_VALUE


def test_instanced_elements_draw_counts_instances():
    gl = tinygl.create_context(8, 8)
    ext = gl.getExtension("ANGLE_instanced_arrays")
    seen = []
    from tinygl.pipeline import draw as D
    real = D.draw

    def spy(program, attributes, *rest, **options):
        seen.append(np.array(attributes["vColor"]))
        return real(program, attributes, *rest, **options)

    D.draw = spy
    try:
        instanced_arrays(gl, ext, [[1, 0, 0, 1], [0, 1, 0, 1]], 2)  # one colour per two instances
        elements = gl.createBuffer()
        gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, elements)
        gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, np.array([0, 1, 2], np.uint16), gl.STATIC_DRAW)
        ext.drawElementsInstancedANGLE(gl.TRIANGLES, 3, gl.UNSIGNED_SHORT, 0, 4)
    finally:
        D.draw = real
    assert gl.getError() == gl.NO_ERROR
    assert [tuple(c[0]) for c in seen] == [(1, 0, 0, 1), (1, 0, 0, 1), (0, 1, 0, 1), (0, 1, 0, 1)]
    assert all(c.shape == (3, 4) for c in seen)
