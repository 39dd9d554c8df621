"""The context's framebuffer pixel calls: clear (with clearColor / clearDepth), readPixels and pixelStorei.

clear hands the pipeline (tinygl.pipeline.ops.clear) a state snapshot so it honours scissor,
colour mask and dither; readPixels reads the RGB565 default framebuffer back in WebGL's formats.
"""
from __future__ import annotations

from typing import Any, Callable

import numpy as np

from tinygl.core import enums as E
from tinygl.gl.arguments import as_glboolean, as_glclampf, as_glclampf_quad, as_glint
from tinygl.gl.draws import pipeline_module
from tinygl.gl.errors import ErrorState
from tinygl.core.targets import RenderTarget
from tinygl.gl.limits import MAX_READ_PIXELS
from tinygl.core.state import RenderState

CLEAR_BITS = E.COLOR_BUFFER_BIT | E.DEPTH_BUFFER_BIT | E.STENCIL_BUFFER_BIT
PIXEL_STORE_DEFAULTS = {E.PACK_ALIGNMENT: 4, E.UNPACK_ALIGNMENT: 4, E.UNPACK_FLIP_Y_WEBGL: False,
                        E.UNPACK_PREMULTIPLY_ALPHA_WEBGL: False,
                        E.UNPACK_COLORSPACE_CONVERSION_WEBGL: E.BROWSER_DEFAULT_WEBGL}


