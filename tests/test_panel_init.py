"""The panels' init sequences as the chips receive them, from the Pi's SPI driver and from the firmware,
against register values written out here from the datasheets and the vendor reference code
(ST7789VW / ILI9341 / ST7735S datasheets; luma.lcd, Adafruit and Pimoroni drivers), not read from
firmware/panels.py."""
import numpy as np
import pytest

from tinygl.display.spi import SpiDisplay
from tinygl.hostsim import gpiod as sim_gpiod
from tinygl.hostsim import spidev as sim_spidev
from tinygl.hostsim import panels as sim_panels
from tinygl.hostsim.board import SimBoard
from tinygl.hostsim.pi import SimPi

# command -> parameter bytes, as the references give them
ST7789 = {
    0xB2: [0x0C, 0x0C, 0x00, 0x33, 0x33],                # PORCTRL (reset default)
    0xD0: [0xA4, 0xA1],                                  # PWCTRL1
    0xE0: [0xD0, 0x04, 0x0D, 0x11, 0x13, 0x2B, 0x3F, 0x54, 0x4C, 0x18, 0x0D, 0x0B, 0x1F, 0x23],
    0xE1: [0xD0, 0x04, 0x0C, 0x11, 0x13, 0x2C, 0x3F, 0x44, 0x51, 0x2F, 0x1F, 0x1F, 0x20, 0x23],
}
ILI9341 = {
    0xEF: [0x03, 0x80, 0x02],
    0xCF: [0x00, 0xC1, 0x30],                            # power control B
    0xED: [0x64, 0x03, 0x12, 0x81],                      # power on sequence control
    0xE8: [0x85, 0x00, 0x78],                            # driver timing control A
    0xCB: [0x39, 0x2C, 0x00, 0x34, 0x02],                # power control A
    0xF7: [0x20],                                        # pump ratio control
    0xEA: [0x00, 0x00],                                  # driver timing control B
    0xC0: [0x23], 0xC1: [0x10], 0xC5: [0x3E, 0x28], 0xC7: [0x86],
    0xF2: [0x00],                                        # 3-gamma off
    0x26: [0x01],                                        # gamma curve 1
    0xE0: [0x0F, 0x31, 0x2B, 0x0C, 0x0E, 0x08, 0x4E, 0xF1, 0x37, 0x07, 0x10, 0x03, 0x0E, 0x09, 0x00],
    0xE1: [0x00, 0x0E, 0x14, 0x03, 0x11, 0x07, 0x31, 0xC1, 0x48, 0x08, 0x0F, 0x0C, 0x31, 0x36, 0x0F],
}
ILI9341_POWER = (0xEF, 0xCF, 0xED, 0xE8, 0xCB, 0xF7, 0xEA, 0xC0, 0xC1, 0xC5, 0xC7)
ST7735 = {
    0xB1: [0x01, 0x2C, 0x2D], 0xB4: [0x07],
    0xC0: [0xA2, 0x02, 0x84], 0xC1: [0xC5], 0xC2: [0x0A, 0x00],
    0xC3: [0x8A, 0x2A],                                  # PWCTR4
    0xC4: [0x8A, 0xEE],                                  # PWCTR5
    0xC5: [0x0E],
    0xE0: [0x02, 0x1C, 0x07, 0x12, 0x37, 0x32, 0x29, 0x2D, 0x29, 0x25, 0x2B, 0x39, 0x00, 0x01, 0x03, 0x10],
    0xE1: [0x03, 0x1D, 0x07, 0x06, 0x2E, 0x2C, 0x29, 0x2D, 0x2E, 0x2E, 0x37, 0x3F, 0x00, 0x00, 0x02, 0x10],
}
CASES = [("st7789_240x240", "st7789", (240, 240), ST7789), ("ili9341_320x240", "ili9341", (320, 240), ILI9341),
         ("st7735_128x160_green", "st7735", (128, 160), ST7735)]


@pytest.fixture
def command_log(monkeypatch):
    """Every command byte each simulated chip accepts, in order: (panel, command)."""
    log = []
    original = sim_panels.Panel._command

    def recording(self, cmd):
        log.append((self, cmd))
        return original(self, cmd)
    monkeypatch.setattr(sim_panels.Panel, "_command", recording)
    return log


def check_chip(panel, expected, order):
    for cmd, params in expected.items():
        assert panel.registers.get(cmd) == bytes(params), f"{panel.variant} register {cmd:#04x}"
    assert panel.log.ignored == [] and not panel.log.unknown
    assert panel.colmod & 0x07 == 0x05                   # COLMOD 16 bit/pixel (modelled, not just stored)
    assert {0xE0, 0xE1} <= panel.log.unmodelled          # gamma: stored, and named as not modelled
    assert not panel.sleeping and panel.display_on
    if panel.chip.name == "ili9341":             # power registers are programmed before SLPOUT
        slpout = order.index(0x11)
        assert all(order.index(c) < slpout for c in ILI9341_POWER)


@pytest.mark.parametrize("variant,panel,size,expected", CASES, ids=[c[1] for c in CASES])
def test_the_pi_spi_driver_sends_the_reference_sequences(variant, panel, size, expected, command_log):
    with SimPi(variant, dc=24, rst=25) as pi:
        d = SpiDisplay(dc=24, rst=25, panel=panel, width=size[0], height=size[1], variant=variant,
                       spidev=sim_spidev, gpiod=sim_gpiod)
        check_chip(pi.panel, expected, [c for p, c in command_log if p is pi.panel])
        fb = np.full((d.height, d.width), 0x1234, np.uint16)
        d.show(fb)
        assert np.array_equal(pi.panel.visible(), fb)
        d.close()


@pytest.mark.parametrize("board,expected", [("pico-st7789", ST7789), ("pico-ili9341", ILI9341)])
def test_the_firmware_sends_the_same_sequences(board, expected, command_log):
    with SimBoard(board) as b:
        b.run_for(1)
        check_chip(b.panel, expected, [c for p, c in command_log if p is b.panel])
