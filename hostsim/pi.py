"""A simulated Raspberry Pi driving a panel directly: SPI0 via the spidev stand-in, D/C, RST and
backlight via the gpiod and RPi.GPIO stand-ins, so tinygl's SpiDisplay, and unmodified Pi
programs (luma.lcd, Adafruit- and Pimoroni-style drivers), can be tested byte for byte.

    with SimPi("st7789_240x240", dc=24, rst=25, bl=18) as pi:   # installs spidev/gpiod/RPi.GPIO
        display = SpiDisplay(...)          # imports spidev and gpiod as on a Pi
        ...
        pi.panel.visible()                 # what the glass shows

``touch=1, touch_irq=17`` adds an XPT2046 on /dev/spidev0.1 with PENIRQ on line 17 (press it with
``pi.touch_surface.press(x, y)``, glass pixels). ``strict`` is the panel model's (hostsim.panels): None follows ``panels.STRICT_DEFAULT``; False
runs commands sent inside a datasheet wait and lists them in ``pi.panel.log.violations``.
"""
from __future__ import annotations

import sys
from typing import Any

from tinygl.hostsim import gpiod as sim_gpiod
from tinygl.hostsim import rpigpio as sim_rpigpio
from tinygl.hostsim import spidev as sim_spidev
from tinygl.hostsim.bus import Nets, SpiBus
from tinygl.hostsim.clock import WallClock
from tinygl.hostsim.panels import Panel
from tinygl.hostsim.touch import XPT2046, RawMapping, TouchSurface


class SimPi:
    """Panel on /dev/spidev<bus>.<device>, D/C/RST/BL on /dev/gpiochip0 line offsets (BCM numbers)."""

    def __init__(self, variant: str = "st7789_240x240", *, dc: int = 24, rst: int | None = 25,
                 bl: int | None = None, spi: tuple[int, int] = (0, 0), chip: str = "/dev/gpiochip0",
                 seed: int = 0, strict: bool | None = None, touch: int | None = None,
                 touch_irq: int | None = None, touch_mapping: RawMapping | None = None) -> None:
        self.clock = WallClock()
        self.nets = Nets()
        self.bus = SpiBus(self.clock, f"spi{spi[0]}")
        cs = self.nets[("ce", spi)]
        cs.set_board_pull(1)
        rst_net = self.nets[rst] if rst is not None else None
        if rst_net is not None:
            rst_net.set_board_pull(1)
        self.panel = Panel(variant, self.clock, self.nets[dc], rst_net, seed=seed, strict=strict)
        self.bus.attach(self.panel, cs)
        self.touch_surface = TouchSurface(self.clock, self.panel.glass.width, self.panel.glass.height)
        self.touch = None
        self.touch_cs = (spi[0], touch)
        if touch is not None:    # an XPT2046 on the same bus, its own CE, PENIRQ on a GPIO line
            tcs = self.nets[("ce", self.touch_cs)]
            tcs.set_board_pull(1)
            irq = self.nets[touch_irq] if touch_irq is not None else None
            self.touch = XPT2046(self.clock, self.touch_surface, irq, mapping=touch_mapping or RawMapping(),
                                 seed=seed + 1)
            self.bus.attach(self.touch, tcs)
        self.bl = bl
        self.spi, self.chip = spi, chip
        self._saved: dict[str, Any] = {}

    def backlight(self) -> int | None:
        return None if self.bl is None else self.nets[self.bl].level()

    def install(self) -> "SimPi":
        """Register the devices and put the stand-ins into sys.modules as spidev, gpiod and RPi.GPIO."""
        sim_spidev.attach(self.spi[0], self.spi[1], self.bus, self.nets[("ce", self.spi)])
        if self.touch is not None:
            sim_spidev.attach(*self.touch_cs, self.bus, self.nets[("ce", self.touch_cs)])
        sim_gpiod.attach(self.chip, self.nets)
        sim_rpigpio.attach(self.nets)
        mods = {"spidev": sim_spidev, **sim_gpiod.modules(), **sim_rpigpio.modules()}
        for name, mod in mods.items():
            self._saved[name] = sys.modules.get(name)
            sys.modules[name] = mod
        return self

    def uninstall(self) -> None:
        for name, mod in self._saved.items():
            if mod is None:
                sys.modules.pop(name, None)
            else:
                sys.modules[name] = mod
        self._saved.clear()
        sim_spidev.detach_all()
        sim_gpiod.detach_all()
        sim_rpigpio.detach_all()

    def __enter__(self) -> "SimPi":
        return self.install()

    def __exit__(self, *exc: Any) -> None:
        self.uninstall()
