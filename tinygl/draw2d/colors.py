"""Colours for the canvas: RGB565 ints, from 8-bit RGB by exact rounding, and a few named ones."""
from __future__ import annotations

import numpy as np

from tinygl.color import rgb888_to_rgb565


def rgb(r: int, g: int, b: int) -> int:
    """The RGB565 value of 8-bit (r, g, b), each channel rounded to nearest (r5 = (r * 31 + 127) // 255)."""
    for v in (r, g, b):
        if not (isinstance(v, int) and 0 <= v <= 255):
            raise ValueError("colour channels must be ints in 0..255, got %r" % ((r, g, b),))
    return int(rgb888_to_rgb565(np.array((r, g, b), np.uint8)))


def as565(color) -> int:
    """A colour argument as an RGB565 int: an int 0..0xFFFF is taken as RGB565, a 3-tuple as 8-bit RGB."""
    if type(color) is int and 0 <= color <= 0xFFFF:      # the common case, first
        return color
    if isinstance(color, tuple) and len(color) == 3:
        return rgb(*color)
    try:
        value = int(color)
    except (TypeError, ValueError):
        raise TypeError("colour must be an RGB565 int or an (r, g, b) tuple, got %r" % (color,)) from None
    if value != color or not 0 <= value <= 0xFFFF:
        raise ValueError("RGB565 colour must be an int in 0..0xFFFF, got %r" % (color,))
    return value


BLACK = 0x0000
WHITE = 0xFFFF
RED = 0xF800
GREEN = 0x07E0
BLUE = 0x001F
YELLOW = 0xFFE0
CYAN = 0x07FF
MAGENTA = 0xF81F
GRAY = rgb(128, 128, 128)
DARK_GRAY = rgb(64, 64, 64)
LIGHT_GRAY = rgb(192, 192, 192)
ORANGE = rgb(255, 165, 0)
