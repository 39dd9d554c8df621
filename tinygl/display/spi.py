"""SpiDisplay: a Raspberry Pi driving the panel itself over Linux spidev, D/C, RST, BL via gpiod v2.

The panel drivers are the firmware's own (firmware/panel.py over the quirk tables of
firmware/panels.py); this module only provides their PanelBus over spidev + gpiod and sends the
delta encoder's dirty rectangles as CASET/RASET/RAMWR (SOLID ones through the driver's fill).
The spidev and gpiod modules are injectable (hostsim's stand-ins in tests) and imported only
when a display is opened, never at module import.
"""
from __future__ import annotations

import importlib
import time
from typing import Any, Callable

from tinygl.firmware import panels as panel_tables
from tinygl.firmware import tglwire as w
from tinygl.link.encoder import Encoder, as_frame
from tinygl.display.base import Display

DRIVERS = {"st7789": ("firmware.st7789", "ST7789"), "ili9341": ("firmware.ili9341", "ILI9341"),
           "st7735": ("firmware.st7735", "ST7735")}
SPIDEV_BUFSIZ_PATH = "/sys/module/spidev/parameters/bufsiz"
DEFAULT_BUFSIZ = 4096        # spidev's default bufsiz: the largest single transfer
RAW_BAND_BYTES = 1 << 16     # pixel bytes per RAMWR band (the bus chunks them further)


def spidev_bufsiz() -> int:
    """The kernel's spidev transfer limit (bytes), or the 4096 default where it cannot be read."""
    try:
        with open(SPIDEV_BUFSIZ_PATH) as f:
            return int(f.read().strip())
    except (OSError, ValueError):
        return DEFAULT_BUFSIZ


class SpidevBus:
    """PanelBus (PROTOCOL.md section 2) over an opened spidev.SpiDev and a gpiod v2 line request.

    Chip select is the spidev device's own CE line. The backlight line is on/off (level > 0);
    gpiod has no PWM.
    """

    def __init__(self, spi: Any, lines: Any, value: Any, dc: int, rst: int | None, bl: int | None,
                 chunk: int, sleep: Callable[[float], None] = time.sleep) -> None:
        self.spi, self.lines, self.value = spi, lines, value
        self.dc, self.rst, self.bl = dc, rst, bl
        self.chunk = chunk
        self._sleep = sleep
        self.bytes_written = 0

    def _level(self, line: int, high: bool) -> None:
        self.lines.set_value(line, self.value.ACTIVE if high else self.value.INACTIVE)

    def _stream(self, buf) -> None:
        mv = memoryview(buf).cast("B")
        for i in range(0, len(mv), self.chunk):
            self.spi.writebytes2(mv[i:i + self.chunk])
        self.bytes_written += len(mv)

    def command(self, cmd: int, data=None) -> None:
        self._level(self.dc, False)
        self._stream(bytes((cmd,)))
        if data:
            self._level(self.dc, True)
            self._stream(data)

    def write_data(self, buf) -> None:
        if len(buf):
            self._level(self.dc, True)
            self._stream(buf)

    def hard_reset(self) -> None:
        if self.rst is None:
            self.command(panel_tables.SWRESET)
        else:
            self._level(self.rst, False)
            self.sleep_ms(panel_tables.RESET_PULSE_MS)
            self._level(self.rst, True)
        self.sleep_ms(panel_tables.RESET_WAIT_MS)

    def sleep_ms(self, ms: int) -> None:
        self._sleep(ms / 1000.0)

    def set_backlight(self, level: int) -> None:
        if self.bl is not None:
            self._level(self.bl, level > 0)


class SpiDisplay(Display):
    """A panel on /dev/spidev<bus>.<device> with D/C, RST and backlight on gpiochip lines."""

    def __init__(self, bus: int = 0, device: int = 0, *, dc: int = 24, rst: int | None = 25,
                 bl: int | None = None, panel: str = "st7789", width: int = 240, height: int = 240,
                 rotation: int = 0, variant: str | None = None, speed_hz: int = 40_000_000,
                 chip: str = "/dev/gpiochip0", spidev: Any = None, gpiod: Any = None,
                 chunk: int | None = None, tile: tuple[int, int] = (16, 8),
                 sleep: Callable[[float], None] = time.sleep) -> None:
        if panel not in DRIVERS:
            raise ValueError("unknown panel driver %r; known: %s" % (panel, ", ".join(sorted(DRIVERS))))
        spidev = spidev or importlib.import_module("spidev")
        gpiod = gpiod or importlib.import_module("gpiod")
        line = importlib.import_module(gpiod.__name__ + ".line") if not hasattr(gpiod, "line") else gpiod.line
        self._spi = spidev.SpiDev()
        self._spi.open(bus, device)
        self._spi.mode = 0
        self._spi.max_speed_hz = int(speed_hz)
        pins = [p for p in (dc, rst, bl) if p is not None]
        settings = gpiod.LineSettings(direction=line.Direction.OUTPUT, output_value=line.Value.ACTIVE)
        try:
            self._lines = gpiod.request_lines(chip, consumer="tinygl", config={tuple(pins): settings})
        except BaseException:
            self._spi.close()
            raise
        self.bus = SpidevBus(self._spi, self._lines, line.Value, dc, rst, bl,
                             chunk or spidev_bufsiz(), sleep)
        module, cls = DRIVERS[panel]
        self.panel = getattr(importlib.import_module(module), cls)(self.bus, width, height, rotation, variant)
        self.tile = tile
        self._closed = False
        self.panel.init()
        self.bus.set_backlight(255)
        self._new_encoder()

    def _new_encoder(self) -> None:
        self.width, self.height = self.panel.width, self.panel.height
        # the panel already shows black after init(): start the copy from there
        self.encoder = Encoder(self.width, self.height, RAW_BAND_BYTES + w.RECT_HEADER_SIZE,
                               w.ENCMASK_RAW | w.ENCMASK_SOLID, self.tile)
        self.encoder.stale[:] = False

    def show(self, fb, dirty=None) -> dict:
        before = self.bus.bytes_written
        enc = self.encoder.encode(as_frame(fb, self.width, self.height), dirty=dirty)
        for b in enc.bands:
            if b.encoding == w.ENC_SOLID:
                self.panel.fill(b.x, b.y, b.w, b.h, (b.data[0] << 8) | b.data[1])
            else:
                self.panel.blit(b.x, b.y, b.w, b.h, b.data)
        return dict(bytes_sent=self.bus.bytes_written - before, rects=len(enc.bands),
                    encode_ms=enc.encode_ms, retransmits=0, full=enc.full, status="unchecked")

    def set_rotation(self, rotation: int) -> None:
        """MADCTL rotation 0..3; the panel memory is not rotated, so the next frame is sent in full."""
        self.panel.set_rotation(rotation)
        self._new_encoder()
        self.encoder.invalidate()

    def set_backlight(self, level: int) -> None:
        self.bus.set_backlight(level)

    def sleep(self, asleep: bool = True) -> None:
        if asleep:
            self.panel.sleep()
        else:
            self.panel.wake()

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._lines.release()
            self._spi.close()
