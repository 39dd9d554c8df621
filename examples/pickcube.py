"""pickcube (book 3.9): tap a face of the cube and it lights up cyan; tap it again to restore it.

Picking by ray casting: the tap's clip point is un-projected through (projection * model-view)^-1
into a ray in the cube's frame, tested against its extent (the box) and then its twelve
triangles (tinygl.interact.pick); the triangle index gives the face. A label names the face.
"""
import numpy as np
from cube_spin import vshader

import cube
from tinygl import app, ui
from tinygl.interact import Pickable, pick
from tinygl.models import CUBE_FACES, CUBE_INDICES, CUBE_VERTICES, color_cube
from tinygl.mv import flatten, mat4, mult, rotateX, rotateY, scalem

FACE_NAMES = ["front (+z)", "right (+x)", "bottom (-y)", "top (+y)", "back (-z)", "left (-x)"]
LIT = np.array([0.0, 1.0, 1.0, 1.0], dtype=np.float32)   # cyan: the one corner colour no face has


def start(window):
    gl = window.gl
    program = app.setup_program(gl, vshader, cube.fshader, clear_color=(0.3, 0.3, 0.3, 1.0), depth_test=True)
    points, colors = color_cube(face_colors=True)
    color_buffer = gl.createBuffer()
    gl.bindBuffer(gl.ARRAY_BUFFER, color_buffer)
    gl.bufferData(gl.ARRAY_BUFFER, colors, gl.STATIC_DRAW)
    loc = gl.getAttribLocation(program, "vColor")
    gl.vertexAttribPointer(loc, 4, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(loc)
    app.attribute(gl, program, "vPosition", points, 4)
    mv_loc = gl.getUniformLocation(program, "modelViewMatrix")
    model = mult(rotateY(-35.0), rotateX(25.0))
    eye = scalem(1, 1, -1)                          # as cube_spin: look down -z in the default volume
    gl.uniformMatrix4fv(mv_loc, False, flatten(mult(eye, model)))
    cube_object = Pickable("cube", model, (-0.5,) * 3, (0.5,) * 3, CUBE_VERTICES[CUBE_INDICES].reshape(12, 3, 4))
    lit = [False] * len(CUBE_FACES)
    layer = ui.Layer()
    label = layer.add(ui.Label(4, 4, 200, 18, "tap a face"))
    window.layers.append(layer)

    def click(event):
        hit = pick(event.clipX, event.clipY, eye, mat4(), [cube_object])
        if hit is None:
            label.text = "nothing there"
            return
        face = hit.face // 2                         # two triangles per face, in CUBE_FACES order
        lit[face] = not lit[face]
        gl.bindBuffer(gl.ARRAY_BUFFER, color_buffer)
        gl.bufferSubData(gl.ARRAY_BUFFER, 16 * 6 * face, np.tile(LIT if lit[face] else colors[6 * face], (6, 1)))
        label.text = FACE_NAMES[face]
    window.addEventListener("click", click)

    def render(_timestamp):
        gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
        gl.drawArrays(gl.TRIANGLES, 0, len(points))
        window.requestAnimFrame(render)
    render(0.0)
    return lit


if __name__ == "__main__":
    app.run(__import__(__name__))
