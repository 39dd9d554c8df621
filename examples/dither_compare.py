"""dither_compare (book 8.13.4): a gradient ramp and a landscape picture quantised to RGB565 by each
method in turn — exact rounding (banding in the sky and the ramps), Bayer 4x4 and 8x8, blue noise
and Floyd-Steinberg; one method per frame, named at the top."""
from tinygl import dither, samples
from tinygl.draw2d import Canvas, colors, rgb

FRAMES = len(dither.METHODS)
RAMP_H, PICTURE_H = 80, 140


def init(gl):
    return {"canvas": Canvas(gl), "ramp": samples.ramp(240, RAMP_H), "picture": samples.landscape(240, PICTURE_H)}


def render(gl, scene, frame):
    c: Canvas = scene["canvas"]
    method = dither.METHODS[frame % len(dither.METHODS)]
    c.clear(rgb(16, 18, 26))
    c.text(120, 9, method, colors.WHITE, font="medium", align="center", valign="middle")
    c.blit(dither.quantize(scene["ramp"], method), 0, 20)
    c.blit(dither.quantize(scene["picture"], method), 0, 20 + RAMP_H)


if __name__ == "__main__":
    from tinygl import app

    app.run(__import__(__name__))
