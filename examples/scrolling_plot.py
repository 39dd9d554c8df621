"""scrolling_plot (2D): a strip chart that scrolls one sample per frame, fed by the joystick's y axis
where the board has one (JOYSTICK events through on_event) and by a deterministic signal otherwise."""
import math

import numpy as np

from tinygl.draw2d import Canvas, colors, rgb
from tinygl.input import EventKind

FRAMES = 120
SAMPLES = 200
PLOT = (36, 30, 198, 184)                  # x, y, w, h of the chart
GRID = rgb(50, 56, 70)
TRACE = rgb(120, 220, 140)


def signal(n: int) -> float:
    """The stand-in input in [-1, 1] when no joystick moves: two sines and a fast wobble."""
    wobble = 0.08 * math.sin(n * 12.9898) * math.cos(n * 4.1414)    # a fixed pseudo-random wobble
    return 0.6 * math.sin(n * 0.09) + 0.25 * math.sin(n * 0.41 + 1.0) + wobble


def init(gl):
    return {"canvas": Canvas(gl), "samples": [signal(n - SAMPLES) for n in range(SAMPLES)], "joystick": None}


def on_event(scene, event):
    if event.kind == EventKind.JOYSTICK:
        scene["joystick"] = max(-1.0, min(1.0, -event.y / 32767))


def draw(canvas: Canvas, samples: list[float], source: str) -> None:
    x, y, w, h = PLOT
    canvas.clear(rgb(18, 20, 28))
    canvas.text(6, 4, "scrolling plot", colors.WHITE, font="medium")
    canvas.text(x, 236, "input: " + source, colors.GRAY, font="small", valign="bottom")
    canvas.fill_rect(x, y, w, h, rgb(26, 30, 40))
    for k in range(5):
        gy = y + k * (h - 1) // 4
        canvas.hline(x, gy, w, GRID)
        canvas.text(x - 4, gy, "%+.1f" % (1 - k / 2), colors.GRAY, font="small", align="right", valign="middle")
    for k in range(1, 8):
        canvas.vline(x + k * w // 8, y, h, GRID)
    v = np.array(samples[-SAMPLES:])
    pts = np.stack([x + np.arange(len(v)) * (w - 1) / (SAMPLES - 1), y + (1 - v) / 2 * (h - 1)], axis=1)
    with canvas.clipped(x, y, w, h):
        canvas.polyline(pts, TRACE, width=2, join="round", aa=True)
    canvas.text(x + w, 4, "%+.2f" % v[-1], TRACE, font="medium", align="right")


def render(gl, scene, frame):
    value = scene["joystick"] if scene["joystick"] is not None else signal(frame)
    scene["samples"].append(value)
    del scene["samples"][:-SAMPLES]
    draw(scene["canvas"], scene["samples"], "joystick" if scene["joystick"] is not None else "signal")


if __name__ == "__main__":
    from tinygl import app

    app.run(__import__(__name__))
