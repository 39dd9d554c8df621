"""The context's framebuffer objects and renderbuffers (WebGL 1.0 sections 5.14.6-5.14.7, ES 2.0 section 4.4).

A renderbuffer's storage is a tinygl.core.targets.ColorImage (RGBA4, RGB565, RGB5_A1) or a depth16 /
stencil8 plane (DEPTH_COMPONENT16, STENCIL_INDEX8, DEPTH_STENCIL: both). A framebuffer object names its
attachments; each draw, clear and readPixels asks ``_bound_target`` for the RenderTarget they make
(checked complete with WebGL 1's rules, else INVALID_FRAMEBUFFER_OPERATION). A texture attachment is read
through ``texture.image(face, level)`` (an object with width, height, format, bits and data) afresh at each
use, so a later texImage2D is seen.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tinygl.core import enums as E
from tinygl.core.targets import BITS_RGB5_A1, BITS_RGB565, BITS_RGBA4, ColorImage, Framebuffer, RenderTarget
from tinygl.gl.arguments import as_glint
from tinygl.gl.errors import ErrorState
from tinygl.gl.limits import MAX_VIEWPORT

# Renderbuffer internal formats: colour bits, depth bits, stencil bits.
RENDERBUFFER_FORMATS = {E.RGBA4: (BITS_RGBA4, 0, 0), E.RGB565: (BITS_RGB565, 0, 0), E.RGB5_A1: (BITS_RGB5_A1, 0, 0),
                        E.DEPTH_COMPONENT16: (None, 16, 0), E.STENCIL_INDEX8: (None, 0, 8),
                        E.DEPTH_STENCIL: (None, 16, 8)}
ATTACHMENTS = (E.COLOR_ATTACHMENT0, E.DEPTH_ATTACHMENT, E.STENCIL_ATTACHMENT, E.DEPTH_STENCIL_ATTACHMENT)
# The renderbuffer format each attachment point accepts (WebGL 1.0 section 6.6); colour takes colour formats.
_ATTACHMENT_FORMAT = {E.DEPTH_ATTACHMENT: E.DEPTH_COMPONENT16, E.STENCIL_ATTACHMENT: E.STENCIL_INDEX8,
                      E.DEPTH_STENCIL_ATTACHMENT: E.DEPTH_STENCIL}
CUBE_FACES = tuple(range(E.TEXTURE_CUBE_MAP_POSITIVE_X, E.TEXTURE_CUBE_MAP_POSITIVE_X + 6))
MAX_RENDERBUFFER = MAX_VIEWPORT
# WebGL 1.0 section 6.6: these attachment pairs together are FRAMEBUFFER_UNSUPPORTED.
_EXCLUSIVE = ((E.DEPTH_ATTACHMENT, E.DEPTH_STENCIL_ATTACHMENT), (E.STENCIL_ATTACHMENT, E.DEPTH_STENCIL_ATTACHMENT),
              (E.DEPTH_ATTACHMENT, E.STENCIL_ATTACHMENT))


class Renderbuffer:
    """WebGLRenderbuffer: an internal format, a size and the planes that store it (none before storage)."""

    def __init__(self, context: Any) -> None:
        self.context = context
        self.deleted = False
        self.bound_once = False
        self.internal_format = E.RGBA4
        self.width = self.height = 0
        self.color: ColorImage | None = None
        self.depth: np.ndarray | None = None
        self.stencil: np.ndarray | None = None

    def __repr__(self) -> str:
        return f"<WebGLRenderbuffer {self.width}x{self.height}{' deleted' if self.deleted else ''}>"


@dataclass(frozen=True)
class Attachment:
    """One attachment point's image: a renderbuffer, or a texture's level of a face (TEXTURE_2D or a cube face)."""

    renderbuffer: Renderbuffer | None = None
    texture: Any = None
    textarget: int = E.TEXTURE_2D
    level: int = 0

    def size(self) -> tuple[int, int] | None:
        """The attached image's (width, height), None when it has no image."""
        if self.renderbuffer is not None:
            rb = self.renderbuffer
            return (rb.width, rb.height) if rb.width and rb.height else None
        image = self.texture_image()
        return None if image is None or not (image.width and image.height) else (image.width, image.height)

    def texture_image(self) -> Any:
        """The texture level attached (texture.image(face, level)), or None."""
        face = 0 if self.textarget == E.TEXTURE_2D else self.textarget - E.TEXTURE_CUBE_MAP_POSITIVE_X
        return self.texture.image(face, self.level)


