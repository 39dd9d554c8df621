"""Touch controllers answering the transactions a driver makes: XPT2046 (SPI), FT6x36 and CST816S (I2C).

All read one ``TouchSurface``: where a finger is on the glass (native glass pixels) on the
simulated clock. Readings carry deterministic seeded noise.
"""
from __future__ import annotations

import random
from dataclasses import dataclass
from typing import Callable

from tinygl.hostsim.bus import Net
from tinygl.hostsim.clock import SimClock


class TouchSurface:
    """The finger on the glass: position in native glass pixels, pressure 0..1, or lifted."""

    def __init__(self, clock: SimClock, width: int, height: int) -> None:
        self.clock = clock
        self.width, self.height = width, height
        self.down = False
        self.x = self.y = 0.0
        self.pressure = 0.0
        self.changed_us = clock.now_us
        self._watchers: list[Callable[[], None]] = []

    def watch(self, fn: Callable[[], None]) -> None:
        self._watchers.append(fn)

    def _set(self, down: bool, x: float, y: float, pressure: float) -> None:
        self.down, self.pressure = down, pressure
        self.x = min(max(float(x), 0.0), self.width - 1.0)
        self.y = min(max(float(y), 0.0), self.height - 1.0)
        self.changed_us = self.clock.now_us
        for fn in list(self._watchers):
            fn()

    def press(self, x: float, y: float, pressure: float = 0.6) -> None:
        self._set(True, x, y, pressure)

    def move(self, x: float, y: float) -> None:
        self._set(self.down, x, y, self.pressure)

    def release(self) -> None:
        self._set(False, self.x, self.y, 0.0)


@dataclass(frozen=True)
class RawMapping:
    """How a resistive film's raw X/Y relate to the glass: ranges, axis swap and mirroring.

    Raw X = x_range[0] + u * (x_range[1] - x_range[0]) with u the glass fraction along the axis the
    X channel measures (glass x, or glass y when swap_xy), reversed when invert_x; likewise Y.
    """

    x_range: tuple[int, int] = (200, 3900)
    y_range: tuple[int, int] = (200, 3900)
    swap_xy: bool = False
    invert_x: bool = False
    invert_y: bool = False

    def raw(self, gx: float, gy: float, width: int, height: int) -> tuple[float, float]:
        u, v = gx / max(width - 1, 1), gy / max(height - 1, 1)
        if self.swap_xy:
            u, v = v, u
        if self.invert_x:
            u = 1.0 - u
        if self.invert_y:
            v = 1.0 - v
        return (self.x_range[0] + u * (self.x_range[1] - self.x_range[0]),
                self.y_range[0] + v * (self.y_range[1] - self.y_range[0]))


# XPT2046 datasheet Table 1 / Figure 12: control byte S A2 A1 A0 MODE SER/DFR PD1 PD0.
XPT_X, XPT_Y, XPT_Z1, XPT_Z2 = 0b101, 0b001, 0b011, 0b100


