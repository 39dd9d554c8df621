"""cad1 (book 3.10): every two taps are the opposite corners of a rectangle in the colour chosen
from the menu; rectangles are drawn as triangle fans of four vertices. While the finger is down
on the second corner, a rubber-band outline shows the rectangle it would make.
"""
import numpy as np
from square import COLORS, Buffers

from tinygl import app, ui

MAX_RECTANGLES = 100
COLOR_NAMES = ["Black", "Red", "Yellow", "Green", "Blue", "Magenta", "Cyan"]
MENU = (178, 2, 60, 15)               # x, y, width, row height


def color_menu(window):
    layer = ui.Layer()
    x, y, w, row = MENU
    menu = layer.add(ui.Menu(x, y, w, row, COLOR_NAMES))
    window.layers.append(layer)
    return layer, menu


def start(window):
    gl = window.gl
    buffers = Buffers(gl, 4 * MAX_RECTANGLES + 5, clear_color=(0.8, 0.8, 0.8, 1.0))
    band = 4 * MAX_RECTANGLES                 # five vertices after the rectangles: the rubber band
    _, menu = color_menu(window)
    state = {"first": None, "finger": None}

    def corners(t1, t2):
        return [t1, (t1[0], t2[1]), t2, (t2[0], t1[1])]

    def mousedown(event):
        if state["first"] is None:
            state["first"] = (event.clipX, event.clipY)
        else:
            state["finger"] = (event.clipX, event.clipY)

    def mousemove(event):
        if state["finger"] is not None:
            state["finger"] = (event.clipX, event.clipY)

    def mouseup(event):
        if state["finger"] is not None:
            buffers.put(corners(state["first"], (event.clipX, event.clipY)), COLORS[menu.selectedIndex])
            state["first"] = state["finger"] = None
    window.addEventListener("mousedown", mousedown)
    window.addEventListener("mousemove", mousemove)
    window.addEventListener("mouseup", mouseup)

    def render(_timestamp):
        gl.clear(gl.COLOR_BUFFER_BIT)
        for i in range(0, buffers.index, 4):
            gl.drawArrays(gl.TRIANGLE_FAN, i, 4)
        if state["finger"] is not None:       # the rubber band: the outline as a closed line loop
            saved = buffers.index
            buffers.index = band
            outline = corners(state["first"], state["finger"])
            buffers.put(outline + outline[:1], np.array([0.0, 0.0, 0.0, 1.0]))
            buffers.index = saved
            gl.drawArrays(gl.LINE_STRIP, band, 5)
        window.requestAnimFrame(render)
    render(0.0)
    return buffers


if __name__ == "__main__":
    app.run(__import__(__name__))
