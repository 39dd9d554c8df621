"""Stand-in for the Linux ``spidev`` module (py-spidev 3.x API) on simulated SPI buses.

``SpiDev().open(bus, device)`` reaches the bus registered with ``attach(bus, device, spi_bus,
cs_net)`` (hostsim.pi.SimPi does that); each write/xfer asserts that device's chip select for
one kernel message, as /dev/spidevB.D does. Limits follow py-spidev: writebytes/xfer/xfer2 refuse
more than ``BUFSIZ`` bytes (OverflowError), writebytes2/xfer3 split into BUFSIZ blocks (one
message, one CS assertion, per block), xfer/xfer2 return the input's type, xfer3 a tuple.
"""
from __future__ import annotations

import errno
from typing import Any, Iterable

from tinygl.hostsim.bus import Net, SpiBus

BUFSIZ = 4096           # /sys/module/spidev/parameters/bufsiz default
_DEVICES: dict[tuple[int, int], tuple[SpiBus, Net]] = {}


def attach(bus: int, device: int, spi: SpiBus, cs: Net) -> None:
    """Make /dev/spidev<bus>.<device> reach ``spi`` with chip select ``cs``."""
    _DEVICES[(bus, device)] = (spi, cs)


def detach_all() -> None:
    _DEVICES.clear()


def _as_bytes(values: Any) -> bytes:
    try:
        seq = list(values)
    except TypeError:
        raise TypeError("Empty argument list.") from None
    if not seq:
        raise TypeError("Empty argument list.")
    for v in seq:
        if not isinstance(v, int):
            raise TypeError(f"Non-Int/Long value in arguments: {v!r}.")
    return bytes(v & 0xFF for v in seq)


class SpiDev:
    """One opened /dev/spidevB.D."""

    def __init__(self, bus: int | None = None, device: int | None = None) -> None:
        self._dev: tuple[SpiBus, Net] | None = None
        self._mode = 0
        self._bits = 0
        self._speed = 0
        self.cshigh = self.lsbfirst = self.threewire = self.loop = self.no_cs = self.read0 = False
        if bus is not None:
            self.open(bus, device if device is not None else 0)

    def open(self, bus: int, device: int) -> None:
        key = (int(bus), int(device))
        if key not in _DEVICES:
            raise FileNotFoundError(errno.ENOENT, "No such file or directory", f"/dev/spidev{bus}.{device}")
        self._dev = _DEVICES[key]
        self._mode, self._bits, self._speed = 0, 8, 125_000_000

    def open_path(self, path: str) -> None:
        name = str(path).rsplit("spidev", 1)[-1]
        bus, _, dev = name.partition(".")
        if not (bus.isdigit() and dev.isdigit()):
            raise FileNotFoundError(errno.ENOENT, "No such file or directory", path)
        self.open(int(bus), int(dev))

    def close(self) -> None:
        self._dev = None
        self._mode = self._bits = self._speed = 0

    def fileno(self) -> int:
        return -1 if self._dev is None else 100

    def _check(self) -> tuple[SpiBus, Net]:
        if self._dev is None:
            raise OSError(errno.EBADF, "Bad file descriptor")
        return self._dev

    @property
    def mode(self) -> int:
        return self._mode

    @mode.setter
    def mode(self, value: int) -> None:
        if not isinstance(value, int):
            raise TypeError("The mode attribute must be an integer")
        if not 0 <= value <= 3:
            raise TypeError("The mode attribute must be an integerbetween 0 and 3.")
        self._check()
        self._mode = value

    @property
    def bits_per_word(self) -> int:
        return self._bits

    @bits_per_word.setter
    def bits_per_word(self, value: int) -> None:
        if not isinstance(value, int):
            raise TypeError("The bits_per_word attribute must be an integer")
        if not 8 <= value <= 32:
            raise TypeError("invalid bits_per_word (8 to 32)")
        self._check()
        self._bits = value

    @property
    def max_speed_hz(self) -> int:
        return self._speed

    @max_speed_hz.setter
    def max_speed_hz(self, value: int) -> None:
        if not isinstance(value, int):
            raise TypeError("The max_speed_hz attribute must be an integer")
        self._check()
        self._speed = value

    def _message(self, data: bytes, speed_hz: int = 0) -> bytes:
        """One kernel SPI message: CS asserted for its duration."""
        spi, cs = self._check()
        if self._bits != 8:
            raise OSError(errno.EINVAL, "hostsim models 8-bit words only")
        if not self.no_cs:
            cs.drive_mcu(0)
        try:
            return spi.transfer(data, baudrate=speed_hz or self._speed)
        finally:
            if not self.no_cs:
                cs.drive_mcu(1)

    def readbytes(self, n: int) -> list[int]:
        n = min(max(1, int(n)), BUFSIZ)
        return list(self._message(bytes(n)))

    def writebytes(self, values: Iterable[int]) -> None:
        data = _as_bytes(values)
        if len(data) > BUFSIZ:
            raise OverflowError(f"Argument list size exceeds {BUFSIZ} bytes.")
        self._message(data)

    def writebytes2(self, values: Any) -> None:
        try:
            data = memoryview(values).cast("B").tobytes()
        except TypeError:
            data = _as_bytes(values)
        if not data:
            raise TypeError("Empty argument list.")
        for i in range(0, len(data), BUFSIZ):
            self._message(data[i:i + BUFSIZ])

    def _xfer(self, values: Any, speed_hz: int) -> Any:
        data = _as_bytes(values)
        if len(data) > BUFSIZ:
            raise OverflowError(f"Argument list size exceeds {BUFSIZ} bytes.")
        out = list(self._message(data, speed_hz))
        return tuple(out) if isinstance(values, tuple) else out

    def xfer(self, values: Any, speed_hz: int = 0, delay_usecs: int = 0, bits_per_word: int = 0) -> Any:
        return self._xfer(values, speed_hz)

    def xfer2(self, values: Any, speed_hz: int = 0, delay_usecs: int = 0, bits_per_word: int = 0) -> Any:
        return self._xfer(values, speed_hz)

    def xfer3(self, values: Any, speed_hz: int = 0, delay_usecs: int = 0, bits_per_word: int = 0) -> tuple:
        data = _as_bytes(values)
        out = b"".join(self._message(data[i:i + BUFSIZ], speed_hz) for i in range(0, len(data), BUFSIZ))
        return tuple(out)

    def __enter__(self) -> "SpiDev":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
