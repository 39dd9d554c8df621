"""End to end: SimDisplay/SerialDisplay -> hostsim link -> the real firmware Device -> simulated glass.

After every show() the glass CRC must equal tinygl.frame_crc32 of the host frame, with faults
on the wire, device resets mid-frame, rotation, and input events coming back.
"""
import numpy as np
import pytest

from tinygl.hostsim.link import Faults, StreamServer
from tinygl.display import open_display
from tinygl.display.serial import SerialDisplay
from tinygl.display.sim import SimDisplay
from tinygl.gl.framebuffer import frame_crc32
from tinygl.input import EventKind


def animation(h, w, n, seed=0):
    """A moving gradient square over a slowly changing background: deltas of every kind."""
    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[:h, :w]
    for k in range(n):
        fb = np.full((h, w), 0x2104, np.uint16)
        fb[:, : 4 * k] = 0x001F
        x0, y0 = (7 * k) % (w - 40), (5 * k) % (h - 40)
        sq = fb[y0:y0 + 40, x0:x0 + 40]
        sq[...] = ((xx[:40, :40] // 2) << 11 | (yy[:40, :40]) << 5 | k).astype(np.uint16)
        fb[h - 3:, :] = rng.integers(0, 65536, (3, w), dtype=np.uint16)
        yield fb


@pytest.mark.parametrize("board", ["pico-st7789", "pico-ili9341", "esp32s3-st7789"])
def test_frames_reach_the_glass_on_every_board(board):
    with SimDisplay(board) as d:
        assert d.info["board"] == board
        for fb in animation(d.height, d.width, 4):
            st = d.show(fb)
            assert d.board.crc32() == frame_crc32(fb)
            assert st["retransmits"] == 0


def test_noisy_link_still_exact():
    noisy = Faults(flip_rate=2e-4, drop_rate=5e-5, dup_rate=5e-5, stall_prob=0.01)
    with SimDisplay("pico-st7789", seed=3, down=noisy, up=Faults(flip_rate=2e-4, drop_rate=5e-5)) as d:
        rtx = 0
        for fb in animation(240, 240, 8, seed=1):
            st = d.show(fb)
            rtx += st["retransmits"]
            assert d.board.crc32() == frame_crc32(fb)
        assert rtx > 0
        assert d.link.stats["down"].flipped + d.link.stats["down"].dropped > 0


def test_device_reset_mid_frame_gets_a_full_refresh():
    with SimDisplay("pico-st7789") as d:
        resets = fulls = 0
        for k, fb in enumerate(animation(240, 240, 6, seed=2)):
            if k == 2:  # the MCU resets 500 bytes into the third frame
                d.link.down.faults.reset_after = (d.link.stats["down"].delivered + 500,)
            st = d.show(fb)
            resets += st["resets"]
            fulls += st["full"]
            assert d.board.crc32() == frame_crc32(fb)
        assert resets == 1 and fulls == 2 and d.board.boots == 2


def test_rotation_and_events_come_back():
    with open_display("sim:pico-ili9341") as d:
        assert (d.width, d.height) == (320, 240)
        d.set_rotation(1)
        assert (d.width, d.height) == (240, 320)
        fb = next(animation(320, 240, 1))
        d.show(fb)
        assert d.board.crc32() == frame_crc32(fb)
        d.board.gestures.tap(100, 200)
        d.board.run_for(400)
        kinds = [e.kind for e in d.events()]
        assert EventKind.TOUCH_DOWN in kinds and EventKind.TOUCH_UP in kinds
        assert list(d.events()) == []  # each event exactly once


def test_serial_display_over_hostsim_socket_server():
    from tinygl.hostsim.board import SimBoard
    board = SimBoard("pico-st7789")
    server = StreamServer(board, listen="socket://127.0.0.1:0").start()
    try:
        with SerialDisplay(server.url, ack_timeout=1.0) as d:
            for fb in animation(240, 240, 2):
                assert d.show(fb)["status"] == "match"
                with board.lock:
                    assert board.crc32() == frame_crc32(fb)
    finally:
        server.stop()
        board.close()


def test_target_fps_bounds_show_time_on_a_slow_link():
    rng = np.random.default_rng(9)
    with SimDisplay("pico-st7789", bytes_per_s=92_000, target_fps=10) as d:
        fb = rng.integers(0, 65536, (240, 240), dtype=np.uint16)
        d.show(fb)  # the first (full) frame measures the link
        times, deferred = [], 0
        for k in range(4):  # big changes: 96 rows of noise = 46 kB a frame, 0.5 s of link
            fb[k * 24:k * 24 + 96, :] = rng.integers(0, 65536, (96, 240), dtype=np.uint16)
            t0 = d.link.clock()
            st = d.show(fb)
            times.append(d.link.clock() - t0)
            deferred += st["deferred"]
            assert d.board.crc32() != frame_crc32(fb) or st["deferred"] == 0
        assert deferred > 0 and max(times) < 0.15
        for _ in range(12):  # the picture holds still: the deferred rows catch up
            if d.show(fb)["deferred"] == 0:
                break
        assert d.board.crc32() == frame_crc32(fb)
