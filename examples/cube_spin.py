"""cube_spin (book 4.11-4.12): the spinning cube with its rotation computed in the application and
sent as a model-view matrix uniform (uniformMatrix4fv of MV.js's flatten, column-major).

The rotation order (x, then y, then z) matches cube.py's shader-built version, so both programs
show the same frames (the printed versions disagree).
"""
import cube
import numpy as np

from tinygl import app, vertex_shader
from tinygl.models import color_cube
from tinygl.mv import flatten, mult, rotateX, rotateY, rotateZ, scalem
from tinygl.shaders.glsl import mul

FRAMES = 90
on_event = cube.on_event


@vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4"}, uniforms={"modelViewMatrix": "mat4"},
               varyings={"fColor": "vec4"})
def vshader(a, u):
    """fColor = vColor; gl_Position = modelViewMatrix * vPosition;"""
    return mul(u["modelViewMatrix"], a["vPosition"]), {"fColor": a["vColor"]}


def init(gl):
    program = app.setup_program(gl, vshader, cube.fshader, depth_test=True)
    points, colors = color_cube()
    app.attribute(gl, program, "vColor", colors, 4)
    app.attribute(gl, program, "vPosition", points, 4)
    return {"theta": np.array(cube.INITIAL_THETA), "axis": 0, "count": len(points),
            "mvLoc": gl.getUniformLocation(program, "modelViewMatrix")}


def render(gl, scene, frame):
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
    cube.advance(scene, frame)
    tx, ty, tz = scene["theta"]
    # scalem(1, 1, -1) plays the part of cube.py's z negation: look down -z in the default volume.
    model_view = mult(scalem(1, 1, -1), mult(rotateZ(tz), mult(rotateY(ty), rotateX(tx))))
    gl.uniformMatrix4fv(scene["mvLoc"], False, flatten(model_view))
    gl.drawArrays(gl.TRIANGLES, 0, scene["count"])


if __name__ == "__main__":
    app.run(__import__(__name__))
