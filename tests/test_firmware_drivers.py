"""Byte streams the panel and touch drivers emit, checked against the datasheet rules.

Init order and waits (SLPOUT 120 ms after reset, 5 ms after SLPOUT), COLMOD 16 bit, inversion
per module, MADCTL per rotation checked with an independent model of the MADCTL address mapping
(MV exchanges row/column counters, then MX/MY mirror; ST7789VW 8.12) and of where each module's
glass sits in frame memory, CASET/RASET offsets against the modules' published figures.
"""
from __future__ import annotations

import pytest

from firmware_fakes import Board, Firmware

MY, MX, MV, BGR = 0x80, 0x40, 0x20, 0x08

# How each module wires its glass to frame memory (independent facts, from the module
# datasheets): glass (col0, row0, width, height) in memory, memory size, glass axes mirrored.
MODULES = {
    "st7789_240x240": ((0, 0, 240, 240), (240, 320), (False, False)),
    "st7789_240x320": ((0, 0, 240, 320), (240, 320), (False, False)),
    "st7789_135x240": ((52, 40, 135, 240), (240, 320), (False, False)),
    "st7789_240x280": ((0, 20, 240, 280), (240, 320), (False, False)),
    "st7789_170x320": ((35, 0, 170, 320), (240, 320), (False, False)),
    "ili9341_320x240": ((0, 0, 240, 320), (240, 320), (True, False)),
    "ili9341_240x320": ((0, 0, 240, 320), (240, 320), (True, False)),
    "st7735_128x160_green": ((2, 1, 128, 160), (132, 162), (True, True)),
    "st7735_128x160_red": ((0, 0, 128, 160), (128, 160), (True, True)),   # GM: 128x160 memory
    "st7735_128x160_black": ((0, 0, 128, 160), (128, 160), (True, True)),
    "st7735_80x160": ((26, 1, 80, 160), (132, 162), (True, True)),
}


def glass_of(madctl, x, y, xo, yo, module):
    """Logical pixel -> glass pixel (native orientation) through MADCTL and the module wiring."""
    (c0, r0, gw, gh), (mw, mh), (fx, fy) = module
    col, row = x + xo, y + yo
    if madctl & MV:
        col, row = row, col
    if madctl & MX:
        col = mw - 1 - col
    if madctl & MY:
        row = mh - 1 - row
    gx, gy = col - c0, row - r0
    if fx:
        gx = gw - 1 - gx
    if fy:
        gy = gh - 1 - gy
    return gx, gy


@pytest.fixture
def fw():
    return Firmware(Board(panel_cs=9, panel_dc=8))


def quarter_turns(madctl, xo, yo, module):
    """How many quarter turns clockwise the image appears on the glass (None if mirrored)."""
    o = glass_of(madctl, 0, 0, xo, yo, module)
    x1 = glass_of(madctl, 1, 0, xo, yo, module)
    y1 = glass_of(madctl, 0, 1, xo, yo, module)
    axes = ((x1[0] - o[0], x1[1] - o[1]), (y1[0] - o[0], y1[1] - o[1]))
    return {((1, 0), (0, 1)): 0, ((0, 1), (-1, 0)): 1, ((-1, 0), (0, -1)): 2, ((0, -1), (1, 0)): 3}.get(axes)


@pytest.mark.parametrize("name", sorted(MODULES))
def test_rotation_tables_cover_the_glass_turning_clockwise(fw, name):
    panels = fw.module("panels")
    v = panels.VARIANTS[name]
    module = MODULES[name]
    gw, gh = module[0][2], module[0][3]
    assert v["glass"] == module[0] and v["memory"] == module[1]
    # rotation 0 is upright on the glass, except the ILI9341 module, whose rotation 0 is the
    # 320x240 landscape: one quarter turn of its portrait glass
    k0 = 1 if name == "ili9341_320x240" else 0
    for r, (madctl, w, h, xo, yo) in enumerate(v["rotations"]):
        corners = [glass_of(madctl, x, y, xo, yo, module) for x, y in ((0, 0), (w - 1, 0), (0, h - 1), (w - 1, h - 1))]
        assert sorted(corners) == sorted([(0, 0), (gw - 1, 0), (0, gh - 1), (gw - 1, gh - 1)]), (name, r)
        assert quarter_turns(madctl, xo, yo, module) == (k0 + r) % 4, (name, r)


