"""Input events from a display's device (touch, joystick, buttons), the same type for every display."""
from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from tinygl.firmware import tglwire


class EventKind(str, Enum):
    """What happened; the values are plain strings so ``event.kind == "touch_down"`` works."""
    TOUCH_DOWN = "touch_down"
    TOUCH_MOVE = "touch_move"
    TOUCH_UP = "touch_up"
    JOYSTICK = "joystick"
    BUTTON_DOWN = "button_down"
    BUTTON_UP = "button_up"
    BUTTON_LONG = "button_long"


_FROM_WIRE = {
    tglwire.EV_TOUCH_DOWN: EventKind.TOUCH_DOWN, tglwire.EV_TOUCH_MOVE: EventKind.TOUCH_MOVE,
    tglwire.EV_TOUCH_UP: EventKind.TOUCH_UP, tglwire.EV_JOYSTICK: EventKind.JOYSTICK,
    tglwire.EV_BUTTON_DOWN: EventKind.BUTTON_DOWN, tglwire.EV_BUTTON_UP: EventKind.BUTTON_UP,
    tglwire.EV_BUTTON_LONG: EventKind.BUTTON_LONG,
}


@dataclass(frozen=True)
class Event:
    """One input event. Touch: x, y in panel pixels (current rotation, top-left origin) and
    pressure; joystick: x, y in -32767..32767; buttons: ``button`` index. ``timestamp_ms`` is
    the device's clock (ticks_ms), not the host's."""
    kind: EventKind
    timestamp_ms: int
    x: int = 0
    y: int = 0
    pressure: int = 0
    button: int = -1

    @classmethod
    def from_wire(cls, kind: int, timestamp_ms: int, fields: tuple) -> "Event":
        """Build from tglwire.unpack_event's result."""
        k = _FROM_WIRE[kind]
        if kind in (tglwire.EV_TOUCH_DOWN, tglwire.EV_TOUCH_MOVE, tglwire.EV_TOUCH_UP):
            return cls(k, timestamp_ms, x=fields[0], y=fields[1], pressure=fields[2])
        if kind == tglwire.EV_JOYSTICK:
            return cls(k, timestamp_ms, x=fields[0], y=fields[1])
        return cls(k, timestamp_ms, button=fields[0])
