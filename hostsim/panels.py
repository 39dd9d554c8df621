"""Panel controllers (ST7789, ILI9341, ST7735) modelled at their SPI bus, and the glass they drive.

The chip interprets the MIPI DCS byte stream with the D/C line as the datasheets define it:
frame memory (GRAM) of the chip's real size, CASET/RASET windows (inclusive, wrapping to the
window start), RAMWR/RAMWRC, MADCTL (MY/MX/MV map the address counters to GRAM; BGR swaps
red/blue on the way to the glass; ML/MH only change the refresh scan direction, so they do not
change what a still image looks like), COLMOD (12/16/18 bit), INVON/INVOFF, SLPIN/SLPOUT,
DISPON/DISPOFF, SWRESET and the RST pin.

Datasheet waits (ST7789V datasheet 9.1.2 SWRESET, 9.1.12 SLPOUT, 9.1.11 SLPIN; ILI9341 8.2.2,
8.2.12, 8.2.13; ST7735S 10.1.2, 10.1.11, 10.1.12; reset timing in each datasheet's "Reset Timing"
table: RST low >= 10 us resets, pulses < 5 us are filtered): a command inside a wait window is a
timing violation. By default it is executed anyway, listed in ``log.violations`` and warned about
(PanelWarning, once per panel), since the drivers products ship with (luma.lcd, Pimoroni's, Adafruit's)
send some commands early and real chips take them; ``strict=True`` ignores it instead and lists it in
``log.ignored`` (the project's own tests run strict: its drivers must honour every wait).
A command the chip's datasheet does not list is flagged in ``log.unknown`` (warned once) and its
data dropped; a listed command the model does not act on (gamma, power, frame rate...) is stored
in ``registers`` and named in ``log.unmodelled``.

The glass is a window of GRAM (``Glass``): a module wires a smaller glass to part of the frame
memory, sometimes mirrored, with a BGR colour filter, or as IPS needing INVON; drivers carry the
matching offsets and MADCTL values as data, and this model shows what a mismatch would look like.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
from PIL import Image

from tinygl.hostsim.bus import Net
from tinygl.hostsim.clock import SimClock
from tinygl.color import to_image

# MIPI DCS / datasheet command codes.
NOP, SWRESET, RDDID, RDDPM, RDDMADCTL, RDDCOLMOD = 0x00, 0x01, 0x04, 0x0A, 0x0B, 0x0C
SLPIN, SLPOUT, PTLON, NORON = 0x10, 0x11, 0x12, 0x13
INVOFF, INVON, DISPOFF, DISPON = 0x20, 0x21, 0x28, 0x29
CASET, RASET, RAMWR, RAMRD = 0x2A, 0x2B, 0x2C, 0x2E
TEOFF, TEON, MADCTL, VSCSAD, IDMOFF, IDMON, COLMOD, RAMWRC = 0x34, 0x35, 0x36, 0x37, 0x38, 0x39, 0x3A, 0x3C

MY, MX, MV, ML, BGR, MH = 0x80, 0x40, 0x20, 0x10, 0x08, 0x04

# Datasheet waits (ST7789V 9.1.2/9.1.11/9.1.12; ILI9341 and ST7735S use the same figures).
WAIT_AFTER_RESET_US = 5_000        # no command for 5 ms after SWRESET or the RST rising edge
WAIT_RESET_TO_SLPOUT_US = 120_000  # reset leaves the chip asleep: SLPOUT only after 120 ms
WAIT_AFTER_SLEEP_CMD_US = 5_000    # no command for 5 ms after SLPIN or SLPOUT
WAIT_SLEEP_TOGGLE_US = 120_000     # SLPIN <-> SLPOUT need 120 ms between them
RESET_PULSE_MIN_US = 5             # shorter RST pulses are filtered as glitches

_PARAM_COUNT = {CASET: 4, RASET: 4, MADCTL: 1, COLMOD: 1, TEON: 1, VSCSAD: 2}
_READS = {RDDID, RDDPM, RDDMADCTL, RDDCOLMOD}
# Commands whose effect the model implements (the rest of a chip's command list is stored only).
_MODELLED = {NOP, SWRESET, SLPIN, SLPOUT, NORON, INVOFF, INVON, DISPOFF, DISPON, CASET, RASET, RAMWR,
             TEOFF, TEON, MADCTL, COLMOD, RAMWRC, VSCSAD} | _READS

# The MIPI DCS commands all three datasheets list (system function command tables).
_DCS = {0x00, 0x01, 0x04, 0x09, 0x0A, 0x0B, 0x0C, 0x0D, 0x0E, 0x0F, 0x10, 0x11, 0x12, 0x13, 0x20, 0x21,
        0x26, 0x28, 0x29, 0x2A, 0x2B, 0x2C, 0x2E, 0x30, 0x34, 0x35, 0x36, 0x37, 0x38, 0x39, 0x3A, 0x3C,
        0xDA, 0xDB, 0xDC}
# Each chip's command list: ST7789VW sections 9.1-9.2, ILI9341 8.2-8.4 (plus 0xEF, a register of the
# vendor's power-on reference code that section 8 does not list), ST7735S 10.1-10.2.
COMMANDS = {
    "st7789": _DCS | {0x33, 0x3E, 0x44, 0x45, 0x51, 0x52, 0x53, 0x54, 0x55, 0x56, 0x5E, 0x5F, 0x68,
                      0xB0, 0xB1, 0xB2, 0xB3, 0xB5, 0xB7, 0xB8, 0xBA, 0xBB, 0xC0, 0xC2, 0xC3, 0xC4, 0xC5,
                      0xC6, 0xC7, 0xC8, 0xCA, 0xCC, 0xD0, 0xD2, 0xD4, 0xDF, 0xE0, 0xE1, 0xE2, 0xE3, 0xE4,
                      0xE7, 0xE8, 0xE9, 0xEC, 0xFA, 0xFC},
    "ili9341": _DCS | {0x2D, 0x33, 0x3E, 0x44, 0x45, 0x51, 0x52, 0x53, 0x54, 0x55, 0x56, 0x5E, 0x5F,
                       0xB0, 0xB1, 0xB2, 0xB3, 0xB4, 0xB5, 0xB6, 0xB7, 0xB8, 0xC0, 0xC1, 0xC5, 0xC7, 0xD0,
                       0xD2, 0xD3, 0xE0, 0xE1, 0xE2, 0xE3, 0xF6, 0xCB, 0xCF, 0xE8, 0xEA, 0xED, 0xF2, 0xF7,
                       0xEF},
    "st7735": _DCS | {0x2D, 0xB1, 0xB2, 0xB3, 0xB4, 0xB6, 0xC0, 0xC1, 0xC2, 0xC3, 0xC4, 0xC5, 0xC7, 0xD1,
                      0xD2, 0xD9, 0xDE, 0xDF, 0xE0, 0xE1, 0xFC},
}
STRICT_DEFAULT = False  # Panel(strict=None) follows this; the project's tests set it True (tests/conftest.py)


class PanelWarning(UserWarning):
    """A simulated chip saw something a real one may not take: a command inside a datasheet wait, or an unknown command."""


@dataclass(frozen=True)
class Glass:
    """Where a module's glass sits in GRAM: glass pixel (gx, gy) shows GRAM column
    ``col0 + gx`` (``col0 + width-1-gx`` if mirror_x) and row ``row0 + gy`` (likewise mirror_y)."""

    width: int
    height: int
    col0: int = 0
    row0: int = 0
    mirror_x: bool = False
    mirror_y: bool = False
    bgr: bool = False      # BGR colour filter: MADCTL BGR=1 shows true colours
    ips: bool = False      # IPS: INVON shows true colours


@dataclass(frozen=True)
class ChipSpec:
    """A controller's fixed facts: GRAM size, practical SPI limit, RDDID bytes."""

    name: str
    gram_width: int
    gram_height: int
    max_hz: int
    ids: tuple[int, int, int]