class XPT2046:
    """Resistive touch ADC on SPI (about 2 MHz). 24-clock conversions: the control byte, then one
    busy clock, then 12 result bits MSB first, zero-filled (datasheet Figure 12); control bytes may
    overlap the previous result's last byte (16-clock mode). PENIRQ is low while touched if
    PD0 = 0 in the last control byte. Clocked far above ``max_hz`` the sample-and-hold has no
    time to settle: conversions return garbage (seeded), as a shared bus left at panel speed gives."""

    max_hz = 2_500_000
    sck_hz = 0

    def __init__(self, clock: SimClock, surface: TouchSurface, penirq: Net | None = None, *,
                 mapping: RawMapping = RawMapping(), noise: int = 6, seed: int = 0) -> None:
        self.clock, self.surface, self.penirq = clock, surface, penirq
        self.mapping = mapping
        self.noise = noise
        self._rng = random.Random(seed)
        self._bits: list[int] = []
        self._last_channel: int | None = None
        self._penirq_enabled = True
        self.conversions = 0
        surface.watch(self._update_irq)
        self._update_irq()

    def _update_irq(self) -> None:
        if self.penirq is not None:
            self.penirq.drive_ext(0 if (self.surface.down and self._penirq_enabled) else 1)

    def true_value(self, channel: int) -> float:
        """The noiseless 12-bit reading of ``channel`` now (X, Y from the mapping; Z1/Z2 from pressure)."""
        s = self.surface
        if channel in (XPT_X, XPT_Y):
            if not s.down:
                return 0.0
            rx, ry = self.mapping.raw(s.x, s.y, s.width, s.height)
            return rx if channel == XPT_X else ry
        if channel == XPT_Z1:
            return 200 + 800 * s.pressure if s.down else 0.0
        if channel == XPT_Z2:
            return 4095 - 600 - 2000 * s.pressure if s.down else 4095.0
        return 2048.0

    def _convert(self, channel: int, eight_bit: bool) -> int:
        err = self._rng.randint(-self.noise, self.noise)
        if channel != self._last_channel:      # the first conversion after switching has not settled
            err += self._rng.choice((-1, 1)) * 4 * self.noise
        self._last_channel = channel
        if self.sck_hz > 2 * self.max_hz:
            err = self._rng.randint(-4095, 4095)
        v = min(max(int(round(self.true_value(channel))) + err, 0), 4095)
        self.conversions += 1
        return v >> 4 if eight_bit else v

    def select(self) -> None:
        self._bits = []

    def deselect(self) -> None:
        self._bits = []

    def transfer(self, mosi: bytes) -> bytes:
        out = bytearray()
        for b in mosi:
            bits, self._bits = self._bits[:8], self._bits[8:]
            bits += [0] * (8 - len(bits))
            out.append(sum(bit << (7 - i) for i, bit in enumerate(bits)))
            if b & 0x80 and not self._bits:
                channel, eight = (b >> 4) & 7, bool(b & 0x08)
                self._penirq_enabled = not (b & 0x01)
                value = self._convert(channel, eight)
                n = 8 if eight else 12
                self._bits = [0] + [(value >> (n - 1 - i)) & 1 for i in range(n)]
                self._bits += [0] * (-len(self._bits) % 8)
                self._update_irq()
        return bytes(out)


@dataclass(frozen=True)
class PointMapping:
    """Capacitive controller coordinates from glass pixels: optional swap/mirror, then scale."""

    width: int
    height: int
    swap_xy: bool = False
    invert_x: bool = False
    invert_y: bool = False

    def point(self, gx: float, gy: float, glass_w: int, glass_h: int) -> tuple[int, int]:
        u, v = gx / max(glass_w - 1, 1), gy / max(glass_h - 1, 1)
        if self.swap_xy:
            u, v = v, u
        if self.invert_x:
            u = 1.0 - u
        if self.invert_y:
            v = 1.0 - v
        return int(round(u * (self.width - 1))), int(round(v * (self.height - 1)))


class _I2cRegisters:
    """Register-pointer I2C slave: a write sets the pointer then stores bytes; reads auto-increment."""

    def __init__(self) -> None:
        self.ptr = 0
        self.writable: set[int] = set()
        self.regs = bytearray(256)

    def reg(self, addr: int) -> int:
        return self.regs[addr]

    def i2c_write(self, data: bytes) -> bool:
        if not self.awake():
            return False
        if data:
            self.ptr = data[0]
            for b in data[1:]:
                if self.ptr in self.writable:
                    self.regs[self.ptr] = b
                    self.on_write(self.ptr, b)
                self.ptr = (self.ptr + 1) & 0xFF
        return True

    def i2c_read(self, n: int) -> bytes | None:
        if not self.awake():
            return None
        self.refresh()
        out = bytes(self.reg((self.ptr + i) & 0xFF) for i in range(n))
        self.ptr = (self.ptr + n) & 0xFF
        return out

    def awake(self) -> bool:
        return True

    def refresh(self) -> None:
        """Update the point registers from the surface before a read."""

    def on_write(self, reg: int, value: int) -> None:
        """A host write to a writable register."""


class FT6x36(_I2cRegisters):
    """FocalTech FT6206/FT6236/FT6336 capacitive controller at 0x38 (FT6x36 application note:
    0x02 TD_STATUS, 0x03.. points of 6 bytes: event flag | X[11:8], X[7:0], id | Y[11:8], Y[7:0],
    weight, misc; 0xA3 chip id, 0xA4 G_MODE, 0xA6 firmware, 0xA8 vendor id 0x11). INT is held
    low while touched (polling mode, G_MODE 0)."""

    address = 0x38

    def __init__(self, clock: SimClock, surface: TouchSurface, int_net: Net | None = None, *,
                 mapping: PointMapping | None = None, chip_id: int = 0x36, seed: int = 0) -> None:
        super().__init__()
        self.clock, self.surface, self.int_net = clock, surface, int_net
        self.mapping = mapping or PointMapping(surface.width, surface.height)
        self.writable = {0x00, 0x80, 0x88, 0xA4}
        self.regs[0xA3], self.regs[0xA6], self.regs[0xA8] = chip_id, 0x10, 0x11
        self.regs[0x80], self.regs[0x88] = 0x16, 0x0E
        self._rng = random.Random(seed)
        self._reported_down = False
        surface.watch(self._update_int)
        self._update_int()

    def _update_int(self) -> None:
        if self.int_net is not None:
            self.int_net.drive_ext(0 if self.surface.down else 1)

    def refresh(self) -> None:
        s = self.surface
        x, y = self.mapping.point(s.x, s.y, s.width, s.height)
        if s.down:
            event = 2 if self._reported_down else 0      # contact / press down
            self._reported_down = True
        else:
            event = 1                                    # lift up
            self._reported_down = False
        self.regs[0x02] = 1 if s.down else 0
        self.regs[0x03] = (event << 6) | ((x >> 8) & 0x0F)
        self.regs[0x04] = x & 0xFF
        self.regs[0x05] = (0 << 4) | ((y >> 8) & 0x0F)
        self.regs[0x06] = y & 0xFF
        self.regs[0x07] = int(20 + 40 * s.pressure) if s.down else 0
        self.regs[0x08] = 0x10 if s.down else 0


