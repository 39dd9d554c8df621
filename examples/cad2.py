"""cad2 (book 3.10): polygons with any number of vertices. Each tap adds a vertex in the menu's
colour to the open polygon; "End Polygon" closes it and starts the next (the book's start[] and
numIndices[]); polygons are drawn as triangle fans. While a finger is down, a rubber-band line
runs from the open polygon's last vertex to the finger.
"""
import numpy as np
from cad1 import color_menu
from square import COLORS, Buffers

from tinygl import app, ui
from tinygl.interact import PolygonBuilder, RubberBand

MAX_VERTICES = 400


def start(window):
    gl = window.gl
    buffers = Buffers(gl, MAX_VERTICES + 2, clear_color=(0.8, 0.8, 0.8, 1.0))
    polygons = PolygonBuilder(MAX_VERTICES)
    layer, menu = color_menu(window)
    end = layer.add(ui.Button(178, 112, 60, 22, "End Poly"))
    end.addEventListener("click", lambda event: polygons.close())
    band = RubberBand().attach(window)

    def click(event):
        polygons.add(event.clipX, event.clipY, COLORS[menu.selectedIndex])
    window.addEventListener("click", click)

    def render(_timestamp):
        gl.clear(gl.COLOR_BUFFER_BIT)
        buffers.index = 0
        n = polygons.index
        if n:
            buffers.put(polygons.points[:n], (0, 0, 0, 1))
            gl.bindBuffer(gl.ARRAY_BUFFER, buffers.cBuffer)
            gl.bufferSubData(gl.ARRAY_BUFFER, 0, polygons.colors[:n])
        for first, count in polygons.polygons():
            gl.drawArrays(gl.TRIANGLE_FAN if count >= 3 else gl.LINE_STRIP, first, count)
        active = band.active
        if active is not None and polygons.count[-1]:
            last = tuple(polygons.points[polygons.index - 1])
            buffers.index = MAX_VERTICES
            buffers.put([last, active[1]], np.array([0.0, 0.0, 0.0, 1.0]))
            gl.drawArrays(gl.LINES, MAX_VERTICES, 2)
        window.requestAnimFrame(render)
    render(0.0)
    return polygons


if __name__ == "__main__":
    app.run(__import__(__name__))
