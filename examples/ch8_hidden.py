"""ch8_hidden (book 8.11): the same interpenetrating triangles by the painter's algorithm with
depth sort (left: polygons split where they pierce or overlap cyclically) and by the z-buffer
(right); captions count the pieces painted, the pixels the two disagree on, and the pixels a
plain sort by farthest z gets wrong."""
import math

import numpy as np

from tinygl.algorithms import depth_sort, painter, scanline_fill, zbuffer
from tinygl.draw2d import Canvas, colors, rgb

FRAMES = 36
W, H = 116, 150
PALETTE = [rgb(230, 80, 70), rgb(90, 200, 110), rgb(80, 140, 240), rgb(240, 200, 70)]


def triangles(frame: int) -> list[np.ndarray]:
    """Four triangles turning about the vertical axis, tilted in depth so that they pierce."""
    a = frame * 2 * math.pi / FRAMES
    out = []
    for k in range(4):
        t = a + k * 2 * math.pi / 5          # no two coplanar (pi apart would be)
        pts = np.array([(-40, -45, 0), (45, 0, 0), (-40, 45, 0)], float)
        rot = np.array([[math.cos(t), 0, math.sin(t)], [0, 1, 0], [-math.sin(t), 0, math.cos(t)]])
        p = pts @ rot.T
        p[:, 1] += (k - 1.5) * 10
        # the axis of turning off pixel centres, so no centre sees two triangles at the same depth
        out.append(np.stack([W / 2 + 0.37 + p[:, 0], H / 2 + 0.21 + p[:, 1], 0.5 + p[:, 2] / 200], axis=1))
    return out


def naive_painter(tris: list[np.ndarray], background: int) -> np.ndarray:
    """Back to front by farthest z only, no overlap tests: what the depth sort's tests repair."""
    frame = np.full((H, W), background, np.uint16)
    for k in sorted(range(len(tris)), key=lambda k: -tris[k][:, 2].max()):
        frame[scanline_fill([tuple(v[:2]) for v in tris[k]], W, H)] = PALETTE[k]
    return frame


def init(gl):
    return {"canvas": Canvas(gl)}


def render(gl, scene, frame):
    c: Canvas = scene["canvas"]
    tris = triangles(frame)
    left = painter(tris, PALETTE, W, H, background=rgb(30, 34, 44))
    right, _ = zbuffer(tris, PALETTE, W, H, background=rgb(30, 34, 44))
    c.clear(rgb(16, 18, 26))
    c.blit(left, 2, 30)
    c.blit(right, 122, 30)
    c.text(60, 8, "painter", colors.WHITE, font="medium", align="center")
    c.text(180, 8, "z-buffer", colors.WHITE, font="medium", align="center")
    c.text(60, 190, "%d pieces" % len(depth_sort(tris)), colors.GRAY, font="small", align="center")
    c.text(180, 190, "%d pixels differ" % int(np.count_nonzero(left != right)), colors.GRAY, font="small",
           align="center")
    naive = int(np.count_nonzero(naive_painter(tris, rgb(30, 34, 44)) != right))
    c.text(120, 214, "sorted by farthest z only: %d wrong" % naive, colors.GRAY, font="small", align="center")


if __name__ == "__main__":
    from tinygl import app

    app.run(__import__(__name__))
