"""tinygl.pipeline.quad_lod's bookkeeping of the quad loop: triangle serials, quad keys, and TL's recording final run
giving the LOD a separate TL recording gives (the LOD itself checked against sampler.lod_2d's formula by hand)."""
from __future__ import annotations

import numpy as np

from tinygl.pipeline import quad_lod as Q
from tinygl.pipeline import sampler as S

G = tuple(float(k) for k in range(9))
LEVELS = np.array([[0, 64, 32]], np.int64)   # a 64x32 base level


def test_a_triangle_keeps_its_serial_across_calls_and_the_next_gets_a_new_one() -> None:
    ctx, _ = Q.new_context(4)
    first = Q.begin_triangle(ctx, 0, 1, 2, G, 1.0, 1.0, 1.0)
    assert Q.begin_triangle(ctx, 0, 1, 2, G, 1.0, 1.0, 1.0) == first   # the same triangle's next rows
    second = Q.begin_triangle(ctx, 0, 1, 2, G, 1.0, 0.5, 1.0)           # another 1/w: another triangle
    assert second == first + 1
    assert Q.begin_triangle(ctx, 0, 2, 3, G, 1.0, 0.5, 1.0) == second + 1


def test_a_quad_column_is_recorded_once_per_triangle_and_quad_row() -> None:
    ctx, _ = Q.new_context(4)
    assert not Q.quad_is_recorded(ctx, 1, 1.0, 6)
    assert Q.quad_is_recorded(ctx, 1, 1.0, 6)
    assert not Q.quad_is_recorded(ctx, 1, 1.0, 8)    # the quad row below
    assert not Q.quad_is_recorded(ctx, 1, 2.0, 8)    # the next triangle
    assert not Q.quad_is_recorded(ctx, 2, 2.0, 8)    # another column


def _record(ctx, rec, column: int, pixel: int, s: float, t: float) -> None:
    Q.begin_record(ctx, Q.SLOTS * column + pixel)
    Q.record_lookup_2d(ctx, rec, LEVELS, s, t)


def _final(ctx, rec, column: int, role: int, records: bool, s: float, t: float) -> float:
    Q.begin_final(ctx, column, role, records)
    return Q.quad_lod_2d(ctx, rec, LEVELS, Q.next_lookup(ctx, rec, s, t, 0.0), s, t)


def test_tl_recording_its_own_coordinates_gives_the_quads_lod() -> None:
    tl, tr, bl = (0.25, 0.5), (0.3125, 0.5), (0.25, 0.625)   # ds/dx = 4 texels, dt/dy = 4 texels: LOD 2
    ctx, rec = Q.new_context(2)
    assert not Q.quad_is_recorded(ctx, 1, 1.0, 0)
    _record(ctx, rec, 1, 1, *tr)
    _record(ctx, rec, 1, 2, *bl)
    own = _final(ctx, rec, 1, 0, True, *tl)
    assert own == 2.0 == S.lod_2d(LEVELS, tr[0] - tl[0], tr[1] - tl[1], bl[0] - tl[0], bl[1] - tl[1])
    assert [_final(ctx, rec, 1, role, False, *xy) for role, xy in ((1, tr), (2, bl), (3, (0.3125, 0.625)))] == [own] * 3
    assert ctx[Q.C_MISMATCH] == 0.0
    _final(ctx, rec, 1, 1, False, 0.5, 0.5)   # TR's final run at another coordinate than its recording's
    assert ctx[Q.C_MISMATCH] == 1.0

    apart, rec_apart = Q.new_context(2)   # the same quad with TL recorded apart (TL not the first fragment)
    for pixel, xy in enumerate((tl, tr, bl)):
        _record(apart, rec_apart, 1, pixel, *xy)
    assert _final(apart, rec_apart, 1, 0, False, *tl) == own and apart[Q.C_MISMATCH] == 0.0
