"""Panel quirks as data: init sequences, rotation tables, offsets, BGR and inversion per variant.

A new panel is a new table here, not a new branch of driver code (firmware/panel.py reads
these). Shared by the MicroPython firmware and the host's SpiDisplay, so it imports nothing.

Rotation tables are (madctl, width, height, x_offset, y_offset): the MADCTL orientation bits
(MY/MX/MV, MIPI DCS 0x36; the BGR bit is added from the variant's "bgr" flag), the logical size
in that rotation and the offsets added to CASET (x) and RASET (y) so that logical (0, 0) is the
glass's corner inside the controller's larger frame memory. Rotation r shows the image turned
r * 90 degrees clockwise relative to rotation 0 (tests/test_firmware_drivers.py checks every
table against a model of the MADCTL address mapping and the variant's "glass" window).

"glass" is (col0, row0, width, height): the part of frame memory (columns x rows of the
controller in MADCTL 0 orientation) the glass shows; "memory" is the frame memory size. Some
modules wire the glass mirrored against memory (ILI9341 columns, ST7735 both axes), which is why
their rotation 0 carries MX and/or MY.
"""

# MIPI DCS / datasheet command bytes (ST7789VW datasheet section 9.1, ILI9341 section 8.2,
# ST7735S section 10.1 use the same numbers for these).
SWRESET = 0x01
SLPIN = 0x10
SLPOUT = 0x11
NORON = 0x13
INVOFF = 0x20
INVON = 0x21
DISPOFF = 0x28
DISPON = 0x29
CASET = 0x2A
RASET = 0x2B
RAMWR = 0x2C
MADCTL = 0x36
COLMOD = 0x3A

# MADCTL bits (ST7789VW 9.1.28, ILI9341 8.2.29, ST7735S 10.1.27).
MY = 0x80
MX = 0x40
MV = 0x20
ML = 0x10
BGR = 0x08
MH = 0x04

# Waits in milliseconds, with the datasheet rule each one satisfies.
RESET_PULSE_MS = 1  # RESX low >= 10 us (ST7789VW 7.4 "TRW"; ILI9341 15.4): 1 ms is the sleep granularity
RESET_WAIT_MS = 120  # after reset, 5 ms before commands and 120 ms before SLPOUT (ST7789VW 9.1.2)
SLPOUT_WAIT_MS = 120  # 5 ms before the next command, 120 ms before SLPIN may follow (9.1.12)
SLPIN_WAIT_MS = 5  # 5 ms before the next command after SLPIN (ST7789VW 9.1.11)
SLEEP_TOGGLE_MS = 120  # SLPIN -> SLPOUT and SLPOUT -> SLPIN at least 120 ms apart (9.1.11, 9.1.12)

# ---- init sequences: (command, data bytes, delay_ms after it) -------------------------------
# Reset (pin or SWRESET) is done by the bus before these; MADCTL and INVON/INVOFF follow from the
# rotation table and the variant's "invert" flag; DISPON is sent by the driver last.

ST7789_INIT = (
    (SLPOUT, b"", SLPOUT_WAIT_MS),  # 9.1.12 sleep out, then the booster settles
    (COLMOD, b"\x55", 0),  # 9.1.32: 65k colours, 16 bit/pixel on the serial interface
    (0xB2, b"\x0c\x0c\x00\x33\x33", 0),  # PORCTRL 9.2.3: porch setting (reset default)
    (0xB7, b"\x35", 0),  # GCTRL 9.2.6: VGH 13.26 V / VGL -10.43 V
    (0xBB, b"\x19", 0),  # VCOMS 9.2.9: VCOM 0.725 V
    (0xC0, b"\x2c", 0),  # LCMCTRL 9.2.12
    (0xC2, b"\x01", 0),  # VDVVRHEN 9.2.14: VDV and VRH from command
    (0xC3, b"\x12", 0),  # VRHS 9.2.15: VAP 4.45 V
    (0xC4, b"\x20", 0),  # VDVS 9.2.16: VDV 0 V
    (0xC6, b"\x0f", 0),  # FRCTRL2 9.2.18: 60 Hz frame rate (0x00 would be 119 Hz)
    (0xD0, b"\xa4\xa1", 0),  # PWCTRL1 9.2.21: AVDD 6.8 V, AVCL -4.8 V, VDDS 2.3 V
    # PVGAMCTRL / NVGAMCTRL 9.2.24-25: the module vendors' gamma (the same 14 bytes in luma.lcd,
    # Pimoroni's st7789 and Waveshare's sample code); without them the reset curve looks washed out
    (0xE0, b"\xd0\x04\x0d\x11\x13\x2b\x3f\x54\x4c\x18\x0d\x0b\x1f\x23", 0),
    (0xE1, b"\xd0\x04\x0c\x11\x13\x2c\x3f\x44\x51\x2f\x1f\x1f\x20\x23", 0),
    (NORON, b"", 10),  # 9.1.14 normal display mode (partial mode off)
)