def test_offsets_match_hardware_md(fw):
    rot = fw.module("panels").VARIANTS
    assert [t[3:] for t in rot["st7789_135x240"]["rotations"]] == [(52, 40), (40, 53), (53, 40), (40, 52)]
    assert [t[3:] for t in rot["st7789_240x240"]["rotations"]] == [(0, 0), (0, 0), (0, 80), (80, 0)]
    assert [t[0] for t in rot["st7789_240x240"]["rotations"]] == [0x00, 0x60, 0xC0, 0xA0]
    assert rot["st7789_240x280"]["rotations"][0][3:] == (0, 20)
    assert rot["st7789_170x320"]["rotations"][0][3:] == (35, 0)


def make_panel(fw, driver, w, h, rotation=0, variant=None, rst=12):
    bus = fw.module("bus").PanelBus(fw.module("bus").spi_from_config(
        {"id": 1, "baudrate": 62_500_000, "sck": 10, "mosi": 11}), 9, 8, rst, 13)
    mod = fw.module(driver)
    cls = getattr(mod, driver.upper())
    return cls(bus, w, h, rotation, variant)


@pytest.mark.parametrize("driver,w,h,colmod,inv,madctl0", [
    ("st7789", 240, 240, 0x55, 0x21, 0x00),
    ("ili9341", 320, 240, 0x55, 0x20, MV | BGR),
    ("st7735", 128, 160, 0x05, 0x20, MX | MY | BGR),
])
def test_init_sequence_order_and_waits(fw, driver, w, h, colmod, inv, madctl0):
    p = make_panel(fw, driver, w, h)
    p.init()
    fake = fw.board
    cmds = fake.commands()
    names = [c for c, _, _ in cmds]
    # reset pin pulsed low then high before the first command
    rst = [(lvl, ms) for pin, lvl, ms in fake.pin_log if pin == 12]
    assert rst[-2][0] == 0 and rst[-1][0] == 1
    t_reset = rst[-1][1]
    s = names.index(0x11)                                      # SLPOUT (ILI9341: after its power registers)
    assert cmds[0][2] - t_reset >= 5                           # 5 ms after reset before any command
    assert cmds[s][2] - t_reset >= 120                         # 120 ms after reset before SLPOUT
    assert cmds[s + 1][2] - cmds[s][2] >= 5                    # 5 ms after SLPOUT
    assert (0x3A, bytes([colmod])) in [(c, d) for c, d, _ in cmds]
    assert inv in names and (0x21 if inv == 0x20 else 0x20) not in names
    madctl = [d for c, d, _ in cmds if c == 0x36]
    assert madctl == [bytes([madctl0])]
    # cleared to black, then display on last
    i = names.index(0x2C)
    assert cmds[i][1] == bytes(p.width * p.height * 2)
    assert names[-1] == 0x29 and names.index(0x29) > i


def test_window_offsets_and_pixels_in_each_rotation(fw):
    p = make_panel(fw, "st7789", 135, 240)
    p.init()
    fake = fw.board
    fake.commands()
    want = {0: (52, 40), 1: (40, 53), 2: (53, 40), 3: (40, 52)}
    for r in range(4):
        p.set_rotation(r)
        p.blit(3, 4, 2, 1, b"\xab\xcd\x12\x34")
        cmds = fake.commands()
        xo, yo = want[r]
        assert cmds[1:] == [
            (0x2A, bytes([0, 3 + xo, 0, 4 + xo]), cmds[1][2]),
            (0x2B, bytes([0, 4 + yo, 0, 4 + yo]), cmds[2][2]),
            (0x2C, b"\xab\xcd\x12\x34", cmds[3][2])]
        assert cmds[0][0] == 0x36 and cmds[0][1] == bytes([[0x00, 0x60, 0xC0, 0xA0][r]])
        assert (p.width, p.height) == ((135, 240) if r % 2 == 0 else (240, 135))


