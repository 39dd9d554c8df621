"""The interactive examples driven the way a finger and a thumb would: taps, drags, button presses
and stick moves scripted into the simulated board (hostsim.script -> gestures, touch chip, buttons,
ADC), read by the unmodified firmware, sent over the modelled link, dispatched by tinygl.loop.
Each test pins the glass afterwards (a looked-at golden) and checks what it can by hand.
"""
import numpy as np
import pytest
from golden import check_golden

import tinygl

from tinygl.app import load_example
from tinygl.color import rgb565_to_rgb888
from tinygl.display.sim import SimDisplay
from tinygl.loop import Window
from tinygl.hostsim import script

DT = 1 / 30


def drive(name, lines, seconds, board="pico-st7789"):
    """Run example ``name`` on a simulated board with the scripted input; -> (state, window, glass)."""
    example = load_example(name)
    with SimDisplay(board) as d:
        script.schedule(d.board, script.parse(lines), start_ms=d.clock() * 1000)
        window = tinygl.run(example, d, seconds=seconds, fixed_dt=DT, keymap=getattr(example, "KEYMAP", None))
        assert window.gl.getError() == window.gl.NO_ERROR
        return window.state, window, d.board.glass().copy()


def rgb(glass, x, y):
    return tuple(int(c) for c in rgb565_to_rgb888(glass[y:y + 1, x:x + 1])[0, 0])


def test_rotating_square1_turns_by_frames():
    square, window, glass = drive("rotatingSquare1", [], 0.5)
    assert square.theta == pytest.approx(0.1 * window.frames)       # 0.1 per animation frame
    check_golden("input-rotatingSquare1", glass)


def test_rotating_square2_button_menu_and_keys():
    lines = ['{"t": 300, "tap": [60, 16]}',            # Change Direction button
             '{"t": 600, "tap": [40, 180]}',           # menu row 1: Spin Faster (delay 100 -> 50)
             '{"t": 900, "button": "X"}']              # key '3': Spin Slower (50 -> 100)
    square, window, glass = drive("rotatingSquare2", lines, 1.4)
    assert square.direction is False and square.delay == 100.0
    check_golden("input-rotatingSquare2", glass)


def test_rotating_square3_slider_sets_the_delay():
    lines = ['{"t": 300, "tap": [175, 225]}',          # track 61..188: (175 - 61) / 127 -> 89.8 -> 90 ms
             '{"t": 600, "button": "A"}']              # key '1': direction
    square, window, glass = drive("rotatingSquare3", lines, 1.0)
    assert square.delay == 90.0 and square.direction is False
    check_golden("input-rotatingSquare3", glass)


def test_square_marks_each_tap_in_the_next_colour():
    taps = [(30, 30), (120, 120), (200, 60), (60, 200)]
    buffers, window, glass = drive("square", ['{"t": %d, "tap": [%d, %d]}' % (100 + 200 * i, x, y)
                                              for i, (x, y) in enumerate(taps)], 1.1)
    assert buffers.index == 6 * len(taps)
    # the book's colours: black, red, yellow, green, each centred on its tap
    for (x, y), want in zip(taps, [(0, 0, 0), (255, 0, 0), (255, 255, 0), (0, 255, 0)]):
        assert rgb(glass, x, y) == want
    assert rgb(glass, 100, 30) == rgb(glass, 5, 235)           # elsewhere: the grey background
    check_golden("input-square", glass)


def test_triangle_strip_grows_with_taps():
    taps = [(30, 200), (120, 30), (120, 200), (210, 60), (220, 210)]
    buffers, window, glass = drive("triangle", ['{"t": %d, "tap": [%d, %d]}' % (100 + 150 * i, x, y)
                                                for i, (x, y) in enumerate(taps)], 1.0)
    assert buffers.index == 5
    background = rgb(glass, 5, 5)
    assert rgb(glass, 90, 143) != background                   # inside the first triangle (its centroid)
    assert rgb(glass, 183, 157) != background                  # inside the third
    check_golden("input-triangle", glass)


