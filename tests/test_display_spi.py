"""SpiDisplay: glass through hostsim's spidev/gpiod stand-ins (SimPi), and the exact bus bytes."""
import numpy as np
import pytest

from tinygl.firmware import panels
from tinygl.hostsim import gpiod as sim_gpiod
from tinygl.hostsim import spidev as sim_spidev
from tinygl.hostsim.pi import SimPi
from tinygl.display import open_display
from tinygl.display.spi import SpiDisplay


def scene(h, w, k=0):
    fb = np.zeros((h, w), np.uint16)
    fb[3:h // 2, 5:w - 7] = 0xF800
    fb[h // 2:, :] = (np.arange(w, dtype=np.uint16) * 97 + k)[None, :]
    fb[0, 0] = 0x001F
    return fb


@pytest.mark.parametrize("variant, panel, size", [
    ("st7789_240x240", "st7789", (240, 240)),
    ("st7789_135x240", "st7789", (135, 240)),
    ("ili9341_320x240", "ili9341", (320, 240)),
    ("st7735_128x160_green", "st7735", (128, 160)),
])
def test_glass_matches_in_every_rotation(variant, panel, size):
    with SimPi(variant, dc=24, rst=25, bl=18) as pi:
        d = SpiDisplay(dc=24, rst=25, bl=18, panel=panel, width=size[0], height=size[1], variant=variant,
                       spidev=sim_spidev, gpiod=sim_gpiod)
        assert pi.backlight() == 1
        for rot in range(4):
            if rot:
                d.set_rotation(rot)
            for k in range(2):
                fb = scene(d.height, d.width, k)
                st = d.show(fb)
                assert np.array_equal(pi.panel.visible(), fb), (variant, rot, k)
            assert st["bytes_sent"] < 0.6 * 2 * fb.size  # the second frame sends only the changed half
        # the chip accepted every command (none too early after reset/SLPOUT, none malformed)
        assert pi.panel.log.ignored == []
        assert not [n for _, n in pi.panel.log.notes if "without an accepted command" in n or "ignored" in n]
        d.close()


def test_open_display_spec_with_stand_ins_installed():
    with SimPi("st7789_240x240", dc=22, rst=None, bl=None, spi=(0, 1)):   # sys.modules stand-ins
        with open_display("spi:0.1?dc=22&rst=none&panel=st7789") as d:
            fb = scene(240, 240)
            d.show(fb)
            assert d.width == 240


class RecordingSpi:
    def __init__(self, log):
        self.log = log
        self.mode = self.max_speed_hz = None

    def open(self, bus, dev):
        self.log.append(("open", bus, dev))

    def writebytes2(self, data):
        self.log.append(("spi", bytes(data)))

    def close(self):
        self.log.append(("close",))


class RecordingGpiod:
    """gpiod v2 shape: request_lines(path, consumer=, config={(lines): LineSettings}) -> request."""

    def __init__(self, log):
        self.log = log
        self.__name__ = "gpiod"
        outer = self

        class Value:
            ACTIVE, INACTIVE = "hi", "lo"

        class Direction:
            OUTPUT = "out"

        class Line:
            pass
        Line.Value, Line.Direction = Value, Direction
        self.line = Line

        class Request:
            def set_value(self, line, value):
                outer.log.append(("pin", line, value))

            def release(self):
                outer.log.append(("release",))
        self._request = Request()

    def LineSettings(self, **kw):
        return kw

    def request_lines(self, path, consumer, config):
        self.log.append(("request", path, tuple(config)))
        return self._request

    class spidev:  # placeholder, replaced per test
        pass


def spi_stream(log):
    """Bus log -> [(dc, bytes)]: the SPI writes after each D/C level set, joined."""
    out, dc, fresh = [], None, True
    for e in log:
        if e[0] == "pin" and e[1] == 24:
            dc, fresh = e[2], True
        elif e[0] == "spi":
            if not fresh:
                out[-1] = (dc, out[-1][1] + e[1])
            else:
                out.append((dc, e[1]))
            fresh = False
    return out


def make_recording(chunk=64):
    log = []

    class Mod:
        @staticmethod
        def SpiDev():
            return RecordingSpi(log)
    d = SpiDisplay(dc=24, rst=25, bl=18, spidev=Mod, gpiod=RecordingGpiod(log), chunk=chunk, sleep=lambda s: None)
    return d, log


def test_init_sequence_is_the_datasheet_table():
    d, log = make_recording()
    assert log[0] == ("open", 0, 0) and log[1] == ("request", "/dev/gpiochip0", ((24, 25, 18),))
    pins = [e for e in log if e[0] == "pin" and e[1] == 25]
    assert pins[:2] == [("pin", 25, "lo"), ("pin", 25, "hi")]  # RST pulse
    cmds = [b[0] for dc, b in spi_stream(log) if dc == "lo"]
    table = [c for c, _, _ in panels.VARIANTS["st7789_240x240"]["init"]]
    assert cmds[:len(table)] == table
    assert cmds[len(table)] == panels.INVON  # IPS module
    assert ("pin", 18, "hi") in log            # backlight on


def test_one_pixel_update_bytes_by_hand():
    d, log = make_recording()
    d.show(np.zeros((240, 240), np.uint16))    # panel was cleared to black by init: nothing to send
    del log[:]
    fb = np.zeros((240, 240), np.uint16)
    fb[3, 5] = 0xF81F
    st = d.show(fb)
    assert spi_stream(log) == [("lo", b"\x2a"), ("hi", b"\x00\x05\x00\x05"), ("lo", b"\x2b"),
                               ("hi", b"\x00\x03\x00\x03"), ("lo", b"\x2c"), ("hi", b"\xf8\x1f")]
    assert st["bytes_sent"] == 1 + 4 + 1 + 4 + 1 + 2


def test_raw_rows_big_endian_and_chunked():
    d, log = make_recording(chunk=64)
    del log[:]
    fb = np.zeros((240, 240), np.uint16)
    fb[10, :] = np.arange(240, dtype=np.uint16) + 0x0100
    d.show(fb)
    stream = spi_stream(log)
    # the full-width row needs no CASET: the chip still holds columns 0..239 from the clear at init
    assert stream[:3] == [("lo", b"\x2b"), ("hi", b"\x00\x0a\x00\x0a"), ("lo", b"\x2c")]
    assert stream[3] == ("hi", b"".join(int(v).to_bytes(2, "big") for v in fb[10]))
    assert max(len(e[1]) for e in log if e[0] == "spi") <= 64


def test_spec_options_are_checked():
    with pytest.raises(ValueError, match="unknown spi display option 'dcx'"):
        open_display("spi:0.0?dcx=24")


def test_bad_panel_and_frame_are_clear_errors():
    with pytest.raises(ValueError, match="unknown panel driver"):
        SpiDisplay(panel="ssd1306")
    d, _ = make_recording()
    with pytest.raises(ValueError, match="240x240"):
        d.show(np.zeros((10, 10), np.uint16))
