"""The interactive loop: the browser's part of the book's programs (onload, requestAnimFrame,
setInterval / setTimeout, event listeners) on a panel, paced by the display.

    def start(window):                   # the book's init(), run after the handshake ("load")
        gl = window.gl
        ...
        window.addEventListener("click", lambda event: ...)
        window.requestAnimFrame(render)

    tinygl.run(module_with_start, display="sim:pico-ili9341")

Each turn polls the device's input and dispatches it (widgets first, then the window), fires the
timers that are due, runs the animation-frame callbacks and then shows the frame; show() returns
only when the device has taken the frame, so the next frame is not started before the link can
take it. Time is the display's clock (simulated seconds on a simulated board), or with
``fixed_dt`` exactly ``dt`` per turn, so animations repeat frame for frame on any display.
"""
from __future__ import annotations

import heapq
import itertools
from collections import deque
from types import SimpleNamespace
from typing import Any, Callable

import numpy as np

from tinygl.input.events import Event
from tinygl.input.model import InputEvent
from tinygl.input.target import EventTarget
from tinygl.input.translate import Translator

IDLE_WAIT_S = 0.002       # how long an idle turn lets pass on the display's clock
FPS_WINDOW_MS = 1000.0
MIN_INTERVAL_MS = 1.0     # setInterval(f, 0) repeats once per millisecond of the loop's clock at most    # frames per second are counted over this much of the loop's clock


def _button_names(display) -> list[str]:
    """The device's buttons in event-index order (sorted names, firmware/buttons.py), if it is known."""
    board = getattr(display, "board", None)
    if board is not None:
        return sorted(board.buttons)
    name = (getattr(display, "info", None) or {}).get("board")
    if not name:
        return []
    from tinygl.hostsim.board import load_board_config
    try:
        return sorted(load_board_config(name).get("buttons") or {})
    except ValueError:
        return []


