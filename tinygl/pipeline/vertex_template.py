"""Source text of one program's compiled vertex stage and whole triangle draw; tinygl.pipeline.fused copies it below
fused_template.py.

Never imported as it is: fused_template.py's ``run_vertices`` (the program's vertex shader over the distinct
vertices) is the program's own compiled code; the rest of what the batch path does in numpy passes with the same
arithmetic (the validity test, gl_Position rounded to float32, clip.project_vertex) is
fused_raster.project_vertices. ``draw_program`` is a whole draw of triangles in one call from Python: the vertex
stage, dropping primitives with invalid vertices, clipping (only when a vertex is outside: clip.clip_project_triangles,
compiled once for every program and called through its address) and fused_template's draw_triangles.
"""
# ruff: noqa: F821 - the names above come from the generated header and fused_template.py
from tinygl.pipeline.assemble import valid_primitives
from tinygl.pipeline.clip import clip_project_at
from tinygl.pipeline.fused_raster import project_vertices


@njit(cache=CACHE, no_cfunc_wrapper=True)
def vertex_stage(table, uarr, view, max_coord, position, varyings, win, inv_w, inside, valid):
    """The vertex shader over rows of table (N, A), each result projected for the viewport ``view``
    (Viewport.kernel_params()). Writes the float32-rounded clip positions (N, 4), the packed varyings (N, K),
    window xyz (N, 3), 1/w (N,), inside (N,) and valid (N,: every |coordinate| <= max_coord, before rounding);
    returns how many vertices are outside some clip plane and how many are invalid."""
    run_vertices(table, uarr, position, varyings)
    return project_vertices(position, view, max_coord, win, inv_w, inside, valid)


@njit(cache=CACHE, no_cfunc_wrapper=True)
def draw_program(uarr, raster, shader, clipper, table, prims, view, max_coord, planes, params, offsets, ops,
                 color565, color8, depth, stencil, info):
    """One draw of triangles prims (T, 3), rows of the attribute table (N, A), from the vertex shader to the stored
    pixels: vertex_stage into arrays of its own, the primitives using an invalid vertex dropped, clipping when a
    vertex is outside (at address ``clipper``; ``planes``: Viewport.clip_planes() as float32), then draw_triangles
    with the rasterizer at ``raster`` and the row shader at ``shader`` (fused.triangle_params' params, offsets; the
    ops codes; the target's planes). Returns how many kept fragments had a NaN colour."""
    n = table.shape[0]
    position, varyings = np.empty((n, 4)), np.empty((n, VARYING_WIDTH))
    win, inv_w = np.empty((n, 3)), np.empty(n)
    inside, valid = np.empty(n, np.bool_), np.empty(n, np.bool_)
    outside, invalid = vertex_stage(table, uarr, view, max_coord, position, varyings, win, inv_w, inside, valid)
    if invalid:
        prims = valid_primitives(prims, valid)
    if outside:
        win, inv_w, varyings, prims = clip_project_at(clipper)(position, varyings, prims, inside, win, inv_w, planes,
                                                               view)
    if prims.shape[0] == 0:
        return 0
    return draw_triangles(raster, shader, win, inv_w, varyings, prims, params, offsets, ops, color565, color8, depth,
                          stencil, info, uarr)
