"""Make docs/draw2d.md's pictures: the 2D examples photographed off the simulated board's glass, and
a close-up of the dither methods.

    python docs/images/make_draw2d_images.py     # writes docs/images/draw2d.png and docs/images/dither.png
"""
import sys
from pathlib import Path

from PIL import Image, ImageDraw

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
from make_images import glass_frames  # noqa: E402

from tinygl import dither, samples  # noqa: E402
from tinygl.color import to_image  # noqa: E402

SHEET = [("dashboard", 30), ("clock", 0), ("scrolling_plot", 39), ("cube_hud", 20), ("ch8_clipping", 0),
         ("ch8_fill", 20), ("ch8_hidden", 4), ("dither_compare", 4)]


def main() -> None:
    cols, size, label = 4, 240, 16
    rows = (len(SHEET) + cols - 1) // cols
    sheet = Image.new("RGB", (cols * (size + 8) + 8, rows * (size + label + 8) + 8), (40, 40, 40))
    draw = ImageDraw.Draw(sheet)
    for k, (name, frame) in enumerate(SHEET):
        x, y = 8 + (k % cols) * (size + 8), 8 + (k // cols) * (size + label + 8)
        draw.text((x, y), "%s (frame %d)" % (name, frame), fill=(230, 230, 230))
        sheet.paste(glass_frames(name, frame + 1)[-1], (x, y + label))
    sheet.save(HERE / "draw2d.png")
    # the sky of the landscape and the grey ramp, 3x, one column per method
    zoom, w = 3, 72
    picture, ramp = samples.landscape(240, 140), samples.ramp(240, 80)
    out = Image.new("RGB", (len(dither.METHODS) * (w * zoom + 6) + 6, 20 + 2 * 60 * zoom + 12), (40, 40, 40))
    draw = ImageDraw.Draw(out)
    for k, method in enumerate(dither.METHODS):
        x = 6 + k * (w * zoom + 6)
        draw.text((x, 4), method, fill=(230, 230, 230))
        sky = to_image(dither.quantize(picture, method)[10:70, 120:120 + w], zoom)
        grey = to_image(dither.quantize(ramp, method)[0:20, 40:40 + w], zoom)
        out.paste(sky, (x, 20))
        out.paste(grey.resize((w * zoom, 60 * zoom), Image.NEAREST), (x, 26 + 60 * zoom))
    out.save(HERE / "dither.png")


if __name__ == "__main__":
    main()
