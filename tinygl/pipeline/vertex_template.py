"""Source text of one program's compiled vertex stage; tinygl.pipeline.fused copies it below fused_template.py.

Never imported as it is: the generated header binds ``vertex_main``, ``vs_uniforms``, ``vs_attributes``,
``store_varyings`` and ``CACHE``. One loop over the distinct vertices does what the batch path does in four
numpy passes, with the same arithmetic: the shader, the validity test, gl_Position rounded to float32 and
clip.project_vertex (the divide, the fused viewport transform, the depth range, the inside test).
"""
# ruff: noqa: F821 - the names above come from the generated header
import numpy as np
from numba import njit

from tinygl.pipeline.clip import project_vertex


@njit(cache=CACHE)
def vertex_stage(table, uarr, view, max_coord, position, varyings, win, inv_w, inside, valid):
    """The vertex shader over rows of table (N, A), each result projected for the viewport ``view``
    (Viewport.kernel_params()). Writes the float32-rounded clip positions (N, 4), the packed varyings (N, K),
    window xyz (N, 3), 1/w (N,), inside (N,) and valid (N,: every |coordinate| <= max_coord, before rounding);
    returns how many vertices are outside some clip plane and how many are invalid."""
    u = vs_uniforms(uarr)
    outside = 0
    invalid = 0
    for i in range(position.shape[0]):
        p, out = vertex_main(vs_attributes(table, i), u)
        store_varyings(varyings, i, out)
        x, y, z, w = np.float64(p[0]), np.float64(p[1]), np.float64(p[2]), np.float64(p[3])
        ok = abs(x) <= max_coord and abs(y) <= max_coord and abs(z) <= max_coord and abs(w) <= max_coord
        valid[i] = ok
        if not ok:
            invalid += 1
        x, y = np.float64(np.float32(x)), np.float64(np.float32(y))
        z, w = np.float64(np.float32(z)), np.float64(np.float32(w))
        position[i, 0], position[i, 1], position[i, 2], position[i, 3] = x, y, z, w
        win[i, 0], win[i, 1], win[i, 2], inv_w[i], ins = project_vertex(x, y, z, w, view, True)
        inside[i] = ins
        if not ins:
            outside += 1
    return outside, invalid
