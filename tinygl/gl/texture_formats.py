"""WebGL 1's texture formats: which format/type pairs exist, their bit depths, and conversion of uploads to RGBA8.

Every texture image is stored as (H, W, 4) uint8 RGBA, row 0 = t = 0, with the format's bits expanded to 8 by
bit replication (a 5-bit 31 is 255, 4-bit 8 is 0x88), so sampling needs no format knowledge: LUMINANCE L is
(L, L, L, 1), ALPHA A is (0, 0, 0, A), LUMINANCE_ALPHA is (L, L, L, A), RGB has alpha 1 (ES 2.0 table 3.12).
"""
from __future__ import annotations

from typing import Any

import numpy as np

from tinygl.gl import enums as E

FORMATS = (E.ALPHA, E.RGB, E.RGBA, E.LUMINANCE, E.LUMINANCE_ALPHA)
TYPES = (E.UNSIGNED_BYTE, E.UNSIGNED_SHORT_5_6_5, E.UNSIGNED_SHORT_4_4_4_4, E.UNSIGNED_SHORT_5_5_5_1)
# Components per texel of UNSIGNED_BYTE data.
COMPONENTS = {E.ALPHA: 1, E.LUMINANCE: 1, E.LUMINANCE_ALPHA: 2, E.RGB: 3, E.RGBA: 4}
# (format, type) -> (r, g, b, a) bits of the stored image (luminance counts as r = g = b).
BITS = {
    (E.RGBA, E.UNSIGNED_BYTE): (8, 8, 8, 8),
    (E.RGB, E.UNSIGNED_BYTE): (8, 8, 8, 0),
    (E.LUMINANCE_ALPHA, E.UNSIGNED_BYTE): (8, 8, 8, 8),
    (E.LUMINANCE, E.UNSIGNED_BYTE): (8, 8, 8, 0),
    (E.ALPHA, E.UNSIGNED_BYTE): (0, 0, 0, 8),
    (E.RGB, E.UNSIGNED_SHORT_5_6_5): (5, 6, 5, 0),
    (E.RGBA, E.UNSIGNED_SHORT_4_4_4_4): (4, 4, 4, 4),
    (E.RGBA, E.UNSIGNED_SHORT_5_5_5_1): (5, 5, 5, 1),
}
# Packed 16-bit types: (shift, bits) of r, g, b, a within the word.
_PACKED = {
    E.UNSIGNED_SHORT_5_6_5: ((11, 5), (5, 6), (0, 5), None),
    E.UNSIGNED_SHORT_4_4_4_4: ((12, 4), (8, 4), (4, 4), (0, 4)),
    E.UNSIGNED_SHORT_5_5_5_1: ((11, 5), (6, 5), (1, 5), (0, 1)),
}


def pair_error(fmt: int, gl_type: int) -> int:
    """The WebGL error of a format/type pair: 0 if valid, INVALID_ENUM for unknown names, else INVALID_OPERATION."""
    if fmt not in FORMATS or gl_type not in TYPES:
        return E.INVALID_ENUM
    return 0 if (fmt, gl_type) in BITS else E.INVALID_OPERATION


def bytes_per_texel(fmt: int, gl_type: int) -> int:
    """Bytes of one texel of client data."""
    return COMPONENTS[fmt] if gl_type == E.UNSIGNED_BYTE else 2


def upload_size(width: int, height: int, fmt: int, gl_type: int, alignment: int) -> tuple[int, int]:
    """(row stride, bytes needed) of a width x height upload with UNPACK_ALIGNMENT (the last row unpadded)."""
    row = width * bytes_per_texel(fmt, gl_type)
    stride = (row + alignment - 1) // alignment * alignment
    return stride, (stride * (height - 1) + row if height > 0 and width > 0 else 0)


def _replicate(v: np.ndarray, bits: int) -> np.ndarray:
    """Expand bits-wide unsigned values to 8 bits by bit replication."""
    v = v.astype(np.uint16)
    if bits == 1:
        return (v * 255).astype(np.uint8)
    out = v << (8 - bits)
    shift = bits
    while shift < 8:
        out |= out >> shift
        shift *= 2
    return out.astype(np.uint8)


def expand(raw: np.ndarray, fmt: int) -> np.ndarray:
    """(H, W, n) uint8 components of ``fmt`` -> (H, W, 4) RGBA8."""
    h, w = raw.shape[:2]
    out = np.zeros((h, w, 4), np.uint8)
    if fmt == E.RGBA:
        out[:] = raw
    elif fmt == E.RGB:
        out[..., :3] = raw
        out[..., 3] = 255
    elif fmt == E.LUMINANCE:
        out[..., :3] = raw[..., :1]
        out[..., 3] = 255
    elif fmt == E.LUMINANCE_ALPHA:
        out[..., :3] = raw[..., :1]
        out[..., 3] = raw[..., 1]
    else:  # ALPHA
        out[..., 3] = raw[..., 0]
    return out


