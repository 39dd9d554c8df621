"""Wire events (tinygl.input.events.Event) -> InputEvents: touch with its clip coordinates, the
gestures a finger makes (click, long press, drag), joystick with a rate-integrated position, and
buttons as keys. Time comes from the events' device timestamps; ``advance`` runs the timers
(long press, joystick integration) between events."""
from __future__ import annotations

import math

from tinygl.input.events import Event, EventKind
from tinygl.input.keys import build_keymap
from tinygl.input.model import MOUSE_ALIASES, InputEvent

TAP_SLOP_PX = 8          # a finger that moved less than this is still tapping
TAP_MAX_MS = 500         # a click is a touch released within this
LONG_PRESS_MS = 800      # held still this long: a long press
STICK_FULL = 32767       # wire joystick full deflection
STICK_RATE_PX_S = 200.0  # integrated position speed at full deflection


class Translator:
    """``feed(event)`` and ``advance(now_ms)`` return the InputEvents they produce, in order.

    ``button_names``: the board's buttons in index order (firmware/buttons.py sorts them);
    ``keymap``: button name -> key overriding the defaults (keys.build_keymap).
    """

    def __init__(self, width: int, height: int, button_names: list[str] | None = None,
                 keymap: dict[str, str] | None = None, stick_rate: float = STICK_RATE_PX_S) -> None:
        self.width, self.height = width, height
        self.button_names = list(button_names or [])
        self.keys = build_keymap(self.button_names, keymap)
        self.stick_rate = stick_rate
        self.down = False
        self._start = (0.0, 0.0, 0.0)       # x, y, t of the touchstart
        self._last = (0.0, 0.0)
        self.dragging = False
        self._long_sent = False
        self.stick = (0.0, 0.0)              # -1..1
        self.position = (width / 2.0, height / 2.0)
        self._stick_t: float | None = None
        self.now_ms = 0.0

    def resize(self, width: int, height: int) -> None:
        """After a rotation: new panel size (the integrated position is clamped into it)."""
        self.width, self.height = width, height
        self.position = (min(self.position[0], width - 1.0), min(self.position[1], height - 1.0))

    def _at(self, type: str, t: float, x: float, y: float, **more) -> InputEvent:
        return InputEvent.at(type, t, x, y, self.width, self.height, **more)

    def feed(self, event: Event) -> list[InputEvent]:
        out = self.advance(event.timestamp_ms)
        t = float(event.timestamp_ms)
        kind = event.kind
        if kind in (EventKind.TOUCH_DOWN, EventKind.TOUCH_MOVE, EventKind.TOUCH_UP):
            out += self._touch(kind, t, event.x, event.y, event.pressure)
        elif kind == EventKind.JOYSTICK:
            self.stick = (event.x / STICK_FULL, event.y / STICK_FULL)
            self._stick_t = t
            out.append(InputEvent("joystick", t, stickX=self.stick[0], stickY=self.stick[1]))
        else:
            out += self._button(kind, t, event.button)
        return out

    def _touch(self, kind: EventKind, t: float, x: int, y: int, pressure: int) -> list[InputEvent]:
        out = []
        if kind == EventKind.TOUCH_DOWN:
            self.down, self.dragging, self._long_sent = True, False, False
            self._start, self._last = (x, y, t), (x, y)
            type = "touchstart"
        elif kind == EventKind.TOUCH_MOVE:
            type = "touchmove"
        else:
            type = "touchend"
        ev = self._at(type, t, x, y, pressure=pressure)
        out += [ev, self._at(MOUSE_ALIASES[type], t, x, y, pressure=pressure)]
        x0, y0, t0 = self._start
        if kind == EventKind.TOUCH_MOVE and self.down:
            if not self.dragging and math.hypot(x - x0, y - y0) >= TAP_SLOP_PX:
                self.dragging = True
                out.append(self._at("dragstart", t, x0, y0, startX=x0, startY=y0))
            if self.dragging:
                lx, ly = self._last
                out.append(self._at("drag", t, x, y, movementX=x - lx, movementY=y - ly, startX=x0, startY=y0))
            self._last = (x, y)
        elif kind == EventKind.TOUCH_UP and self.down:
            self.down = False
            if self.dragging:
                out.append(self._at("dragend", t, x, y, startX=x0, startY=y0))
            elif not self._long_sent and t - t0 <= TAP_MAX_MS:
                out.append(self._at("click", t, x0, y0, pressure=pressure))
        return out

    def _button(self, kind: EventKind, t: float, index: int) -> list[InputEvent]:
        name = self.button_names[index] if 0 <= index < len(self.button_names) else str(index)
        type = {EventKind.BUTTON_DOWN: "buttondown", EventKind.BUTTON_UP: "buttonup",
                EventKind.BUTTON_LONG: "buttonlong"}[kind]
        out = [InputEvent(type, t, button=index, buttonName=name)]
        key = self.keys.get(name)
        if key is not None and kind != EventKind.BUTTON_LONG:
            out.append(InputEvent("keydown" if kind == EventKind.BUTTON_DOWN else "keyup", t, button=index,
                                  buttonName=name, key=key[0], keyCode=key[1]))
        return out

    def advance(self, now_ms: float) -> list[InputEvent]:
        """Timers up to ``now_ms`` (device clock): a still finger's long press, the stick's position."""
        out = []
        now_ms = max(float(now_ms), self.now_ms)
        self.now_ms = now_ms
        x0, y0, t0 = self._start
        if self.down and not self.dragging and not self._long_sent and now_ms - t0 >= LONG_PRESS_MS:
            self._long_sent = True
            out.append(self._at("longpress", t0 + LONG_PRESS_MS, x0, y0))
        if self._stick_t is not None:
            dt = (now_ms - self._stick_t) / 1000.0
            self._stick_t = now_ms
            sx, sy = self.stick
            if dt > 0 and (sx or sy):
                px = min(max(self.position[0] + sx * self.stick_rate * dt, 0.0), self.width - 1.0)
                py = min(max(self.position[1] + sy * self.stick_rate * dt, 0.0), self.height - 1.0)
                if (px, py) != self.position:
                    self.position = (px, py)
                    out.append(self._at("joystickmove", now_ms, px, py, stickX=sx, stickY=sy))
        return out
