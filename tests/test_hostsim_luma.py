"""An unmodified luma.lcd program (PyPI's luma.lcd over luma.core's spidev + RPi.GPIO interface) drawing
onto hostsim's simulated panels through the spidev / RPi.GPIO stand-ins: the glass shows the image
luma was given. luma's timing breaks some datasheet waits, as products with it do: the lenient
default runs those commands and lists them; strict mode drops them and the glass stays wrong."""
import numpy as np
import pytest
from PIL import Image, ImageDraw

from tinygl.hostsim.panels import PanelWarning
from tinygl.hostsim.pi import SimPi

pytest.importorskip("luma.lcd", reason="pip install luma.lcd (in the test extra)")


def picture(size) -> Image.Image:
    img = Image.new("RGB", size, (0, 0, 0))
    draw = ImageDraw.Draw(img)
    draw.rectangle((10, 20, 100, 90), fill=(255, 0, 0))
    draw.ellipse((120, 30, 200, 180), fill=(0, 128, 255))
    draw.line((0, size[1] - 1, size[0] - 1, 0), fill=(255, 255, 0), width=3)
    draw.text((5, size[1] - 30), "luma", fill=(255, 255, 255))
    return img


def as_panel_sees(img: Image.Image) -> np.ndarray:
    """luma sends RGB888 in 18-bit mode; the panel keeps the top 6 bits, the glass model shows 5/6/5:
    so the expected RGB565 is each channel's top bits (hand arithmetic, not tinygl.color)."""
    a = np.asarray(img, dtype=np.uint16)
    return ((a[..., 0] >> 3) << 11) | ((a[..., 1] >> 2) << 5) | (a[..., 2] >> 3)


def luma_draws(variant: str, device: str, strict: bool, size: tuple[int, int]):
    from luma.core.interface.serial import spi
    from luma.lcd import device as luma_devices

    with SimPi(variant, dc=24, rst=25, bl=18, strict=strict) as pi:
        serial = spi(port=0, device=0, gpio_DC=24, gpio_RST=25)
        lcd = getattr(luma_devices, device)(serial, width=size[0], height=size[1])
        img = picture(lcd.size)
        lcd.display(img)
        return pi.panel.visible(), img, pi.panel, pi.backlight()


@pytest.mark.parametrize("variant,device,size", [("st7789_240x240", "st7789", (240, 240)),
                                                 ("ili9341_320x240", "ili9341", (320, 240))])
def test_luma_draws_its_image_on_the_simulated_glass(variant, device, size):
    with pytest.warns(PanelWarning, match="breaks a datasheet wait"):
        glass, img, panel, backlight = luma_draws(variant, device, False, size)
    assert glass.shape == (size[1], size[0])
    assert np.array_equal(glass, as_panel_sees(img))
    assert panel.log.violations and panel.log.ignored == []    # luma's early commands: run and listed
    assert panel.log.unknown == []                              # every command it sends is a real one
    assert {0xE0, 0xE1} <= panel.log.unmodelled                 # its gamma: accepted, named as not modelled
    assert backlight == 1


def test_strict_mode_drops_lumas_early_commands():
    glass, img, panel, _ = luma_draws("st7789_240x240", "st7789", True, (240, 240))
    assert panel.log.ignored and panel.log.violations == []
    assert not np.array_equal(glass, as_panel_sees(img))


def test_rpi_gpio_stand_in_behaves_like_rpi_gpio():
    with SimPi("st7789_240x240", dc=24, rst=25) as pi:
        import RPi.GPIO as GPIO
        with pytest.raises(RuntimeError, match="setmode"):
            GPIO.setup(24, GPIO.OUT)
        GPIO.setmode(GPIO.BOARD)
        GPIO.setup(18, GPIO.OUT, initial=GPIO.LOW)              # header pin 18 is BCM 24 (the D/C line)
        assert pi.nets[24].level() == 0
        GPIO.output(18, GPIO.HIGH)
        assert pi.nets[24].level() == 1
        with pytest.raises(RuntimeError, match="OUTPUT"):
            GPIO.output(22, 1)                                  # pin 22 (BCM 25) was never set up
        with pytest.raises(ValueError):
            GPIO.setup(1, GPIO.OUT)                             # pin 1 is 3V3, not a GPIO
        GPIO.cleanup()
        assert GPIO.getmode() is None
