"""Texture objects through the context: binding, every format/type upload, pixel store modes, sub-images, copies,
mipmap generation, completeness and WebGL's errors (expected values worked out by hand from the formats)."""
from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import tinygl
from tinygl.gl import enums as E
from tinygl.pipeline import sampler as S


@pytest.fixture
def gl():
    return tinygl.create_context(16, 16)


def _bound(gl, target=E.TEXTURE_2D):
    tex = gl.createTexture()
    gl.bindTexture(target, tex)
    return tex


def test_objects_units_and_bindings(gl):
    tex = gl.createTexture()
    assert not gl.isTexture(tex)  # never bound
    gl.activeTexture(gl.TEXTURE3)
    gl.bindTexture(gl.TEXTURE_2D, tex)
    assert gl.isTexture(tex) and gl.getParameter(gl.TEXTURE_BINDING_2D) is tex
    assert gl.getParameter(gl.ACTIVE_TEXTURE) == gl.TEXTURE3
    gl.activeTexture(gl.TEXTURE0)
    assert gl.getParameter(gl.TEXTURE_BINDING_2D) is None
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, tex)  # a texture keeps its first target
    assert gl.getError() == gl.INVALID_OPERATION
    gl.activeTexture(gl.TEXTURE0 + gl.getParameter(gl.MAX_COMBINED_TEXTURE_IMAGE_UNITS))
    assert gl.getError() == gl.INVALID_ENUM
    gl.activeTexture(gl.TEXTURE0 + gl.getParameter(gl.MAX_COMBINED_TEXTURE_IMAGE_UNITS) - 1)
    assert gl.getError() == gl.NO_ERROR
    gl.deleteTexture(tex)
    assert not gl.isTexture(tex)
    gl.activeTexture(gl.TEXTURE3)
    assert gl.getParameter(gl.TEXTURE_BINDING_2D) is None
    gl.bindTexture(gl.TEXTURE_2D, tex)
    assert gl.getError() == gl.INVALID_OPERATION
    gl.bindTexture(gl.TEXTURE_3D if hasattr(gl, "TEXTURE_3D") else 0x806F, None)
    assert gl.getError() == gl.INVALID_ENUM


@pytest.mark.parametrize("fmt, gl_type, data, expected", [
    (E.RGBA, E.UNSIGNED_BYTE, np.array([1, 2, 3, 4], np.uint8), (1, 2, 3, 4)),
    (E.RGB, E.UNSIGNED_BYTE, np.array([1, 2, 3], np.uint8), (1, 2, 3, 255)),
    (E.LUMINANCE, E.UNSIGNED_BYTE, np.array([7], np.uint8), (7, 7, 7, 255)),
    (E.LUMINANCE_ALPHA, E.UNSIGNED_BYTE, np.array([7, 9], np.uint8), (7, 7, 7, 9)),
    (E.ALPHA, E.UNSIGNED_BYTE, np.array([9], np.uint8), (0, 0, 0, 9)),
    # 5-6-5: r = 0b10000 -> 0b10000100 (bit replication), g = 0b000001 -> 0b00000100, b = 31 -> 255
    (E.RGB, E.UNSIGNED_SHORT_5_6_5, np.array([(16 << 11) | (1 << 5) | 31], np.uint16), (0x84, 0x04, 255, 255)),
    (E.RGBA, E.UNSIGNED_SHORT_4_4_4_4, np.array([0x1234], np.uint16), (0x11, 0x22, 0x33, 0x44)),
    # 5-5-5-1: r = 0, g = 31, b = 0, a = 1
    (E.RGBA, E.UNSIGNED_SHORT_5_5_5_1, np.array([0x07C1], np.uint16), (0, 255, 0, 255)),
    (E.RGBA, E.UNSIGNED_SHORT_5_5_5_1, np.array([0x07C0], np.uint16), (0, 255, 0, 0)),
])
def test_every_format_and_type(gl, fmt, gl_type, data, expected):
    tex = _bound(gl)
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1)
    gl.texImage2D(gl.TEXTURE_2D, 0, fmt, 1, 1, 0, fmt, gl_type, data)
    assert gl.getError() == gl.NO_ERROR
    image = tex.image(0, 0)
    assert tuple(image.data[0, 0]) == expected
    gl.texImage2D(gl.TEXTURE_2D, 0, fmt, 1, 1, 0, fmt, gl_type, data.tobytes())  # bytes work the same
    assert tuple(tex.image(0, 0).data[0, 0]) == expected


