"""Frames drawn as an animated book program draws them, on tinygl and on llvmpipe, for bench/raster.py --model.

A program sets its state, links its program and uploads its geometry once; each frame it then sets the uniforms
that changed, clears, draws and takes the panel-ready frame: tinygl's RGB565 array as it is, llvmpipe's
glReadPixels and the conversion to RGB565 (row 0 at the top). The harness's ``render`` instead sets a scene's
whole state twice a frame (before its clear and before its draw, about 50 calls), looks up every location, sets
every uniform, re-points and enables the attribute arrays, and copies tinygl's frame: costs a program does not pay.
An animation is a list of scenes of one clear and one draw each that differ in their uniforms only (the frames).
(Texture uploads and the harness's other set-up happen once, in the first frame's binding.)
"""
from __future__ import annotations

from typing import Any

import numpy as np

import tinygl
from reference import llvmpipe
from reference import scenes as S
from tinygl.core import enums as E


def _clear_and_draw(scenes: list[S.Scene]) -> tuple[S.Clear, S.Draw]:
    """The first scene's clear and draw; ValueError unless every scene is such a pair that differs in uniforms only,
    whose clear runs under what the draw's state sets for it (so the state is set once, before the first frame)."""
    clear, draw = scenes[0].steps
    if not clear.is_clear or draw.is_clear:
        raise ValueError("an animation is one clear and one draw a frame")
    for scene in scenes[1:]:
        c, d = scene.steps
        if (c != clear or d.shaders != draw.shaders or d.mode != draw.mode or d.state != draw.state
                or (d.first, d.count) != (draw.first, draw.count)
                or (d.indices is None) != (draw.indices is None)
                or (d.indices is not None and not np.array_equal(d.indices, draw.indices))
                or any(d.attributes[k] is not v and not np.array_equal(d.attributes[k], v)
                       for k, v in draw.attributes.items())):
            raise ValueError(f"{scene.name}: frames of an animation differ in their uniforms only")
    what_clear_uses = [(E.SCISSOR_TEST in s.enable, s.scissor, s.color_mask, s.depth_mask, s.stencil[0][6])
                       for s in (clear.state, draw.state)]
    if what_clear_uses[0] != what_clear_uses[1] or clear.stencil is not None:
        raise ValueError("the clear's scissor and masks must be the draw's")
    return clear, draw


def _changing(scenes: list[S.Scene], draw: S.Draw) -> list[str]:
    """The uniforms whose value is not the same in every frame (those a program sets each frame)."""
    return [name for name, value in draw.uniforms.items()
            if any(s.steps[1].uniforms[name] is not value and not np.array_equal(s.steps[1].uniforms[name], value)
                   for s in scenes[1:])]


class TinyglAnimation:
    """The frames of ``scenes`` on one tinygl context: :meth:`frame` sets frame i's changed uniforms (converted
    beforehand, as a program's Float32Array would be), clears, draws, and returns the context's RGB565 array."""

    def __init__(self, renderer: S.TinyglRenderer, scenes: list[S.Scene]) -> None:
        clear, draw = _clear_and_draw(scenes)
        w, h = scenes[0].width, scenes[0].height
        self.gl = gl = renderer.context(w, h)
        prog, _ = renderer.bind_draw(gl, draw, w, h)
        gl.clearColor(*clear.color)
        gl.clearDepth(clear.depth)
        self.bits = E.COLOR_BUFFER_BIT | E.DEPTH_BUFFER_BIT
        self.count = draw.vertex_count()
        self.mode, self.first, self.elements = draw.mode, draw.first, draw.indices is not None
        if self.elements:   # the element buffer, uploaded once
            gl.bindBuffer(E.ELEMENT_ARRAY_BUFFER, gl.createBuffer())
            gl.bufferData(E.ELEMENT_ARRAY_BUFFER, np.ascontiguousarray(draw.indices, dtype=np.uint16), E.STATIC_DRAW)
        types = draw.shaders.uniform_types
        changing = [(name, gl.getUniformLocation(prog, name)) for name in _changing(scenes, draw)]
        self.uniforms = [[S.uniform_call(gl, loc, types[name], s.steps[1].uniforms[name])
                          for name, loc in changing if loc is not None] for s in scenes]

    def frame(self, i: int) -> np.ndarray:
        """Draw frame ``i``; the panel's (H, W) uint16 RGB565 array, row 0 at the top."""
        gl = self.gl
        for setter, args in self.uniforms[i]:
            setter(*args)
        gl.clear(self.bits)
        if self.elements:
            gl.drawElements(self.mode, self.count, E.UNSIGNED_SHORT, 2 * self.first)
        else:
            gl.drawArrays(self.mode, self.first, self.count)
        return tinygl.framebuffer(gl)


class LlvmpipeAnimation:
    """The frames of ``scenes`` on llvmpipe: :meth:`frame` writes frame i's changed uniforms (bytes made
    beforehand), clears, draws through a vertex array made once, reads the frame back and converts it."""

    def __init__(self, ref: llvmpipe.Llvmpipe, scenes: list[S.Scene]) -> None:
        clear, draw = _clear_and_draw(scenes)
        w, h = scenes[0].width, scenes[0].height
        ref.render(scenes[0])  # the target bound, the program built, the clear colour and the draw's state set
        self.ref, self.width, self.height = ref, w, h
        self.prog = prog = ref.program(draw.shaders)
        content = [(ref.ctx.buffer(np.ascontiguousarray(data, dtype=np.float32).tobytes()), f"{data.shape[1]}f", name)
                   for name, data in draw.attributes.items() if name in prog]
        self.buffers = [buf for buf, _, _ in content]
        elements = None if draw.indices is None else ref.ctx.buffer(
            np.ascontiguousarray(draw.indices, dtype=np.uint16).tobytes())
        if elements is not None:
            self.buffers.append(elements)
        self.vao = ref.ctx.vertex_array(prog, content, elements, index_element_size=2)
        self.count, self.mode, self.first = draw.vertex_count(), draw.mode, draw.first
        self.bits = E.COLOR_BUFFER_BIT | E.DEPTH_BUFFER_BIT
        self.out = np.empty((h, w, 4), dtype=np.uint8)
        changing = [name for name in _changing(scenes, draw) if name in prog]
        self.uniforms = [[(prog[name], np.ascontiguousarray(
            np.asarray(s.steps[1].uniforms[name], dtype=np.float32).T).tobytes()) for name in changing]
            for s in scenes]

    def frame(self, i: int) -> np.ndarray:
        """Draw frame ``i``; its (H, W) uint16 RGB565 frame, row 0 at the top (as tinygl.framebuffer)."""
        gl = self.ref.gl
        for member, data in self.uniforms[i]:
            member.write(data)
        gl.Clear(self.bits)
        self.vao.render(mode=self.mode, vertices=self.count, first=self.first)
        gl.ReadPixels(0, 0, self.width, self.height, E.RGBA, E.UNSIGNED_BYTE, self.out.ctypes.data)
        return llvmpipe.rgba8_to_rgb565(self.out)[::-1].copy()

    def release(self) -> None:
        """Free the vertex array and buffers made for the animation."""
        self.vao.release()
        for buf in self.buffers:
            buf.release()
