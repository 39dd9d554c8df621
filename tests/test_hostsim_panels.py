"""Panel controller models against the datasheet rules (MIPI DCS command set, MADCTL, waits, reset)."""
import numpy as np
import pytest

from tinygl.hostsim import panels as P
from tinygl.hostsim.bus import Nets, SpiBus
from tinygl.hostsim.clock import SimClock


class Rig:
    """A panel on an SPI bus driven byte by byte, the way a driver does it."""

    def __init__(self, variant="st7789_240x240"):
        self.clock = SimClock()
        nets = Nets()
        self.cs, self.dc, self.rst = nets["cs"], nets["dc"], nets["rst"]
        self.cs.drive_mcu(1)
        self.rst.drive_mcu(1)
        self.bus = SpiBus(self.clock)
        self.bus.baudrate = 40_000_000
        self.panel = P.Panel(variant, self.clock, self.dc, self.rst)
        self.bus.attach(self.panel, self.cs)

    def cmd(self, c, data=b""):
        self.cs.drive_mcu(0)
        self.dc.drive_mcu(0)
        self.bus.transfer(bytes([c]))
        if data:
            self.dc.drive_mcu(1)
            self.bus.transfer(bytes(data))
        self.cs.drive_mcu(1)

    def data(self, data):
        self.cs.drive_mcu(0)
        self.dc.drive_mcu(1)
        self.bus.transfer(bytes(data))
        self.cs.drive_mcu(1)

    def init(self, madctl=0, invert=True):
        self.clock.advance(120_000)
        self.cmd(P.SLPOUT)
        self.clock.advance(5_000)
        self.cmd(P.COLMOD, [0x55])
        self.cmd(P.MADCTL, [madctl])
        self.cmd(P.INVON if invert else P.INVOFF)
        self.cmd(P.DISPON)

    def window(self, x0, y0, x1, y1):
        self.cmd(P.CASET, [x0 >> 8, x0 & 255, x1 >> 8, x1 & 255])
        self.cmd(P.RASET, [y0 >> 8, y0 & 255, y1 >> 8, y1 & 255])

    def blit(self, x, y, img):
        h, w = img.shape
        self.window(x, y, x + w - 1, y + h - 1)
        self.cmd(P.RAMWR, img.astype(">u2").tobytes())


def rgb666(v565):
    """Hand conversion of one RGB565 value to the GRAM's 18-bit form (LSB of R/B copies the MSB)."""
    r, g, b = v565 >> 11, (v565 >> 5) & 63, v565 & 31
    return ((r << 1 | r >> 4) << 12) | (g << 6) | (b << 1 | b >> 4)


def pattern(h, w, seed=1):
    return np.random.default_rng(seed).integers(0, 65536, size=(h, w), dtype=np.uint16)


def test_window_wraps_to_its_start():
    rig = Rig()
    rig.init()
    rig.window(10, 20, 12, 21)                 # 3 x 2, inclusive
    vals = [0x1111 * (i + 1) for i in range(8)]
    rig.cmd(P.RAMWR, b"".join(v.to_bytes(2, "big") for v in vals))
    g = rig.panel.gram
    # Pixels 6 and 7 wrap onto the first two cells of the window.
    assert g[20, 10] == rgb666(vals[6]) and g[20, 11] == rgb666(vals[7])
    assert g[20, 12] == rgb666(vals[2])
    assert [g[21, c] for c in (10, 11, 12)] == [rgb666(v) for v in vals[3:6]]


def test_ramwrc_continues_and_ramwr_restarts():
    rig = Rig()
    rig.init()
    rig.window(0, 0, 3, 0)
    rig.cmd(P.RAMWR, bytes([0x00, 0x01, 0x00, 0x02]))
    rig.cmd(P.NOP)
    rig.cmd(P.RAMWRC, bytes([0x00, 0x03]))
    rig.data(bytes([0x00]))                    # a pixel split across two transfers
    rig.data(bytes([0x04]))
    g = rig.panel.gram
    assert [int(g[0, c]) for c in range(4)] == [rgb666(v) for v in (1, 2, 3, 4)]
    rig.cmd(P.RAMWR, bytes([0xFF, 0xFF]))
    assert g[0, 0] == rgb666(0xFFFF) and g[0, 1] == rgb666(2)


