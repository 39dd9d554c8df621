"""Raspberry Pi Pico + 1.3 inch 240x240 ST7789 IPS (pinout of the Waveshare Pico-LCD-1.3 HAT).

Its four keys and 5-way switch are plain buttons (active low); no touch. USB CDC link.
"""
BOARD = {
    "name": "pico-st7789",
    "link": {"kind": "usb"},
    "panel": {"driver": "st7789", "width": 240, "height": 240, "rotation": 0,
              "spi": {"id": 1, "baudrate": 62_500_000, "sck": 10, "mosi": 11, "miso": None},
              "cs": 9, "dc": 8, "rst": 12, "bl": 13},
    "touch": None,
    "joystick": None,
    "buttons": {"A": 15, "B": 17, "X": 19, "Y": 21,
                "UP": 2, "DOWN": 18, "LEFT": 16, "RIGHT": 20, "CTRL": 3},
    "shadow_framebuffer": True,
    "max_payload": 2048, "window": 16,
    # two max-size packets (the parser's minimum), not the 8 KB default: over USB the host never has
    # more than rx_buffer bytes in flight and the device reads one packet at a time, so 4 KB more
    # heap beside the 115 KB shadow costs no link time (bench/pico.py measures both)
    "rx_buffer": 2 * (2048 + 14),
}
