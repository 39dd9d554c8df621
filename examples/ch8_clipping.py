"""ch8_clipping (book 8.4): a set of line segments clipped to a window by Cohen-Sutherland — the
parts outside drawn dim, the parts inside bright, each end point marked by its outcode's colour.
The window slides across the panel frame by frame."""
import math

import numpy as np

from tinygl.algorithms import cohen_sutherland, liang_barsky, outcode
from tinygl.draw2d import Canvas, colors, rgb

FRAMES = 40
SEGMENTS = 28
DIM = rgb(70, 76, 92)
INSIDE = rgb(110, 230, 250)


def segments() -> np.ndarray:
    """(SEGMENTS, 2, 2) fixed segments: a seeded scatter across the panel."""
    return np.random.default_rng(8).uniform(10, 230, (SEGMENTS, 2, 2))


def window(frame: int) -> tuple[float, float, float, float]:
    """(xmin, ymin, xmax, ymax) of the clip window at ``frame``."""
    x = 60 + 40 * math.sin(frame * 2 * math.pi / FRAMES)
    y = 70 + 25 * math.cos(frame * 2 * math.pi / FRAMES)
    return x, y, x + 120, y + 100


def init(gl):
    return {"canvas": Canvas(gl), "segments": segments()}


def render(gl, scene, frame):
    c: Canvas = scene["canvas"]
    rect = window(frame)
    c.clear(rgb(16, 18, 26))
    c.rect(round(rect[0]), round(rect[1]), round(rect[2] - rect[0]) + 1, round(rect[3] - rect[1]) + 1, colors.YELLOW)
    kept = 0
    for p, q in scene["segments"]:
        c.aa_line(*p, *q, DIM)
        clipped = cohen_sutherland(tuple(p), tuple(q), rect)
        assert (clipped is None) == (liang_barsky(tuple(p), tuple(q), rect) is None)
        if clipped is not None:
            kept += 1
            (x0, y0), (x1, y1) = clipped
            c.aa_line(x0, y0, x1, y1, INSIDE, width=2)
        for x, y in (p, q):
            code = outcode(x, y, rect)
            c.fill_ellipse(x, y, 2, 2, colors.GREEN if code == 0 else colors.RED, aa=True)
    c.text(4, 2, "Cohen-Sutherland: %d of %d kept" % (kept, SEGMENTS), colors.WHITE, font="small")


if __name__ == "__main__":
    from tinygl import app

    app.run(__import__(__name__))
