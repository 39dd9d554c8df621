"""The context's stencil calls and framebuffer objects end to end: a stencil mask drawn then tested,
WebGL 1's completeness rules and errors, draws/clears/reads into the bound object, exact RGBA8 reads."""
from __future__ import annotations

import numpy as np
import pytest

import tinygl
from gl_helpers import array_buffer, pass_program
from tinygl.core.targets import BITS_RGBA8, ColorImage


class TextureLevels:
    """A WebGLTexture as the framebuffer code sees one (image(face, level) -> a level with width, height,
    format, bits, data); the real textures provide the same interface."""

    def __init__(self, gl, width, height, target=None):
        self.context, self.deleted, self.target = gl, False, target or gl.TEXTURE_2D
        self.level = ColorImage(width, height, BITS_RGBA8)
        self.level.format = gl.RGBA

    def image(self, face, level):
        return self.level if level == 0 else None


def quad(gl, x0, y0, x1, y1, color):
    """Draw an axis-aligned NDC rectangle in one colour with the pass-through program."""
    pos = np.array([[x0, y0, 0, 1], [x1, y0, 0, 1], [x1, y1, 0, 1], [x0, y0, 0, 1], [x1, y1, 0, 1], [x0, y1, 0, 1]],
                   np.float32)
    prog = pass_program(gl)
    for name, data in (("vPosition", pos), ("vColor", np.tile(np.array(color, np.float32), (6, 1)))):
        array_buffer(gl, data)
        loc = gl.getAttribLocation(prog, name)
        gl.vertexAttribPointer(loc, 4, gl.FLOAT, False, 0, 0)
        gl.enableVertexAttribArray(loc)
    gl.drawArrays(gl.TRIANGLES, 0, 6)


def test_stencil_mask_then_equal_test_on_the_panel():
    gl = tinygl.create_context(8, 8, stencil=True)
    gl.disable(gl.DITHER)
    gl.clearStencil(0)
    gl.clear(gl.COLOR_BUFFER_BIT | gl.STENCIL_BUFFER_BIT)
    gl.enable(gl.STENCIL_TEST)
    gl.stencilFunc(gl.ALWAYS, 1, 0xFF)
    gl.stencilOp(gl.KEEP, gl.KEEP, gl.REPLACE)
    gl.colorMask(False, False, False, False)
    quad(gl, -1, -1, 0, 0, (1, 1, 1, 1))  # lower-left quarter: stencil 1
    gl.colorMask(True, True, True, True)
    gl.stencilFunc(gl.EQUAL, 1, 0xFF)
    gl.stencilOp(gl.KEEP, gl.KEEP, gl.KEEP)
    quad(gl, -1, -1, 1, 1, (1, 0, 0, 1))  # full screen, only where stencil == 1
    assert gl.getError() == gl.NO_ERROR
    panel = tinygl.framebuffer(gl)
    red = np.zeros((8, 8), bool)
    red[4:, :4] = True  # window y 0..3 = panel rows 4..7
    np.testing.assert_array_equal(panel == 0xF800, red)
    assert (panel[~red] == 0).all()
    assert (gl.default_framebuffer.stencil == red).all()


