"""The default framebuffer (tinygl.core.targets.Framebuffer: RGB565 panel plane, depth16, optional stencil8)
and the frame checksum every golden test uses."""
from __future__ import annotations

import zlib

import numpy as np

from tinygl.core.targets import Framebuffer

__all__ = ["Framebuffer", "frame_crc32"]


def frame_crc32(fb: np.ndarray) -> int:
    """CRC-32 (zlib) of an RGB565 frame's bytes, each pixel little-endian, rows top to bottom.

    Fixing the byte order makes the checksum the same on every machine.
    """
    arr = np.ascontiguousarray(fb, dtype="<u2")
    return zlib.crc32(arr.tobytes()) & 0xFFFFFFFF
