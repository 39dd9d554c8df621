"""Panel driver over the quirk tables of panels.py and any PanelBus: init, rotation, windows, pixels.

One class serves ST7789, ILI9341 and ST7735 (st7789.py etc. only pick the controller); what
differs between them is data in panels.py. Runs on MicroPython and CPython (SpiDisplay).
"""
import struct

try:
    import panels
except ImportError:  # imported as part of the host's firmware package
    from . import panels

try:
    from time import ticks_diff, ticks_ms
except ImportError:  # CPython (SpiDisplay)
    from time import monotonic

    def ticks_ms():
        return int(monotonic() * 1000)

    def ticks_diff(a, b):
        return a - b

FILL_CHUNK = 512  # bytes of preallocated solid-colour pattern streamed by fill()


class Panel:
    """A MIPI-DCS panel: logical size and offsets follow the current rotation's table row."""

    CONTROLLER = None  # set by the per-chip subclasses

    def __init__(self, bus, width, height, rotation=0, variant=None, controller=None):
        self.bus = bus
        self.variant = panels.find(controller or self.CONTROLLER, width, height, variant)
        self.controller = self.variant["controller"]
        self.width = width
        self.height = height
        self.rotation = 0
        self.x_offset = 0
        self.y_offset = 0
        self.asleep = False
        self._toggled = None  # ticks_ms of the last SLPIN/SLPOUT whose 120 ms rule may still apply
        self._start_rotation = rotation
        bgr = panels.BGR if self.variant["bgr"] else 0
        self._madctl = [bytes((row[0] | bgr,)) for row in self.variant["rotations"]]
        self._caset = bytearray(4)
        self._raset = bytearray(4)
        self._cols = self._rows = -1  # CASET/RASET values the chip holds (-1: unknown, after a reset)
        # a bus that sends CASET/RASET/RAMWR in one transfer offers window(); others get three commands
        self._window = getattr(bus, "window", None) or self._window_by_commands
        self._fill = bytearray(FILL_CHUNK)
        self._fill_mv = memoryview(self._fill)
        self._fill_colour = 0  # the pattern buffer starts all zero = black

    def init(self):
        """Reset, run the init table, set inversion and rotation, clear to black, display on."""
        bus = self.bus
        bus.hard_reset()
        self._cols = self._rows = -1
        for cmd, data, delay in self.variant["init"]:
            bus.command(cmd, data)
            if delay:
                bus.sleep_ms(delay)
        bus.command(panels.INVON if self.variant["invert"] else panels.INVOFF)
        self.set_rotation(self._start_rotation)
        self.fill(0, 0, self.width, self.height, 0)
        bus.command(panels.DISPON)
        self.asleep = False
        self._toggled = None  # the table waited its 120 ms after SLPOUT

    def set_rotation(self, rotation):
        """MADCTL for rotation 0..3 and the logical size and offsets that go with it."""
        if not 0 <= rotation <= 3:
            raise ValueError("rotation must be 0..3, got %r" % (rotation,))
        _, w, h, xo, yo = self.variant["rotations"][rotation]
        self.bus.command(panels.MADCTL, self._madctl[rotation])
        self._cols = self._rows = -1
        self.rotation = rotation
        self.width = w
        self.height = h
        self.x_offset = xo
        self.y_offset = yo

    def set_window(self, x, y, w, h):
        """CASET/RASET to the inclusive window (offsets added), then RAMWR: pixels may follow.
        A column or row range the chip already holds is not sent again (the registers keep their
        values until the next CASET/RASET or reset, ST7789VW 9.1.20-21, ILI9341 8.2.20-21)."""
        x0 = x + self.x_offset
        y0 = y + self.y_offset
        cols = (x0 << 16) | (x0 + w - 1)
        rows = (y0 << 16) | (y0 + h - 1)
        caset = raset = None
        if cols != self._cols:
            caset = self._caset
            struct.pack_into(">HH", caset, 0, x0, x0 + w - 1)
            self._cols = cols
        if rows != self._rows:
            raset = self._raset
            struct.pack_into(">HH", raset, 0, y0, y0 + h - 1)
            self._rows = rows
        self._window(caset, raset)

    def _window_by_commands(self, caset, raset):
        """set_window's commands one by one, for a bus without window()."""
        bus = self.bus
        if caset is not None:
            bus.command(panels.CASET, caset)
        if raset is not None:
            bus.command(panels.RASET, raset)
        bus.command(panels.RAMWR)

    def write(self, buf):
        """Stream big-endian RGB565 bytes into the current window (after set_window)."""
        self.bus.write_data(buf)

    def blit(self, x, y, w, h, buf):
        """Write a w*h rectangle of big-endian RGB565 pixels."""
        self.set_window(x, y, w, h)
        self.bus.write_data(buf)

    def fill(self, x, y, w, h, colour):
        """Fill a rectangle with one RGB565 colour from a preallocated pattern chunk."""
        if w <= 0 or h <= 0:
            return
        if colour != self._fill_colour:
            pattern_fill(self._fill, colour)
            self._fill_colour = colour
        self.set_window(x, y, w, h)
        left = w * h * 2
        mv = self._fill_mv
        n = len(self._fill)
        while left >= n:
            self.bus.write_data(mv)
            left -= n
        if left:
            self.bus.write_data(mv[:left])

    def _wait_toggle(self):
        """Wait out the rest of the 120 ms that must separate SLPIN and SLPOUT (ST7789VW 9.1.11,
        9.1.12): the chip ignores a sleep command sent sooner, and the panel would stay dark."""
        if self._toggled is not None:
            # + 1: ticks_ms counts whole milliseconds, so the elapsed time may be 1 ms less
            left = panels.SLEEP_TOGGLE_MS + 1 - ticks_diff(ticks_ms(), self._toggled)
            if left > 0:
                self.bus.sleep_ms(left)

    def sleep(self):
        """DISPOFF, SLPIN and the 5 ms the datasheet wants before the next command; backlight off."""
        self.bus.set_backlight(0)
        if self.asleep:
            return
        self.bus.command(panels.DISPOFF)
        self._wait_toggle()
        self.bus.command(panels.SLPIN)
        self._toggled = ticks_ms()
        self.bus.sleep_ms(panels.SLPIN_WAIT_MS)
        self.asleep = True

    def wake(self, backlight=255):
        """SLPOUT (once 120 ms have passed since SLPIN), the 120 ms wait, DISPON, backlight back."""
        if self.asleep:
            self._wait_toggle()
            self.bus.command(panels.SLPOUT)
            self.bus.sleep_ms(panels.SLPOUT_WAIT_MS)
            self._toggled = None  # SLPOUT_WAIT_MS already is the 120 ms before SLPIN may follow
            self.bus.command(panels.DISPON)
        self.bus.set_backlight(backlight)
        self.asleep = False

    def backlight(self, level):
        self.bus.set_backlight(level)


def pattern_fill(buf, colour):
    """Fill buf (even length) with the big-endian 16-bit colour by doubling copies (each into an
    exact view: MicroPython's slice store would also memmove the rest of the buffer onto itself)."""
    n = len(buf)
    if n < 2:
        return
    buf[0] = (colour >> 8) & 0xFF
    buf[1] = colour & 0xFF
    done = 2
    mv = memoryview(buf)
    while done < n:
        k = done if done * 2 <= n else n - done
        mv[done:done + k][:] = mv[0:k]
        done += k
