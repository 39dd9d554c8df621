"""The antialiased default framebuffer's samples: where they lie in a pixel, which ones a draw covers, the resolve.

``create_context(..., antialias=True)`` gives the default framebuffer four samples per pixel, each a whole
RGB565 + depth16 (+ stencil8) plane at the panel's size. A draw runs once per sample with its geometry moved by
minus that sample's offset, so the rasterizer's pixel-centre test becomes the test at the sample; shading stays
per pixel (gl_FragCoord is the pixel centre, derivatives and point sizes are in pixels, as multisampling in
ES 2.0 3.2 keeps them). The positions are the standard 4x pattern (llvmpipe's ``lp_sample_pos_4x``, D3D's), a
rotated grid, so near-horizontal and near-vertical edges get four coverage levels, not two.
The resolve averages the four samples' 5-, 6- and 5-bit channels with exact integer rounding (halves up).
"""
from __future__ import annotations

import numpy as np

# Window-coordinate offsets of the four samples from the pixel centre (x right, y up): the standard 4x pattern
# ((0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875) from the pixel's lower left corner).
SAMPLE_OFFSETS = ((-0.125, -0.375), (0.375, -0.125), (-0.375, 0.125), (0.125, 0.375))
SAMPLES = len(SAMPLE_OFFSETS)


def coverage_mask(enabled: bool, value: float, invert: bool) -> tuple[bool, ...]:
    """Which samples a draw may write under SAMPLE_COVERAGE (ES 2.0 4.1.3): round(value * 4) of them, the
    lowest-numbered first, or the others when inverted; all of them when the test is off."""
    if not enabled:
        return (True,) * SAMPLES
    count = int(np.floor(float(value) * SAMPLES + 0.5))
    return tuple((k < count) != bool(invert) for k in range(SAMPLES))


def resolve_565(samples: list[np.ndarray], out: np.ndarray) -> None:
    """Write into ``out`` (H, W) uint16 RGB565 the box filter of the sample planes: per channel
    (s0 + s1 + s2 + s3 + 2) // 4."""
    r = np.zeros(out.shape, np.uint32)
    g = np.zeros(out.shape, np.uint32)
    b = np.zeros(out.shape, np.uint32)
    for plane in samples:
        p = plane.astype(np.uint32)
        r += p >> 11
        g += (p >> 5) & 0x3F
        b += p & 0x1F
    half = len(samples) // 2
    n = len(samples)
    out[...] = (((r + half) // n) << 11) | (((g + half) // n) << 5) | ((b + half) // n)
