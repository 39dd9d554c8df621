"""python -m tinygl.hostsim: serve a simulated board over a TCP socket or a pty, optionally with a viewer.

    python -m tinygl.hostsim --board pico-st7789 --listen socket://127.0.0.1:7777 [--capture DIR] [--headless]
    python -m tinygl.hostsim --board pico-ili9341 --pty        # prints the pty path to open
    python -m tinygl.hostsim ... --input taps.jsonl --control socket://127.0.0.1:7778   # scripted fingers

Any tinygl program then opens it as real hardware: serial:socket://127.0.0.1:7777 or serial:<pty path>.
"""
from __future__ import annotations

import argparse
import signal
import sys
import threading

from tinygl.hostsim.board import board_names
from tinygl.hostsim.capture import FrameCapture, GifRecorder
from tinygl.hostsim.control import start_inputs
from tinygl.hostsim.emupico import EmulatorError, emulated_board_names, open_board
from tinygl.hostsim.link import StreamServer, parse_faults


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(prog="python -m tinygl.hostsim", description=__doc__.splitlines()[0])
    p.add_argument("--board", default="pico-st7789",
                   help=f"one of: {', '.join(board_names() + emulated_board_names())} (-emu: an emulated RP2040"
                        " running MicroPython, docs/hostsim.md)")
    where = p.add_mutually_exclusive_group(required=True)
    where.add_argument("--listen", metavar="URL", help="socket://HOST:PORT (port 0 picks a free one)")
    where.add_argument("--pty", action="store_true", help="create a pty pair and print the path to open")
    p.add_argument("--capture", metavar="DIR", help="after each completed frame: DIR/frame_N.png + DIR/frames.jsonl")
    p.add_argument("--gif", metavar="FILE", help="write the completed frames as an animated GIF on exit")
    p.add_argument("--headless", action="store_true", help="no viewer window")
    p.add_argument("--zoom", type=int, default=2, help="viewer zoom factor")
    p.add_argument("--seed", type=int, default=0, help="seed for power-on GRAM, touch noise, bounce")
    p.add_argument("--touch", choices=["ft6x36", "cst816s"], help="capacitive controller for boards with I2C touch")
    p.add_argument("--input", metavar="FILE", help="timed gestures, one JSON line each (hostsim/script.py), "
                                                   "counted from when the first client connects")
    p.add_argument("--control", metavar="URL", help="socket://HOST:PORT accepting gesture lines while serving")
    p.add_argument("--faults", metavar="SPEC", default="",
                   help="inject faults, e.g. flip=1e-5,drop=1e-5,stall=1e-3,stall_s=0.02,reset=0.01,unplug=0.005 "
                        "(per byte both ways; stall per chunk; reset and unplug per second; docs/hostsim.md)")
    p.add_argument("--blank", action="store_true",
                   help="-emu boards: MicroPython alone on a blank flash, at its REPL (to install the firmware on)")
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    try:
        extra = {"firmware": False} if args.blank else {}
        board = open_board(args.board, seed=args.seed, touch_driver=args.touch, tick_us=2_000, **extra)
        down, up = parse_faults(args.faults)
        server = StreamServer(board, listen=args.listen, pty=args.pty, down=down, up=up, seed=args.seed)
    except (ValueError, OSError, EmulatorError) as e:
        print(f"hostsim: {e}", file=sys.stderr)
        return 2
    capture = FrameCapture(board, args.capture) if args.capture else None
    gif = GifRecorder(board) if args.gif else None
    done = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: done.set())
    try:
        inputs = start_inputs(board, server, args.input, args.control)
    except (ValueError, OSError) as e:
        print(f"hostsim: {e}", file=sys.stderr)
        server.stop()
        board.close()
        return 2
    print(f"hostsim: {args.board} listening on {server.url}", flush=True)
    server.start()
    try:
        if args.headless:
            while not done.wait(0.2):
                pass
        else:
            import tkinter

            from tinygl.hostsim.viewer import Viewer
            try:
                viewer = Viewer(board, zoom=args.zoom, stop=done)
            except tkinter.TclError as e:
                print(f"hostsim: cannot open the viewer window ({e}); use --headless", file=sys.stderr)
                return 2
            viewer.run()
    finally:
        server.stop()
        for stop in inputs:
            stop()
        if gif is not None:
            gif.save(args.gif)
        if capture is not None:
            print(f"hostsim: captured {capture.count} frames in {args.capture}", flush=True)
        if args.faults:
            print(f"hostsim: faults injected: {server.stats}", flush=True)
        board.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
