"""Stand-in for libgpiod's Python binding, v2 API (``gpiod.Chip``, ``request_lines``,
``LineSettings``, ``gpiod.line.Direction/Value``) on simulated GPIO nets.

Register a chip with ``attach(path, nets)``; line offsets are net keys. Behaviour follows the
binding (bindings/python/gpiod in libgpiod 2.x): values are ``Value`` members (anything else
fails as the C extension does, for lack of ``.value``), requesting a line twice is EBUSY,
setting a line that is an input is EPERM, a released request raises RequestReleasedError.
"""
from __future__ import annotations

import errno
import sys
import types
from dataclasses import dataclass, field
from datetime import timedelta
from enum import Enum
from typing import Any, Iterable, Optional

from tinygl.hostsim.bus import Nets

api_version = "2.1.0"
__version__ = "2.1.0 (hostsim)"


class Value(Enum):
    INACTIVE = 0
    ACTIVE = 1


class Direction(Enum):
    AS_IS = 1
    INPUT = 2
    OUTPUT = 3


class Bias(Enum):
    AS_IS = 1
    UNKNOWN = 2
    DISABLED = 3
    PULL_UP = 4
    PULL_DOWN = 5


class Drive(Enum):
    PUSH_PULL = 1
    OPEN_DRAIN = 2
    OPEN_SOURCE = 3


class Edge(Enum):
    NONE = 1
    RISING = 2
    FALLING = 3
    BOTH = 4


class Clock(Enum):
    MONOTONIC = 1
    REALTIME = 2
    HTE = 3


@dataclass(repr=False)
class LineSettings:
    direction: Direction = Direction.AS_IS
    edge_detection: Edge = Edge.NONE
    bias: Bias = Bias.AS_IS
    drive: Drive = Drive.PUSH_PULL
    active_low: bool = False
    debounce_period: timedelta = field(default_factory=timedelta)
    event_clock: Clock = Clock.MONOTONIC
    output_value: Value = Value.INACTIVE


class ChipClosedError(Exception):
    def __init__(self) -> None:
        super().__init__("I/O operation on closed chip")


class RequestReleasedError(Exception):
    def __init__(self) -> None:
        super().__init__("GPIO lines have been released")


@dataclass(frozen=True)
class ChipInfo:
    name: str
    label: str
    num_lines: int


line = types.ModuleType("gpiod.line")
for _cls in (Value, Direction, Bias, Drive, Edge, Clock):
    setattr(line, _cls.__name__, _cls)
line_settings = types.ModuleType("gpiod.line_settings")
line_settings.LineSettings = LineSettings

_CHIPS: dict[str, tuple[Nets, int, dict[str, int]]] = {}
_BUSY: dict[str, set[int]] = {}


def attach(path: str, nets: Nets, *, num_lines: int = 54, names: dict[str, int] | None = None) -> None:
    """Make the GPIO chip ``path`` (e.g. /dev/gpiochip0) drive ``nets`` by line offset."""
    _CHIPS[path] = (nets, num_lines, dict(names or {}))
    _BUSY[path] = set()


def detach_all() -> None:
    _CHIPS.clear()
    _BUSY.clear()


def is_gpiochip_device(path: str) -> bool:
    return path in _CHIPS


def _raw(value: Any) -> int:
    if not isinstance(value, Value):
        raise AttributeError(f"'{type(value).__name__}' object has no attribute 'value'")
    return value.value


