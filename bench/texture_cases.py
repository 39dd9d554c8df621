"""The texture cases of bench/raster.py, each a small self-contained piece beside llvmpipe in the same run.

textured_quad_trilinear: a perspective floor filling the panel, 256x256 mipmapped texture, LINEAR_MIPMAP_LINEAR (a
tests/reference Scene, timed by bench/raster.py's run_case like the other scenes).
render_to_texture: the six-coloured cube rendered into a 128x128 RGBA texture (with a depth renderbuffer), then
that texture on a full-panel square; the same two passes through tinygl's API (shaders in the compiled form, and
again in the batch form) and through moderngl on llvmpipe, each ending with the panel's RGB565 frame.
"""
from __future__ import annotations

import os
import statistics
from time import perf_counter
from typing import Any

import numpy as np
from reference import compiled_scenes as C
from reference import llvmpipe
from reference import scenes as S
from reference.textures import TEX2D_FS_GLSL, TEX_VS_GLSL, TextureSpec, _tex2d_fs, _tex_vs, mip_chain

import tinygl
from tinygl.core import enums as E

TEX2D = S.ShaderPair("bench_tex2d", _tex_vs, _tex2d_fs, TEX_VS_GLSL, TEX2D_FS_GLSL)
_FLOOR = np.array([[-8.0, -1.0, -0.6, 1.0], [8.0, -1.0, -0.6, 1.0], [8.0, -1.0, -30.0, 1.0], [-8.0, -1.0, -30.0, 1.0]])
_FLOOR_TEX = np.array([[0.0, 0.0, 0, 1], [16.0, 0.0, 0, 1], [16.0, 30.0, 0, 1], [0.0, 30.0, 0, 1]])
_RNG_IMAGE = np.random.default_rng(5).integers(0, 256, (256, 256, 4)).astype(np.uint8)
_RNG_IMAGE[..., 3] = 255
_SPEC = TextureSpec((mip_chain(_RNG_IMAGE),), min_filter=E.LINEAR_MIPMAP_LINEAR, mag_filter=E.LINEAR)
RTT_SIZE = 128


def textured_quad_scene(size: int, angle: float) -> S.Scene:
    """The trilinear floor seen 30 degrees from above (it fills all but a strip of sky: 53,800 of 57,600 pixels
    at 240x240), pitched by angle / 20 degrees more so every frame differs."""
    mvp = S.perspective(60.0, 1.0, 0.5, 40.0) @ S.rotation((1.0, 0.0, 0.0), 30.0 + angle * 0.05)
    draw = S.Draw(TEX2D, {"vPosition": S.frozen_f32(_FLOOR), "vTex": S.frozen_f32(_FLOOR_TEX)}, E.TRIANGLES,
                  {"mvp": mvp, "tex": _SPEC}, indices=np.array([0, 1, 2, 0, 2, 3], np.uint16))
    return S.Scene("textured_quad_trilinear", size, size, [S.Clear((0.1, 0.1, 0.1, 1.0)), draw])


_SQUARE = np.array([[-1, -1, 0, 1], [1, -1, 0, 1], [1, 1, 0, 1], [-1, -1, 0, 1], [1, 1, 0, 1], [-1, 1, 0, 1]], np.float32)
_SQUARE_TEX = (_SQUARE + np.float32([1, 1, 0, 1])) * np.float32([0.5, 0.5, 0, 0.5])


def _cube_mvp(angle: float) -> np.ndarray:
    return S.perspective(60.0, 1.0, 0.5, 10.0) @ S.translation(0, 0, -3.2) @ S.rotation((1.0, 0.7, 0.2), angle)


