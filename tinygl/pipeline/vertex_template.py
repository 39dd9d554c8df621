"""Source text of one program's compiled vertex stage; tinygl.pipeline.fused copies it below fused_template.py.

Never imported as it is: fused_template.py's ``run_vertices`` (the program's vertex shader over the distinct
vertices) is the program's own compiled code; the rest of what the batch path does in numpy passes with the same
arithmetic (the validity test, gl_Position rounded to float32, clip.project_vertex) is
fused_raster.project_vertices, compiled once for every program.
"""
# ruff: noqa: F821 - the names above come from the generated header and fused_template.py
from tinygl.pipeline.fused_raster import project_vertices


def vertex_stage(table, uarr, view, max_coord, position, varyings, win, inv_w, inside, valid):
    """The vertex shader over rows of table (N, A), each result projected for the viewport ``view``
    (Viewport.kernel_params()). Writes the float32-rounded clip positions (N, 4), the packed varyings (N, K),
    window xyz (N, 3), 1/w (N,), inside (N,) and valid (N,: every |coordinate| <= max_coord, before rounding);
    returns how many vertices are outside some clip plane and how many are invalid."""
    run_vertices(table, uarr, position, varyings)
    return project_vertices(position, view, max_coord, win, inv_w, inside, valid)
