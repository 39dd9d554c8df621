"""The vertex stage's repeat-map reuse: only the very same frozen arrays skip the bit comparison."""
import numpy as np

from tinygl.pipeline.vertex import DEDUP_MIN_VERTICES, VertexCache, distinct_vertices


def _mesh(n: int) -> np.ndarray:
    """n vertices that are 4 distinct positions repeated (so the stage dedups them)."""
    corners = np.array([[0, 0, 0, 1], [1, 0, 0, 1], [0, 1, 0, 1], [1, 1, 0, 1]], np.float64)
    return corners[np.arange(n) % 4].copy()


def _frozen(a: np.ndarray) -> np.ndarray:
    a = a.copy()
    a.flags.writeable = False
    return a


def test_the_same_frozen_arrays_reuse_the_previous_result():
    pos = _frozen(_mesh(2 * DEDUP_MIN_VERTICES))
    cache = VertexCache()
    first = distinct_vertices({"vPosition": pos}, cache)
    again = distinct_vertices({"vPosition": pos}, cache)
    assert first is not None and again is first
    assert first[0].tolist() == [0, 1, 2, 3] and (first[1] == np.arange(len(pos)) % 4).all()


def test_a_read_only_view_of_writable_memory_is_compared_again():
    base = _mesh(2 * DEDUP_MIN_VERTICES)
    view = base.view()
    view.flags.writeable = False
    cache = VertexCache()
    before = distinct_vertices({"vPosition": view}, cache)
    base[5] = [7.0, 7.0, 7.0, 1.0]          # the memory behind the read-only view changes
    after = distinct_vertices({"vPosition": view}, cache)
    assert len(before[0]) == 4 and len(after[0]) == 5
    assert after[1][5] == 4 and (base[after[0][after[1]]] == base).all()


def test_writable_arrays_with_changed_values_get_a_new_map():
    pos = _mesh(2 * DEDUP_MIN_VERTICES)
    cache = VertexCache()
    distinct_vertices({"vPosition": pos}, cache)
    pos[0] = [9.0, 9.0, 9.0, 1.0]
    first, inverse = distinct_vertices({"vPosition": pos}, cache)
    assert (pos[first[inverse]] == pos).all() and len(first) == 5


def test_contexts_do_not_share_the_cache():
    pos = _frozen(_mesh(2 * DEDUP_MIN_VERTICES))
    mine, other = VertexCache(), VertexCache()
    first = distinct_vertices({"vPosition": pos}, mine)
    assert other.distinct[2] is None and distinct_vertices({"vPosition": pos}, other) is not first


def test_repeats_are_found_across_attributes_of_different_widths():
    """Rows equal in every attribute, bit for bit (so -0.0 is not 0.0), against numpy's unique rows."""
    rng = np.random.default_rng(3)
    n = 8 * DEDUP_MIN_VERTICES
    pos = rng.integers(0, 3, (n, 4)).astype(np.float64)
    uv = rng.integers(0, 2, (n, 2)).astype(np.float64)
    uv[::5, 0] = np.where(uv[::5, 0] == 0, -0.0, uv[::5, 0])
    first, inverse = distinct_vertices({"vPosition": pos, "vTexCoord": uv}, VertexCache())
    bits = np.concatenate([pos.view(np.uint64), uv.view(np.uint64)], axis=1)
    unique, index = np.unique(bits, axis=0, return_index=True)
    assert sorted(first.tolist()) == first.tolist() == sorted(index.tolist())
    assert np.array_equal(bits[first[inverse]], bits)
