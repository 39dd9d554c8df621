"""The device's byte link to the host: USB CDC through sys.stdin/stdout, or a machine.UART.

USB: ``micropython.kbd_intr(-1)`` so a 0x03 byte in binary data is not Ctrl-C, ``select.poll``
to learn that bytes are waiting, then a read of exactly the bytes the parser wants (on rp2
``sys.stdin.buffer`` has no non-blocking partial read: asking for more could wait forever).
``readinto`` reads them straight into the parser's buffer (Device.receive): no bytes object per
packet, so no copy and less garbage to collect beside a shadow frame.
Nothing else in the firmware may print: stdout *is* the link.
"""
import select
import sys

import micropython

UART_RXBUF = 16384  # holds a full window of max-size packets while the panel is being drawn
IDLE_WAIT_MS = 1  # an idle loop waits this long for bytes instead of spinning


class UsbLink:
    def __init__(self):
        micropython.kbd_intr(-1)
        self.inp = sys.stdin.buffer
        self.out = sys.stdout.buffer
        self.poll = select.poll()
        self.poll.register(sys.stdin, select.POLLIN)

    def read(self, want):
        """want bytes if any are waiting (they follow in the same packet), else b"" after at
        most IDLE_WAIT_MS."""
        if not self.poll.poll(IDLE_WAIT_MS):
            return b""
        return self.inp.read(want) or b""

    def readinto(self, mv):
        """Fill the memoryview mv if any bytes are waiting (the rest follow in the same packet),
        else 0 after at most IDLE_WAIT_MS: read without allocating the bytes."""
        if not self.poll.poll(IDLE_WAIT_MS):
            return 0
        return self.inp.readinto(mv) or 0

    def write(self, data):
        self.out.write(data)


class UartLink:
    def __init__(self, cfg):
        import machine
        self.uart = machine.UART(cfg.get("id", 0), baudrate=cfg.get("baud", 921600),
                                 tx=machine.Pin(cfg["tx"]), rx=machine.Pin(cfg["rx"]),
                                 rxbuf=cfg.get("rxbuf", UART_RXBUF), timeout=0)

    def read(self, want):
        """Whatever the UART has buffered (want is only a hint here: reads never block)."""
        n = self.uart.any()
        if not n:
            return b""
        return self.uart.read(n) or b""

    def readinto(self, mv):
        """Whatever the UART has buffered, up to len(mv), into mv (never blocks)."""
        n = self.uart.any()
        if not n:
            return 0
        return self.uart.readinto(mv if n >= len(mv) else mv[:n]) or 0

    def write(self, data):
        self.uart.write(data)


def open_link(cfg):
    """The link a board's "link" entry describes."""
    kind = cfg.get("kind", "usb")
    if kind == "usb":
        return UsbLink()
    if kind == "uart":
        return UartLink(cfg)
    raise ValueError("unknown link kind %r" % (kind,))