class PixelCalls(ErrorState):
    """clearColor, clearDepth, clearStencil, clear, pixelStorei, readPixels."""

    _state: RenderState  # state.FixedFunctionState
    _render_state: Callable[[], RenderState]  # state.FixedFunctionState: the snapshot clear hands the pipeline
    _clear_color: tuple[float, float, float, float]
    _clear_depth: float
    _clear_stencil: int  # stencil.StencilCalls
    _pixel_store: dict[int, Any]

    def _init_pixels(self) -> None:
        """Clear to (0, 0, 0, 0) and depth 1; pixel storage modes at WebGL's defaults."""
        self._clear_color = (0.0, 0.0, 0.0, 0.0)
        self._clear_color_call: tuple = ()  # the last clearColor's arguments when all were floats or ints
        self._clear_depth_call: tuple = ()  # the last clearDepth's argument when it was a float or an int
        self._clear_depth = 1.0
        self._pixel_store = dict(PIXEL_STORE_DEFAULTS)

    def clearColor(self, r: float, g: float, b: float, a: float) -> None:
        """The colour clear() writes, each component clamped to [0, 1]."""
        last = self._clear_color_call
        if last and last[0] is r and last[1] is g and last[2] is b and last[3] is a:
            return   # the very numbers of the last call (immutable): the colour they gave is in place
        self._clear_color = as_glclampf_quad(r, g, b, a)
        plain = all(type(v) is float or type(v) is int for v in (r, g, b, a))
        self._clear_color_call = (r, g, b, a) if plain else ()

    def clearDepth(self, depth: float) -> None:
        """The depth clear() writes, clamped to [0, 1]."""
        if self._clear_depth_call and self._clear_depth_call[0] is depth:
            return   # the very number of the last call: its depth is in place
        self._clear_depth = as_glclampf(depth)
        self._clear_depth_call = (depth,) if type(depth) is float or type(depth) is int else ()

    def clear(self, mask: int) -> None:
        """Clear the bound framebuffer's colour, depth and/or stencil (COLOR_/DEPTH_/STENCIL_BUFFER_BIT), honouring
        scissor, colour mask, dither, depth mask and the front stencil write mask."""
        mask = mask if type(mask) is int else as_glint(mask)
        if mask & ~CLEAR_BITS:
            return self._record(E.INVALID_VALUE)
        target = self._bound_target()
        if target is None:
            return None
        color = self._clear_color if mask & E.COLOR_BUFFER_BIT else None
        depth = self._clear_depth if mask & E.DEPTH_BUFFER_BIT else None
        stencil = self._clear_stencil if mask & E.STENCIL_BUFFER_BIT and target.has_stencil else None
        if color is None and depth is None and stencil is None:
            return None
        clear = pipeline_module("tinygl.pipeline.ops").clear
        if not target.samples:
            clear(target, self._render_state(), color, depth, stencil)
            return None
        for pass_target, pass_state in target.passes(self._render_state(), coverage=False):  # every sample
            clear(pass_target, pass_state, color, depth, stencil)
        return None

    def pixelStorei(self, pname: int, param: Any) -> None:
        """PACK/UNPACK_ALIGNMENT (1, 2, 4, 8) and the WebGL UNPACK_* flags (kept for texture uploads)."""
        pname = as_glint(pname)
        if pname not in self._pixel_store:
            return self._record(E.INVALID_ENUM)
        if pname in (E.PACK_ALIGNMENT, E.UNPACK_ALIGNMENT):
            if as_glint(param) not in (1, 2, 4, 8):
                return self._record(E.INVALID_VALUE)
            param = as_glint(param)
        elif pname == E.UNPACK_COLORSPACE_CONVERSION_WEBGL:
            if as_glint(param) not in (E.NONE, E.BROWSER_DEFAULT_WEBGL):
                return self._record(E.INVALID_ENUM)
            param = as_glint(param)
        else:
            param = as_glboolean(param)
        self._pixel_store[pname] = param
        return None

    def readPixels(self, x: int, y: int, width: int, height: int, format: int, type: int,
                   pixels: np.ndarray | None = None) -> np.ndarray | None:
        """Read a window rectangle (bottom-left origin) of the bound framebuffer as RGBA/UNSIGNED_BYTE, rows bottom to top.

        On the default framebuffer RGB/UNSIGNED_SHORT_5_6_5 (its IMPLEMENTATION_COLOR_READ pair) gives the raw
        RGB565 words; RGB565 expands to 8 bits by bit replication (r8 = r5 << 3 | r5 >> 2) and alpha reads
        255 (ALPHA_BITS is 0). A framebuffer object's colour image reads back exactly as stored (its 8-bit
        values; an RGBA8 texture gives back the very bytes drawn). Pixels outside the framebuffer are left untouched in ``pixels``, as the
        current WebGL spec ("Reading Pixels Outside the Framebuffer") says, and are 0 in a new array.
        Fills ``pixels`` (a C-contiguous uint8 / uint16 array, at least width*height*4 / *1 values)
        or returns a new (height, width, 4) / (height, width) array; None after an error.
        """
        x, y, width, height, fmt, gl_type = (as_glint(v) for v in (x, y, width, height, format, type))
        if fmt not in (E.ALPHA, E.RGB, E.RGBA) or gl_type not in (E.UNSIGNED_BYTE, E.UNSIGNED_SHORT_5_6_5,
                                                                    E.UNSIGNED_SHORT_4_4_4_4,
                                                                    E.UNSIGNED_SHORT_5_5_5_1, E.FLOAT):
            self._record(E.INVALID_ENUM)
            return None
        if width < 0 or height < 0:
            self._record(E.INVALID_VALUE)
            return None
        target = self._bound_target()
        if target is None:
            return None
        raw565 = (fmt, gl_type) == (E.RGB, E.UNSIGNED_SHORT_5_6_5) and target.color565.size > 0
        if (not raw565 and (fmt, gl_type) != (E.RGBA, E.UNSIGNED_BYTE)) or target.color.size == 0:
            self._record(E.INVALID_OPERATION)
            return None
        dtype, channels = (np.uint16, 1) if raw565 else (np.uint8, 4)
        if width * height > MAX_READ_PIXELS:
            self._record(E.OUT_OF_MEMORY)
            return None
        if pixels is not None:
            if not isinstance(pixels, np.ndarray) or not pixels.flags.c_contiguous:
                raise TypeError("readPixels: pixels must be a C-contiguous numpy array or None")
            if pixels.dtype != dtype or pixels.size < width * height * channels:
                self._record(E.INVALID_OPERATION)
                return None
        shape = (height, width, channels) if channels > 1 else (height, width)
        if pixels is None:
            out = np.zeros(shape, dtype=dtype)
        else:
            out = pixels.reshape(-1)[:width * height * channels].reshape(shape)  # a view: writes go to pixels
        target.resolve()  # an antialiased default framebuffer: the samples' resolve
        inside, values = read_window(target, x, y, width, height)
        if raw565:
            out[inside] = values
        elif target.color565.size:
            from tinygl.color import rgb565_to_rgb888  # imported here: Pillow stays out of import tinygl

            out[inside + (slice(0, 3),)] = rgb565_to_rgb888(values)
            out[inside + (3,)] = 255
        else:
            out[inside] = values
        return out if pixels is None else pixels


def read_window(target: RenderTarget, x: int, y: int, width: int,
                 height: int) -> tuple[tuple[slice, slice], np.ndarray]:
    """The part of a window rectangle inside the target: its (rows, cols) slices within the rectangle
    (row 0 = window row y, the bottom) and its colour values (RGB565 words or RGBA bytes), rows bottom-up."""
    x0, x1 = min(max(x, 0), target.width), max(min(x + width, target.width), 0)
    y0, y1 = min(max(y, 0), target.height), max(min(y + height, target.height), 0)
    x1, y1 = max(x1, x0), max(y1, y0)
    rows = target.row_of(np.arange(y0, y1))
    return (slice(y0 - y, y1 - y), slice(x0 - x, x1 - x)), target.color[rows, x0:x1]

