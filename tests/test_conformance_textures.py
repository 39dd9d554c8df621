"""Conformance of texturing against Mesa llvmpipe: every filter and wrap, mipmaps, bias, projection, NPOT, cube maps
and derivatives, under the contract of tests/test_conformance.py (coverage exact, colour within one RGB565 step).

Latitude GL leaves and the tolerance used here (docs/architecture.md, "Textures"): tinygl follows llvmpipe's
rules (per-quad LOD from coarse derivatives, the exact rho, its piecewise-linear log2, magnification for
lod <= 0, nearest mip level round(lod)), so LOD and level choice are compared under the same one-step
tolerance as everything else. Filter weights differ: tinygl uses the exact fractions, llvmpipe 8-bit ones
(a difference below 1/256 of the texel difference, under one RGB565 step). Texel choice at a texel boundary
falling within float rounding of a pixel centre may differ (llvmpipe interpolates in float32): the scenes'
coordinates are irrational multiples of the texel grid, so no centre lies that close.
"""
from __future__ import annotations

import numpy as np
import pytest
from reference import llvmpipe
from reference import scenes as S
from reference.textures import (BIAS_FS_GLSL, CUBE_FS_GLSL, DERIVATIVE_FS_GLSL, PROJ_FS_GLSL, TEX2D_FS_GLSL,
                                TEX_VS_GLSL, TextureSpec, _bias_fs, _cube_fs, _derivative_fs, _proj_fs, _tex2d_fs,
                                _tex_vs, mip_chain)
from test_conformance import assert_conforms, ref, tiny  # noqa: F401 - the fixtures

from tinygl.core import enums as E

TEX2D = S.ShaderPair("tex2d", _tex_vs, _tex2d_fs, TEX_VS_GLSL, TEX2D_FS_GLSL)
CUBE = S.ShaderPair("texcube", _tex_vs, _cube_fs, TEX_VS_GLSL, CUBE_FS_GLSL)
BIAS = S.ShaderPair("texbias", _tex_vs, _bias_fs, TEX_VS_GLSL, BIAS_FS_GLSL)
PROJ = S.ShaderPair("texproj", _tex_vs, _proj_fs, TEX_VS_GLSL, PROJ_FS_GLSL)
DERIV = S.ShaderPair("derivatives", _tex_vs, _derivative_fs, TEX_VS_GLSL, DERIVATIVE_FS_GLSL)
MAGENTA = (1.0, 0.0, 1.0, 1.0)  # the clear colour; no texel is near it (every green >= 48)
W, H = S.W, S.H


def _image(h: int, w: int, seed: int) -> np.ndarray:
    """Random opaque texels with green >= 48, so no filtered colour equals the magenta clear."""
    rng = np.random.default_rng(seed)
    img = rng.integers(0, 256, (h, w, 4)).astype(np.uint8)
    img[..., 1] = np.maximum(img[..., 1], 48)
    img[..., 3] = 255
    return img


LEVEL_COLOURS = [(255, 60, 60), (60, 255, 60), (60, 60, 255), (255, 255, 60), (60, 255, 255), (255, 255, 255),
                 (120, 120, 120)]


def _level_chain(size: int) -> tuple:
    """A chain whose level i is one solid colour, so a wrong level choice shows."""
    chain, n, i = [], size, 0
    while True:
        img = np.zeros((n, n, 4), np.uint8)
        img[..., :3] = LEVEL_COLOURS[i]
        img[..., 3] = 255
        chain.append(img)
        if n == 1:
            return tuple(chain)
        n, i = n // 2, i + 1


def _quad(corners: np.ndarray, tex: np.ndarray, shaders: S.ShaderPair, spec: TextureSpec, mvp: np.ndarray,
          extra: dict | None = None) -> S.Draw:
    idx = np.array([0, 1, 2, 0, 2, 3], np.uint16)
    return S.Draw(shaders, {"vPosition": S.f32(corners), "vTex": S.f32(tex)}, E.TRIANGLES,
                  {"mvp": mvp, "tex": spec, **(extra or {})}, indices=idx)


def _scene(name: str, *draws: S.Draw) -> S.Scene:
    return S.Scene(name, W, H, [S.Clear(MAGENTA), *draws])


# A screen-filling quad turned a little (magnification: 8 texels over ~120 pixels) ...
_TURN = S.rotation((0.0, 0.0, 1.0), 7.0)
_FLAT = np.array([[-0.83, -0.79, 0.0, 1.0], [0.87, -0.81, 0.0, 1.0], [0.81, 0.85, 0.0, 1.0], [-0.79, 0.83, 0.0, 1.0]])
_FLAT_TEX = np.array([[-0.613, -0.557, 0, 1], [1.7071, -0.557, 0, 1], [1.7071, 1.6283, 0, 1], [-0.613, 1.6283, 0, 1]])
# ... and a receding floor (minification, LOD varying along it).
_PROJ = S.perspective(55.0, W / H, 0.3, 40.0)
_FLOOR = np.array([[-1.3, -0.9, -1.05, 1.0], [1.3, -0.9, -1.05, 1.0], [1.3, -0.9, -16.0, 1.0],
                   [-1.3, -0.9, -16.0, 1.0]])
_FLOOR_TEX = np.array([[0.0137, 0.0213, 0, 1], [3.0137, 0.0213, 0, 1], [3.0137, 9.0213, 0, 1], [0.0137, 9.0213, 0, 1]])