def test_unpack_alignment_and_data_size(gl):
    tex = _bound(gl)
    rows = np.array([[1, 2, 3, 4, 5, 6, 7, 8, 9, 0, 0, 0], [11, 12, 13, 14, 15, 16, 17, 18, 19, 0, 0, 0]], np.uint8)
    data = rows.reshape(-1)[:21]  # 3 RGB texels a row, rows padded to 4 bytes; the last row needs no padding
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB, 3, 2, 0, gl.RGB, gl.UNSIGNED_BYTE, data)
    assert gl.getError() == gl.NO_ERROR
    assert tex.image(0, 0).data[1, 2, :3].tolist() == [17, 18, 19]
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB, 3, 2, 0, gl.RGB, gl.UNSIGNED_BYTE, data[:20])
    assert gl.getError() == gl.INVALID_OPERATION  # too little data: never read past its end
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB, 3, 2, 0, gl.RGB, gl.UNSIGNED_BYTE, np.arange(18, dtype=np.uint8))
    assert tex.image(0, 0).data[1, 0, :3].tolist() == [9, 10, 11]
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB, 3, 2, 0, gl.RGB, gl.UNSIGNED_BYTE, np.arange(18, dtype=np.uint16))
    assert gl.getError() == gl.INVALID_OPERATION  # a Uint16Array for UNSIGNED_BYTE


@pytest.mark.parametrize("args, error", [
    ((E.TEXTURE_2D, 0, E.RGBA, 2, 2, 0, E.RGB, E.UNSIGNED_BYTE, None), E.INVALID_OPERATION),  # internal != format
    ((E.TEXTURE_2D, 0, E.RGBA, 2, 2, 0, E.RGBA, E.UNSIGNED_SHORT_5_6_5, None), E.INVALID_OPERATION),
    ((E.TEXTURE_2D, 0, E.RGB, 2, 2, 0, E.RGB, E.UNSIGNED_SHORT_4_4_4_4, None), E.INVALID_OPERATION),
    ((E.TEXTURE_2D, 0, E.RGBA, 2, 2, 0, E.RGBA, E.FLOAT, None), E.INVALID_ENUM),  # no OES_texture_float
    ((E.TEXTURE_2D, 0, E.RGBA, 2, 2, 1, E.RGBA, E.UNSIGNED_BYTE, None), E.INVALID_VALUE),  # border
    ((E.TEXTURE_2D, -1, E.RGBA, 2, 2, 0, E.RGBA, E.UNSIGNED_BYTE, None), E.INVALID_VALUE),
    ((E.TEXTURE_2D, 1, E.RGBA, 3, 2, 0, E.RGBA, E.UNSIGNED_BYTE, None), E.INVALID_VALUE),  # NPOT mip level
    ((E.TEXTURE_2D, 0, E.RGBA, 1025, 1, 0, E.RGBA, E.UNSIGNED_BYTE, None), E.INVALID_VALUE),
    ((E.TEXTURE_2D, 3, E.RGBA, 256, 1, 0, E.RGBA, E.UNSIGNED_BYTE, None), E.INVALID_VALUE),  # > MAX >> level
    ((E.TEXTURE_2D, 0, E.RGBA, -1, 2, 0, E.RGBA, E.UNSIGNED_BYTE, None), E.INVALID_VALUE),
    ((E.TEXTURE_CUBE_MAP, 0, E.RGBA, 2, 2, 0, E.RGBA, E.UNSIGNED_BYTE, None), E.INVALID_ENUM),  # not a face
])
def test_tex_image_errors(gl, args, error):
    tex = _bound(gl)
    gl.texImage2D(*args)
    assert gl.getError() == error
    assert tex.image(0, 0) is None


def test_cube_faces_must_be_square(gl):
    tex = _bound(gl, E.TEXTURE_CUBE_MAP)
    gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_Y, 0, gl.RGB, 4, 2, 0, gl.RGB, gl.UNSIGNED_BYTE, None)
    assert gl.getError() == gl.INVALID_VALUE
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB, 4, 4, 0, gl.RGB, gl.UNSIGNED_BYTE, None)
    assert gl.getError() == gl.INVALID_OPERATION  # nothing bound to TEXTURE_2D
    gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_Y, 0, gl.RGB, 4, 4, 0, gl.RGB, gl.UNSIGNED_BYTE, None)
    assert gl.getError() == gl.NO_ERROR and tex.image(2, 0).width == 4