def test_stencil_state_queries_and_errors():
    gl = tinygl.create_context(4, 4, stencil=True)
    gl.stencilFuncSeparate(gl.BACK, gl.GEQUAL, 3, 0x0F)
    gl.stencilOpSeparate(gl.FRONT, gl.ZERO, gl.INCR_WRAP, gl.INVERT)
    gl.stencilMaskSeparate(gl.FRONT, 0xF0)
    assert (gl.getParameter(gl.STENCIL_BACK_FUNC), gl.getParameter(gl.STENCIL_BACK_REF),
            gl.getParameter(gl.STENCIL_BACK_VALUE_MASK)) == (gl.GEQUAL, 3, 0x0F)
    assert gl.getParameter(gl.STENCIL_FUNC) == gl.ALWAYS and gl.getParameter(gl.STENCIL_VALUE_MASK) == 0xFFFFFFFF
    assert (gl.getParameter(gl.STENCIL_FAIL), gl.getParameter(gl.STENCIL_PASS_DEPTH_FAIL),
            gl.getParameter(gl.STENCIL_PASS_DEPTH_PASS)) == (gl.ZERO, gl.INCR_WRAP, gl.INVERT)
    assert gl.getParameter(gl.STENCIL_WRITEMASK) == 0xF0 and gl.getParameter(gl.STENCIL_BACK_WRITEMASK) == 0xFFFFFFFF
    assert gl.getError() == gl.NO_ERROR
    for call in (lambda: gl.stencilFunc(gl.KEEP, 0, 0), lambda: gl.stencilOp(gl.KEEP, gl.LESS, gl.KEEP),
                 lambda: gl.stencilFuncSeparate(gl.LESS, gl.LESS, 0, 0), lambda: gl.stencilMaskSeparate(0, 1)):
        call()
        assert gl.getError() == gl.INVALID_ENUM
    # WebGL 1.0 6.11: front/back ref and masks differ -> draws are INVALID_OPERATION
    gl.enable(gl.STENCIL_TEST)
    quad(gl, -1, -1, 1, 1, (1, 1, 1, 1))
    assert gl.getError() == gl.INVALID_OPERATION and not tinygl.framebuffer(gl).any()
    assert gl.isEnabled(gl.STENCIL_TEST) and gl.getParameter(gl.STENCIL_BITS) == 8
    assert tinygl.create_context(2, 2).getParameter(tinygl.create_context(2, 2).STENCIL_BITS) == 0


def test_framebuffer_completeness_rules():
    gl = tinygl.create_context(8, 8)
    fb = gl.createFramebuffer()
    gl.bindFramebuffer(gl.FRAMEBUFFER, fb)
    assert gl.checkFramebufferStatus(gl.FRAMEBUFFER) == gl.FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT
    color, depth, stencil = (gl.createRenderbuffer() for _ in range(3))
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.RENDERBUFFER, color)
    assert gl.checkFramebufferStatus(gl.FRAMEBUFFER) == gl.FRAMEBUFFER_INCOMPLETE_ATTACHMENT  # no storage
    gl.bindRenderbuffer(gl.RENDERBUFFER, color)
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.RGB565, 4, 4)
    assert gl.checkFramebufferStatus(gl.FRAMEBUFFER) == gl.FRAMEBUFFER_COMPLETE
    gl.bindRenderbuffer(gl.RENDERBUFFER, depth)
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT16, 4, 2)
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, depth)
    assert gl.checkFramebufferStatus(gl.FRAMEBUFFER) == gl.FRAMEBUFFER_INCOMPLETE_DIMENSIONS
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT16, 4, 4)
    assert gl.checkFramebufferStatus(gl.FRAMEBUFFER) == gl.FRAMEBUFFER_COMPLETE
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.STENCIL_ATTACHMENT, gl.RENDERBUFFER, depth)
    assert gl.checkFramebufferStatus(gl.FRAMEBUFFER) == gl.FRAMEBUFFER_INCOMPLETE_ATTACHMENT  # wrong format
    gl.bindRenderbuffer(gl.RENDERBUFFER, stencil)
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.STENCIL_INDEX8, 4, 4)
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.STENCIL_ATTACHMENT, gl.RENDERBUFFER, stencil)
    assert gl.checkFramebufferStatus(gl.FRAMEBUFFER) == gl.FRAMEBUFFER_UNSUPPORTED  # DEPTH + STENCIL (WebGL 6.6)
    assert gl.getError() == gl.NO_ERROR
    # incomplete: draw, clear and readPixels are INVALID_FRAMEBUFFER_OPERATION
    gl.clear(gl.COLOR_BUFFER_BIT)
    assert gl.getError() == gl.INVALID_FRAMEBUFFER_OPERATION
    assert gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE) is None
    assert gl.getError() == gl.INVALID_FRAMEBUFFER_OPERATION
    quad(gl, -1, -1, 1, 1, (1, 1, 1, 1))
    assert gl.getError() == gl.INVALID_FRAMEBUFFER_OPERATION
    gl.deleteRenderbuffer(stencil)  # detaches it: complete again
    assert gl.checkFramebufferStatus(gl.FRAMEBUFFER) == gl.FRAMEBUFFER_COMPLETE
    assert gl.getParameter(gl.STENCIL_BITS) == 0 and gl.getParameter(gl.GREEN_BITS) == 6