# Hand-derived GRAM (column, row) of logical counter (c=5, r=7) on a 240x320 ST7789 for each
# MV/MX/MY: MV exchanges column and row, MX mirrors the column (239 - .), MY the row (319 - .).
MADCTL_CASES = [
    (0x00, (5, 7)), (P.MY, (5, 312)), (P.MX, (234, 7)), (P.MX | P.MY, (234, 312)),
    (P.MV, (7, 5)), (P.MV | P.MY, (7, 314)), (P.MV | P.MX, (232, 5)), (P.MV | P.MX | P.MY, (232, 314)),
]


@pytest.mark.parametrize("madctl,expect", MADCTL_CASES)
def test_madctl_address_mapping_all_eight(madctl, expect):
    rig = Rig("st7789_240x320")
    rig.init(madctl)
    rig.panel.gram[:] = 0
    rig.blit(5, 7, np.array([[0xF800]], dtype=np.uint16))
    rows, cols = np.nonzero(rig.panel.gram)
    assert (int(cols[0]), int(rows[0])) == expect and len(rows) == 1


@pytest.mark.parametrize("madctl", [m for m, _ in MADCTL_CASES])
def test_madctl_row_fill_direction(madctl):
    """Consecutive pixels advance the column counter: along GRAM x without MV, along GRAM y with MV."""
    rig = Rig("st7789_240x320")
    rig.init(madctl)
    rig.panel.gram[:] = 0
    rig.blit(0, 0, np.array([[0x0001, 0x0002]], dtype=np.uint16))
    first = np.argwhere(rig.panel.gram == rgb666(1))[0]
    second = np.argwhere(rig.panel.gram == rgb666(2))[0]
    step = tuple(int(v) for v in second - first)      # (row, col)
    if madctl & P.MV:
        assert step == ((-1 if madctl & P.MY else 1), 0)
    else:
        assert step == (0, (-1 if madctl & P.MX else 1))


# Rotation tables (madctl, width, height, x_offset, y_offset) from the common drivers' tables.
ROT_240 = [(0x00, 240, 240, 0, 0), (0x60, 240, 240, 0, 0), (0xC0, 240, 240, 0, 80), (0xA0, 240, 240, 80, 0)]
ROT_135 = [(0x00, 135, 240, 52, 40), (0x60, 240, 135, 40, 53), (0xC0, 135, 240, 53, 40), (0xA0, 240, 135, 40, 52)]


@pytest.mark.parametrize("variant,table", [("st7789_240x240", ROT_240), ("st7789_135x240", ROT_135)])
@pytest.mark.parametrize("rot", range(4))
def test_rotation_offsets_show_the_image_upright(variant, table, rot):
    madctl, w, h, xo, yo = table[rot]
    rig = Rig(variant)
    rig.init(madctl)
    img = pattern(h, w, seed=rot)
    rig.blit(xo, yo, img)
    assert rig.panel.orientation() == rot
    np.testing.assert_array_equal(rig.panel.visible(), img)
    # A wrong offset leaves a band of power-on noise: the glass no longer equals the image.
    rig2 = Rig(variant)
    rig2.init(madctl)
    rig2.blit(0, 0, img)
    if (xo, yo) != (0, 0):
        assert not np.array_equal(rig2.panel.visible(), img)


def test_screen_to_glass_matches_rot90():
    glass = np.arange(6 * 4).reshape(4, 6)     # H=4, W=6
    for k in range(4):
        screen = np.rot90(glass, k)
        for sy in range(screen.shape[0]):
            for sx in range(screen.shape[1]):
                gx, gy = P.screen_to_glass(sx, sy, k, 6, 4)
                assert glass[int(gy), int(gx)] == screen[sy, sx]


def test_ips_inversion_and_bgr_filter():
    rig = Rig("st7789_240x240")
    rig.init(invert=False)
    rig.blit(0, 0, np.full((1, 1), 0xF800, dtype=np.uint16))
    assert rig.panel.visible()[0, 0] == 0x07FF             # IPS glass without INVON: complement
    rig.cmd(P.INVON)
    assert rig.panel.visible()[0, 0] == 0xF800
    ili = Rig("ili9341_320x240")
    ili.init(madctl=P.MX | P.BGR, invert=False)
    ili.blit(0, 0, np.full((1, 1), 0xF800, dtype=np.uint16))
    assert ili.panel.orientation() == 0
    assert ili.panel.visible()[0, 0] == 0xF800
    ili.cmd(P.MADCTL, [P.MX])                               # RGB order on a BGR filter: red shows blue
    assert ili.panel.visible()[0, 0] == 0x001F