def test_flip_y_and_premultiply(gl):
    tex = _bound(gl)
    data = np.array([[[10, 20, 30, 255]], [[200, 100, 50, 128]]], np.uint8)  # 1 wide, 2 high
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, True)
    gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, True)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, 1, 2, 0, gl.RGBA, gl.UNSIGNED_BYTE, data)
    stored = tex.image(0, 0).data
    # flipped: the second row first; premultiplied: round(c * 128 / 255)
    assert stored[0, 0].tolist() == [100, 50, 25, 128]
    assert stored[1, 0].tolist() == [10, 20, 30, 255]


def test_image_sources(gl):
    tex = _bound(gl)
    pil = Image.new("RGB", (2, 2), (0, 0, 255))
    pil.putpixel((0, 0), (255, 0, 0))  # top left of the image
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, gl.RGBA, gl.UNSIGNED_BYTE, pil)
    assert gl.getError() == gl.NO_ERROR
    data = tex.image(0, 0).data
    assert data[0, 0].tolist() == [255, 0, 0, 255]  # the image's top row is t = 0, as in WebGL without FLIP_Y
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB, gl.RGB, gl.UNSIGNED_SHORT_5_6_5, np.full((1, 3, 3), 100, np.uint8))
    # 100 in 5 bits: round(100 * 31 / 255) = 12 -> 0b01100011 = 99; in 6 bits: round(100 * 63 / 255) = 25 -> 101
    assert tex.image(0, 0).data[0, 2].tolist() == [99, 101, 99, 255]
    other = tinygl.create_context(4, 2)
    other.clearColor(0.0, 1.0, 0.0, 1.0)
    other.clear(other.COLOR_BUFFER_BIT)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB, gl.RGB, gl.UNSIGNED_BYTE, other)  # a canvas
    assert tex.image(0, 0).data.shape == (2, 4, 4) and tex.image(0, 0).data[1, 3].tolist() == [0, 255, 0, 255]
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB, gl.RGB, gl.UNSIGNED_BYTE, tinygl.framebuffer(other))
    assert tex.image(0, 0).data[0, 0].tolist() == [0, 255, 0, 255]
    with pytest.raises(TypeError):
        gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB, gl.RGB, gl.UNSIGNED_BYTE, [1, 2, 3])


def test_sub_image(gl):
    tex = _bound(gl)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.LUMINANCE, 4, 4, 0, gl.LUMINANCE, gl.UNSIGNED_BYTE, None)
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1)
    gl.texSubImage2D(gl.TEXTURE_2D, 0, 1, 2, 3, 1, gl.LUMINANCE, gl.UNSIGNED_BYTE, np.array([5, 6, 7], np.uint8))
    assert gl.getError() == gl.NO_ERROR
    assert tex.image(0, 0).data[2, :, 0].tolist() == [0, 5, 6, 7]
    gl.texSubImage2D(gl.TEXTURE_2D, 0, 2, 2, 3, 1, gl.LUMINANCE, gl.UNSIGNED_BYTE, np.array([5, 6, 7], np.uint8))
    assert gl.getError() == gl.INVALID_VALUE
    gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, 1, 1, gl.ALPHA, gl.UNSIGNED_BYTE, np.array([5], np.uint8))
    assert gl.getError() == gl.INVALID_OPERATION  # not the image's format
    gl.texSubImage2D(gl.TEXTURE_2D, 1, 0, 0, 1, 1, gl.LUMINANCE, gl.UNSIGNED_BYTE, np.array([5], np.uint8))
    assert gl.getError() == gl.INVALID_OPERATION  # no level 1


def test_copies_from_the_framebuffer(gl):
    tex = _bound(gl)
    gl.clearColor(1.0, 0.0, 0.0, 1.0)
    gl.clear(gl.COLOR_BUFFER_BIT)
    gl.copyTexImage2D(gl.TEXTURE_2D, 0, gl.RGB, 14, 0, 4, 2, 0)
    assert gl.getError() == gl.NO_ERROR
    data = tex.image(0, 0).data
    assert data[0, 0].tolist() == [255, 0, 0, 255] and data[0, 3].tolist() == [0, 0, 0, 255]  # beyond the edge: 0 (RGB: alpha 1)
    gl.copyTexImage2D(gl.TEXTURE_2D, 0, gl.RGBA, 0, 0, 4, 2, 0)
    assert gl.getError() == gl.INVALID_OPERATION  # the RGB565 panel has no alpha
    gl.clearColor(0.0, 0.0, 1.0, 1.0)
    gl.clear(gl.COLOR_BUFFER_BIT)
    gl.copyTexSubImage2D(gl.TEXTURE_2D, 0, 1, 1, 0, 0, 1, 1)
    assert tex.image(0, 0).data[1, 1].tolist() == [0, 0, 255, 255]
    assert tex.image(0, 0).data[1, 0].tolist() == [255, 0, 0, 255]


