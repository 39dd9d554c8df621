"""Implicit level of detail for compiled fragment shaders: a lookup's coordinates at its 2x2 quad's other pixels.

The batch form shades whole quads at once, so texture2D takes its LOD from the same lookup's coordinates at
the quad's TL, TR and BL pixels (sampler.quad_lods_2d; cube maps: sampler.pixel_lods_cube). A compiled shader
runs one fragment at a time, so the fused loop for textured programs (fused_quad_template.py) walks a triangle's
pixels quad by quad: before a quad's first fragment is shaded it runs the shader at those of TL, TR and BL whose
coordinates are not known yet in a *recording* run (each lookup stores its coordinate, the k-th lookup in slot k,
and returns (0, 0, 0, 1) without sampling), then runs it for each fragment of the quad (the *final* run), whose
k-th lookup computes its LOD from the recorded k-th coordinates with the batch form's formulas: the same bits.
When TL is the quad's first fragment, its final run records its own coordinates as it goes (its lookups are the
recording run's, with the real results), so only TR and BL need recording runs. A recording run is the shader
compiled a second time, with samplers whose ``recorder`` field is not None (tinygl.shaders.scalar_texture), so
what in it does not feed a lookup's coordinate is dead code there.

This is exact when a lookup's coordinate does not depend on an earlier lookup's result and every pixel of a
quad makes the same lookups in the same order. A final run at TR or BL (and at TL when it was recorded apart)
checks that its coordinates equal the recorded ones and counts a mismatch otherwise (a dependent texture read, or
lookups in non-uniform control flow, where GL leaves derivatives undefined); the draw then fails with a clear
error.

Every function here is a leaf over arrays that allocates nothing, so it runs without reference counting
(``_nrt=False``: numba's per-call counting of array arguments would cost more than the lookup). All the state
lives in two arrays a sampler value carries (``context``): ``ctx`` float64 (header below, with the key of the
triangle being drawn and its serial number in the draw, then one COLUMN block per quad column: which quad its
recordings are of, (triangle serial, quad row), and the three recorded lookup counts) and ``rec``
(MAX_LOOKUPS, slots, 3) float64, slot 4 * column + pixel (0 TL, 1 TR, 2 BL) holding the recorded coordinates and
slot 4 * column + 3 a 2D lookup's LOD for the whole quad (LOD, base width, base height; LOD NaN: not known),
computed once per quad (by BL's recording run, or TL's final run when that records): lookup-major, so a row of
quads' first lookups share a few kilobytes of cache.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from tinygl.pipeline.sampler import lod_2d

# ctx header (C_SLOT: the slot a run records into, -1 none; C_TRIANGLE: the key of the triangle being drawn,
# TRIANGLE_KEY floats: vertex rows, weight planes, vertex 1/w)
C_MODE, C_CALL, C_SLOT, C_BASE, C_ROLE, C_MISMATCH, C_OVERFLOW, C_ROW, C_PASS, C_SERIAL, C_TRIANGLE = range(11)
TRIANGLE_KEY = 15
HEADER = C_TRIANGLE + TRIANGLE_KEY
# per quad column: key (triangle serial, quad row) at 0, 1, recorded counts at 2..4
COLUMN = 5
COUNTS = 2
# C_MODE values: vertex shader (LOD 0, nothing recorded) or fragment shader; C_PASS values of the row form: its
# recording pass or its final one
MODE_VERTEX, MODE_RECORD, MODE_FINAL = 0.0, 1.0, 2.0
# rec slots per quad column: TL, TR, BL and the quad's 2D LOD
SLOTS = 4
# Lookups recorded per shader run; a shader making more fails with a clear error (C_OVERFLOW).
MAX_LOOKUPS = 32
# Rows of the row form (points, lines, the batch contract) handled per recording + final pass.
ROW_CHUNK = 4096


def new_context(columns: int, mode: float = MODE_FINAL) -> tuple[np.ndarray, np.ndarray]:
    """(ctx, rec) for ``columns`` quad columns (keys NaN: nothing recorded yet)."""
    ctx = np.full(HEADER + columns * COLUMN, np.nan)
    ctx[:C_TRIANGLE] = 0.0
    ctx[C_SLOT] = -1.0
    ctx[C_MODE] = mode
    return ctx, np.zeros((MAX_LOOKUPS, columns * SLOTS, 3))


def vertex_context() -> tuple[np.ndarray, np.ndarray]:
    """(ctx, rec) of a vertex shader's samplers: LOD 0, nothing recorded."""
    return new_context(0, MODE_VERTEX)