def texture_scenes() -> list[S.Scene]:
    scenes = []
    small = (_image(8, 8, 1),)
    for wrap_name, wrap in (("repeat", E.REPEAT), ("clamp", E.CLAMP_TO_EDGE), ("mirror", E.MIRRORED_REPEAT)):
        for filt_name, filt in (("nearest", E.NEAREST), ("linear", E.LINEAR)):
            spec = TextureSpec((small,), min_filter=filt, mag_filter=filt, wrap_s=wrap, wrap_t=wrap)
            scenes.append(_scene(f"tex_mag_{filt_name}_{wrap_name}", _quad(_FLAT, _FLAT_TEX, TEX2D, spec, _TURN)))
    detailed = mip_chain(_image(64, 64, 2))
    levels = _level_chain(64)
    for name, filt in (("nearest", E.NEAREST), ("linear", E.LINEAR), ("nearest_mipmap_nearest", E.NEAREST_MIPMAP_NEAREST),
                       ("linear_mipmap_nearest", E.LINEAR_MIPMAP_NEAREST),
                       ("nearest_mipmap_linear", E.NEAREST_MIPMAP_LINEAR),
                       ("linear_mipmap_linear", E.LINEAR_MIPMAP_LINEAR)):
        spec = TextureSpec((detailed,), min_filter=filt, mag_filter=E.LINEAR)
        scenes.append(_scene(f"tex_min_{name}", _quad(_FLOOR, _FLOOR_TEX, TEX2D, spec, _PROJ)))
        if filt not in (E.NEAREST, E.LINEAR):
            spec = TextureSpec((levels,), min_filter=filt, mag_filter=E.NEAREST)
            scenes.append(_scene(f"tex_levels_{name}", _quad(_FLOOR, _FLOOR_TEX, TEX2D, spec, _PROJ)))
    for name, (mn, mg) in (("nearest_linear", (E.NEAREST, E.LINEAR)), ("linear_nearest", (E.LINEAR, E.NEAREST))):
        spec = TextureSpec((detailed[:1],), min_filter=mn, mag_filter=mg)  # one level: the min/mag switch alone
        scenes.append(_scene(f"tex_switch_{name}", _quad(_FLOOR, _FLOOR_TEX * 0.25, TEX2D, spec, _PROJ)))
    spec = TextureSpec((levels,), min_filter=E.LINEAR_MIPMAP_LINEAR, mag_filter=E.LINEAR)
    for bias in (1.3, -0.7):
        scenes.append(_scene(f"tex_bias_{bias:+.1f}", _quad(_FLOOR, _FLOOR_TEX, BIAS, spec, _PROJ, {"bias": bias})))
    npot = (_image(10, 12, 3),)
    spec = TextureSpec((npot,), min_filter=E.LINEAR, mag_filter=E.LINEAR, wrap_s=E.CLAMP_TO_EDGE,
                       wrap_t=E.CLAMP_TO_EDGE)
    scenes.append(_scene("tex_npot_linear", _quad(_FLAT, _FLAT_TEX, TEX2D, spec, _TURN)))
    q = np.array([1.0, 2.5, 0.7, 1.9])[:, None]
    proj_tex = _FLAT_TEX * q
    spec = TextureSpec((small,), min_filter=E.NEAREST, mag_filter=E.NEAREST)
    scenes.append(_scene("tex_proj", _quad(_FLAT, proj_tex, PROJ, spec, _TURN)))
    scenes.append(_scene("tex_derivatives", _quad(_FLOOR, _FLOOR_TEX, DERIV, spec, _PROJ)))
    faces = tuple(mip_chain(_image(16, 16, 10 + f)) for f in range(6))
    dirs = np.array([[-2.1, -1.7, -1.0031, 1.0], [2.3, -1.6, -0.9969, 1.0], [2.2, 1.9, -0.9, 1.0], [-1.9, 1.8, -1.1, 1.0]])
    full = np.array([[-1.0, -1.0, 0.0, 1.0], [1.0, -1.0, 0.0, 1.0], [1.0, 1.0, 0.0, 1.0], [-1.0, 1.0, 0.0, 1.0]])
    for name, filt, mag in (("nearest", E.NEAREST, E.NEAREST), ("linear", E.LINEAR, E.LINEAR),
                            ("linear_mipmap_linear", E.LINEAR_MIPMAP_LINEAR, E.LINEAR)):
        spec = TextureSpec(faces, cube=True, min_filter=filt, mag_filter=mag)
        scenes.append(_scene(f"cube_{name}", _quad(full, dirs, CUBE, spec, S.IDENTITY)))
        spin = S.rotation((0.3, 1.0, 0.2), 40.0)
        scenes.append(_scene(f"cube_{name}_spun", _quad(full, (spin @ dirs.T).T, CUBE, spec, S.IDENTITY)))
    return scenes


SCENES = {s.name: s for s in texture_scenes()}


@pytest.mark.parametrize("name", list(SCENES))
def test_textured_scene_matches_llvmpipe(name: str, ref: llvmpipe.Llvmpipe, tiny: S.TinyglRenderer) -> None:
    scene = SCENES[name]
    expected = ref.render(scene)
    assert (expected != llvmpipe.rgba8_to_rgb565(np.array([255, 0, 255, 255], np.uint8))).sum() > W * H // 8, \
        f"{name}: llvmpipe drew almost nothing: the scene is broken"
    assert_conforms(scene, tiny.render(scene), expected)
