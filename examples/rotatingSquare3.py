"""rotatingSquare3 (book 3.6.5): rotatingSquare2 plus a slider for the delay (0..100 ms in
steps of 10, starting at 50): ``document.getElementById("slide").onchange = function() {
delay = event.srcElement.value; };``
"""
from rotatingSquare1 import Square
from rotatingSquare2 import KEYMAP, animate, controls  # noqa: F401  (KEYMAP: the same keys)

from tinygl import app, ui


def start(window):
    square = Square(window)
    square.delay = 50.0
    layer = controls(window, square)
    layer.add(ui.Label(4, 214, 46, 22, "speed 0", color=0))
    slider = layer.add(ui.Slider(50, 214, 150, 22, min=0, max=100, step=10, value=50))
    layer.add(ui.Label(204, 214, 34, 22, "100", color=0))
    slider.addEventListener("change", lambda event: square.__setattr__("delay", float(event.target.value)))
    animate(window, square)
    return square


if __name__ == "__main__":
    app.run(__import__(__name__))