ST7789 = ChipSpec("st7789", 240, 320, 80_000_000, (0x85, 0x85, 0x52))    # datasheet 62.5 MHz, runs at 80
ILI9341 = ChipSpec("ili9341", 240, 320, 40_000_000, (0x00, 0x93, 0x41))  # datasheet 10 MHz, runs at 24-40
ST7735 = ChipSpec("st7735", 132, 162, 30_000_000, (0x7C, 0x89, 0xF0))    # datasheet ~15 MHz
ST7735_128 = ChipSpec("st7735", 128, 160, 30_000_000, (0x7C, 0x89, 0xF0))  # GM pins strapped for 128x160

# Module variants: controller + glass. Offsets follow the module makers' and the common drivers' tables.
VARIANTS: dict[str, tuple[ChipSpec, Glass]] = {
    "st7789_240x240": (ST7789, Glass(240, 240, ips=True)),
    "st7789_240x320": (ST7789, Glass(240, 320, ips=True)),
    "st7789_135x240": (ST7789, Glass(135, 240, col0=52, row0=40, ips=True)),
    "st7789_240x280": (ST7789, Glass(240, 280, row0=20, ips=True)),
    "st7789_170x320": (ST7789, Glass(170, 320, col0=35, ips=True)),
    "ili9341_320x240": (ILI9341, Glass(240, 320, mirror_x=True, bgr=True)),
    "ili9341_240x320": (ILI9341, Glass(240, 320, mirror_x=True, bgr=True)),    # the same module
    "st7735_128x160_red": (ST7735_128, Glass(128, 160, mirror_x=True, mirror_y=True, bgr=True)),
    "st7735_128x160_black": (ST7735_128, Glass(128, 160, mirror_x=True, mirror_y=True)),
    "st7735_128x160_green": (ST7735, Glass(128, 160, col0=2, row0=1, mirror_x=True, mirror_y=True, bgr=True)),
    "st7735_80x160": (ST7735, Glass(80, 160, col0=26, row0=1, mirror_x=True, mirror_y=True, bgr=True, ips=True)),
}

