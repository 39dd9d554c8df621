"""ESP32-S3 + 2.0 inch 240x320 ST7789 IPS, FT6336 capacitive touch on I2C, analog stick, two buttons.

Native USB CDC link. The S3's 512 KiB SRAM (or PSRAM) holds the 150 KiB shadow frame
comfortably. For a CST816S module set the touch driver to "cst816s" (same I2C pins).
"""
BOARD = {
    "name": "esp32s3-st7789",
    "link": {"kind": "usb"},
    "panel": {"driver": "st7789", "width": 240, "height": 320, "rotation": 0,
              "spi": {"id": 1, "baudrate": 62_500_000, "sck": 12, "mosi": 11, "miso": None},
              "cs": 10, "dc": 13, "rst": 14, "bl": 21},
    "touch": {"driver": "ft6x36", "i2c": {"id": 0, "scl": 5, "sda": 4, "freq": 400_000},
              "irq": 6, "rst": 7},
    "joystick": {"x_adc": 1, "y_adc": 2},
    "buttons": {"A": 40, "B": 41},
    "shadow_framebuffer": True,
    "hdelta": True,   # RAM to spare for HDELTA's decoders and code table (a Pico's heap has not)
    "max_payload": 2048, "window": 16,
}
