"""Compiled textured shaders (tinygl.shaders.scalar_texture): every textured conformance scene with a compiled twin
draws its batch twin's frame bit for bit and conforms to Mesa llvmpipe (tests/test_conformance.py's contract),
lines (the row form) and vertex-shader lookups included; misuse is a clear error."""
from __future__ import annotations

import os
import subprocess
import sys
import zlib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from reference import compiled_textures as CT
from reference import llvmpipe
from reference import scenes as S
from reference.textures import _tex_vs
from test_conformance import assert_conforms, ref, tiny  # noqa: F401 - the fixtures
from test_conformance_textures import SCENES, TEX2D, _image, _scene

from tinygl import fragment_shader, vertex_shader
from tinygl.core import enums as E
from tinygl.core.state import RenderState
from tinygl.gl.framebuffer import Framebuffer
from tinygl.gl.program import Program
from tinygl.pipeline import draw as D
from tinygl.pipeline import sampler as SM
from tinygl.shaders import glsl
from tinygl.shaders.compiled import compiled_fragment_shader, compiled_vertex_shader
from tinygl.shaders.scalar import mul, texture2D, texture2DLod, textureCube

TWINS = {name: twin for name, twin in ((n, CT.compiled_twin(s)) for n, s in SCENES.items()) if twin is not None}


def test_every_textured_scene_but_the_derivative_one_has_a_twin() -> None:
    assert set(SCENES) - set(TWINS) == {"tex_derivatives"} and len(TWINS) >= 28


@pytest.mark.parametrize("name", list(TWINS))
def test_compiled_textured_scene_is_its_batch_twin_bit_for_bit(name: str, tiny: S.TinyglRenderer) -> None:
    batch = tiny.render(SCENES[name])
    assert (batch != batch[0, 0]).sum() > 1000, f"{name}: the batch frame is almost empty"
    assert np.array_equal(tiny.render(TWINS[name]), batch), f"{name}: the compiled form differs from the batch form"


@pytest.mark.parametrize("name", list(TWINS))
def test_compiled_textured_scene_matches_llvmpipe(name: str, ref: llvmpipe.Llvmpipe, tiny: S.TinyglRenderer) -> None:
    twin = TWINS[name]
    assert_conforms(twin, tiny.render(twin), ref.render(twin))


def _lines_of(scene: S.Scene) -> S.Scene:
    """The scene's quad drawn as LINES along its edges and diagonals (the row form: quads of line pixels)."""
    steps = [replace(s, mode=E.LINES, indices=np.array([0, 1, 1, 2, 2, 3, 3, 0, 0, 2, 1, 3], np.uint16))
             if not s.is_clear else s for s in scene.steps]
    return replace(scene, name=scene.name + "_lines", steps=steps)


@pytest.mark.parametrize("name", ["tex_min_linear_mipmap_linear", "tex_levels_nearest_mipmap_nearest", "tex_proj",
                                  "cube_linear_mipmap_linear_spun"])
def test_textured_lines_take_the_row_form_bit_for_bit(name: str, tiny: S.TinyglRenderer) -> None:
    batch = tiny.render(_lines_of(SCENES[name]))
    assert (batch != batch[0, 0]).sum() > 200
    assert np.array_equal(tiny.render(_lines_of(TWINS[name])), batch)


# -- vertex-shader lookups: colour each vertex from a texture level chosen explicitly --------------------------

@vertex_shader(attributes={"vPosition": "vec4", "vTex": "vec4"}, uniforms={"mvp": "mat4", "tex": "sampler2D"},
               varyings={"fColor": "vec4"})
def _vtex_vs(a, u):
    return glsl.mul(u["mvp"], a["vPosition"]), {"fColor": glsl.texture2DLod(u["tex"], a["vTex"][:, :2], 1.6)}


@compiled_vertex_shader(attributes={"vPosition": "vec4", "vTex": "vec4"}, uniforms={"mvp": "mat4", "tex": "sampler2D"},
                        varyings={"fColor": "vec4"})
def _vtex_vs_compiled(a, u):
    return mul(u.mvp, a.vPosition), (texture2DLod(u.tex, (a.vTex[0], a.vTex[1]), 1.6),)


@fragment_shader(varyings={"fColor": "vec4"})
def _color_fs(v, u, b):
    return v["fColor"]


