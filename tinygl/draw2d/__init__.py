"""tinygl.draw2d: a 2D canvas on the RGB565 framebuffer the 3D pipeline draws into.

    import tinygl
    from tinygl.draw2d import Canvas, colors
    gl = tinygl.create_context(240, 240)
    canvas = Canvas(gl)                            # the same (H, W) uint16 array as tinygl.framebuffer(gl)
    canvas.fill_round_rect(10, 10, 100, 40, 8, colors.BLUE)
    canvas.text(60, 30, "42 km/h", colors.WHITE, font="large", align="center", valign="middle")
    display.show(tinygl.framebuffer(gl), dirty=canvas.take_dirty())

Everything is clipped to the framebuffer and ``canvas.clip``; every call returns the rectangle it
touched and adds it to ``canvas.dirty``.
"""
from tinygl.draw2d import colors
from tinygl.draw2d.canvas import Canvas
from tinygl.draw2d.colors import rgb
from tinygl.draw2d.font import Font, builtin
from tinygl.draw2d.geometry import Path
from tinygl.draw2d.image import Sprite
from tinygl.draw2d.rect import DirtyRegion, Rect

__all__ = ["Canvas", "Font", "Path", "Rect", "DirtyRegion", "Sprite", "builtin", "colors", "rgb"]
