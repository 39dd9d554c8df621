"""The context's implementation limits and identification strings, as getParameter reports them."""
from __future__ import annotations

MAX_VIEWPORT = 4096
# Viewport x, y are clamped to [-MAX_VIEWPORT, MAX_VIEWPORT - 1] (an implementation's viewport bounds
# range, as GL 4.1 / ARB_viewport_array define it), so every in-viewport window coordinate lies inside
# the geometry stage's guard band (|x|, |y| < GUARD_BAND_PX = 2 * MAX_VIEWPORT).
VIEWPORT_BOUNDS = (-MAX_VIEWPORT, MAX_VIEWPORT - 1)
MAX_TEXTURE_UNITS = 8
MAX_TEXTURE_SIZE = 1024
MAX_CUBE_MAP_TEXTURE_SIZE = 1024
# Implementation limits past which a call records OUT_OF_MEMORY (which GL allows any command to
# generate) instead of trying to allocate gigabytes: buffer stores, vertices per draw call (each
# becomes rows of float64 attribute arrays) and pixels per readPixels result.
MAX_BUFFER_BYTES = 1 << 28
MAX_DRAW_VERTICES = 1 << 22
MAX_READ_PIXELS = 1 << 24
VENDOR = "tinygl"
RENDERER = "tinygl fixed-point RGB565 rasterizer"
VERSION = "WebGL 1.0 (tinygl)"
SHADING_LANGUAGE_VERSION = "WebGL GLSL ES 1.0 (tinygl Python shaders)"
