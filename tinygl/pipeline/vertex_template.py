"""Source text of one program's compiled vertex stage; tinygl.pipeline.fused copies it below fused_template.py.

Never imported as it is: fused_template.py's ``run_vertices`` (the program's vertex shader, inlined, over the
distinct vertices) is the program's own compiled code; the rest of what the batch path does in numpy passes with the
same arithmetic (the validity test, gl_Position rounded to float32, clip.project_vertex) is
fused_raster.project_vertices, compiled once for every program. A whole draw of triangles is one call of
``draw_program``, which hands the uniforms to fused_draw.draw_program (compiled once for every program).
"""
# ruff: noqa: F821 - the names above come from the generated header and fused_template.py
from tinygl.pipeline.fused_draw import draw_program_at
from tinygl.pipeline.fused_raster import project_vertices


def vertex_stage(table, uarr, view, max_coord, position, varyings, win, inv_w, inside, valid):
    """The vertex shader over rows of table (N, A), each result projected for the viewport ``view``
    (Viewport.kernel_params()). Writes the float32-rounded clip positions (N, 4), the packed varyings (N, K),
    window xyz (N, 3), 1/w (N,), inside (N,) and valid (N,: every |coordinate| <= max_coord, before rounding);
    returns how many vertices are outside some clip plane and how many are invalid."""
    run_vertices(table, uarr, position, varyings)
    return project_vertices(position, view, max_coord, win, inv_w, inside, valid)


@njit(cache=CACHE, no_cfunc_wrapper=True)
def run_vertices_from(table, uniforms, position, varyings):
    """run_vertices with the uniforms behind a pointer (fused_draw.RUN_VERTICES), as fused_draw.draw_program calls
    it."""
    run_vertices(table, unstash(uniforms, UARR), position, varyings)


@njit(cache=CACHE, no_cfunc_wrapper=True)
def draw_program(uarr, drawer, vertices, raster, shader, width, table, prims, view, max_coord, planes, params,
                 offsets, ops, color565, color8, depth, stencil, info):
    """One draw of triangles: fused_draw.draw_program (at address ``drawer``) with a pointer to the uniforms, this
    module's run_vertices_from (at ``vertices``) and row shader (at ``shader``). Returns the NaN colour count."""
    return draw_program_at(drawer)(vertices, raster, shader, stash(uarr, UARR), width, table, prims, view, max_coord,
                                   planes, params, offsets, ops, color565, color8, depth, stencil, info)
