"""RGB565 <-> 8-bit colour conversions and Pillow images of RGB565 frames.

Expansion 5/6 -> 8 bits is by bit replication (as GL reads back a 565 buffer), so an image made
by ``to_image`` converts back to the identical RGB565 frame with ``from_image``.
"""
from __future__ import annotations

import numpy as np
from PIL import Image


def rgb565_to_rgb888(fb: np.ndarray) -> np.ndarray:
    """(H, W) uint16 RGB565 -> (H, W, 3) uint8 RGB by bit replication."""
    fb = np.asarray(fb, dtype=np.uint16)
    r5 = (fb >> 11) & 0x1F
    g6 = (fb >> 5) & 0x3F
    b5 = fb & 0x1F
    out = np.empty(fb.shape + (3,), dtype=np.uint8)
    out[..., 0] = (r5 << 3) | (r5 >> 2)
    out[..., 1] = (g6 << 2) | (g6 >> 4)
    out[..., 2] = (b5 << 3) | (b5 >> 2)
    return out


def rgb888_to_rgb565(rgb: np.ndarray) -> np.ndarray:
    """(..., 3) uint8 RGB -> (...) uint16 RGB565 by exact rounding (r5 = (r8 * 31 + 127) // 255)."""
    rgb = np.asarray(rgb, dtype=np.uint32)
    r5 = (rgb[..., 0] * 31 + 127) // 255
    g6 = (rgb[..., 1] * 63 + 127) // 255
    b5 = (rgb[..., 2] * 31 + 127) // 255
    return ((r5 << 11) | (g6 << 5) | b5).astype(np.uint16)


def to_image(fb: np.ndarray, zoom: int = 1) -> Image.Image:
    """A Pillow RGB image of an RGB565 frame, optionally enlarged by an integer zoom (nearest)."""
    img = Image.fromarray(rgb565_to_rgb888(fb), "RGB")
    if zoom != 1:
        img = img.resize((img.width * zoom, img.height * zoom), Image.NEAREST)
    return img


def from_image(img: Image.Image) -> np.ndarray:
    """The RGB565 frame that ``to_image`` made this image from (top bits of each channel)."""
    rgb = np.asarray(img.convert("RGB"), dtype=np.uint16)
    return ((rgb[..., 0] >> 3) << 11 | (rgb[..., 1] >> 2) << 5 | (rgb[..., 2] >> 3)).astype(np.uint16)


# -- colour on 16 bits: gamma, the colour matrix, colour spaces, exact quantisation ---------------------------
def srgb_to_linear(v) -> np.ndarray:
    """sRGB-encoded values in [0, 1] -> linear intensity (IEC 61966-2-1: a linear toe below 0.04045)."""
    v = np.asarray(v, dtype=np.float64)
    return np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(v) -> np.ndarray:
    """Linear intensity in [0, 1] -> sRGB encoding (inverse of srgb_to_linear)."""
    v = np.clip(np.asarray(v, dtype=np.float64), 0.0, 1.0)
    return np.where(v <= 0.0031308, v * 12.92, 1.055 * v ** (1 / 2.4) - 0.055)


def gamma_encode(v, gamma: float = 2.2) -> np.ndarray:
    """Power-law encoding v ** (1 / gamma), the inverse of a display's I ~ V ** gamma (book 8.13.3)."""
    if not gamma > 0:
        raise ValueError("gamma must be > 0, got %r" % (gamma,))
    return np.clip(np.asarray(v, dtype=np.float64), 0.0, 1.0) ** (1.0 / gamma)


def gamma_decode(v, gamma: float = 2.2) -> np.ndarray:
    """Power-law decoding v ** gamma (what the display does to the values it is sent)."""
    if not gamma > 0:
        raise ValueError("gamma must be > 0, got %r" % (gamma,))
    return np.clip(np.asarray(v, dtype=np.float64), 0.0, 1.0) ** gamma


def apply_color_matrix(rgba, matrix) -> np.ndarray:
    """The colour matrix of book 8.13.2: (..., 4) RGBA (or (..., 3) RGB, taken with alpha 1) times the
    4x4 ``matrix`` as column vectors, c' = C c. Returns the same number of channels as given."""
    c = np.asarray(rgba, dtype=np.float64)
    m = np.asarray(matrix, dtype=np.float64)
    if m.shape != (4, 4) or c.shape[-1] not in (3, 4):
        raise ValueError("need (..., 3 or 4) colours and a 4x4 matrix, got %s and %s" % (c.shape, m.shape))
    full = c if c.shape[-1] == 4 else np.concatenate([c, np.ones(c.shape[:-1] + (1,))], axis=-1)
    out = full @ m.T
    return out[..., :c.shape[-1]]