def test_vertex_shader_lookups_match_the_batch_form(ref: llvmpipe.Llvmpipe, tiny: S.TinyglRenderer) -> None:
    floor = SCENES["tex_min_linear_mipmap_linear"]
    tex = S.f32(np.array([[0.13, 0.21, 0, 1], [0.61, 0.33, 0, 1], [0.71, 0.93, 0, 1], [0.23, 0.77, 0, 1]]))
    base = replace(floor, steps=[s if s.is_clear else replace(s, attributes={**s.attributes, "vTex": tex})
                                 for s in floor.steps])
    glsl_vs = ("#version 330 core\nin vec4 vPosition; in vec4 vTex; uniform mat4 mvp; uniform sampler2D tex;"
               " out vec4 fColor;\nvoid main() { gl_Position = mvp * vPosition; fColor = textureLod(tex, vTex.xy, 1.6); }\n")
    glsl_fs = "#version 330 core\nin vec4 fColor; out vec4 fragColor;\nvoid main() { fragColor = fColor; }\n"
    batch, compiled = (replace(base, name=f"vtex_{k}", steps=[replace(s, shaders=S.ShaderPair(f"vtex_{k}", vs, _color_fs,
                                                                                              glsl_vs, glsl_fs))
                                                             if not s.is_clear else s for s in base.steps])
                       for k, vs in (("batch", _vtex_vs), ("compiled", _vtex_vs_compiled)))
    frame = tiny.render(batch)
    assert len(np.unique(frame)) > 20
    assert np.array_equal(tiny.render(compiled), frame)
    assert_conforms(batch, frame, ref.render(batch))


# -- misuse ---------------------------------------------------------------------------------------------------

@compiled_fragment_shader(varyings={"fTex": "vec4"}, uniforms={"tex": "sampler2D", "misuse": "int"})
def _misuse_fs(v, u, b):
    """One program for every misuse (a uniform picks it), so the tests below compile one fused loop, not three."""
    if u.misuse == 0:   # a dependent read: a coordinate from an earlier lookup
        c = texture2D(u.tex, (v.fTex[0], v.fTex[1]))
        return texture2D(u.tex, (c[0] * 3.0 + v.fTex[0], c[1]))
    if u.misuse == 1:   # texture2DLod, a vertex-shader function
        return texture2DLod(u.tex, (v.fTex[0], v.fTex[1]), 0.0)
    return textureCube(u.tex, (v.fTex[0], v.fTex[1], 1.0))   # a cube lookup on a sampler2D


def _draw_floor(misuse: int) -> None:
    scene = SCENES["tex_min_linear_mipmap_linear"]
    draw = scene.steps[1]
    spec = draw.uniforms["tex"]
    texels, levels, params = SM.pack([list(spec.images[0])], SM.KIND_2D, SM.LINEAR_MIPMAP_LINEAR, SM.LINEAR,
                                     SM.REPEAT, SM.REPEAT)
    fb = Framebuffer(S.W, S.H)
    attrs = {k: np.asarray(v, np.float64) for k, v in draw.attributes.items()}
    D.draw(Program(CT.tex_vs, _misuse_fs), attrs,
           {"mvp": draw.uniforms["mvp"], "tex": SM.BoundTexture(0, False, texels, levels, params), "misuse": misuse},
           E.TRIANGLES, draw.indices.astype(np.int64), RenderState(viewport=(0, 0, S.W, S.H)), fb)


def test_a_dependent_read_is_a_clear_error() -> None:
    with pytest.raises(ValueError, match="depend on an earlier lookup"):
        _draw_floor(0)


def test_texture2d_lod_in_a_fragment_shader_is_an_error() -> None:
    with pytest.raises(ValueError, match="vertex-shader function"):
        _draw_floor(1)


def test_a_cube_lookup_on_a_sampler2d_is_an_error() -> None:
    with pytest.raises(TypeError, match="samplerCube"):
        _draw_floor(2)


# The two scenes at a quarter of the panel's pixels: CPython runs the compiled loop per fragment there.
_NO_JIT_SCENES, _NO_JIT_SIZE = ("tex_levels_linear_mipmap_linear", "cube_linear_mipmap_linear_spun"), (80, 64)
_SUBPROCESS = f"""
import sys, zlib
from dataclasses import replace
sys.path[:0] = ["tests"]
from reference import scenes as S
from reference import compiled_textures as CT
import test_conformance_textures as T
r = S.TinyglRenderer()
print([zlib.crc32(r.render(replace(CT.compiled_twin(T.SCENES[n]), width={_NO_JIT_SIZE[0]}, height={_NO_JIT_SIZE[1]}))
                  .tobytes()) for n in {_NO_JIT_SCENES!r}])
"""


def test_same_textured_frames_with_numba_disabled(tiny: S.TinyglRenderer) -> None:
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    out = subprocess.run([sys.executable, "-c", _SUBPROCESS], env=env, cwd=Path(__file__).resolve().parent.parent,
                         capture_output=True, text=True, check=True).stdout
    frames = [tiny.render(replace(SCENES[n], width=_NO_JIT_SIZE[0], height=_NO_JIT_SIZE[1])) for n in _NO_JIT_SCENES]
    assert all(len(np.unique(f)) > 20 for f in frames)   # the batch form's frames: textured, minified
    assert out.strip() == str([zlib.crc32(f.tobytes()) for f in frames])


