"""Raspberry Pi Pico + 2.8 inch 320x240 ILI9341 with XPT2046 resistive touch on the same SPI bus.

The touch controller has its own chip select and PENIRQ; it is read at 2 MHz between panel
writes (the bus is re-clocked and restored). USB CDC link. Inputs of the real board: touch only
(no stick, no buttons). Until the 3-point calibration has run (main.py does it at first boot),
taps map through the nominal raw span with the film's mirroring below (within about 4 pixels).
"""
BOARD = {
    "name": "pico-ili9341",
    "link": {"kind": "usb"},
    "panel": {"driver": "ili9341", "width": 320, "height": 240, "rotation": 0,
              "spi": {"id": 0, "baudrate": 40_000_000, "sck": 18, "mosi": 19, "miso": 16},
              "cs": 17, "dc": 20, "rst": 21, "bl": 22},
    "touch": {"driver": "xpt2046",
              "spi": {"id": 0, "baudrate": 2_000_000, "sck": 18, "mosi": 19, "miso": 16},
              "cs": 14, "irq": 15,
              # the common 2.8 inch module's film runs both axes against rotation 0's pixels
              "invert_x": True, "invert_y": True},
    "joystick": None,
    "buttons": {},
    "shadow_framebuffer": True,  # 150 KiB: falls back to "unchecked" if the heap cannot hold it
    "max_payload": 2048, "window": 16,
}
