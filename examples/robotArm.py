"""robotArm (book 9.3): base, lower arm and upper arm, each the colour cube scaled into place by an
instance matrix, posed by the joint angles theta[Base], theta[LowerArm], theta[UpperArm].

Driven by the joystick (sample mode: the stick's measure is read every frame): left/right turns
the base, up/down bends the lower arm; buttons A and B (or the arrow keys of a 5-way switch)
bend the upper arm by 10 degrees per press.
"""
from cube_spin import vshader

import cube
from tinygl import app
from tinygl.input import Valuator, sample
from tinygl.models import color_cube
from tinygl.mv import flatten, mult, ortho, rotate, scalem, translate

BASE_HEIGHT, BASE_WIDTH = 2.0, 5.0
LOWER_ARM_HEIGHT, LOWER_ARM_WIDTH = 5.0, 0.5
UPPER_ARM_HEIGHT, UPPER_ARM_WIDTH = 5.0, 0.5
BASE, LOWER_ARM, UPPER_ARM = 0, 1, 2
STICK_DEG_PER_S = 90.0
KEY_STEP = 10.0


def start(window):
    gl = window.gl
    program = app.setup_program(gl, vshader, cube.fshader, clear_color=(0.9, 0.9, 0.9, 1.0), depth_test=True)
    points, colors = color_cube()
    app.attribute(gl, program, "vColor", colors, 4)
    app.attribute(gl, program, "vPosition", points, 4)
    mv_loc = gl.getUniformLocation(program, "modelViewMatrix")
    aspect = window.canvas.height / window.canvas.width
    # ortho(-10, 10, ...) of the book, widened to the panel's shape, the arm's foot near the bottom
    camera = mult(ortho(-10, 10, -10 * aspect, 10 * aspect, -10, 10),
                  mult(translate(0, -6, 0), mult(rotate(20, 1, 0, 0), rotate(-30, 0, 1, 0))))
    theta = [0.0, 30.0, -60.0]
    stick_x, stick_y = Valuator(axis=0).listen(window), Valuator(axis=1).listen(window)

    def keydown(event):
        if event.key in ("A", "ArrowUp", "ArrowRight"):
            theta[UPPER_ARM] += KEY_STEP
        elif event.key in ("B", "ArrowDown", "ArrowLeft"):
            theta[UPPER_ARM] -= KEY_STEP
    window.addEventListener("keydown", keydown)

    def part(model_view, width, height):
        instance = mult(translate(0.0, 0.5 * height, 0.0), scalem(width, height, width))
        gl.uniformMatrix4fv(mv_loc, False, flatten(mult(camera, mult(model_view, instance))))
        gl.drawArrays(gl.TRIANGLES, 0, len(points))

    last = [None]

    def render(timestamp):
        dt = 0.0 if last[0] is None else (timestamp - last[0]) / 1000.0
        last[0] = timestamp
        theta[BASE] += STICK_DEG_PER_S * sample(stick_x) * dt
        theta[LOWER_ARM] = min(90.0, max(-90.0, theta[LOWER_ARM] - STICK_DEG_PER_S * sample(stick_y) * dt))
        gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
        model_view = rotate(theta[BASE], 0, 1, 0)
        part(model_view, BASE_WIDTH, BASE_HEIGHT)
        model_view = mult(model_view, mult(translate(0.0, BASE_HEIGHT, 0.0), rotate(theta[LOWER_ARM], 0, 0, 1)))
        part(model_view, LOWER_ARM_WIDTH, LOWER_ARM_HEIGHT)
        model_view = mult(model_view, mult(translate(0.0, LOWER_ARM_HEIGHT, 0.0), rotate(theta[UPPER_ARM], 0, 0, 1)))
        part(model_view, UPPER_ARM_WIDTH, UPPER_ARM_HEIGHT)
        window.requestAnimFrame(render)
    render(0.0)
    return theta


if __name__ == "__main__":
    app.run(__import__(__name__))
