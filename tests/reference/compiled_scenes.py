"""The conformance scenes with their shaders in the compiled form (tinygl.shaders.compiled).

Each batch shader of tests/reference/scenes.py that has a compiled twin here (same declarations, same
arithmetic) is swapped for it; scenes.py's GLSL twins stay, so llvmpipe renders the same scene. Scenes with
point draws are left out: the compiled vertex form has no gl_PointSize output.
"""
from __future__ import annotations

import math
from dataclasses import replace

from reference import compiled_textures
from reference import scenes as S

from tinygl.core import enums as E
from tinygl.shaders import book_compiled
from tinygl.shaders.compiled import compiled_fragment_shader, compiled_vertex_shader
from tinygl.shaders.scalar import mul


@compiled_vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4"},
                        uniforms={"mvp": "mat4", "pointSize": "float"}, varyings={"fColor": "vec4"})
def color_vs(a, u):
    return mul(u.mvp, a.vPosition), (a.vColor,)


@compiled_fragment_shader(varyings={"fColor": "vec4"})
def color_fs(v, u, b):
    return v.fColor


@compiled_fragment_shader(varyings={"fColor": "vec4"})
def facing_fs(v, u, b):
    c = v.fColor
    return c if b.FrontFacing else (1.0 - c[0] * 1.0, 1.0 - c[1] * 1.0, 1.0 - c[2] * 1.0, 1.0 - c[3] * 0.0)


@compiled_fragment_shader(varyings={"fColor": "vec4"}, uniforms={"size": "vec2"})
def frag_coord_fs(v, u, b):
    fc = b.FragCoord
    return (fc[0] / u.size[0], fc[1] / u.size[1], fc[2], 1.0)


@compiled_fragment_shader(varyings={"fColor": "vec4"}, discard=True)
def discard_fs(v, u, b):
    fc = b.FragCoord
    cell = (math.floor(fc[0] / 4.0) + math.floor(fc[1] / 4.0)) % 2.0
    return v.fColor, cell == 1.0


TWINS = {
    S.COLOR.name: S.ShaderPair("color_compiled", color_vs, color_fs, S.COLOR.glsl_vertex, S.COLOR.glsl_fragment),
    S.FACING.name: S.ShaderPair("facing_compiled", color_vs, facing_fs, S.FACING.glsl_vertex, S.FACING.glsl_fragment),
    S.FRAG_COORD.name: S.ShaderPair("frag_coord_compiled", color_vs, frag_coord_fs, S.FRAG_COORD.glsl_vertex,
                                    S.FRAG_COORD.glsl_fragment),
    S.DISCARD.name: S.ShaderPair("discard_compiled", color_vs, discard_fs, S.DISCARD.glsl_vertex,
                                 S.DISCARD.glsl_fragment),
    S.LIT.name: S.ShaderPair("lit_compiled", *book_compiled.gouraud_blinn_phong, S.LIT.glsl_vertex,
                             S.LIT.glsl_fragment),
    S.PHONG.name: S.ShaderPair("phong_compiled", *book_compiled.phong_per_fragment, S.PHONG.glsl_vertex,
                               S.PHONG.glsl_fragment),
}
LIT_COMPILED, PHONG_COMPILED, COLOR_COMPILED = TWINS[S.LIT.name], TWINS[S.PHONG.name], TWINS[S.COLOR.name]


def compiled_twin(scene: S.Scene) -> S.Scene | None:
    """The scene with every shader swapped for its compiled twin (the textured ones: compiled_textures), or None if
    some draw has none (or draws points)."""
    steps = []
    for step in scene.steps:
        if not step.is_clear:
            twin = TWINS.get(step.shaders.name) or compiled_textures.twin_of(step.shaders)
            if twin is None or step.mode == E.POINTS:
                return None
            step = replace(step, shaders=twin)
        steps.append(step)
    return replace(scene, name=scene.name + "_compiled", steps=steps)


def compiled_scenes() -> list[S.Scene]:
    """Every conformance scene that has a compiled twin, as that twin."""
    return [t for t in (compiled_twin(s) for s in S.conformance_scenes()) if t is not None]
