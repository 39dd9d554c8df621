"""Stand-in for the ``micropython`` module and the viper pointer builtins (ptr8/ptr16/ptr32).

The code emitters (native, viper) become no-ops, so decorated functions run as plain Python;
ptr8/16/32 index a buffer in 8/16/32-bit little-endian units (RP2040 and ESP32 byte order) and
truncate stored values to their width, as viper stores do.
"""
from __future__ import annotations

import types
from typing import Any, Callable

from tinygl.hostsim.hardware import Hardware


class _Ptr:
    """A viper pointer over a buffer; index i addresses item i of ``width`` bytes."""

    fmt = "B"
    mask = 0xFF
    signed_bits = 0

    def __init__(self, buf: Any) -> None:
        mv = memoryview(buf).cast("B")
        if self.fmt != "B":
            usable = len(mv) - len(mv) % (self.mask.bit_length() // 8)
            mv = mv[:usable].cast(self.fmt)
        self._mv = mv

    def __getitem__(self, i: int) -> int:
        v = self._mv[i]
        if self.signed_bits and v >> (self.signed_bits - 1):
            return v - (1 << self.signed_bits)
        return v

    def __setitem__(self, i: int, v: int) -> None:
        self._mv[i] = int(v) & self.mask

    def __len__(self) -> int:
        return len(self._mv)


class ptr8(_Ptr):
    pass


class ptr16(_Ptr):
    fmt, mask = "H", 0xFFFF


class ptr32(_Ptr):
    fmt, mask, signed_bits = "I", 0xFFFFFFFF, 32       # a viper int is a signed machine word


class uint(int):
    """The viper ``uint`` annotation name."""


def make_module(hw: Hardware) -> types.ModuleType:
    """A ``micropython`` module for the device ``hw``."""
    m = types.ModuleType("micropython")

    def const(x: Any) -> Any:
        return x

    def _emitter(fn: Callable) -> Callable:
        return fn

    def asm_thumb(fn: Callable) -> Callable:
        def unavailable(*_a: Any, **_k: Any) -> Any:
            raise NotImplementedError(f"{fn.__name__}: @micropython.asm_thumb cannot run under hostsim")
        return unavailable

    def kbd_intr(chr: int) -> None:
        hw.kbd_intr = chr

    def schedule(fn: Callable[[Any], None], arg: Any) -> None:
        hw.clock.call_later(0, lambda: fn(arg), isr=False)

    m.const = const
    m.native = m.viper = _emitter
    m.asm_thumb = asm_thumb
    m.kbd_intr = kbd_intr
    m.schedule = schedule
    m.alloc_emergency_exception_buf = lambda size: None
    m.opt_level = lambda level=None: 0 if level is None else None
    m.mem_info = lambda verbose=None: hw.console.append("mem_info (hostsim: no heap model)")
    m.qstr_info = lambda verbose=None: None
    m.stack_use = lambda: 0
    m.heap_lock = lambda: 0
    m.heap_unlock = lambda: 0
    m.heap_locked = lambda: 0
    return m


VIPER_BUILTINS = {"ptr8": ptr8, "ptr16": ptr16, "ptr32": ptr32, "uint": uint}
