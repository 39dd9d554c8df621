"""tinygl.loop on a simulated board: timers on the display's clock, a fixed timestep, frame pacing
and rate, window events (load, rotate/resize, expose after a reconnect), and input reaching a
loop that only polls."""
import numpy as np
import pytest

import tinygl
from tinygl.display.sim import SimDisplay
from tinygl.loop import Window


def app(start):
    return type("App", (), {"start": staticmethod(start)})


def test_timers_fire_on_the_simulated_clock():
    log = []

    def start(window):
        window.setTimeout(lambda: log.append(("once", window.now())), 100)
        h = window.setInterval(lambda: log.append(("every", window.now())), 40)
        window.setTimeout(lambda: window.clearInterval(h), 130)
        window.setTimeout(lambda tag: log.append((tag, window.now())), 200, "args")
        with pytest.raises(TypeError):
            window.setTimeout(None, 10)
    with SimDisplay("pico-st7789") as d:
        tinygl.run(app(start), d, seconds=0.3, fixed_dt=0.01)
    # fixed 10 ms steps: each timer fires on the step at its due time; the interval stops at 130
    assert log == [("every", 40.0), ("every", 80.0), ("once", 100.0), ("every", 120.0), ("args", 200.0)]


def test_fixed_timestep_frames_and_rate():
    stamps = []

    def start(window):
        def render(t):
            stamps.append(t)
            window.gl.clear(window.gl.COLOR_BUFFER_BIT)
            window.requestAnimFrame(render)
        window.requestAnimFrame(render)
    with SimDisplay("pico-st7789") as d:
        w = tinygl.run(app(start), d, frames=40, fixed_dt=1 / 30)
        assert d.clock() >= 40 / 30                     # the display was not outrun
    assert np.allclose(np.diff(stamps), 1000 / 30)      # one step per frame, exactly dt apart
    assert w.frames == 40 and w.fps == pytest.approx(30.0)


def test_fps_overlay_is_drawn_on_the_shown_frame_only():
    shown = []
    with SimDisplay("pico-st7789") as d:
        def start(window):
            def render(t):
                window.requestAnimFrame(render)
            window.requestAnimFrame(render)
        w = tinygl.run(app(start), d, frames=3, fixed_dt=0.05, fps_overlay=True,
                       on_present=lambda fb, n: shown.append(fb.copy()))
        glass = d.board.glass()
    assert np.any(glass[2:12, 2:40] != 0)               # white text on black at the top left
    assert not np.any(tinygl.framebuffer(w.gl))          # the GL framebuffer keeps what GL drew (black)
    assert np.array_equal(shown[-1], glass)


def test_window_events_load_rotate_resize_expose():
    seen = []

    def start(window):
        for t in ("load", "rotate", "resize", "expose"):
            window.addEventListener(t, lambda e: seen.append((e.type, e.width, e.height)))
    with SimDisplay("esp32s3-st7789") as d:
        w = Window(d, fixed_dt=0.02)
        start(w)
        w.dispatchEvent(tinygl.input.InputEvent("load", 0, width=d.width, height=d.height))
        old_gl = w.gl
        w.setRotation(1)
        assert w.gl is not old_gl and (w.gl.drawingBufferWidth, w.gl.drawingBufferHeight) == (320, 240)
        w.present()
        d.board.reset()                                   # the device reboots: the host re-handshakes
        w.present()
        w.step()
    assert seen == [("load", 240, 320), ("rotate", 320, 240), ("resize", 320, 240), ("expose", 320, 240)]


def test_a_loop_that_only_polls_sees_input():
    """SimDisplay.events() lets simulated time pass, so scheduled input arrives without any show()."""
    with SimDisplay("pico-st7789") as d:
        d.board.gestures.tap(50, 60, at_ms=d.clock() * 1000 + 20)
        got = []
        for _ in range(100):
            got += list(d.events())
        assert [(e.kind, e.x, e.y) for e in got] == [("touch_down", 50, 60), ("touch_up", 50, 60)]


def test_keymap_turns_buttons_into_the_books_keys():
    keys = []

    def start(window):
        window.addEventListener("keydown", lambda e: keys.append((e.key, e.keyCode, e.buttonName)))
    with SimDisplay("pico-st7789") as d:
        for i, name in enumerate(("A", "B", "X")):
            d.board.buttons[name].click(at_us=d.board.clock.now_us + 50_000 + 200_000 * i)
        tinygl.run(app(start), d, seconds=0.8, fixed_dt=0.02, keymap={"A": "1", "B": "2", "X": "3"})
    assert keys == [("1", 49, "A"), ("2", 50, "B"), ("3", 51, "X")]
