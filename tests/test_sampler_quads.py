"""The textured quad loop (fused_quad_template.shade_quads with quad_lod's recorded coordinates) in whole frames: the
compiled form draws the batch form's frame bit for bit (the batch form filters each fragment alone with the scalar
filter tests/test_sampler_bits.py pins), where quads are cut by triangle edges (1-3 covered pixels), where a quad's
two rows come in two row_loop calls (rows wider than fused_raster.SPAN), and across mip level boundaries."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from reference import compiled_textures as CT
from reference import scenes as S
from reference.textures import TextureSpec, mip_chain
from test_conformance import tiny  # noqa: F401 - the fixture
from test_conformance_textures import _FLOOR, _FLOOR_TEX, _PROJ, BIAS, MAGENTA, TEX2D, _image, _level_chain

from tinygl.core import enums as E
from tinygl.pipeline.fused_raster import SPAN

_DETAILED = mip_chain(_image(64, 64, 2))
_LEVELS = _level_chain(64)   # one solid colour per level: a level chosen wrongly shows


def _fan(corners: np.ndarray, tex: np.ndarray, slices: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The quad cut into a fan of ``slices`` thin triangles from its first corner (bilinear in corners and tex along
    the far edges), so most 2x2 quads of the frame are cut by an edge."""
    ends = [corners[1] + (corners[2] - corners[1]) * k / (slices / 2) for k in range(slices // 2)]
    ends += [corners[2] + (corners[3] - corners[2]) * k / (slices / 2) for k in range(slices // 2 + 1)]
    tex_ends = [tex[1] + (tex[2] - tex[1]) * k / (slices / 2) for k in range(slices // 2)]
    tex_ends += [tex[2] + (tex[3] - tex[2]) * k / (slices / 2) for k in range(slices // 2 + 1)]
    positions = np.array([corners[0], *ends])
    coords = np.array([tex[0], *tex_ends])
    indices = np.array([(0, k, k + 1) for k in range(1, len(ends))], np.uint16).reshape(-1)
    return positions, coords, indices


def _floor(name: str, width: int, height: int, shaders: S.ShaderPair, spec: TextureSpec, slices: int = 0,
           extra: dict | None = None, state: S.State | None = None) -> S.Scene:
    positions, coords, indices = _FLOOR, _FLOOR_TEX, np.array([0, 1, 2, 0, 2, 3], np.uint16)
    if slices:
        positions, coords, indices = _fan(_FLOOR, _FLOOR_TEX, slices)
    draw = S.Draw(shaders, {"vPosition": S.f32(positions), "vTex": S.f32(coords)}, E.TRIANGLES,
                  {"mvp": _PROJ, "tex": spec, **(extra or {})}, state=state or S.State(),
                  indices=indices)   # stretched over a wide panel
    return S.Scene(name, width, height, [S.Clear(MAGENTA), draw])


FILTERS = {"trilinear": E.LINEAR_MIPMAP_LINEAR, "bilinear_mipmap_nearest": E.LINEAR_MIPMAP_NEAREST,
           "nearest_mipmap_linear": E.NEAREST_MIPMAP_LINEAR, "nearest_mipmap_nearest": E.NEAREST_MIPMAP_NEAREST}
SCENES = {}
for _name, _filter in FILTERS.items():
    for _chain_name, _chain in (("detailed", _DETAILED), ("levels", _LEVELS)):
        _spec = TextureSpec((_chain,), min_filter=_filter, mag_filter=E.LINEAR)
        SCENES[f"{_name}_{_chain_name}_fan"] = _floor(f"{_name}_{_chain_name}_fan", S.W, S.H, TEX2D, _spec, slices=40)
        SCENES[f"{_name}_{_chain_name}_wide"] = _floor(f"{_name}_{_chain_name}_wide", SPAN + 44, 40, TEX2D, _spec)
_BIAS_SPEC = TextureSpec((_LEVELS,), min_filter=E.LINEAR_MIPMAP_LINEAR, mag_filter=E.LINEAR)
# multiplied into the clear (DST_COLOR, ZERO): the fragments go back to ops.store_fragments instead of the direct 565 store
SCENES["trilinear_detailed_fan_multiplied"] = _floor(
    "trilinear_detailed_fan_multiplied", S.W, S.H, TEX2D, TextureSpec((_DETAILED,), min_filter=E.LINEAR_MIPMAP_LINEAR,
                                                                 mag_filter=E.LINEAR), slices=40,
    state=S.blend(E.DST_COLOR, E.ZERO))
SCENES["bias_fan_wide"] = _floor("bias_fan_wide", SPAN + 44, 40, BIAS, _BIAS_SPEC, slices=24, extra={"bias": 0.6})


@pytest.mark.parametrize("name", list(SCENES))
def test_the_quad_loop_draws_the_batch_frame(name: str, tiny: S.TinyglRenderer) -> None:
    scene = SCENES[name]
    batch = tiny.render(scene)
    assert len(np.unique(batch)) >= (4 if "levels" in name else 40), f"{name}: the batch frame is not textured"
    assert np.array_equal(tiny.render(CT.compiled_twin(scene)), batch), f"{name}: the compiled form differs"


def test_the_scenes_have_cut_quads_split_quads_and_level_boundaries(tiny: S.TinyglRenderer) -> None:
    """What the cases are there for: the fan's frame has many 2x2 quads with 1-3 pixels of one triangle (seen as
    quads whose pixels are not all drawn in the first slices alone); the wide frames have many rows of more than
    half the width of a row_loop call's scratch (max(width, SPAN) pixels), so such a row comes alone in a call and
    its quads' other row in the next; the level-coloured floor shows at least four levels."""
    frame = tiny.render(SCENES["nearest_mipmap_nearest_levels_wide"])
    assert len(np.unique(frame)) >= 5   # four level colours and the clear
    width = frame.shape[1]
    assert width > SPAN and ((frame != frame[0, 0]).sum(axis=1) > max(width, SPAN) // 2).sum() >= 8
    few = replace(SCENES["trilinear_detailed_fan"], steps=[
        s if s.is_clear else replace(s, indices=s.indices[:3 * 5]) for s in SCENES["trilinear_detailed_fan"].steps])
    drawn = tiny.render(few) != tiny.render(few)[0, 0]
    quads = drawn[:drawn.shape[0] // 2 * 2, :drawn.shape[1] // 2 * 2].reshape(drawn.shape[0] // 2, 2, -1, 2)
    partial = ((quads.sum(axis=(1, 3)) > 0) & (quads.sum(axis=(1, 3)) < 4)).sum()
    assert partial > 50
