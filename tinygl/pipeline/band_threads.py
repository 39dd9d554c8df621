"""Band-parallel fused draws: a draw's rows cut into horizontal bands, drawn at once on threads of their own.

A band is the draw's clip rectangle cut to some of its rows, so the thread drawing it writes only those rows (colour,
depth, stencil) and visits the triangles in the draw's order, as one thread does: the frame is the one-thread frame
bit for bit. A program's compiled draw_triangles releases the GIL, so the bands run on as many cores. Inner band
edges fall on even window rows, so no 2x2 quad (a texture lookup's level of detail) straddles two bands.

``split_bands`` cuts a draw (compiled: fused_draw.draw_banded calls it inside the draw's one compiled call, after the
vertex stage and clipping); ``run_bands`` is how that compiled call hands the bands to the threads: through numba's
object mode, to the Python function ``bands_job`` installed for the calling thread, which draws them on the pool.
"""
from __future__ import annotations

import contextlib
import threading
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

import numpy as np
from numba import njit, objmode

MAX_THREADS = 16
# A band has at least this many rows: a thinner one costs more in per-call set-up than its thread gains.
MIN_BAND_ROWS = 8
# Index, in the params of a banded draw (fused.triangle_params then this), of how many bands it may be cut into.
P_BANDS = 9


def check_threads(threads: Any) -> int:
    """``threads`` as an int 1..MAX_THREADS, else ValueError."""
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or not 1 <= threads <= MAX_THREADS:
        raise ValueError(f"threads must be an int 1..{MAX_THREADS}, got {threads!r}")
    return int(threads)


@njit(cache=True, nogil=True)
def band_edges(y0: int, y1: int, lo: int, hi: int, bands: int) -> np.ndarray:
    """The clip rows [y0, y1) cut into at most ``bands`` consecutive ranges covering them all, as their edges (int64,
    first y0, last y1; [y0, y1] for one band, [y0] for no row): the inner edges split the rows [lo, hi) the draw
    touches into nearly equal parts on even rows, none under MIN_BAND_ROWS."""
    lo, hi = max(lo, y0), min(hi, y1)
    count = max(1, min(bands, (hi - lo) // MIN_BAND_ROWS))
    edges = np.empty(count + 1, np.int64)
    edges[0] = y0
    n = 1
    for k in range(1, count):
        e = (lo + (hi - lo) * k // count) & ~1
        if edges[n - 1] < e < y1:
            edges[n] = e
            n += 1
    if y1 > edges[n - 1]:
        edges[n] = y1
        n += 1
    return edges[:n].copy()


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


@njit(cache=True, nogil=True)
def split_bands(win: np.ndarray, prims: np.ndarray, y0: int, y1: int, bands: int
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The clip rows [y0, y1) cut into at most ``bands`` bands for the triangles prims (T, 3) of win (N, 3): (edges
    (B + 1,), out (B, T, 3), counts (B,)) as band_edges and band_triangles give them. One band (B = 1: too few rows
    touched) leaves out and counts empty: the draw is drawn whole."""
    lo, hi = touched_rows(win, prims)
    edges = band_edges(y0, y1, lo, hi, bands)
    if edges.shape[0] <= 2:
        return edges, np.empty((0, 0, 3), np.int64), np.empty(0, np.int64)
    out, counts = band_triangles(win, prims, edges)
    return edges, out, counts


# The calling thread's bands_job (a draw's bands are drawn by the thread that made the draw, so one per thread).
_JOBS = threading.local()


@contextlib.contextmanager
def bands_job(job: Callable[..., int]) -> Iterator[list]:
    """While in the block, run_bands on this thread calls ``job(win, inv_w, varyings, edges, out, counts)`` (its NaN
    colour count). Yields a list that holds, after the block, what the job raised, if it did (the compiled caller sees
    only a count of -1)."""
    raised: list = []
    previous = getattr(_JOBS, "job", None)
    _JOBS.job = (job, raised)
    try:
        yield raised
    finally:
        _JOBS.job = previous


def call_job(win: np.ndarray, inv_w: np.ndarray, varyings: np.ndarray, edges: np.ndarray, out: np.ndarray,
             counts: np.ndarray) -> int:
    """The calling thread's bands_job over these bands (see run_bands); -1 when it raised (noted for bands_job)."""
    job, raised = _JOBS.job
    try:
        return int(job(win, inv_w, varyings, edges, out, counts))
    except BaseException as error:  # noqa: BLE001 - re-raised by the draw once the compiled call has returned
        raised.append(error)
        return -1


@njit(cache=True)
def run_bands(win, inv_w, varyings, edges, out, counts):
    """From compiled code: the bands split_bands made, drawn by the calling thread's bands_job (numba's object mode
    takes the GIL back for it; its band calls release it); their NaN colour count, -1 when the job raised."""
    with objmode(nan_colors="int64"):
        nan_colors = call_job(win, inv_w, varyings, edges, out, counts)
    return nan_colors


class BandPool:
    """The threads that draw a context's bands: threads - 1 workers, the calling thread drawing the first band."""

    def __init__(self, threads: int) -> None:
        self.threads = check_threads(threads)
        if self.threads < 2:
            raise ValueError(f"a BandPool has at least 2 threads, got {threads!r} (one thread draws without one)")
        self._workers = ThreadPoolExecutor(self.threads - 1, thread_name_prefix="tinygl-band")

    def may_split(self, rows: int) -> bool:
        """True when a draw over this many clip rows may be cut into bands (else it is drawn as one call, on the
        fastest path for its shaders): rows for at least four of MIN_BAND_ROWS."""
        return rows >= 4 * MIN_BAND_ROWS

    def run(self, calls: list[Callable[[], int]]) -> list[int]:
        """Each call's result: the first on this thread, the others on the workers, except that a call no worker
        has started when this thread is free is made here (on a loaded machine a worker may wake late); returns
        once all have ended (the first exception raised, after every band stopped writing)."""
        futures: list[Future] = [self._workers.submit(call) for call in calls[1:]]
        try:
            results = [calls[0]()]
            for call, future in zip(calls[1:], futures):
                results.append(call() if future.cancel() else future.result())
        finally:
            for future in futures:
                if not future.cancel():
                    future.exception()   # waits
        return results
