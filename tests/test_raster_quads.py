"""2x2 quads: with quads=True the rasterizers emit the same covered fragments, bit for bit, grouped in aligned
quads (TL, TR, BL, BR in window x, y) whose other pixels are flagged helpers; without quads, as before."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from tinygl.core import enums as E
from tinygl.core.state import RenderState
from tinygl.pipeline import raster

W, H = 23, 19
FIELDS = ("x", "y", "depth", "prim", "bary", "frag_z", "frag_w", "front_facing")


def _by_pixel(frags, keep):
    """{(prim, x, y): the fragment's fields as bytes} of the rows in keep (each pixel once per primitive)."""
    out = {}
    for m in np.flatnonzero(keep):
        key = (int(frags.prim[m]), int(frags.x[m]), int(frags.y[m]))
        assert key not in out, f"pixel {key} emitted twice"
        out[key] = tuple(np.asarray(getattr(frags, f))[m].tobytes() for f in FIELDS)
    return out


def _check_quads(flat, quads):
    """quads holds exactly flat's fragments as its covered rows, in aligned, ordered, useful quads."""
    assert flat.helper is None and quads.helper is not None
    m = len(quads)
    assert m % 4 == 0
    x, y, helper = quads.x.reshape(-1, 4), quads.y.reshape(-1, 4), quads.helper.reshape(-1, 4)
    assert (x[:, 0] % 2 == 0).all() and (y[:, 0] % 2 == 0).all()
    assert (x - x[:, :1] == [0, 1, 0, 1]).all() and (y - y[:, :1] == [0, 0, 1, 1]).all()
    assert (quads.prim.reshape(-1, 4) == quads.prim.reshape(-1, 4)[:, :1]).all()
    assert (~helper).any(axis=1).all(), "a quad of helpers only"
    assert _by_pixel(quads, ~quads.helper) == _by_pixel(flat, np.ones(len(flat), bool))
    assert (np.diff(quads.prim) >= 0).all()  # primitive order kept


_coord = st.floats(-6.0, max(W, H) + 6.0).map(lambda v: round(v * 256) / 256 + 0.1 / 256)


@st.composite
def _state(draw):
    return RenderState(viewport=(0, 0, W, H), depth_test=True,
                       depth_func=draw(st.sampled_from([E.LESS, E.GREATER, E.ALWAYS, E.NOTEQUAL])),
                       depth_mask=draw(st.booleans()), fragment_never_discards=draw(st.booleans()),
                       scissor_test=draw(st.booleans()), scissor_box=(3, 2, 15, 11))


@settings(max_examples=120, deadline=None)
@given(st.lists(st.tuples(_coord, _coord, st.floats(0.0, 1.0)), min_size=3, max_size=12), _state(),
       st.integers(0, 2 ** 31))
def test_triangle_quads_hold_the_same_fragments(verts, state, seed):
    n = len(verts) // 3 * 3
    win = np.array(verts[:n], np.float64).reshape(-1, 3, 3)
    inv_w = np.random.default_rng(seed).uniform(0.2, 3.0, win.shape[:2])
    depth = np.random.default_rng(seed).integers(0, 65536, (H, W)).astype(np.uint16)
    flat = raster.rasterize_triangles(win, inv_w, state, W, H, early_depth=depth)
    flat = {f: np.array(getattr(flat, f)) for f in FIELDS}
    quads = raster.rasterize_triangles(win, inv_w, state, W, H, early_depth=depth, quads=True)
    _check_quads(raster.Fragments(**flat), quads)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(_coord, _coord, st.floats(0.0, 1.0)), min_size=2, max_size=10), _state())
def test_line_and_point_quads_hold_the_same_fragments(verts, state):
    n = len(verts) // 2 * 2
    win = np.array(verts[:n], np.float64).reshape(-1, 2, 3)
    inv_w = np.ones(win.shape[:2])
    depth = np.full((H, W), 40000, np.uint16)
    flat = raster.rasterize_lines(win, inv_w, state, W, H, early_depth=depth)
    flat = raster.Fragments(**{f: np.array(getattr(flat, f)) for f in FIELDS})
    _check_quads(flat, raster.rasterize_lines(win, inv_w, state, W, H, early_depth=depth, quads=True))
    pts = np.array(verts, np.float64)
    sizes = np.linspace(1.0, 5.0, len(pts))
    flat = raster.rasterize_points(pts, np.ones(len(pts)), sizes, state, W, H, early_depth=depth)
    pc = np.array(flat.point_coord)
    flat = raster.Fragments(**{f: np.array(getattr(flat, f)) for f in FIELDS}, point_coord=pc)
    quads = raster.rasterize_points(pts, np.ones(len(pts)), sizes, state, W, H, early_depth=depth, quads=True)
    _check_quads(flat, quads)


def test_helpers_extend_the_planes():
    # A triangle covering only pixel (4, 6): its quad (4..5, 6..7) has three helpers whose barycentrics continue
    # the triangle's planes, so a varying's differences across the quad are its screen-space derivatives.
    win = np.array([[[4.2, 6.2, 0.5], [4.9, 6.2, 0.5], [4.2, 6.9, 0.5]]])
    frags = raster.rasterize_triangles(win, np.ones((1, 3)), RenderState(viewport=(0, 0, W, H)), W, H, quads=True)
    assert frags.x.tolist() == [4, 5, 4, 5] and frags.y.tolist() == [6, 6, 7, 7]
    assert frags.helper.tolist() == [False, True, True, True]
    # weight of vertex 1 grows by 1 / 0.7 per pixel in x, vertex 2's likewise in y
    assert np.allclose(frags.bary[1] - frags.bary[0], [-1 / 0.7, 1 / 0.7, 0.0])
    assert np.allclose(frags.bary[2] - frags.bary[0], [-1 / 0.7, 0.0, 1 / 0.7])


def test_early_depth_keeps_a_quad_while_one_covered_pixel_may_pass():
    # A 2x2 square at depth 0.5 over a buffer where only pixel (3, 2) is farther: one quad, three helpers.
    win = np.array([[[2.0, 2.0, 0.5], [4.0, 2.0, 0.5], [4.0, 4.0, 0.5]], [[2.0, 2.0, 0.5], [4.0, 4.0, 0.5],
                                                                          [2.0, 4.0, 0.5]]])
    depth = np.zeros((H, W), np.uint16)
    depth[H - 1 - 2, 3] = 65535
    state = RenderState(viewport=(0, 0, W, H), depth_test=True, depth_func=E.LESS)
    frags = raster.rasterize_triangles(win, np.ones((2, 3)), state, W, H, early_depth=depth, quads=True)
    covered = [(int(x), int(y)) for x, y, h in zip(frags.x, frags.y, frags.helper) if not h]
    assert covered == [(3, 2)] and len(frags) == 4
