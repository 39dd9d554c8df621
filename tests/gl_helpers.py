"""Shared helpers for the tinygl.gl tests: a recording stand-in for the pipeline and a small pass-through program."""
from __future__ import annotations

import sys
import types

import numpy as np
import pytest

import tinygl
from tinygl import fragment_shader, vertex_shader


class PipelineRecorder:
    """Replaces tinygl.pipeline.draw.draw and tinygl.pipeline.ops.clear, recording each call's arguments."""

    def __init__(self) -> None:
        self.draws: list[dict] = []
        self.clears: list[dict] = []

    def draw(self, program, attributes, uniforms, mode, indices, state, fb, context=None) -> None:
        self.draws.append(dict(program=program, attributes=attributes, uniforms=uniforms, mode=mode,
                               indices=np.array(indices), state=state, fb=fb))

    def clear(self, fb, state, color, depth, stencil=None) -> None:
        self.clears.append(dict(fb=fb, state=state, color=color, depth=depth, stencil=stencil))


@pytest.fixture
def recorder(monkeypatch: pytest.MonkeyPatch) -> PipelineRecorder:
    """The context's calls into the pipeline go to a PipelineRecorder for the test's duration."""
    rec = PipelineRecorder()
    monkeypatch.setitem(sys.modules, "tinygl.pipeline.draw", types.SimpleNamespace(draw=rec.draw,
                                                                                      DrawContext=types.SimpleNamespace))
    monkeypatch.setitem(sys.modules, "tinygl.pipeline.ops", types.SimpleNamespace(clear=rec.clear))
    return rec


@vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4"}, uniforms={"theta": "float"},
               varyings={"fColor": "vec4"})
def pass_vshader(a, u):
    """Pass position and colour through (the book's chapter 2 colour gasket shader)."""
    return a["vPosition"], {"fColor": a["vColor"]}


@fragment_shader(varyings={"fColor": "vec4"})
def pass_fshader(v, u, b):
    """gl_FragColor = fColor."""
    return v["fColor"]


def pass_program(gl):
    """A linked pass-through program, made current."""
    program = tinygl.create_program(gl, pass_vshader, pass_fshader)
    gl.useProgram(program)
    return program


def array_buffer(gl, data: np.ndarray):
    """A new ARRAY_BUFFER holding data, left bound."""
    buf = gl.createBuffer()
    gl.bindBuffer(gl.ARRAY_BUFFER, buf)
    gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW)
    return buf
