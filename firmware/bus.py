"""PanelBus over machine.SPI and Pins: the D/C-framed command/data stream a panel driver talks through.

The driver (firmware/panel.py) never touches SPI or pins itself, so the same driver runs over
this bus on a microcontroller, over spidev on a Raspberry Pi and over hostsim's stand-ins.
"""
import machine
import time

from panels import CASET, RAMWR, RASET, RESET_PULSE_MS, RESET_WAIT_MS, SWRESET

_SPI_CACHE = {}


def spi_from_config(cfg):
    """One machine.SPI per bus id, shared by every device on it (panel and XPT2046 touch)."""
    key = cfg["id"]
    spi = _SPI_CACHE.get(key)
    if spi is None:
        kw = {"baudrate": cfg.get("baudrate", 10_000_000), "polarity": 0, "phase": 0,
              "sck": machine.Pin(cfg["sck"]), "mosi": machine.Pin(cfg["mosi"])}
        if cfg.get("miso") is not None:
            kw["miso"] = machine.Pin(cfg["miso"])
        spi = machine.SPI(cfg["id"], **kw)
        _SPI_CACHE[key] = spi
    return spi


def out_pin(num, value):
    """An output Pin set to value, or None when the board has no such pin."""
    if num is None:
        return None
    return machine.Pin(num, machine.Pin.OUT, value=value)


class Backlight:
    """Backlight on a PWM pin (0..255), or plain on/off where machine.PWM is missing."""

    def __init__(self, num):
        self.pin = out_pin(num, 0)
        self.pwm = None
        pwm_cls = getattr(machine, "PWM", None)
        if self.pin is not None and pwm_cls is not None:
            try:
                self.pwm = pwm_cls(self.pin)
                self.pwm.freq(1000)
                self.pwm.duty_u16(0)
            except (ValueError, OSError, TypeError):
                self.pwm = None
        self.level = 0

    def set(self, level):
        level = 0 if level < 0 else (255 if level > 255 else level)
        self.level = level
        if self.pwm is not None:
            self.pwm.duty_u16(level * 257)
        elif self.pin is not None:
            self.pin.value(1 if level else 0)


class PanelBus:
    """Command/data writes with CS and D/C lines (4-wire serial interface, ST7789VW 8.4.2)."""

    def __init__(self, spi, cs, dc, rst=None, bl=None):
        self.spi = spi
        self.cs = out_pin(cs, 1)
        self.dc = out_pin(dc, 1)
        self.rst = out_pin(rst, 1)
        self.backlight = Backlight(bl)
        self._cmd = bytearray(1)

    @classmethod
    def from_config(cls, panel_cfg):
        """Build the bus from a board's "panel" entry (firmware/boards/*.py)."""
        spi = spi_from_config(panel_cfg["spi"])
        return cls(spi, panel_cfg["cs"], panel_cfg["dc"], panel_cfg.get("rst"), panel_cfg.get("bl"))

    def _select(self):
        if self.cs is not None:
            self.cs.value(0)

    def _release(self):
        if self.cs is not None:
            self.cs.value(1)

    def _send(self, cmd, data):
        """D/C low for the command byte, D/C high for its parameters (CS already low)."""
        self.dc.value(0)
        self._cmd[0] = cmd
        self.spi.write(self._cmd)
        if data:
            self.dc.value(1)
            self.spi.write(data)

    def command(self, cmd, data=None):
        """CS low, the command and its parameters, CS high."""
        self._select()
        self._send(cmd, data)
        self._release()

    def window(self, caset, raset):
        """CASET with ``caset``, RASET with ``raset`` (either None: that register keeps its value),
        then RAMWR, in one CS-low transfer: the 4-line interface takes any number of commands
        while CS stays low, D/C marking each byte (ST7789VW 8.4.2). Pixels follow with write_data."""
        self._select()
        if caset is not None:
            self._send(CASET, caset)
        if raset is not None:
            self._send(RASET, raset)
        self._send(RAMWR, None)
        self._release()

    def write_data(self, buf):
        """D/C high and stream buf (pixel bytes continuing the last RAMWR)."""
        self._select()
        self.dc.value(1)
        self.spi.write(buf)
        self._release()

    def hard_reset(self):
        """RST pulse and the datasheet waits; SWRESET instead where the board has no RST pin."""
        if self.rst is not None:
            self.rst.value(0)
            time.sleep_ms(RESET_PULSE_MS)
            self.rst.value(1)
        else:
            self.command(SWRESET)
        # + 1: MicroPython's sleep_ms counts whole ticks_ms, so it may return up to 1 ms early (seen
        # on the emulated Pico: SLPOUT 0.2 ms inside the datasheet's 120 ms after reset)
        time.sleep_ms(RESET_WAIT_MS + 1)

    def sleep_ms(self, ms):
        time.sleep_ms(ms)

    def set_backlight(self, level):
        self.backlight.set(level)
