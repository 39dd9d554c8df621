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


def triangle_rows(win: np.ndarray, prims: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each triangle's lowest and highest vertex window y (T,), NaN where a vertex's y is NaN."""
    ys = np.take(win[:, 1], prims)
    return ys.min(axis=1), ys.max(axis=1)


def touched_rows(low: np.ndarray, high: np.ndarray) -> tuple[int, int]:
    """Window rows [lo, hi) that hold the triangles' finite vertex y (triangle_rows), with a row of margin each side
    (a guide for where bands split, not a bound on what is drawn)."""
    finite_low, finite_high = low[np.isfinite(low)], high[np.isfinite(high)]
    if finite_low.size == 0 or finite_high.size == 0:
        return 0, 0
    clamp = float(1 << 30)
    return (int(np.floor(max(float(finite_low.min()), -clamp))) - 1,
            int(np.ceil(min(float(finite_high.max()), clamp))) + 2)


class BandPool:
    """The threads that draw a context's bands: threads - 1 workers, the calling thread drawing the first band."""

    def __init__(self, threads: int) -> None:
        self.threads = check_threads(threads)
        self._workers = ThreadPoolExecutor(self.threads - 1, thread_name_prefix="tinygl-band") \
            if self.threads > 1 else None

    def bands(self, clip: np.ndarray, win: np.ndarray, prims: np.ndarray) -> list[tuple[int, int, np.ndarray]]:
        """The clip rectangle's rows (clip = [x0, y0, x1, y1]) cut into this pool's bands for the triangles prims
        (T, 3) of win (N, 3): (first row, end row, the triangles that may cover a row of it, in draw order) for
        each band that has any. A triangle goes to every band its vertices' rows reach, a row of margin each side:
        a pixel row it covers has its centre between them. A triangle with a NaN y goes nowhere (raster drops
        it)."""
        if self._workers is None:
            return [(int(clip[1]), int(clip[3]), prims)]
        low, high = triangle_rows(win, prims)
        lo, hi = touched_rows(low, high)
        out = []
        for y0, y1 in band_edges(int(clip[1]), int(clip[3]), lo, hi, self.threads):
            mine = prims[(high >= y0 - 1) & (low <= y1 + 1)]
            if mine.shape[0]:
                out.append((y0, y1, mine))
        return out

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
