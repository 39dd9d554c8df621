"""Analog joystick (two ADC channels) and push buttons whose contacts bounce, on the simulated clock."""
from __future__ import annotations

import random

from tinygl.hostsim.bus import Net
from tinygl.hostsim.clock import SimClock


class Joystick:
    """A two-axis potentiometer stick. ``set(x, y)`` with x, y in -1..1 (right/down positive);
    ``read_u16(axis)`` returns what machine.ADC.read_u16 would: a 12-bit conversion scaled to 16
    bits (as rp2 does), with the stick's off-centre rest position and seeded noise."""

    def __init__(self, *, seed: int = 0, centre: tuple[float, float] = (0.512, 0.489),
                 noise_lsb12: int = 3, invert_y: bool = False) -> None:
        self.x = self.y = 0.0
        self.centre = centre
        self.noise = noise_lsb12
        self.invert_y = invert_y
        self._rng = random.Random(seed)

    def set(self, x: float, y: float) -> None:
        self.x, self.y = max(-1.0, min(1.0, float(x))), max(-1.0, min(1.0, float(y)))

    def read12(self, axis: int) -> int:
        d = self.x if axis == 0 else (-self.y if self.invert_y else self.y)
        c = self.centre[axis]
        frac = c + d * (c if d < 0 else 1.0 - c)          # full travel reaches both rails
        v = int(round(frac * 4095)) + self._rng.randint(-self.noise, self.noise)
        return min(max(v, 0), 4095)

    def read_u16(self, axis: int) -> int:
        v = self.read12(axis)
        return (v << 4) | (v >> 8)


class Button:
    """A push button from a pulled-up pin to ground. ``press``/``release`` schedule the contact's
    bounce: a few seeded random make/break transitions within ``bounce_us`` before it settles."""

    def __init__(self, clock: SimClock, net: Net, *, seed: int = 0, bounce_us: int = 4_000) -> None:
        self.clock, self.net = clock, net
        self.bounce_us = bounce_us
        self._rng = random.Random(seed)
        self.closed = False
        self.transitions = 0

    def _schedule(self, closed: bool, at_us: int) -> int:
        n = self._rng.randint(1, 3) * 2            # chatter pairs, then the final settled state
        times = sorted(self._rng.randint(1, self.bounce_us) for _ in range(n))
        state = closed
        self.clock.call_at(at_us, lambda c=closed: self._drive(c))
        for dt in times:
            state = not state
            self.clock.call_at(at_us + dt, lambda c=state: self._drive(c))
        self.clock.call_at(at_us + self.bounce_us + 1, lambda c=closed: self._drive(c, final=True))
        return at_us + self.bounce_us + 1

    def _drive(self, closed: bool, final: bool = False) -> None:
        if final:
            self.closed = closed
        self.transitions += 1
        self.net.drive_ext(0 if closed else None)

    def press(self, at_us: int | None = None) -> int:
        """Close the contact at ``at_us`` (default now); returns when it has settled."""
        return self._schedule(True, self.clock.now_us if at_us is None else at_us)

    def release(self, at_us: int | None = None) -> int:
        return self._schedule(False, self.clock.now_us if at_us is None else at_us)

    def click(self, hold_ms: float = 120, at_us: int | None = None) -> int:
        """Press, hold, release; returns the settle time of the release."""
        t = self.press(at_us)
        return self.release(t + int(hold_ms * 1000))