def test_framebuffer_and_renderbuffer_errors():
    gl = tinygl.create_context(4, 4)
    rb = gl.createRenderbuffer()
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.RGBA4, 2, 2)
    assert gl.getError() == gl.INVALID_OPERATION  # nothing bound
    gl.bindRenderbuffer(gl.RENDERBUFFER, rb)
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.RGBA, 2, 2)
    assert gl.getError() == gl.INVALID_ENUM  # RGBA is not a renderbuffer format in WebGL 1
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.RGBA4, -1, 2)
    assert gl.getError() == gl.INVALID_VALUE
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.RGBA4, 3, 2)
    assert (gl.getRenderbufferParameter(gl.RENDERBUFFER, gl.RENDERBUFFER_WIDTH),
            gl.getRenderbufferParameter(gl.RENDERBUFFER, gl.RENDERBUFFER_ALPHA_SIZE)) == (3, 4)
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.RENDERBUFFER, rb)
    assert gl.getError() == gl.INVALID_OPERATION  # the default framebuffer has no attachment points
    gl.bindFramebuffer(gl.RENDERBUFFER, None)
    assert gl.getError() == gl.INVALID_ENUM
    assert gl.checkFramebufferStatus(gl.RENDERBUFFER) == 0 and gl.getError() == gl.INVALID_ENUM
    fb = gl.createFramebuffer()
    assert not gl.isFramebuffer(fb) and gl.isRenderbuffer(rb)
    gl.bindFramebuffer(gl.FRAMEBUFFER, fb)
    assert gl.isFramebuffer(fb) and gl.getParameter(gl.FRAMEBUFFER_BINDING) is fb
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0 + 1, gl.RENDERBUFFER, rb)
    assert gl.getError() == gl.INVALID_ENUM
    tex = TextureLevels(gl, 4, 4)
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 1)
    assert gl.getError() == gl.INVALID_VALUE  # WebGL 1: level 0 only
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_POSITIVE_X, tex, 0)
    assert gl.getError() == gl.INVALID_OPERATION  # a 2D texture on a cube face
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.RENDERBUFFER, rb)
    assert gl.getFramebufferAttachmentParameter(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0,
                                                gl.FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE) == gl.RENDERBUFFER
    assert gl.getFramebufferAttachmentParameter(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0,
                                                gl.FRAMEBUFFER_ATTACHMENT_OBJECT_NAME) is rb
    gl.deleteFramebuffer(fb)
    assert gl.getParameter(gl.FRAMEBUFFER_BINDING) is None and not gl.isFramebuffer(fb)
    assert gl.getError() == gl.NO_ERROR


def test_draw_into_rgba8_texture_reads_back_exactly_and_viewport_is_the_objects():
    gl = tinygl.create_context(16, 16)
    tex = TextureLevels(gl, 6, 4)
    fb = gl.createFramebuffer()
    gl.bindFramebuffer(gl.FRAMEBUFFER, fb)
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0)
    assert gl.checkFramebufferStatus(gl.FRAMEBUFFER) == gl.FRAMEBUFFER_COMPLETE
    gl.viewport(0, 0, 6, 4)
    # dithering stays on: 8-bit channels are stored exactly regardless
    ids = [(17, 200, 3, 255), (254, 1, 128, 77)]
    quad(gl, -1, -1, 0, 1, [c / 255 for c in ids[0]])  # left half (x 0..2)
    quad(gl, 0, -1, 1, 1, [c / 255 for c in ids[1]])  # right half (x 3..5)
    assert gl.getError() == gl.NO_ERROR
    px = gl.readPixels(0, 0, 6, 4, gl.RGBA, gl.UNSIGNED_BYTE)
    assert (px[:, :3] == ids[0]).all() and (px[:, 3:] == ids[1]).all()
    assert gl.getParameter(gl.IMPLEMENTATION_COLOR_READ_TYPE) == gl.UNSIGNED_BYTE
    gl.readPixels(0, 0, 1, 1, gl.RGB, gl.UNSIGNED_SHORT_5_6_5)
    assert gl.getError() == gl.INVALID_OPERATION  # the raw 565 read is the panel's only
    assert not tinygl.framebuffer(gl).any()  # the panel was never touched
    gl.bindFramebuffer(gl.FRAMEBUFFER, None)
    gl.clearColor(0, 0, 1, 1)
    gl.clear(gl.COLOR_BUFFER_BIT)
    assert (tinygl.framebuffer(gl) == 0x001F).all() and (tex.level.data[0, 0] == ids[0]).all()