def test_generate_mipmap_box_filters(gl):
    tex = _bound(gl)
    lum = np.array([[0, 10, 100, 100], [20, 30, 100, 100], [0, 0, 255, 255], [0, 1, 255, 254]], np.uint8)
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.LUMINANCE, 4, 4, 0, gl.LUMINANCE, gl.UNSIGNED_BYTE, lum)
    gl.generateMipmap(gl.TEXTURE_2D)
    assert gl.getError() == gl.NO_ERROR
    # level 1: rounded means (0+10+20+30)/4 = 15, 100, (0+0+0+1)/4 = 0.25 -> 0, (255+255+255+254)/4 = 254.75 -> 255
    assert tex.image(0, 1).data[..., 0].tolist() == [[15, 100], [0, 255]]
    assert tex.image(0, 2).data[..., 0].tolist() == [[93]]  # (15 + 100 + 0 + 255) / 4 = 92.5 -> 93
    npot = _bound(gl)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB, 3, 4, 0, gl.RGB, gl.UNSIGNED_BYTE, None)
    gl.generateMipmap(gl.TEXTURE_2D)
    assert gl.getError() == gl.INVALID_OPERATION and npot.image(0, 1) is None


def test_parameters(gl):
    _bound(gl)
    assert [gl.getTexParameter(gl.TEXTURE_2D, p) for p in (gl.TEXTURE_MIN_FILTER, gl.TEXTURE_MAG_FILTER,
                                                           gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T)] == \
        [gl.NEAREST_MIPMAP_LINEAR, gl.LINEAR, gl.REPEAT, gl.REPEAT]
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.MIRRORED_REPEAT)
    gl.texParameterf(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, float(gl.LINEAR))
    assert gl.getTexParameter(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S) == gl.MIRRORED_REPEAT
    assert gl.getTexParameter(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER) == gl.LINEAR
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR_MIPMAP_LINEAR)
    assert gl.getError() == gl.INVALID_ENUM
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.NEAREST)
    assert gl.getError() == gl.INVALID_ENUM
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_WRAP_T, gl.REPEAT)
    assert gl.getError() == gl.INVALID_OPERATION  # nothing bound there
    assert gl.getTexParameter(gl.TEXTURE_2D, gl.TEXTURE_2D) is None and gl.getError() == gl.INVALID_ENUM


def _kind(tex):
    return int(tex.packed()[2][S.P_KIND])


def test_completeness(gl):
    tex = _bound(gl)
    assert _kind(tex) == S.KIND_INCOMPLETE  # no image
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, 4, 4, 0, gl.RGBA, gl.UNSIGNED_BYTE, None)
    assert _kind(tex) == S.KIND_INCOMPLETE  # the default min filter wants mipmaps
    gl.generateMipmap(gl.TEXTURE_2D)
    assert _kind(tex) == S.KIND_2D
    gl.texImage2D(gl.TEXTURE_2D, 1, gl.RGB, 2, 2, 0, gl.RGB, gl.UNSIGNED_BYTE, None)
    assert _kind(tex) == S.KIND_INCOMPLETE  # a level of another format
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR)
    assert _kind(tex) == S.KIND_2D  # level 0 alone is enough
    npot = _bound(gl)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, 3, 4, 0, gl.RGBA, gl.UNSIGNED_BYTE, None)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR)
    assert _kind(npot) == S.KIND_INCOMPLETE  # WebGL 1: NPOT needs CLAMP_TO_EDGE
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE)
    assert _kind(npot) == S.KIND_2D
    cube = _bound(gl, E.TEXTURE_CUBE_MAP)
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, gl.NEAREST)
    for face in range(5):
        gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + face, 0, gl.RGB, 2, 2, 0, gl.RGB, gl.UNSIGNED_BYTE, None)
    assert _kind(cube) == S.KIND_INCOMPLETE  # five faces
    gl.texImage2D(gl.TEXTURE_CUBE_MAP_NEGATIVE_Z, 0, gl.RGB, 4, 4, 0, gl.RGB, gl.UNSIGNED_BYTE, None)
    assert _kind(cube) == S.KIND_INCOMPLETE  # six, not the same size
    gl.texImage2D(gl.TEXTURE_CUBE_MAP_NEGATIVE_Z, 0, gl.RGB, 2, 2, 0, gl.RGB, gl.UNSIGNED_BYTE, None)
    assert _kind(cube) == S.KIND_CUBE


