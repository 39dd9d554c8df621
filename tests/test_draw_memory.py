"""Bounded memory per draw: a draw's primitives are rasterized and shaded in chunks of at most
raster.FRAGMENT_BUDGET estimated fragments, so peak memory does not grow with its fragment count, and an
allocation that still fails is OUT_OF_MEMORY in getError."""
from __future__ import annotations

import tracemalloc

import numpy as np

import tinygl
from gl_helpers import array_buffer, pass_program
from tinygl.pipeline import raster

# 3,000 triangles of about 1/20 of a 240x240 panel each: ~7.8 million fragments of overdraw, which as one
# batch of fragment arrays (about 60 bytes each) would take about 470 MB.
TRIANGLES = 3_000
# The stated bound: the overdraw's peak may exceed that of the same vertices drawn as specks (same vertex
# stage, attribute decoding and clipping, next to no fragments) by at most this many bytes -- one chunk of
# FRAGMENT_BUDGET fragments plus the shader's batch buffers -- instead of growing with the fragment count.
FRAGMENT_PEAK_BOUND = 40 * 2**20


def overdraw_context(scale: float):
    gl = tinygl.create_context(240, 240)
    prog = pass_program(gl)
    rng = np.random.default_rng(7)
    centres = rng.uniform(-0.8, 0.8, (TRIANGLES, 1, 2))
    corners = scale * np.array([[-1.0, -1.0], [1.0, -1.0], [0.0, 1.0]])
    pos = np.concatenate([centres + corners, np.zeros((TRIANGLES, 3, 1)), np.ones((TRIANGLES, 3, 1))], axis=2)
    colors = np.repeat(rng.uniform(0, 1, (TRIANGLES, 1, 4)), 3, axis=1)
    for name, data in (("vPosition", pos), ("vColor", colors)):
        array_buffer(gl, data.astype(np.float32).reshape(-1, 4))
        loc = gl.getAttribLocation(prog, name)
        gl.vertexAttribPointer(loc, 4, gl.FLOAT, False, 0, 0)
        gl.enableVertexAttribArray(loc)
    return gl


def draw_peak(scale: float) -> tuple[int, int]:
    """(peak bytes allocated during the draw, covered pixels) for TRIANGLES triangles of the given size."""
    gl = overdraw_context(scale)
    gl.drawArrays(gl.TRIANGLES, 0, 3)  # compile and warm every cache outside the measurement
    tracemalloc.start()
    gl.drawArrays(gl.TRIANGLES, 0, 3 * TRIANGLES)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert gl.getError() == gl.NO_ERROR
    return peak, int(np.count_nonzero(tinygl.framebuffer(gl)))


def test_overdraw_peak_memory_does_not_grow_with_fragments():
    speck_peak, speck_pixels = draw_peak(0.001)
    big_peak, big_pixels = draw_peak(0.3)
    assert big_pixels > 0.9 * 240 * 240 and speck_pixels < 0.1 * 240 * 240  # both drew
    assert big_peak - speck_peak < FRAGMENT_PEAK_BOUND, (big_peak / 2**20, speck_peak / 2**20)


def test_chunks_cover_all_primitives_in_order_within_the_budget():
    win = np.zeros((30, 3))
    win[:, 0] = np.tile([0, 100, 0], 10)
    win[:, 1] = np.tile([0, 0, 100], 10)
    prims = np.arange(30).reshape(10, 3)
    chunks = raster.primitive_chunks("triangles", win, prims, None, 240, 240, budget=25_000)
    assert chunks[0][0] == 0 and chunks[-1][1] == 10
    assert all(a[1] == b[0] for a, b in zip(chunks, chunks[1:]))
    assert all(hi - lo <= 3 for lo, hi in chunks)  # 102 * 102 = 10404 estimated fragments each: 2 (+1) per chunk
    assert raster.primitive_chunks("triangles", win, prims, None, 240, 240) == [(0, 10)]


def test_memory_error_becomes_out_of_memory(monkeypatch):
    gl = overdraw_context(0.3)

    def fail(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr("tinygl.pipeline.draw.shade_and_write", fail)
    gl.drawArrays(gl.TRIANGLES, 0, 3)
    assert gl.getError() == gl.OUT_OF_MEMORY
