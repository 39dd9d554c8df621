"""color_pick (book 7.14): tap a face of the colour cube; it is found by its ID colour read from an FBO.

Picking with colour IDs, as the book does it: on a tap the cube is drawn again into an off-screen
framebuffer object (a texture attachment, culling instead of a depth buffer, as the book says), each face in
its own solid ID colour (the fragment shader's ``uniform int i`` picks it, 1..6), the pixel under the finger
is read back with readPixels, its colour decoded into the face, and the cube redrawn normally on the panel
with the picked face highlighted (mixed halfway with white) and named in a label.

The IDs are the small integers 1..6 in the red byte: an object ID of up to 24 bits fits the three bytes of
an RGBA8 attachment and reads back exactly. The 5-6-5 panel would lose them: red 1/255..6/255 all round to
0 in five bits, so every face would read as the background. That is why the ID pass goes to an
RGBA/UNSIGNED_BYTE texture (WebGL 1 has no RGBA8 renderbuffer) of the panel's size, one texel per pixel.
Dithering, which the book warns randomises the low bits, never touches an 8-bit attachment (tinygl dithers
only channels kept below 8 bits); the book's ``gl.disable(gl.DITHER)`` is kept anyway, around the read.
"""
import numpy as np
from cube import vshader

from tinygl import app, fragment_shader, ui
from tinygl.models import color_cube

THETA = (30.0, 30.0, 0.0)      # the cube's fixed pose (cube.py's first frame: three faces in view)
HIGHLIGHT = 7                  # the value of ``i`` that draws a face highlighted
# The faces in color_cube()'s order (models.CUBE_FACES), by the axis of their outward normal.
FACE_NAMES = ["front (+z)", "right (+x)", "bottom (-y)", "top (+y)", "back (-z)", "left (-x)"]


def id_color(object_id: int) -> np.ndarray:
    """The RGBA colour that encodes ``object_id`` (0..2^24-1) in its red, green and blue bytes, alpha 1."""
    return np.array([object_id & 0xFF, (object_id >> 8) & 0xFF, (object_id >> 16) & 0xFF, 255.0]) / 255.0


def decode_id(rgba: np.ndarray) -> int:
    """The object ID of one RGBA8 pixel read back (0: the background)."""
    r, g, b = (int(c) for c in rgba[:3])
    return r | (g << 8) | (b << 16)


ID_COLORS = [id_color(i) for i in range(len(FACE_NAMES) + 1)]


@fragment_shader(varyings={"fColor": "vec4"}, uniforms={"i": "int"})
def fshader(v, u, b):
    """uniform int i: 0 draws the vertex colours, 1..6 a face's ID colour (the book's c[1..6]), 7 highlights."""
    i = int(u["i"])
    if i == 0:
        return v["fColor"]
    if i == HIGHLIGHT:
        return 0.5 * (v["fColor"] + 1.0)
    return ID_COLORS[i]


def id_framebuffer(gl):
    """The book's FBO: an RGBA/UNSIGNED_BYTE texture of the panel's size as COLOR_ATTACHMENT0, no depth."""
    texture = gl.createTexture()
    gl.bindTexture(gl.TEXTURE_2D, texture)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, gl.drawingBufferWidth, gl.drawingBufferHeight, 0, gl.RGBA,
                  gl.UNSIGNED_BYTE, None)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST)   # NPOT: no mipmaps in WebGL 1
    framebuffer = gl.createFramebuffer()
    gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer)
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0)
    if gl.checkFramebufferStatus(gl.FRAMEBUFFER) != gl.FRAMEBUFFER_COMPLETE:
        raise RuntimeError("Framebuffer Not Complete")
    gl.bindFramebuffer(gl.FRAMEBUFFER, None)
    return framebuffer


class ColorPicker:
    """The cube, its ID framebuffer and the picked face (None, or 0..5 in FACE_NAMES order)."""

    def __init__(self, gl) -> None:
        self.gl = gl
        program = app.setup_program(gl, vshader, fshader, clear_color=(0.3, 0.3, 0.3, 1.0))
        gl.enable(gl.CULL_FACE)                          # the cube is convex: culling hides what depth would
        points, colors = color_cube()
        app.attribute(gl, program, "vColor", colors, 4)
        app.attribute(gl, program, "vPosition", points, 4)
        gl.uniform3fv(gl.getUniformLocation(program, "theta"), THETA)
        self.i_loc = gl.getUniformLocation(program, "i")
        self.framebuffer = id_framebuffer(gl)
        self.picked: int | None = None

    def read_id(self, x: int, y: int) -> int:
        """Draw the faces in their ID colours into the FBO and read the ID at window pixel (x, y)."""
        gl = self.gl
        gl.bindFramebuffer(gl.FRAMEBUFFER, self.framebuffer)
        gl.clearColor(0.0, 0.0, 0.0, 0.0)                # ID 0: the background
        gl.clear(gl.COLOR_BUFFER_BIT)
        gl.disable(gl.DITHER)
        for face in range(len(FACE_NAMES)):
            gl.uniform1i(self.i_loc, face + 1)
            gl.drawArrays(gl.TRIANGLES, 6 * face, 6)
        color = gl.readPixels(x, y, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE)
        gl.enable(gl.DITHER)
        gl.bindFramebuffer(gl.FRAMEBUFFER, None)
        gl.clearColor(0.3, 0.3, 0.3, 1.0)
        return decode_id(color[0, 0])

    def pick(self, x: int, y: int) -> int | None:
        """The face at window pixel (x, y) (0..5), or None for the background; it becomes the highlighted one."""
        object_id = self.read_id(x, y)
        self.picked = object_id - 1 if 1 <= object_id <= len(FACE_NAMES) else None
        return self.picked

    def render(self) -> None:
        """The normal rendering: vertex colours, the picked face highlighted."""
        gl = self.gl
        gl.clear(gl.COLOR_BUFFER_BIT)
        for face in range(len(FACE_NAMES)):
            gl.uniform1i(self.i_loc, HIGHLIGHT if face == self.picked else 0)
            gl.drawArrays(gl.TRIANGLES, 6 * face, 6)


def start(window):
    picker = ColorPicker(window.gl)
    layer = ui.Layer()
    label = layer.add(ui.Label(4, 4, 200, 18, "tap a face"))
    window.layers.append(layer)

    def click(event):
        face = picker.pick(int(event.clientX), int(event.windowY))
        label.text = "background" if face is None else f"{FACE_NAMES[face]}: ID {face + 1}"
        picker.render()
    window.addEventListener("click", click)
    picker.render()
    return picker


if __name__ == "__main__":
    app.run(__import__(__name__))
