"""translucent (book 7.10.3, opacity and blending): opaque polygons first with the depth test, then
translucent ones with blending on and depth writes off, as the book orders them: an opaque colour cube
turning behind and through three translucent coloured squares (alpha 0.5, SRC_ALPHA / ONE_MINUS_SRC_ALPHA).

gl.depthMask(gl.FALSE) keeps the translucent squares from hiding each other while they are still tested
against the opaque cube, so where the cube pokes through a square it is drawn over it.
"""
import numpy as np

from tinygl import app, fragment_shader, vertex_shader
from tinygl.models import color_cube
from tinygl.mv import flatten, mult, ortho, rotate_x, rotate_y
from tinygl.shaders.glsl import mul

FRAMES = 60
DEGREES_PER_FRAME = 3.0
ALPHA = 0.5
# Three squares at different depths (z), overlapping each other and the cube.
SQUARES = [((-0.9, -0.2), (0.3, 0.9), 0.4, (1.0, 0.0, 0.0)), ((-0.3, -0.9), (0.9, 0.3), 0.0, (0.0, 0.8, 0.0)),
           ((-0.6, -0.6), (0.6, 0.6), -0.4, (0.0, 0.3, 1.0))]


@vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4"}, uniforms={"modelView": "mat4"},
               varyings={"fColor": "vec4"})
def vshader(a, u):
    return mul(u["modelView"], a["vPosition"]), {"fColor": a["vColor"]}


@fragment_shader(varyings={"fColor": "vec4"})
def fshader(v, u, b):
    return v["fColor"]


def squares() -> tuple[np.ndarray, np.ndarray]:
    """Two triangles per square, back to front as listed, with colour alpha ALPHA."""
    points, colors = [], []
    for (x0, y0), (x1, y1), z, rgb in SQUARES:
        for x, y in ((x0, y0), (x1, y0), (x1, y1), (x0, y0), (x1, y1), (x0, y1)):
            points.append((x, y, z, 1.0))
            colors.append((*rgb, ALPHA))
    return np.array(points), np.array(colors)


def init(gl):
    program = app.setup_program(gl, vshader, fshader, depth_test=True)
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA)
    cube_points, cube_colors = color_cube()
    square_points, square_colors = squares()
    app.attribute(gl, program, "vPosition", np.concatenate([cube_points, square_points]), 4)
    app.attribute(gl, program, "vColor", np.concatenate([cube_colors, square_colors]), 4)
    return {"cube": len(cube_points), "squares": len(square_points),
            "modelView": gl.getUniformLocation(program, "modelView")}


def render(gl, scene, frame):
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
    angle = 25.0 + DEGREES_PER_FRAME * frame
    cube_view = mult(ortho(-1, 1, -1, 1, -1, 1), mult(rotate_x(30.0), rotate_y(angle)))
    gl.uniformMatrix4fv(scene["modelView"], False, flatten(cube_view))
    gl.depthMask(gl.TRUE)
    gl.disable(gl.BLEND)
    gl.drawArrays(gl.TRIANGLES, 0, scene["cube"])  # opaque first
    gl.uniformMatrix4fv(scene["modelView"], False, flatten(ortho(-1, 1, -1, 1, -1, 1)))
    gl.depthMask(gl.FALSE)  # translucent: tested against the opaque depth, never written
    gl.enable(gl.BLEND)
    gl.drawArrays(gl.TRIANGLES, scene["cube"], scene["squares"])
    gl.depthMask(gl.TRUE)


if __name__ == "__main__":
    app.run(__import__(__name__))