# (ex, ey): glass directions of logical +x and +y -> quarter turns (np.rot90) that make it upright.
_UPRIGHT = {((1, 0), (0, 1)): 0, ((0, 1), (-1, 0)): 1, ((-1, 0), (0, -1)): 2, ((0, -1), (1, 0)): 3}


# Module a board gets when its panel entry names only the driver and its rotation-0 size.
DEFAULTS = {("st7789", 240, 240): "st7789_240x240", ("st7789", 240, 320): "st7789_240x320",
            ("st7789", 135, 240): "st7789_135x240", ("st7789", 240, 280): "st7789_240x280",
            ("st7789", 170, 320): "st7789_170x320", ("ili9341", 320, 240): "ili9341_320x240",
            ("ili9341", 240, 320): "ili9341_240x320", ("st7735", 128, 160): "st7735_128x160_green",
            ("st7735", 80, 160): "st7735_80x160"}


def variant_for(driver: str, width: int, height: int, variant: str | None = None) -> str:
    """The simulated module for a board's panel entry (explicit variant name, or by size)."""
    name = variant or DEFAULTS.get((driver, width, height))
    if name not in VARIANTS or VARIANTS[name][0].name != driver:
        raise ValueError(f"no simulated {driver} module {variant or f'{width}x{height}'}; known: {sorted(VARIANTS)}")
    return name


def rgb666_to_565(px: np.ndarray) -> np.ndarray:
    r, g, b = (px >> 12) & 0x3F, (px >> 6) & 0x3F, px & 0x3F
    return ((r >> 1) << 11 | g << 5 | (b >> 1)).astype(np.uint16)


def rotate_screen(glass: np.ndarray, k: int) -> np.ndarray:
    """The glass as seen after turning the module so that rotation ``k`` is upright (np.rot90 k)."""
    return np.ascontiguousarray(np.rot90(glass, k % 4))


def screen_to_glass(sx: float, sy: float, k: int, glass_w: int, glass_h: int) -> tuple[float, float]:
    """Screen point (in the upright view of rotation ``k``) -> native glass point."""
    k %= 4
    if k == 0:
        return sx, sy
    if k == 1:
        return glass_w - 1 - sy, sx
    if k == 2:
        return glass_w - 1 - sx, glass_h - 1 - sy
    return sy, glass_h - 1 - sx


@dataclass
class PanelLog:
    """What the chip noticed: timing violations (time_us, command, rule), executed (``violations``)
    or, strict, dropped (``ignored``); commands it does not know (time_us, command); commands it
    stores without modelling them; other remarks."""

    ignored: list[tuple[int, int, str]] = field(default_factory=list)
    violations: list[tuple[int, int, str]] = field(default_factory=list)
    unknown: list[tuple[int, int]] = field(default_factory=list)
    unmodelled: set[int] = field(default_factory=set)
    notes: list[tuple[int, str]] = field(default_factory=list)


