"""Primitive assembly (OpenGL ES 2.0 section 2.6.1): the seven modes turned into index tables.

Every mode becomes one of three kinds — points (P,1), lines (L,2) or triangles (T,3) — of vertex
ids, built with numpy index arithmetic (no per-primitive loop). Incomplete trailing primitives
are ignored, as GL requires.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from tinygl.core import enums as E

POINTS, LINES, TRIANGLES = "points", "lines", "triangles"

# Number of vertices of each kind's primitives.
KIND_VERTICES = {POINTS: 1, LINES: 2, TRIANGLES: 3}

MODE_KIND = {
    E.POINTS: POINTS,
    E.LINES: LINES, E.LINE_LOOP: LINES, E.LINE_STRIP: LINES,
    E.TRIANGLES: TRIANGLES, E.TRIANGLE_STRIP: TRIANGLES, E.TRIANGLE_FAN: TRIANGLES,
}


def primitive_table(mode: int, count: int) -> np.ndarray:
    """Positions in the index stream (0..count-1) of each primitive's vertices, shape (P, k).

    TRIANGLE_STRIP alternates winding as GL does: triangle i is (i, i+1, i+2) for even i and
    (i+1, i, i+2) for odd i, so every triangle of a strip faces the same way.
    """
    if mode not in MODE_KIND:
        raise ValueError(f"unknown primitive mode {mode:#06x}")
    n = int(count)
    k = KIND_VERTICES[MODE_KIND[mode]]
    if mode == E.POINTS:
        return np.arange(n, dtype=np.int64).reshape(n, 1)
    if mode == E.LINES:
        m = n // 2
        return np.arange(2 * m, dtype=np.int64).reshape(m, 2)
    if mode == E.TRIANGLES:
        m = n // 3
        return np.arange(3 * m, dtype=np.int64).reshape(m, 3)
    if mode in (E.LINE_STRIP, E.LINE_LOOP):
        if n < 2:
            return np.empty((0, k), dtype=np.int64)
        start = np.arange(n - 1, dtype=np.int64)
        table = np.stack([start, start + 1], axis=1)
        if mode == E.LINE_LOOP:
            table = np.concatenate([table, np.array([[n - 1, 0]], dtype=np.int64)])
        return table
    if n < 3:
        return np.empty((0, k), dtype=np.int64)
    i = np.arange(n - 2, dtype=np.int64)
    if mode == E.TRIANGLE_FAN:
        return np.stack([np.zeros_like(i), i + 1, i + 2], axis=1)
    odd = i & 1
    return np.stack([i + odd, i + 1 - odd, i + 2], axis=1)


def assemble_primitives(mode: int, indices: np.ndarray) -> tuple[str, np.ndarray]:
    """Split the primitive stream ``indices`` (vertex ids, in draw order) into primitives of ``mode``.

    Returns ``(kind, prims)`` with kind one of POINTS/LINES/TRIANGLES and prims (P, 1|2|3) int64
    vertex ids, in primitive order.
    """
    indices = np.asarray(indices, dtype=np.int64).reshape(-1)
    kind = MODE_KIND.get(mode)
    if mode in (E.POINTS, E.LINES, E.TRIANGLES):      # consecutive groups: a view, no gather
        k = KIND_VERTICES[kind]
        m = indices.shape[0] // k
        return kind, indices[:m * k].reshape(m, k)
    return kind, indices[primitive_table(mode, indices.shape[0])]


def drop_invalid(prims: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """Remove every primitive that uses a vertex flagged invalid (NaN/inf position), keeping order."""
    if valid.all():
        return prims
    return prims[valid[prims].all(axis=1)]


@njit(cache=True)
def valid_primitives(prims, valid):
    """drop_invalid in compiled code (the fused draw's): a new (P', k) array of the primitives whose vertices are all
    valid, in order."""
    keep = np.empty(prims.shape[0], np.bool_)
    count = 0
    for t in range(prims.shape[0]):
        ok = True
        for k in range(prims.shape[1]):
            ok = ok and valid[prims[t, k]]
        keep[t] = ok
        count += ok
    out = np.empty((count, prims.shape[1]), np.int64)
    row = 0
    for t in range(prims.shape[0]):
        if keep[t]:
            out[row] = prims[t]
            row += 1
    return out