CST_SLEEP_AFTER_US = 2_000_000     # CST816S enters standby about 2 s after the last touch


class CST816S(_I2cRegisters):
    """Hynitron CST816S at 0x15: 0x01 gesture (up 1, down 2, left 3, right 4, click 5, double 0x0B,
    long 0x0C), 0x02 finger count, 0x03 event | X[11:8], 0x04 X[7:0], 0x05 Y[11:8], 0x06 Y[7:0],
    0xA7 chip id 0xB4. Auto-sleeps ``CST_SLEEP_AFTER_US`` after the last touch and then NAKs I2C
    until touched or reset (0xFE != 0 disables auto sleep). INT is low while touched."""

    address = 0x15

    def __init__(self, clock: SimClock, surface: TouchSurface, int_net: Net | None = None,
                 rst: Net | None = None, *, mapping: PointMapping | None = None) -> None:
        super().__init__()
        self.clock, self.surface, self.int_net = clock, surface, int_net
        self.mapping = mapping or PointMapping(surface.width, surface.height)
        self.writable = {0xE5, 0xEC, 0xED, 0xEE, 0xF9, 0xFA, 0xFE}
        self.regs[0xA7], self.regs[0xA8], self.regs[0xA9] = 0xB4, 0x00, 0x01
        self._active_us = clock.now_us
        self._deep = False
        self._down_at: tuple[int, float, float] | None = None
        self.naks = 0
        surface.watch(self._on_touch)
        if rst is not None:
            rst.watch(self._on_rst)
        self._on_touch()

    def _on_rst(self, level: int) -> None:
        if level:
            self._deep = False
            self._active_us = self.clock.now_us
            self.regs[0xFE] = 0

    def _on_touch(self) -> None:
        s = self.surface
        self._active_us = self.clock.now_us
        if s.down and not self._deep:
            if self._down_at is None:
                self._down_at = (self.clock.now_us, s.x, s.y)
                self.regs[0x01] = 0
        elif not s.down and self._down_at is not None:
            self.regs[0x01] = self._gesture(*self._down_at)
            self._down_at = None
        if self.int_net is not None:
            self.int_net.drive_ext(0 if s.down else 1)

    def _gesture(self, t0: int, x0: float, y0: float) -> int:
        s = self.surface
        dx, dy = s.x - x0, s.y - y0
        if max(abs(dx), abs(dy)) >= 30:
            if abs(dx) > abs(dy):
                return 4 if dx > 0 else 3
            return 2 if dy > 0 else 1
        return 0x0C if self.clock.now_us - t0 >= 1_000_000 else 5

    def awake(self) -> bool:
        if self._deep:
            self.naks += 1
            return False
        idle = self.clock.now_us - self._active_us
        if not self.surface.down and self.regs[0xFE] == 0 and idle >= CST_SLEEP_AFTER_US:
            self.naks += 1
            return False
        return True

    def on_write(self, reg: int, value: int) -> None:
        if reg == 0xE5 and value == 0x03:
            self._deep = True                           # deep sleep: only RST wakes it

    def refresh(self) -> None:
        s = self.surface
        x, y = self.mapping.point(s.x, s.y, s.width, s.height)
        self.regs[0x02] = 1 if s.down else 0
        self.regs[0x03] = ((2 if s.down else 1) << 6) | ((x >> 8) & 0x0F)
        self.regs[0x04] = x & 0xFF
        self.regs[0x05] = (y >> 8) & 0x0F
        self.regs[0x06] = y & 0xFF
