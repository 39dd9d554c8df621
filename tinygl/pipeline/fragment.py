"""Fragment stage: interpolate varyings at each fragment, run the fragment shader in batches, write the results.

Varyings are interpolated with the rasterizer's perspective-correct weights (Fragments.bary) as
explicit sums w0*v0 + w1*v1 + w2*v2 in a fixed order (no BLAS, no fastmath), so the bits never
depend on the machine or on whether numba compiled the loop.
"""
from __future__ import annotations

import threading
from time import perf_counter
from typing import TYPE_CHECKING, Callable

import numpy as np
from numba import njit

from tinygl.core.builtins import FragmentBuiltins
from tinygl.pipeline.ops import write_fragments
from tinygl.pipeline.raster import Fragments
from tinygl.core.state import RenderState
from tinygl.pipeline.vertex import unpack_varyings

if TYPE_CHECKING:
    from tinygl.core.targets import RenderTarget
    from tinygl.gl.program import Program

# Fragments shaded per call of the fragment shader: large enough to amortise Python overhead,
# small enough to bound the memory of a full-screen draw.
BATCH_FRAGMENTS = 65536


# The shader's input arrays are views of per-thread buffers, reused batch after batch and draw after
# draw: fresh 2-4 MB arrays per batch cost a page fault per 4 KB (about 0.5 ms per full batch). As in
# GLSL, a shader's inputs are valid during its call only.
_SCRATCH = threading.local()
_ZEROS2 = np.zeros(2)


def _scratch(name: str, rows: int, width: int) -> np.ndarray:
    """A reusable (rows, width) float64 array of this thread (contents undefined)."""
    pool = _SCRATCH.__dict__
    buf = pool.get((name, width))
    if buf is None or buf.shape[0] < rows:
        buf = np.empty((max(rows, 1024), width))
        pool[(name, width)] = buf
    return buf[:rows]


@njit(cache=True)
def _fragment_inputs(table, prims, prim, bary, x, y, z, w, lo, hi, values, coord):
    """Fragments lo..hi-1 into values (hi-lo, K) and coord (hi-lo, 4): packed varyings
    sum_j bary[m, j] * table[prims[prim[m], j]] (summed left to right; points copy their vertex) and
    gl_FragCoord (x + 0.5, y + 0.5, z, w). An output with no rows is skipped (FragCoord is built on demand)."""
    k = prims.shape[1]
    width = table.shape[1] if values.shape[0] > 0 else 0
    with_coord = coord.shape[0] > 0
    for m in range(lo, hi):
        r = m - lo
        p = prim[m]
        i0 = prims[p, 0]
        if k == 1:
            for c in range(width):
                values[r, c] = table[i0, c]
        elif k == 2:
            i1 = prims[p, 1]
            b0, b1 = bary[m, 0], bary[m, 1]
            for c in range(width):
                values[r, c] = b0 * table[i0, c] + b1 * table[i1, c]
        else:
            i1, i2 = prims[p, 1], prims[p, 2]
            b0, b1, b2 = bary[m, 0], bary[m, 1], bary[m, 2]
            for c in range(width):
                values[r, c] = (b0 * table[i0, c] + b1 * table[i1, c]) + b2 * table[i2, c]
        if with_coord:
            coord[r, 0] = x[m] + 0.5
            coord[r, 1] = y[m] + 0.5
            coord[r, 2] = z[m]
            coord[r, 3] = w[m]


_NO_ROWS = np.empty((0, 4))


class _Builtins(FragmentBuiltins):
    """FragmentBuiltins whose gl_FragCoord is built when the shader first reads it: most shaders never do, and
    writing it costs a quarter of the fragment inputs (32 bytes per fragment)."""

    def __init__(self, varyings: np.ndarray, prims: np.ndarray, frags: Fragments, lo: int, hi: int,
                 point_coord: np.ndarray) -> None:
        self.FrontFacing = frags.front_facing[lo:hi]
        self.PointCoord = point_coord
        self._source = (varyings, prims, frags, lo, hi)
        self._coord: np.ndarray | None = None

    @property
    def FragCoord(self) -> np.ndarray:  # type: ignore[override]
        if self._coord is None:
            varyings, prims, frags, lo, hi = self._source
            self._coord = _scratch("FragCoord", hi - lo, 4)
            _fragment_inputs(varyings, prims, frags.prim, frags.bary, frags.x, frags.y, frags.frag_z, frags.frag_w,
                             lo, hi, _NO_ROWS, self._coord)
        return self._coord


def fragment_inputs(varyings: np.ndarray, prims: np.ndarray, frags: Fragments, lo: int,
                    hi: int) -> tuple[np.ndarray, FragmentBuiltins]:
    """Packed varyings (hi-lo, K) and FragmentBuiltins of fragments lo..hi-1.

    ``varyings`` is the (N, K) vertex table, ``prims`` (P, k) the vertex ids of each primitive; each
    fragment weights its primitive's vertex values by Fragments.bary (points: their vertex's value).
    gl_FragCoord = (x + 0.5, y + 0.5, z, 1/w) in window coordinates (bottom-left origin), computed on first read.
    """
    values = _scratch("varyings", hi - lo, varyings.shape[1])
    _fragment_inputs(varyings, prims, frags.prim, frags.bary, frags.x, frags.y, frags.frag_z, frags.frag_w, lo, hi,
                     values, _NO_ROWS)
    # gl_PointCoord is undefined outside points: read-only zeros, without allocating them.
    pc = frags.point_coord[lo:hi] if frags.point_coord is not None else np.broadcast_to(_ZEROS2, (hi - lo, 2))
    return values, _Builtins(varyings, prims, frags, lo, hi, pc)


def slice_fragments(frags: Fragments, lo: int, hi: int) -> Fragments:
    """Fragments lo..hi-1 (views, no copies)."""
    pc = None if frags.point_coord is None else frags.point_coord[lo:hi]
    return Fragments(frags.x[lo:hi], frags.y[lo:hi], frags.depth[lo:hi], frags.prim[lo:hi], frags.bary[lo:hi],
                     frags.frag_z[lo:hi], frags.frag_w[lo:hi], frags.front_facing[lo:hi], pc)


def shade_and_write(program: Program, uniforms: dict, varyings: np.ndarray, prims: np.ndarray, frags: Fragments,
                    state: RenderState, fb: RenderTarget, timer: Callable[[str, float], None] | None = None) -> None:
    """Run the fragment shader over all fragments (in batches, in order) and hand each batch to ops.

    ``timer`` (optional) is called as ``timer(stage_name, seconds)`` to account shader and ops time.
    """
    m = frags.x.shape[0]
    layout = program.varying_layout
    for lo in range(0, m, BATCH_FRAGMENTS):
        hi = min(lo + BATCH_FRAGMENTS, m)
        t0 = perf_counter() if timer else 0.0
        batch = frags if (lo == 0 and hi == m) else slice_fragments(frags, lo, hi)
        values, builtins = fragment_inputs(varyings, prims, frags, lo, hi)
        colors, discard = program.run_fragment(unpack_varyings(layout, values), uniforms, builtins)
        t1 = perf_counter() if timer else 0.0
        write_fragments(fb, batch, colors, None if discard is None else ~discard, state)
        if timer:
            timer("fragment", t1 - t0)
            timer("ops", perf_counter() - t1)