ILI9341_INIT = (
    # The power-on sequence of the ILI9341 vendor reference (the same in Adafruit's, luma.lcd's and
    # Espressif's drivers): the undocumented-in-section-8 extended registers first, then power and
    # VCOM, format, frame rate, gamma, and SLPOUT last, once the supplies are programmed.
    (0xEF, b"\x03\x80\x02", 0),  # vendor register (not in the datasheet's command list)
    (0xCF, b"\x00\xc1\x30", 0),  # power control B 8.4.2
    (0xED, b"\x64\x03\x12\x81", 0),  # power on sequence control 8.4.6
    (0xE8, b"\x85\x00\x78", 0),  # driver timing control A 8.4.3
    (0xCB, b"\x39\x2c\x00\x34\x02", 0),  # power control A 8.4.1
    (0xF7, b"\x20", 0),  # pump ratio control 8.4.8: DDVDH = 2 x VCI
    (0xEA, b"\x00\x00", 0),  # driver timing control B 8.4.5
    (0xC0, b"\x23", 0),  # PWCTRL1 8.3.16: GVDD 4.60 V
    (0xC1, b"\x10", 0),  # PWCTRL2 8.3.17: step-up factor
    (0xC5, b"\x3e\x28", 0),  # VMCTRL1 8.3.21: VCOMH 4.25 V, VCOML -1.5 V
    (0xC7, b"\x86", 0),  # VMCTRL2 8.3.22: VCOM offset
    (COLMOD, b"\x55", 0),  # 8.2.33 pixel format: 16 bit/pixel (DPI and DBI fields)
    (0xB1, b"\x00\x18", 0),  # FRMCTR1 8.3.2: 79 Hz in normal mode
    (0xB6, b"\x08\x82\x27", 0),  # DISCTRL 8.3.7: display function control
    (0xF2, b"\x00", 0),  # enable 3G 8.4.7: 3-gamma function off
    (0x26, b"\x01", 0),  # GAMSET 8.2.17: gamma curve 1
    (0xE0, b"\x0f\x31\x2b\x0c\x0e\x08\x4e\xf1\x37\x07\x10\x03\x0e\x09\x00", 0),  # PGAMCTRL 8.3.24
    (0xE1, b"\x00\x0e\x14\x03\x11\x07\x31\xc1\x48\x08\x0f\x0c\x31\x36\x0f", 0),  # NGAMCTRL 8.3.25
    (SLPOUT, b"", SLPOUT_WAIT_MS),  # 8.2.12 sleep out: 5 ms before next command, 120 ms before SLPIN
    (NORON, b"", 10),  # 8.2.14 normal display mode on
)

ST7735_INIT = (
    (SLPOUT, b"", SLPOUT_WAIT_MS),  # ST7735S 10.1.11: wait 120 ms after sleep out
    (0xB1, b"\x01\x2c\x2d", 0),  # FRMCTR1 10.2.1: frame rate in normal mode
    (0xB2, b"\x01\x2c\x2d", 0),  # FRMCTR2 10.2.2: idle mode
    (0xB3, b"\x01\x2c\x2d\x01\x2c\x2d", 0),  # FRMCTR3 10.2.3: partial mode
    (0xB4, b"\x07", 0),  # INVCTR 10.2.4: no column inversion
    (0xC0, b"\xa2\x02\x84", 0),  # PWCTR1 10.2.6: -4.6 V, AUTO mode
    (0xC1, b"\xc5", 0),  # PWCTR2 10.2.7: VGH25 2.4 V, VGSEL -10 V, VGH 3*AVDD
    (0xC2, b"\x0a\x00", 0),  # PWCTR3 10.2.8: op-amp current small, boost frequency
    (0xC3, b"\x8a\x2a", 0),  # PWCTR4 10.2.9: idle mode: BCLK/2, op-amp current small / medium low
    (0xC4, b"\x8a\xee", 0),  # PWCTR5 10.2.10: partial mode, the same
    (0xC5, b"\x0e", 0),  # VMCTR1 10.2.11: VCOM -0.775 V
    (COLMOD, b"\x05", 10),  # 10.1.30 interface pixel format 16 bit/pixel
    # GMCTRP1 / GMCTRN1 10.2.17-18: the ST7735R gamma of the module vendor's reference code (Adafruit's
    # "Rcmd3"); 16 bytes each
    (0xE0, b"\x02\x1c\x07\x12\x37\x32\x29\x2d\x29\x25\x2b\x39\x00\x01\x03\x10", 0),
    (0xE1, b"\x03\x1d\x07\x06\x2e\x2c\x29\x2d\x2e\x2e\x37\x3f\x00\x00\x02\x10", 0),
    (NORON, b"", 10),  # 10.1.14 normal display mode on
)

