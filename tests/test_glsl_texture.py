"""glsl's derivatives and texture lookups on hand-made quads: fine dFdx/dFdy, the stage rules of the Lod and bias
forms, projection, and the LOD the quads give (expected values worked out by hand)."""
from __future__ import annotations

import numpy as np
import pytest

from tinygl.pipeline import sampler as S
from tinygl.shaders import glsl


def _quad(v00, v10, v01, v11):
    """One quad's rows in the pipeline's order: (x0, y0), (x0 + 1, y0), (x0, y0 + 1), (x0 + 1, y0 + 1)."""
    return np.array([v00, v10, v01, v11], np.float64).reshape(4, -1)


def test_fine_derivatives():
    v = _quad(1.0, 3.0, 10.0, 16.0)
    assert glsl.dFdx(v)[:, 0].tolist() == [2.0, 2.0, 6.0, 6.0]     # each row's own right - left
    assert glsl.dFdy(v)[:, 0].tolist() == [9.0, 13.0, 9.0, 13.0]   # each column's own upper - lower
    assert glsl.fwidth(v)[:, 0].tolist() == [11.0, 15.0, 15.0, 19.0]
    assert (glsl.dFdx(np.array([1.0, 2.0])) == 0).all()  # a constant
    with pytest.raises(ValueError):
        glsl.dFdx(np.zeros((6, 1)))  # not whole quads


def _levels_texture(stage="fragment", cube=False):
    """An 8x8 texture whose levels are red 10, 20, 30, 40, trilinear."""
    chain = []
    for i in range(4):
        img = np.zeros((8 >> i, 8 >> i, 4), np.uint8)
        img[..., 0] = 10 * (i + 1)
        img[..., 3] = 255
        chain.append(img)
    arrays = S.pack([chain] * (6 if cube else 1), S.KIND_CUBE if cube else S.KIND_2D, S.NEAREST_MIPMAP_LINEAR,
                    S.NEAREST, S.REPEAT, S.REPEAT)
    return S.BoundTexture(0, cube, *arrays, stage=stage)


def test_texture2d_lod_from_the_quad():
    tex = _levels_texture()
    # s steps 1/4 per pixel in x: 2 texels of the 8-wide base -> lod 1 -> level 1 (red 20)
    coords = _quad((0.1, 0.1), (0.35, 0.1), (0.1, 0.1), (0.35, 0.1))
    assert np.allclose(glsl.texture2D(tex, coords)[:, 0] * 255, 20.0)
    assert np.allclose(glsl.texture2D(tex, coords, 1.5)[:, 0] * 255, 35.0)  # lod 2.5: halfway 30..40
    assert np.allclose(glsl.texture2D(tex, coords, -3.0)[:, 0] * 255, 10.0)  # magnified: level 0
    # texture2DProj divides by the last component first: q = 2 halves the derivative -> lod 0 -> magnified
    proj = np.column_stack([coords * 2.0, np.zeros(4), np.full(4, 2.0)])
    assert np.allclose(glsl.texture2DProj(tex, proj * [0.5, 0.5, 1, 1])[:, 0] * 255, 10.0)
    assert np.allclose(glsl.texture2DProj(tex, proj)[:, 0] * 255, 20.0)


def test_stage_rules():
    frag, vert = _levels_texture(), _levels_texture("vertex")
    coords = np.full((3, 2), 0.3)  # a vertex shader's rows are no quads
    assert np.allclose(glsl.texture2D(vert, coords)[:, 0] * 255, 10.0)  # LOD 0 in a vertex shader
    assert np.allclose(glsl.texture2DLod(vert, coords, 2.0)[:, 0] * 255, 30.0)
    assert np.allclose(glsl.texture2DLod(vert, coords, np.array([[0.5], [1.0], [3.0]]))[:, 0] * 255,
                       [15.0, 20.0, 40.0])
    with pytest.raises(ValueError, match="vertex-shader"):
        glsl.texture2DLod(frag, np.zeros((4, 2)), 1.0)
    with pytest.raises(ValueError, match="bias"):
        glsl.texture2D(vert, coords, 1.0)
    with pytest.raises(TypeError, match="samplerCube"):
        glsl.textureCube(frag, np.ones((4, 3)))
    with pytest.raises(TypeError, match="sampler uniform"):
        glsl.texture2D(0, coords)
    cube = _levels_texture("vertex", cube=True)
    assert np.allclose(glsl.textureCubeLod(cube, np.array([[1.0, 0.2, 0.1]]), 1.0)[:, 0] * 255, 20.0)


def test_derivatives_need_the_declaration_and_work_through_a_draw():
    import tinygl
    from tinygl import ShaderError, create_program, fragment_shader, vertex_shader

    @vertex_shader(attributes={"vPosition": "vec2"}, varyings={"x": "float"})
    def vs(a, u):
        p = a["vPosition"]
        return np.column_stack([p, np.zeros(len(p)), np.ones(len(p))]), {"x": p[:, 0]}

    def body(v, u, b):
        g = glsl.dFdx(v["x"])  # x goes -1..1 across 8 pixels: 0.25 per pixel
        return np.column_stack([g * 2.0, np.zeros((len(g), 2)), np.ones((len(g), 1))])

    gl = tinygl.create_context(8, 8)
    gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer())
    gl.bufferData(gl.ARRAY_BUFFER, np.array([-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1], np.float32), gl.STATIC_DRAW)
    gl.vertexAttribPointer(0, 2, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(0)
    gl.useProgram(create_program(gl, vs, fragment_shader(varyings={"x": "float"})(body)))
    with pytest.raises(ShaderError, match="derivatives=True"):
        gl.drawArrays(gl.TRIANGLES, 0, 6)
    gl.useProgram(create_program(gl, vs, fragment_shader(varyings={"x": "float"}, derivatives=True)(body)))
    gl.disable(gl.DITHER)
    gl.drawArrays(gl.TRIANGLES, 0, 6)
    assert gl.getError() == gl.NO_ERROR
    red = gl.readPixels(0, 0, 8, 8, gl.RGBA, gl.UNSIGNED_BYTE)[..., 0]
    assert (red == 132).all()  # 2 * 0.25 = 0.5 -> 128 in 8 bits -> 16 in 5 bits -> 132 read back
