"""draw2d benchmark: the dashboard example's frame at 240x240 drawn by tinygl.draw2d and, in the same
run, by Pillow's ImageDraw plus the RGB565 conversion a Pillow user writes; and the link bytes of a
frame where one gauge changes, sent with and without the canvas's dirty rectangles.

One JSON line per case:
  {"case": "dashboard", "tinygl_ms": ..., "pillow_ms": ..., "ratio": pillow_ms / tinygl_ms}
      median over the timed frames; frames alternate between the two, so machine load hits both.
      Pillow draws the same primitives with the same font (DejaVu Sans 11/15 px through FreeType):
      rounded rectangles, arcs 4 px wide, text, a 240-point polyline, two RGBA sprites pasted with
      alpha; then ``np.asarray(img)`` and ((r >> 3) << 11 | (g >> 2) << 5 | b >> 3).
  {"case": "one_gauge", "full_bytes": ..., "diff_bytes": ..., "dirty_bytes": ..., "diff_ms": ..., "dirty_ms": ...}
      wire bytes (RECT packets) of one frame where gauge 7 changes: the whole frame raw, the encoder's
      own diff, and the diff restricted to canvas.take_dirty(); encode times (median).
  {"case": "one_gauge_sim", "diff_bytes": ..., "dirty_bytes": ..., "diff_sim_ms": ..., "dirty_sim_ms": ...}
      the same frame shown on the simulated board (glass CRC checked): bytes_sent of show() (framing,
      FRAME_END and acknowledgements included) and simulated time of the call.

    .venv/bin/python bench/draw2d.py [--frames 30]
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
import dashboard as dash  # noqa: E402

from tinygl.draw2d import Canvas  # noqa: E402
from tinygl.firmware import tglwire  # noqa: E402
from tinygl.link.encoder import Encoder  # noqa: E402

SIZE = 240
FONT_DIR = Path("/usr/share/fonts/truetype/dejavu")


def rgb8(c565: int) -> tuple[int, int, int]:
    r, g, b = (c565 >> 11) & 31, (c565 >> 5) & 63, c565 & 31
    return (r << 3 | r >> 2, g << 2 | g >> 4, b << 3 | b >> 2)


class PillowDashboard:
    """The dashboard drawn with Pillow ImageDraw, primitive for primitive."""

    def __init__(self) -> None:
        self.small = ImageFont.truetype(str(FONT_DIR / "DejaVuSans.ttf"), 11)
        self.medium = ImageFont.truetype(str(FONT_DIR / "DejaVuSans.ttf"), 15)
        self.icons = [Image.fromarray(dash.icon("battery"), "RGBA"), Image.fromarray(dash.icon("heart"), "RGBA")]
        self.c = {k: rgb8(v) for k, v in dict(bg=dash.BACKGROUND, panel=dash.PANEL, track=dash.TRACK).items()}

    def draw(self, frame: int) -> np.ndarray:
        img = Image.new("RGB", (SIZE, SIZE), self.c["bg"])
        d = ImageDraw.Draw(img)
        d.text((4, 2), "tinygl dashboard", fill=(255, 255, 255), font=self.medium)
        d.text((236, 10), "frame %d" % frame, fill=(198, 195, 198), font=self.small, anchor="rm")
        for icon, at in zip(self.icons, dash.SPRITE_AT):
            img.paste(icon, at, icon)
        for i in range(dash.GAUGES):
            v = dash.gauge_value(i, frame)
            x, y, w, h = dash.gauge_box(i)
            d.rounded_rectangle((x + 1, y + 1, x + w - 2, y + h - 2), 5, fill=self.c["panel"])
            cx, cy, r = x + w // 2, y + 19, 15
            box = (cx - r - 2, cy - r - 2, cx + r + 2, cy + r + 2)
            d.arc(box, dash.ARC_START, dash.ARC_START + dash.ARC_SWEEP, fill=self.c["track"], width=4)
            col = rgb8(dash.GAUGE_COLORS[min(2, int(v * 3))])
            d.arc(box, dash.ARC_START, dash.ARC_START + dash.ARC_SWEEP * v, fill=col, width=4)
            d.text((cx, cy), "%d" % round(v * 100), fill=(255, 255, 255), font=self.small, anchor="mm")
            d.text((cx, y + h - 3), "G%02d" % (i + 1), fill=(198, 195, 198), font=self.small, anchor="mb")
        d.rectangle((0, dash.PLOT_TOP, SIZE - 1, dash.PLOT_TOP + dash.PLOT_H - 1), fill=self.c["panel"])
        for k in range(1, 4):
            yk = dash.PLOT_TOP + k * dash.PLOT_H // 4
            d.line((0, yk, SIZE - 1, yk), fill=self.c["track"])
        vals = dash.plot_values(frame)
        pts = list(zip(range(SIZE), (dash.PLOT_TOP + dash.PLOT_H - 2 - vals * (dash.PLOT_H - 4)).tolist()))
        d.line(pts, fill=(90, 180, 255), width=1)
        a = np.asarray(img).astype(np.uint16)        # what a Pillow user writes to get RGB565
        return ((a[..., 0] >> 3) << 11) | ((a[..., 1] >> 2) << 5) | (a[..., 2] >> 3)


def bench_dashboard(frames: int) -> dict:
    fb = np.zeros((SIZE, SIZE), np.uint16)
    canvas = Canvas(fb)
    sprites = dash.make_sprites()
    pil = PillowDashboard()
    for n in range(3):                       # warm-up: numba compilation, font caches
        dash.draw(canvas, sprites, n)
        pil.draw(n)
    ours, theirs = [], []
    for n in range(frames):
        t0 = time.perf_counter()
        dash.draw(canvas, sprites, n)
        t1 = time.perf_counter()
        pil.draw(n)
        t2 = time.perf_counter()
        ours.append(t1 - t0)
        theirs.append(t2 - t1)
    a, b = statistics.median(ours) * 1e3, statistics.median(theirs) * 1e3
    return dict(case="dashboard", size=SIZE, frames=frames, tinygl_ms=round(a, 3), pillow_ms=round(b, 3),
                ratio=round(b / a, 2))


def bench_one_gauge(repeats: int = 15) -> dict:
    fb = np.zeros((SIZE, SIZE), np.uint16)
    canvas = Canvas(fb)
    sprites = dash.make_sprites()
    encodings = tglwire.ENCMASK_RAW | tglwire.ENCMASK_RLE | tglwire.ENCMASK_SOLID | tglwire.ENCMASK_DELTA
    results = {}
    times = {"diff": [], "dirty": []}
    for rep in range(repeats):
        for mode in ("diff", "dirty"):
            dash.draw(canvas, sprites, 0)
            enc = Encoder(SIZE, SIZE, tglwire.DEFAULT_MAX_PAYLOAD, encodings)
            full = enc.encode(fb)
            canvas.take_dirty()
            x, y, w, h = dash.gauge_box(7)
            with canvas.clipped(x, y, w, h):
                dash.draw_gauge(canvas, 7, dash.gauge_value(7, 0) + 0.2)
            dirty = canvas.take_dirty()
            t0 = time.perf_counter()
            e = enc.encode(fb, dirty=dirty if mode == "dirty" else None)
            times[mode].append(time.perf_counter() - t0)
            results[mode] = e.wire_bytes
            results["full"] = full.wire_bytes
            results["rects"] = [tuple(r) for r in dirty]
    return dict(case="one_gauge", full_bytes=results["full"], diff_bytes=results["diff"],
                dirty_bytes=results["dirty"], dirty_rects=results["rects"],
                diff_ms=round(statistics.median(times["diff"]) * 1e3, 3),
                dirty_ms=round(statistics.median(times["dirty"]) * 1e3, 3))


def bench_one_gauge_on_the_simulated_board() -> dict:
    """The same one-gauge frame through SimDisplay (the firmware on a simulated Pico + ST7789 behind a
    modelled link): bytes on the wire and simulated seconds of show(), with and without the hint."""
    from tinygl.display.sim import SimDisplay
    from tinygl.gl.framebuffer import frame_crc32

    out = {}
    for mode in ("diff", "dirty"):
        with SimDisplay("pico-st7789") as d:
            fb = np.zeros((d.height, d.width), np.uint16)
            canvas = Canvas(fb)
            dash.draw(canvas, dash.make_sprites(), 0)
            d.show(fb)
            canvas.take_dirty()
            x, y, w, h = dash.gauge_box(7)
            with canvas.clipped(x, y, w, h):
                dash.draw_gauge(canvas, 7, dash.gauge_value(7, 0) + 0.2)
            t0 = d.transport.clock()
            st = d.show(fb, dirty=canvas.take_dirty() if mode == "dirty" else None)
            assert d.board.crc32() == frame_crc32(fb)
            out[mode + "_bytes"] = st["bytes_sent"]
            out[mode + "_sim_ms"] = round((d.transport.clock() - t0) * 1e3, 2)
    return dict(case="one_gauge_sim", board="pico-st7789", **out)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=30)
    args = parser.parse_args(argv)
    print(json.dumps(bench_dashboard(args.frames)))
    print(json.dumps(bench_one_gauge()))
    print(json.dumps(bench_one_gauge_on_the_simulated_board()))


if __name__ == "__main__":
    main()
