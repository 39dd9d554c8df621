"""spidev/gpiod stand-ins: API fidelity with py-spidev 3.x and libgpiod 2.x, and a panel driven through them."""
import errno
import time

import numpy as np
import pytest

from tinygl.hostsim.pi import SimPi


@pytest.fixture
def pi():
    with SimPi("st7789_240x240", dc=24, rst=25, bl=18) as rig:
        yield rig


def cs_falls(pi):
    falls = []
    pi.nets[("ce", (0, 0))].watch(lambda level: falls.append(level) if level == 0 else None)
    return falls


def test_spidev_open_defaults_and_validation(pi):
    import spidev
    dev = spidev.SpiDev()
    with pytest.raises(FileNotFoundError):
        dev.open(1, 0)
    with pytest.raises(OSError) as e:
        dev.writebytes([1])
    assert e.value.errno == errno.EBADF
    dev.open(0, 0)
    assert (dev.mode, dev.bits_per_word, dev.max_speed_hz) == (0, 8, 125_000_000)
    with pytest.raises(TypeError):
        dev.mode = 4
    with pytest.raises(TypeError):
        dev.bits_per_word = 7
    dev.max_speed_hz = 40_000_000
    dev.mode = 3
    assert (dev.mode, dev.max_speed_hz) == (3, 40_000_000)
    with pytest.raises(TypeError, match="Empty"):
        dev.writebytes([])
    with pytest.raises(OverflowError, match="4096"):
        dev.writebytes([0] * 4097)
    with pytest.raises(OverflowError):
        dev.xfer2([0] * 4097)
    dev.close()


def test_spidev_return_types_and_cs_per_message(pi):
    import spidev
    dev = spidev.SpiDev(0, 0)
    falls = cs_falls(pi)
    assert isinstance(dev.xfer([0, 0]), list) and isinstance(dev.xfer2((0, 0)), tuple)
    assert isinstance(dev.xfer3([0] * 5000), tuple) and len(dev.xfer3([0] * 5000)) == 5000
    assert len(dev.readbytes(3)) == 3
    falls.clear()
    dev.writebytes2(np.zeros(10_000, dtype=np.uint8))      # buffer protocol, 3 blocks of <= 4096
    assert len(falls) == 3
    falls.clear()
    dev.xfer3(list(range(256)) * 20)                       # 5120 bytes: 2 messages
    assert len(falls) == 2


def test_gpiod_v2_api(pi):
    import gpiod
    from gpiod.line import Direction, Value
    with pytest.raises(FileNotFoundError):
        gpiod.Chip("/dev/gpiochip9")
    req = gpiod.request_lines("/dev/gpiochip0", consumer="t", config={
        24: gpiod.LineSettings(direction=Direction.OUTPUT, output_value=Value.ACTIVE),
        (5, 6): gpiod.LineSettings(direction=Direction.INPUT),
        18: gpiod.LineSettings(direction=Direction.OUTPUT, active_low=True)})
    assert pi.nets[24].level() == 1 and pi.nets[18].level() == 1      # active_low INACTIVE = high
    req.set_value(24, Value.INACTIVE)
    assert pi.nets[24].level() == 0
    req.set_values({18: Value.ACTIVE})
    assert pi.nets[18].level() == 0 and req.get_value(18) == Value.ACTIVE
    with pytest.raises(AttributeError):
        req.set_value(24, 1)                               # the binding wants Value members
    with pytest.raises(PermissionError):
        req.set_value(5, Value.ACTIVE)
    pi.nets[5].drive_ext(1)
    assert req.get_values([5, 6]) == [Value.ACTIVE, Value.INACTIVE]
    with gpiod.Chip("/dev/gpiochip0") as chip:
        with pytest.raises(OSError) as e:
            chip.request_lines(config={24: None})
        assert e.value.errno == errno.EBUSY
        assert chip.get_info().name == "gpiochip0"
    req.release()
    with pytest.raises(gpiod.RequestReleasedError):
        req.set_value(24, Value.ACTIVE)
    gpiod.request_lines("/dev/gpiochip0", config={24: None}).release()   # free again


def test_firmware_driver_over_spidev_and_gpiod_shows_the_image(pi):
    """The shared ST7789 driver over a PanelBus built from the stand-ins, as SpiDisplay does."""
    import gpiod
    import spidev
    from gpiod.line import Direction, Value

    from tinygl.firmware.st7789 import ST7789

    class Bus:
        def __init__(self):
            self.spi = spidev.SpiDev(0, 0)
            self.spi.max_speed_hz = 62_500_000
            out = gpiod.LineSettings(direction=Direction.OUTPUT, output_value=Value.ACTIVE)
            self.req = gpiod.request_lines("/dev/gpiochip0", consumer="tinygl", config={(24, 25, 18): out})

        def command(self, cmd, data=None):
            self.req.set_value(24, Value.INACTIVE)
            self.spi.writebytes([cmd])
            if data:
                self.req.set_value(24, Value.ACTIVE)
                self.spi.writebytes2(bytes(data))

        def write_data(self, buf):
            self.req.set_value(24, Value.ACTIVE)
            self.spi.writebytes2(buf)

        def hard_reset(self):
            self.req.set_value(25, Value.INACTIVE)
            time.sleep(0.001)
            self.req.set_value(25, Value.ACTIVE)
            time.sleep(0.12)

        def sleep_ms(self, ms):
            time.sleep(ms / 1000)

        def set_backlight(self, level):
            self.req.set_value(18, Value.ACTIVE if level else Value.INACTIVE)

    panel = ST7789(Bus(), 240, 240, rotation=1)
    panel.init()
    img = np.random.default_rng(4).integers(0, 65536, size=(240, 240), dtype=np.uint16)
    panel.blit(0, 0, 240, 240, img.astype(">u2").tobytes())
    assert pi.panel.log.ignored == []
    np.testing.assert_array_equal(pi.panel.visible(), img)