def test_depth_renderbuffer_in_an_object_tests_depth_bottom_up():
    gl = tinygl.create_context(4, 4)
    gl.disable(gl.DITHER)
    fb = gl.createFramebuffer()
    gl.bindFramebuffer(gl.FRAMEBUFFER, fb)
    color, depth = gl.createRenderbuffer(), gl.createRenderbuffer()
    for rb, fmt, point in ((color, gl.RGB5_A1, gl.COLOR_ATTACHMENT0), (depth, gl.DEPTH_COMPONENT16, gl.DEPTH_ATTACHMENT)):
        gl.bindRenderbuffer(gl.RENDERBUFFER, rb)
        gl.renderbufferStorage(gl.RENDERBUFFER, fmt, 4, 4)
        gl.framebufferRenderbuffer(gl.FRAMEBUFFER, point, gl.RENDERBUFFER, rb)
    gl.viewport(0, 0, 4, 4)
    gl.enable(gl.DEPTH_TEST)
    gl.clearDepth(1.0)
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
    assert (depth.depth == 0xFFFF).all()
    quad(gl, -1, -1, 1, 0, (1, 0, 0, 1))  # bottom half (window y 0..1) = rows 0..1 of the image
    px = gl.readPixels(0, 0, 4, 4, gl.RGBA, gl.UNSIGNED_BYTE)
    assert (px[:2] == [255, 0, 0, 255]).all() and (px[2:] == 0).all()
    assert (depth.depth[:2] == 32768).all() and (depth.depth[2:] == 0xFFFF).all()
    assert gl.getParameter(gl.DEPTH_BITS) == 16 and gl.getParameter(gl.ALPHA_BITS) == 1


def test_query_and_attach_errors():
    gl = tinygl.create_context(4, 4)
    fb, rb = gl.createFramebuffer(), gl.createRenderbuffer()
    gl.bindFramebuffer(gl.FRAMEBUFFER, fb)
    gl.bindRenderbuffer(gl.RENDERBUFFER, rb)
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_STENCIL, 4, 4)
    assert gl.getRenderbufferParameter(gl.RENDERBUFFER, gl.RENDERBUFFER_STENCIL_SIZE) == 8
    assert gl.getRenderbufferParameter(gl.RENDERBUFFER, gl.RENDERBUFFER_DEPTH_SIZE) == 16
    assert gl.getRenderbufferParameter(gl.RENDERBUFFER, gl.VIEWPORT) is None and gl.getError() == gl.INVALID_ENUM
    assert gl.getRenderbufferParameter(gl.FRAMEBUFFER, gl.RENDERBUFFER_WIDTH) is None
    assert gl.getError() == gl.INVALID_ENUM
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_STENCIL_ATTACHMENT, gl.TEXTURE_2D, rb)
    assert gl.getError() == gl.INVALID_ENUM  # renderbuffertarget must be RENDERBUFFER
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_STENCIL_ATTACHMENT, gl.RENDERBUFFER, rb)
    assert gl.getFramebufferAttachmentParameter(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0,
                                                gl.FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE) == gl.NONE
    assert gl.getFramebufferAttachmentParameter(gl.FRAMEBUFFER, gl.DEPTH_STENCIL_ATTACHMENT,
                                                gl.FRAMEBUFFER_ATTACHMENT_TEXTURE_LEVEL) is None
    assert gl.getError() == gl.INVALID_ENUM  # a texture-only pname on a renderbuffer attachment
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.RENDERBUFFER, None, 0)
    assert gl.getError() == gl.INVALID_ENUM  # textarget
    assert gl.checkFramebufferStatus(gl.FRAMEBUFFER) == gl.FRAMEBUFFER_COMPLETE  # depth-stencil only is complete
    with pytest.raises(TypeError):
        gl.bindFramebuffer(gl.FRAMEBUFFER, rb)
    other = tinygl.create_context(2, 2)
    gl.bindRenderbuffer(gl.RENDERBUFFER, other.createRenderbuffer())
    assert gl.getError() == gl.INVALID_OPERATION  # another context's object
    gl.clear(gl.STENCIL_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
    assert gl.getError() == gl.NO_ERROR and (rb.depth == 0xFFFF).all()
