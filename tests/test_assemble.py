"""Primitive assembly: the index tables of all seven modes against hand-written GL ES 2.0 (2.6.1) expectations."""
import numpy as np
import pytest

from tinygl.core import enums as E
from tinygl.pipeline.assemble import LINES, POINTS, TRIANGLES, assemble_primitives, drop_invalid, primitive_table

# Five vertices, expected primitives written out by hand from the spec's definitions.
HAND_TABLES_5 = {
    E.POINTS: [[0], [1], [2], [3], [4]],
    E.LINES: [[0, 1], [2, 3]],                                   # vertex 4 is an incomplete line
    E.LINE_STRIP: [[0, 1], [1, 2], [2, 3], [3, 4]],
    E.LINE_LOOP: [[0, 1], [1, 2], [2, 3], [3, 4], [4, 0]],
    E.TRIANGLES: [[0, 1, 2]],                                    # 3, 4 incomplete
    E.TRIANGLE_STRIP: [[0, 1, 2], [2, 1, 3], [2, 3, 4]],         # odd triangles swap their first two
    E.TRIANGLE_FAN: [[0, 1, 2], [0, 2, 3], [0, 3, 4]],
}


@pytest.mark.parametrize("mode", sorted(HAND_TABLES_5))
def test_tables_for_five_vertices(mode):
    assert primitive_table(mode, 5).tolist() == HAND_TABLES_5[mode]


@pytest.mark.parametrize("mode,count,expected", [
    (E.POINTS, 0, []),
    (E.LINES, 1, []),
    (E.LINES, 4, [[0, 1], [2, 3]]),
    (E.LINE_STRIP, 1, []),
    (E.LINE_STRIP, 2, [[0, 1]]),
    (E.LINE_LOOP, 1, []),
    (E.LINE_LOOP, 2, [[0, 1], [1, 0]]),                          # GL closes even a two-vertex loop
    (E.TRIANGLES, 2, []),
    (E.TRIANGLES, 8, [[0, 1, 2], [3, 4, 5]]),
    (E.TRIANGLE_STRIP, 2, []),
    (E.TRIANGLE_STRIP, 3, [[0, 1, 2]]),
    (E.TRIANGLE_STRIP, 6, [[0, 1, 2], [2, 1, 3], [2, 3, 4], [4, 3, 5]]),
    (E.TRIANGLE_FAN, 2, []),
    (E.TRIANGLE_FAN, 3, [[0, 1, 2]]),
])
def test_small_and_incomplete_counts(mode, count, expected):
    table = primitive_table(mode, count)
    assert table.tolist() == expected
    assert table.dtype == np.int64


def test_strip_triangles_all_wind_the_same_way():
    # A zig-zag strip over a row of quads in the xy plane: every triangle must be counter-clockwise.
    xy = np.array([[i // 2, 1 - i % 2] for i in range(10)], dtype=float)   # 0:(0,1) 1:(0,0) 2:(1,1) ...
    tris = primitive_table(E.TRIANGLE_STRIP, 10)
    a, b, c = xy[tris[:, 0]], xy[tris[:, 1]], xy[tris[:, 2]]
    area = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    assert (area > 0).all()
    assert len(tris) == 8


def test_assemble_maps_through_the_index_stream():
    kind, prims = assemble_primitives(E.TRIANGLE_FAN, np.array([7, 3, 9, 4]))
    assert kind == TRIANGLES
    assert prims.tolist() == [[7, 3, 9], [7, 9, 4]]
    assert assemble_primitives(E.LINE_LOOP, np.array([5, 6, 2]))[0] == LINES
    assert assemble_primitives(E.POINTS, np.array([1]))[0] == POINTS


def test_unknown_mode_is_an_error():
    with pytest.raises(ValueError):
        primitive_table(0x0007, 3)


def test_drop_invalid_removes_every_primitive_using_a_bad_vertex():
    prims = primitive_table(E.TRIANGLE_STRIP, 6)                 # [[0,1,2],[2,1,3],[2,3,4],[4,3,5]]
    valid = np.array([True, True, True, False, True, True])
    assert drop_invalid(prims, valid).tolist() == [[0, 1, 2]]
    assert drop_invalid(prims, np.ones(6, bool)) is prims
