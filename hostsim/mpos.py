"""Stand-ins for MicroPython's ``os`` and ``gc`` on the device's own filesystem directory."""
from __future__ import annotations

import os as _os
import types
from pathlib import Path
from typing import Any

from tinygl.hostsim.hardware import Hardware

HEAP_BYTES = 192 * 1024       # about what an RP2040 MicroPython build leaves for the heap


def device_path(hw: Hardware, path: Any) -> Path:
    """A device path ("/x", "x") -> the host file under the device's filesystem directory."""
    p = str(path)
    rel = Path(p.lstrip("/"))
    if ".." in rel.parts:
        raise OSError(2, "ENOENT")
    return hw.fs_dir / rel


def make_open(hw: Hardware) -> Any:
    def device_open(file: Any, mode: str = "r", *args: Any, **kw: Any) -> Any:
        return open(device_path(hw, file), mode, *args, **kw)
    return device_open


def make_os(hw: Hardware) -> types.ModuleType:
    m = types.ModuleType("os")
    m.listdir = lambda path="": sorted(_os.listdir(device_path(hw, path)))
    m.ilistdir = lambda path="": iter((n, 0x4000 if (device_path(hw, path) / n).is_dir() else 0x8000, 0)
                                      for n in m.listdir(path))
    def stat(path: Any) -> tuple:
        st = _os.stat(device_path(hw, path))
        return (0x4000 if Path(device_path(hw, path)).is_dir() else 0x8000, 0, 0, 0, 0, 0, st.st_size, 0, 0, 0)
    m.stat = stat
    m.remove = lambda path: _os.remove(device_path(hw, path))
    m.rename = lambda a, b: _os.rename(device_path(hw, a), device_path(hw, b))
    m.mkdir = lambda path: _os.mkdir(device_path(hw, path))
    m.rmdir = lambda path: _os.rmdir(device_path(hw, path))
    m.getcwd = lambda: "/"
    m.sync = lambda: None
    m.urandom = lambda n: bytes((hw.seed * 1103515245 + 12345 + i * 2654435761) >> 16 & 0xFF for i in range(n))
    m.uname = lambda: types.SimpleNamespace(sysname=hw.platform, nodename=hw.platform, release="1.23.0",
                                            version="v1.23.0 (hostsim)", machine=hw.machine_name)
    m.statvfs = lambda path: (4096, 4096, 352, 300, 300, 0, 0, 0, 0, 255)
    m.dupterm = lambda stream=None, index=0: None
    return m


def make_gc(hw: Hardware) -> types.ModuleType:
    m = types.ModuleType("gc")
    state = {"enabled": True}
    m.collect = lambda: None
    m.mem_free = lambda: HEAP_BYTES // 2
    m.mem_alloc = lambda: HEAP_BYTES // 2
    m.enable = lambda: state.update(enabled=True)
    m.disable = lambda: state.update(enabled=False)
    m.isenabled = lambda: state["enabled"]
    m.threshold = lambda amount=None: -1 if amount is None else None
    return m
