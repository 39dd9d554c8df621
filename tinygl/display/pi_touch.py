"""XPT2046 resistive touch on a Raspberry Pi: the controller on the panel's SPI bus with its own chip
select (/dev/spidevB.1), PENIRQ on a GPIO input, readings turned into the same Events every display gives.

The conversions and their filter are the firmware's (tinygl.firmware.xpt2046: control bytes, the
24-clock reply, discard-then-best-two-of-three); each transfer runs at the controller's 2 MHz
while the panel's keep their own rate. Raw readings map to rotation-0 pixels by a calibration
matrix (firmware/calibrate.py's six numbers) or, uncalibrated, by stretching the nominal raw span
over the glass.
"""
from __future__ import annotations

import time
from typing import Any

from tinygl.firmware import calibrate
from tinygl.firmware import xpt2046 as chip
from tinygl.input.events import Event, EventKind

RAW_SPAN = (200, 3900)   # the raw span an uncalibrated XPT2046 film covers (as firmware/inputs.py assumes)


def stretch_matrix(width: int, height: int, swap_xy: bool, span: tuple[int, int] = RAW_SPAN) -> tuple:
    """The uncalibrated raw -> rotation-0 pixel matrix: the raw span over the glass, X/Y swapped if wired so."""
    lo, hi = span
    sx, sy = (width - 1) / (hi - lo), (height - 1) / (hi - lo)
    if swap_xy:
        return (0.0, sx, -lo * sx, sy, 0.0, -lo * sy)
    return (sx, 0.0, -lo * sx, 0.0, sy, -lo * sy)


class PiTouch:
    """Polls the XPT2046 (when PENIRQ is low) and reports touch_down / touch_move / touch_up in panel
    pixels of the current rotation. ``spi`` is an opened spidev.SpiDev on the touch chip select;
    ``irq_value()`` reads PENIRQ (None: no IRQ line, always poll)."""

    def __init__(self, spi: Any, irq_value: Any, width0: int, height0: int,
                 matrix: tuple | None = None, swap_xy: bool = False) -> None:
        self.spi, self.irq_value = spi, irq_value
        self.w0, self.h0 = width0, height0
        self.matrix = matrix or stretch_matrix(width0, height0, swap_xy)
        self.down = False
        self.x = self.y = 0

    def _conv(self, cmd: int) -> int:
        reply = self.spi.xfer2([cmd, 0, 0], chip.SPI_BAUDRATE)
        return ((reply[1] << 8) | reply[2]) >> 3

    def _axis(self, cmd: int) -> int:
        self._conv(cmd)  # the first conversion after the multiplexer switches is unsettled
        return chip.best_two_average(self._conv(cmd), self._conv(cmd), self._conv(cmd))

    def _pressure(self) -> int:
        return self._conv(chip.CMD_Z1) + 4095 - self._conv(chip.CMD_Z2)

    def read(self) -> tuple[int, int, int] | None:
        """(raw_x, raw_y, z) while touched, else None."""
        if self.irq_value is not None and self.irq_value():
            return None  # PENIRQ high: nobody touches
        z = self._pressure()
        if z < chip.Z_THRESHOLD:
            return None
        x, y = self._axis(chip.CMD_X), self._axis(chip.CMD_Y)
        if self._pressure() < chip.Z_THRESHOLD:  # released during the conversions: X/Y are garbage
            return None
        return x, y, z

    def point(self, rx: int, ry: int, rotation: int) -> tuple[int, int]:
        """Raw reading -> clamped logical pixel in ``rotation`` (quarter turns clockwise)."""
        u, v = calibrate.apply(self.matrix, rx, ry)
        u = min(max(int(u + 0.5), 0), self.w0 - 1)
        v = min(max(int(v + 0.5), 0), self.h0 - 1)
        return [(u, v), (v, self.w0 - 1 - u), (self.w0 - 1 - u, self.h0 - 1 - v), (self.h0 - 1 - v, u)][rotation % 4]

    def poll(self, rotation: int = 0) -> list[Event]:
        """The events since the last poll (at most one: a press, a move or the release)."""
        now = int(time.monotonic() * 1000) & 0x3FFFFFFF
        r = self.read()
        if r is None:
            if not self.down:
                return []
            self.down = False
            return [Event(EventKind.TOUCH_UP, now, self.x, self.y, 0)]
        x, y = self.point(r[0], r[1], rotation)
        if self.down and (x, y) == (self.x, self.y):
            return []
        kind = EventKind.TOUCH_MOVE if self.down else EventKind.TOUCH_DOWN
        self.down, self.x, self.y = True, x, y
        return [Event(kind, now, x, y, min(r[2], 0xFFFF))]
