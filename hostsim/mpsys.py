"""Stand-in for MicroPython's ``sys``: stdin/stdout carry the USB CDC link of the simulated device."""
from __future__ import annotations

import traceback
import types
from typing import Any

from tinygl.hostsim.hardware import Hardware


class _StdinBuffer:
    """``sys.stdin.buffer``: reads bytes the host sent. MicroPython's read(n) blocks until n bytes
    came; here it lets simulated time pass (1 ms steps, up to ``hw``'s patience) waiting for them."""

    def __init__(self, hw: Hardware) -> None:
        self.hw = hw
        self.patience_us = 5_000_000

    def _wait(self, n: int) -> None:
        deadline = self.hw.clock.now_us + self.patience_us
        while len(self.hw.stdin.data) < n and self.hw.clock.now_us < deadline:
            self.hw.clock.advance(1000)
            self.hw.check_stop()

    def read(self, n: int = -1) -> bytes:
        if n is None or n < 0:
            return self.hw.stdin.take(len(self.hw.stdin.data))
        self._wait(n)
        return self.hw.stdin.take(n)

    def readinto(self, buf: Any, n: int | None = None) -> int:
        mv = memoryview(buf).cast("B")
        want = len(mv) if n is None else n
        data = self.read(want)
        mv[:len(data)] = data
        return len(data)


class _Stdin:
    def __init__(self, hw: Hardware) -> None:
        self.buffer = _StdinBuffer(hw)
        self.hw = hw

    def read(self, n: int = -1) -> str:
        return self.buffer.read(n).decode("utf-8", "replace")

    def any(self) -> int:
        return len(self.hw.stdin.data)


class _StdoutBuffer:
    def __init__(self, hw: Hardware) -> None:
        self.hw = hw

    def write(self, data: Any) -> int:
        b = bytes(data)
        self.hw.stdout(b)
        return len(b)

    def flush(self) -> None:
        pass


class _Stdout:
    """``sys.stdout``: on USB boards this *is* the link, so text printed here reaches the host."""

    def __init__(self, hw: Hardware) -> None:
        self.hw = hw
        self.buffer = _StdoutBuffer(hw)

    def write(self, s: str) -> int:
        self.hw.console.append(s)
        return self.buffer.write(s.encode("utf-8"))

    def flush(self) -> None:
        pass


class _Console:
    """``sys.stderr``: collected in ``hw.console`` (MicroPython sends it to the REPL too)."""

    def __init__(self, hw: Hardware) -> None:
        self.hw = hw

    def write(self, s: str) -> int:
        self.hw.console.append(s)
        return len(s)

    def flush(self) -> None:
        pass


def make_module(hw: Hardware, modules: dict[str, Any]) -> types.ModuleType:
    """A ``sys`` module for the device; ``modules`` is that device's own sys.modules."""
    m = types.ModuleType("sys")
    m.stdin, m.stdout, m.stderr = _Stdin(hw), _Stdout(hw), _Console(hw)
    m.platform = hw.platform
    m.byteorder = "little"
    m.maxsize = (1 << 31) - 1
    m.version = "3.4.0; MicroPython v1.23.0 (hostsim)"
    m.version_info = (3, 4, 0)
    m.implementation = types.SimpleNamespace(name="micropython", version=(1, 23, 0, ""),
                                             _machine=hw.machine_name, _mpy=0x2006)
    m.modules = modules
    m.path = ["", "/lib"]
    m.argv = []

    def exit(code: int = 0) -> None:
        raise SystemExit(code)

    def print_exception(exc: BaseException, file: Any = None) -> None:
        (file or m.stderr).write("".join(traceback.format_exception(type(exc), exc, exc.__traceback__)))

    m.exit = exit
    m.print_exception = print_exception
    m.atexit = lambda fn: None
    return m
