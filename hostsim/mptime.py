"""Stand-in for MicroPython's ``time``/``utime`` on the device's simulated clock.

ticks_ms/us wrap at 2**30 like most ports (TICKS_PERIOD, py/mphal.h); ticks_diff/ticks_add do
the modular arithmetic. Reading ticks costs ``hw.cpu_us_per_call`` so busy-wait loops end.
"""
from __future__ import annotations

import calendar
import time as _host_time
import types

from tinygl.hostsim.hardware import Hardware

TICKS_PERIOD = 1 << 30
TICKS_MAX = TICKS_PERIOD - 1
TICKS_HALF = TICKS_PERIOD // 2
EPOCH_2000 = 946684800     # MicroPython's epoch on bare-metal ports is 2000-01-01


def ticks_add(t: int, delta: int) -> int:
    return (t + delta) & TICKS_MAX


def ticks_diff(a: int, b: int) -> int:
    return ((a - b + TICKS_HALF) & TICKS_MAX) - TICKS_HALF


def make_module(hw: Hardware, *, start_epoch: int = 0) -> types.ModuleType:
    """A ``time`` module for the device ``hw``; ``time()`` counts from ``start_epoch`` (2000 epoch)."""
    m = types.ModuleType("time")
    clock = hw.clock

    def _now_us() -> int:
        clock.advance(hw.cpu_us_per_call)
        hw.check_stop()
        return clock.now_us

    def sleep_us(us: int) -> None:
        if us > 0:
            clock.advance(us)
        hw.check_stop()

    m.ticks_ms = lambda: (_now_us() // 1000) & TICKS_MAX
    m.ticks_us = lambda: _now_us() & TICKS_MAX
    m.ticks_cpu = m.ticks_us
    m.ticks_add = ticks_add
    m.ticks_diff = ticks_diff
    m.sleep_us = sleep_us
    m.sleep_ms = lambda ms: sleep_us(int(ms) * 1000)
    m.sleep = lambda s: sleep_us(int(round(s * 1e6)))
    m.time = lambda: start_epoch + clock.now_us // 1_000_000
    m.time_ns = lambda: (start_epoch * 1_000_000 + clock.now_us) * 1000
    m.gmtime = lambda secs=None: _host_time.gmtime(EPOCH_2000 + (m.time() if secs is None else secs))[:8]
    m.localtime = m.gmtime
    m.mktime = lambda t: calendar.timegm(tuple(t[:6]) + (0, 0, 0)) - EPOCH_2000
    return m
