"""rotatingSquare2 (book 3.6.2-3.6.4): the rotating square with a direction button, a menu
(toggle direction, spin faster, spin slower) and the keys 1, 2, 3 doing the same.

The animation is the timer form of 3.1.5: render() sets a timeout of ``delay`` ms whose callback
requests the next frame and draws. The HTML button and select become on-panel widgets; the
board's buttons A, B, X send the keys 1, 2, 3, so the book's keydown listener runs unchanged.
"""
from rotatingSquare1 import Square

from tinygl import app, ui

DELAY_MS = 100.0
KEYMAP = {"A": "1", "B": "2", "X": "3"}


def animate(window, square):
    """function render() { setTimeout(function() { requestAnimFrame(render); ...draw... }, delay); }"""
    def render(_timestamp=0.0):
        def tick():
            window.requestAnimFrame(render)
            square.draw()
        window.setTimeout(tick, square.delay)
    render()


def controls(window, square):
    layer = ui.Layer()
    button = layer.add(ui.Button(4, 4, 120, 24, "Change Direction"))
    button.addEventListener("click", lambda event: square.__setattr__("direction", not square.direction))
    menu = layer.add(ui.Menu(4, 150, 110, 20, ["Toggle Direction", "Spin Faster", "Spin Slower"]))

    def choose(event):
        if menu.selectedIndex == 0:
            square.direction = not square.direction
        elif menu.selectedIndex == 1:
            square.delay /= 2.0
        else:
            square.delay *= 2.0
    menu.addEventListener("click", choose)

    def keydown(event):
        if event.keyCode == 49:        # '1'
            square.direction = not square.direction
        elif event.keyCode == 50:      # '2'
            square.delay /= 2.0
        elif event.keyCode == 51:      # '3'
            square.delay *= 2.0
    window.addEventListener("keydown", keydown)
    window.layers.append(layer)
    return layer


def start(window):
    square = Square(window)
    square.delay = DELAY_MS
    controls(window, square)
    animate(window, square)
    return square


if __name__ == "__main__":
    app.run(__import__(__name__))
