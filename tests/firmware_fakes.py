"""Small local stand-ins for MicroPython's machine/micropython/time/gc, and a loader that runs the
unmodified firmware files under CPython with them (independent of hostsim, so the firmware's
byte-level behaviour is checked against the datasheet rules and tglwire's reference codec).

The fake SPI records what the panel would see: ("C", byte, ms) for a command byte (D/C low while
the panel's CS is low) and ("D", bytes, ms) for data; `commands()` groups that into
(command, parameter/pixel bytes, ms) triples.
"""
from __future__ import annotations

import builtins
import types
from pathlib import Path

FIRMWARE = Path(__file__).resolve().parent.parent / "firmware"


class Clock:
    def __init__(self) -> None:
        self.ms = 0


def make_time(clock: Clock) -> types.ModuleType:
    t = types.ModuleType("time")
    t.ticks_ms = lambda: clock.ms & 0x3FFFFFFF
    t.ticks_diff = lambda a, b: ((a - b + 0x20000000) & 0x3FFFFFFF) - 0x20000000
    t.ticks_add = lambda a, b: (a + b) & 0x3FFFFFFF

    def sleep_ms(ms: int) -> None:
        clock.ms += int(ms)

    t.sleep_ms = sleep_ms
    t.sleep_us = lambda us: None
    return t


def make_micropython() -> types.ModuleType:
    m = types.ModuleType("micropython")
    m.const = lambda x: x
    m.native = lambda f: f
    m.viper = lambda f: f
    m.kbd_intr = lambda c: None
    return m


def make_gc() -> types.ModuleType:
    """MicroPython's gc.collect, a no-op here: CPython frees the firmware's buffers by reference counting, and a
    real collection of a test worker's heap (every compiled kernel's objects) took seconds per call."""
    m = types.ModuleType("gc")
    m.collect = lambda: None
    return m


class Board:
    """The fake hardware of one device: pin levels, SPI traffic, ADC values, I2C registers."""

    def __init__(self, panel_cs: int, panel_dc: int) -> None:
        self.levels: dict[int, int] = {}
        self.inputs: dict[int, int] = {}  # pin -> level the outside world drives (buttons, IRQs)
        self.adc: dict[int, int] = {}
        self.panel_cs = panel_cs
        self.panel_dc = panel_dc
        self.traffic: list[tuple[str, object]] = []
        self.spi_inits: list[dict] = []
        self.spi_reply = None  # callable(tx bytes) -> rx bytes for write_readinto (touch chips)
        self.i2c_regs: dict[tuple[int, int], bytes] = {}
        self.i2c_fail = False
        self.clock = Clock()
        self.pin_log: list[tuple[int, int, int]] = []  # (pin, level, ms) of every output write

    def commands(self) -> list[tuple[int, bytes, int]]:
        out: list[tuple[int, bytearray, int]] = []
        for kind, val, ms in self.traffic:
            if kind == "C":
                out.append((val, bytearray(), ms))
            elif out:
                out[-1][1].extend(val)
        self.traffic.clear()
        return [(c, bytes(d), ms) for c, d, ms in out]


