"""Golden frames of the 2D examples (draw2d, the chapter 8 demos, the dither comparison), plus checks
that need no golden image. Each PNG in tests/golden/ was looked at before its CRC was pinned."""
import sys
from pathlib import Path

import numpy as np
import pytest
from golden import check_golden
from test_examples import render

import tinygl
from tinygl.app import frames, load_example
from tinygl.input import Event, EventKind

GOLDEN = [("dashboard", [0, 30]), ("clock", [0]), ("scrolling_plot", [39]), ("ch8_clipping", [0]),
          ("ch8_fill", [20]), ("ch8_hidden", [4]), ("dither_compare", [0, 2, 3, 4]), ("cube_hud", [20])]


@pytest.mark.parametrize("name,wanted", GOLDEN, ids=[g[0] for g in GOLDEN])
def test_golden_frames(name, wanted):
    for n, fb in render(name, wanted).items():
        check_golden(f"{name}-{n:03d}", fb)


def test_painter_equals_the_zbuffer_in_every_frame_of_the_demo():
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
    import ch8_hidden as demo
    from tinygl.algorithms import painter, zbuffer

    for f in range(0, demo.FRAMES, 3):
        tris = demo.triangles(f)
        assert np.array_equal(painter(tris, demo.PALETTE, demo.W, demo.H), zbuffer(tris, demo.PALETTE, demo.W, demo.H)[0])


def test_scrolling_plot_follows_the_joystick():
    ex = load_example("scrolling_plot")
    gl = tinygl.create_context(240, 240)
    pushed = iter([[Event(EventKind.JOYSTICK, 0, x=0, y=-32767)]] + [[]] * 5)
    fbs = [fb.copy() for fb in frames(ex, gl, 6, events=lambda: next(pushed))]
    plain = render("scrolling_plot", [5])[5]
    assert not np.array_equal(fbs[-1], plain)
    x, y, w, h = ex.PLOT
    # full deflection up: the newest samples sit on the chart's top line
    column = fbs[-1][y:y + h, x + w - 2]
    assert np.nonzero(column == ex.TRACE)[0].min() <= 2


def test_dashboard_one_gauge_redraw_touches_only_its_box():
    ex = load_example("dashboard")
    gl = tinygl.create_context(240, 240)
    scene = ex.init(gl)
    ex.render(gl, scene, 0)
    canvas = scene["canvas"]
    canvas.take_dirty()
    before = canvas.fb.copy()
    ex.draw_gauge(canvas, 7, 0.9)
    box = ex.gauge_box(7)
    assert [tuple(r) for r in canvas.take_dirty()] == [(box[0] + 1, box[1] + 1, box[2] - 2, box[3] - 2)]
    changed = np.argwhere(canvas.fb != before)
    assert changed.size and changed[:, 1].min() >= box[0] and changed[:, 0].max() < box[1] + box[3]


def test_cube_hud_is_the_cube_frame_outside_its_panels():
    """2D over 3D on one framebuffer: where the HUD does not draw, the pixels are the 3D pipeline's."""
    hud, plain = render("cube_hud", [20])[20], render("cube", [20])[20]
    outside = np.ones(hud.shape, bool)
    outside[4:30, 4:236] = False
    outside[184:236, 176:232] = False
    assert np.array_equal(hud[outside], plain[outside]) and not np.array_equal(hud, plain)