def test_fill_streams_the_colour_big_endian(fw):
    p = make_panel(fw, "st7789", 240, 240)
    p.init()
    fake = fw.board
    fake.commands()
    p.fill(1, 2, 30, 20, 0xF81F)
    cmds = fake.commands()
    assert [c for c, _, _ in cmds] == [0x2A, 0x2B, 0x2C]
    assert cmds[0][1] == bytes([0, 1, 0, 30]) and cmds[1][1] == bytes([0, 2, 0, 21])
    assert cmds[2][1] == b"\xf8\x1f" * 600
    p.fill(0, 0, 0, 5, 0x1234)  # empty: nothing sent
    assert fake.commands() == []


def test_sleep_wake_and_backlight(fw):
    p = make_panel(fw, "st7789", 240, 240)
    p.init()
    fake = fw.board
    fake.commands()
    p.backlight(200)
    assert fake.levels[13] == 1  # no PWM in the fakes: on/off pin
    p.sleep()
    cmds = fake.commands()
    assert [c for c, _, _ in cmds] == [0x28, 0x10] and fake.levels[13] == 0
    t0 = fake.clock.ms
    p.wake(200)
    cmds = fake.commands()
    assert [c for c, _, _ in cmds] == [0x11, 0x29]
    assert cmds[1][2] - cmds[0][2] >= 5 and fake.levels[13] == 1 and fake.clock.ms - t0 >= 5


def test_swreset_without_reset_pin(fw):
    p = make_panel(fw, "st7789", 240, 240, rst=None)
    p.init()
    cmds = fw.board.commands()
    assert cmds[0][0] == 0x01 and cmds[1][0] == 0x11 and cmds[1][2] - cmds[0][2] >= 120


def test_unknown_variant_is_a_clear_error(fw):
    with pytest.raises(ValueError, match="no st7789 panel variant of 100x100"):
        make_panel(fw, "st7789", 100, 100)
    with pytest.raises(ValueError, match="rotation must be 0..3"):
        make_panel(fw, "st7789", 240, 240).set_rotation(4)


def test_xpt2046_shares_the_bus_and_restores_the_panel_clock(fw):
    fake = fw.board
    xpt = fw.module("xpt2046")
    spi = fw.module("bus").spi_from_config({"id": 0, "baudrate": 40_000_000, "sck": 18, "mosi": 19, "miso": 16})
    seen = []

    def reply(tx):
        seen.append((tx[0], fake.levels.get(14), fake.levels.get(9, 1)))
        v = {0xB0: 700, 0xC0: 3000, 0xD0: 1234, 0x90: 2345}[tx[0]] << 3
        return bytes((0, v >> 8, v & 0xFF))

    fake.spi_reply = reply
    t = xpt.XPT2046(spi, 14, None, 40_000_000)
    assert t.read() == (1234, 2345, 700 + 4095 - 3000)
    assert all(cs_touch == 0 and cs_panel == 1 for _, cs_touch, cs_panel in seen)
    assert [c for c, _, _ in seen] == [0xB0, 0xC0] + [0xD0] * 4 + [0x90] * 4 + [0xB0, 0xC0]
    assert fake.spi_inits[-2:] == [{"baudrate": 2_000_000}, {"baudrate": 40_000_000}]
    assert fake.levels[14] == 1
    fake.inputs[15] = 1  # PENIRQ high: no SPI traffic at all
    t2 = xpt.XPT2046(spi, 14, 15, 40_000_000)
    seen.clear()
    assert t2.read() is None and seen == []
