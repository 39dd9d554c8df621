"""The event model: wire events -> touch/mouse/gesture/joystick/key events, listeners, devices, modes."""
import pytest

from tinygl.input import (
    Choice,
    EventQueue,
    EventTarget,
    Locator,
    Stroke,
    String,
    Translator,
    Valuator,
    clip_coordinates,
    request,
    sample,
)
from tinygl.input.events import Event, EventKind as K

W, H = 240, 320


def touch(kind, t, x, y, p=500):
    return Event(kind, t, x=x, y=y, pressure=p)


def types(events):
    return [e.type for e in events]


def test_clip_coordinates_follow_book_3_7_with_the_height():
    # top-left corner -> (-1, 1); bottom-right pixel edge -> (1, -1); centre -> (0, 0)
    assert clip_coordinates(0, 0, W, H) == (-1.0, 1.0)
    assert clip_coordinates(W, H, W, H) == (1.0, -1.0)
    assert clip_coordinates(120, 160, W, H) == (0.0, 0.0)
    # the y term uses the height: on a 240x320 panel y = 80 is a quarter down -> clip 0.5
    assert clip_coordinates(0, 80, W, H)[1] == pytest.approx(0.5)


def test_tap_gives_touch_mouse_and_click_with_window_and_clip_coordinates():
    tr = Translator(W, H)
    out = tr.feed(touch(K.TOUCH_DOWN, 100, 60, 80)) + tr.feed(touch(K.TOUCH_UP, 180, 61, 80, 0))
    assert types(out) == ["touchstart", "mousedown", "touchend", "mouseup", "click"]
    click = out[-1]
    assert (click.clientX, click.clientY, click.windowY) == (60, 80, H - 1 - 80)
    assert (click.clipX, click.clipY) == (pytest.approx(-0.5), pytest.approx(0.5))
    assert out[0].pressure == 500


def test_drag_starts_after_the_slop_and_reports_movement():
    tr = Translator(W, H)
    out = tr.feed(touch(K.TOUCH_DOWN, 0, 100, 100))
    out += tr.feed(touch(K.TOUCH_MOVE, 10, 103, 100))      # within the slop: no drag yet
    assert "dragstart" not in types(out)
    out += tr.feed(touch(K.TOUCH_MOVE, 20, 112, 100))
    out += tr.feed(touch(K.TOUCH_MOVE, 30, 120, 104))
    out += tr.feed(touch(K.TOUCH_UP, 40, 120, 104, 0))
    drags = [e for e in out if e.type == "drag"]
    assert types(out).count("dragstart") == 1 and "click" not in types(out)
    assert [(d.movementX, d.movementY) for d in drags] == [(9, 0), (8, 4)]
    assert (drags[0].startX, drags[0].startY) == (100, 100)
    assert types(out)[-1] == "dragend"


def test_long_press_fires_from_advance_and_suppresses_the_click():
    tr = Translator(W, H)
    tr.feed(touch(K.TOUCH_DOWN, 1000, 50, 50))
    assert tr.advance(1700) == []
    lp = tr.advance(1801)
    assert types(lp) == ["longpress"] and lp[0].timeStamp == 1800
    assert tr.advance(3000) == []                        # once per press
    assert "click" not in types(tr.feed(touch(K.TOUCH_UP, 3100, 50, 50, 0)))


def test_slow_release_is_not_a_click():
    tr = Translator(W, H)
    tr.feed(touch(K.TOUCH_DOWN, 0, 5, 5))
    out = tr.feed(touch(K.TOUCH_UP, 700, 5, 5, 0))     # 700 ms: too slow for a click, too short for long
    assert "click" not in types(out) and "longpress" not in types(out)