class FramebufferObject:
    """WebGLFramebuffer: attachment point -> Attachment."""

    def __init__(self, context: Any) -> None:
        self.context = context
        self.deleted = False
        self.bound_once = False
        self.attachments: dict[int, Attachment] = {}

    def __repr__(self) -> str:
        return f"<WebGLFramebuffer {sorted(self.attachments)}{' deleted' if self.deleted else ''}>"


def _attachment_complete(point: int, att: Attachment) -> bool:
    """ES 2.0 section 4.4.5 / WebGL 1.0 section 6.6: a non-empty image of a format the point can render into."""
    if att.size() is None:
        return False
    if att.renderbuffer is not None:
        fmt = att.renderbuffer.internal_format
        return (RENDERBUFFER_FORMATS[fmt][0] is not None) if point == E.COLOR_ATTACHMENT0 \
            else fmt == _ATTACHMENT_FORMAT[point]
    image = att.texture_image()
    return point == E.COLOR_ATTACHMENT0 and getattr(image, "format", E.RGBA) in (E.RGB, E.RGBA)


def framebuffer_status(fbo: FramebufferObject) -> int:
    """checkFramebufferStatus of a framebuffer object, with WebGL 1's rules."""
    atts = fbo.attachments
    if not atts:
        return E.FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT
    if not all(_attachment_complete(point, att) for point, att in atts.items()):
        return E.FRAMEBUFFER_INCOMPLETE_ATTACHMENT
    if len({att.size() for att in atts.values()}) > 1:
        return E.FRAMEBUFFER_INCOMPLETE_DIMENSIONS
    if any(a in atts and b in atts for a, b in _EXCLUSIVE):
        return E.FRAMEBUFFER_UNSUPPORTED
    return E.FRAMEBUFFER_COMPLETE


def fbo_target(fbo: FramebufferObject) -> RenderTarget:
    """The RenderTarget a complete framebuffer object's attachments make (rows bottom-up, as GL stores images)."""
    atts = fbo.attachments
    width, height = next(iter(atts.values())).size()
    color = depth = stencil = None
    att = atts.get(E.COLOR_ATTACHMENT0)
    if att is not None:
        color = att.renderbuffer.color if att.renderbuffer is not None else att.texture_image()
    for point in (E.DEPTH_ATTACHMENT, E.DEPTH_STENCIL_ATTACHMENT):
        if point in atts:
            depth = atts[point].renderbuffer.depth
    for point in (E.STENCIL_ATTACHMENT, E.DEPTH_STENCIL_ATTACHMENT):
        if point in atts:
            stencil = atts[point].renderbuffer.stencil
    return RenderTarget(width, height, color8=color, depth=depth, stencil=stencil)


