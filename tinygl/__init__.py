"""tinygl: the WebGL pipeline and MV.js of Angel & Shreiner's *Interactive Computer Graphics*, as a
deterministic fixed-point RGB565 renderer for small LCD panels.

    import tinygl
    gl = tinygl.create_context(320, 240)                 # WebGLUtils.setupWebGL(canvas)
    program = tinygl.create_program(gl, vshader, fshader)  # initShaders(gl, ...)
    ...
    tinygl.frame_crc32(tinygl.framebuffer(gl))
"""
from __future__ import annotations

import importlib
from typing import Any

import numpy as np

from tinygl.gl.context import WebGLRenderingContext, create_context
from tinygl.gl.framebuffer import frame_crc32
from tinygl.gl.program import LinkError, ShaderError, create_program, fragment_shader, vertex_shader

__version__ = "0.1.0"


def framebuffer(gl: WebGLRenderingContext) -> np.ndarray:
    """The context's (H, W) uint16 RGB565 colour array, row 0 at the panel's top (the same array every call)."""
    return gl.default_framebuffer.color


def run(app: Any, display: Any = "sim", **options: Any) -> Any:
    """Run an interactive app (``start(window)``) or an init/render example on a display: tinygl.loop.run."""
    from tinygl.loop import run as run_loop
    return run_loop(app, display, **options)


def __getattr__(name: str) -> Any:
    """Import ``tinygl.mv`` on first use, so ``import tinygl`` stays light."""
    if name == "mv":
        return importlib.import_module("tinygl.mv")
    raise AttributeError(f"module 'tinygl' has no attribute {name!r}")


__all__ = ["__version__", "create_context", "create_program", "framebuffer", "frame_crc32", "run", "vertex_shader",
           "fragment_shader", "ShaderError", "LinkError", "mv", "WebGLRenderingContext"]
