"""getSupportedExtensions / getExtension tell the truth, OES_element_index_uint draws with 32-bit indices,
getShaderPrecisionFormat answers float64's range."""
from __future__ import annotations

import numpy as np

import tinygl
from gl_helpers import array_buffer, pass_program


def triangle_with_indices(gl, index_type, dtype):
    prog = pass_program(gl)
    pos = np.zeros((70000, 4), np.float32)
    pos[69999] = (1, 1, 0, 1)
    pos[:, 3] = 1
    pos[0], pos[1] = (-1, -1, 0, 1), (1, -1, 0, 1)
    for name, data in (("vPosition", pos), ("vColor", np.ones((70000, 4), np.float32))):
        array_buffer(gl, data)
        loc = gl.getAttribLocation(prog, name)
        gl.vertexAttribPointer(loc, 4, gl.FLOAT, False, 0, 0)
        gl.enableVertexAttribArray(loc)
    elements = gl.createBuffer()
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, elements)
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, np.array([0, 1, 69999], dtype), gl.STATIC_DRAW)
    gl.drawElements(gl.TRIANGLES, 3, index_type, 0)


def test_uint_indices_need_the_extension_then_draw():
    gl = tinygl.create_context(8, 8)
    triangle_with_indices(gl, gl.UNSIGNED_INT, np.uint32)
    assert gl.getError() == gl.INVALID_ENUM and not tinygl.framebuffer(gl).any()
    assert "OES_element_index_uint" in gl.getSupportedExtensions()
    ext = gl.getExtension("oes_element_index_uint")
    assert ext is not None and gl.getExtension("OES_element_index_uint") is ext
    triangle_with_indices(gl, gl.UNSIGNED_INT, np.uint32)
    assert gl.getError() == gl.NO_ERROR
    # vertex 69999 (beyond 16 bits) is the top-right corner: the lower-right half triangle is drawn
    panel = tinygl.framebuffer(gl)
    assert panel[7, 7] == 0xFFFF and panel[0, 0] == 0 and 20 <= np.count_nonzero(panel) <= 44


def test_every_supported_extension_is_returned_and_unknown_ones_are_none():
    gl = tinygl.create_context(2, 2)
    assert all(gl.getExtension(name) is not None for name in gl.getSupportedExtensions())
    assert gl.getExtension("WEBGL_draw_buffers") is None and gl.getExtension("EXT_texture_filter_anisotropic") is None


def test_shader_precision_format():
    gl = tinygl.create_context(2, 2)
    f = gl.getShaderPrecisionFormat(gl.FRAGMENT_SHADER, gl.MEDIUM_FLOAT)
    assert (f.rangeMin, f.rangeMax, f.precision) == (1023, 1023, 52)  # IEEE double: what Python shaders compute in
    assert np.finfo(np.float64).nmant == f.precision and np.finfo(np.float64).maxexp == f.rangeMax + 1
    i = gl.getShaderPrecisionFormat(gl.VERTEX_SHADER, gl.HIGH_INT)
    assert (i.rangeMin, i.rangeMax, i.precision) == (31, 30, 0)
    assert gl.getShaderPrecisionFormat(gl.ARRAY_BUFFER, gl.HIGH_INT) is None and gl.getError() == gl.INVALID_ENUM
    assert gl.getShaderPrecisionFormat(gl.VERTEX_SHADER, gl.FLOAT) is None and gl.getError() == gl.INVALID_ENUM