class FramebufferObjects(ErrorState):
    """create/bind/delete/is Framebuffer and Renderbuffer, renderbufferStorage, framebufferRenderbuffer,
    framebufferTexture2D, checkFramebufferStatus, getFramebufferAttachmentParameter, getRenderbufferParameter."""

    default_framebuffer: Framebuffer
    _framebuffer: FramebufferObject | None
    _renderbuffer: Renderbuffer | None

    def _init_framebuffers(self) -> None:
        """The default framebuffer bound; no renderbuffer."""
        self._framebuffer = None
        self._renderbuffer = None

    def _bound_target(self) -> RenderTarget | None:
        """The RenderTarget draws, clears and reads use: the default framebuffer, or the bound framebuffer
        object's attachments; an incomplete one records INVALID_FRAMEBUFFER_OPERATION (None)."""
        fbo = self._framebuffer
        if fbo is None:
            return self.default_framebuffer
        if framebuffer_status(fbo) != E.FRAMEBUFFER_COMPLETE:
            self._record(E.INVALID_FRAMEBUFFER_OPERATION)
            return None
        return fbo_target(fbo)

    def _peek_target(self) -> RenderTarget | None:
        """The bound RenderTarget for queries: None for an incomplete object, nothing recorded."""
        fbo = self._framebuffer
        if fbo is None:
            return self.default_framebuffer
        return fbo_target(fbo) if framebuffer_status(fbo) == E.FRAMEBUFFER_COMPLETE else None

    def createFramebuffer(self) -> FramebufferObject:
        """A new WebGLFramebuffer with no attachments."""
        return FramebufferObject(self)

    def createRenderbuffer(self) -> Renderbuffer:
        """A new WebGLRenderbuffer without storage."""
        return Renderbuffer(self)

    def isFramebuffer(self, fbo: Any) -> bool:
        """True for a live framebuffer object of this context that has been bound."""
        return isinstance(fbo, FramebufferObject) and fbo.context is self and not fbo.deleted and fbo.bound_once

    def isRenderbuffer(self, rb: Any) -> bool:
        """True for a live renderbuffer of this context that has been bound."""
        return isinstance(rb, Renderbuffer) and rb.context is self and not rb.deleted and rb.bound_once

    def bindFramebuffer(self, target: int, fbo: FramebufferObject | None) -> None:
        """Draw into (and read from) fbo, or with None the default framebuffer."""
        if self._bindable(target, E.FRAMEBUFFER, fbo, FramebufferObject, "WebGLFramebuffer"):
            self._framebuffer = fbo

    def bindRenderbuffer(self, target: int, rb: Renderbuffer | None) -> None:
        """The renderbuffer renderbufferStorage and getRenderbufferParameter act on."""
        if self._bindable(target, E.RENDERBUFFER, rb, Renderbuffer, "WebGLRenderbuffer"):
            self._renderbuffer = rb

    def _bindable(self, target: int, expected: int, obj: Any, cls: type, what: str) -> bool:
        """A bind call's checks: the target (INVALID_ENUM) and the object (this context's, live); marks it bound."""
        if as_glint(target) != expected:
            self._record(E.INVALID_ENUM)
            return False
        if obj is not None:
            if not self._owned(obj, cls, what):
                return False
            obj.bound_once = True
        return True

    def deleteFramebuffer(self, fbo: FramebufferObject | None) -> None:
        """Delete a framebuffer object; deleting the bound one binds the default framebuffer."""
        if fbo is None or not self._owned(fbo, FramebufferObject, "WebGLFramebuffer"):
            return
        fbo.deleted = True
        if self._framebuffer is fbo:
            self._framebuffer = None

    def deleteRenderbuffer(self, rb: Renderbuffer | None) -> None:
        """Delete a renderbuffer: unbound, and detached from the bound framebuffer object (ES 2.0 4.4.1)."""
        if rb is None or not self._owned(rb, Renderbuffer, "WebGLRenderbuffer"):
            return
        rb.deleted = True
        if self._renderbuffer is rb:
            self._renderbuffer = None
        self._detach(lambda att: att.renderbuffer is rb)

    def _detach_texture(self, texture: Any) -> None:
        """Detach a deleted texture from the bound framebuffer object (deleteTexture calls this)."""
        self._detach(lambda att: att.texture is texture)

    def _detach(self, matches: Any) -> None:
        fbo = self._framebuffer
        if fbo is not None:
            fbo.attachments = {p: a for p, a in fbo.attachments.items() if not matches(a)}

    def renderbufferStorage(self, target: int, internalformat: int, width: int, height: int) -> None:
        """Allocate the bound renderbuffer's planes (contents 0; alpha of formats without alpha reads 1)."""
        target, fmt, width, height = (as_glint(v) for v in (target, internalformat, width, height))
        if target != E.RENDERBUFFER or fmt not in RENDERBUFFER_FORMATS:
            return self._record(E.INVALID_ENUM)
        if not (0 <= width <= MAX_RENDERBUFFER and 0 <= height <= MAX_RENDERBUFFER):
            return self._record(E.INVALID_VALUE)
        rb = self._renderbuffer
        if rb is None:
            return self._record(E.INVALID_OPERATION)
        bits, depth_bits, stencil_bits = RENDERBUFFER_FORMATS[fmt]
        rb.internal_format, rb.width, rb.height = fmt, width, height
        rb.color = ColorImage(width, height, bits) if bits is not None else None
        rb.depth = np.zeros((height, width), np.uint16) if depth_bits else None
        rb.stencil = np.zeros((height, width), np.uint8) if stencil_bits else None
        return None

    def _attach_point(self, target: int, attachment: int) -> FramebufferObject | None:
        """The bound framebuffer object for an attach call (INVALID_ENUM / INVALID_OPERATION recorded if none)."""
        if target != E.FRAMEBUFFER or attachment not in ATTACHMENTS:
            self._record(E.INVALID_ENUM)
            return None
        if self._framebuffer is None:
            self._record(E.INVALID_OPERATION)
        return self._framebuffer

    def framebufferRenderbuffer(self, target: int, attachment: int, renderbuffertarget: int,
                                rb: Renderbuffer | None) -> None:
        """Attach a renderbuffer (or None: detach) to the bound framebuffer object."""
        target, attachment, rb_target = as_glint(target), as_glint(attachment), as_glint(renderbuffertarget)
        if rb_target != E.RENDERBUFFER:
            return self._record(E.INVALID_ENUM)
        fbo = self._attach_point(target, attachment)
        if fbo is None or (rb is not None and not self._owned(rb, Renderbuffer, "WebGLRenderbuffer")):
            return None
        fbo.attachments.pop(attachment, None)
        if rb is not None:
            fbo.attachments[attachment] = Attachment(renderbuffer=rb)
        return None

    def framebufferTexture2D(self, target: int, attachment: int, textarget: int, texture: Any, level: int) -> None:
        """Attach level 0 of a 2D texture or cube face (or None: detach) to the bound framebuffer object."""
        target, attachment, textarget, level = (as_glint(v) for v in (target, attachment, textarget, level))
        if textarget != E.TEXTURE_2D and textarget not in CUBE_FACES:
            return self._record(E.INVALID_ENUM)
        fbo = self._attach_point(target, attachment)
        if fbo is None:
            return None
        if texture is not None:
            if not hasattr(texture, "image"):
                raise TypeError(f"expected a WebGLTexture or None, got {type(texture).__name__}")
            if getattr(texture, "context", self) is not self or getattr(texture, "deleted", False):
                return self._record(E.INVALID_OPERATION)
            if level != 0:  # WebGL 1.0 section 6.6 (ES 2.0 allows no other level to be rendered into)
                return self._record(E.INVALID_VALUE)
            kind = getattr(texture, "target", None)
            if kind is not None and kind != (E.TEXTURE_2D if textarget == E.TEXTURE_2D else E.TEXTURE_CUBE_MAP):
                return self._record(E.INVALID_OPERATION)
        fbo.attachments.pop(attachment, None)
        if texture is not None:
            fbo.attachments[attachment] = Attachment(texture=texture, textarget=textarget, level=level)
        return None

    def checkFramebufferStatus(self, target: int) -> int:
        """FRAMEBUFFER_COMPLETE, or why the bound framebuffer object cannot be drawn into (0 on a bad target)."""
        if as_glint(target) != E.FRAMEBUFFER:
            self._record(E.INVALID_ENUM)
            return 0
        return E.FRAMEBUFFER_COMPLETE if self._framebuffer is None else framebuffer_status(self._framebuffer)

    def getRenderbufferParameter(self, target: int, pname: int) -> Any:
        """WIDTH, HEIGHT, INTERNAL_FORMAT and the *_SIZE bit counts of the bound renderbuffer."""
        target, pname = as_glint(target), as_glint(pname)
        if target != E.RENDERBUFFER:
            self._record(E.INVALID_ENUM)
            return None
        rb = self._renderbuffer
        if rb is None:
            self._record(E.INVALID_OPERATION)
            return None
        bits, depth_bits, stencil_bits = RENDERBUFFER_FORMATS[rb.internal_format]
        r, g, b, a = bits if bits is not None and rb.width else (0, 0, 0, 0)
        has = bool(rb.width and rb.height)
        values = {E.RENDERBUFFER_WIDTH: rb.width, E.RENDERBUFFER_HEIGHT: rb.height,
                  E.RENDERBUFFER_INTERNAL_FORMAT: rb.internal_format, E.RENDERBUFFER_RED_SIZE: r,
                  E.RENDERBUFFER_GREEN_SIZE: g, E.RENDERBUFFER_BLUE_SIZE: b, E.RENDERBUFFER_ALPHA_SIZE: a,
                  E.RENDERBUFFER_DEPTH_SIZE: depth_bits if has else 0,
                  E.RENDERBUFFER_STENCIL_SIZE: stencil_bits if has else 0}
        if pname not in values:
            self._record(E.INVALID_ENUM)
            return None
        return values[pname]

    def getFramebufferAttachmentParameter(self, target: int, attachment: int, pname: int) -> Any:
        """OBJECT_TYPE, OBJECT_NAME and (textures) TEXTURE_LEVEL / TEXTURE_CUBE_MAP_FACE of an attachment."""
        target, attachment, pname = as_glint(target), as_glint(attachment), as_glint(pname)
        fbo = self._attach_point(target, attachment)
        if fbo is None:
            return None
        att = fbo.attachments.get(attachment)
        if pname == E.FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE:
            return E.NONE if att is None else (E.RENDERBUFFER if att.renderbuffer is not None else E.TEXTURE)
        if att is not None and pname == E.FRAMEBUFFER_ATTACHMENT_OBJECT_NAME:
            return att.renderbuffer if att.renderbuffer is not None else att.texture
        if att is not None and att.texture is not None and pname == E.FRAMEBUFFER_ATTACHMENT_TEXTURE_LEVEL:
            return att.level
        if att is not None and att.texture is not None and pname == E.FRAMEBUFFER_ATTACHMENT_TEXTURE_CUBE_MAP_FACE:
            return 0 if att.textarget == E.TEXTURE_2D else att.textarget
        self._record(E.INVALID_ENUM)
        return None
