"""Say what a first run's numba compilation is doing: one line up front, then a kernel counter.

numba compiles each of tinygl's kernels on its first call and caches the machine code on disk
(``cache=True``), so later runs only load it. numba's "numba:compile" event fires only on a cache
miss, so nothing is printed once the cache is warm.
"""
from __future__ import annotations

import sys
import time
from contextlib import contextmanager
from typing import Iterator, TextIO

from numba.core import event

# The demo's first run from a clean cache on a 2-core machine (bench/README.md has the measurement).
FIRST_RUN_SECONDS = 100
_active = False


class CompileNotice(event.Listener):
    """Prints a header at the first compiled tinygl kernel, then ``[n] module.kernel  t s`` as each starts."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream
        self.tty = stream.isatty()
        self.started: float | None = None
        self.kernels: list[str] = []

    def on_start(self, ev: event.Event) -> None:
        func = getattr(ev.data["dispatcher"], "py_func", None)
        module = getattr(func, "__module__", "") or ""
        if not module.startswith("tinygl"):
            return
        if self.started is None:
            self.started = time.monotonic()
            print(f"tinygl: compiling the rasterizer once, about {FIRST_RUN_SECONDS} s; cached afterwards",
                  file=self.stream, flush=True)
        name = f"{module.removeprefix('tinygl.')}.{func.__name__}"
        if name in self.kernels:
            return
        self.kernels.append(name)
        line = f"  [{len(self.kernels)}] {name}  {time.monotonic() - self.started:.0f} s"
        if self.tty:
            print("\r" + line.ljust(72), end="", file=self.stream, flush=True)
        elif len(self.kernels) % 10 == 1:  # a log file gets a line now and then, not one per kernel
            print(line, file=self.stream, flush=True)

    def on_end(self, ev: event.Event) -> None:
        """Nothing per kernel: the summary is printed when the run leaves ``compile_notice``."""

    def summary(self) -> None:
        if self.started is not None:
            print(("\n" if self.tty else "") + f"tinygl: compiled {len(self.kernels)} kernels in "
                  f"{time.monotonic() - self.started:.0f} s (cached for the next run)", file=self.stream, flush=True)


@contextmanager
def compile_notice(stream: TextIO | None = None) -> Iterator[CompileNotice | None]:
    """While active, report tinygl kernels numba compiles (cache misses) on ``stream`` (stderr).

    Nested uses are silent: the outermost one reports.
    """
    global _active
    if _active:
        yield None
        return
    notice = CompileNotice(stream or sys.stderr)
    _active = True
    try:
        with event.install_listener("numba:compile", notice):
            yield notice
    finally:
        _active = False
        notice.summary()
