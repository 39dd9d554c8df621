"""shadow (book 5.10.1): a red square and its projected shadow on the plane y = 0 from a light that
circles above it, drawn by changing the model-view matrix.

The shaders and the shadow matrix are tinygl.shaders.book's: M has M[3][1] = -1/y_l and M[3][3] = 0
(the printed code indexes the wrong elements).
"""
import numpy as np

from tinygl import app
from tinygl.mv import flatten, lookAt, mult, ortho, vec3, vec4
from tinygl.shaders import book

FRAMES = 63  # theta += 0.1 per frame: one turn of the light
SQUARE = [vec4(-0.5, 0.5, -0.5, 1.0), vec4(-0.5, 0.5, 0.5, 1.0), vec4(0.5, 0.5, 0.5, 1.0),
          vec4(0.5, 0.5, -0.5, 1.0)]
RED = vec4(1.0, 0.0, 0.0, 1.0)
BLACK = vec4(0.0, 0.0, 0.0, 1.0)
EYE, AT, UP = vec3(1.0, 1.0, 1.0), vec3(0.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0)



def init(gl):
    program = app.setup_program(gl, *book.shadow, depth_test=True)
    app.attribute(gl, program, "vPosition", flatten(SQUARE), 4)
    gl.uniformMatrix4fv(gl.getUniformLocation(program, "projectionMatrix"), False,
                        flatten(ortho(-1.5, 1.5, -1.5, 1.5, -4.0, 4.0)))
    return {"mvLoc": gl.getUniformLocation(program, "modelViewMatrix"),
            "colorLoc": gl.getUniformLocation(program, "fColor")}


def render(gl, scene, frame):
    theta = 0.1 * frame
    light = vec3(np.sin(theta), 2.0, np.cos(theta))
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
    model_view = lookAt(EYE, AT, UP)
    gl.uniformMatrix4fv(scene["mvLoc"], False, flatten(model_view))
    gl.uniform4fv(scene["colorLoc"], RED)
    gl.drawArrays(gl.TRIANGLE_FAN, 0, 4)
    gl.uniformMatrix4fv(scene["mvLoc"], False, flatten(mult(model_view, book.shadow_matrix(light))))
    gl.uniform4fv(scene["colorLoc"], BLACK)
    gl.drawArrays(gl.TRIANGLE_FAN, 0, 4)


if __name__ == "__main__":
    app.run(__import__(__name__))
