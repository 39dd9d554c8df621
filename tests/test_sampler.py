"""The sampler's filters, wraps, LOD and cube face selection against hand-worked values (GL ES 2.0 3.7.7-3.7.9)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from tinygl.pipeline import sampler as S


def _texture(images, min_filter=S.NEAREST, mag_filter=S.NEAREST, wrap=S.REPEAT, kind=S.KIND_2D):
    return S.pack(images, kind, min_filter, mag_filter, wrap, wrap)


def _rgba(values):
    """A (h, w, 4) uint8 image whose red channel holds values (w, h from the 2-D list, row 0 = t = 0)."""
    v = np.array(values, np.uint8)
    img = np.zeros(v.shape + (4,), np.uint8)
    img[..., 0] = v
    img[..., 3] = 255
    return img


RAMP = _rgba([[0, 51, 102, 153]])  # 4 x 1: texel centres at s = 1/8, 3/8, 5/8, 7/8


@pytest.mark.parametrize("s, wrap, expected", [
    (0.1, S.REPEAT, 0), (0.3, S.REPEAT, 51), (0.99, S.REPEAT, 153), (1.1, S.REPEAT, 0), (-0.1, S.REPEAT, 153),
    (1.1, S.CLAMP_TO_EDGE, 153), (-5.0, S.CLAMP_TO_EDGE, 0),
    (1.1, S.MIRRORED_REPEAT, 153), (1.3, S.MIRRORED_REPEAT, 102), (-0.1, S.MIRRORED_REPEAT, 0),
    (2.1, S.MIRRORED_REPEAT, 0),
])
def test_nearest_wraps(s, wrap, expected):
    texels, levels, params = _texture([[RAMP]], wrap=wrap)
    r, g, b, a = S.sample_2d(texels, levels, params, s, 0.5, S.LOD_MAGNIFY)
    assert (round(r * 255), a) == (expected, 1.0)


@pytest.mark.parametrize("s, wrap, expected", [
    (0.25, S.REPEAT, 25.5),          # halfway between texels 0 and 1
    (1 / 8, S.REPEAT, 0.0),          # a texel centre
    (0.0, S.REPEAT, 76.5),           # between texel 3 (153) and texel 0 (0), wrapped
    (0.0, S.CLAMP_TO_EDGE, 0.0),     # clamped to texel 0
    (1.0, S.CLAMP_TO_EDGE, 153.0),
    (1.0625, S.MIRRORED_REPEAT, 153.0),  # mirrored to 0.9375: u = 3.25, texels 3 and 4 -> 4 clamped to 3
    (1.25, S.MIRRORED_REPEAT, 127.5),  # mirrored to 0.75: u = 2.5, halfway between texels 2 and 3
])
def test_linear_weights(s, wrap, expected):
    texels, levels, params = _texture([[RAMP]], mag_filter=S.LINEAR, wrap=wrap)
    r = S.sample_2d(texels, levels, params, s, 0.5, S.LOD_MAGNIFY)[0]
    assert r * 255 == pytest.approx(expected)


def test_bilinear_in_two_axes():
    img = _rgba([[0, 100], [200, 40]])  # row 0 is t = 0
    texels, levels, params = _texture([[img]], mag_filter=S.LINEAR, wrap=S.CLAMP_TO_EDGE)
    # (s, t) = (0.5, 0.5) is the middle of all four texels
    assert S.sample_2d(texels, levels, params, 0.5, 0.5, -1.0)[0] * 255 == pytest.approx(85.0)
    # u = 0.5 * 2 - 0.5 = 0.5 -> a = 0.5; v = 0.375 * 2 - 0.5 = 0.25 -> b = 0.25
    expected = 0.75 * (0.5 * 0 + 0.5 * 100) + 0.25 * (0.5 * 200 + 0.5 * 40)
    assert S.sample_2d(texels, levels, params, 0.5, 0.375, -1.0)[0] * 255 == pytest.approx(expected)


def test_fast_log2_is_llvmpipes():
    for k in range(-4, 10):
        assert S.fast_log2(2.0 ** k) == k
    assert S.fast_log2(3.0) == 1.5  # 1 + (3/2 - 1): piecewise linear, not log2(3) = 1.585
    assert S.fast_log2(6.0) == 2.5


def test_lod_from_derivatives():
    levels = np.array([[0, 64, 32]], np.int64)
    # one pixel steps 1/32 in s: 2 texels of the 64-wide base -> rho = 2, lod 1
    assert S.lod_2d(levels, 1 / 32, 0.0, 0.0, 0.0) == 1.0
    # rho^2 = max(2^2 + 0, 0 + (32 * 1/8)^2 = 16) = 16 -> lod 2
    assert S.lod_2d(levels, 1 / 32, 0.0, 0.0, 1 / 8) == 2.0
    # the Euclidean length: (w ds, h dt) = (3, 4) -> rho = 5, rho^2 = 25 = 1.5625 * 2^4 -> fast log2 = 4.5625
    assert S.lod_2d(levels, 3 / 64, 4 / 32, 0.0, 0.0) == pytest.approx(0.5 * 4.5625)
    assert S.lod_2d(levels, 0.0, 0.0, 0.0, 0.0) == S.LOD_MAGNIFY


def _chain():
    """An 8x8 texture whose levels hold red 10, 20, 30, 40."""
    return [[_rgba(np.full((8 >> i, 8 >> i), 10 * (i + 1))) for i in range(4)]]


@pytest.mark.parametrize("lod, expected", [(-1.0, 10), (0.4, 10), (0.5, 20), (1.49, 20), (2.6, 40), (9.0, 40)])
def test_mipmap_nearest_rounds(lod, expected):
    texels, levels, params = _texture(_chain(), min_filter=S.NEAREST_MIPMAP_NEAREST, mag_filter=S.NEAREST)
    assert round(S.sample_2d(texels, levels, params, 0.3, 0.3, lod)[0] * 255) == expected


@pytest.mark.parametrize("lod, expected", [(-1.0, 10), (0.25, 12.5), (1.5, 25.0), (2.75, 37.5), (3.0, 40),
                                           (7.0, 40)])
def test_mipmap_linear_blends_levels(lod, expected):
    texels, levels, params = _texture(_chain(), min_filter=S.NEAREST_MIPMAP_LINEAR, mag_filter=S.NEAREST)
    assert S.sample_2d(texels, levels, params, 0.3, 0.3, lod)[0] * 255 == pytest.approx(expected)


def test_min_filter_without_mipmaps_uses_base_level():
    texels, levels, params = _texture([[RAMP]], min_filter=S.LINEAR, mag_filter=S.NEAREST, wrap=S.CLAMP_TO_EDGE)
    assert S.sample_2d(texels, levels, params, 0.25, 0.5, 0.0)[0] * 255 == 51  # lod 0: magnified, nearest
    assert S.sample_2d(texels, levels, params, 0.25, 0.5, 0.1)[0] * 255 == pytest.approx(25.5)  # minified: linear


def test_incomplete_texture_samples_opaque_black():
    assert S.sample_2d(S.INCOMPLETE_TEXELS, S.INCOMPLETE_LEVELS, S.INCOMPLETE_PARAMS, 0.5, 0.5, 0.0) == \
        (0.0, 0.0, 0.0, 1.0)
    assert S.sample_cube(S.INCOMPLETE_TEXELS, S.INCOMPLETE_LEVELS, S.INCOMPLETE_PARAMS, 1.0, 0.0, 0.0, 0.0) == \
        (0.0, 0.0, 0.0, 1.0)


@pytest.mark.parametrize("direction, face, s, t", [
    # ES 2.0 table 3.21: face, sc, tc -> s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2
    ((1.0, 0.5, 0.25), 0, (-0.25 + 1) / 2, (-0.5 + 1) / 2),   # +x: sc = -z, tc = -y
    ((-1.0, 0.5, 0.25), 1, (0.25 + 1) / 2, (-0.5 + 1) / 2),   # -x: sc = +z, tc = -y
    ((0.5, 1.0, 0.25), 2, (0.5 + 1) / 2, (0.25 + 1) / 2),     # +y: sc = +x, tc = +z
    ((0.5, -1.0, 0.25), 3, (0.5 + 1) / 2, (-0.25 + 1) / 2),   # -y: sc = +x, tc = -z
    ((0.5, 0.25, 1.0), 4, (0.5 + 1) / 2, (-0.25 + 1) / 2),    # +z: sc = +x, tc = -y
    ((0.5, 0.25, -1.0), 5, (-0.5 + 1) / 2, (-0.25 + 1) / 2),  # -z: sc = -x, tc = -y
])
def test_cube_faces(direction, face, s, t):
    # each face a 4x4 image whose red = 40 * face + column, green = 40 * row: decode where the lookup landed
    faces = []
    for f in range(6):
        img = np.zeros((4, 4, 4), np.uint8)
        img[..., 0] = 40 * f + np.arange(4)[None, :]
        img[..., 1] = 40 * np.arange(4)[:, None]
        img[..., 3] = 255
        faces.append([img])
    texels, levels, params = S.pack(faces, S.KIND_CUBE, S.NEAREST, S.NEAREST, S.REPEAT, S.REPEAT)
    r, g, _b, _a = S.sample_cube(texels, levels, params, *direction, S.LOD_MAGNIFY)
    assert round(r * 255) == 40 * face + math.floor(s * 4)
    assert round(g * 255) == 40 * math.floor(t * 4)
    assert S.cube_face(*direction)[0] == face


def test_array_forms_match_scalar_calls():
    texels, levels, params = _texture(_chain(), min_filter=S.LINEAR_MIPMAP_LINEAR, mag_filter=S.LINEAR)
    rng = np.random.default_rng(1)
    coords = rng.uniform(-1, 2, (64, 2))
    lods = np.empty(64)
    S.quad_lods_2d(levels, coords, lods)
    out = np.empty((64, 4))
    S.sample_2d_rows(texels, levels, params, coords, lods, out)
    for m in range(64):
        q = 4 * (m // 4)
        lod = S.lod_2d(levels, *(coords[q + 1] - coords[q]), *(coords[q + 2] - coords[q]))
        assert lods[m] == lod
        assert tuple(out[m]) == S.sample_2d(texels, levels, params, coords[m, 0], coords[m, 1], lod)


def test_pack_refuses_an_empty_image():
    """The sampler indexes without checks (its indices are in range for any image of at least one texel)."""
    with pytest.raises(ValueError, match="empty 0x2 image"):
        S.pack([[np.zeros((2, 0, 4), np.uint8)]], S.KIND_2D, S.NEAREST, S.NEAREST, S.CLAMP_TO_EDGE, S.CLAMP_TO_EDGE)