def test_sub_image_after_packing_reaches_the_sampler(gl):
    tex = _bound(gl)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.LUMINANCE, 2, 1, 0, gl.LUMINANCE, gl.UNSIGNED_BYTE, None)
    texels, levels, params = tex.packed()
    gl.texSubImage2D(gl.TEXTURE_2D, 0, 1, 0, 1, 1, gl.LUMINANCE, gl.UNSIGNED_BYTE, np.array([200], np.uint8))
    texels2, levels2, params2 = tex.packed()
    assert texels2 is texels  # no repack
    assert round(S.sample_2d(texels2, levels2, params2, 0.75, 0.5, 0.0)[0] * 255) == 200


def _textured_quad_program(gl):
    from tinygl import create_program, fragment_shader, vertex_shader
    from tinygl.shaders.glsl import texture2D

    @vertex_shader(attributes={"vPosition": "vec2"}, varyings={"fTex": "vec2"})
    def vs(a, u):
        p = a["vPosition"]
        return np.column_stack([p, np.zeros(len(p)), np.ones(len(p))]), {"fTex": (p + 1.0) / 2.0}

    @fragment_shader(varyings={"fTex": "vec2"}, uniforms={"tex": "sampler2D"})
    def fs(v, u, b):
        return texture2D(u["tex"], v["fTex"])

    program = create_program(gl, vs, fs)
    gl.useProgram(program)
    gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer())
    gl.bufferData(gl.ARRAY_BUFFER, np.array([-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1], np.float32), gl.STATIC_DRAW)
    gl.vertexAttribPointer(0, 2, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(0)
    return program


def test_render_to_texture_then_sample_it(gl):
    program = _textured_quad_program(gl)
    target = _bound(gl)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, 8, 8, 0, gl.RGBA, gl.UNSIGNED_BYTE, None)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST)
    fbo = gl.createFramebuffer()
    gl.bindFramebuffer(gl.FRAMEBUFFER, fbo)
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, target, 0)
    assert gl.checkFramebufferStatus(gl.FRAMEBUFFER) == gl.FRAMEBUFFER_COMPLETE
    gl.viewport(0, 0, 8, 8)
    gl.clearColor(0.2, 0.4, 0.6, 0.8)
    gl.clear(gl.COLOR_BUFFER_BIT)
    gl.uniform1i(gl.getUniformLocation(program, "tex"), 0)
    gl.drawArrays(gl.TRIANGLES, 0, 6)
    assert gl.getError() == gl.INVALID_OPERATION  # sampling the texture being drawn into: a feedback loop
    copy = _bound(gl)
    gl.copyTexImage2D(gl.TEXTURE_2D, 0, gl.RGBA, 0, 0, 8, 8, 0)  # the FBO has alpha: RGBA is allowed
    assert gl.getError() == gl.NO_ERROR
    assert copy.image(0, 0).data[3, 3].tolist() == [51, 102, 153, 204]
    gl.bindFramebuffer(gl.FRAMEBUFFER, None)
    gl.viewport(0, 0, 16, 16)
    gl.bindTexture(gl.TEXTURE_2D, target)
    gl.drawArrays(gl.TRIANGLES, 0, 6)
    assert gl.getError() == gl.NO_ERROR
    rgba = gl.readPixels(0, 0, 16, 16, gl.RGBA, gl.UNSIGNED_BYTE)
    # (51, 102, 153) through RGB565 (dither on): within one 5/6-bit step of the texel everywhere
    assert (np.abs(rgba[..., :3].astype(int) - [51, 102, 153]) <= 8).all()
    # rendering into it again is seen by the next sampling (the attached level is the sampled storage)
    gl.bindFramebuffer(gl.FRAMEBUFFER, fbo)
    gl.clearColor(1.0, 0.0, 0.0, 1.0)
    gl.clear(gl.COLOR_BUFFER_BIT)
    gl.bindFramebuffer(gl.FRAMEBUFFER, None)
    gl.drawArrays(gl.TRIANGLES, 0, 6)
    assert (gl.readPixels(0, 0, 16, 16, gl.RGBA, gl.UNSIGNED_BYTE)[..., :3] == [255, 0, 0]).all()


