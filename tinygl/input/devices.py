"""The logical input devices of book 3.4.7 and the three input modes of 3.4.8.

Each device keeps a *measure* (what it returns) and has a *trigger* (the event that says "now"):

    locator   last touched point (clip coordinates)           trigger: click
    pick      the object under the last tap (a picker function) trigger: click
    choice    an index (a menu's selectedIndex, or a button)   trigger: change / buttondown
    valuator  a number (a slider's value, or a stick axis)     trigger: change / joystick
    stroke    the points of the last drag                      trigger: dragend
    string    characters typed with keydown                   trigger: the Enter key

Modes: ``sample(device)`` reads the measure now; ``request(device)`` runs the loop until the
device triggers and returns the measure; ``EventQueue`` collects (device, measure) pairs as they
trigger, for ``get()`` later.
"""
from __future__ import annotations

from collections import deque
from typing import Any, Callable

from tinygl.input.target import EventTarget


class LogicalDevice:
    """Measure plus trigger count; ``listen(target)`` subscribes it to a window or a widget."""

    name = "device"

    def __init__(self) -> None:
        self.measure: Any = None
        self.triggers = 0
        self._watchers: list[Callable[["LogicalDevice"], None]] = []

    def _trigger(self) -> None:
        self.triggers += 1
        for fn in list(self._watchers):
            fn(self)

    def listen(self, target: EventTarget) -> "LogicalDevice":
        raise NotImplementedError


class Locator(LogicalDevice):
    """Measure: (clipX, clipY) of the last touch; triggers on click."""

    name = "locator"

    def listen(self, target: EventTarget) -> "Locator":
        def move(e) -> None:
            self.measure = (e.clipX, e.clipY)

        def click(e) -> None:
            move(e)
            self._trigger()
        for type in ("touchstart", "touchmove"):
            target.addEventListener(type, move)
        target.addEventListener("click", click)
        return self


class Pick(LogicalDevice):
    """Measure: ``picker(clientX, clientY)`` for the last tap (an object id, or None for nothing)."""

    name = "pick"

    def __init__(self, picker: Callable[[float, float], Any]) -> None:
        super().__init__()
        self.picker = picker

    def listen(self, target: EventTarget) -> "Pick":
        def click(e) -> None:
            self.measure = self.picker(e.clientX, e.clientY)
            self._trigger()
        target.addEventListener("click", click)
        return self


class Choice(LogicalDevice):
    """Measure: an index. From a widget with ``selectedIndex`` (its change event), or from the
    board's buttons (their index) when listening to a window."""

    name = "choice"

    def listen(self, target: EventTarget) -> "Choice":
        def change(e) -> None:
            self.measure = getattr(e.target, "selectedIndex", None)
            self._trigger()

        def button(e) -> None:
            self.measure = e.button
            self._trigger()
        target.addEventListener("change", change)
        target.addEventListener("buttondown", button)
        return self


class Valuator(LogicalDevice):
    """Measure: a number. A slider's ``value`` (change), or the stick's ``axis`` (0 x, 1 y) in -1..1."""

    name = "valuator"

    def __init__(self, axis: int = 0) -> None:
        super().__init__()
        self.axis = axis
        self.measure = 0.0

    def listen(self, target: EventTarget) -> "Valuator":
        def change(e) -> None:
            self.measure = getattr(e.target, "value", None)
            self._trigger()

        def stick(e) -> None:
            self.measure = e.stickY if self.axis else e.stickX
            self._trigger()
        target.addEventListener("change", change)
        target.addEventListener("joystick", stick)
        return self


class Stroke(LogicalDevice):
    """Measure: the list of (clipX, clipY) points of the last drag; triggers when the finger lifts."""

    name = "stroke"

    def __init__(self) -> None:
        super().__init__()
        self.measure = []
        self._points: list[tuple[float, float]] = []

    def listen(self, target: EventTarget) -> "Stroke":
        def start(e) -> None:
            self._points = [(e.clipX, e.clipY)]

        def move(e) -> None:
            self._points.append((e.clipX, e.clipY))

        def end(e) -> None:
            self.measure = self._points
            self._trigger()
        target.addEventListener("touchstart", start)
        target.addEventListener("touchmove", move)
        target.addEventListener("dragend", end)
        return self


class String(LogicalDevice):
    """Measure: the characters typed (keydown keys of one character) up to Enter, which triggers."""

    name = "string"

    def __init__(self) -> None:
        super().__init__()
        self.measure = ""
        self._typed = ""

    def listen(self, target: EventTarget) -> "String":
        def key(e) -> None:
            if e.key == "Enter":
                self.measure, self._typed = self._typed, ""
                self._trigger()
            elif e.key == "Backspace":
                self._typed = self._typed[:-1]
            elif len(e.key) == 1:
                self._typed += e.key
        target.addEventListener("keydown", key)
        return self


def sample(device: LogicalDevice) -> Any:
    """Sample mode: the device's measure right now, without waiting."""
    return device.measure


def request(device: LogicalDevice, step: Callable[[], None], timeout_s: float | None = None,
            clock: Callable[[], float] | None = None) -> Any:
    """Request mode: call ``step()`` (one turn of the loop: Window.step) until the device triggers;
    returns its measure, or raises TimeoutError after ``timeout_s`` on ``clock`` (seconds)."""
    start, t0 = device.triggers, clock() if clock else 0.0
    while device.triggers == start:
        if timeout_s is not None and clock is not None and clock() - t0 > timeout_s:
            raise TimeoutError("%s: no trigger within %.3g s" % (device.name, timeout_s))
        step()
    return device.measure


class EventQueue:
    """Event mode: every trigger of the watched devices appends (device name, measure)."""

    def __init__(self, *devices: LogicalDevice, maxlen: int = 256) -> None:
        self.queue: deque[tuple[str, Any]] = deque(maxlen=maxlen)
        for d in devices:
            d._watchers.append(lambda dev: self.queue.append((dev.name, dev.measure)))

    def __len__(self) -> int:
        return len(self.queue)

    def get(self) -> tuple[str, Any] | None:
        """The oldest queued (device, measure), or None if the queue is empty."""
        return self.queue.popleft() if self.queue else None
