"""cube (book 4.6 and 4.12): the colour cube spinning about one axis at a time, drawn with drawArrays.

As in the book the rotation is built in the vertex shader from the uniform ``theta`` (degrees per
axis). The printed shader's ``rz`` is Rz(-theta); this one builds Rz(theta) and
applies x, then y, then z, the same order as cube_spin's matrix. z is negated after the
rotation so that the default view volume looks down -z (the book's ``gl_Position.z = -gl_Position.z``).
A tap or button press cycles the rotation axis, as the book's three buttons do.
"""
import numpy as np

from tinygl import app, fragment_shader, vertex_shader
from tinygl.models import color_cube
from tinygl.mv import mult, rotateX, rotateY, rotateZ
from tinygl.shaders.glsl import mul

FRAMES = 90
DEGREES_PER_FRAME = 2.0
INITIAL_THETA = (30.0, 30.0, 0.0)  # so the first frame already shows three faces


@vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4"}, uniforms={"theta": "vec3"},
               varyings={"fColor": "vec4"})
def vshader(a, u):
    """gl_Position = rz * ry * rx * vPosition; gl_Position.z = -gl_Position.z; fColor = vColor;"""
    tx, ty, tz = u["theta"]
    rotation = mult(rotateZ(tz), mult(rotateY(ty), rotateX(tx)))
    position = mul(rotation, a["vPosition"])
    position[:, 2] = -position[:, 2]
    return position, {"fColor": a["vColor"]}


@fragment_shader(varyings={"fColor": "vec4"})
def fshader(v, u, b):
    return v["fColor"]


def init(gl):
    program = app.setup_program(gl, vshader, fshader, depth_test=True)
    points, colors = color_cube()
    app.attribute(gl, program, "vColor", colors, 4)
    app.attribute(gl, program, "vPosition", points, 4)
    return {"theta": np.array(INITIAL_THETA), "axis": 0, "count": len(points),
            "thetaLoc": gl.getUniformLocation(program, "theta")}


def on_event(scene, event):
    if event.kind in ("touch_down", "button_down"):
        scene["axis"] = (scene["axis"] + 1) % 3


def advance(scene, frame):
    """Turn the cube about the current axis (the book's ``theta[axis] += 2.0``), from frame 1 on."""
    if frame:
        scene["theta"][scene["axis"]] += DEGREES_PER_FRAME


def render(gl, scene, frame):
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
    advance(scene, frame)
    gl.uniform3fv(scene["thetaLoc"], scene["theta"])
    gl.drawArrays(gl.TRIANGLES, 0, scene["count"])


if __name__ == "__main__":
    app.run(__import__(__name__))
