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


@pytest.mark.parametrize("name", ["/ABS/evil", "../../EVIL", "pico_st7789/../../EVIL", 'x"\nimport os'])
def test_board_names_never_reach_exec_or_import(tmp_path, monkeypatch, name):
    """A board name from a display string or the command line is checked against the known
    boards before anything is read: the file it points at never runs."""
    from tinygl.display import open_display
    from tinygl.hostsim.__main__ import main

    marker = tmp_path / "ran"
    evil = tmp_path / "evil.py"
    evil.write_text("open(%r, 'w').write('x')\nBOARD = {}\n" % str(marker))
    monkeypatch.chdir(tmp_path)
    (tmp_path / "EVIL.py").write_text(evil.read_text())
    name = name.replace("/ABS/evil", str(tmp_path / "evil"))
    with pytest.raises(ValueError, match="unknown board"):
        open_display("sim:" + name)
    assert main(["--board", name, "--listen", "socket://127.0.0.1:0", "--headless"]) == 2
    assert not marker.exists()


def test_random_resets_and_unplugs_are_survived_and_never_reported_good_when_wrong():
    """SimLink reset_rate / unplug_rate: the device powers up afresh at random times (after an
    unplug, bytes in flight are lost too); every "match" is true on the glass, and once the
    faults stop the glass holds the last frame."""
    from tinygl.hostsim.link import Faults
    from tinygl.link.errors import LinkError

    faults = Faults(reset_rate=4.0, unplug_rate=2.0, unplug_s=0.05)
    with SimDisplay("pico-st7789", seed=2, bytes_per_s=1_000_000, down=faults) as d:
        glass_at_done = {}  # the glass when the device sent FRAME_DONE (a reset may follow at once)
        d.board.frame_listeners.append(lambda n, status: glass_at_done.__setitem__(n, d.board.crc32()))
        rng = np.random.default_rng(5)
        fb = noise(d, 0)
        errors = matches = 0
        while d.link.clock() < 3.0:
            fb[rng.integers(0, 220):, rng.integers(0, 200):][:20, :40] = rng.integers(0, 65536, dtype=np.uint16)
            try:
                st = d.show(fb)
                if st["status"] == "match":
                    matches += 1
                    assert glass_at_done[st["frame"]] == frame_crc32(fb)
            except LinkError:
                errors += 1
        assert matches > 50
        stats = d.link.stats["down"]
        assert stats.resets >= 5 and stats.unplugs >= 2
        d.link.down.faults = Faults()  # the faults stop
        d.board.run_for(100)
        for _ in range(3):
            try:
                d.show(fb)
            except LinkError:
                continue
        assert d.board.crc32() == frame_crc32(fb)
