"""Device entry point: board from config.py, link from the board, then feed/tick forever.

On the device this file runs at boot (``__name__ == "__main__"``); ``run()`` is the entry for
anything else that wants the loop. A board with an uncalibrated XPT2046 runs the 3-point
calibration first (calibrate.py), since resistive touch is useless without it.

The link disables Ctrl-C (binary data may contain 0x03), so the REPL is only reachable before
it starts: for BOOT_GRACE_MS after reset Ctrl-C still works (mpremote connecting then gets the
REPL), and holding any board button at boot skips the protocol loop altogether.
"""
import gc
import time

import machine

import boards
import config
import linkio
from device import Device


def first_run_calibration(dev):
    """Calibrate resistive touch once, when no calibration file exists yet."""
    import calibrate
    tcfg = dev.board.get("touch")
    if not tcfg or tcfg.get("driver") != "xpt2046" or calibrate.load() is not None:
        return
    m = calibrate.run(dev.panel, dev.inputs.touch)
    if m is not None:
        dev.inputs.matrix = m


BOOT_GRACE_MS = 2000


def button_held(board):
    """True if any of the board's buttons (active low) is pressed right now."""
    for num in (board.get("buttons") or {}).values():
        if not machine.Pin(num, machine.Pin.IN, machine.Pin.PULL_UP).value():
            return True
    return False


def run():
    board = boards.load(config.BOARD)
    time.sleep_ms(getattr(config, "BOOT_GRACE_MS", BOOT_GRACE_MS))  # Ctrl-C still works here
    if button_held(board):
        return  # safe mode: stay in the REPL
    link = linkio.open_link(board.get("link") or {"kind": "usb"})
    dev = Device(board, link.write)
    first_run_calibration(dev)
    gc.collect()
    readinto = link.readinto
    receive = dev.receive
    tick = dev.tick
    while True:
        try:
            receive(readinto)
            tick()
        except Exception:  # stdout is the link: no traceback; count it and keep serving
            dev.loop_errors += 1


if __name__ == "__main__":
    run()
