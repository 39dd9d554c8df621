"""Push buttons (active low, pull-up): 50 ms debounce, down/up events and a long press at 1 s.

Button indices in events are the positions of the board's button names in sorted order
(MicroPython dicts do not keep insertion order), e.g. {"A": 14, "B": 15} -> A = 0, B = 1.
"""
import machine
import time

DEBOUNCE_MS = 50  # contact bounce settles within about 50 ms
LONG_MS = 1000  # long press after 1000 ms held

DOWN = 1
UP = 2
LONG = 3


class Buttons:
    """poll(now_ms) -> list of (what, index, t_ms) for debounced changes (what: DOWN, UP, LONG).

    t_ms is when the change physically happened: the start of the stable reading for DOWN/UP
    (the debounce delay is not added to the timestamp), press time + LONG_MS for LONG.

    The list is reused by the next poll: consume it first.
    """

    def __init__(self, pins):
        self.names = sorted(pins)
        self.pins = [machine.Pin(pins[n], machine.Pin.IN, machine.Pin.PULL_UP) for n in self.names]
        now = time.ticks_ms()
        k = len(self.names)
        self.raw = [0] * k  # last raw reading (1 = pressed)
        self.since = [now] * k  # when the raw reading last changed
        self.state = [0] * k  # debounced state
        self.pressed_at = [now] * k
        self.long_sent = [False] * k
        self._out = []

    def poll(self, now):
        out = self._out
        out.clear()  # one list reused: polling every loop turn allocates nothing
        for i in range(len(self.pins)):
            r = 0 if self.pins[i].value() else 1
            if r != self.raw[i]:
                self.raw[i] = r
                self.since[i] = now
            elif r != self.state[i] and time.ticks_diff(now, self.since[i]) >= DEBOUNCE_MS:
                self.state[i] = r
                if r:
                    self.pressed_at[i] = self.since[i]
                    self.long_sent[i] = False
                    out.append((DOWN, i, self.since[i]))
                else:
                    out.append((UP, i, self.since[i]))
            if (self.state[i] and not self.long_sent[i]
                    and time.ticks_diff(now, self.pressed_at[i]) >= LONG_MS):
                self.long_sent[i] = True
                out.append((LONG, i, time.ticks_add(self.pressed_at[i], LONG_MS)))
        return out
