"""Stand-in for the ``RPi.GPIO`` module (0.7 API) on simulated GPIO nets, so unmodified Pi programs
and libraries that use it (luma.lcd, Adafruit's and Pimoroni's older drivers) run on hostsim.

``attach(nets)`` (hostsim.pi.SimPi does it) makes BCM line numbers net keys. Behaviour follows
RPi.GPIO: a numbering mode must be set first (RuntimeError otherwise), BOARD numbers are header
pins mapped to BCM, output() on a channel not set up as an output is a RuntimeError, setup()
accepts a list of channels, output() a list of channels with one value or a value per channel;
PWM drives the line high while the duty cycle is above zero (no waveform is modelled).
"""
from __future__ import annotations

import sys
import types
from typing import Any

from tinygl.hostsim.bus import Nets

BOARD, BCM = 10, 11
OUT, IN = 0, 1
LOW, HIGH = 0, 1
PUD_OFF, PUD_DOWN, PUD_UP = 20, 21, 22
RISING, FALLING, BOTH = 31, 32, 33
VERSION = "0.7.1 (hostsim)"
RPI_INFO = {"P1_REVISION": 3, "REVISION": "c03114", "TYPE": "Pi 4 Model B", "MANUFACTURER": "Sony",
            "PROCESSOR": "BCM2711", "RAM": "4G"}
# 40-pin header: physical pin -> BCM number (the pins that are GPIOs).
HEADER_TO_BCM = {3: 2, 5: 3, 7: 4, 8: 14, 10: 15, 11: 17, 12: 18, 13: 27, 15: 22, 16: 23, 18: 24, 19: 10,
                 21: 9, 22: 25, 23: 11, 24: 8, 26: 7, 27: 0, 28: 1, 29: 5, 31: 6, 32: 12, 33: 13, 35: 19,
                 36: 16, 37: 26, 38: 20, 40: 21}

_state: dict[str, Any] = {"nets": None, "mode": None, "dirs": {}, "warnings": True}


def attach(nets: Nets) -> None:
    """Make the simulated Pi's header lines (BCM numbers as net keys) what RPi.GPIO drives."""
    _state.update(nets=nets, mode=None, dirs={})


def detach_all() -> None:
    _state.update(nets=None, mode=None, dirs={})


def _bcm(channel: int) -> int:
    mode = _state["mode"]
    if mode is None:
        raise RuntimeError("Please set pin numbering mode using GPIO.setmode(GPIO.BOARD) or GPIO.setmode(GPIO.BCM)")
    if _state["nets"] is None:
        raise RuntimeError("Not running on a RPi!")
    if mode == BOARD:
        if channel not in HEADER_TO_BCM:
            raise ValueError("The channel sent is invalid on a Raspberry Pi")
        return HEADER_TO_BCM[channel]
    if not 0 <= int(channel) <= 27:
        raise ValueError("The channel sent is invalid on a Raspberry Pi")
    return int(channel)


def _channels(channel: Any) -> list[int]:
    return list(channel) if isinstance(channel, (list, tuple)) else [channel]


def setmode(mode: int) -> None:
    if mode not in (BOARD, BCM):
        raise ValueError("An invalid mode was passed to setmode()")
    if _state["mode"] not in (None, mode):
        raise ValueError("A different mode has already been set!")
    _state["mode"] = mode


def getmode() -> int | None:
    return _state["mode"]


def setwarnings(flag: bool) -> None:
    _state["warnings"] = bool(flag)


def setup(channel: Any, direction: int, pull_up_down: int = PUD_OFF, initial: int = -1) -> None:
    for ch in _channels(channel):
        line = _bcm(ch)
        net = _state["nets"][line]
        if direction == OUT:
            _state["dirs"][line] = OUT
            net.set_pull(None)
            if initial != -1:
                net.drive_mcu(1 if initial else 0)
        elif direction == IN:
            _state["dirs"][line] = IN
            net.drive_mcu(None)
            net.set_pull({PUD_UP: 1, PUD_DOWN: 0}.get(pull_up_down))
        else:
            raise ValueError("An invalid direction was passed to setup()")


def output(channel: Any, value: Any) -> None:
    chans = _channels(channel)
    values = list(value) if isinstance(value, (list, tuple)) else [value] * len(chans)
    if len(values) != len(chans):
        raise RuntimeError("Number of channels != number of values")
    for ch, v in zip(chans, values):
        line = _bcm(ch)
        if _state["dirs"].get(line) != OUT:
            raise RuntimeError("The GPIO channel has not been set up as an OUTPUT")
        _state["nets"][line].drive_mcu(1 if v else 0)


def input(channel: int) -> int:  # noqa: A001 - RPi.GPIO's name
    line = _bcm(channel)
    if line not in _state["dirs"]:
        raise RuntimeError("You must setup() the GPIO channel first")
    return _state["nets"][line].level()


def cleanup(channel: Any = None) -> None:
    """Return the channels (all set-up ones by default) to inputs; forget the numbering mode when all go."""
    lines = list(_state["dirs"]) if channel is None else [_bcm(c) for c in _channels(channel)]
    for line in lines:
        if _state["dirs"].pop(line, None) is not None:
            _state["nets"][line].drive_mcu(None)
    if channel is None or not _state["dirs"]:
        _state["mode"] = None


class PWM:
    """Software PWM on a channel set up as an output: the line is high while the duty cycle is above 0."""

    def __init__(self, channel: int, frequency: float) -> None:
        self.line = _bcm(channel)
        if _state["dirs"].get(self.line) != OUT:
            raise RuntimeError("You must setup() the GPIO channel as an output first")
        self.frequency, self.duty = float(frequency), 0.0

    def start(self, duty: float) -> None:
        self.ChangeDutyCycle(duty)

    def ChangeDutyCycle(self, duty: float) -> None:
        if not 0.0 <= duty <= 100.0:
            raise ValueError("dutycycle must have a value from 0.0 to 100.0")
        self.duty = float(duty)
        _state["nets"][self.line].drive_mcu(1 if duty > 0 else 0)

    def ChangeFrequency(self, frequency: float) -> None:
        self.frequency = float(frequency)

    def stop(self) -> None:
        _state["nets"][self.line].drive_mcu(0)


def modules() -> dict[str, types.ModuleType]:
    """The sys.modules entries that make ``import RPi.GPIO as GPIO`` find this module."""
    package = types.ModuleType("RPi")
    package.GPIO = sys.modules[__name__]  # type: ignore[attr-defined]
    package.__path__ = []  # a package, so "RPi.GPIO" resolves through sys.modules
    return {"RPi": package, "RPi.GPIO": sys.modules[__name__]}

