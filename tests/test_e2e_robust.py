"""End to end through hostsim (issue 12): what "match" promises, the datasheet waits the
firmware owes the panel, and board names that never reach exec or import."""
import numpy as np
import pytest

from tinygl.display.sim import SimDisplay
from tinygl.gl.framebuffer import frame_crc32


def noise(d, seed):
    return np.random.default_rng(seed).integers(0, 65536, (d.height, d.width), dtype=np.uint16)


@pytest.mark.parametrize("board", ["pico-st7789", "pico-ili9341"])
def test_quick_sleep_wake_leaves_the_panel_awake_and_showing_the_frame(board):
    """sleep(True) then sleep(False) at once: the panel ignores a SLPOUT within 120 ms of SLPIN,
    so the firmware must wait out the rest; a later "match" means the glass shows the frame."""
    with SimDisplay(board, bytes_per_s=1_000_000) as d:
        d.show(noise(d, 1))
        d.sleep(True)
        d.sleep(False)
        fb = noise(d, 2)
        st = d.show(fb)
        assert not d.board.panel.sleeping
        assert d.board.crc32() == frame_crc32(fb)
        assert st["status"] == "match"
        d.sleep(False)  # waking an awake panel changes nothing
        d.sleep(True)   # and sleeping right after the wake waits out its 120 ms too
        assert d.board.panel.sleeping


def test_asleep_panel_never_reports_match():
    with SimDisplay("pico-st7789", bytes_per_s=1_000_000) as d:
        d.show(noise(d, 1))
        d.sleep(True)
        st = d.show(noise(d, 3))
        assert st["status"] == "unchecked"  # in GRAM but dark: not what "match" promises