def test_cad1_rectangles_in_menu_colours():
    lines = ['{"t": 100, "tap": [20, 40]}', '{"t": 250, "tap": [100, 120]}',     # black rectangle
             '{"t": 400, "tap": [200, 40]}',                                     # menu: Yellow
             '{"t": 550, "tap": [60, 150]}', '{"t": 700, "tap": [160, 220]}',    # yellow rectangle
             '{"t": 850, "tap": [30, 230]}', '{"t": 950, "drag": [30, 230, 150, 170], "ms": 400}']
    buffers, window, glass = drive("cad1", lines, 1.25)
    assert buffers.index == 8
    assert rgb(glass, 60, 80) == (0, 0, 0) and rgb(glass, 110, 185) == (255, 255, 0)
    check_golden("input-cad1", glass)                           # plus the rubber band of the drag


def test_cad2_polygons_end_button_and_rubber_band():
    lines = ['{"t": 100, "tap": [20, 150]}', '{"t": 250, "tap": [150, 150]}', '{"t": 400, "tap": [80, 30]}',
             '{"t": 550, "tap": [200, 40]}',                 # Yellow
             '{"t": 700, "tap": [200, 120]}',                # End Poly
             '{"t": 850, "tap": [30, 220]}', '{"t": 1000, "tap": [130, 180]}', '{"t": 1150, "tap": [100, 235]}',
             '{"t": 1300, "drag": [120, 225, 60, 170], "ms": 500}']
    polygons, window, glass = drive("cad2", lines, 1.6)
    assert polygons.polygons() == [(0, 3), (3, 3)]
    assert rgb(glass, 83, 110) == (0, 0, 0) and rgb(glass, 87, 211) == (255, 255, 0)
    check_golden("input-cad2", glass)


def test_trackball_drag_then_coast():
    ball, window, glass = drive("trackball", ['{"t": 100, "drag": [60, 120, 180, 100], "ms": 300}'], 1.2)
    assert ball.velocity > 0 and not ball.tracking           # lifted while moving: still turning
    check_golden("input-trackball", glass)


def test_pickcube_lights_the_tapped_faces():
    lit, window, glass = drive("pickcube", ['{"t": 100, "tap": [60, 150]}', '{"t": 400, "tap": [190, 120]}'], 0.8)
    assert lit == [True, True, False, False, False, False]      # front (+z) and right (+x)
    assert rgb(glass, 60, 150) == (0, 255, 255) and rgb(glass, 190, 120) == (0, 255, 255)
    assert window.layers[0].widgets[0].text == "right (+x)"
    check_golden("input-pickcube", glass)


def test_paint_strokes_in_two_colours():
    lines = ['{"t": 100, "drag": [20, 40, 150, 100], "ms": 300}', '{"t": 500, "tap": [200, 22]}',
             '{"t": 700, "drag": [30, 200, 140, 150], "ms": 300}']
    state, window, glass = drive("paint", lines, 1.2)
    assert state["count"] > 40
    assert rgb(glass, 85, 70) == (0, 0, 0) and rgb(glass, 85, 175) == (255, 0, 0)
    check_golden("input-paint", glass)


def loop_lags(monkeypatch) -> list:
    """Record, after every turn of tinygl.loop, how far its fixed-step time is behind the display's clock (s)."""
    lags, step = [], Window.step

    def recording_step(window):
        shown = step(window)
        lags.append(window.display.clock() - window._t0 - window.now() / 1000.0)
        return shown
    monkeypatch.setattr(Window, "step", recording_step)
    return lags


def test_robot_arm_follows_the_stick_and_buttons(monkeypatch):
    lags = loop_lags(monkeypatch)
    lines = ['{"t": 100, "stick": [1.0, 0.0]}', '{"t": 600, "stick": [0.0, -1.0]}', '{"t": 900, "stick": [0, 0]}',
             '{"t": 1000, "button": "A"}']
    theta, window, glass = drive("robotArm", lines, 1.4, board="esp32s3-st7789")
    # base: 90 deg/s for the turns that read the stick held: its 0.5 s of simulated time, plus what the
    # loop's fixed steps make up when they lagged the clock (first frames slower than a step) and catch up,
    # plus a step at each end; lower arm: at most 0.3 s up at 90 deg/s from 30; upper arm -60 + 10
    assert 10 < theta[0] <= 90 * (0.5 + max(lags) + 2 * DT) and 35 < theta[1] < 90 and theta[2] == -50.0
    check_golden("input-robotArm", glass)
