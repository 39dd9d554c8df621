"""On-panel widgets for the book's HTML controls (3.6): Button, Toggle, Slider, Menu, Label.

A ``Layer`` holds widgets at pixel rectangles, draws them over the frame (tinygl.draw2d) and gets
the window's events before the window does: a touch that lands on a widget is that widget's
until the finger lifts (so a tap on a menu does not also reach the canvas's click listener).
Without touch, focus moves with the UP / DOWN keys (buttons or the stick), LEFT / RIGHT change a
slider, and Enter presses the focused control. Widgets are EventTargets with the DOM's events:
a Button sends "click", a Toggle "click" and "change", a Slider "input" while moving and
"change" when released (``value``), a Menu "click" and "change" (``selectedIndex``).
"""
from __future__ import annotations

from typing import Any, Sequence

from tinygl.input.model import InputEvent
from tinygl.input.target import EventTarget

TOUCH_STARTS = ("touchstart", "mousedown")
TOUCH_FOLLOWS = ("touchmove", "mousemove", "touchend", "mouseup", "click", "longpress", "dragstart", "drag",
                 "dragend")
STICK_STEP = 0.6                  # stick deflection that counts as one UP/DOWN/LEFT/RIGHT press


class Style:
    """Colours (RGB565) and fonts shared by a layer's widgets."""

    def __init__(self, font: Any = "small", face: int = 0x39E7, pressed: int = 0x7BEF, text: int = 0xFFFF,
                 focus: int = 0xFFE0, accent: int = 0x04BF, border: int = 0xBDF7, background: int = 0x18E3,
                 radius: int = 4) -> None:
        self.font, self.face, self.pressed, self.text = font, face, pressed, text
        self.focus, self.accent, self.border, self.background, self.radius = focus, accent, border, background, radius


class Widget(EventTarget):
    """A control at pixel rectangle (x, y, w, h) of the panel."""

    focusable = True

    def __init__(self, x: int, y: int, w: int, h: int) -> None:
        super().__init__()
        if w <= 0 or h <= 0:
            raise ValueError("widget size must be positive, got %dx%d" % (w, h))
        self.x, self.y, self.w, self.h = int(x), int(y), int(w), int(h)
        self.visible = True
        self.layer: Layer | None = None

    def contains(self, x: float, y: float) -> bool:
        return self.visible and self.x <= x < self.x + self.w and self.y <= y < self.y + self.h

    def _send(self, type: str, source: InputEvent | None = None) -> None:
        ev = InputEvent(type, source.timeStamp if source else 0.0,
                        clientX=source.clientX if source else 0, clientY=source.clientY if source else 0)
        ev.target = self
        self.dispatchEvent(ev)

    # behaviour hooks: touch (events while this widget holds the finger), keys when focused
    def touch(self, event: InputEvent) -> None:
        pass

    def activate(self, event: InputEvent | None) -> None:
        pass

    def adjust(self, direction: int, event: InputEvent | None) -> bool:
        return False

    def focus_items(self) -> int:
        return 1 if self.focusable else 0

    def draw(self, canvas, style: Style, focus: int | None) -> None:
        raise NotImplementedError


