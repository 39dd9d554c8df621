"""The dirty-rectangle hint: display.show(fb, dirty=canvas.take_dirty()) compares and sends only the
rectangles a draw2d canvas touched, and the simulated glass still equals the host frame."""
import numpy as np
import pytest

from tinygl.display.sim import SimDisplay
from tinygl.draw2d import Canvas, colors
from tinygl.gl.framebuffer import frame_crc32
from tinygl.link.encoder import Encoder


def bands_inside(enc, rects):
    for b in enc.bands:
        assert any(r[0] <= b.x and b.x + b.w <= r[0] + r[2] and r[1] <= b.y and b.y + b.h <= r[1] + r[3]
                   for r in rects), (b.x, b.y, b.w, b.h)


def test_encoder_sends_only_the_hinted_rectangles_and_the_rest_later():
    e = Encoder(64, 48)
    fb = np.zeros((48, 64), np.uint16)
    e.encode(fb)                                   # full refresh: the copy is now known
    fb[5:10, 5:10] = 0xF800
    fb[30:40, 40:60] = 0x07E0
    enc = e.encode(fb, dirty=[(4, 4, 8, 8)])
    assert enc.bands and not enc.full
    bands_inside(enc, [(4, 4, 8, 8)])
    assert (e.shadow[5:10, 5:10] == 0xF800).all() and not e.shadow[30:40, 40:60].any()
    later = e.encode(fb)                           # no hint: the change outside goes now
    bands_inside(later, [(40, 30, 20, 10)])
    assert np.array_equal(e.shadow, fb)


def test_a_full_refresh_ignores_the_hint():
    e = Encoder(32, 16)
    fb = np.full((16, 32), 0x1234, np.uint16)
    enc = e.encode(fb, dirty=[(0, 0, 1, 1)])
    assert enc.full and np.array_equal(e.shadow, fb)


def test_bad_hint_is_a_clear_error():
    e = Encoder(8, 8)
    e.encode(np.zeros((8, 8), np.uint16))
    with pytest.raises(TypeError):
        e.encode(np.zeros((8, 8), np.uint16), dirty=[(1, 2, 3)])
    assert e.encode(np.zeros((8, 8), np.uint16), dirty=[(-50, -50, 10, 10), (100, 0, 5, 5)]).bands == []


def test_one_gauge_redrawn_reaches_the_glass_with_only_its_rectangle_sent():
    with SimDisplay("pico-st7789") as d:
        fb = np.zeros((d.height, d.width), np.uint16)
        c = Canvas(fb)
        c.clear(colors.DARK_GRAY)
        for i in range(4):
            c.fill_round_rect(10 + 55 * i, 20, 50, 50, 6, colors.BLUE)
            c.text(35 + 55 * i, 45, str(i), colors.WHITE, font="large", align="center", valign="middle")
        c.take_dirty()
        full = d.show(fb)
        assert d.board.crc32() == frame_crc32(fb)
        c.fill_round_rect(120, 20, 50, 50, 6, colors.RED)
        c.text(145, 45, "7", colors.WHITE, font="large", align="center", valign="middle")
        dirty = c.take_dirty()
        assert dirty == [(120, 20, 50, 50)]
        st = d.show(fb, dirty=dirty)
        assert st["status"] == "match" and d.board.crc32() == frame_crc32(fb)
        assert 0 < st["bytes_sent"] < full["bytes_sent"] / 4
