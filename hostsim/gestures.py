"""Scripted touch gestures (tap, drag, long press) in screen coordinates, on the simulated clock.

Screen coordinates are pixels of what a person sees: the glass turned so the current image is
upright (``to_glass`` maps them to native glass pixels, evaluated when each step happens, so a
rotation change in between is honoured).
"""
from __future__ import annotations

from typing import Callable

from tinygl.hostsim.clock import SimClock
from tinygl.hostsim.touch import TouchSurface

ToGlass = Callable[[float, float], tuple[float, float]]


class Gestures:
    """Schedules finger movements on a ``TouchSurface``; each method returns its end time in us."""

    def __init__(self, clock: SimClock, surface: TouchSurface, to_glass: ToGlass | None = None) -> None:
        self.clock, self.surface = clock, surface
        self.to_glass = to_glass or (lambda x, y: (x, y))

    def _at(self, at_ms: float | None) -> int:
        return self.clock.now_us if at_ms is None else int(at_ms * 1000)

    def _press(self, x: float, y: float, pressure: float) -> None:
        self.surface.press(*self.to_glass(x, y), pressure)

    def _move(self, x: float, y: float) -> None:
        self.surface.move(*self.to_glass(x, y))

    def tap(self, x: float, y: float, *, at_ms: float | None = None, hold_ms: float = 80,
            pressure: float = 0.6) -> int:
        t = self._at(at_ms)
        self.clock.call_at(t, lambda: self._press(x, y, pressure))
        end = t + int(hold_ms * 1000)
        self.clock.call_at(end, self.surface.release)
        return end

    def long_press(self, x: float, y: float, *, at_ms: float | None = None, hold_ms: float = 1200) -> int:
        return self.tap(x, y, at_ms=at_ms, hold_ms=hold_ms)

    def drag(self, x0: float, y0: float, x1: float, y1: float, *, at_ms: float | None = None,
             duration_ms: float = 300, step_ms: float = 10, pressure: float = 0.6) -> int:
        t = self._at(at_ms)
        steps = max(1, int(round(duration_ms / step_ms)))
        self.clock.call_at(t, lambda: self._press(x0, y0, pressure))
        for i in range(1, steps + 1):
            f = i / steps
            x, y = x0 + (x1 - x0) * f, y0 + (y1 - y0) * f
            self.clock.call_at(t + int(i * step_ms * 1000), lambda x=x, y=y: self._move(x, y))
        end = t + int(steps * step_ms * 1000) + 1
        self.clock.call_at(end, self.surface.release)
        return end
