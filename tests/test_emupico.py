"""End to end on the emulated Pico (hostsim.emupico): tinygl -> encoder -> USB CDC -> MicroPython's
own rp2 firmware on an emulated RP2040 -> the firmware's viper decoders (Cortex-M0+ code from
mpy-cross) -> SPI -> hostsim's ILI9341 panel and XPT2046 models.

One pico-ili9341 board serves the module (installing the firmware costs about a minute of host
time; the flash image is then cached): frames of the cube and of the UI animation (glass CRC =
the host frame's tinygl.frame_crc32), a tap read by the firmware over SPI and delivered as an
EVENT, and a reset of the emulated chip the host recovers from. A blank pico-st7789 is then
flashed with ``tinygl flash`` over a pty and answers the handshake. Needs node, npm and
TINYGL_RP2040 (.ci/run sets it); under CI a missing one fails, elsewhere the tests skip.
"""
from __future__ import annotations

import os
import shutil
import time

import numpy as np
import pytest

from micropython_runtimes import missing
from tinygl import frame_crc32
from tinygl.firmware import tglwire as w

pytestmark = pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")


def require_emulator() -> None:
    from tinygl.hostsim.emupico import EmulatorError, tools_dir
    if shutil.which("node") is None or shutil.which("npm") is None:
        missing("node/npm not installed: the emulated Pico (rp2040js) cannot run here")
    try:
        tools_dir()
    except EmulatorError as e:
        missing(str(e))


@pytest.fixture(scope="module")
def calibration():
    """The touch calibration the firmware's own 3-point routine finds for the default film
    mapping, found on the CPython-hosted board (stored on the emulated one at install)."""
    from test_hostsim_firmware import run_calibration
    from tinygl.hostsim.board import SimBoard
    with SimBoard("pico-ili9341", seed=3) as sim:
        return tuple(run_calibration(sim))


@pytest.fixture(scope="module")
def board(calibration):
    require_emulator()
    from tinygl.hostsim.emupico import EmuPicoBoard
    b = EmuPicoBoard("pico-ili9341", seed=3, calibration=calibration, boot_grace_ms=200)
    yield b
    b.close()


@pytest.fixture(scope="module")
def display(board):
    from tinygl.display.base import LinkDisplay
    from tinygl.hostsim.link import SimLink
    d = LinkDisplay(SimLink(board, bytes_per_s=180_000, latency_s=0.001), "sim:pico-ili9341-emu",
                    0.5, 6, None, (16, 8), None)
    yield d
    d.close()


def on_panel(img: np.ndarray, width: int, height: int, x: int) -> np.ndarray:
    """A 240x240 animation frame on the 320x240 panel at column x, the rest dark blue."""
    fb = np.full((height, width), 0x0008, np.uint16)
    fb[:240, x:x + 240] = img
    return fb


def spi_hz(board) -> int:
    return board.spi_hz[board.config["panel"]["spi"]["id"]]


def test_the_pico_runs_its_viper_decoders(board):
    """MicroPython's rp2 build has the native emitter: the firmware's self-test picked the viper
    loops (compiled for armv6m) on the emulated Cortex-M0+, and the chip booted to INFO(BOOT)."""
    assert board.install_facts["rle_emitter"] == "viper"
    assert board.install_facts["delta_emitter"] == "viper"
    assert 150_000 < board.install_facts["heap_free_at_start"] < 264 * 1024
    info = board.infos[-1]
    assert info["flags"] & w.INFO_BOOT and (info["width"], info["height"]) == (320, 240)
    assert board.panel.display_on and board.panel.log.ignored == []


def test_cube_and_ui_frames_reach_the_glass(board, display):
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench"))
    from link import cube_frames, ui_frames

    frames = [on_panel(f, display.width, display.height, 40 + 8 * i)
              for i, f in enumerate(cube_frames(2, flat=False) + ui_frames(2))]
    bus = board.hw.spi_bus(board.config["panel"]["spi"]["id"])
    checks = display.info["flags"] & w.INFO_CHECKS_CRC
    for fb in frames:
        t0, moved0 = board.clock.now_us, bus.bytes_moved
        stats = display.show(fb)
        assert stats["status"] == ("match" if checks else "unchecked")
        assert board.crc32() == frame_crc32(fb)
        np.testing.assert_array_equal(board.glass(), fb)
        # the SPI bytes took their wire time at the SCK the dividers give, in emulated time
        assert board.clock.now_us - t0 >= (bus.bytes_moved - moved0) * 8 * 1e6 / spi_hz(board)
    assert board.panel.log.ignored == []
    assert all(not b.log for b in board.hw.spi.values())       # no chip clocked beyond its limit