# ---- rotation tables (madctl, width, height, x_offset, y_offset) ------------------------------

def _rot_st7789(w, h, mw, mh, col0, row0):
    """ST7789 family in portrait native orientation: MADCTL 0x00, 0x60 (MX|MV), 0xC0 (MY|MX), 0xA0 (MY|MV).

    Offsets follow from where the glass sits in frame memory: a mirrored axis counts from the
    memory's far end (e.g. 240x240 in 240x320 memory: row +80 once MY mirrors the rows).
    """
    return (
        (0x00, w, h, col0, row0),
        (MX | MV, h, w, row0, mw - col0 - w),
        (MY | MX, w, h, mw - col0 - w, mh - row0 - h),
        (MY | MV, h, w, mh - row0 - h, col0),
    )


ST7789_MEMORY = (240, 320)  # ST7789VW 8.1: 240 x 320 x 18 bit frame memory
ILI9341_MEMORY = (240, 320)  # ILI9341 7.6: 240 x 320 x 18 bit
ST7735_MEMORY = (132, 162)  # ST7735S 9.1: 132 x 162 x 18 bit (GM = 000)
ST7735_MEMORY_128 = (128, 160)  # ST7735R GM = 011: 128 x 160 resolution


def _variant(controller, glass, memory, rotations, init, bgr, invert, note):
    return {"controller": controller, "glass": glass, "memory": memory, "rotations": rotations,
            "init": init, "bgr": bgr, "invert": invert, "note": note}


