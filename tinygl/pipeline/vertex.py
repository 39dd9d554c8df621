"""Vertex stage: run the vertex shader once over whole attribute arrays and pack its outputs.

The program's varyings are packed into one (N, K) float64 table in ``program.varying_layout``
order, so that clipping and interpolation treat every varying alike, with one parameter.

Vertices whose attributes are bit-for-bit identical get one shader invocation: a WebGL 1 vertex
shader is a pure function of its attributes and the uniforms (there is no gl_VertexID), so this
changes no result, and the book's drawArrays meshes repeat each vertex about six times. A Python
shader must keep to that too: nothing may depend on a vertex's position in the arrays or on N.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Callable

import numpy as np
from numba import njit

from tinygl.pipeline import fused
from tinygl.pipeline.clip import Projection, Viewport

if TYPE_CHECKING:
    from tinygl.gl.program import Program

# Draws with fewer vertices than this are shaded as they are (looking for repeats would not pay).
DEDUP_MIN_VERTICES = 256
# Shade the distinct vertices only when they are at most this fraction of all vertices.
DEDUP_MAX_FRACTION = 0.75

# A vertex whose clip coordinates exceed float32's range would be infinite in a GL implementation
# (WebGL computes in float32); treating it as infinite also keeps every later product finite.
MAX_CLIP_COORD = float(np.finfo(np.float32).max)


@dataclass
class Vertices:
    """The vertex shader's results: one row per vertex id 0..N-1, or per distinct vertex when ``row`` is set."""

    position: np.ndarray            # (N, 4) float64 clip coordinates
    varyings: np.ndarray            # (N, K) float64, packed by program.varying_layout
    point_size: np.ndarray | None   # (N,) float64 gl_PointSize, or None if the shader wrote none
    valid: np.ndarray               # (N,) bool: position finite (primitives using others are dropped)
    row: np.ndarray | None = None   # vertex id -> row of the tables above, when repeats were shaded once
    # Window coordinates, when the compiled vertex stage projected its vertices (position is float32 then).
    projected: Projection | None = None
    all_valid: bool | None = None   # valid.all(), when the stage counted it (None: not known)


def pack_varyings(layout: list[tuple[str, int]], varyings: dict[str, np.ndarray], n: int) -> np.ndarray:
    """Concatenate the varyings named in ``layout`` into one contiguous (n, K) float64 table."""
    width = sum(w for _, w in layout)
    table = np.empty((n, width), dtype=np.float64)
    col = 0
    for name, w in layout:
        table[:, col:col + w] = np.asarray(varyings[name], dtype=np.float64).reshape(n, w)
        col += w
    return table


def unpack_varyings(layout: list[tuple[str, int]], table: np.ndarray) -> dict[str, np.ndarray]:
    """Views of the packed (M, K) table by varying name, each (M, width)."""
    out = {}
    col = 0
    for name, w in layout:
        out[name] = table[:, col:col + w]
        col += w
    return out


@njit(cache=True, _nrt=False)   # allocates nothing, calls nothing: no reference counting per row and array
def _first_occurrences_into(words, table, first, hashes, inverse):
    """Rows of the attribute bits ``words`` (a tuple of (N, a) uint64 arrays, read side by side): fills
    first[:count] (each distinct row's first occurrence), inverse (N,: row -> distinct id) and returns count.

    An open-addressing hash table (``table``, a power of two >= 2N slots, all -1) keyed by the rows' bits;
    each entry keeps its hash in ``hashes``, so a probe compares rows only when the hashes agree. Ids are
    numbered in order of first appearance, whatever the hash.
    """
    n = inverse.shape[0]
    mask = table.shape[0] - 1
    count = 0
    for i in range(n):
        h = np.uint64(1469598103934665603)
        for w in words:
            for j in range(w.shape[1]):
                h = (h ^ w[i, j]) * np.uint64(1099511628211)
                h ^= h >> np.uint64(29)
        slot = np.int64(h & np.uint64(mask))
        while True:
            k = table[slot]
            if k < 0:
                table[slot] = count
                first[count] = i
                hashes[count] = h
                inverse[i] = count
                count += 1
                break
            if hashes[k] == h:
                r = first[k]
                same = True
                for w in words:
                    for j in range(w.shape[1]):
                        if w[r, j] != w[i, j]:
                            same = False
                            break
                if same:
                    inverse[i] = k
                    break
            slot = (slot + 1) & mask
    return count


def _first_occurrences(words: tuple[np.ndarray, ...]) -> tuple[np.ndarray, np.ndarray]:
    """(index of each distinct row's first occurrence, row -> distinct id) of the rows of ``words`` side by side."""
    n = words[0].shape[0]
    size = 1 << max(1, (2 * n - 1).bit_length())
    first, inverse = np.empty(n, np.int64), np.empty(n, np.int64)
    with np.errstate(over="ignore"):    # the hash wraps by design (only matters with NUMBA_DISABLE_JIT=1)
        count = _first_occurrences_into(words, np.full(size, -1, np.int64), first, np.empty(n, np.uint64), inverse)
    return first[:count], inverse