def test_sampler_type_and_unit_rules(gl):
    from tinygl import create_program, fragment_shader, vertex_shader
    from tinygl.shaders.glsl import texture2D, textureCube

    @vertex_shader(attributes={"vPosition": "vec2"})
    def vs(a, u):
        p = a["vPosition"]
        return np.column_stack([p, np.zeros(len(p)), np.ones(len(p))])

    @fragment_shader(uniforms={"flat": "sampler2D", "sky": "samplerCube"})
    def fs(v, u, b):
        m = len(b.FrontFacing)
        return texture2D(u["flat"], np.zeros((m, 2))) + textureCube(u["sky"], np.ones((m, 3)))

    program = create_program(gl, vs, fs)
    gl.useProgram(program)
    gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer())
    gl.bufferData(gl.ARRAY_BUFFER, np.array([-1, -1, 1, -1, 1, 1], np.float32), gl.STATIC_DRAW)
    gl.vertexAttribPointer(0, 2, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(0)
    gl.drawArrays(gl.TRIANGLES, 0, 3)  # both samplers on unit 0, of different types
    assert gl.getError() == gl.INVALID_OPERATION
    gl.uniform1i(gl.getUniformLocation(program, "sky"), 1)
    gl.drawArrays(gl.TRIANGLES, 0, 3)  # nothing bound: incomplete textures sample (0, 0, 0, 1) twice
    assert gl.getError() == gl.NO_ERROR
    assert (gl.readPixels(8, 4, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE)[0, 0] == [0, 0, 0, 255]).all()
    gl.uniform1i(gl.getUniformLocation(program, "sky"), 8)
    assert gl.getError() == gl.INVALID_VALUE  # no unit 8


TEXTURED_FRAME = """
import tinygl
from tinygl.app import frames, load_example
gl = tinygl.create_context(40, 40)
for n, fb in enumerate(frames(load_example("texture_cube4"), gl, 3)):
    pass
print(hex(tinygl.frame_crc32(fb)), int((fb != 0xFFFF).sum()))
"""


def test_textured_frames_are_the_same_bits_with_numba_jit_disabled():
    """Multitextured, mipmapped, two units: the sampler run by CPython gives the compiled sampler's frame (the
    compiled one drawn here, the CPython one in a subprocess)."""
    import contextlib
    import io
    import os
    import subprocess
    import sys

    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    res = subprocess.run([sys.executable, "-c", TEXTURED_FRAME], env=env, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    here = io.StringIO()
    with contextlib.redirect_stdout(here):
        exec(TEXTURED_FRAME, {})
    assert res.stdout.split() == here.getvalue().split()
    assert int(here.getvalue().split()[1]) > 300  # the cube covers part of the panel


def test_vertex_shader_texture_fetch_through_a_draw(gl):
    """texture2DLod in a vertex shader (MAX_VERTEX_TEXTURE_IMAGE_UNITS > 0): a 1x1 texture's red moves the
    triangle right by red * 1.0 in NDC, so the drawn pixels show where it landed."""
    from tinygl import create_program, fragment_shader, vertex_shader
    from tinygl.shaders.glsl import texture2DLod

    @vertex_shader(attributes={"vPosition": "vec2"}, uniforms={"shift": "sampler2D"})
    def vs(a, u):
        p = a["vPosition"]
        dx = texture2DLod(u["shift"], np.zeros((len(p), 2)), 0.0)[:, 0]
        return np.column_stack([p[:, 0] + dx, p[:, 1], np.zeros(len(p)), np.ones(len(p))])

    @fragment_shader
    def fs(v, u, b):
        return np.array([1.0, 1.0, 1.0, 1.0])

    assert gl.getParameter(gl.MAX_VERTEX_TEXTURE_IMAGE_UNITS) > 0
    program = create_program(gl, vs, fs)
    gl.useProgram(program)
    gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer())
    gl.bufferData(gl.ARRAY_BUFFER, np.array([-1, -1, 0, -1, -1, 1], np.float32), gl.STATIC_DRAW)
    gl.vertexAttribPointer(0, 2, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(0)
    _bound(gl)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, 1, 1, 0, gl.RGBA, gl.UNSIGNED_BYTE, np.array([255, 0, 0, 255], np.uint8))
    gl.drawArrays(gl.TRIANGLES, 0, 3)
    assert gl.getError() == gl.NO_ERROR
    lit = tinygl.framebuffer(gl) != 0
    assert lit.any() and not lit[:, :8].any()  # shifted by 1.0 NDC = 8 pixels: the left half stays dark