VARIANTS = {
    # IPS ST7789 modules need INVON for correct colours; RGB order.
    "st7789_240x240": _variant("st7789", (0, 0, 240, 240), ST7789_MEMORY,
                               _rot_st7789(240, 240, 240, 320, 0, 0), ST7789_INIT, False, True,
                               "1.3/1.54 inch IPS: glass = memory rows 0..239"),
    "st7789_240x320": _variant("st7789", (0, 0, 240, 320), ST7789_MEMORY,
                               _rot_st7789(240, 320, 240, 320, 0, 0), ST7789_INIT, False, True,
                               "2.0/2.4 inch IPS: the whole frame memory"),
    "st7789_135x240": _variant("st7789", (52, 40, 135, 240), ST7789_MEMORY,
                               _rot_st7789(135, 240, 240, 320, 52, 40), ST7789_INIT, False, True,
                               "1.14 inch (TTGO T-Display): centred, col +52 row +40"),
    "st7789_240x280": _variant("st7789", (0, 20, 240, 280), ST7789_MEMORY,
                               _rot_st7789(240, 280, 240, 320, 0, 20), ST7789_INIT, False, True,
                               "1.69 inch rounded: row +20"),
    "st7789_170x320": _variant("st7789", (35, 0, 170, 320), ST7789_MEMORY,
                               _rot_st7789(170, 320, 240, 320, 35, 0), ST7789_INIT, False, True,
                               "1.9 inch: col +35"),
    # ILI9341 modules: BGR colour filter, glass column order mirrored against memory, so portrait
    # is MX|BGR (0x48); rotation 0 here is the 320x240 landscape (MV), then clockwise steps.
    "ili9341_320x240": _variant("ili9341", (0, 0, 240, 320), ILI9341_MEMORY,
                                ((MV, 320, 240, 0, 0), (MY, 240, 320, 0, 0),
                                 (MY | MX | MV, 320, 240, 0, 0), (MX, 240, 320, 0, 0)),
                                ILI9341_INIT, True, False, "2.4/2.8/3.2 inch TN, landscape first"),
    "ili9341_240x320": _variant("ili9341", (0, 0, 240, 320), ILI9341_MEMORY,
                                ((MX, 240, 320, 0, 0), (MV, 320, 240, 0, 0),
                                 (MY, 240, 320, 0, 0), (MY | MX | MV, 320, 240, 0, 0)),
                                ILI9341_INIT, True, False, "the same modules, portrait first"),
    # ST7735(R/S) 1.8 inch 128x160 in 132x162 memory; rotation 0 is MX|MY (Adafruit/Sitronix
    # module convention). "Tab" names are the protective-film colours that tell variants apart.
    "st7735_128x160_red": _variant("st7735", (0, 0, 128, 160), ST7735_MEMORY_128,
                                   ((MX | MY, 128, 160, 0, 0), (MY | MV, 160, 128, 0, 0),
                                    (0x00, 128, 160, 0, 0), (MX | MV, 160, 128, 0, 0)),
                                   ST7735_INIT, True, False,
                                   "red tab: BGR, GM pins strapped for 128x160 memory: no offsets"),
    "st7735_128x160_green": _variant("st7735", (2, 1, 128, 160), ST7735_MEMORY,
                                     ((MX | MY, 128, 160, 2, 1), (MY | MV, 160, 128, 1, 2),
                                      (0x00, 128, 160, 2, 1), (MX | MV, 160, 128, 1, 2)),
                                     ST7735_INIT, True, False, "green tab: BGR, col +2 row +1"),
    "st7735_128x160_black": _variant("st7735", (0, 0, 128, 160), ST7735_MEMORY_128,
                                     ((MX | MY, 128, 160, 0, 0), (MY | MV, 160, 128, 0, 0),
                                      (0x00, 128, 160, 0, 0), (MX | MV, 160, 128, 0, 0)),
                                     ST7735_INIT, False, False,
                                     "black tab: RGB order, 128x160 memory: no offsets"),
    "st7735_80x160": _variant("st7735", (26, 1, 80, 160), ST7735_MEMORY,
                              ((MX | MY, 80, 160, 26, 1), (MY | MV, 160, 80, 1, 26),
                               (0x00, 80, 160, 26, 1), (MX | MV, 160, 80, 1, 26)),
                              ST7735_INIT, True, True, "0.96 inch IPS (ST7735S): INVON, col +26 row +1"),
}

# The variant a board gets when it names only the driver and size.
DEFAULTS = {
    ("st7789", 240, 240): "st7789_240x240",
    ("st7789", 240, 320): "st7789_240x320",
    ("st7789", 135, 240): "st7789_135x240",
    ("st7789", 240, 280): "st7789_240x280",
    ("st7789", 170, 320): "st7789_170x320",
    ("ili9341", 320, 240): "ili9341_320x240",
    ("ili9341", 240, 320): "ili9341_240x320",
    ("st7735", 128, 160): "st7735_128x160_green",
    ("st7735", 80, 160): "st7735_80x160",
}


def find(controller, width, height, name=None):
    """The variant dict for a controller and rotation-0 size (or an explicit variant name)."""
    if name is None:
        name = DEFAULTS.get((controller, width, height))
        if name is None:
            raise ValueError("no %s panel variant of %dx%d; known: %s"
                             % (controller, width, height, ", ".join(sorted(VARIANTS))))
    v = VARIANTS.get(name)
    if v is None or v["controller"] != controller:
        raise ValueError("unknown %s panel variant %r" % (controller, name))
    r0 = v["rotations"][0]
    if (r0[1], r0[2]) != (width, height):
        raise ValueError("variant %s is %dx%d in rotation 0, board says %dx%d"
                         % (name, r0[1], r0[2], width, height))
    return v


def keep_only(variant):
    """Drop every variant's tables but ``variant``'s, and the other controllers' init sequences:
    a device drives one panel, and on a Pico the rest is heap it needs (about 5 KB)."""
    for name in [k for k, v in VARIANTS.items() if v is not variant]:
        del VARIANTS[name]
    g = globals()
    for name in [k for k in g if k.endswith("_INIT") and g[k] is not variant["init"]]:
        del g[name]
