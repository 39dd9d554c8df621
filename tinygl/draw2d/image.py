"""Sprites: an RGB565 image with per-pixel alpha, made from Pillow images, RGBA arrays or RGB565 with a colour key."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tinygl.color import rgb888_to_rgb565


@dataclass(frozen=True, eq=False)
class Sprite:
    """``pixels`` (h, w) uint16 RGB565 and ``alpha`` (h, w) uint8 (0 transparent .. 255 opaque)."""
    pixels: np.ndarray
    alpha: np.ndarray

    @property
    def width(self) -> int:
        return self.pixels.shape[1]

    @property
    def height(self) -> int:
        return self.pixels.shape[0]

    @classmethod
    def from_rgba(cls, rgba) -> "Sprite":
        """From an (h, w, 4) uint8 RGBA array or a Pillow image (any mode): colour rounded to RGB565."""
        if hasattr(rgba, "convert"):
            rgba = np.asarray(rgba.convert("RGBA"))
        a = np.asarray(rgba)
        if a.ndim != 3 or a.shape[2] != 4 or a.dtype != np.uint8:
            raise ValueError("RGBA sprite must be an (h, w, 4) uint8 array, got %s %s" % (a.shape, a.dtype))
        return cls(rgb888_to_rgb565(a[..., :3]), np.ascontiguousarray(a[..., 3]))

    @classmethod
    def from_rgb565(cls, pixels, key: int | None = None, alpha: int = 255) -> "Sprite":
        """From an (h, w) uint16 RGB565 array; pixels equal to ``key`` are transparent, the rest ``alpha``."""
        p = np.asarray(pixels)
        if p.ndim != 2 or p.dtype != np.uint16:
            raise ValueError("RGB565 image must be an (h, w) uint16 array, got %s %s" % (p.shape, p.dtype))
        if not 0 <= int(alpha) <= 255:
            raise ValueError("alpha must be in 0..255, got %r" % (alpha,))
        a = np.full(p.shape, int(alpha), np.uint8)
        if key is not None:
            a[p == key] = 0
        return cls(np.ascontiguousarray(p), a)