class Panel:
    """One panel controller on an SPI bus with its D/C and RST nets, driving a ``Glass``."""

    def __init__(self, variant: str, clock: SimClock, dc: Net, rst: Net | None = None, *, seed: int = 0,
                 strict: bool | None = None) -> None:
        if variant not in VARIANTS:
            raise ValueError(f"unknown panel variant {variant!r}; known: {sorted(VARIANTS)}")
        self.variant = variant
        self.strict = STRICT_DEFAULT if strict is None else strict
        self._warned: set[str] = set()
        self.chip, self.glass = VARIANTS[variant]
        self.max_hz = self.chip.max_hz
        self.sck_hz = 0
        self.clock = clock
        self.dc = dc
        self.log = PanelLog()
        # Power-on GRAM content is undefined: deterministic noise, so an uncleared panel is visible.
        rng = np.random.default_rng(seed)
        self.gram = rng.integers(0, 1 << 18, size=(self.chip.gram_height, self.chip.gram_width), dtype=np.uint32)
        self.commands_seen = 0
        self._rst_low_since: int | None = None
        self._reset_state(self.clock.now_us)
        self.rst = rst
        if rst is not None:
            rst.watch(self._on_rst)
            if rst.level() == 0:
                self._rst_low_since = self.clock.now_us

    # -- reset ---------------------------------------------------------------------------
    def _reset_state(self, t: int) -> None:
        self.sleeping = True
        self.display_on = False
        self.inverted = False
        self.madctl = 0
        self.colmod = 0x66
        self.te = None
        self.registers: dict[int, bytes] = {}
        self.col_start, self.col_end = 0, self.chip.gram_width - 1
        self.row_start, self.row_end = 0, self.chip.gram_height - 1
        self._cmd: int | None = None
        self._params = bytearray()
        self._pend = b""
        self._window = (0, 0, 1, 1)
        self._ptr = 0
        self._read_out = b""
        self._busy_until = t + WAIT_AFTER_RESET_US
        self._slpout_ok_at = t + WAIT_RESET_TO_SLPOUT_US
        self._slpin_ok_at = t

    def _on_rst(self, level: int) -> None:
        t = self.clock.now_us
        if level == 0:
            self._rst_low_since = t
            self._cmd = None
            return
        low_since, self._rst_low_since = self._rst_low_since, None
        if low_since is None:
            return
        if t - low_since < RESET_PULSE_MIN_US:
            self.log.notes.append((t, f"RST pulse of {t - low_since} us filtered"))
            return
        self._reset_state(t)
        self.log.notes.append((t, "hardware reset"))

    # -- bus interface ----------------------------------------------------------------------
    def select(self) -> None:
        pass

    def deselect(self) -> None:
        # A byte cut short by CS is lost; whole bytes keep the command context (datasheet 8.4).
        pass

    def transfer(self, mosi: bytes) -> bytes:
        """Bytes clocked in while CS is low; D/C is sampled from its net for the whole transfer."""
        if self._rst_low_since is not None:
            return b"\xff" * len(mosi)
        if self.dc.level() == 0:
            for b in mosi:
                self._command(b)
            return b"\xff" * len(mosi)
        out = self._read(len(mosi)) if self._read_out else b"\xff" * len(mosi)
        self._data(mosi)
        return out

    # -- commands ---------------------------------------------------------------------------
    def _warn_once(self, kind: str, message: str) -> None:
        if kind not in self._warned:
            self._warned.add(kind)
            warnings.warn(PanelWarning(f"{self.variant}: {message}"), stacklevel=4)

    def _violation(self, cmd: int, rule: str) -> bool:
        """A timing rule broken: True if the command is dropped (strict), False if it runs anyway."""
        t = self.clock.now_us
        if self.strict:
            self.log.ignored.append((t, cmd, rule))
            self._cmd = None
            return True
        self.log.violations.append((t, cmd, rule))
        self._warn_once("timing", f"command {cmd:#04x} at {t} us breaks a datasheet wait ({rule}); executed "
                        "(strict=True would drop it); see Panel.log.violations")
        return False

    def _command(self, cmd: int) -> None:
        t = self.clock.now_us
        self.commands_seen += 1
        self._pend = b""
        self._params = bytearray()
        self._read_out = b""
        if cmd not in COMMANDS[self.chip.name]:
            self.log.unknown.append((t, cmd))
            self._warn_once("unknown", f"command {cmd:#04x} is not in the {self.chip.name} datasheet; its data "
                            "is dropped (Panel.log.unknown)")
            self._cmd = None
            return
        if t < self._busy_until and self._violation(cmd, f"inside the wait window until {self._busy_until} us"):
            return
        if cmd == SLPOUT and t < self._slpout_ok_at and self._violation(
                cmd, f"SLPOUT before {self._slpout_ok_at} us (120 ms rule)"):
            return
        if cmd == SLPIN and t < self._slpin_ok_at and self._violation(
                cmd, f"SLPIN before {self._slpin_ok_at} us (120 ms rule)"):
            return
        if cmd not in _MODELLED:
            self.log.unmodelled.add(cmd)
        self._cmd = cmd
        if cmd == SWRESET:
            self._reset_state(t)
        elif cmd == SLPOUT:
            self.sleeping = False
            self._busy_until = t + WAIT_AFTER_SLEEP_CMD_US
            self._slpin_ok_at = t + WAIT_SLEEP_TOGGLE_US
        elif cmd == SLPIN:
            self.sleeping = True
            self._busy_until = t + WAIT_AFTER_SLEEP_CMD_US
            self._slpout_ok_at = t + WAIT_SLEEP_TOGGLE_US
        elif cmd == INVON:
            self.inverted = True
        elif cmd == INVOFF:
            self.inverted = False
        elif cmd == DISPON:
            self.display_on = True
        elif cmd == DISPOFF:
            self.display_on = False
        elif cmd == TEOFF:
            self.te = None
        elif cmd == RAMWR:
            self._window = (self.col_start, self.row_start, self.col_end - self.col_start + 1,
                            self.row_end - self.row_start + 1)
            self._ptr = 0
        elif cmd == RAMWRC:
            pass                       # continue at the pointer the last RAMWR/RAMWRC left
        elif cmd in _READS:
            self._read_out = self._read_reply(cmd)

    def _data(self, data: bytes) -> None:
        cmd = self._cmd
        if cmd is None:
            self.log.notes.append((self.clock.now_us, f"{len(data)} data bytes without an accepted command"))
            return
        if cmd in (RAMWR, RAMWRC):
            self._write_pixels(data)
            return
        need = _PARAM_COUNT.get(cmd)
        self._params += data
        if need is None:
            self.registers[cmd] = bytes(self._params)
            return
        if len(self._params) >= need:
            self._apply(cmd, bytes(self._params[:need]))
            self._cmd = None

    def _apply(self, cmd: int, p: bytes) -> None:
        if cmd in (CASET, RASET):
            start, end = (p[0] << 8) | p[1], (p[2] << 8) | p[3]
            if start > end:
                self.log.notes.append((self.clock.now_us, f"{cmd:#04x} start {start} > end {end}: ignored"))
                return
            if cmd == CASET:
                self.col_start, self.col_end = start, end
            else:
                self.row_start, self.row_end = start, end
        elif cmd == MADCTL:
            self.madctl = p[0]
        elif cmd == COLMOD:
            self.colmod = p[0]
        elif cmd == TEON:
            self.te = p[0] & 1
        else:
            self.registers[cmd] = p

    def _read_reply(self, cmd: int) -> bytes:
        if cmd == RDDID:
            # 24 bits after one dummy clock (datasheet RDDID): shift the ID right by one bit.
            v = (self.chip.ids[0] << 16 | self.chip.ids[1] << 8 | self.chip.ids[2]) << 7
            return v.to_bytes(4, "big")
        if cmd == RDDPM:
            return bytes([0x80 | (0 if self.sleeping else 0x10) | 0x08 | (0x04 if self.display_on else 0)])
        if cmd == RDDMADCTL:
            return bytes([self.madctl])
        return bytes([self.colmod])

    def _read(self, n: int) -> bytes:
        out, self._read_out = self._read_out[:n], self._read_out[n:]
        return out + b"\xff" * (n - len(out))

    # -- memory write -------------------------------------------------------------------------
    def _decode(self, data: bytes) -> np.ndarray:
        """Interface bytes -> RGB666 pixels per COLMOD (ST7789V 8.8: 12/16/18 bit 4-line SPI formats)."""
        fmt = self.colmod & 0x07
        buf = self._pend + bytes(data)
        group = 3 if fmt in (3, 6) else 2
        n = len(buf) // group
        self._pend = buf[n * group:]
        a = np.frombuffer(buf[:n * group], dtype=np.uint8).astype(np.uint32).reshape(n, group)
        if fmt == 6:
            r, g, b = a[:, 0] >> 2, a[:, 1] >> 2, a[:, 2] >> 2
        elif fmt == 3:
            nib = np.stack([a[:, 0] >> 4, a[:, 0] & 15, a[:, 1] >> 4, a[:, 1] & 15, a[:, 2] >> 4, a[:, 2] & 15], 1)
            nib = nib.reshape(n * 2, 3)
            r, g, b = (nib[:, 0] << 2) | (nib[:, 0] >> 2), (nib[:, 1] << 2) | (nib[:, 1] >> 2), \
                (nib[:, 2] << 2) | (nib[:, 2] >> 2)
        else:
            v = (a[:, 0] << 8) | a[:, 1]
            r5, g6, b5 = v >> 11, (v >> 5) & 63, v & 31
            r, g, b = (r5 << 1) | (r5 >> 4), g6, (b5 << 1) | (b5 >> 4)
        return (r << 12) | (g << 6) | b

    def _write_pixels(self, data: bytes) -> None:
        px = self._decode(data)
        if px.size == 0:
            return
        xs, ys, ww, wh = self._window
        size = ww * wh
        start = self._ptr
        if px.size > size:             # wrapped over itself: only the last `size` pixels survive
            start += px.size - size
            px = px[-size:]
        idx = (start + np.arange(px.size, dtype=np.int64)) % size
        self._ptr = (start + px.size) % size
        c = xs + idx % ww
        r = ys + idx // ww
        pc, pr = self._to_gram(c, r)
        ok = (pc >= 0) & (pc < self.chip.gram_width) & (pr >= 0) & (pr < self.chip.gram_height)
        if not ok.all():
            self.log.notes.append((self.clock.now_us, f"{int((~ok).sum())} pixels outside GRAM dropped"))
        self.gram[pr[ok], pc[ok]] = px[ok]

    def _to_gram(self, c: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Address counters -> GRAM (column, row): MV exchanges, then MX/MY mirror (datasheet MADCTL)."""
        m = self.madctl
        pc, pr = (r, c) if m & MV else (c, r)
        if m & MX:
            pc = self.chip.gram_width - 1 - pc
        if m & MY:
            pr = self.chip.gram_height - 1 - pr
        return pc, pr

    # -- what the glass shows ----------------------------------------------------------------
    def glass_pixels(self) -> np.ndarray:
        """(H, W) RGB565 of the glass in its native orientation, as a person sees it."""
        g = self.glass
        if self.sleeping or not self.display_on:
            return np.zeros((g.height, g.width), dtype=np.uint16)
        cols = g.col0 + (np.arange(g.width)[::-1] if g.mirror_x else np.arange(g.width))
        rows = g.row0 + (np.arange(g.height)[::-1] if g.mirror_y else np.arange(g.height))
        px = self.gram[np.ix_(rows, cols)]
        if bool(self.madctl & BGR) != g.bgr:
            px = ((px & 0x3F) << 12) | (px & 0xFC0) | ((px >> 12) & 0x3F)
        if self.inverted != g.ips:
            px = px ^ 0x3FFFF
        return rgb666_to_565(px)

    def orientation(self) -> int | None:
        """Quarter turns that show the current MADCTL's image upright, or None if it is mirrored."""
        def glass_of(c: int, r: int) -> tuple[int, int]:
            pc, pr = self._to_gram(np.array([c]), np.array([r]))
            gx, gy = int(pc[0]) - self.glass.col0, int(pr[0]) - self.glass.row0
            return (-gx if self.glass.mirror_x else gx), (-gy if self.glass.mirror_y else gy)
        o, x1, y1 = glass_of(0, 0), glass_of(1, 0), glass_of(0, 1)
        ex, ey = (x1[0] - o[0], x1[1] - o[1]), (y1[0] - o[0], y1[1] - o[1])
        return _UPRIGHT.get((ex, ey))

    def visible(self, rotation: int | None = None) -> np.ndarray:
        """What the glass shows, upright for ``rotation`` (default: as the current MADCTL implies)."""
        k = self.orientation() if rotation is None else rotation
        return rotate_screen(self.glass_pixels(), k or 0)

    def image(self, rotation: int | None = None) -> Image.Image:
        """``visible()`` as a Pillow RGB image."""
        return to_image(self.visible(rotation))

    def screen_to_glass(self, sx: float, sy: float, rotation: int | None = None) -> tuple[float, float]:
        """A point of ``visible(rotation)`` -> the native glass point under it."""
        k = self.orientation() if rotation is None else rotation
        return screen_to_glass(sx, sy, k or 0, self.glass.width, self.glass.height)