class LineRequest:
    """Requested lines of one chip (from ``Chip.request_lines``)."""

    def __init__(self, chip_path: str, settings: dict[int, LineSettings], lines: list, consumer: str) -> None:
        self._path = chip_path
        self._nets = _CHIPS[chip_path][0]
        self._names = _CHIPS[chip_path][2]
        self._settings = settings
        self._lines = lines
        self._live = True
        self.consumer = consumer
        for off, s in settings.items():
            self._apply(off, s)

    def _apply(self, off: int, s: LineSettings) -> None:
        net = self._nets[off]
        if s.bias in (Bias.PULL_UP, Bias.PULL_DOWN, Bias.DISABLED):
            net.set_pull({Bias.PULL_UP: 1, Bias.PULL_DOWN: 0}.get(s.bias))
        if s.direction == Direction.OUTPUT:
            self._drive(off, _raw(s.output_value))
        elif s.direction == Direction.INPUT:
            net.drive_mcu(None)

    def _drive(self, off: int, logical: int) -> None:
        s = self._settings[off]
        physical = logical ^ int(s.active_low)
        if s.drive == Drive.OPEN_DRAIN:
            self._nets[off].drive_mcu(0 if physical == 0 else None)
        else:
            self._nets[off].drive_mcu(physical)

    def __bool__(self) -> bool:
        return self._live

    def __enter__(self) -> "LineRequest":
        self._check()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.release()

    def _check(self) -> None:
        if not self._live:
            raise RequestReleasedError()

    def _offset(self, line: Any) -> int:
        if isinstance(line, str):
            if line not in self._names:
                raise ValueError(f"unknown line name: {line}")
            return self._names[line]
        return int(line)

    def release(self) -> None:
        self._check()
        _BUSY[self._path].difference_update(self._settings)
        self._live = False

    @property
    def offsets(self) -> list[int]:
        self._check()
        return list(self._settings)

    @property
    def lines(self) -> list:
        self._check()
        return list(self._lines)

    @property
    def num_lines(self) -> int:
        return len(self.offsets)

    @property
    def chip_name(self) -> str:
        self._check()
        return self._path.rsplit("/", 1)[-1]

    def get_value(self, line: Any) -> Value:
        return self.get_values([line])[0]

    def get_values(self, lines: Optional[Iterable] = None) -> list[Value]:
        self._check()
        out = []
        for ln in lines or self._lines:
            off = self._offset(ln)
            if off not in self._settings:
                raise OSError(errno.EINVAL, "Invalid argument")
            level = self._nets[off].level() ^ int(self._settings[off].active_low)
            out.append(Value(level))
        return out

    def set_value(self, line: Any, value: Value) -> None:
        self.set_values({line: value})

    def set_values(self, values: dict) -> None:
        self._check()
        resolved = {self._offset(ln): _raw(v) for ln, v in values.items()}
        for off in resolved:
            if off not in self._settings:
                raise OSError(errno.EINVAL, "Invalid argument")
            if self._settings[off].direction != Direction.OUTPUT:
                raise PermissionError(errno.EPERM, "Operation not permitted")
        for off, v in resolved.items():
            self._drive(off, v)

    def reconfigure_lines(self, config: dict) -> None:
        self._check()
        for key, s in _expand(config, self._offset).items():
            if key in self._settings:
                self._settings[key] = s or LineSettings()
                self._apply(key, self._settings[key])


def _expand(config: dict, to_offset: Any) -> dict[int, LineSettings | None]:
    out: dict[int, LineSettings | None] = {}
    for key, s in config.items():
        for ln in (key if isinstance(key, (tuple, list, frozenset, set)) else (key,)):
            out[to_offset(ln)] = s
    return out


class Chip:
    def __init__(self, path: str) -> None:
        if path not in _CHIPS:
            raise FileNotFoundError(errno.ENOENT, "No such file or directory", path)
        self._path: str | None = path

    def _check(self) -> str:
        if self._path is None:
            raise ChipClosedError()
        return self._path

    @property
    def path(self) -> str:
        return self._check()

    def close(self) -> None:
        self._check()
        self._path = None

    def __enter__(self) -> "Chip":
        self._check()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def get_info(self) -> ChipInfo:
        path = self._check()
        name = path.rsplit("/", 1)[-1]
        return ChipInfo(name, "hostsim-gpio", _CHIPS[path][1])

    def line_offset_from_id(self, id: Any) -> int:
        path = self._check()
        if isinstance(id, int):
            return id
        if id not in _CHIPS[path][2]:
            raise OSError(errno.ENOENT, "No such file or directory")
        return _CHIPS[path][2][id]

    def request_lines(self, config: dict, consumer: str | None = None, event_buffer_size: int | None = None,
                      output_values: dict | None = None) -> LineRequest:
        path = self._check()
        num = _CHIPS[path][1]
        settings: dict[int, LineSettings] = {}
        lines: list = []
        for off, s in _expand(config, self.line_offset_from_id).items():
            if not 0 <= off < num:
                raise ValueError(f"offset {off} out of range for a chip of {num} lines")
            settings[off] = LineSettings(**vars(s)) if s is not None else LineSettings()
            lines.append(off)
        for ln, v in (output_values or {}).items():
            settings[self.line_offset_from_id(ln)].output_value = v
        if _BUSY[path] & set(settings):
            raise OSError(errno.EBUSY, "Device or resource busy")
        _BUSY[path].update(settings)
        return LineRequest(path, settings, lines, consumer or "?")


def request_lines(path: str, *args: Any, **kwargs: Any) -> LineRequest:
    with Chip(path) as chip:
        return chip.request_lines(*args, **kwargs)


def modules() -> dict[str, types.ModuleType]:
    """The sys.modules entries that make ``import gpiod`` / ``from gpiod.line import ...`` find this."""
    return {"gpiod": sys.modules[__name__], "gpiod.line": line, "gpiod.line_settings": line_settings}
