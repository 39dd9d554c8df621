"""Run a Python script with a perf map of numba's machine code, so `perf report` names the compiled functions.

numba's JIT code shows in perf as anonymous addresses. This runs a script (``runpy``) after hooking numba's code
libraries: each keeps the ELF object it was loaded from numba's disk cache (or compiled into), and at exit the function
symbols of those objects, at the addresses numba's engine gave them, are written to /tmp/perf-<pid>.map, which
perf reads when reporting. Functions numba inlined show under their caller. Usage:

    perf record -e cpu-clock -F 4000 -o perf.data .venv/bin/python bench/perf_map.py bench/raster.py --case ...
    perf report -i perf.data --no-children --sort dso,sym

It hooks numba's private CPUCodeLibrary._set_compiled_object (numba 0.68): a profiling aid, not part of tinygl.
"""
from __future__ import annotations

import atexit
import gc
import os
import runpy
import struct
import sys

from numba.core import codegen
from numba.core.dispatcher import Dispatcher

_OBJECTS: list[tuple[object, bytes]] = []
_SHT_SYMTAB, _STT_FUNC = 2, 2


def _keep_objects() -> None:
    """Make every numba code library remember its object code (numba drops it once it is loaded)."""
    original = codegen.CPUCodeLibrary._set_compiled_object

    def keep(self, value):
        _OBJECTS.append((self, bytes(value)))
        return original(self, value)
    codegen.CPUCodeLibrary._set_compiled_object = keep


def elf_functions(obj: bytes) -> list[tuple[str, int]]:
    """(name, size) of the function symbols of a little-endian ELF64 object."""
    shoff, = struct.unpack_from("<Q", obj, 0x28)
    shentsize, shnum = struct.unpack_from("<HH", obj, 0x3A)
    sections = [struct.unpack_from("<IIQQQQIIQQ", obj, shoff + i * shentsize) for i in range(shnum)]
    found = []
    for sec in sections:
        if sec[1] != _SHT_SYMTAB:
            continue
        strtab = sections[sec[6]][4]
        for at in range(sec[4], sec[4] + sec[5], 24):
            name_at, info, _, _, _, size = struct.unpack_from("<IBBHQQ", obj, at)
            if info & 0xF == _STT_FUNC and size:
                start = strtab + name_at
                found.append((obj[start:obj.index(b"\0", start)].decode(), size))
    return found


def _compiled_here() -> list[tuple[object, bytes]]:
    """(library, object code) of the cache=True functions this process compiled: numba keeps their object until
    it saves it to the cache (functions without a disk cache keep none and stay unnamed)."""
    found = []
    for value in gc.get_objects():
        try:
            is_dispatcher = isinstance(value, Dispatcher)
        except ReferenceError:   # a dead weak proxy
            continue
        if is_dispatcher:
            for result in list(value.overloads.values()):
                obj = getattr(result.library, "_compiled_object", None)
                if obj:
                    found.append((result.library, bytes(obj)))
    return found


def write_map(path: str | None = None) -> int:
    """Write the perf map of every kept or freshly compiled library's functions; returns how many it names."""
    rows = set()
    for library, obj in _OBJECTS + _compiled_here():
        for name, size in elf_functions(obj):
            try:
                address = library._codegen._engine.get_function_address(name)
            except Exception:   # a symbol the engine did not load (numba's helpers, or a freed library)
                continue
            if address:
                rows.add((address, size, name))
    with open(path or f"/tmp/perf-{os.getpid()}.map", "w") as out:
        out.writelines(f"{a:x} {s:x} {n}\n" for a, s, n in sorted(rows))
    return len(rows)


def main(argv: list[str]) -> None:
    if not argv:
        raise SystemExit("usage: perf_map.py SCRIPT [ARGS...]")
    _keep_objects()
    atexit.register(write_map)
    sys.argv = argv
    sys.path.insert(0, os.path.dirname(os.path.abspath(argv[0])))   # as python SCRIPT would
    runpy.run_path(argv[0], run_name="__main__")


if __name__ == "__main__":
    main(sys.argv[1:])