class _TinyglRTT:
    """The two passes through tinygl's WebGL calls (set up once; frame() draws and returns the panel), with the
    shaders in the compiled form (tests/reference/compiled_scenes.py's twins) or the batch form."""

    def __init__(self, size: int, compiled: bool) -> None:
        gl = self.gl = tinygl.create_context(size, size)
        self.size = size
        cube, quad = (C.COLOR_COMPILED, C.compiled_textures.twin_of(TEX2D)) if compiled else (S.COLOR, TEX2D)
        self.cube = tinygl.create_program(gl, cube.vertex, cube.fragment)
        self.quad = tinygl.create_program(gl, quad.vertex, quad.fragment)
        pos, col = S.cube()
        self.cube_buffers = [self._buffer(pos), self._buffer(col)]
        self.quad_buffers = [self._buffer(_SQUARE), self._buffer(_SQUARE_TEX)]
        self.texture = gl.createTexture()
        gl.bindTexture(E.TEXTURE_2D, self.texture)
        gl.texImage2D(E.TEXTURE_2D, 0, E.RGBA, RTT_SIZE, RTT_SIZE, 0, E.RGBA, E.UNSIGNED_BYTE, None)
        gl.texParameteri(E.TEXTURE_2D, E.TEXTURE_MIN_FILTER, E.LINEAR)
        depth = gl.createRenderbuffer()
        gl.bindRenderbuffer(E.RENDERBUFFER, depth)
        gl.renderbufferStorage(E.RENDERBUFFER, E.DEPTH_COMPONENT16, RTT_SIZE, RTT_SIZE)
        self.fbo = gl.createFramebuffer()
        gl.bindFramebuffer(E.FRAMEBUFFER, self.fbo)
        gl.framebufferTexture2D(E.FRAMEBUFFER, E.COLOR_ATTACHMENT0, E.TEXTURE_2D, self.texture, 0)
        gl.framebufferRenderbuffer(E.FRAMEBUFFER, E.DEPTH_ATTACHMENT, E.RENDERBUFFER, depth)
        gl.bindFramebuffer(E.FRAMEBUFFER, None)
        gl.disable(E.DITHER)

    def _buffer(self, data: np.ndarray) -> Any:
        buf = self.gl.createBuffer()
        self.gl.bindBuffer(E.ARRAY_BUFFER, buf)
        self.gl.bufferData(E.ARRAY_BUFFER, np.ascontiguousarray(data, np.float32), E.STATIC_DRAW)
        return buf

    def _attributes(self, program: Any, names: tuple[str, str], buffers: list[Any], sizes: tuple[int, int]) -> None:
        gl = self.gl
        for name, buf, n in zip(names, buffers, sizes):
            loc = gl.getAttribLocation(program, name)
            gl.bindBuffer(E.ARRAY_BUFFER, buf)
            gl.vertexAttribPointer(loc, n, E.FLOAT, False, 0, 0)
            gl.enableVertexAttribArray(loc)

    def frame(self, angle: float) -> np.ndarray:
        gl = self.gl
        gl.bindFramebuffer(E.FRAMEBUFFER, self.fbo)
        gl.viewport(0, 0, RTT_SIZE, RTT_SIZE)
        gl.enable(E.DEPTH_TEST)
        gl.clearColor(0.05, 0.05, 0.05, 1.0)
        gl.clear(E.COLOR_BUFFER_BIT | E.DEPTH_BUFFER_BIT)
        gl.useProgram(self.cube)
        self._attributes(self.cube, ("vPosition", "vColor"), self.cube_buffers, (3, 4))
        gl.uniformMatrix4fv(gl.getUniformLocation(self.cube, "mvp"), False, _cube_mvp(angle).T.reshape(-1))
        gl.uniform1f(gl.getUniformLocation(self.cube, "pointSize"), 1.0)
        gl.drawArrays(E.TRIANGLES, 0, 36)
        gl.bindFramebuffer(E.FRAMEBUFFER, None)
        gl.disable(E.DEPTH_TEST)
        gl.viewport(0, 0, self.size, self.size)
        gl.clear(E.COLOR_BUFFER_BIT)
        gl.useProgram(self.quad)
        self._attributes(self.quad, ("vPosition", "vTex"), self.quad_buffers, (4, 4))
        gl.uniformMatrix4fv(gl.getUniformLocation(self.quad, "mvp"), False, np.eye(4, dtype=np.float32).reshape(-1))
        gl.bindTexture(E.TEXTURE_2D, self.texture)
        gl.uniform1i(gl.getUniformLocation(self.quad, "tex"), 0)
        gl.drawArrays(E.TRIANGLES, 0, 6)
        return tinygl.framebuffer(gl)


