"""The whole machine on one page: what one gl.drawArrays / gl.drawElements does, stage by stage.

    draw(program, attributes, uniforms, mode, indices, state, fb)       # pipeline/draw.py
      kind, prims = assemble_primitives(mode, indices)  # 7 modes -> points/lines/triangles (P, 1|2|3) vertex ids
      verts = run_vertex_stage(program, ...)        # shader once per distinct vertex -> clip xyzw, varyings (N, K)
      prims = drop_invalid(prims, verts.valid)      # a NaN/inf position drops its primitives
      geo = clip_and_project(kind, ...)             # cut at -w <= x, y, z <= w; divide; viewport + depth range
      frags = rasterize_triangles(win, inv_w, ...)  # fixed point, llvmpipe's fill rule, perspective-correct weights
      shade_and_write(program, ..., frags, ...)     # interpolate varyings, fragment shader in batches,
        write_fragments(fb, frags, colors, keep, state)   # scissor, depth, blend, dither, mask, RGB565

The shader contract (tinygl.gl.program): a vertex shader maps attribute arrays (N, width) and
uniforms to clip positions (N, 4), a dict of varyings (N, k) and optionally "gl_PointSize" (N,); a
fragment shader maps interpolated varyings (M, k), uniforms and FragmentBuiltins (FragCoord (M, 4),
FrontFacing (M,), PointCoord (M, 2)) to colours (M, 4) in 0..1, optionally with a discard mask (M,).
Both work row by row, as GLSL does: a row's result may depend only on that row and the uniforms
(repeated vertices are shaded once, fragments in batches), and the arrays a shader receives are valid
during its call only (the fragment stage reuses them; copy what you keep).

Fill rule: a pixel centre exactly on an edge belongs to the primitive when it is a left edge or a lower horizontal
edge in window coordinates (y up) -- on the panel, row 0 at the top, the left and bottom edges. That is what
llvmpipe, the reference, does (the top-left rule in its y-down memory order, whose row 0 is window y = 0); see
``fixed.INCLUDE_LOWER_HORIZONTAL_EDGES``.

Fixed-point formats, the fill rule and depth quantization live in ``fixed``; the fixed-function
state a draw reads is ``state.RenderState``. docs/architecture.md follows one triangle through all of it.
"""
from tinygl.core.state import RenderState
from tinygl.pipeline.assemble import assemble_primitives, drop_invalid
from tinygl.pipeline.vertex import run_vertex_stage
from tinygl.pipeline.clip import clip_and_project
from tinygl.pipeline.raster import Fragments, rasterize_lines, rasterize_points, rasterize_triangles
from tinygl.pipeline.fragment import shade_and_write
from tinygl.pipeline.ops import clear, write_fragments
from tinygl.pipeline import draw  # the module: tinygl.pipeline.draw.draw is the entry point

__all__ = ["RenderState", "assemble_primitives", "drop_invalid", "run_vertex_stage", "clip_and_project", "Fragments",
           "rasterize_triangles", "rasterize_lines", "rasterize_points", "shade_and_write", "write_fragments",
           "clear", "draw"]
