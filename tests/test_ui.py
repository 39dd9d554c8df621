"""On-panel widgets: touch ownership, the DOM events they send, focus navigation by keys and stick,
drawing with draw2d (bitmap sizes and a TrueType font)."""
from pathlib import Path

import numpy as np
import pytest

from tinygl import ui
from tinygl.draw2d import Canvas, Font
from tinygl.input import InputEvent, Translator
from tinygl.input.events import Event, EventKind as K

W = H = 240


def feed(layer, events, window=None):
    """Route translated events as the loop does: the layer first, the rest to ``window`` (a list)."""
    for e in events:
        if not layer.handle(e) and window is not None:
            window.append(e.type)


def tap(tr, x, y, t=0):
    return tr.feed(Event(K.TOUCH_DOWN, t, x=x, y=y, pressure=1)) + tr.feed(Event(K.TOUCH_UP, t + 50, x=x, y=y))


def key(name):
    return InputEvent("keydown", 0, key=name)


def test_button_click_and_the_touch_is_the_widgets():
    tr, layer, log, window = Translator(W, H), ui.Layer(), [], []
    b = layer.add(ui.Button(10, 10, 80, 30, "Go"))
    b.addEventListener("click", lambda e: log.append((e.type, e.target is b)))
    feed(layer, tap(tr, 20, 20), window)
    assert log == [("click", True)] and window == []            # nothing reached the canvas
    feed(layer, tap(tr, 150, 150, 100), window)
    assert log == [("click", True)] and "click" in window and "mousedown" in window
    # down on the button, lifted outside: no click (as a browser button)
    feed(layer, tr.feed(Event(K.TOUCH_DOWN, 200, x=20, y=20)) + tr.feed(Event(K.TOUCH_MOVE, 210, x=150, y=150))
         + tr.feed(Event(K.TOUCH_UP, 220, x=150, y=150)), window)
    assert log == [("click", True)]


def test_toggle_slider_menu_events():
    tr, layer, log = Translator(W, H), ui.Layer(), []
    t = layer.add(ui.Toggle(0, 0, 60, 20, "Spin"))
    s = layer.add(ui.Slider(0, 40, 120, 20, min=0, max=100, step=10, value=50))
    m = layer.add(ui.Menu(0, 100, 100, 20, ["a", "b", "c"]))
    for w in (t, s, m):
        for type in ("click", "change", "input"):
            w.addEventListener(type, lambda e, type=type: log.append((type, e.target)))
    feed(layer, tap(tr, 5, 5))
    assert t.checked and [x for x, _ in log] == ["click", "change"]
    log.clear()
    # slider track runs from x = 10 to 109 (half the height in from each end): 109 -> 100
    feed(layer, tr.feed(Event(K.TOUCH_DOWN, 0, x=30, y=50)) + tr.feed(Event(K.TOUCH_MOVE, 10, x=109, y=50))
         + tr.feed(Event(K.TOUCH_UP, 20, x=109, y=50)))
    assert s.value == 100 and [x for x, _ in log] == ["input", "input", "change"]
    log.clear()
    feed(layer, tap(tr, 50, 145, 100))                            # row (145 - 100) // 20 = 2
    assert m.selectedIndex == 2 and [x for x, _ in log] == ["click", "change"]
    log.clear()
    feed(layer, tap(tr, 50, 145, 200))                            # same row again: click only
    assert [x for x, _ in log] == ["click"]
    with pytest.raises(ValueError):
        ui.Slider(0, 0, 10, 10, min=5, max=5)
    with pytest.raises(ValueError):
        ui.Menu(0, 0, 10, 10, [])


def test_focus_navigation_with_keys_and_stick():
    layer, log = ui.Layer(), []
    b = layer.add(ui.Button(0, 0, 50, 20, "B"))
    layer.add(ui.Label(0, 20, 50, 20, "not a stop"))
    s = layer.add(ui.Slider(0, 40, 100, 20, min=0, max=10, step=1, value=5))
    m = layer.add(ui.Menu(0, 60, 50, 10, ["x", "y"]))
    b.addEventListener("click", lambda e: log.append("b"))
    assert layer.handle(key("ArrowDown")) and layer.focused() == (b, 0)
    assert layer.handle(key("Enter")) and log == ["b"]
    layer.handle(key("ArrowDown"))
    assert layer.focused() == (s, 0)
    layer.handle(key("ArrowRight"))
    layer.handle(key("ArrowRight"))
    assert s.value == 7
    # the stick acts as arrows, once per deflection: down twice -> menu row 1
    layer.handle(InputEvent("joystick", 0, stickY=0.9))
    layer.handle(InputEvent("joystick", 0, stickY=0.95))           # still deflected: no second step
    layer.handle(InputEvent("joystick", 0, stickY=0.0))
    layer.handle(InputEvent("joystick", 0, stickY=0.9))
    assert layer.focused() == (m, 1)
    layer.handle(key("Enter"))
    assert m.selectedIndex == 1
    layer.handle(key("ArrowDown"))                                  # wraps to the first stop
    assert layer.focused() == (b, 0)
    assert not layer.handle(key("1"))                               # other keys go on to the window


def test_widgets_draw_in_two_bitmap_sizes_and_a_truetype_font():
    fb = np.zeros((H, W), np.uint16)
    canvas = Canvas(fb)
    layer = ui.Layer([ui.Button(10, 10, 100, 30, "OK"), ui.Slider(10, 50, 100, 20), ui.Menu(10, 80, 100, 16, ["a"]),
                      ui.Label(10, 100, 100, 20, "small"), ui.Label(10, 120, 100, 30, "large", font="large")])
    layer.draw(canvas)
    assert fb[25, 12] == layer.style.face                              # the button's face
    ink_small = np.count_nonzero(fb[100:120, 10:110] == 0xFFFF)
    ink_large = np.count_nonzero(fb[120:150, 10:110])
    assert ink_small > 0 and ink_large > 2 * ink_small                 # the large size is larger
    ttf = Path("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")
    if ttf.exists():
        fb2 = np.zeros((H, W), np.uint16)
        ui.Layer([ui.Label(0, 0, 200, 40, "Hg", font=Font.from_truetype(str(ttf), 30))]).draw(Canvas(fb2))
        assert np.count_nonzero(fb2) > np.count_nonzero(fb[100:120, 10:110])
