"""Stand-in for MicroPython's ``machine`` module, bound to one simulated device's ``Hardware``.

``make_module(hw)`` returns a fresh module object whose Pin, SPI, SoftSPI, I2C, SoftI2C, ADC,
UART, Timer and PWM classes act on that device's nets, buses and clock, with the call
signatures of MicroPython 1.2x (docs.micropython.org, "machine" library reference).
"""
from __future__ import annotations

import types
from typing import Any, Callable

from tinygl.hostsim.bus import I2cBus, SpiBus
from tinygl.hostsim.hardware import DeviceReset, Hardware


def _pin_id(pin: Any) -> Any:
    """Pin objects, ints, and "GPn"/"n" strings name the same GPIO."""
    if hasattr(pin, "id"):
        return pin.id
    if isinstance(pin, str):
        s = pin.upper()
        if s.startswith("GP") and s[2:].isdigit():
            return int(s[2:])
        if s.isdigit():
            return int(s)
    return pin


def make_module(hw: Hardware) -> types.ModuleType:
    """A ``machine`` module for the device ``hw``."""
    m = types.ModuleType("machine")
    clock = hw.clock

    class Pin:
        IN, OUT, OPEN_DRAIN, ALT = 0, 1, 2, 3
        PULL_UP, PULL_DOWN = 1, 2
        IRQ_FALLING, IRQ_RISING = 4, 8
        LOW, HIGH = 0, 1

        def __init__(self, id: Any, mode: int = -1, pull: int = -1, *, value: int | None = None,
                     drive: int | None = None, alt: int | None = None) -> None:
            self.id = _pin_id(id)
            self.net = hw.nets[self.id]
            self._mode = Pin.IN
            self._irq_fn: Callable[[int], None] | None = None
            self.init(mode, pull, value=value)

        def init(self, mode: int = -1, pull: int = -1, *, value: int | None = None, **_kw: Any) -> None:
            if mode != -1:
                self._mode = mode
            if pull != -1:
                self.net.set_pull({Pin.PULL_UP: 1, Pin.PULL_DOWN: 0}.get(pull) if pull is not None else None)
            if self._mode == Pin.OUT:
                level = value if value is not None else (self.net.mcu if self.net.mcu is not None else 0)
                self.net.drive_mcu(1 if level else 0)
            elif self._mode == Pin.OPEN_DRAIN:
                self.net.drive_mcu(0 if (value is not None and not value) else None)
            elif mode != -1:
                self.net.drive_mcu(None)

        def value(self, x: Any = None) -> int | None:
            if x is None:
                clock.advance(hw.cpu_us_per_call)
                return self.net.level()
            if self._mode == Pin.OPEN_DRAIN:
                self.net.drive_mcu(None if x else 0)
            elif self._mode == Pin.OUT:
                self.net.drive_mcu(1 if x else 0)
            return None

        __call__ = value

        def on(self) -> None:
            self.value(1)

        def off(self) -> None:
            self.value(0)

        high, low = on, off

        def toggle(self) -> None:
            self.value(0 if self.net.level() else 1)

        def mode(self, mode: int | None = None) -> int | None:
            if mode is None:
                return self._mode
            self.init(mode)
            return None

        def irq(self, handler: Callable[["Pin"], None] | None = None, trigger: int = 12, *,
                priority: int = 1, wake: Any = None, hard: bool = False) -> Any:
            if self._irq_fn is not None:
                self.net.unwatch(self._irq_fn)
                self._irq_fn = None
            if handler is not None:
                def on_change(level: int) -> None:
                    if (level == 0 and trigger & Pin.IRQ_FALLING) or (level == 1 and trigger & Pin.IRQ_RISING):
                        handler(self)
                self._irq_fn = on_change
                self.net.watch(on_change)
            return None

        def __repr__(self) -> str:
            return f"Pin({self.id})"

    def _find_spi(id: Any, sck: Any) -> SpiBus:
        if sck is not None and _pin_id(sck) in hw.spi_by_sck:
            return hw.spi_by_sck[_pin_id(sck)]
        if isinstance(id, int) and id in hw.spi:
            return hw.spi[id]
        raise ValueError(f"SPI({id!r}) with sck={sck!r}: no such bus on this board")

    class SPI:
        MSB, LSB = 0, 1
        CONTROLLER = MASTER = 0

        def __init__(self, id: Any = -1, baudrate: int = 1_000_000, *, polarity: int = 0, phase: int = 0,
                     bits: int = 8, firstbit: int = 0, sck: Any = None, mosi: Any = None, miso: Any = None,
                     **_kw: Any) -> None:
            self.bus = _find_spi(id, sck)
            self.init(baudrate=baudrate, polarity=polarity, phase=phase, bits=bits, firstbit=firstbit)

        def init(self, baudrate: int | None = None, *, polarity: int = 0, phase: int = 0, bits: int = 8,
                 firstbit: int = 0, **_kw: Any) -> None:
            if baudrate is not None:
                self.bus.baudrate = int(baudrate)
            if bits != 8 or firstbit != 0:
                raise ValueError("hostsim SPI models 8-bit MSB-first transfers only")
            self.polarity, self.phase = polarity, phase

        def deinit(self) -> None:
            pass

        def write(self, buf: Any) -> None:
            self.bus.transfer(bytes(buf))

        def read(self, nbytes: int, write: int = 0) -> bytes:
            return self.bus.transfer(bytes([write]) * nbytes)

        def readinto(self, buf: Any, write: int = 0) -> None:
            mv = memoryview(buf).cast("B")
            mv[:] = self.bus.transfer(bytes([write]) * len(mv))

        def write_readinto(self, write_buf: Any, read_buf: Any) -> None:
            out = memoryview(read_buf).cast("B")
            data = bytes(write_buf)
            if len(out) != len(data):
                raise ValueError("buffers must be the same length")
            out[:] = self.bus.transfer(data)

    class SoftSPI(SPI):
        def __init__(self, baudrate: int = 500_000, *, polarity: int = 0, phase: int = 0, bits: int = 8,
                     firstbit: int = 0, sck: Any = None, mosi: Any = None, miso: Any = None) -> None:
            super().__init__(-1, baudrate, polarity=polarity, phase=phase, bits=bits, firstbit=firstbit,
                             sck=sck, mosi=mosi, miso=miso)

    def _find_i2c(id: Any, scl: Any) -> I2cBus:
        if scl is not None and _pin_id(scl) in hw.i2c_by_scl:
            return hw.i2c_by_scl[_pin_id(scl)]
        if isinstance(id, int) and id in hw.i2c:
            return hw.i2c[id]
        raise ValueError(f"I2C({id!r}) with scl={scl!r}: no such bus on this board")

    class I2C:
        def __init__(self, id: Any = -1, *, scl: Any = None, sda: Any = None, freq: int = 400_000,
                     timeout: int = 50_000, **_kw: Any) -> None:
            self.bus = _find_i2c(id, scl)
            self.bus.freq = int(freq)

        def init(self, *, freq: int | None = None, **_kw: Any) -> None:
            if freq:
                self.bus.freq = int(freq)

        def deinit(self) -> None:
            pass

        def scan(self) -> list[int]:
            return self.bus.scan()

        def writeto(self, addr: int, buf: Any, stop: bool = True) -> int:
            data = bytes(buf)
            self.bus.write(addr, data)
            return len(data)

        def writevto(self, addr: int, vector: Any, stop: bool = True) -> int:
            return self.writeto(addr, b"".join(bytes(v) for v in vector), stop)

        def readfrom(self, addr: int, nbytes: int, stop: bool = True) -> bytes:
            return self.bus.read(addr, nbytes)

        def readfrom_into(self, addr: int, buf: Any, stop: bool = True) -> None:
            mv = memoryview(buf).cast("B")
            mv[:] = self.bus.read(addr, len(mv))

        def writeto_mem(self, addr: int, memaddr: int, buf: Any, *, addrsize: int = 8) -> None:
            self.bus.write(addr, memaddr.to_bytes(addrsize // 8, "big") + bytes(buf))

        def readfrom_mem(self, addr: int, memaddr: int, nbytes: int, *, addrsize: int = 8) -> bytes:
            self.bus.write(addr, memaddr.to_bytes(addrsize // 8, "big"))
            return self.bus.read(addr, nbytes)

        def readfrom_mem_into(self, addr: int, memaddr: int, buf: Any, *, addrsize: int = 8) -> None:
            mv = memoryview(buf).cast("B")
            mv[:] = self.readfrom_mem(addr, memaddr, len(mv), addrsize=addrsize)

    class SoftI2C(I2C):
        def __init__(self, scl: Any, sda: Any, *, freq: int = 400_000, timeout: int = 50_000) -> None:
            super().__init__(-1, scl=scl, sda=sda, freq=freq, timeout=timeout)

    class ADC:
        ATTN_0DB, ATTN_2_5DB, ATTN_6DB, ATTN_11DB = 0, 1, 2, 3
        WIDTH_9BIT, WIDTH_10BIT, WIDTH_11BIT, WIDTH_12BIT = 0, 1, 2, 3

        def __init__(self, pin: Any, *, atten: int | None = None) -> None:
            pid = _pin_id(pin)
            if pid not in hw.adc and isinstance(pid, int) and 26 + pid in hw.adc and not hasattr(pin, "id"):
                pid = 26 + pid                # rp2: ADC(0..3) are channels on GP26..GP29
            if pid not in hw.adc:
                raise ValueError(f"ADC on pin {pid!r}: nothing analog is wired there")
            self._read = hw.adc[pid]

        def read_u16(self) -> int:
            clock.advance(2)                  # a conversion takes about 2 us
            return self._read()

        def read(self) -> int:
            return self.read_u16() >> 4

        def read_uv(self) -> int:
            return self.read_u16() * 3_300_000 // 65535

        def atten(self, value: int) -> None:
            pass

        def width(self, value: int) -> None:
            pass

    class UART:
        def __init__(self, id: int, baudrate: int = 115200, bits: int = 8, parity: Any = None, stop: int = 1,
                     *, tx: Any = None, rx: Any = None, rxbuf: int = 256, timeout: int = 0, **_kw: Any) -> None:
            if id not in hw.uart_rx:
                raise ValueError(f"UART({id}) is not wired on this board")
            self.id, self.baudrate = id, baudrate
            self.rxq = hw.uart_rx[id]
            self.rxq.capacity = rxbuf
            self._tx = hw.uart_tx[id]

        def init(self, baudrate: int | None = None, **_kw: Any) -> None:
            if baudrate:
                self.baudrate = baudrate

        def deinit(self) -> None:
            pass

        def any(self) -> int:
            clock.advance(hw.cpu_us_per_call)
            return len(self.rxq.data)

        def read(self, nbytes: int | None = None) -> bytes | None:
            n = len(self.rxq.data) if nbytes is None else nbytes
            out = self.rxq.take(n)
            return out or None

        def readinto(self, buf: Any, nbytes: int | None = None) -> int | None:
            mv = memoryview(buf).cast("B")
            out = self.rxq.take(len(mv) if nbytes is None else nbytes)
            mv[:len(out)] = out
            return len(out) or None

        def readline(self) -> bytes | None:
            i = self.rxq.data.find(b"\n")
            return self.read(i + 1 if i >= 0 else None)

        def write(self, buf: Any) -> int:
            data = bytes(buf)
            clock.advance(len(data) * 10 * 1e6 / self.baudrate)
            self._tx(data)
            return len(data)

        def flush(self) -> None:
            pass

        def txdone(self) -> bool:
            return True

    class Timer:
        ONE_SHOT, PERIODIC = 0, 1

        def __init__(self, id: int = -1, **kw: Any) -> None:
            self._handle: int | None = None
            if kw:
                self.init(**kw)

        def init(self, *, mode: int = 1, freq: float = -1, period: int = -1, callback: Any = None,
                 tick_hz: int = 1000) -> None:
            self.deinit()
            us = 1e6 / freq if freq > 0 else period * 1e6 / tick_hz
            if us <= 0 or callback is None:
                return
            def fire() -> None:
                if mode == Timer.PERIODIC:
                    self._handle = clock.call_later(us, fire)
                callback(self)
            self._handle = clock.call_later(us, fire)

        def deinit(self) -> None:
            if self._handle is not None:
                clock.cancel(self._handle)
                self._handle = None

    class PWM:
        def __init__(self, dest: Any, *, freq: int = 1000, duty_u16: int = 0, **_kw: Any) -> None:
            self.pin = _pin_id(dest)
            self._freq, self._duty = freq, duty_u16
            self._apply()

        def _apply(self) -> None:
            hw.pwm[self.pin] = (self._freq, self._duty)

        def init(self, *, freq: int | None = None, duty_u16: int | None = None, **_kw: Any) -> None:
            if freq is not None:
                self._freq = freq
            if duty_u16 is not None:
                self._duty = duty_u16
            self._apply()

        def freq(self, value: int | None = None) -> int | None:
            if value is None:
                return self._freq
            self._freq = int(value)
            self._apply()
            return None

        def duty_u16(self, value: int | None = None) -> int | None:
            if value is None:
                return self._duty
            if not 0 <= value <= 65535:
                raise ValueError("duty_u16 must be 0..65535")
            self._duty = int(value)
            self._apply()
            return None

        def duty_ns(self, value: int | None = None) -> int | None:
            period_ns = 1e9 / self._freq
            if value is None:
                return int(self._duty * period_ns / 65535)
            return self.duty_u16(int(min(65535, value * 65535 / period_ns)))

        def deinit(self) -> None:
            hw.pwm.pop(self.pin, None)

    def freq(hz: int | None = None) -> int | None:
        if hz is None:
            return hw.cpu_hz
        hw.cpu_hz = int(hz)
        return None

    def reset() -> None:
        raise DeviceReset("machine.reset()")

    def unique_id() -> bytes:
        return (0xE660_0000_0000_0000 | hw.seed & 0xFFFF_FFFF).to_bytes(8, "big")

    def idle() -> None:
        clock.advance(100)

    def lightsleep(ms: int | None = None) -> None:
        clock.advance((ms or 0) * 1000)

    def disable_irq() -> int:
        return 0

    def enable_irq(state: int = 0) -> None:
        pass

    def reset_cause() -> int:
        return 1

    for name, obj in list(locals().items()):
        if name not in ("m", "hw", "clock", "name", "obj") and not name.startswith("_"):
            setattr(m, name, obj)
    m.PWRON_RESET, m.HARD_RESET, m.WDT_RESET, m.SOFT_RESET = 1, 2, 3, 5
    m.soft_reset = reset
    m.deepsleep = lightsleep
    return m
