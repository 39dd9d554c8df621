"""The animation and event loop: the book's init()/render()/requestAnimFrame, on any display.

An example is a module (or object) with ``init(gl) -> scene`` and ``render(gl, scene, frame)``,
and optionally ``on_event(scene, event)`` and ``FRAMES`` (how many frames make one run). Frames are
numbered, not timed, so every run of an example gives the same pixels. An interactive example
instead has ``start(window)`` (tinygl.loop: listeners, timers, requestAnimFrame) and optionally
``KEYMAP`` (board button -> key for its keydown listeners).
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path
from types import ModuleType
from typing import Callable, Iterator

import numpy as np

from tinygl import examples as examples_package

DEFAULT_DISPLAY = "sim"
DEFAULT_SIZE = (240, 240)


def frames(example, gl, count: int, on_frame: Callable[[int], None] | None = None,
           events: Callable[[], Iterator] | None = None) -> Iterator[np.ndarray]:
    """Run ``example`` for ``count`` frames on context ``gl``, yielding the framebuffer after each."""
    import tinygl

    scene = example.init(gl)
    handler = getattr(example, "on_event", None)
    for n in range(count):
        if events is not None and handler is not None:
            for event in events():
                handler(scene, event)
        example.render(gl, scene, n)
        if on_frame is not None:
            on_frame(n)
        yield tinygl.framebuffer(gl)


def parse_args(argv: list[str] | None, frames_default: int) -> argparse.Namespace:
    """Command-line options shared by every example: where to show it, how many frames, how fast."""
    parser = argparse.ArgumentParser(description="Run a tinygl example on a display.")
    parser.add_argument("--display", default=DEFAULT_DISPLAY,
                        help="sim | sim:BOARD | serial:PORT_OR_URL | spi:BUS.DEV?dc=..&rst=..&panel=.. | png:DIR "
                             f"(default {DEFAULT_DISPLAY})")
    parser.add_argument("--frames", type=int, default=frames_default, help="frames to render")
    parser.add_argument("--fps", type=float, default=0.0, help="frame-rate cap (0: as fast as the link allows)")
    parser.add_argument("--size", default=None, help="WxH for displays without a fixed size (png)")
    parser.add_argument("--seconds", type=float, default=None,
                        help="interactive examples: stop after this long (default: until the window closes)")
    parser.add_argument("--fps-overlay", action="store_true", help="interactive examples: show the frame rate")
    return parser.parse_args(argv)


def _size(spec: str | None) -> tuple[int, int]:
    if not spec:
        return DEFAULT_SIZE
    w, h = spec.lower().split("x")
    return int(w), int(h)


def run(example: ModuleType, argv: list[str] | None = None) -> list[dict]:
    """Open the display named on the command line and show ``example`` on it; returns per-frame stats."""
    import tinygl
    from tinygl.compile_notice import compile_notice
    from tinygl.display import open_display

    if hasattr(example, "start"):
        return _run_interactive(example, argv)
    args = parse_args(argv, getattr(example, "FRAMES", 1))
    width, height = _size(args.size)
    stats = []
    with compile_notice(), open_display(args.display, width=width, height=height) as display:
        gl = tinygl.create_context(display.width, display.height)
        start = time.monotonic()
        for n, fb in enumerate(frames(example, gl, args.frames, events=display.events)):
            stats.append(display.show(fb))
            if args.fps > 0:
                time.sleep(max(0.0, start + (n + 1) / args.fps - time.monotonic()))
        elapsed = time.monotonic() - start
    sent = sum(s.get("bytes_sent", 0) for s in stats)
    name = (example.__doc__ or example.__name__).split()[0]
    print(f"{name}: {len(stats)} frames on {args.display} in {elapsed:.2f} s"
          + (f", {sent / max(1, len(stats)) / 1024:.1f} KiB per frame sent" if sent else ""))
    return stats


def _run_interactive(example: ModuleType, argv: list[str] | None) -> list[dict]:
    """An example written for tinygl.loop (``start(window)``): run it until --frames / --seconds, or
    until its simulated window is closed (``--display "sim:BOARD?window=1"``)."""
    from tinygl.display import open_display
    from tinygl.loop import run as run_loop

    args = parse_args(argv, 0)
    width, height = _size(args.size)
    with open_display(args.display, width=width, height=height) as display:
        window = run_loop(example, display, frames=args.frames or None, seconds=args.seconds,
                          keymap=getattr(example, "KEYMAP", None), fps_overlay=args.fps_overlay)
    name = (example.__doc__ or example.__name__).split()[0]
    print(f"{name}: {window.frames} frames on {args.display} in {window.now() / 1000:.2f} s "
          f"({window.fps:.1f} fps at the end)")
    return window.stats


def dynamic_attribute(gl, program, name: str, size: int, capacity: int):
    """An attribute buffer of ``capacity`` vertices to fill with bufferSubData as input arrives
    (the book's ``gl.bufferData(gl.ARRAY_BUFFER, 8 * maxNumVertices, gl.STATIC_DRAW)``)."""
    buffer = gl.createBuffer()
    gl.bindBuffer(gl.ARRAY_BUFFER, buffer)
    gl.bufferData(gl.ARRAY_BUFFER, 4 * size * capacity, gl.STATIC_DRAW)
    location = gl.getAttribLocation(program, name)
    gl.vertexAttribPointer(location, size, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(location)
    return buffer


def setup_program(gl, vshader, fshader, clear_color=(1.0, 1.0, 1.0, 1.0), depth_test: bool = False):
    """The start of every book init(): full-canvas viewport, clear colour, optional depth test, the program in use."""
    import tinygl

    gl.viewport(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight)
    gl.clearColor(*clear_color)
    if depth_test:
        gl.enable(gl.DEPTH_TEST)
    program = tinygl.create_program(gl, vshader, fshader)
    gl.useProgram(program)
    return program


def attribute(gl, program, name: str, data, size: int) -> None:
    """createBuffer, bufferData, vertexAttribPointer(FLOAT) and enable: the lines every book program repeats."""
    gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer())
    gl.bufferData(gl.ARRAY_BUFFER, np.ascontiguousarray(data, dtype=np.float32), gl.STATIC_DRAW)
    location = gl.getAttribLocation(program, name)
    gl.vertexAttribPointer(location, size, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(location)


EXAMPLES_DIR = Path(examples_package.__file__).resolve().parent  # the repository's examples/, as tinygl.examples


def load_example(name_or_path: str) -> ModuleType:
    """Import an example by file path or by name from the examples folder (tinygl.examples).

    The example's folder goes on sys.path, so examples can build on each other (cubev imports cube).
    """
    import importlib.util
    import sys

    path = Path(name_or_path)
    if not path.suffix:
        path = EXAMPLES_DIR / f"{name_or_path}.py"
    if not path.exists():
        raise FileNotFoundError(f"no example {name_or_path!r} (looked for {path})")
    if str(path.parent) not in sys.path:
        sys.path.insert(0, str(path.parent))
    spec = importlib.util.spec_from_file_location(f"tinygl_example_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
