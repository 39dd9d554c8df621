"""dashboard (2D): an instrument panel drawn with tinygl.draw2d — a title bar, 20 arc gauges with
their readings, a 240-point line plot and two sprites (generated RGBA icons with soft edges).

Every value is a function of the frame number, so each run gives the same frames. bench/draw2d.py
draws the same picture with Pillow's ImageDraw to compare speeds.
"""
import math

import numpy as np

from tinygl.draw2d import Canvas, Sprite, colors, rgb

FRAMES = 60
GAUGES = 20
COLUMNS = 5
GAUGE_W, GAUGE_H = 48, 38
GAUGE_TOP = 22
PLOT_TOP, PLOT_H = 178, 58
BACKGROUND = rgb(16, 20, 28)
PANEL = rgb(30, 36, 48)
TRACK = rgb(60, 66, 80)
ARC_START, ARC_SWEEP = 135.0, 270.0      # degrees, clockwise from 3 o'clock: a gauge opens downwards
SPRITE_AT = [(140, 1), (162, 1)]         # where the two icons sit in the title bar
GAUGE_COLORS = [rgb(80, 200, 120), rgb(240, 190, 60), rgb(240, 90, 70)]


def gauge_value(i: int, frame: int) -> float:
    """Reading of gauge i in [0, 1] at ``frame``."""
    return 0.5 + 0.45 * math.sin(0.11 * frame + 0.7 * i) * math.cos(0.05 * frame + 0.3 * i)


def plot_values(frame: int, n: int = 240) -> np.ndarray:
    """The 240 samples of the line plot (a sum of sines drifting with the frame), in [0, 1]."""
    t = (np.arange(n) + 2 * frame) / n * 2 * math.pi
    return 0.5 + 0.3 * np.sin(3 * t) + 0.15 * np.sin(11 * t + 0.3 * frame)


def icon(kind: str, size: int = 18) -> np.ndarray:
    """An (size, size, 4) RGBA icon with antialiased edges: 'battery' or 'heart'."""
    yy, xx = (np.mgrid[:size, :size] + 0.5) / size * 2 - 1
    if kind == "battery":
        body = np.maximum(np.abs(xx) / 0.8, np.abs(yy) / 0.5)
        cap = np.maximum(np.abs(xx - 0.9) / 0.1, np.abs(yy) / 0.2)
        d = np.minimum(body, cap)
        rgb_ = np.where((xx < 0.35)[..., None], [90, 220, 110], [200, 200, 200])
    else:
        x, y = xx * 1.2, -yy * 1.2 + 0.25
        d = (x * x + y * y - 0.6) ** 3 - x * x * y ** 3          # the heart curve, < 0 inside
        d = np.cbrt(d) / 0.9 + 1
        rgb_ = np.broadcast_to([235, 70, 90], (size, size, 3))
    alpha = np.clip((1.0 - d) * size / 2 + 0.5, 0, 1)
    out = np.zeros((size, size, 4), np.uint8)
    out[..., :3] = rgb_
    out[..., 3] = np.round(alpha * 255).astype(np.uint8)
    return out


def gauge_box(i: int) -> tuple[int, int, int, int]:
    """Where gauge i sits: (x, y, w, h)."""
    return (i % COLUMNS) * GAUGE_W, GAUGE_TOP + (i // COLUMNS) * GAUGE_H, GAUGE_W, GAUGE_H


def draw_gauge(canvas: Canvas, i: int, value: float) -> None:
    """One gauge: its panel, the track arc, the value arc coloured by level, the reading in the middle."""
    x, y, w, h = gauge_box(i)
    canvas.fill_round_rect(x + 1, y + 1, w - 2, h - 2, 5, PANEL)
    cx, cy, r = x + w // 2, y + 19, 15
    canvas.arc(cx, cy, r, ARC_START, ARC_START + ARC_SWEEP, TRACK, width=4)
    color = GAUGE_COLORS[min(2, int(value * 3))]
    canvas.arc(cx, cy, r, ARC_START, ARC_START + ARC_SWEEP * value, color, width=4)
    canvas.text(cx, cy, "%d" % round(value * 100), colors.WHITE, font="small", align="center", valign="middle")
    canvas.text(cx, y + h - 3, "G%02d" % (i + 1), colors.LIGHT_GRAY, font="small", align="center", valign="bottom")


def draw_plot(canvas: Canvas, frame: int) -> None:
    canvas.fill_rect(0, PLOT_TOP, 240, PLOT_H, PANEL)
    for k in range(1, 4):
        canvas.hline(0, PLOT_TOP + k * PLOT_H // 4, 240, TRACK)
    v = plot_values(frame)
    pts = np.stack([np.arange(240), PLOT_TOP + PLOT_H - 2 - v * (PLOT_H - 4)], axis=1)
    canvas.polyline(pts, rgb(90, 180, 255))


def make_sprites() -> list[Sprite]:
    return [Sprite.from_rgba(icon("battery")), Sprite.from_rgba(icon("heart"))]


def init(gl):
    return {"canvas": Canvas(gl), "sprites": make_sprites()}


def draw(canvas: Canvas, sprites, frame: int) -> None:
    """The whole dashboard for ``frame``."""
    canvas.clear(BACKGROUND)
    canvas.text(4, 2, "tinygl dashboard", colors.WHITE, font="medium")
    canvas.text(236, 10, "frame %d" % frame, colors.LIGHT_GRAY, font="small", align="right", valign="middle")
    for sprite, (x, y) in zip(sprites, SPRITE_AT):
        canvas.sprite(sprite, x, y)
    for i in range(GAUGES):
        draw_gauge(canvas, i, gauge_value(i, frame))
    draw_plot(canvas, frame)


def render(gl, scene, frame):
    draw(scene["canvas"], scene["sprites"], frame)


if __name__ == "__main__":
    from tinygl import app

    app.run(__import__(__name__))