def test_display_off_and_sleep_show_black():
    rig = Rig()
    rig.init()
    rig.blit(0, 0, np.full((240, 240), 0xFFFF, dtype=np.uint16))
    assert rig.panel.visible().min() == 0xFFFF
    rig.cmd(P.DISPOFF)
    assert rig.panel.visible().max() == 0
    rig.cmd(P.DISPON)
    rig.clock.advance(120_000)
    rig.cmd(P.SLPIN)
    assert rig.panel.visible().max() == 0


def test_commands_inside_wait_windows_are_ignored_and_logged():
    rig = Rig()
    rig.clock.advance(200_000)
    rig.cmd(P.SWRESET)
    rig.clock.advance(1_000)
    rig.cmd(P.MADCTL, [0x60])                  # 1 ms after SWRESET: ignored with its parameter
    assert rig.panel.madctl == 0
    assert rig.panel.log.ignored[-1][1] == P.MADCTL
    rig.clock.advance(5_000)
    rig.cmd(P.MADCTL, [0x60])
    assert rig.panel.madctl == 0x60
    rig.cmd(P.SLPOUT)                          # 6 ms after reset: SLPOUT needs 120 ms
    assert rig.panel.sleeping and rig.panel.log.ignored[-1][1] == P.SLPOUT
    rig.clock.advance(120_000)
    rig.cmd(P.SLPOUT)
    assert not rig.panel.sleeping
    rig.cmd(P.DISPON)                          # inside the 5 ms after SLPOUT
    assert not rig.panel.display_on
    rig.clock.advance(5_000)
    rig.cmd(P.SLPIN)                           # SLPIN 5 ms after SLPOUT: needs 120 ms
    assert not rig.panel.sleeping
    rig.clock.advance(120_000)
    rig.cmd(P.SLPIN)
    assert rig.panel.sleeping


def test_reset_pin():
    rig = Rig()
    rig.init(madctl=0x60)
    rig.rst.drive_mcu(0)
    rig.clock.advance(2)
    rig.rst.drive_mcu(1)                       # 2 us glitch: filtered
    assert rig.panel.madctl == 0x60 and not rig.panel.sleeping
    rig.rst.drive_mcu(0)
    rig.clock.advance(20)
    rig.cmd(P.MADCTL, [0x20])                  # held in reset: ignored
    rig.rst.drive_mcu(1)
    assert rig.panel.madctl == 0 and rig.panel.sleeping and not rig.panel.display_on
    rig.cmd(P.MADCTL, [0x20])                  # inside 5 ms after reset
    assert rig.panel.madctl == 0
    rig.clock.advance(5_000)
    rig.cmd(P.MADCTL, [0x20])
    assert rig.panel.madctl == 0x20


def test_colmod_18_and_12_bit():
    rig = Rig()
    rig.init()
    rig.cmd(P.COLMOD, [0x66])
    rig.window(0, 0, 1, 0)
    rig.cmd(P.RAMWR, bytes([0xFC, 0x00, 0x00, 0x00, 0x00, 0xFC]))   # red, blue at 6 bits each
    assert list(rig.panel.visible()[0, :2]) == [0xF800, 0x001F]
    rig.cmd(P.COLMOD, [0x53])
    rig.window(0, 0, 1, 0)
    rig.cmd(P.RAMWR, bytes([0x0F, 0x00, 0xF0]))
    # 12 bit: nibbles R1 G1 | B1 R2 | G2 B2 -> (0, 15, 0), (0, 15, 0): 4-bit 15 expands to 6-bit 63.
    assert list(rig.panel.visible()[0, :2]) == [0x07E0, 0x07E0]


def test_rddid_read_back():
    rig = Rig()
    rig.init()
    rig.cs.drive_mcu(0)
    rig.dc.drive_mcu(0)
    rig.bus.transfer(bytes([P.RDDID]))
    rig.dc.drive_mcu(1)
    raw = int.from_bytes(rig.bus.transfer(bytes(4)), "big")
    rig.cs.drive_mcu(1)
    assert (raw >> 7) & 0xFFFFFF == 0x858552     # one dummy clock, then ID1 ID2 ID3 (ST7789V 9.1.3)


