"""SimDisplay: the in-process simulated board of hostsim (firmware on a simulated MCU and panel)."""
from __future__ import annotations

from tinygl.display.base import LinkDisplay


class SimDisplay(LinkDisplay):
    """hostsim.board.SimBoard behind a hostsim.link.SimLink, in simulated time ("<pico board>-emu":
    hostsim.emupico.EmuPicoBoard, the firmware on an emulated RP2040 running MicroPython).

    ``link`` keyword arguments go to SimLink (bytes_per_s, latency_s, seed, down/up Faults...).
    ``board`` is the SimBoard: ``board.glass()`` is what the panel shows.
    """

    def __init__(self, board: str = "pico-st7789", *, seed: int = 0, ack_timeout: float = 0.5,
                 max_retries: int = 6, budget_bytes: int | None = None, tile: tuple[int, int] = (16, 8),
                 target_fps: float | None = None, **link) -> None:
        from tinygl.hostsim.emupico import open_board
        from tinygl.hostsim.link import SimLink

        self.board = open_board(board, seed=seed)
        self.link = SimLink(self.board, seed=seed, **link)
        try:
            super().__init__(self.link, "sim:" + board, ack_timeout, max_retries, budget_bytes, tile, target_fps)
        except BaseException:
            self.board.close()
            raise

    def close(self) -> None:
        if not self._closed:
            super().close()
            self.board.close()
