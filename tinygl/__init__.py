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
from typing import TYPE_CHECKING, Any

import numpy as np

from tinygl import numba_cache

if TYPE_CHECKING:
    from tinygl.gl.context import WebGLRenderingContext

# The API's names, imported on first use (PEP 562): importing a part of tinygl (tinygl.pipeline, tinygl.core,
# tinygl.link) must not load the whole WebGL context.
_LAZY = {"create_context": "tinygl.gl.context", "WebGLRenderingContext": "tinygl.gl.context",
         "frame_crc32": "tinygl.gl.framebuffer", "LinkError": "tinygl.gl.program", "ShaderError": "tinygl.gl.program",
         "create_program": "tinygl.gl.program", "fragment_shader": "tinygl.gl.program",
         "vertex_shader": "tinygl.gl.program", "mv": None}

__version__ = "0.1.0"
numba_cache.install_when_numba_loads()  # before any kernel compiles: numba's cache is unsafe across processes


def framebuffer(gl: "WebGLRenderingContext") -> np.ndarray:
    """The context's (H, W) uint16 RGB565 colour array, row 0 at the panel's top (the same array every call;
    with antialias, resolved from the samples first)."""
    gl.default_framebuffer.resolve()
    return gl.default_framebuffer.color565


def run(app: Any, display: Any = "sim", **options: Any) -> Any:
    """Run an interactive app (``start(window)``) or an init/render example on a display: tinygl.loop.run."""
    from tinygl.loop import run as run_loop
    return run_loop(app, display, **options)


def __getattr__(name: str) -> Any:
    """The API's names and ``tinygl.mv``, imported on first use, so ``import tinygl`` stays light."""
    if name not in _LAZY:
        raise AttributeError(f"module 'tinygl' has no attribute {name!r}")
    module = importlib.import_module(_LAZY[name] or f"tinygl.{name}")
    return module if _LAZY[name] is None else getattr(module, name)


__all__ = ["__version__", "create_context", "create_program", "framebuffer", "frame_crc32", "run", "vertex_shader",
           "fragment_shader", "ShaderError", "LinkError", "mv", "WebGLRenderingContext"]