def test_a_tap_is_read_by_the_firmware_and_delivered(board, display):
    list(display.events())
    sx, sy = 200, 90
    end = board.gestures.tap(sx, sy, at_ms=board.clock.now_us / 1000 + 20, hold_ms=150)
    board.clock.run_until(end + 80_000)
    events = list(display.events())
    downs = [e for e in events if e.kind == "touch_down"]
    assert downs, f"no touch_down for a tap at {(sx, sy)}: {events}"
    assert abs(downs[0].x - sx) <= 2 and abs(downs[0].y - sy) <= 2
    assert any(e.kind == "touch_up" for e in events)


def test_the_host_recovers_after_a_reset_of_the_chip(board, display):
    boots = board.boots
    board.reset()
    fb = np.zeros((display.height, display.width), np.uint16)
    fb[60:180, 100:220] = 0xF81F
    stats = display.show(fb)
    assert board.boots == boots + 1 and stats["resets"] >= 1
    assert board.crc32() == frame_crc32(fb)
    assert board.infos[-1]["flags"] & w.INFO_BOOT or any(i["flags"] & w.INFO_BOOT for i in board.infos[-3:])


def test_open_board_routes_emu_names():
    from tinygl.hostsim.board import SimBoard
    from tinygl.hostsim.emupico import EmuPicoBoard, emulated_board_names, open_board
    assert "pico-st7789-emu" in emulated_board_names() and "pico-ili9341-emu" in emulated_board_names()
    assert not any(n.startswith("esp32") for n in emulated_board_names())
    with pytest.raises(ValueError, match="Pico boards only"):
        open_board("esp32s3-st7789-emu")
    with open_board("pico-st7789") as sim:
        assert type(sim) is SimBoard
    if os.environ.get("TINYGL_RP2040"):
        with open_board("pico-st7789-emu", boot=False) as emu:
            assert isinstance(emu, EmuPicoBoard) and emu.config["name"] == "pico-st7789"


def test_tinygl_flash_onto_a_blank_emulated_pico_then_the_handshake():
    """``tinygl flash`` over the bridge a user would use: plain MicroPython on a blank emulated
    chip, its USB CDC on a pty (StreamServer); every file is written through the raw REPL and read
    back by SHA-256, the soft reset runs main.py, flash waits for its INFO(BOOT) (a HELLO inside
    the boot grace could carry a Ctrl-C) and the flashed board answers the handshake. The emulated
    chip runs slower than the wall clock here, so the waits are longer than the CLI's."""
    require_emulator()
    from tinygl.device_files import board_files
    from tinygl.flash import flash
    from tinygl.hostsim.emupico import EmuPicoBoard
    from tinygl.hostsim.link import StreamServer

    with EmuPicoBoard("pico-st7789", firmware=False) as board:
        server = StreamServer(board, pty=True).start()
        try:
            report = flash("pico-st7789", server.url, progress=lambda line: None, mpy=True, timeout=120,
                           handshake_s=300, hello_s=30, boot_s=600)
        finally:
            server.stop()
    expected = set(board_files("pico-st7789"))
    assert {p[:-4] + ".py" if p.endswith(".mpy") else p for p in report.files} == expected
    info = report.info
    assert (info["board"], info["panel"], info["width"], info["height"]) == ("pico-st7789", "st7789", 240, 240)
    assert info["firmware"].startswith("tinygl-fw") and info["encodings"] & w.ENCMASK_DELTA
    # the firmware leaves the heap its 115 KB shadow frame needs: "match" is checked, TDELTA offered
    assert info["flags"] & w.INFO_CHECKS_CRC and info["encodings"] & w.ENCMASK_TDELTA
    assert board.panel.display_on and board.panel.log.ignored == []
