"""Stand-in for MicroPython's ``select`` (poll/ipoll on the device's stdin and UARTs)."""
from __future__ import annotations

import types
from typing import Any

from tinygl.hostsim.hardware import Hardware

POLLIN, POLLOUT, POLLERR, POLLHUP = 1, 4, 8, 16


def make_module(hw: Hardware) -> types.ModuleType:
    m = types.ModuleType("select")

    def readable(obj: Any) -> bool:
        if hasattr(obj, "any"):
            return bool(obj.any())
        return bool(hw.stdin.data)

    class Poll:
        def __init__(self) -> None:
            self.objs: dict[int, tuple[Any, int]] = {}

        def register(self, obj: Any, eventmask: int = POLLIN | POLLOUT) -> None:
            self.objs[id(obj)] = (obj, eventmask)

        def unregister(self, obj: Any) -> None:
            self.objs.pop(id(obj), None)

        def modify(self, obj: Any, eventmask: int) -> None:
            self.register(obj, eventmask)

        def _ready(self) -> list[tuple[Any, int]]:
            out = []
            for obj, mask in self.objs.values():
                ev = (POLLIN if mask & POLLIN and readable(obj) else 0) | (mask & POLLOUT)
                if ev:
                    out.append((obj, ev))
            return out

        def poll(self, timeout: int = -1) -> list[tuple[Any, int]]:
            hw.clock.advance(hw.cpu_us_per_call)
            hw.check_stop()
            ready = self._ready()
            waited = 0
            while not ready and (timeout < 0 or waited < timeout):
                hw.clock.advance(1000)
                hw.check_stop()
                waited += 1
                ready = self._ready()
                if timeout < 0 and waited > 5000:
                    break
            return ready

        def ipoll(self, timeout: int = -1, flags: int = 0) -> Any:
            return iter(self.poll(timeout))

    m.poll = Poll
    m.POLLIN, m.POLLOUT, m.POLLERR, m.POLLHUP = POLLIN, POLLOUT, POLLERR, POLLHUP
    return m
