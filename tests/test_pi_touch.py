"""Touch on a Raspberry Pi: an XPT2046 on the panel's SPI bus (CE1) with PENIRQ on a GPIO, read by
SpiDisplay and reported through the same events() as every display (hostsim's spidev/gpiod stand-ins)."""
import pytest

from tinygl.display import open_display
from tinygl.display.spi import SpiDisplay, import_pi_module
from tinygl.hostsim.pi import SimPi


@pytest.fixture
def pi():
    with SimPi("ili9341_240x320", dc=24, rst=25, touch=1, touch_irq=17) as rig:
        yield rig


def kinds(events):
    return [(e.kind.value, e.x, e.y) for e in events]


def test_press_move_release_arrive_as_events_in_panel_pixels(pi):
    with open_display("spi:0.0?dc=24&rst=25&panel=ili9341&width=240&height=320&touch=1&touch_irq=17") as d:
        assert list(d.events()) == []              # nobody touches: PENIRQ high, no SPI traffic needed
        pi.touch_surface.press(60, 200)
        (down,) = d.events()
        # the uncalibrated film spans raw 200..3900 over the glass: within a pixel or two of the press
        assert down.kind.value == "touch_down" and abs(down.x - 60) <= 2 and abs(down.y - 200) <= 2
        assert down.pressure > 0
        pi.touch_surface.move(180, 40)
        (move,) = d.events()
        assert move.kind.value == "touch_move" and abs(move.x - 180) <= 2 and abs(move.y - 40) <= 2
        pi.touch_surface.release()
        assert kinds(d.events()) == [("touch_up", move.x, move.y)]
        assert list(d.events()) == []


def test_touch_follows_the_panel_rotation(pi):
    with open_display("spi:0.0?dc=24&rst=25&panel=ili9341&width=240&height=320&touch=1&touch_irq=17") as d:
        d.set_rotation(1)                          # 320x240: rotation-0 (u, v) shows at (v, 239 - u)
        pi.touch_surface.press(60, 200)
        (down,) = d.events()
        assert abs(down.x - 200) <= 2 and abs(down.y - (239 - 60)) <= 2


def test_the_panel_still_draws_with_touch_on_the_bus(pi):
    import numpy as np
    with open_display("spi:0.0?dc=24&rst=25&panel=ili9341&width=240&height=320&touch=1&touch_irq=17") as d:
        fb = np.full((320, 240), 0x07E0, np.uint16)
        pi.touch_surface.press(10, 10)
        d.show(fb)
        list(d.events())
        fb[:50] = 0xF800
        d.show(fb)
        assert np.array_equal(pi.panel.visible(), fb)


def test_missing_spidev_names_the_extra(monkeypatch):
    monkeypatch.setitem(__import__("sys").modules, "spidev", None)   # import spidev now fails as if absent
    with pytest.raises(ModuleNotFoundError, match=r"pip install 'tinygl\[spi\]'"):
        import_pi_module("spidev")
    with pytest.raises(ModuleNotFoundError, match=r"spidev module: pip install 'tinygl\[spi\]'"):
        SpiDisplay()