def decode(data: bytes | memoryview, width: int, height: int, fmt: int, gl_type: int, alignment: int) -> np.ndarray:
    """Client data (rows of UNPACK_ALIGNMENT-padded texels, little-endian 16-bit words) -> (H, W, 4) RGBA8.

    The caller has checked that ``data`` holds ``upload_size`` bytes.
    """
    stride, _ = upload_size(width, height, fmt, gl_type, alignment)
    buf = np.frombuffer(data, np.uint8)
    row = width * bytes_per_texel(fmt, gl_type)
    padded = np.zeros(stride * height, np.uint8)
    padded[:min(buf.size, padded.size)] = buf[:padded.size]
    rows = padded.reshape(height, stride)[:, :row]
    if gl_type == E.UNSIGNED_BYTE:
        return expand(rows.reshape(height, width, COMPONENTS[fmt]), fmt)
    words = np.ascontiguousarray(rows).view("<u2").reshape(height, width)
    out = np.zeros((height, width, 4), np.uint8)
    for c, field in enumerate(_PACKED[gl_type]):
        if field is None:
            out[..., c] = 255
        else:
            shift, bits = field
            out[..., c] = _replicate((words >> shift) & ((1 << bits) - 1), bits)
    return out


def quantize(rgba8: np.ndarray, fmt: int, gl_type: int) -> np.ndarray:
    """RGBA8 -> what an image of (fmt, gl_type) can hold, as RGBA8 again: fewer bits by exact rounding
    (round(c (2^b - 1) / 255)), then replicated back; channels the format lacks get their fixed values."""
    r_bits, g_bits, b_bits, a_bits = BITS[(fmt, gl_type)]
    src = rgba8.astype(np.uint32)
    out = np.empty(rgba8.shape, np.uint8)
    if fmt in (E.LUMINANCE, E.LUMINANCE_ALPHA):  # the red channel is the luminance, as WebGL converts images
        src = src.copy()
        src[..., 1] = src[..., 0]
        src[..., 2] = src[..., 0]
    for c, bits in enumerate((r_bits, g_bits, b_bits, a_bits)):
        if bits == 0:
            out[..., c] = 255 if c == 3 else 0
        elif bits == 8:
            out[..., c] = src[..., c]
        else:
            top = (1 << bits) - 1
            out[..., c] = _replicate((src[..., c] * top + 127) // 255, bits)
    return out


def premultiply(rgba8: np.ndarray) -> np.ndarray:
    """UNPACK_PREMULTIPLY_ALPHA_WEBGL: r, g, b times alpha, rounded (exact integer math)."""
    out = rgba8.copy()
    a = rgba8[..., 3:4].astype(np.uint32)
    out[..., :3] = ((rgba8[..., :3].astype(np.uint32) * a + 127) // 255).astype(np.uint8)
    return out


def source_pixels(source: Any) -> np.ndarray | None:
    """An image source of the six-argument texImage2D as (H, W, 4) RGBA8, row 0 = the image's top row; None if
    ``source`` is not one.

    Accepted: a Pillow image (any mode, converted to RGBA), an (H, W, 3|4) uint8 array, an (H, W) uint16 RGB565
    frame as tinygl.framebuffer(gl) returns it, or a WebGL context (its drawing buffer, as a canvas is).
    """
    if hasattr(source, "default_framebuffer") and hasattr(source, "drawingBufferWidth"):
        from tinygl.gl.framebuffer import Framebuffer  # a context: its panel plane

        fb = source.default_framebuffer
        if isinstance(fb, Framebuffer):
            fb.resolve()  # antialiased: the samples' resolve, as a canvas shows it
        source = fb.color if isinstance(fb, Framebuffer) else np.asarray(fb)
    if hasattr(source, "convert") and hasattr(source, "size") and hasattr(source, "mode"):  # a PIL.Image
        return np.asarray(source.convert("RGBA"), dtype=np.uint8).copy()
    if isinstance(source, np.ndarray):
        if source.ndim == 2 and source.dtype == np.uint16:
            from tinygl.color import rgb565_to_rgb888

            rgb = rgb565_to_rgb888(source)
            return np.concatenate([rgb, np.full(rgb.shape[:2] + (1,), 255, np.uint8)], axis=2)
        if source.ndim == 3 and source.shape[2] in (3, 4) and source.dtype == np.uint8:
            if source.shape[2] == 4:
                return source.copy()
            return np.concatenate([source, np.full(source.shape[:2] + (1,), 255, np.uint8)], axis=2)
    return None
