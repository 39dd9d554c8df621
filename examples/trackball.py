"""trackball (book 4.13.2-4.14): the colour cube turned by a virtual trackball kept as a quaternion.

Drag a finger across the panel to turn the cube; lift it while moving and the cube keeps turning
(the frictionless trackball); touch again to stop it. On a board with a stick the stick turns it
too. The rotation is q <- quat(angle, p1 x p2) q per finger movement (tinygl.interact.Trackball),
sent as the model-view matrix.
"""
from cube_spin import vshader

import cube
from tinygl import app
from tinygl.interact import Trackball
from tinygl.models import color_cube
from tinygl.mv import flatten, mult, quat, scalem


def start(window):
    gl = window.gl
    program = app.setup_program(gl, vshader, cube.fshader, depth_test=True)
    points, colors = color_cube()
    app.attribute(gl, program, "vColor", colors, 4)
    app.attribute(gl, program, "vPosition", points, 4)
    mv_loc = gl.getUniformLocation(program, "modelViewMatrix")
    ball = Trackball().attach(window)
    ball.q = quat(30.0, (1.0, 1.0, 0.0))           # start turned so three faces show

    def render(timestamp):
        ball.update(timestamp)
        gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
        gl.uniformMatrix4fv(mv_loc, False, flatten(mult(scalem(1, 1, -1), ball.matrix())))
        gl.drawArrays(gl.TRIANGLES, 0, len(points))
        window.requestAnimFrame(render)
    render(0.0)
    return ball


if __name__ == "__main__":
    app.run(__import__(__name__))