def test_joystick_rate_integrates_a_position():
    tr = Translator(W, H, stick_rate=100.0)
    out = tr.feed(Event(K.JOYSTICK, 0, x=32767, y=-32767 // 2))
    assert types(out) == ["joystick"] and out[0].stickX == 1.0 and out[0].stickY == pytest.approx(-0.5, abs=1e-4)
    moves = tr.advance(500)                              # 0.5 s at 100 px/s: +50 x, -25 y
    assert types(moves) == ["joystickmove"]
    assert (moves[0].clientX, moves[0].clientY) == (pytest.approx(170.0), pytest.approx(135.0, abs=0.01))
    tr.feed(Event(K.JOYSTICK, 600, x=0, y=0))             # the 100 ms before it still counted
    assert tr.position[0] == pytest.approx(180.0)
    assert tr.advance(2000) == []                        # centred: no movement


def test_joystick_position_stays_on_the_panel():
    tr = Translator(W, H, stick_rate=1000.0)
    tr.feed(Event(K.JOYSTICK, 0, x=-32767, y=32767))
    tr.advance(5000)
    assert tr.position == (0.0, H - 1.0)


def test_buttons_become_keys_with_a_keymap_for_the_books_keys():
    tr = Translator(W, H, button_names=["A", "B", "X"], keymap={"A": "1", "B": "2", "X": "3"})
    out = tr.feed(Event(K.BUTTON_DOWN, 5, button=1)) + tr.feed(Event(K.BUTTON_UP, 90, button=1))
    assert types(out) == ["buttondown", "keydown", "buttonup", "keyup"]
    assert (out[1].key, out[1].keyCode, out[1].buttonName) == ("2", 50, "B")


def test_default_keymap_arrows_and_letters():
    tr = Translator(W, H, button_names=["A", "CTRL", "UP"])
    codes = [e.keyCode for i in range(3) for e in tr.feed(Event(K.BUTTON_DOWN, 0, button=i)) if e.type == "keydown"]
    assert codes == [65, 13, 38]
    with pytest.raises(ValueError, match="button 'Z'"):
        Translator(W, H, button_names=["A"], keymap={"Z": "1"})
    with pytest.raises(ValueError, match="unknown key"):
        Translator(W, H, button_names=["A"], keymap={"A": "F13"})


def test_event_target_order_remove_and_bad_listener():
    t, seen = EventTarget(), []
    f = lambda e: seen.append(("f", e.type))
    t.addEventListener("click", f)
    t.addEventListener("click", lambda e: seen.append(("g", e.type)))
    t.addEventListener("click", f)                       # duplicate: ignored, as in the DOM
    tr = Translator(W, H)
    tr.feed(touch(K.TOUCH_DOWN, 0, 1, 1))
    click = tr.feed(touch(K.TOUCH_UP, 10, 1, 1, 0))[-1]
    assert t.dispatchEvent(click) and seen == [("f", "click"), ("g", "click")] and click.target is t
    t.removeEventListener("click", f)
    seen.clear()
    t.dispatchEvent(click)
    assert seen == [("g", "click")]
    with pytest.raises(TypeError):
        t.addEventListener("click", 3)


def dispatch_all(target, events):
    for e in events:
        target.dispatchEvent(e)


def test_logical_devices_measures_and_modes():
    window = EventTarget()
    loc, stroke, text, stick = Locator().listen(window), Stroke().listen(window), String().listen(window), \
        Valuator(axis=1).listen(window)
    choice = Choice().listen(window)
    queue = EventQueue(loc, choice)
    tr = Translator(W, H, button_names=["A", "B", "CTRL"], keymap={"A": "4", "B": "2"})
    script = [touch(K.TOUCH_DOWN, 0, 60, 240), touch(K.TOUCH_UP, 50, 60, 240, 0),
              touch(K.TOUCH_DOWN, 100, 0, 0), touch(K.TOUCH_MOVE, 110, 20, 0), touch(K.TOUCH_MOVE, 120, 40, 0),
              touch(K.TOUCH_UP, 130, 40, 0, 0),
              Event(K.BUTTON_DOWN, 200, button=0), Event(K.BUTTON_DOWN, 210, button=1),
              Event(K.BUTTON_DOWN, 220, button=2), Event(K.JOYSTICK, 230, x=0, y=32767)]
    steps = iter(script)

    def step():
        dispatch_all(window, tr.feed(next(steps)))
    # request mode: run the loop until the locator triggers (the first click)
    assert request(loc, step) == (pytest.approx(-0.5), pytest.approx(-0.5))
    for _ in range(4):
        step()
    assert sample(stroke) == [(-1.0, 1.0), (pytest.approx(-1 + 40 / 240), 1.0), (pytest.approx(-2 / 3), 1.0)]
    for _ in range(4):
        step()
    assert sample(text) == "42" and sample(stick) == 1.0
    assert queue.get() == ("locator", (pytest.approx(-0.5), pytest.approx(-0.5)))
    assert [queue.get()[1] for _ in range(3)] == [0, 1, 2] and queue.get() is None


def test_request_times_out_on_its_clock():
    now = [0.0]

    def step():
        now[0] += 0.1
    with pytest.raises(TimeoutError, match="locator"):
        request(Locator(), step, timeout_s=1.0, clock=lambda: now[0])
