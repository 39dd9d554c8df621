"""paint (book 3.10, 3.11): a finger paints strokes in the colour chosen from the menu, with a
brush size from the slider; "Clear" starts over. A stroke is a trail of round points
(gl_PointSize from the brush) spaced along every finger movement, kept on the GPU with bufferSubData.
"""
import math

import numpy as np
from cad1 import color_menu
from square import COLORS

from tinygl import app, fragment_shader, ui, vertex_shader

MAX_POINTS = 4000


@vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4", "vSize": "float"}, varyings={"fColor": "vec4"})
def vshader(a, u):
    """gl_Position = vPosition; gl_PointSize = vSize; fColor = vColor;"""
    return a["vPosition"], {"fColor": a["vColor"], "gl_PointSize": a["vSize"][:, 0]}


@fragment_shader(varyings={"fColor": "vec4"})
def fshader(v, u, b):
    return v["fColor"]


def start(window):
    gl = window.gl
    w, h = window.canvas.width, window.canvas.height
    program = app.setup_program(gl, vshader, fshader)
    buffers = {name: app.dynamic_attribute(gl, program, name, size, MAX_POINTS)
               for name, size in (("vPosition", 2), ("vColor", 4), ("vSize", 1))}
    layer, menu = color_menu(window)
    brush = layer.add(ui.Slider(150, 214, 88, 22, min=2, max=12, step=2, value=6))
    clear = layer.add(ui.Button(178, 112, 60, 22, "Clear"))
    state = {"count": 0, "last": None}
    clear.addEventListener("click", lambda event: state.update(count=0))

    def dab(points):
        n = min(len(points), MAX_POINTS - state["count"])
        if n <= 0:
            return
        at = state["count"]
        for name, data in (("vPosition", np.asarray(points[:n], np.float32)),
                           ("vColor", np.tile(COLORS[menu.selectedIndex], (n, 1))),
                           ("vSize", np.full((n, 1), brush.value, np.float32))):
            gl.bindBuffer(gl.ARRAY_BUFFER, buffers[name])
            gl.bufferSubData(gl.ARRAY_BUFFER, 4 * data.shape[1] * at, data)
        state["count"] += n

    def down(event):
        state["last"] = (event.clientX, event.clientY)
        dab([(event.clipX, event.clipY)])

    def move(event):
        if state["last"] is None:
            return
        (x0, y0), (x1, y1) = state["last"], (event.clientX, event.clientY)
        steps = max(1, int(math.hypot(x1 - x0, y1 - y0) / max(1.0, brush.value / 3)))
        dab([(-1 + 2 * (x0 + (x1 - x0) * k / steps) / w, -1 + 2 * (h - (y0 + (y1 - y0) * k / steps)) / h)
             for k in range(1, steps + 1)])
        state["last"] = (x1, y1)
    window.addEventListener("touchstart", down)
    window.addEventListener("touchmove", move)
    window.addEventListener("touchend", lambda event: state.update(last=None))

    def render(_timestamp):
        gl.clear(gl.COLOR_BUFFER_BIT)
        gl.drawArrays(gl.POINTS, 0, state["count"])
        window.requestAnimFrame(render)
    render(0.0)
    return state


if __name__ == "__main__":
    app.run(__import__(__name__))
