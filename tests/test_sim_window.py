"""--display "sim:BOARD?window=1": a live Tk window of the simulated glass in the same process, the
mouse as the finger and the keys as buttons, reaching an example through the firmware (Xvfb)."""
import tinygl
from tinygl.app import load_example
from tinygl.display import open_display


def test_window_mouse_taps_reach_the_example(xdisplay):
    with open_display("sim:pico-st7789?window=1&zoom=2") as d:
        v = d.viewer
        assert v is not None and not d.window_closed
        example = load_example("square")
        window = tinygl.run(example, d, frames=2)
        # a click of the mouse at window pixel (100, 60) is a tap at panel (50, 30)
        v.canvas.event_generate("<ButtonPress-1>", x=100, y=60)
        d.wait(0.25)           # the window's clock is the wall clock: hold long enough for a loaded machine
        v.canvas.event_generate("<ButtonRelease-1>", x=100, y=60)
        d.wait(0.1)
        window.run(seconds=1.0)
        assert window.state.index == 6                    # one square
        glass = d.board.glass()
        assert glass[30, 50] == 0x0000                    # the first colour: black, where the mouse was
        v.root.update()
        assert v.photo.get(100, 60) == (0, 0, 0)          # and the window shows it
        v.stop.set()                                       # closing the window ends the loop
        window.run()
        assert d.window_closed