@njit(cache=True, _nrt=False, inline="always")
def record_lookup(ctx, rec, c0: float, c1: float, c2: float) -> int:
    """In a recording run, store the coordinate of this run's next lookup k in slot k of the run's pixel; returns
    the rec slot of the quad's LOD when the pixel is BL and k is recorded (it is reset there), else -1."""
    k = int(ctx[C_CALL])
    ctx[C_CALL] = k + 1
    slot = int(ctx[C_SLOT])
    if slot < 0:
        return -1
    if k >= rec.shape[0]:
        ctx[C_OVERFLOW] = 1.0
        return -1
    rec[k, slot, 0] = c0
    rec[k, slot, 1] = c1
    rec[k, slot, 2] = c2
    ctx[HEADER + (slot // SLOTS) * COLUMN + COUNTS + slot % SLOTS] = k + 1
    if slot % SLOTS != 2:
        return -1
    rec[k, slot + 1, 0] = np.nan
    return slot + 1


@njit(cache=True, _nrt=False, inline="always")
def record_lookup_2d(ctx, rec, levels, s: float, t: float) -> None:
    """record_lookup of a 2D lookup; at BL, with TL's and TR's k-th lookups recorded, also the quad's LOD (the
    value every pixel's quad_coordinates + sampler.lod_2d gives then) with the base level's size it holds for."""
    lod_slot = record_lookup(ctx, rec, s, t, 0.0)
    if lod_slot < 0:
        return
    k = int(ctx[C_CALL]) - 1
    counts = HEADER + (lod_slot // SLOTS) * COLUMN + COUNTS
    if k < ctx[counts] and k < ctx[counts + 1]:
        tl, tr = lod_slot - 3, lod_slot - 2
        s0, t0 = rec[k, tl, 0], rec[k, tl, 1]
        rec[k, lod_slot, 0] = lod_2d(levels, rec[k, tr, 0] - s0, rec[k, tr, 1] - t0, s - s0, t - t0)
        rec[k, lod_slot, 1] = levels[0, 1]
        rec[k, lod_slot, 2] = levels[0, 2]


@njit(cache=True, _nrt=False, inline="always")
def next_lookup(ctx, rec, c0: float, c1: float, c2: float) -> int:
    """In a final run, the number k of this run's next lookup, whose coordinate is (c0, c1, c2); when the run
    records (TL's, as its quad's first fragment: begin_final), the coordinate is stored as a recording run does."""
    if ctx[C_SLOT] >= 0.0:
        record_lookup(ctx, rec, c0, c1, c2)
        return int(ctx[C_CALL]) - 1
    k = int(ctx[C_CALL])
    ctx[C_CALL] = k + 1
    return k


@njit(cache=True, _nrt=False, inline="always")
def _same(a: float, b: float) -> bool:
    return a == b or (a != a and b != b)


@njit(cache=True, _nrt=False, inline="always")
def quad_coordinates(ctx, rec, k: int, c0: float, c1: float, c2: float):
    """In a final run, lookup k's coordinates at the quad's TL, TR and BL (this pixel's own where one recorded
    fewer lookups), as nine floats; counts a mismatch when this pixel is one of the three and differs from its
    recording."""
    base = int(ctx[C_BASE])
    role = int(ctx[C_ROLE])
    counts = HEADER + (base // SLOTS) * COLUMN + COUNTS
    if k >= rec.shape[0]:
        ctx[C_OVERFLOW] = 1.0
        return c0, c1, c2, c0, c1, c2, c0, c1, c2
    if role < 3:
        if not (k < ctx[counts + role] and _same(rec[k, base + role, 0], c0) and _same(rec[k, base + role, 1], c1)
                and _same(rec[k, base + role, 2], c2)):
            ctx[C_MISMATCH] += 1.0
    if k < ctx[counts]:
        a0, a1, a2 = rec[k, base, 0], rec[k, base, 1], rec[k, base, 2]
    else:
        a0, a1, a2 = c0, c1, c2
    if k < ctx[counts + 1]:
        b0, b1, b2 = rec[k, base + 1, 0], rec[k, base + 1, 1], rec[k, base + 1, 2]
    else:
        b0, b1, b2 = c0, c1, c2
    if k < ctx[counts + 2]:
        d0, d1, d2 = rec[k, base + 2, 0], rec[k, base + 2, 1], rec[k, base + 2, 2]
    else:
        d0, d1, d2 = c0, c1, c2
    return a0, a1, a2, b0, b1, b2, d0, d1, d2


@njit(cache=True, _nrt=False, inline="always")
def quad_lod_2d(ctx, rec, levels, k: int, s: float, t: float) -> float:
    """In a final run, 2D lookup k's LOD: the quad's, as BL's recording run computed it when it could (the
    mismatch check of quad_coordinates included), else from quad_coordinates (and noted as the quad's, for its
    other final runs, when this is TL's final run recording and TR and BL recorded lookup k)."""
    base = int(ctx[C_BASE])
    counts = HEADER + (base // SLOTS) * COLUMN + COUNTS
    if k < rec.shape[0] and k < ctx[counts + 2] and ctx[C_SLOT] < 0.0:
        lod = rec[k, base + 3, 0]
        if lod == lod and rec[k, base + 3, 1] == levels[0, 1] and rec[k, base + 3, 2] == levels[0, 2]:
            role = int(ctx[C_ROLE])
            if role < 3 and not (k < ctx[counts + role] and _same(rec[k, base + role, 0], s)
                                 and _same(rec[k, base + role, 1], t) and rec[k, base + role, 2] == 0.0):
                ctx[C_MISMATCH] += 1.0
            return lod
    s0, t0, _, s1, t1, _, s2, t2, _ = quad_coordinates(ctx, rec, k, s, t, 0.0)
    lod = lod_2d(levels, s1 - s0, t1 - t0, s2 - s0, t2 - t0)
    if ctx[C_SLOT] >= 0.0 and k < rec.shape[0] and k < ctx[counts + 1] and k < ctx[counts + 2]:
        rec[k, base + 3, 0] = lod
        rec[k, base + 3, 1] = levels[0, 1]
        rec[k, base + 3, 2] = levels[0, 2]
    return lod


@njit(cache=True, _nrt=False, inline="always")
def begin_record(ctx, slot: int) -> None:
    """Start a recording run into ``slot`` (its count reset; -1: record nothing)."""
    ctx[C_CALL] = 0.0
    ctx[C_SLOT] = slot
    if slot >= 0:
        ctx[HEADER + (slot // SLOTS) * COLUMN + COUNTS + slot % SLOTS] = 0.0


@njit(cache=True, _nrt=False, inline="always")
def begin_final(ctx, column: int, role: int, records: bool) -> None:
    """Start the final run of pixel ``role`` (0 TL, 1 TR, 2 BL, 3 BR) of the quad in ``column``; ``records``: TL's
    run also records its coordinates (its quad's first fragment, TR and BL recorded after quad_is_recorded)."""
    ctx[C_CALL] = 0.0
    ctx[C_BASE] = SLOTS * column
    ctx[C_ROLE] = role
    ctx[C_SLOT] = SLOTS * column if records else -1.0


@njit(cache=True, _nrt=False, inline="always")
def begin_triangle(ctx, v0: int, v1: int, v2: int, g, w0: float, w1: float, w2: float) -> float:
    """The serial number in the draw of the triangle with vertex rows v0..v2, weight planes g and vertex 1/w w0..w2:
    the last one's when they are the same (the rasterizer hands a large triangle's rows over in several calls),
    else the next."""
    at = C_TRIANGLE
    same = ctx[at] == v0 and ctx[at + 1] == v1 and ctx[at + 2] == v2
    same = same and ctx[at + 12] == w0 and ctx[at + 13] == w1 and ctx[at + 14] == w2
    for j in range(9):
        same = same and ctx[at + 3 + j] == g[j]
    if not same:
        ctx[at] = v0
        ctx[at + 1] = v1
        ctx[at + 2] = v2
        for j in range(9):
            ctx[at + 3 + j] = g[j]
        ctx[at + 12] = w0
        ctx[at + 13] = w1
        ctx[at + 14] = w2
        ctx[C_SERIAL] += 1.0
    return ctx[C_SERIAL]


@njit(cache=True, _nrt=False, inline="always")
def quad_is_recorded(ctx, column: int, serial: float, qy: int) -> bool:
    """Whether ``column`` holds the recordings of quad row ``qy`` of triangle ``serial``; if not, it is keyed to it
    now and its TL count reset (the caller records the quad next)."""
    at = HEADER + column * COLUMN
    if ctx[at] == serial and ctx[at + 1] == qy:
        return True
    ctx[at] = serial
    ctx[at + 1] = qy
    ctx[at + COUNTS] = 0.0
    return False


@njit(cache=True, _nrt=False)
def begin_row(ctx) -> bool:
    """In the row form, start the run of the next row (rows come as whole quads, TL TR BL BR); True when the pass
    records."""
    m = int(ctx[C_ROW])
    ctx[C_ROW] = m + 1
    role = m & 3
    if ctx[C_PASS] == MODE_RECORD:
        begin_record(ctx, SLOTS * (m >> 2) + role if role < 3 else -1)
        return True
    begin_final(ctx, m >> 2, role, False)
    return False