# C of book 8.13.2: the additive colour to its subtractive (negative) representation, for alpha 1.
SUBTRACTIVE_MATRIX = np.array([[-1.0, 0, 0, 1], [0, -1.0, 0, 1], [0, 0, -1.0, 1], [0, 0, 0, 1]])
LUMA_601 = (0.299, 0.587, 0.114)     # ITU-R BT.601 luma weights (Y of YUV and JPEG's YCbCr)


def saturation_matrix(s: float) -> np.ndarray:
    """A colour matrix mixing each colour with its BT.601 luma: s = 0 grey, 1 unchanged, > 1 more saturated."""
    lum = np.array(LUMA_601)
    m = np.eye(4)
    m[:3, :3] = (1 - s) * np.tile(lum, (3, 1)) + s * np.eye(3)
    return m


def rgb_to_hsv(rgb) -> np.ndarray:
    """(..., 3) RGB in [0, 1] -> (..., 3) HSV with hue in [0, 1) (colorsys's convention, vectorised)."""
    c = np.asarray(rgb, dtype=np.float64)
    r, g, b = c[..., 0], c[..., 1], c[..., 2]
    v = c.max(axis=-1)
    chroma = v - c.min(axis=-1)
    s = np.where(v > 0, chroma / np.where(v > 0, v, 1), 0.0)
    safe = np.where(chroma > 0, chroma, 1)
    h = np.where(v == r, (g - b) / safe, np.where(v == g, 2 + (b - r) / safe, 4 + (r - g) / safe))
    h = np.where(chroma > 0, (h / 6.0) % 1.0, 0.0)
    return np.stack([h, s, v], axis=-1)


def hsv_to_rgb(hsv) -> np.ndarray:
    """(..., 3) HSV (hue in [0, 1)) -> RGB in [0, 1]."""
    c = np.asarray(hsv, dtype=np.float64)
    h, s, v = c[..., 0] % 1.0, c[..., 1], c[..., 2]
    i = np.floor(h * 6.0)
    f = h * 6.0 - i
    p, q, t = v * (1 - s), v * (1 - s * f), v * (1 - s * (1 - f))
    i = i.astype(np.int64) % 6
    choices = [np.stack(x, axis=-1) for x in ((v, t, p), (q, v, p), (p, v, t), (p, q, v), (t, p, v), (v, p, q))]
    return np.choose(i[..., None], choices)


YUV_FROM_RGB = np.array([[0.299, 0.587, 0.114],
                         [-0.299 * 0.492, -0.587 * 0.492, (1 - 0.114) * 0.492],     # U = 0.492 (B - Y)
                         [(1 - 0.299) * 0.877, -0.587 * 0.877, -0.114 * 0.877]])    # V = 0.877 (R - Y)


def rgb_to_yuv(rgb) -> np.ndarray:
    """(..., 3) RGB in [0, 1] -> analogue BT.601 YUV: Y = 0.299 R + 0.587 G + 0.114 B, U = 0.492 (B - Y),
    V = 0.877 (R - Y)."""
    return np.asarray(rgb, dtype=np.float64) @ YUV_FROM_RGB.T


def yuv_to_rgb(yuv) -> np.ndarray:
    """Inverse of rgb_to_yuv."""
    return np.asarray(yuv, dtype=np.float64) @ np.linalg.inv(YUV_FROM_RGB).T


def float_to_rgb565(rgb) -> np.ndarray:
    """(..., 3) RGB in [0, 1] -> RGB565 by exact rounding of each channel to its 5 or 6 bits."""
    c = np.clip(np.asarray(rgb, dtype=np.float64), 0.0, 1.0)
    r5 = np.floor(c[..., 0] * 31 + 0.5).astype(np.uint16)
    g6 = np.floor(c[..., 1] * 63 + 0.5).astype(np.uint16)
    b5 = np.floor(c[..., 2] * 31 + 0.5).astype(np.uint16)
    return (r5 << 11) | (g6 << 5) | b5


def rgb565_to_float(fb) -> np.ndarray:
    """(...) RGB565 -> (..., 3) RGB in [0, 1], each channel its level over 31 or 63 (what the panel shows)."""
    fb = np.asarray(fb, dtype=np.uint16)
    return np.stack([((fb >> 11) & 0x1F) / 31.0, ((fb >> 5) & 0x3F) / 63.0, (fb & 0x1F) / 31.0], axis=-1)
