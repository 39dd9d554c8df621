"""Compiled twins (tinygl.shaders.compiled) of the textured conformance shaders of tests/reference/textures.py.

Same declarations and arithmetic as the batch shaders; the GLSL twins stay, so llvmpipe renders the same scene.
The derivative scene has no twin: the compiled form's b.dFdx is the quad's coarse difference, the batch form's
glsl.dFdx the fine one.
"""
from __future__ import annotations

from dataclasses import replace

from reference import scenes as S
from reference.textures import (BIAS_FS_GLSL, CUBE_FS_GLSL, PROJ_FS_GLSL, TEX2D_FS_GLSL, TEX_VS_GLSL, _bias_fs,
                                _cube_fs, _proj_fs, _tex2d_fs, _tex_vs)

from tinygl.shaders.compiled import compiled_fragment_shader, compiled_vertex_shader
from tinygl.shaders.scalar import mul, texture2D, texture2DProj, textureCube


@compiled_vertex_shader(attributes={"vPosition": "vec4", "vTex": "vec4"}, uniforms={"mvp": "mat4"},
                        varyings={"fTex": "vec4"})
def tex_vs(a, u):
    return mul(u.mvp, a.vPosition), (a.vTex,)


@compiled_fragment_shader(varyings={"fTex": "vec4"}, uniforms={"tex": "sampler2D"})
def tex2d_fs(v, u, b):
    return texture2D(u.tex, (v.fTex[0], v.fTex[1]))


@compiled_fragment_shader(varyings={"fTex": "vec4"}, uniforms={"tex": "samplerCube"})
def cube_fs(v, u, b):
    return textureCube(u.tex, (v.fTex[0], v.fTex[1], v.fTex[2]))


@compiled_fragment_shader(varyings={"fTex": "vec4"}, uniforms={"tex": "sampler2D", "bias": "float"})
def bias_fs(v, u, b):
    return texture2D(u.tex, (v.fTex[0], v.fTex[1]), u.bias)


@compiled_fragment_shader(varyings={"fTex": "vec4"}, uniforms={"tex": "sampler2D"})
def proj_fs(v, u, b):
    return texture2DProj(u.tex, v.fTex)


# (batch vertex shader, batch fragment shader) -> the compiled pair, whatever the batch pair is named
TWINS = {
    (_tex_vs, _tex2d_fs): S.ShaderPair("tex2d_compiled", tex_vs, tex2d_fs, TEX_VS_GLSL, TEX2D_FS_GLSL),
    (_tex_vs, _cube_fs): S.ShaderPair("texcube_compiled", tex_vs, cube_fs, TEX_VS_GLSL, CUBE_FS_GLSL),
    (_tex_vs, _bias_fs): S.ShaderPair("texbias_compiled", tex_vs, bias_fs, TEX_VS_GLSL, BIAS_FS_GLSL),
    (_tex_vs, _proj_fs): S.ShaderPair("texproj_compiled", tex_vs, proj_fs, TEX_VS_GLSL, PROJ_FS_GLSL),
}
TEX2D_COMPILED = TWINS[(_tex_vs, _tex2d_fs)]


def twin_of(shaders: S.ShaderPair) -> S.ShaderPair | None:
    """The compiled twin of a textured batch pair, or None."""
    return TWINS.get((shaders.vertex, shaders.fragment))


def compiled_twin(scene: S.Scene) -> S.Scene | None:
    """The textured scene with every shader swapped for its compiled twin, or None if a draw has none."""
    steps = []
    for step in scene.steps:
        if not step.is_clear:
            twin = twin_of(step.shaders)
            if twin is None:
                return None
            step = replace(step, shaders=twin)
        steps.append(step)
    return replace(scene, name=scene.name + "_compiled", steps=steps)