class VertexCache:
    """What one context's vertex stage remembers between draws (never shared between contexts).

    ``distinct``: the previous call's frozen attribute arrays (kept alive, so identity cannot be reused; [] if
    any was not frozen), copies of its attribute bits (of frozen arrays their own bits: they never change), and
    its result: redrawing the same vertices skips the hashing, and redrawing the same frozen arrays skips the
    comparison too. ``gathered``: the previous gather's
    frozen source arrays ([] if any was not), the ``first`` it used, and its rows. ``table``: the same for the
    compiled vertex stage's (rows, A) attribute table; ``prims``: the same for the primitives as table rows.
    """

    def __init__(self) -> None:
        self.distinct: tuple = ([], [], None)
        self.gathered: tuple = ([], None, [])
        self.table: tuple = ([], None, None)
        self.prims: tuple = ([], None, None)


def distinct_vertices(attributes: dict[str, np.ndarray], cache: VertexCache) -> tuple[np.ndarray, np.ndarray] | None:
    """(first, inverse) when enough vertices repeat bit for bit to be worth shading once, else None.

    ``first`` are the vertex ids of the distinct vertices, ``inverse`` maps every vertex id to its
    distinct vertex's position in ``first``.
    """
    arrays = [np.asarray(a, dtype=np.float64) for a in attributes.values()]
    if not arrays or arrays[0].shape[0] < DEDUP_MIN_VERTICES:
        return None
    n = arrays[0].shape[0]
    if any(a.shape[0] != n for a in arrays):
        return None                     # inconsistent inputs: program.run_vertex reports them
    last_arrays, last_bits, last_result = cache.distinct   # one read: a consistent triple even across threads
    if _same_frozen_arrays(last_arrays, arrays):
        return last_result              # the context's cached arrays of an unchanged redraw
    bits = [np.ascontiguousarray(a).reshape(n, -1).view(np.uint64) for a in arrays]
    frozen = all(is_frozen(a) for a in arrays)
    if len(last_bits) == len(bits) and all(x.shape == y.shape and np.array_equal(x, y)
                                           for x, y in zip(last_bits, bits)):
        result = last_result            # the same vertices as the previous draw (an animation frame)
    else:
        first, inverse = _first_occurrences(tuple(bits))
        result = (first, inverse) if first.shape[0] <= DEDUP_MAX_FRACTION * n else None
        last_bits = bits if frozen else [b.copy() for b in bits]   # frozen arrays never change: no copy needed
    cache.distinct = (arrays if frozen else [], last_bits, result)
    return result


def is_frozen(a: np.ndarray) -> bool:
    """True for a read-only array that no writable array reaches: one owning its memory, such as the context's
    cached attribute arrays, or a read-only view of such an array (through read-only views only).

    tinygl.gl.draws creates each one, makes it read-only before handing it out and never writes to it
    again (a changed buffer gets a new array), so while such an array is alive its values do not change:
    seeing the very same object again means seeing the same bits. A read-only view of writable memory, or of
    memory that is not a numpy array, does not qualify.
    """
    while isinstance(a, np.ndarray) and not a.flags.writeable:
        if a.base is None:
            return True
        a = a.base
    return False


def _same_frozen_arrays(last: list[np.ndarray], arrays: list[np.ndarray]) -> bool:
    """True when ``arrays`` are, one for one, the very objects remembered in ``last`` (all frozen)."""
    return (len(last) == len(arrays) > 0
            and all(x is y and is_frozen(y) and x.shape == y.shape and x.dtype == y.dtype
                    for x, y in zip(last, arrays)))


def _derived(cache: VertexCache, slot: str, arrays: list[np.ndarray], first: np.ndarray | None,
             build: Callable[[], Any]) -> Any:
    """build(), or what it returned last time for this ``slot`` of the cache when that was built from the very
    same frozen ``arrays`` and the same ``first`` (frozen arrays never change, so neither would the result)."""
    last_arrays, last_first, last_value = getattr(cache, slot)
    if last_first is first and _same_frozen_arrays(last_arrays, arrays):
        return last_value
    value = build()
    setattr(cache, slot, (arrays if all(is_frozen(a) for a in arrays) else [], first, value))
    return value


def _gather(attributes: dict[str, np.ndarray], first: np.ndarray, cache: VertexCache) -> dict[str, np.ndarray]:
    """The rows ``first`` of every attribute; reused, read-only, while the attributes are the same frozen arrays."""
    arrays = [np.asarray(a) for a in attributes.values()]

    def build() -> list[np.ndarray]:
        rows = [np.take(a, first, axis=0) for a in arrays]
        for r in rows:
            r.flags.writeable = False
        return rows

    return dict(zip(attributes, _derived(cache, "gathered", arrays, first, build)))


def _attribute_table(attributes: dict[str, np.ndarray], declared: dict[str, str], first: np.ndarray | None, n: int,
                     cache: VertexCache) -> np.ndarray:
    """The compiled shader's (n, A) attribute table of the rows ``first`` (all rows when None), reused while the
    attributes are the same frozen arrays."""
    arrays = [np.asarray(attributes[name]) for name in declared]

    def build() -> np.ndarray:
        rows = attributes if first is None else {name: np.take(a, first, axis=0) for name, a in zip(declared, arrays)}
        return fused.attribute_table(rows, declared, n)

    return _derived(cache, "table", arrays, first, build)


