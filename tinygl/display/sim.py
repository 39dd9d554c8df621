"""SimDisplay: the in-process simulated board of hostsim (firmware on a simulated MCU and panel)."""
from __future__ import annotations

import time
from typing import Iterator

from tinygl.display.base import LinkDisplay
from tinygl.input.events import Event

POLL_S = 0.002          # simulated time one events() call lets pass (the firmware's input tick)
WINDOW_REFRESH_S = 1 / 30


class SimDisplay(LinkDisplay):
    """hostsim.board.SimBoard behind a hostsim.link.SimLink, in simulated time ("<pico board>-emu":
    hostsim.emupico.EmuPicoBoard, the firmware on an emulated RP2040 running MicroPython).

    ``link`` keyword arguments go to SimLink (bytes_per_s, latency_s, seed, down/up Faults...).
    ``board`` is the SimBoard: ``board.glass()`` is what the panel shows. Every events() call
    lets POLL_S of simulated time pass, so a loop that only polls still sees input arrive.
    ``calibration``: a touch matrix stored on the device before it boots (firmware/calibrate.py);
    ``sim_touch``: give a board without a touch screen a simulated one (default True).
    ``window``: open a Tk window of the glass (hostsim.viewer: the mouse is the finger, keys are
    the stick and buttons); the simulated clock then follows the wall clock.
    """

    def __init__(self, board: str = "pico-st7789", *, seed: int = 0, ack_timeout: float = 0.5,
                 max_retries: int = 6, budget_bytes: int | None = None, tile: tuple[int, int] = (16, 8),
                 target_fps: float | None = None, calibration: tuple[float, ...] | None = None,
                 sim_touch: bool = True, window: bool = False, zoom: int = 2, **link) -> None:
        from tinygl.hostsim.emupico import open_board
        from tinygl.hostsim.link import SimLink

        if calibration is not None and len(calibration) != 6:
            raise ValueError("calibration is the 6 numbers (a, b, c, d, e, f) of firmware/calibrate.py, "
                             "got %r" % (calibration,))
        emulated_touch = {} if board.endswith("-emu") else {"sim_touch": sim_touch}  # every emulated Pico has its XPT2046
        self.board = open_board(board, seed=seed, calibration=calibration, **emulated_touch)
        self.link = SimLink(self.board, seed=seed, **link)
        self.viewer = None
        try:
            super().__init__(self.link, "sim:" + board, ack_timeout, max_retries, budget_bytes, tile, target_fps)
            if window:
                from tinygl.hostsim.viewer import Viewer
                self.viewer = Viewer(self.board, zoom=zoom)
                self._wall0, self._sim0 = time.monotonic(), self.board.clock.now_us
                self._drawn_at = 0.0
        except BaseException:
            self.board.close()
            raise

    @property
    def window_closed(self) -> bool:
        """True once the user closed the viewer window."""
        return self.viewer is not None and self.viewer.stop.is_set()

    def _pump_window(self) -> None:
        """Keep the window alive: Tk events, a redraw at ~30 Hz, simulated time caught up with the wall."""
        v = self.viewer
        target = self._sim0 + int((time.monotonic() - self._wall0) * 1e6)
        if target > self.board.clock.now_us:           # first catch up, so input lands at the present time
            super().wait((target - self.board.clock.now_us) / 1e6)
        now = time.monotonic()
        if now - self._drawn_at >= WINDOW_REFRESH_S:
            self._drawn_at = now
            v.refresh()
        v.root.update()

    def wait(self, seconds: float) -> None:
        if self.viewer is None:
            super().wait(seconds)
            return
        end = time.monotonic() + max(0.0, seconds)
        while True:
            self._pump_window()
            left = end - time.monotonic()
            if left <= 0 or self.window_closed:
                return
            time.sleep(min(left, 0.005))

    def events(self) -> Iterator[Event]:
        if self.viewer is not None:
            self._pump_window()
        else:
            super().wait(POLL_S)
        yield from super().events()

    def close(self) -> None:
        if not self._closed:
            super().close()
            if self.viewer is not None:
                self.viewer.root.destroy()
                self.viewer = None
            self.board.close()
