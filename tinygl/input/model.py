"""The one input event every source produces (touch, joystick, buttons, window), in the DOM's terms.

Positions are panel pixels with the origin at the top left (``clientX``, ``clientY``, as the book's
``event.clientX``), plus the book's conversions: window coordinates have their origin at the
bottom left (``windowY = H - 1 - clientY``) and clip coordinates run -1..1 with y up
(``clipX = -1 + 2 x / W``, ``clipY = -1 + 2 (H - y) / H``, section 3.7 with the height in the y term).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

# Event types, as the DOM names them where it has a name.
TOUCH_TYPES = ("touchstart", "touchmove", "touchend")
MOUSE_ALIASES = {"touchstart": "mousedown", "touchmove": "mousemove", "touchend": "mouseup"}
GESTURE_TYPES = ("click", "longpress", "dragstart", "drag", "dragend")
JOYSTICK_TYPES = ("joystick", "joystickmove")
BUTTON_TYPES = ("buttondown", "buttonup", "buttonlong", "keydown", "keyup")
WINDOW_TYPES = ("load", "resize", "rotate", "expose")


def clip_coordinates(x: float, y: float, width: int, height: int) -> tuple[float, float]:
    """Panel pixel (top-left origin) -> clip coordinates (book 3.7, height in the y term)."""
    return -1.0 + 2.0 * x / width, -1.0 + 2.0 * (height - y) / height


@dataclass
class InputEvent:
    """One event. Fields unused by a type keep their defaults.

    touch / mouse / gestures: clientX, clientY, clipX, clipY, windowY, pressure; drag adds
    movementX/Y (since the previous drag event) and startX/Y (where the finger went down).
    joystick: stickX, stickY in -1..1 (right and down positive, as the stick reports);
    joystickmove: clientX/clientY and clipX/clipY of the rate-integrated position.
    buttons: button (index), buttonName; keydown/keyup add keyCode and key.
    window: width, height, rotation.
    ``timeStamp`` is in milliseconds on the device's clock (the loop's clock for window events).
    """
    type: str
    timeStamp: float = 0.0
    clientX: float = 0
    clientY: float = 0
    clipX: float = 0.0
    clipY: float = 0.0
    windowY: float = 0
    pressure: int = 0
    movementX: float = 0
    movementY: float = 0
    startX: float = 0
    startY: float = 0
    stickX: float = 0.0
    stickY: float = 0.0
    button: int = -1
    buttonName: str = ""
    keyCode: int = 0
    key: str = ""
    width: int = 0
    height: int = 0
    rotation: int = 0
    target: Any = None

    @classmethod
    def at(cls, type: str, timestamp: float, x: float, y: float, width: int, height: int,
           **more: Any) -> "InputEvent":
        """An event at panel pixel (x, y) with its window and clip coordinates filled in."""
        cx, cy = clip_coordinates(x, y, width, height)
        return cls(type, timestamp, clientX=x, clientY=y, clipX=cx, clipY=cy, windowY=height - 1 - y,
                   width=width, height=height, **more)