def _compiled_vertices(module: Any, table: np.ndarray, uarr: np.ndarray | tuple, width: int,
                       viewport: Viewport) -> Vertices:
    """The compiled vertex stage (vertex_template.vertex_stage) over the rows of ``table``: positions rounded to
    float32 and projected for ``viewport`` (fused_raster.project_vertices)."""
    n = table.shape[0]
    position, varyings = np.empty((n, 4)), np.empty((n, width))
    win, inv_w = np.empty((n, 3)), np.empty(n)
    inside, valid = np.empty(n, np.bool_), np.empty(n, np.bool_)
    with fused.quiet_under_python():   # invalid vertices overflow float32; they are unused
        outside, invalid = module.vertex_stage(table, fused.kernel_uniforms(uarr), viewport.kernel_params(),
                                               MAX_CLIP_COORD, position, varyings, win, inv_w, inside, valid)
    return Vertices(position, varyings, None, valid, projected=Projection(win, inv_w, inside, outside == 0),
                    all_valid=invalid == 0)


def primitive_rows(row: np.ndarray | None, prims: np.ndarray, cache: VertexCache) -> np.ndarray:
    """The primitives (P, k) as rows of the vertex tables (``row[prims]`` when repeats were shaded once: Vertices.row);
    reused while the same frozen primitive array comes back with the same row map (an unchanged redraw)."""
    if row is None:
        return prims
    return _derived(cache, "prims", [prims], row, lambda: row[prims])


def compiled_table(program: Program, attributes: dict[str, np.ndarray], n: int,
                   cache: VertexCache) -> tuple[np.ndarray, np.ndarray | None]:
    """(the compiled vertex shader's (rows, A) attribute table, row) over the distinct vertices when enough repeat
    (``row``: vertex id -> table row, as Vertices.row), else over all n vertices (row None)."""
    distinct = distinct_vertices(attributes, cache)
    first = row = None
    if distinct is not None:
        first, row = distinct
        n = first.shape[0]
    return _attribute_table(attributes, program.vertex.attributes, first, n, cache), row


def kernel_primitives(row: np.ndarray | None, prims: np.ndarray, cache: VertexCache) -> np.ndarray:
    """primitive_rows as the writable C-contiguous int64 array a compiled draw takes (numba compiles a kernel once
    per writability; the primitives assembled from the context's stream are read-only views): a copy when they are
    not one, reused while the same frozen primitive array comes back."""
    rows = primitive_rows(row, prims, cache)
    if rows.flags.writeable and rows.dtype == np.int64 and rows.flags.c_contiguous:
        return rows
    return _derived(cache, "prims", [prims], None, lambda: np.array(rows, np.int64, order="C"))


def run_vertex_stage(program: Program, attributes: dict[str, np.ndarray], uniforms: dict, n: int,
                     cache: VertexCache, compiled: tuple | None = None, viewport: Viewport | None = None) -> Vertices:
    """Call ``program.run_vertex`` over every vertex and flag vertices with unusable positions.

    A position with a NaN, an infinity or a magnitude beyond MAX_CLIP_COORD marks its vertex
    invalid; primitive assembly then drops every primitive that uses it. ``n`` is the vertex count
    (needed when the shader declares no attributes). When repeated vertices were shaded once, the
    tables hold the distinct vertices and ``row`` maps vertex ids onto them. ``compiled`` = (module, packed
    uniforms) runs a compiled vertex shader (tinygl.pipeline.fused) instead, over the same distinct vertices,
    and projects them for ``viewport`` (required then) in the same loop.
    """
    if compiled is not None:
        if viewport is None:
            raise TypeError("run_vertex_stage: a compiled vertex shader needs the viewport")
        module, uarr = compiled
        table, row = compiled_table(program, attributes, n, cache)
        verts = _compiled_vertices(module, table, uarr, sum(w for _, w in program.varying_layout), viewport)
        verts.row = row
        return verts
    distinct = distinct_vertices(attributes, cache)
    first = row = None
    if distinct is not None:
        first, row = distinct
        n = first.shape[0]
    if first is not None:
        attributes = _gather(attributes, first, cache)
    position, varyings, point_size = program.run_vertex(attributes, uniforms, n)
    position = np.asarray(position, dtype=np.float64)
    table = pack_varyings(program.varying_layout, varyings, n)
    with np.errstate(invalid="ignore"):
        within = np.ascontiguousarray(np.abs(position).reshape(n, 4) <= MAX_CLIP_COORD)   # False for NaN, inf
    # A row's four bools (bytes 0 or 1) read as one uint32: all True is 0x01010101 (4x faster than .all(axis=1)).
    valid = within.view(np.uint32).reshape(n) == 0x01010101
    if point_size is not None:
        point_size = np.asarray(point_size, dtype=np.float64).reshape(n)
    return Vertices(position, table, point_size, valid, row)
