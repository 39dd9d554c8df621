"""Displays behind one interface (show / events / close), chosen by a string so examples run anywhere.

    open_display("sim")                               # simulated pico-st7789 board, in process
    open_display("sim:pico-ili9341")
    open_display("sim:pico-st7789?window=1")          # plus a live window: the mouse is the finger
    open_display("serial:/dev/ttyACM0")               # or serial:socket://127.0.0.1:7777, serial:auto
    open_display("spi:0.0?dc=24&rst=25&panel=st7789") # Raspberry Pi, panel wired to SPI0 CE0
    open_display("spi:0.0?dc=24&rst=25&panel=ili9341&touch=1&touch_irq=17")  # + XPT2046 on CE1
    open_display("png:out/")                          # PNG per frame + animated GIF
"""
from __future__ import annotations

from urllib.parse import parse_qsl

from tinygl.display.base import Display, LinkDisplay

_SPI_INT = {"dc", "rst", "bl", "width", "height", "rotation", "speed_hz", "chunk", "touch", "touch_irq"}


def _spi_options(query: str) -> dict:
    opts = {}
    for key, value in parse_qsl(query, keep_blank_values=True):
        key = "speed_hz" if key == "speed" else key
        if key in _SPI_INT:
            opts[key] = None if value.lower() in ("", "none") else int(value)
        elif key in ("panel", "variant", "chip"):
            opts[key] = value
        else:
            raise ValueError("unknown spi display option %r" % key)
    return opts


def _sim_options(query: str) -> dict:
    opts: dict = {}
    for key, value in parse_qsl(query, keep_blank_values=True):
        if key in ("window", "touch"):
            opts["sim_touch" if key == "touch" else key] = value.lower() not in ("0", "no", "false", "off")
        elif key in ("zoom", "seed"):
            opts[key] = int(value)
        elif key == "bps":
            opts["bytes_per_s"] = float(value)
        else:
            raise ValueError("unknown sim display option %r (window, zoom, touch, seed, bps)" % key)
    return opts


def open_display(spec: str, width: int = 240, height: int = 240,
                 calibration: tuple[float, ...] | None = None) -> Display:
    """A display from a spec string (see the module docstring); width/height size png displays
    and default the spi panel size (a device over a link announces its own). ``calibration``:
    the touch matrix of firmware/calibrate.py, stored on a simulated device before it boots (a
    real board keeps the one its calibration screen stored)."""
    kind, _, rest = spec.partition(":")
    if calibration is not None and kind != "sim":
        raise ValueError("calibration= is stored on simulated boards only; a real board keeps the matrix its "
                         "calibration screen stored (firmware/calibrate.py)")
    if kind == "sim":
        from tinygl.display.sim import SimDisplay
        board, _, query = rest.partition("?")
        return SimDisplay(board or "pico-st7789", calibration=calibration, **_sim_options(query))
    if kind == "serial":
        from tinygl.display.serial import SerialDisplay
        return SerialDisplay(None if rest in ("", "auto") else rest)
    if kind == "spi":
        from tinygl.display.spi import SpiDisplay
        where, _, query = rest.partition("?")
        bus, _, dev = (where or "0.0").partition(".")
        opts = dict(width=width, height=height)
        opts.update(_spi_options(query))
        return SpiDisplay(int(bus), int(dev or 0), **opts)
    if kind == "png":
        from tinygl.display.image import ImageDisplay
        return ImageDisplay(rest or "out", width, height)
    raise ValueError("unknown display %r: use sim[:BOARD], serial:PORT_OR_URL, spi:BUS.DEV?dc=..&rst=.., "
                     "or png:DIR" % spec)


__all__ = ["Display", "LinkDisplay", "open_display"]
