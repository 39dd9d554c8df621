"""A Tk window showing a simulated board's glass at zoom: the mouse is the touch screen, keys are
the joystick (arrow keys) and the buttons (their names' first letter, or arrows/Return for
UP/DOWN/LEFT/RIGHT/CTRL on boards without a stick). The backlight level dims the picture.
"""
from __future__ import annotations

import threading
import tkinter as tk

import numpy as np

from tinygl.hostsim.board import SimBoard
from tinygl.color import rgb565_to_rgb888

ARROWS = {"Left": (-1, 0), "Right": (1, 0), "Up": (0, -1), "Down": (0, 1)}
NAMED_KEYS = {"UP": "Up", "DOWN": "Down", "LEFT": "Left", "RIGHT": "Right", "CTRL": "Return"}


def key_map(board: SimBoard) -> dict[str, str]:
    """Tk keysym -> button name for the board's buttons."""
    keys: dict[str, str] = {}
    for name in board.buttons:
        if name in NAMED_KEYS and board.joystick is None:
            keys[NAMED_KEYS[name]] = name
        elif name[:1].isalpha() and name[:1].lower() not in keys:
            keys[name[:1].lower()] = name
    return keys


class Viewer:
    """``run()`` shows the window until it is closed or ``stop`` is set; ``refresh()`` redraws once."""

    def __init__(self, board: SimBoard, *, zoom: int = 2, stop: threading.Event | None = None,
                 refresh_ms: int = 33) -> None:
        self.board, self.zoom, self.refresh_ms = board, max(1, int(zoom)), refresh_ms
        self.stop = stop or threading.Event()
        self.root = tk.Tk()
        self.root.title(f"hostsim {board.name}")
        self.canvas = tk.Canvas(self.root, highlightthickness=0, bg="black")
        self.canvas.pack()
        self.photo: tk.PhotoImage | None = None
        self._item: int | None = None
        self.keys = key_map(board)
        self._stick = {k: False for k in ARROWS}
        c = self.canvas
        c.bind("<ButtonPress-1>", self._press)
        c.bind("<B1-Motion>", self._move)
        c.bind("<ButtonRelease-1>", self._release)
        c.bind("<KeyPress>", self._key_down)
        c.bind("<KeyRelease>", self._key_up)
        c.focus_set()
        self.root.protocol("WM_DELETE_WINDOW", self.stop.set)
        self.refresh()

    # -- drawing -------------------------------------------------------------------------------
    def rgb(self) -> np.ndarray:
        """(H*zoom, W*zoom, 3) uint8 of what the window shows."""
        with self.board.lock:
            glass = self.board.glass()
            level = self.board.backlight()
        rgb = rgb565_to_rgb888(glass)
        if level < 1.0:
            rgb = (rgb.astype(np.uint16) * int(round(level * 256)) >> 8).astype(np.uint8)
        return np.repeat(np.repeat(rgb, self.zoom, axis=0), self.zoom, axis=1)

    def refresh(self) -> None:
        rgb = self.rgb()
        h, w, _ = rgb.shape
        ppm = b"P6 %d %d 255\n" % (w, h) + rgb.tobytes()
        self.photo = tk.PhotoImage(data=ppm, format="PPM")
        if self._item is None:
            self._item = self.canvas.create_image(0, 0, anchor="nw", image=self.photo)
        else:
            self.canvas.itemconfigure(self._item, image=self.photo)
        self.canvas.configure(width=w, height=h)

    def _loop(self) -> None:
        if self.stop.is_set():
            self.root.destroy()
            return
        self.refresh()
        self.root.after(self.refresh_ms, self._loop)

    def run(self) -> None:
        self.root.after(self.refresh_ms, self._loop)
        self.root.mainloop()

    # -- input ---------------------------------------------------------------------------------
    def _screen(self, event: tk.Event) -> tuple[float, float]:
        return event.x // self.zoom, event.y // self.zoom

    def _press(self, event: tk.Event) -> None:
        with self.board.lock:
            self.board.touch_surface.press(*self.board.screen_to_glass(*self._screen(event)))

    def _move(self, event: tk.Event) -> None:
        with self.board.lock:
            if self.board.touch_surface.down:
                self.board.touch_surface.move(*self.board.screen_to_glass(*self._screen(event)))

    def _release(self, event: tk.Event) -> None:
        with self.board.lock:
            self.board.touch_surface.release()

    def _set_stick(self) -> None:
        x = sum(ARROWS[k][0] for k, down in self._stick.items() if down)
        y = sum(ARROWS[k][1] for k, down in self._stick.items() if down)
        with self.board.lock:
            self.board.joystick.set(x, y)

    def _key_down(self, event: tk.Event) -> None:
        self._key(event.keysym, True)

    def _key_up(self, event: tk.Event) -> None:
        self._key(event.keysym, False)

    def _key(self, keysym: str, down: bool) -> None:
        if self.board.joystick is not None and keysym in ARROWS:
            if self._stick[keysym] != down:
                self._stick[keysym] = down
                self._set_stick()
            return
        name = self.keys.get(keysym)
        if name is None:
            return
        button = self.board.buttons[name]
        with self.board.lock:
            if down and not button.closed:
                button.press()
            elif not down:
                button.release()
