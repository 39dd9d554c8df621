"""Band-parallel fused draws: a draw's rows cut into horizontal bands, drawn at once on threads of their own.

A band is the draw's clip rectangle cut to some of its rows, so the thread drawing it writes only those rows (colour,
depth, stencil) and visits the triangles in the draw's order, as one thread does: the frame is the one-thread frame
bit for bit. A program's compiled draw_triangles releases the GIL, so the bands run on as many cores. Inner band
edges fall on even window rows, so no 2x2 quad (a texture lookup's level of detail) straddles two bands.
"""
from __future__ import annotations

from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any, Callable

import numpy as np
from numba import njit

MAX_THREADS = 16
# A band has at least this many rows: a thinner one costs more in per-call set-up than its thread gains.
MIN_BAND_ROWS = 8


def check_threads(threads: Any) -> int:
    """``threads`` as an int 1..MAX_THREADS, else ValueError."""
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or not 1 <= threads <= MAX_THREADS:
        raise ValueError(f"threads must be an int 1..{MAX_THREADS}, got {threads!r}")
    return int(threads)


def band_edges(y0: int, y1: int, lo: int, hi: int, bands: int) -> list[tuple[int, int]]:
    """The clip rows [y0, y1) cut into at most ``bands`` consecutive ranges covering them all: the inner edges
    split the rows [lo, hi) the draw touches into nearly equal parts on even rows, none under MIN_BAND_ROWS."""
    lo, hi = max(lo, y0), min(hi, y1)
    count = max(1, min(bands, (hi - lo) // MIN_BAND_ROWS))
    inner = [(lo + (hi - lo) * k // count) & ~1 for k in range(1, count)]
    edges = [y0, *(e for e in inner if y0 < e < y1), y1]
    return [(a, b) for a, b in zip(edges, edges[1:]) if a < b]


@njit(cache=True, nogil=True)
def touched_rows(win: np.ndarray, prims: np.ndarray) -> tuple[int, int]:
    """Window rows [lo, hi) that hold the finite vertex y of the triangles prims (T, 3) of win (N, 3), with a row
    of margin each side (a guide for where bands split, not a bound on what is drawn); (0, 0) if none is."""
    lo, hi = np.inf, -np.inf
    for t in range(prims.shape[0]):
        for k in range(3):
            y = win[prims[t, k], 1]
            if np.isfinite(y):
                lo, hi = min(lo, y), max(hi, y)
    if lo > hi:
        return 0, 0
    clamp = float(1 << 30)
    return int(np.floor(max(lo, -clamp))) - 1, int(np.ceil(min(hi, clamp))) + 2


@njit(cache=True, nogil=True)
def band_triangles(win: np.ndarray, prims: np.ndarray, edges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For bands [edges[b], edges[b + 1]): out (B, T, 3) holding in out[b, :counts[b]] the triangles, in draw order,
    whose vertex rows reach band b with a row of margin each side (a pixel row a triangle covers has its centre
    between its lowest and highest vertex). A triangle with a NaN y goes nowhere (the rasterizer drops it)."""
    bands = edges.shape[0] - 1
    out = np.empty((bands, prims.shape[0], 3), np.int64)
    counts = np.zeros(bands, np.int64)
    for t in range(prims.shape[0]):
        y0, y1, y2 = win[prims[t, 0], 1], win[prims[t, 1], 1], win[prims[t, 2], 1]
        low, high = min(y0, y1, y2), max(y0, y1, y2)
        if y0 != y0 or y1 != y1 or y2 != y2:
            continue
        for b in range(bands):
            if high >= edges[b] - 1 and low <= edges[b + 1] + 1:
                n = counts[b]
                out[b, n, 0], out[b, n, 1], out[b, n, 2] = prims[t, 0], prims[t, 1], prims[t, 2]
                counts[b] = n + 1
    return out, counts


class BandPool:
    """The threads that draw a context's bands: threads - 1 workers, the calling thread drawing the first band."""

    def __init__(self, threads: int) -> None:
        self.threads = check_threads(threads)
        self._workers = ThreadPoolExecutor(self.threads - 1, thread_name_prefix="tinygl-band") \
            if self.threads > 1 else None

    def may_split(self, rows: int) -> bool:
        """True when a draw over this many clip rows may be cut into bands (else it is drawn as one call, on the
        fastest path for its shaders): more than one thread, and rows for at least four of MIN_BAND_ROWS."""
        return self._workers is not None and rows >= 4 * MIN_BAND_ROWS

    def bands(self, clip: np.ndarray, win: np.ndarray, prims: np.ndarray) -> list[tuple[int, int, np.ndarray]]:
        """The clip rectangle's rows (clip = [x0, y0, x1, y1]) cut into this pool's bands for the triangles prims
        (T, 3) of win (N, 3): (first row, end row, the triangles that may cover a row of it, in draw order) for
        each band that has any. A triangle goes to every band its vertices' rows reach, a row of margin each side:
        a pixel row it covers has its centre between them. A triangle with a NaN y goes nowhere (raster drops
        it)."""
        if self._workers is None:
            return [(int(clip[1]), int(clip[3]), prims)]
        lo, hi = touched_rows(win, prims)
        rows = band_edges(int(clip[1]), int(clip[3]), lo, hi, self.threads)
        if len(rows) == 1:
            return [(*rows[0], prims)]
        edges = np.array([rows[0][0], *(y1 for _, y1 in rows)], np.int64)
        out, counts = band_triangles(win, prims, edges)
        return [(y0, y1, out[b, :counts[b]]) for b, (y0, y1) in enumerate(rows) if counts[b]]

    def run(self, calls: list[Callable[[], int]]) -> list[int]:
        """Each call's result: the first on this thread, the others on the workers; returns once all have ended
        (the first exception raised, after every band stopped writing)."""
        futures: list[Future] = [self._workers.submit(call) for call in calls[1:]] if self._workers else []
        try:
            first = calls[0]()
        finally:
            for future in futures:
                future.exception()   # waits
        return [first] + [future.result() for future in futures]
