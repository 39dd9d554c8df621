"""RGB565 <-> 8-bit colour conversions and Pillow images of RGB565 frames.

``to_image(fb)`` makes a Pillow RGB image of an (H, W) uint16 frame; ``from_image(img)`` makes the
frame of any Pillow image (converted to RGB first: alpha is dropped, palettes expanded), and every
``display.show()`` accepts a Pillow image that way. Expansion 5/6 -> 8 bits is by bit replication
(as GL reads back a 565 buffer) and reduction rounds to nearest, so ``from_image(to_image(fb))`` is
``fb`` exactly.

Pillow's own "BGR;16" raw mode (``Image.frombuffer("RGB", (w, h), fb.astype("<u2"), "raw",
"BGR;16", 0, 1)``, unpacking native RGB565 words) is not used: it expands by x * 255 // 31, which
differs from bit replication by one in some values (0x8410 -> (131, 129, 131), not (132, 130, 132)),
and Pillow has no packer for the other direction (checked with Pillow 10.0 and 13.0).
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
    """The (H, W) RGB565 frame of a Pillow image (any mode, via RGB), each channel rounded to nearest;
    for an image ``to_image`` made, exactly the frame it was made from."""
    return rgb888_to_rgb565(np.asarray(img.convert("RGB")))