# -- the book's textured pairs (tinygl.shaders.book / book_compiled): the 7.5 cube and the 7.8 reflection map --

_TEXTURE_VS_GLSL = """#version 330 core
in vec4 vPosition; in vec4 vColor; in vec2 vTexCoord; uniform mat4 modelViewMatrix; uniform mat4 projectionMatrix;
out vec4 fColor; out vec2 fTexCoord;
void main() { fColor = vColor; fTexCoord = vTexCoord; gl_Position = projectionMatrix * modelViewMatrix * vPosition; }
"""
_TEXTURE_FS_GLSL = """#version 330 core
in vec4 fColor; in vec2 fTexCoord; uniform sampler2D texMap; out vec4 fragColor;
void main() { fragColor = fColor * texture(texMap, fTexCoord); }
"""
_REFLECT_VS_GLSL = """#version 330 core
in vec4 vPosition; in vec4 Normal; uniform mat4 modelViewMatrix; uniform mat4 projectionMatrix; out vec3 R;
void main() { vec4 eyePos = modelViewMatrix * vPosition; vec4 N = modelViewMatrix * Normal;
              R = reflect(eyePos.xyz, N.xyz); gl_Position = projectionMatrix * eyePos; }
"""
_REFLECT_FS_GLSL = """#version 330 core
in vec3 R; uniform samplerCube texMap; out vec4 fragColor;
void main() { fragColor = texture(texMap, R); }
"""


def _book_cube_scenes(angle: float) -> list[tuple[S.Scene, S.Scene]]:
    """(batch, compiled) scenes: the textured cube (mipmapped checker times the face colours) and the mirror cube
    in a six-colour cube map, depth tested and culled, under perspective."""
    from reference.textures import TextureSpec, mip_chain

    from tinygl.shaders import book, book_compiled
    pos, col = S.cube()
    p = np.asarray(pos, np.float64).reshape(-1, 3, 3)
    normals = np.repeat(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 1]), 3, axis=0)
    normals = np.column_stack([normals / np.linalg.norm(normals, axis=1, keepdims=True), np.zeros(len(normals))])
    corner = np.array([[0, 0], [1, 0], [1, 1], [0, 0], [1, 1], [0, 1]], np.float64) * 2.37 + 0.013
    tex = np.tile(corner, (6, 1))
    checker = np.kron((np.indices((8, 8)).sum(axis=0) % 2) * 200 + 40, np.ones((4, 4), np.int64)).astype(np.uint8)
    image = np.dstack([checker, checker, 255 - checker, np.full_like(checker, 255)])
    spec2d = TextureSpec((mip_chain(image),), min_filter=E.LINEAR_MIPMAP_LINEAR, mag_filter=E.LINEAR)
    faces = tuple(mip_chain(_image(8, 8, 20 + f)) for f in range(6))
    cube = TextureSpec(faces, cube=True, min_filter=E.LINEAR, mag_filter=E.LINEAR)
    mv = S.translation(0, 0, -3.4) @ S.rotation((1.0, 0.7, 0.2), angle)
    proj = S.perspective(60.0, S.W / S.H, 0.5, 10.0)
    state = S.State(enable=(E.DEPTH_TEST, E.CULL_FACE))
    out = []
    for pair, compiled_pair, attrs, texture, vs, fs in (
            (book.texture_color, book_compiled.texture_color, {"vColor": col, "vTexCoord": S.f32(tex)}, spec2d,
             _TEXTURE_VS_GLSL, _TEXTURE_FS_GLSL),
            (book.reflection_map, book_compiled.reflection_map, {"Normal": S.f32(normals)}, cube, _REFLECT_VS_GLSL,
             _REFLECT_FS_GLSL)):
        scenes = []
        for kind, (vertex, fragment) in (("batch", pair), ("compiled", compiled_pair)):
            draw = S.Draw(S.ShaderPair(f"book_{fs[-30:]}_{kind}", vertex, fragment, vs, fs),
                          {"vPosition": pos, **attrs}, E.TRIANGLES,
                          {"modelViewMatrix": mv, "projectionMatrix": proj, "texMap": texture}, state)
            scenes.append(S.Scene(f"book_{kind}", S.W, S.H, [S.Clear((0.05, 0.05, 0.05, 1.0), 1.0), draw]))
        out.append(tuple(scenes))
    return out


@pytest.mark.parametrize("angle", [20.0, 113.0])
def test_the_books_textured_pairs_compiled_draw_the_batch_frame_and_match_llvmpipe(
        angle: float, ref: llvmpipe.Llvmpipe, tiny: S.TinyglRenderer) -> None:
    for batch, compiled in _book_cube_scenes(angle):
        frame = tiny.render(batch)
        assert len(np.unique(frame)) > 30
        assert np.array_equal(tiny.render(compiled), frame)
        assert_conforms(batch, frame, ref.render(batch))