class _LlvmpipeRTT:
    """The same two passes through moderngl on llvmpipe, read back and converted to RGB565."""

    def __init__(self, ref: llvmpipe.Llvmpipe, size: int) -> None:
        import moderngl

        ctx = self.ctx = ref.ctx
        self.moderngl, self.ref, self.size = moderngl, ref, size
        self.cube = ctx.program(vertex_shader=S.COLOR.glsl_vertex, fragment_shader=S.COLOR.glsl_fragment)
        self.quad = ctx.program(vertex_shader=TEX2D.glsl_vertex, fragment_shader=TEX2D.glsl_fragment)
        pos, col = S.cube()
        self.cube_vao = ctx.vertex_array(self.cube, [(ctx.buffer(np.ascontiguousarray(pos, np.float32)), "3f",
                                                      "vPosition"),
                                                     (ctx.buffer(np.ascontiguousarray(col, np.float32)), "4f", "vColor")])
        self.quad_vao = ctx.vertex_array(self.quad, [(ctx.buffer(_SQUARE), "4f", "vPosition"),
                                                     (ctx.buffer(np.ascontiguousarray(_SQUARE_TEX)), "4f", "vTex")])
        self.texture = ctx.texture((RTT_SIZE, RTT_SIZE), 4)
        self.texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.fbo = ctx.framebuffer([self.texture], ctx.depth_renderbuffer((RTT_SIZE, RTT_SIZE)))
        self.panel = ref.target(size, size)

    def frame(self, angle: float) -> np.ndarray:
        ctx, mgl = self.ctx, self.moderngl
        self.fbo.use()
        ctx.enable(mgl.DEPTH_TEST)
        self.fbo.clear(0.05, 0.05, 0.05, 1.0, depth=1.0)
        self.cube["mvp"].write(np.ascontiguousarray(_cube_mvp(angle).T, np.float32).tobytes())
        self.cube["pointSize"].value = 1.0
        self.cube_vao.render(mgl.TRIANGLES)
        self.panel.use()
        ctx.disable(mgl.DEPTH_TEST)
        self.panel.clear(0.05, 0.05, 0.05, 1.0)
        self.quad["mvp"].write(np.eye(4, dtype=np.float32).tobytes())
        self.texture.use(0)
        self.quad["tex"].value = 0
        self.quad_vao.render(mgl.TRIANGLES)
        return llvmpipe.rgba8_to_rgb565(self.ref.read_pixels(0, 0, self.size, self.size))[::-1]


def run_render_to_texture(size: int, frames: int, warmup: int, ref: llvmpipe.Llvmpipe | None) -> dict:
    """Time the render_to_texture case on the three renderers (tinygl compiled, tinygl batch, llvmpipe),
    alternating frames; the JSON-ready result."""
    renderers = {"compiled": _TinyglRTT(size, True).frame, "batch": _TinyglRTT(size, False).frame}
    if ref is not None:
        renderers["llvmpipe"] = _LlvmpipeRTT(ref, size).frame
    times: dict[str, list[float]] = {k: [] for k in renderers}
    for i in range(frames + warmup):
        for name, frame in renderers.items():
            start = perf_counter()
            frame(3.0 * i)
            if i >= warmup:
                times[name].append(perf_counter() - start)

    def median(name: str) -> float | None:
        return round(statistics.median(times[name]) * 1000.0, 3) if times.get(name) else None

    def fastest(name: str) -> float | None:
        return round(min(times[name]) * 1000.0, 3) if times.get(name) else None

    tiny_ms, batch_ms, ref_ms = median("compiled"), median("batch"), median("llvmpipe")
    return {"case": "render_to_texture", "compiled_form": True, "tinygl_ms": tiny_ms, "tinygl_batch_ms": batch_ms,
            "llvmpipe_ms": ref_ms,
            "ratio": round(tiny_ms / ref_ms, 3) if ref_ms else None,
            "ratio_batch": round(batch_ms / ref_ms, 3) if ref_ms else None,
            "tinygl_min_ms": fastest("compiled"), "tinygl_batch_min_ms": fastest("batch"),
            "llvmpipe_min_ms": fastest("llvmpipe"),
            "frames": frames, "triangles": 12 + 2, "size": [size, size], "texture": [RTT_SIZE, RTT_SIZE],
            "loadavg_1min": round(os.getloadavg()[0], 2)}
