"""cube_hud (2D over 3D): one frame — the book's spinning colour cube (cube.py) with a draw2d
heads-up display over it: a title, the rotation angles and a gauge of the current axis's angle."""
import cube

from tinygl.draw2d import Canvas, colors, rgb

FRAMES = cube.FRAMES
on_event = cube.on_event
HUD = rgb(20, 24, 32)


def init(gl):
    scene = cube.init(gl)
    scene["canvas"] = Canvas(gl)
    return scene


def render(gl, scene, frame):
    cube.render(gl, scene, frame)                 # the 3D pipeline draws into the framebuffer...
    c: Canvas = scene["canvas"]                   # ...and the canvas draws over the same array
    c.fill_round_rect(4, 4, 232, 26, 6, HUD)
    c.text(12, 17, "colour cube", colors.WHITE, font="medium", valign="middle")
    theta = scene["theta"]
    c.text(228, 17, "x %3.0f  y %3.0f  z %3.0f" % tuple(theta), colors.LIGHT_GRAY, font="small", align="right",
           valign="middle")
    angle = theta[scene["axis"]] % 360
    c.fill_round_rect(176, 184, 56, 52, 6, HUD)
    c.arc(204, 210, 17, 0, 360, rgb(60, 66, 80), width=4, aa=True)
    c.arc(204, 210, 17, -90, -90 + angle, colors.ORANGE, width=4, aa=True)
    c.text(204, 210, "xyz"[scene["axis"]], colors.WHITE, font="medium", align="center", valign="middle")


if __name__ == "__main__":
    from tinygl import app

    app.run(__import__(__name__))
