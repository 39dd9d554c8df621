"""Run the firmware's on-panel 3-point touch calibration on a simulated board, with a finger that
looks at the glass: when a crosshair appears it taps the crosshair's centre, as a person would.

The firmware's main.py runs the calibration at first boot when the device has no calibration
file; ``calibrate(board)`` does the same (main.first_run_calibration) and returns the matrix the
firmware stored in touch_cal.txt, which the device reloads at every boot after.
"""
from __future__ import annotations

import numpy as np

from tinygl.hostsim.board import SimBoard
from tinygl.hostsim.hardware import SimulationStopped

LOOK_EVERY_US = 50_000     # the finger checks the glass this often
TARGET = 0xFFFF            # firmware/calibrate.py draws white crosshairs on black


def crosshair(glass: np.ndarray) -> tuple[int, int] | None:
    """Centre (x, y) of the crosshair on the glass: the row and the column with the most target pixels."""
    mask = glass == TARGET
    if mask.sum() < 10:
        return None
    return int(np.argmax(mask.sum(axis=0))), int(np.argmax(mask.sum(axis=1)))


def calibrate(board: SimBoard, hold_ms: float = 150, timeout_ms: int = 20_000) -> tuple[float, ...] | None:
    """Run main.first_run_calibration on ``board`` (XPT2046 without a calibration file) with a finger
    tapping each crosshair where it shows on the glass; returns the stored matrix (None if the
    calibration did not finish within ``timeout_ms`` of simulated time)."""
    main = board.firmware.import_module("main")
    calibrate_mod = board.firmware.import_module("calibrate")
    clock, seen = board.clock, []

    def look() -> None:
        where = crosshair(board.panel.visible())
        if where is not None and where not in seen and not board.touch_surface.down:
            seen.append(where)
            board.gestures.tap(*where, hold_ms=hold_ms)
        if len(seen) < len(calibrate_mod.TARGETS):
            clock.call_later(LOOK_EVERY_US, look)

    clock.call_later(LOOK_EVERY_US, look)
    with board.lock:
        board.hw.stop_at_us = clock.now_us + timeout_ms * 1000
        try:
            main.first_run_calibration(board.device)
        except SimulationStopped:
            return None
        finally:
            board.hw.stop_at_us = None
    return calibrate_mod.load()
