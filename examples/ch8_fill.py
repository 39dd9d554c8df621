"""ch8_fill (book 8.10-8.11.3): a concave, self-intersecting polygon filled by the y-x scan-line
algorithm, even-odd on the left, nonzero winding on the right; the scan line sweeping down shows
its sorted crossings from the bucket (red: edge going down, blue: going up) and its spans."""
import math

import numpy as np

from tinygl.algorithms import edge_buckets, scanline_fill
from tinygl.draw2d import Canvas, colors, rgb

FRAMES = 48
FILL = rgb(240, 170, 60)


def star(cx: float, cy: float, r: float) -> list[tuple[float, float]]:
    """A seven-pointed star drawn in one stroke (every third vertex): self-intersecting, concave."""
    return [(cx + r * math.sin(k * 3 * 2 * math.pi / 7), cy - r * math.cos(k * 3 * 2 * math.pi / 7)) for k in range(7)]


def init(gl):
    return {"canvas": Canvas(gl)}


def render(gl, scene, frame):
    c: Canvas = scene["canvas"]
    c.clear(rgb(16, 18, 26))
    scan = 40 + (frame * 4) % 160
    for left, rule in ((0, "evenodd"), (120, "nonzero")):
        poly = star(left + 60, 120, 56)
        mask = scanline_fill([(x - left, y) for x, y in poly], 120, 240, rule)
        tile = np.where(mask, np.uint16(FILL), c.fb[:, left:left + 120])
        c.blit(tile.astype(np.uint16), left, 0)
        c.polygon(poly, colors.WHITE, aa=True)
        c.hline(left, scan, 120, rgb(90, 90, 110))
        crossings = edge_buckets(poly, 240)[scan]
        for x, direction in crossings:
            c.fill_ellipse(x, scan, 2.5, 2.5, colors.RED if direction > 0 else colors.BLUE, aa=True)
        c.text(left + 60, 196, rule, colors.WHITE, font="medium", align="center")
        c.text(left + 60, 216, "%d crossings" % len(crossings), colors.GRAY, font="small", align="center")
    c.vline(119, 0, 240, rgb(60, 60, 70))
    c.text(120, 4, "scan-line fill, y-x buckets", colors.WHITE, font="small", align="center")


if __name__ == "__main__":
    from tinygl import app

    app.run(__import__(__name__))
