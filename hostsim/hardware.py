"""One simulated microcontroller's peripherals, as the MicroPython stand-ins see them.

Board wiring (hostsim.board) fills this in: buses by id and by clock pin, ADC sources by pin,
UART ends, PWM outputs, the device's filesystem directory, its console and USB stdin/stdout.
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable

from tinygl.hostsim.bus import I2cBus, Nets, SpiBus
from tinygl.hostsim.clock import SimClock

PLATFORMS = {"rp2": ("Raspberry Pi Pico with RP2040", 125_000_000),
             "esp32": ("Generic ESP32S3 module with ESP32S3", 240_000_000)}


class ByteQueue:
    """Bytes waiting to be read by the device (USB CDC or UART receive buffer)."""

    def __init__(self, capacity: int | None = None) -> None:
        self.data = bytearray()
        self.capacity = capacity
        self.overflowed = 0

    def push(self, data: bytes) -> None:
        if self.capacity is not None and len(self.data) + len(data) > self.capacity:
            keep = max(0, self.capacity - len(self.data))
            self.overflowed += len(data) - keep
            data = data[:keep]
        self.data += data

    def take(self, n: int) -> bytes:
        out = bytes(self.data[:n])
        del self.data[:n]
        return out


class DeviceReset(BaseException):
    """machine.reset() in firmware: unwinds to the simulator, which reboots the device."""


class SimulationStopped(BaseException):
    """Raised inside firmware code when a bounded run (SimBoard.run_main) reaches its end time;
    a BaseException so the firmware's own ``except Exception`` does not swallow it."""


class Hardware:
    """The MCU: clock, wires, buses and I/O the stand-in modules bind to."""

    def __init__(self, clock: SimClock, fs_dir: Path, *, platform: str = "rp2", seed: int = 0) -> None:
        if platform not in PLATFORMS:
            raise ValueError(f"unknown platform {platform!r}; known: {sorted(PLATFORMS)}")
        self.clock = clock
        self.fs_dir = Path(fs_dir)
        self.platform = platform
        self.machine_name, self.cpu_hz = PLATFORMS[platform]
        self.seed = seed
        self.nets = Nets()
        self.spi: dict[int, SpiBus] = {}
        self.spi_by_sck: dict[int, SpiBus] = {}
        self.i2c: dict[int, I2cBus] = {}
        self.i2c_by_scl: dict[int, I2cBus] = {}
        self.adc: dict[int, Callable[[], int]] = {}
        self.pwm: dict[int, tuple[int, int]] = {}          # pin -> (freq, duty_u16)
        self.uart_rx: dict[int, ByteQueue] = {}
        self.uart_tx: dict[int, Callable[[bytes], None]] = {}
        self.stdin = ByteQueue()
        self.stdout: Callable[[bytes], None] = lambda data: None
        self.console: list[str] = []
        self.kbd_intr = 3
        self.cpu_us_per_call = 1    # ticks_*() and pin reads cost a little time, so polling loops end
        self.stop_at_us: int | None = None

    def check_stop(self) -> None:
        """Unwind the firmware (SimulationStopped) once a bounded run's end time has passed."""
        if self.stop_at_us is not None and self.clock.now_us >= self.stop_at_us:
            raise SimulationStopped(f"simulated time reached {self.stop_at_us} us")

    def spi_bus(self, bus_id: int, sck: int | None = None) -> SpiBus:
        """The SPI bus with this id (created on first use), also found by its clock pin."""
        bus = self.spi.get(bus_id)
        if bus is None:
            bus = self.spi[bus_id] = SpiBus(self.clock, f"spi{bus_id}")
        if sck is not None:
            self.spi_by_sck[sck] = bus
        return bus

    def i2c_bus(self, bus_id: int, scl: int | None = None) -> I2cBus:
        bus = self.i2c.get(bus_id)
        if bus is None:
            bus = self.i2c[bus_id] = I2cBus(self.clock, f"i2c{bus_id}")
        if scl is not None:
            self.i2c_by_scl[scl] = bus
        return bus

    def release_pins(self) -> None:
        """On MCU reset every GPIO returns to an undriven input."""
        for net in self.nets.values():
            net.drive_mcu(None)
            net.set_pull(None)