class Window(EventTarget):
    """The page around the canvas: timers, animation frames, listeners, the frame on the display.

    ``gl``: the context (default: one the display's size); ``keymap``: button name -> key for
    keydown events (e.g. {"A": "1"}); ``fps_overlay``: draw the frame rate on each shown frame;
    ``on_present(fb, n)``: called with every frame shown (what went to the display).
    """

    def __init__(self, display, gl=None, *, fixed_dt: float | None = None, keymap: dict[str, str] | None = None,
                 fps_overlay: bool = False, on_present: Callable[[np.ndarray, int], None] | None = None) -> None:
        import tinygl

        super().__init__()
        if fixed_dt is not None and not fixed_dt > 0:
            raise ValueError("fixed_dt must be > 0 seconds, got %r" % (fixed_dt,))
        self.display = display
        self.gl = gl if gl is not None else tinygl.create_context(display.width, display.height)
        self.canvas = SimpleNamespace(width=display.width, height=display.height)
        self.fixed_dt = fixed_dt
        self.fps_overlay = fps_overlay
        self.on_present = on_present
        self.translator = Translator(display.width, display.height, _button_names(display), keymap)
        self.layers: list[Any] = []           # widget layers (tinygl.ui.Layer): drawn over the frame, hit first
        self.raw_listeners: list[Callable[[Event], None]] = []
        self._frame_callbacks: list[Callable[[float], None]] = []
        self._timers: list[tuple[float, int, Callable[[], None], float | None]] = []
        self._cancelled: set[int] = set()
        self._ids = itertools.count(1)
        self._t0 = display.clock()
        self._turns = 0
        self._ran = False
        self._device_offset: float | None = None
        self._connections = getattr(display, "connections", 1)
        self.frames = 0
        self.fps = 0.0
        self._shown_at: deque[float] = deque()
        self.stats: list[dict] = []
        self.stopped = False
        self.state: Any = None               # what the app's start(window) returned
        self.rotation = 0                    # as set by setRotation (restored after a device reboot)

    # -- time ----------------------------------------------------------------------------------
    def now(self) -> float:
        """Milliseconds since the window opened (performance.now()): the display's clock, or
        turns * fixed_dt with a fixed timestep."""
        if self.fixed_dt is not None:
            return self._turns * self.fixed_dt * 1000.0
        return (self.display.clock() - self._t0) * 1000.0

    # -- the book's scheduling functions ------------------------------------------------------
    def requestAnimFrame(self, callback: Callable[[float], None]) -> int:
        """Run ``callback(timestamp_ms)`` before the next frame is shown (once)."""
        self._frame_callbacks.append(callback)
        return id(callback)

    requestAnimationFrame = requestAnimFrame

    def cancelAnimationFrame(self, handle: int) -> None:
        self._frame_callbacks = [cb for cb in self._frame_callbacks if id(cb) != handle]

    def _timer(self, callback: Callable[..., None], ms: float, args: tuple, repeat: bool) -> int:
        if not callable(callback):
            raise TypeError("the timer callback must be callable")
        ms = max(0.0, float(ms))
        handle = next(self._ids)
        fn = (lambda: callback(*args)) if args else callback
        heapq.heappush(self._timers, (self.now() + ms, handle, fn, ms if repeat else None))
        return handle

    def setTimeout(self, callback: Callable[..., None], ms: float = 0, *args: Any) -> int:
        return self._timer(callback, ms, args, repeat=False)

    def setInterval(self, callback: Callable[..., None], ms: float = 0, *args: Any) -> int:
        return self._timer(callback, ms, args, repeat=True)

    def clearTimeout(self, handle: int) -> None:
        self._cancelled.add(handle)

    clearInterval = clearTimeout

    def setRotation(self, rotation: int) -> None:
        """Turn the panel; dispatches "rotate" and, when width and height swap, "resize" (the app
        then needs a context of the new size: ``window.gl`` is replaced before the listeners run)."""
        import tinygl

        old = (self.display.width, self.display.height)
        self.display.set_rotation(rotation)
        self.rotation = rotation
        w, h = self.display.width, self.display.height
        self.translator.resize(w, h)
        self.canvas.width, self.canvas.height = w, h
        self._emit(InputEvent("rotate", self.now(), width=w, height=h, rotation=rotation))
        if (w, h) != old:
            self.gl = tinygl.create_context(w, h)
            self._emit(InputEvent("resize", self.now(), width=w, height=h, rotation=rotation))

    # -- one turn -------------------------------------------------------------------------------
    def _emit(self, event: InputEvent) -> None:
        for layer in self.layers:
            if layer.handle(event):
                self._ran = True
                return
        if self.dispatchEvent(event):
            self._ran = True

    def _input(self) -> None:
        for raw in self.display.events():
            self._device_offset = raw.timestamp_ms - self.now()
            for fn in self.raw_listeners:
                fn(raw)
                self._ran = True
            for event in self.translator.feed(raw):
                self._emit(event)
        if self._device_offset is not None:
            for event in self.translator.advance(self.now() + self._device_offset):
                self._emit(event)
        connections = getattr(self.display, "connections", 1)
        if connections != self._connections:        # re-handshake: the panel was cleared
            self._connections = connections
            self._emit(InputEvent("expose", self.now(), width=self.display.width, height=self.display.height))
            self._ran = True

    def _fire_timers(self) -> None:
        now = self.now()
        while self._timers and self._timers[0][0] <= now:
            due, handle, fn, interval = heapq.heappop(self._timers)
            if handle in self._cancelled:
                self._cancelled.discard(handle)
                continue
            if interval is not None:               # re-arm first, so the callback may clear it
                step = max(interval, MIN_INTERVAL_MS)
                nxt = due + step if due + step > now else now + step   # missed periods are skipped
                heapq.heappush(self._timers, (nxt, handle, fn, interval))
            fn()
            self._ran = True

    def step(self) -> bool:
        """One turn of the loop; True if a frame was shown."""
        self._ran = False
        self._input()
        self._fire_timers()
        callbacks, self._frame_callbacks = self._frame_callbacks, []
        for cb in callbacks:
            cb(self.now())
        shown = bool(callbacks) or self._ran
        if shown:
            self.present()
        elif self.fixed_dt is None:
            self.display.wait(self._idle_wait())
        if self.fixed_dt is not None:
            self._turns += 1
            behind = self._t0 + self._turns * self.fixed_dt - self.display.clock()
            if behind > 0:
                self.display.wait(behind)
        return shown

    def _idle_wait(self) -> float:
        if self._timers:
            return min(IDLE_WAIT_S, max(0.0, (self._timers[0][0] - self.now()) / 1000.0))
        return IDLE_WAIT_S

    # -- showing a frame ----------------------------------------------------------------------------
    def composed(self) -> np.ndarray:
        """The frame as it goes to the display: the framebuffer with the widget layers and the
        frame-rate overlay drawn over it (on a copy: the GL framebuffer keeps what GL drew)."""
        import tinygl

        fb = tinygl.framebuffer(self.gl)
        if not self.layers and not self.fps_overlay:
            return fb
        from tinygl.draw2d import Canvas, colors
        out = fb.copy()
        canvas = Canvas(out)
        for layer in self.layers:
            layer.draw(canvas)
        if self.fps_overlay:
            canvas.text(2, 2, "%.1f fps" % self.fps, colors.WHITE, font="small", bg=colors.BLACK)
        return out

    def _show(self, fb: np.ndarray) -> dict:
        """display.show, restoring the window's rotation once if the device rebooted into another one."""
        connections = getattr(self.display, "connections", 1)
        try:
            return self.display.show(fb)
        except ValueError:
            if getattr(self.display, "connections", 1) == connections or not self.rotation:
                raise
            self.display.set_rotation(self.rotation)
            return self.display.show(fb)

    def present(self) -> None:
        fb = self.composed()
        self.stats.append(self._show(fb))
        self.frames += 1
        now = self.now()
        self._shown_at.append(now)
        while now - self._shown_at[0] > FPS_WINDOW_MS:
            self._shown_at.popleft()
        span = now - self._shown_at[0]
        self.fps = (len(self._shown_at) - 1) * 1000.0 / span if span > 0 else 0.0
        if self.on_present is not None:
            self.on_present(fb, self.frames - 1)

    def run(self, frames: int | None = None, seconds: float | None = None,
            until: Callable[[], bool] | None = None) -> None:
        """Turn the loop until ``frames`` were shown, ``seconds`` passed on the window's clock,
        ``until()`` is true, ``stop()`` was called or the simulated window was closed."""
        end_ms = None if seconds is None else self.now() + seconds * 1000.0
        while not self.stopped and not getattr(self.display, "window_closed", False):
            if frames is not None and self.frames >= frames:
                return
            if end_ms is not None and self.now() >= end_ms:
                return
            if until is not None and until():
                return
            self.step()

    def stop(self) -> None:
        self.stopped = True


