"""XPT2046 / ADS7843 resistive touch controller on SPI: raw 12-bit X, Y and pressure.

Each conversion is 24 clocks: the control byte, one busy clock, 12 result bits MSB first and
three zeros (datasheet Figure 12), so the reading is ((b1 << 8) | b2) >> 3 of the two reply
bytes. (Reading it as "(b1 << 4) | (b2 >> 4)" would drop the busy clock and halve every value.)
Shares the SPI bus with the panel (own chip select): each reading re-clocks the bus to the
touch controller's ~2 MHz and restores the panel's rate afterwards. PENIRQ (active low) skips
the SPI transaction when nobody touches. Filtering: the first conversion
after switching channel is discarded, then the two closest of three are averaged.
The constants and ``best_two_average`` are shared with the Raspberry Pi's touch reader
(tinygl/display/pi_touch.py), so ``machine`` is imported only by the class that needs it.
"""

# Control bytes (XPT2046 datasheet table 5/6): start bit, channel, 12-bit, differential, PD=00
# (power down between conversions, PENIRQ enabled).
CMD_X = 0xD0
CMD_Y = 0x90
CMD_Z1 = 0xB0
CMD_Z2 = 0xC0
Z_THRESHOLD = 400  # pressure z = Z1 + 4095 - Z2 above this counts as a touch
SPI_BAUDRATE = 2_000_000  # datasheet: 125 kHz conversion clock -> DCLK up to ~2.5 MHz


def best_two_average(a, b, c):
    """Average of the two closest of three readings (rejects one outlier)."""
    ab = abs(a - b)
    bc = abs(b - c)
    ca = abs(c - a)
    if ab <= bc and ab <= ca:
        return (a + b) >> 1
    if bc <= ca:
        return (b + c) >> 1
    return (c + a) >> 1


class XPT2046:
    """read() -> (raw_x, raw_y, z) while touched, else None."""

    def __init__(self, spi, cs, irq=None, restore_baudrate=None, threshold=Z_THRESHOLD):
        import machine
        self.spi = spi
        self.cs = machine.Pin(cs, machine.Pin.OUT, value=1)
        self.irq = machine.Pin(irq, machine.Pin.IN) if irq is not None else None
        self.restore_baudrate = restore_baudrate
        self.threshold = threshold
        self._tx = bytearray(3)
        self._rx = bytearray(3)

    def _conv(self, cmd):
        self._tx[0] = cmd
        self.spi.write_readinto(self._tx, self._rx)
        return ((self._rx[1] << 8) | self._rx[2]) >> 3

    def _axis(self, cmd):
        self._conv(cmd)  # first conversion after the mux switches is unsettled: discard
        return best_two_average(self._conv(cmd), self._conv(cmd), self._conv(cmd))

    def read(self):
        if self.irq is not None and self.irq.value():
            return None  # PENIRQ high: no touch
        self.spi.init(baudrate=SPI_BAUDRATE)
        self.cs.value(0)
        try:
            z = self._conv(CMD_Z1) + 4095 - self._conv(CMD_Z2)
            if z < self.threshold:
                return None
            x = self._axis(CMD_X)
            y = self._axis(CMD_Y)
            # re-check pressure: a release during the conversions gives garbage X/Y
            if self._conv(CMD_Z1) + 4095 - self._conv(CMD_Z2) < self.threshold:
                return None
            return x, y, z
        finally:
            self.cs.value(1)
            if self.restore_baudrate is not None:
                self.spi.init(baudrate=self.restore_baudrate)
