"""Simulated wires and buses: GPIO nets, an SPI bus with chip selects, an I2C bus with addresses.

Chips plug into these; the ``machine``/``spidev``/``gpiod`` stand-ins drive them. A net's level
is what the MCU drives if its pin is an output, else what a chip drives, else the pull.
"""
from __future__ import annotations

import errno
from typing import Callable, Protocol

from tinygl.hostsim.clock import SimClock


class Net:
    """One wire: MCU drive, external (chip) drive, the MCU's pull, a resistor on the board;
    watchers hear every level change."""

    def __init__(self, name: str = "", pull: int | None = None) -> None:
        self.name = name
        self.mcu: int | None = None
        self.ext: int | None = None
        self.pull = pull
        self.board_pull: int | None = None
        self._watchers: list[Callable[[int], None]] = []
        self._level = self._compute()

    def _compute(self) -> int:
        for v in (self.mcu, self.ext, self.pull, self.board_pull):
            if v is not None:
                return 1 if v else 0
        return 0

    def level(self) -> int:
        return self._level

    def watch(self, fn: Callable[[int], None]) -> None:
        self._watchers.append(fn)

    def unwatch(self, fn: Callable[[int], None]) -> None:
        if fn in self._watchers:
            self._watchers.remove(fn)

    def drive_mcu(self, level: int | None) -> None:
        self.mcu = level
        self._update()

    def drive_ext(self, level: int | None) -> None:
        self.ext = level
        self._update()

    def set_pull(self, pull: int | None) -> None:
        self.pull = pull
        self._update()

    def set_board_pull(self, pull: int | None) -> None:
        """A pull resistor on the module (e.g. on a panel's RST line)."""
        self.board_pull = pull
        self._update()


    def _update(self) -> None:
        new = self._compute()
        if new != self._level:
            self._level = new
            for fn in list(self._watchers):
                fn(new)


class Nets:
    """The board's wires by GPIO number (created on first use)."""

    def __init__(self) -> None:
        self._nets: dict[object, Net] = {}

    def __getitem__(self, key: object) -> Net:
        if key not in self._nets:
            self._nets[key] = Net(str(key))
        return self._nets[key]

    def __contains__(self, key: object) -> bool:
        return key in self._nets

    def values(self) -> list[Net]:
        return list(self._nets.values())


class SpiChip(Protocol):
    """What an SPI chip implements: CS edges and full-duplex byte transfers. ``sck_hz`` is set
    by the bus to the clock rate of the transfer in progress (chips that care may look)."""

    max_hz: int
    sck_hz: int

    def select(self) -> None: ...
    def deselect(self) -> None: ...
    def transfer(self, mosi: bytes) -> bytes: ...


class SpiBus:
    """One SPI bus: bytes reach every chip whose CS net is low; transfers take bus time on the clock."""

    def __init__(self, clock: SimClock, name: str = "spi") -> None:
        self.clock = clock
        self.name = name
        self.baudrate = 1_000_000
        self.chips: list[tuple[SpiChip, Net]] = []
        self.log: list[str] = []
        self.bytes_moved = 0

    def attach(self, chip: SpiChip, cs: Net) -> None:
        """Wire ``chip`` with chip select ``cs`` (active low)."""
        self.chips.append((chip, cs))
        cs.watch(lambda level, c=chip: c.deselect() if level else c.select())

    def selected(self) -> list[SpiChip]:
        return [chip for chip, cs in self.chips if cs.level() == 0]

    def transfer(self, mosi: bytes, baudrate: int | None = None) -> bytes:
        """Clock ``mosi`` out; returns MISO (0xFF where no chip drives it: the line idles high)."""
        baud = int(baudrate or self.baudrate)
        chips = self.selected()
        miso = b"\xff" * len(mosi)
        if len(chips) > 1:
            self.log.append(f"{self.name}: {len(chips)} chips selected at once")
        for chip in chips:
            if baud > chip.max_hz * 1.5:
                self.log.append(f"{self.name}: {baud} Hz exceeds {type(chip).__name__} limit {chip.max_hz} Hz")
            chip.sck_hz = baud
            out = chip.transfer(bytes(mosi))
            # Open-drain-like contention model: a 0 from any selected chip wins.
            miso = out if len(chips) == 1 else (int.from_bytes(miso, "big") & int.from_bytes(out, "big")).to_bytes(
                len(mosi), "big")
        self.bytes_moved += len(mosi)
        self.clock.advance(len(mosi) * 8 * 1e6 / baud)
        return miso


class I2cChip(Protocol):
    """What an I2C chip implements; returning None/False is a NAK."""

    def i2c_write(self, data: bytes) -> bool: ...
    def i2c_read(self, n: int) -> bytes | None: ...


class I2cBus:
    """One I2C bus; a NAK raises OSError(ENODEV) as MicroPython's machine.I2C does."""

    def __init__(self, clock: SimClock, name: str = "i2c") -> None:
        self.clock = clock
        self.name = name
        self.freq = 400_000
        self.chips: dict[int, I2cChip] = {}

    def attach(self, addr: int, chip: I2cChip) -> None:
        self.chips[int(addr)] = chip

    def _time(self, nbytes: int) -> None:
        # 9 clocks per byte plus the address byte and start/stop.
        self.clock.advance((nbytes + 1) * 9 * 1e6 / self.freq + 2)

    def write(self, addr: int, data: bytes) -> None:
        chip = self.chips.get(addr)
        self._time(len(data))
        if chip is None or not chip.i2c_write(bytes(data)):
            raise OSError(errno.ENODEV, "I2C NAK")

    def read(self, addr: int, n: int) -> bytes:
        chip = self.chips.get(addr)
        self._time(n)
        out = chip.i2c_read(n) if chip is not None else None
        if out is None:
            raise OSError(errno.ENODEV, "I2C NAK")
        return bytes(out)

    def scan(self) -> list[int]:
        found = []
        for addr in sorted(self.chips):
            if self.chips[addr].i2c_write(b""):
                found.append(addr)
        return found