def _wrap_frame_example(example, window: Window) -> None:
    """An example written as init(gl) / render(gl, scene, frame) / on_event(scene, event) (tinygl.app)."""
    scene = example.init(window.gl)
    handler = getattr(example, "on_event", None)
    if handler is not None:
        window.raw_listeners.append(lambda event: handler(scene, event))
    frame = itertools.count()

    def render(_timestamp: float) -> None:
        example.render(window.gl, scene, next(frame))
        window.requestAnimFrame(render)
    window.requestAnimFrame(render)


def run(app, display: Any = "sim", *, frames: int | None = None, seconds: float | None = None,
        until: Callable[[], bool] | None = None, fixed_dt: float | None = None,
        keymap: dict[str, str] | None = None, fps_overlay: bool = False,
        on_present: Callable[[np.ndarray, int], None] | None = None) -> Window:
    """Open ``display`` (a spec string or an open Display), dispatch "load", call ``app.start(window)``
    (or run an init/render example frame by frame) and turn the loop; returns the Window.

    Without frames/seconds/until the loop runs until the simulated window is closed (or forever).
    A display given as a string is closed afterwards; an open one is left open.
    """
    from tinygl.display import Display, open_display

    owned = not isinstance(display, Display)
    disp = open_display(display) if owned else display
    try:
        window = Window(disp, fixed_dt=fixed_dt, keymap=keymap, fps_overlay=fps_overlay, on_present=on_present)
        if hasattr(app, "start"):
            window.state = app.start(window)
        else:
            _wrap_frame_example(app, window)
            if frames is None and seconds is None and until is None:
                frames = getattr(app, "FRAMES", None)
        window.dispatchEvent(InputEvent("load", window.now(), width=disp.width, height=disp.height))
        window.present()                  # what init drew, as the page shows the canvas after onload
        window.run(frames, seconds, until)
        return window
    finally:
        if owned:
            disp.close()
