"""reflection_map (book 7.8): the rotating cube as a perfect mirror inside a box of six colours.

The cube map has one texel per face (+x red, -x green, +y blue, -y cyan, +z yellow, -z magenta; the printed
code binds the texture before creating it, reordered here). The vertex shader computes the reflection vector
R = reflect(eyePos, N) in eye coordinates per vertex, the rasterizer interpolates it, and the fragment shader
looks it up with textureCube. The rotation is examples/cube.py's (z negated, as the book's 4.12 does, so the
depth test keeps the nearer faces).
"""
import numpy as np

import cube
from tinygl import app, fragment_shader, vertex_shader
from tinygl.models import CUBE_FACES, CUBE_VERTICES, color_cube
from tinygl.mv import mult, rotateX, rotateY, rotateZ
from tinygl.shaders.glsl import mul, reflect, textureCube

FRAMES = 90
FACE_COLOURS = {"POSITIVE_X": (255, 0, 0, 255), "NEGATIVE_X": (0, 255, 0, 255), "POSITIVE_Y": (0, 0, 255, 255),
                "NEGATIVE_Y": (0, 255, 255, 255), "POSITIVE_Z": (255, 255, 0, 255),
                "NEGATIVE_Z": (255, 0, 255, 255)}


def face_normals():
    """quad()'s normals: normalize(cross(b - a, c - b)) of each face, six times, w = 0."""
    normals = []
    for a, b, c, _d in CUBE_FACES:
        va, vb, vc = (CUBE_VERTICES[k, :3].astype(np.float64) for k in (a, b, c))
        n = np.cross(vb - va, vc - vb)
        normals += [np.append(n / np.linalg.norm(n), 0.0)] * 6
    return np.array(normals, np.float32)


@vertex_shader(attributes={"vPosition": "vec4", "Normal": "vec4"}, uniforms={"theta": "vec3"}, varyings={"R": "vec3"})
def vshader(a, u):
    tx, ty, tz = u["theta"]
    model_view = mult(rotateZ(tz), mult(rotateY(ty), rotateX(tx)))
    eye_pos = mul(model_view, a["vPosition"])
    n = mul(model_view, a["Normal"])
    position = eye_pos.copy()
    position[:, 2] = -position[:, 2]
    return position, {"R": reflect(eye_pos[:, :3], n[:, :3])}  # R = reflect(eyePos.xyz, N.xyz);


@fragment_shader(varyings={"R": "vec3"}, uniforms={"texMap": "samplerCube"})
def fshader(v, u, b):
    return textureCube(u["texMap"], v["R"])


def init(gl):
    program = app.setup_program(gl, vshader, fshader, depth_test=True)
    points, _colors = color_cube()
    app.attribute(gl, program, "Normal", face_normals(), 4)
    app.attribute(gl, program, "vPosition", points, 4)
    gl.activeTexture(gl.TEXTURE0)
    cube_map = gl.createTexture()
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, cube_map)
    for face, rgba in FACE_COLOURS.items():
        gl.texImage2D(getattr(gl, f"TEXTURE_CUBE_MAP_{face}"), 0, gl.RGBA, 1, 1, 0, gl.RGBA, gl.UNSIGNED_BYTE,
                      np.array(rgba, np.uint8))
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, gl.NEAREST)
    gl.uniform1i(gl.getUniformLocation(program, "texMap"), 0)
    return {"theta": np.array(cube.INITIAL_THETA), "axis": 0, "count": len(points),
            "thetaLoc": gl.getUniformLocation(program, "theta")}


on_event = cube.on_event
render = cube.render

if __name__ == "__main__":
    app.run(__import__(__name__))
