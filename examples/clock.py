"""clock (2D): an analogue clock face drawn with tinygl.draw2d — antialiased ring, 60 ticks, numerals and
tapered hands; one frame per second from 10:08:30 (frames are numbered, not timed)."""
import math

import numpy as np

from tinygl.draw2d import Canvas, colors, rgb

FRAMES = 60
START = 10 * 3600 + 8 * 60 + 30          # seconds since midnight shown by frame 0
FACE = rgb(245, 242, 232)
INK = rgb(30, 30, 36)
SECOND = rgb(210, 40, 40)


def hand(cx: float, cy: float, angle: float, length: float, tail: float, width: float) -> np.ndarray:
    """A tapered hand as a quadrilateral: ``angle`` in radians clockwise from 12 o'clock."""
    d = np.array([math.sin(angle), -math.cos(angle)])
    n = np.array([-d[1], d[0]])
    c = np.array([cx, cy])
    return np.array([c - d * tail + n * width, c + d * length + n * width * 0.25,
                     c + d * length - n * width * 0.25, c - d * tail - n * width])


def init(gl):
    return {"canvas": Canvas(gl)}


def draw(canvas: Canvas, seconds: int) -> None:
    w, h = canvas.width, canvas.height
    cx, cy, r = (w - 1) / 2, (h - 1) / 2, min(w, h) / 2 - 6
    canvas.clear(rgb(40, 44, 56))
    canvas.fill_ellipse(cx, cy, r, r, FACE, aa=True)
    canvas.arc(cx, cy, r - 2, 0, 360, INK, width=4, aa=True)
    for k in range(60):
        a = k * math.pi / 30
        outer, inner = r - 7, r - (17 if k % 5 == 0 else 11)
        s, c = math.sin(a), -math.cos(a)
        canvas.aa_line(cx + s * inner, cy + c * inner, cx + s * outer, cy + c * outer, INK, width=3 if k % 5 == 0 else 1)
    for k in range(1, 13):
        a = k * math.pi / 6
        canvas.text(round(cx + math.sin(a) * (r - 32)), round(cy - math.cos(a) * (r - 32)), str(k), INK,
                    font="medium", align="center", valign="middle")
    hours, minutes, secs = (seconds / 3600) % 12, (seconds / 60) % 60, seconds % 60
    canvas.fill_polygon(hand(cx, cy, hours * math.pi / 6, r * 0.5, 10, 5), INK, aa=True)
    canvas.fill_polygon(hand(cx, cy, minutes * math.pi / 30, r * 0.78, 12, 4), INK, aa=True)
    a = secs * math.pi / 30
    canvas.aa_line(cx - math.sin(a) * 16, cy + math.cos(a) * 16, cx + math.sin(a) * (r - 12), cy - math.cos(a) * (r - 12),
                   SECOND, width=1.5)
    canvas.fill_ellipse(cx, cy, 4, 4, SECOND, aa=True)
    canvas.text(cx, cy + r * 0.42, "%02d:%02d:%02d" % (seconds // 3600 % 24, seconds // 60 % 60, seconds % 60),
                colors.GRAY, font="small", align="center", valign="middle")


def render(gl, scene, frame):
    draw(scene["canvas"], START + frame)


if __name__ == "__main__":
    from tinygl import app

    app.run(__import__(__name__))