def test_unknown_variant_is_a_clear_error():
    with pytest.raises(ValueError, match="known"):
        P.Panel("st7789_1x1", SimClock(), Nets()["dc"])
    assert P.variant_for("st7789", 135, 240) == "st7789_135x240"
    with pytest.raises(ValueError):
        P.variant_for("ili9341", 128, 160)


# Rotation 0 of every module variant: (variant, MADCTL, INVON?, x_offset, y_offset, width, height),
# offsets from the module tables (240x280 row +20, 170x320 col +35) and the common module tables
# (ILI9341 portrait is MX|BGR; ST7735 green tab MX|MY|BGR at (2, 1); 0.96" ST7735S IPS at (26, 1)).
ROT0 = [
    ("st7789_240x320", 0x00, True, 0, 0, 240, 320),
    ("st7789_240x280", 0x00, True, 0, 20, 240, 280),
    ("st7789_170x320", 0x00, True, 35, 0, 170, 320),
    ("ili9341_320x240", P.MX | P.BGR, False, 0, 0, 240, 320),
    ("st7735_128x160_green", P.MX | P.MY | P.BGR, False, 2, 1, 128, 160),
    ("st7735_80x160", P.MX | P.MY | P.BGR, True, 26, 1, 80, 160),
    ("ili9341_240x320", P.MX | P.BGR, False, 0, 0, 240, 320),
    ("st7735_128x160_red", P.MX | P.MY | P.BGR, False, 0, 0, 128, 160),     # 128x160 memory: no offsets
    ("st7735_128x160_black", P.MX | P.MY, False, 0, 0, 128, 160),           # RGB filter
]


@pytest.mark.parametrize("variant,madctl,inv,xo,yo,w,h", ROT0)
def test_every_variant_upright_with_its_offsets(variant, madctl, inv, xo, yo, w, h):
    rig = Rig(variant)
    rig.init(madctl, invert=inv)
    img = pattern(h, w, seed=9)
    rig.blit(xo, yo, img)
    assert rig.panel.orientation() == 0
    np.testing.assert_array_equal(rig.panel.visible(), img)


from hypothesis import given, settings, strategies as st  # noqa: E402


@settings(max_examples=40, deadline=None)
@given(x0=st.integers(0, 239), y0=st.integers(0, 319), w=st.integers(1, 16), h=st.integers(1, 16),
       madctl=st.sampled_from([m for m, _ in MADCTL_CASES]), n=st.integers(1, 600),
       cuts=st.lists(st.integers(0, 1200), max_size=6), seed=st.integers(0, 1000))
def test_ramwr_matches_a_pixel_by_pixel_reference(x0, y0, w, h, madctl, n, cuts, seed):
    """Any window, any MADCTL, any byte chunking: GRAM equals a naive one-pixel-at-a-time model
    (counter runs column-fastest inside the inclusive window and wraps to its start)."""
    rig = Rig("st7789_240x320")
    rig.init(madctl)
    cols, rows = (320, 240) if madctl & P.MV else (240, 320)      # counter ranges with MV
    x0, y0 = x0 % cols, y0 % rows
    x1, y1 = min(x0 + w - 1, cols - 1), min(y0 + h - 1, rows - 1)
    vals = np.random.default_rng(seed).integers(0, 65536, size=n, dtype=np.uint16)
    data = vals.astype(">u2").tobytes()
    expect = rig.panel.gram.copy()
    c, r = x0, y0
    for v in vals:
        pc, pr = (r, c) if madctl & P.MV else (c, r)
        pc = 239 - pc if madctl & P.MX else pc
        pr = 319 - pr if madctl & P.MY else pr
        expect[pr, pc] = rgb666(int(v))
        c += 1
        if c > x1:
            c, r = x0, r + 1
            if r > y1:
                r = y0
    rig.window(x0, y0, x1, y1)
    rig.cmd(P.RAMWR)
    edges = sorted({0, len(data), *[k % (len(data) + 1) for k in cuts]})
    for a, b in zip(edges, edges[1:]):
        rig.data(data[a:b])
    np.testing.assert_array_equal(rig.panel.gram, expect)