def make_machine(board: Board) -> types.ModuleType:
    m = types.ModuleType("machine")

    class Pin:
        IN, OUT, PULL_UP = 0, 1, 2

        def __init__(self, num, mode=IN, pull=None, value=None):
            self.num = num
            self.mode = mode
            if value is not None:
                self.value(value)

        def value(self, v=None):
            if v is None:
                if self.mode == Pin.OUT:
                    return board.levels.get(self.num, 0)
                return board.inputs.get(self.num, 1)
            board.levels[self.num] = 1 if v else 0
            board.pin_log.append((self.num, board.levels[self.num], board.clock.ms))

    class SPI:
        def __init__(self, id, **kw):
            self.id = id
            board.spi_inits.append(dict(kw))

        def init(self, **kw):
            board.spi_inits.append(dict(kw))

        def write(self, buf):
            if board.levels.get(board.panel_cs, 1) == 0:
                if board.levels.get(board.panel_dc, 1) == 0:
                    for b in bytes(buf):
                        board.traffic.append(("C", b, board.clock.ms))
                else:
                    board.traffic.append(("D", bytes(buf), board.clock.ms))

        def write_readinto(self, tx, rx):
            reply = board.spi_reply(bytes(tx)) if board.spi_reply else bytes(len(tx))
            rx[:] = reply

    class I2C:
        def __init__(self, id, **kw):
            self.id = id

        def readfrom_mem_into(self, addr, reg, buf):
            if board.i2c_fail:
                raise OSError(19)
            data = board.i2c_regs.get((addr, reg), bytes(len(buf)))
            buf[:] = data[:len(buf)]

        def readfrom_mem(self, addr, reg, n):
            b = bytearray(n)
            self.readfrom_mem_into(addr, reg, b)
            return bytes(b)

    class ADC:
        def __init__(self, pin):
            self.num = pin.num

        def read_u16(self):
            return board.adc.get(self.num, 32768)

    m.Pin, m.SPI, m.I2C, m.ADC = Pin, SPI, I2C, ADC
    return m


class Firmware:
    """A fresh copy of the firmware modules bound to one fake board (like a device's filesystem)."""

    def __init__(self, board: Board, cwd: Path | None = None, stubs: dict | None = None) -> None:
        self.board = board
        self.clock = board.clock
        self.cwd = cwd
        self.stubs = {"machine": make_machine(board), "micropython": make_micropython(),
                      "time": make_time(self.clock), "gc": make_gc()}
        self.stubs.update(stubs or {})
        self.modules: dict[str, types.ModuleType] = {}
        self.builtins = dict(vars(builtins))
        self.builtins["__import__"] = self._import
        if cwd is not None:
            real_open = builtins.open
            self.builtins["open"] = lambda p, *a, **k: real_open(Path(cwd) / p, *a, **k)

    def _load(self, name: str, path: Path, package: bool = False) -> types.ModuleType:
        mod = types.ModuleType(name)
        mod.__file__ = str(path)
        if package:
            mod.__path__ = [str(path.parent)]
        mod.__dict__["__builtins__"] = self.builtins
        self.modules[name] = mod
        exec(compile(path.read_text(), str(path), "exec"), mod.__dict__)
        return mod

    def module(self, name: str) -> types.ModuleType:
        if name in self.modules:
            return self.modules[name]
        parts = name.split(".")
        if len(parts) == 2:
            pkg = self.module(parts[0])
            sub = self._load(name, FIRMWARE / parts[0] / (parts[1] + ".py"))
            setattr(pkg, parts[1], sub)
            return sub
        if (FIRMWARE / name / "__init__.py").exists():
            return self._load(name, FIRMWARE / name / "__init__.py", package=True)
        path = FIRMWARE / (name + ".py")
        if not path.exists():
            raise ImportError("no firmware module %r" % name)
        return self._load(name, path)

    def _import(self, name, globals=None, locals=None, fromlist=(), level=0):
        if level:
            raise ImportError("relative import not used on the device")
        root = name.split(".")[0]
        if root in self.stubs:
            return self.stubs[root]
        if (FIRMWARE / (root + ".py")).exists() or (FIRMWARE / root).is_dir():
            mod = self.module(name)
            for sub in fromlist or ():
                if hasattr(mod, "__path__") and (FIRMWARE / root / (sub + ".py")).exists():
                    self.module(name + "." + sub)
            return mod if fromlist else self.module(root)
        return builtins.__import__(name, globals, locals, fromlist, level)


def decode_in_chunks(expand, src: bytes, state, chunk: int) -> bytes:
    """Everything a firmware decoder's ``expand`` produces from ``state``, through a ``chunk``-byte buffer."""
    buf = bytearray(chunk)
    out = bytearray()
    while True:
        n = expand(src, memoryview(buf), state)
        if not n:
            return bytes(out)
        out += buf[:n]
