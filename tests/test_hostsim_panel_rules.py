"""The panel model's treatment of drivers that break datasheet waits or send unknown commands."""
import time

import pytest

from tinygl.hostsim.panels import PanelWarning
from tinygl.hostsim.pi import SimPi


def send(pi, cmd, data=b""):
    import spidev
    dev = spidev.SpiDev(0, 0)
    pi.nets[24].drive_mcu(0)
    dev.writebytes([cmd])
    if data:
        pi.nets[24].drive_mcu(1)
        dev.writebytes(list(data))
    dev.close()


def hurried_wake(strict):
    """SWRESET, then SLPOUT and DISPON at once (no 5 ms / 120 ms waits), as luma's st7735 does.

    The model runs on wall time, so on a loaded machine the three commands may happen to take longer than
    the 5 ms wait they are meant to break: such an attempt is repeated (a few times at most)."""
    for _attempt in range(10):
        pi = SimPi("st7735_128x160_green", dc=24, rst=None, strict=strict).install()
        try:
            time.sleep(0.01)                    # past the power-on reset's 5 ms
            t0 = time.monotonic()
            send(pi, 0x01)
            send(pi, 0x11)
            send(pi, 0x29)
            if time.monotonic() - t0 < 0.004:
                return pi.panel
        finally:
            pi.uninstall()
    raise AssertionError("could not send SWRESET, SLPOUT and DISPON within 4 ms in 10 attempts")


def test_lenient_default_runs_commands_sent_inside_a_wait_and_lists_them():
    with pytest.warns(PanelWarning, match="0x11 .* breaks a datasheet wait"):
        panel = hurried_wake(strict=False)
    assert not panel.sleeping and panel.display_on
    # SLPOUT breaks two rules (5 ms after SWRESET, 120 ms reset to SLPOUT), DISPON one (5 ms after SLPOUT)
    assert [cmd for _, cmd, _ in panel.log.violations] == [0x11, 0x11, 0x29] and panel.log.ignored == []
    assert "120 ms rule" in panel.log.violations[1][2]


def test_strict_mode_drops_them_so_the_chip_stays_asleep():
    panel = hurried_wake(strict=True)
    assert panel.sleeping and not panel.display_on
    assert [cmd for _, cmd, _ in panel.log.ignored] == [0x11, 0x29] and panel.log.violations == []


def test_unknown_commands_are_flagged_and_their_data_not_stored():
    pi = SimPi("st7735_128x160_green", dc=24, rst=None, strict=True).install()
    try:
        time.sleep(0.01)
        with pytest.warns(PanelWarning, match="0xfe is not in the st7735 datasheet"):
            send(pi, 0xFE, b"\x12\x34")          # not an ST7735S command
        send(pi, 0xC3, b"\x8a\x2a")               # PWCTR4: a real one, stored but not modelled
        assert [cmd for _, cmd in pi.panel.log.unknown] == [0xFE]
        assert 0xFE not in pi.panel.registers and pi.panel.registers[0xC3] == b"\x8a\x2a"
        assert 0xC3 in pi.panel.log.unmodelled
    finally:
        pi.uninstall()
