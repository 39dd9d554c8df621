"""docs/images/interactive.png: the interactive examples' scripted-input golden frames side by side.

Each frame is what the simulated glass showed after the test in tests/test_interactive_examples.py
tapped, dragged and pressed buttons on the simulated board (the images are the looked-at goldens).
"""
from pathlib import Path

from PIL import Image, ImageDraw

ROOT = Path(__file__).resolve().parents[2]
ORDER = ["rotatingSquare2", "rotatingSquare3", "square", "triangle", "cad1", "cad2",
         "paint", "trackball", "pickcube", "robotArm"]


def main() -> None:
    frames = [(name, Image.open(ROOT / "tests" / "golden" / f"input-{name}.png").convert("RGB")) for name in ORDER]
    cols, cell_w, cell_h = 5, 250, 340
    sheet = Image.new("RGB", (cols * cell_w, 2 * cell_h), "white")
    draw = ImageDraw.Draw(sheet)
    for i, (name, im) in enumerate(frames):
        x, y = (i % cols) * cell_w, (i // cols) * cell_h
        draw.text((x + 4, y + 2), name, fill="black")
        sheet.paste(im, (x + 4, y + 16))
    sheet.save(Path(__file__).with_name("interactive.png"))


if __name__ == "__main__":
    main()
