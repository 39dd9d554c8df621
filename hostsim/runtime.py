"""Firmware loader: runs the unmodified MicroPython firmware under CPython, one namespace per device.

Each simulated device gets its own module table. A custom ``__import__`` (in the builtins of every
module it loads) maps MicroPython's module names to that device's stand-ins (machine, micropython,
time, sys, select, os, gc), passes through the few CPython modules whose MicroPython
counterparts behave the same for our purposes (struct, binascii, array, ...), loads the
firmware's own flat modules from the device's filesystem directory, and refuses everything else
with ImportError, as MicroPython would. CPython's real time/sys are never touched, so several
boards can share one process.
"""
from __future__ import annotations

import builtins
import importlib
import types
from pathlib import Path
from typing import Any

from tinygl.hostsim import machine as sim_machine
from tinygl.hostsim import micropython as sim_micropython
from tinygl.hostsim import mpos, mpselect, mpsys, mptime
from tinygl.hostsim.hardware import Hardware

# MicroPython modules whose CPython namesakes serve (the "u" prefixed aliases included).
PASSTHROUGH = {"struct", "binascii", "array", "math", "errno", "collections", "io", "json", "re",
               "random", "heapq", "hashlib"}
ALIASES = {"u" + n: n for n in PASSTHROUGH | {"time", "sys", "select", "os"}}


class Firmware:
    """The firmware loaded for one device: ``import_module(name)`` as the device would import it."""

    def __init__(self, hw: Hardware) -> None:
        self.hw = hw
        self.modules: dict[str, Any] = {}
        self.builtins = dict(vars(builtins))
        self.builtins["__import__"] = self._import
        self.builtins["open"] = mpos.make_open(hw)
        self.builtins["print"] = self._print
        self.builtins.update(sim_micropython.VIPER_BUILTINS)
        self.modules.update({
            "machine": sim_machine.make_module(hw),
            "micropython": sim_micropython.make_module(hw),
            "time": mptime.make_module(hw),
            "select": mpselect.make_module(hw),
            "os": mpos.make_os(hw),
            "gc": mpos.make_gc(hw),
        })
        self.modules["sys"] = mpsys.make_module(hw, self.modules)

    def _print(self, *args: Any, sep: str = " ", end: str = "\n", file: Any = None, **_kw: Any) -> None:
        (file or self.modules["sys"].stdout).write(sep.join(str(a) for a in args) + end)

    def import_module(self, name: str) -> Any:
        """The module ``name`` (dotted for packages) as seen by this device."""
        self._import(name, fromlist=("__name__",))
        return self.modules[name]

    def _find_source(self, name: str) -> tuple[Path, bool] | None:
        rel = Path(*name.split("."))
        pkg = self.hw.fs_dir / rel / "__init__.py"
        if pkg.is_file():
            return pkg, True
        mod = self.hw.fs_dir / rel.with_suffix(".py")
        if mod.is_file():
            return mod, False
        return None

    def _load(self, name: str) -> Any:
        if name in self.modules:
            return self.modules[name]
        canonical = ALIASES.get(name, name)
        if canonical in self.modules:
            return self.modules[canonical]
        if canonical in PASSTHROUGH:
            mod = importlib.import_module(canonical)
            self.modules[name] = mod
            return mod
        if "." in name:
            parent = self._load(name.rsplit(".", 1)[0])
        found = self._find_source(name)
        if found is None:
            raise ImportError(f"no module named '{name}'")
        path, is_pkg = found
        mod = types.ModuleType(name)
        mod.__file__ = "/" + path.relative_to(self.hw.fs_dir).as_posix()
        mod.__dict__["__builtins__"] = self.builtins
        mod.__package__ = name if is_pkg else name.rpartition(".")[0]
        if is_pkg:
            mod.__path__ = [str(path.parent)]
        self.modules[name] = mod
        try:
            code = compile(path.read_text(), str(path), "exec")
            exec(code, mod.__dict__)
        except BaseException:
            del self.modules[name]
            raise
        if "." in name:
            setattr(parent, name.rsplit(".", 1)[1], mod)
        return mod

    def _import(self, name: str, globals: dict | None = None, locals: dict | None = None,
                fromlist: Any = (), level: int = 0) -> Any:
        if level:
            package = (globals or {}).get("__package__") or ""
            if not package:
                raise ImportError("attempted relative import with no known parent package")
            base = package.rsplit(".", level - 1)[0] if level > 1 else package
            name = f"{base}.{name}" if name else base
        mod = self._load(name)
        if fromlist:
            for item in fromlist:
                if item != "*" and not hasattr(mod, item) and getattr(mod, "__path__", None):
                    try:
                        self._load(f"{name}.{item}")
                    except ImportError:
                        pass
            return mod
        return self._load(name.split(".")[0])


def load_firmware(device: Any) -> Firmware:
    """A fresh firmware namespace for a device: a ``Hardware`` or anything with ``.hw`` (a SimBoard).
    Its filesystem directory must hold the firmware files."""
    return Firmware(getattr(device, "hw", device))