class Label(Widget):
    focusable = False

    def __init__(self, x: int, y: int, w: int, h: int, text: str, align: str = "left", font: Any = None,
                 color: int | None = None) -> None:
        super().__init__(x, y, w, h)
        self.text, self.align, self.font, self.color = text, align, font, color

    def draw(self, canvas, style: Style, focus: int | None) -> None:
        tx = {"left": self.x, "center": self.x + self.w // 2, "right": self.x + self.w - 1}[self.align]
        with canvas.clipped(self.x, self.y, self.w, self.h):
            canvas.text(tx, self.y + self.h // 2, self.text, style.text if self.color is None else self.color,
                        font=self.font or style.font, align=self.align, valign="middle")


class Button(Widget):
    """Sends "click" when a finger that went down on it lifts on it, or on Enter while focused."""

    def __init__(self, x: int, y: int, w: int, h: int, text: str) -> None:
        super().__init__(x, y, w, h)
        self.text = text
        self.pressed = False

    def touch(self, event: InputEvent) -> None:
        if event.type == "touchstart":
            self.pressed = True
        elif event.type == "touchend":
            hit = self.pressed and self.contains(event.clientX, event.clientY)
            self.pressed = False
            if hit:
                self.activate(event)

    def activate(self, event: InputEvent | None) -> None:
        self._send("click", event)

    def _face(self, style: Style) -> int:
        return style.pressed if self.pressed else style.face

    def draw(self, canvas, style: Style, focus: int | None) -> None:
        canvas.fill_round_rect(self.x, self.y, self.w, self.h, style.radius, self._face(style))
        canvas.round_rect(self.x, self.y, self.w, self.h, style.radius,
                          style.focus if focus is not None else style.border)
        with canvas.clipped(self.x + 1, self.y + 1, self.w - 2, self.h - 2):
            canvas.text(self.x + self.w // 2, self.y + self.h // 2, self.text, style.text, font=style.font,
                        align="center", valign="middle")


class Toggle(Button):
    """A button that flips ``checked``: "click" then "change"."""

    def __init__(self, x: int, y: int, w: int, h: int, text: str, checked: bool = False) -> None:
        super().__init__(x, y, w, h, text)
        self.checked = bool(checked)

    def activate(self, event: InputEvent | None) -> None:
        self.checked = not self.checked
        self._send("click", event)
        self._send("change", event)

    def _face(self, style: Style) -> int:
        return style.pressed if self.pressed else (style.accent if self.checked else style.face)


class Slider(Widget):
    """The HTML range input: ``min``..``max`` in ``step``s; dragging sends "input", lifting "change"."""

    def __init__(self, x: int, y: int, w: int, h: int, min: float = 0, max: float = 100, step: float = 1,
                 value: float = 50, label: str = "") -> None:
        super().__init__(x, y, w, h)
        if not max > min or not step > 0:
            raise ValueError("Slider needs max > min and step > 0")
        self.min, self.max, self.step, self.label = min, max, step, label
        self.value = self._snap(value)

    def _snap(self, v: float) -> float:
        v = min(max(v, self.min), self.max)
        snapped = self.min + round((v - self.min) / self.step) * self.step
        return min(snapped, self.max)

    @property
    def _track(self) -> tuple[int, int]:
        pad = self.h // 2
        return self.x + pad, self.x + self.w - 1 - pad

    def _knob_x(self) -> int:
        a, b = self._track
        return int(round(a + (b - a) * (self.value - self.min) / (self.max - self.min)))

    def _set(self, v: float, type: str, event: InputEvent | None) -> None:
        v = self._snap(v)
        changed = v != self.value
        self.value = v
        if changed or type == "change":
            self._send(type, event)

    def touch(self, event: InputEvent) -> None:
        if event.type in ("touchstart", "touchmove", "touchend"):
            a, b = self._track
            f = (min(max(event.clientX, a), b) - a) / max(1, b - a)
            self._set(self.min + f * (self.max - self.min), "change" if event.type == "touchend" else "input", event)

    def adjust(self, direction: int, event: InputEvent | None) -> bool:
        self._set(self.value + direction * self.step, "change", event)
        return True

    def draw(self, canvas, style: Style, focus: int | None) -> None:
        a, b = self._track
        cy = self.y + self.h // 2
        canvas.fill_rect(a, cy - 1, b - a + 1, 3, style.border)
        k = self._knob_x()
        canvas.fill_rect(a, cy - 1, k - a + 1, 3, style.accent)
        r = max(3, self.h // 2 - 2)
        canvas.fill_circle(k, cy, r, style.focus if focus is not None else style.text)
        canvas.circle(k, cy, r, style.face)
        if self.label:
            canvas.text(self.x, self.y, self.label, style.text, font=style.font)


class Menu(Widget):
    """The HTML select with ``size`` rows: a tap on a row selects it ("click", then "change" when
    the index changed); with keys each row is a focus stop and Enter selects the focused one."""

    def __init__(self, x: int, y: int, w: int, row_h: int, options: Sequence[str], selectedIndex: int = 0) -> None:
        if not options:
            raise ValueError("a Menu needs at least one option")
        super().__init__(x, y, w, row_h * len(options))
        self.options, self.row_h = list(options), row_h
        self.selectedIndex = selectedIndex
        self._down_row: int | None = None

    def row_at(self, y: float) -> int:
        return min(len(self.options) - 1, max(0, int((y - self.y) // self.row_h)))

    def focus_items(self) -> int:
        return len(self.options)

    def _select(self, row: int, event: InputEvent | None) -> None:
        changed = row != self.selectedIndex
        self.selectedIndex = row
        self._send("click", event)
        if changed:
            self._send("change", event)

    def touch(self, event: InputEvent) -> None:
        if event.type == "touchstart":
            self._down_row = self.row_at(event.clientY)
        elif event.type == "touchend":
            if self._down_row is not None and self.contains(event.clientX, event.clientY) \
                    and self.row_at(event.clientY) == self._down_row:
                self._select(self._down_row, event)
            self._down_row = None

    def activate_row(self, row: int, event: InputEvent | None) -> None:
        self._select(row, event)

    def draw(self, canvas, style: Style, focus: int | None) -> None:
        canvas.fill_rect(self.x, self.y, self.w, self.h, style.background)
        for i, text in enumerate(self.options):
            ry = self.y + i * self.row_h
            if i == self.selectedIndex:
                canvas.fill_rect(self.x, ry, self.w, self.row_h, style.accent)
            if focus == i:
                canvas.rect(self.x, ry, self.w, self.row_h, style.focus)
            with canvas.clipped(self.x + 1, ry, self.w - 2, self.row_h):
                canvas.text(self.x + 4, ry + self.row_h // 2, text, style.text, font=style.font, valign="middle")
        canvas.rect(self.x, self.y, self.w, self.h, style.border)


class Layer:
    """Widgets drawn over the frame, in order; ``handle(event)`` is True when a widget took it."""

    def __init__(self, widgets: Sequence[Widget] = (), style: Style | None = None) -> None:
        self.widgets: list[Widget] = []
        self.style = style or Style()
        self.focus: int | None = None        # index into the focus stops, None: nothing focused
        self._held: Widget | None = None
        self._stick = (0, 0)
        for w in widgets:
            self.add(w)

    def add(self, widget: Widget) -> Widget:
        widget.layer = self
        self.widgets.append(widget)
        return widget

    def _stops(self) -> list[tuple[Widget, int]]:
        return [(w, i) for w in self.widgets if w.visible for i in range(w.focus_items())]

    def focused(self) -> tuple[Widget, int] | None:
        stops = self._stops()
        return stops[self.focus] if self.focus is not None and self.focus < len(stops) else None

    def move_focus(self, direction: int) -> None:
        stops = self._stops()
        if stops:
            first = 0 if direction > 0 else len(stops) - 1
            self.focus = first if self.focus is None else (self.focus + direction) % len(stops)

    def _key(self, key: str, event: InputEvent | None) -> bool:
        if not self._stops():
            return False
        if key in ("ArrowDown", "ArrowUp"):
            self.move_focus(1 if key == "ArrowDown" else -1)
            return True
        current = self.focused()
        if current is None:
            return False
        widget, row = current
        if key in ("ArrowLeft", "ArrowRight"):
            return widget.adjust(1 if key == "ArrowRight" else -1, event)
        if key == "Enter":
            if isinstance(widget, Menu):
                widget.activate_row(row, event)
            else:
                widget.activate(event)
            return True
        return False

    def _joystick(self, event: InputEvent) -> bool:
        """Stick deflections past STICK_STEP act as arrow keys (once per deflection)."""
        sx = (event.stickX > STICK_STEP) - (event.stickX < -STICK_STEP)
        sy = (event.stickY > STICK_STEP) - (event.stickY < -STICK_STEP)
        old, self._stick = self._stick, (sx, sy)
        took = False
        if sy and sy != old[1]:
            took = self._key("ArrowDown" if sy > 0 else "ArrowUp", event)
        if sx and sx != old[0]:
            took = self._key("ArrowRight" if sx > 0 else "ArrowLeft", event) or took
        return took

    def handle(self, event: InputEvent) -> bool:
        t = event.type
        if t in TOUCH_STARTS:
            if t == "touchstart":
                self._held = next((w for w in reversed(self.widgets) if w.focusable and
                                   w.contains(event.clientX, event.clientY)), None)
                if self._held is not None:
                    self._held.touch(event)
            return self._held is not None
        if t in TOUCH_FOLLOWS:
            held = self._held
            if held is None:
                return False
            if t in ("touchmove", "touchend"):
                held.touch(event)
            return True                       # the finger stays the widget's until the next touchstart
        if t == "keydown":
            return self._key(event.key, event)
        if t == "joystick":
            return self._joystick(event)
        return False

    def draw(self, canvas) -> None:
        current = self.focused()
        for w in self.widgets:
            if w.visible:
                focus = current[1] if current is not None and current[0] is w else None
                w.draw(canvas, self.style, focus)
