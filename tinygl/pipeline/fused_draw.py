"""A whole draw of triangles by a program whose shaders are both compiled, compiled once for every program.

``draw_program`` runs what the batch path does in separate steps, in one compiled call: the program's vertex shader
(its module's ``run_vertices_from``, called through its address with the uniforms behind an untyped pointer:
tinygl.pipeline.fused_calls), fused_raster.project_vertices, dropping the primitives that use an invalid vertex,
clipping when some vertex is outside (clip.clip_project_triangles) — together ``prepare`` —, then
fused_raster.draw_rows with the program's row shader. ``draw_banded``, of the same signature, is that call for a
context with band threads: ``prepare`` once, the rows cut into bands (band_threads.split_bands), and the bands drawn
on the threads (band_threads.run_bands), or the draw whole when it stays one band. A program's module only adds a
small entry that hands its uniforms over (vertex_template.py), so a new program compiles no more than its shaders:
this code, and the clipping it links, is compiled and cached once.
"""
from __future__ import annotations

import numpy as np
from numba import njit, types

from tinygl.pipeline.assemble import valid_primitives
from tinygl.pipeline.band_threads import P_BANDS, run_bands, split_bands
from tinygl.pipeline.clip import clip_project_triangles
from tinygl.pipeline.fused_calls import function_at
from tinygl.pipeline.fused_raster import draw_rows_at, project_vertices

_F64_2D = types.float64[:, ::1]
# A program's vertex stage (vertex_template.run_vertices_from): (attribute table (N, A), uniforms pointer, clip
# positions out (N, 4), varyings out (N, K)).
RUN_VERTICES = types.none(_F64_2D, types.voidptr, _F64_2D, _F64_2D)
_vertices_at = function_at(RUN_VERTICES)
# draw_program: (vertex stage address, draw_rows address, row shader address, uniforms pointer, varying width K,
# attribute table, triangles (T, 3), the viewport's kernel_params, vertex.MAX_CLIP_COORD, its clip planes as float32,
# triangle params, offsets, ops codes, the target's kernel_args) -> NaN colour count. draw_banded: the same, its
# params one longer (band_threads.P_BANDS: how many bands).
DRAW_PROGRAM = types.int64(types.int64, types.int64, types.int64, types.voidptr, types.int64, _F64_2D,
                           types.int64[:, ::1], types.UniTuple(types.float64, 10), types.float64,
                           types.float32[:, ::1], types.int64[::1], types.float64[::1], types.int64[::1],
                           types.uint16[:, ::1], types.uint8[:, :, ::1], types.uint16[:, ::1], types.uint8[:, ::1],
                           types.int64[::1])
# draw_program_at(address)(...): draw_program (or draw_banded) called through its address (a program's module calls
# it so)
draw_program_at = function_at(DRAW_PROGRAM)


@njit(cache=True)
def prepare(vertices, uniforms, width, table, prims, view, max_coord, planes):
    """The vertex shader (at address ``vertices``) over the rows of the attribute table (N, A), projected, the
    triangles prims (T, 3) using an invalid vertex dropped and the rest clipped: (win, inv_w, varyings, prims) as
    draw_rows takes them (the vertex tables in arrays of this call)."""
    n = table.shape[0]
    position, varyings = np.empty((n, 4)), np.empty((n, width))
    win, inv_w = np.empty((n, 3)), np.empty(n)
    inside, valid = np.empty(n, np.bool_), np.empty(n, np.bool_)
    _vertices_at(vertices)(table, uniforms, position, varyings)
    outside, invalid = project_vertices(position, view, max_coord, win, inv_w, inside, valid)
    if invalid:
        prims = valid_primitives(prims, valid)
    if outside:
        win, inv_w, varyings, prims = clip_project_triangles(position, varyings, prims, inside, win, inv_w, planes,
                                                             view)
    return win, inv_w, varyings, prims


@njit(cache=True)
def draw_program(vertices, raster, shader, uniforms, width, table, prims, view, max_coord, planes, params, offsets,
                 ops, color565, color8, depth, stencil, info):
    """Triangles prims (T, 3), rows of the attribute table (N, A), from the vertex shader to the stored pixels
    (see the module's docstring). Returns how many kept fragments had a NaN colour."""
    win, inv_w, varyings, prims = prepare(vertices, uniforms, width, table, prims, view, max_coord, planes)
    if prims.shape[0] == 0:
        return 0
    return draw_rows_at(raster)(shader, uniforms, win, inv_w, varyings, prims, params, offsets, ops, color565, color8,
                                depth, stencil, info)


@njit(cache=True)
def draw_banded(vertices, raster, shader, uniforms, width, table, prims, view, max_coord, planes, params, offsets,
                ops, color565, color8, depth, stencil, info):
    """draw_program on band threads: prepared once, the clip rectangle's rows (params[1:4:2]) cut into at most
    params[P_BANDS] bands, each drawn by the calling thread's band_threads.bands_job; drawn whole (as draw_program)
    when the draw stays one band. Returns the NaN colour count, -1 when the bands' job raised."""
    win, inv_w, varyings, prims = prepare(vertices, uniforms, width, table, prims, view, max_coord, planes)
    if prims.shape[0] == 0:
        return 0
    edges, out, counts = split_bands(win, prims, params[1], params[3], params[P_BANDS])
    if edges.shape[0] > 2:
        return run_bands(win, inv_w, varyings, edges, out, counts)
    return draw_rows_at(raster)(shader, uniforms, win, inv_w, varyings, prims, params, offsets, ops, color565, color8,
                                depth, stencil, info)
