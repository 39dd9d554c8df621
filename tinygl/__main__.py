"""``python -m tinygl``: the demo on the simulated panel, and any example on any display.

    python -m tinygl demo                  # spinning cube on the simulated board -> out/demo.png, out/demo.gif
    python -m tinygl run cube --display png:out/cube
    python -m tinygl list
    python -m tinygl flash --board pico-st7789 [--port /dev/ttyACM0]   # firmware onto a MicroPython board
    python -m tinygl devices               # boards that answer the handshake

User errors (a port with nothing on it, a silent device, a bad --display) print one line and a
hint and exit with status 2; ``--debug`` shows the traceback instead.
"""
from __future__ import annotations

import argparse
import os
import shutil
import sys
import textwrap
import time
from pathlib import Path

from tinygl.cli_errors import explain

DEMO_EXAMPLE = "cube"
DEMO_FRAMES = 45


def demo(display_spec: str, frames: int, out_dir: Path) -> int:
    """Render the demo example on ``display_spec`` and save what the glass showed as a PNG and a GIF."""
    import tinygl
    from tinygl.app import frames as run_frames
    from tinygl.app import load_example
    from tinygl.color import to_image
    from tinygl.display import open_display

    example = load_example(DEMO_EXAMPLE)
    out_dir.mkdir(parents=True, exist_ok=True)
    images, sent, matched = [], 0, 0
    start = time.monotonic()
    with open_display(display_spec) as display:
        board = getattr(display, "board", None)  # a simulated board lets us look at its glass
        gl = tinygl.create_context(display.width, display.height)
        for fb in run_frames(example, gl, frames, events=display.events):
            sent += display.show(fb)["bytes_sent"]
            shown = board.glass() if board is not None else fb
            matched += tinygl.frame_crc32(shown) == tinygl.frame_crc32(fb)
            images.append(to_image(shown, zoom=2))
    elapsed = time.monotonic() - start
    images[-1].save(out_dir / "demo.png")
    images[0].save(out_dir / "demo.gif", save_all=True, append_images=images[1:], duration=40, loop=0)
    print(f"{frames} frames of '{DEMO_EXAMPLE}' on {display_spec} in {elapsed:.1f} s, "
          f"{sent / frames / 1024:.1f} KiB per frame on the link; the glass matched the host framebuffer "
          f"on {matched} of {frames} frames; wrote {out_dir / 'demo.png'} and {out_dir / 'demo.gif'}")
    return 0 if matched == frames else 1


def summary(doc: str | None) -> str:
    """An example's first docstring paragraph as one line (whole sentences, never cut)."""
    paragraph = (doc or "").strip().split("\n\n")[0]
    return " ".join(paragraph.split())


def list_examples() -> int:
    """Each example's name and what it shows, wrapped to the terminal."""
    from tinygl.app import EXAMPLES_DIR, load_example

    width = max(60, shutil.get_terminal_size((100, 24)).columns)
    for path in sorted(p for p in EXAMPLES_DIR.glob("*.py") if not p.stem.startswith("_")):
        print(textwrap.fill(summary(load_example(str(path)).__doc__), width, initial_indent=f"{path.stem:20s} ",
                            subsequent_indent=" " * 21))
    return 0


def flash_board(board: str, port: str | None, mpy: bool = False) -> int:
    """Copy the firmware, verify it, reset the board and report what answered the handshake."""
    from tinygl.display.serial import candidate_ports
    from tinygl.flash import flash

    if port is None:
        ports = candidate_ports()
        if len(ports) != 1:
            raise ValueError("give --port: %s" % (f"several serial ports ({', '.join(ports)})" if ports
                                                  else "no serial port found"))
        port = ports[0]
    for line in flash(board, port, mpy=mpy).lines():
        print(line)
    return 0


def list_devices(extra_ports: list[str]) -> int:
    """Each attached board that answers the tinygl handshake, one line each."""
    from tinygl.display.serial import candidate_ports
    from tinygl.flash import describe, devices

    found = devices(candidate_ports() + extra_ports)
    for port, info in found:
        print(f"{port}: {describe(info)}")
    if not found:
        print("no tinygl device answered (a board without the firmware: `tinygl flash --board BOARD`)")
    return 0 if found else 1


def dispatch(args: argparse.Namespace, rest: list[str]) -> int:
    """Run the chosen subcommand."""
    if args.command == "demo":
        return demo(args.display, args.frames, args.out)
    if args.command == "list":
        return list_examples()
    if args.command == "flash":
        return flash_board(args.board, args.port, args.mpy)
    if args.command == "devices":
        return list_devices(args.port)
    from tinygl.app import load_example, run

    run(load_example(args.example), rest)
    return 0


def main(argv: list[str] | None = None) -> int:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--debug", action="store_true", help="show the traceback of an error")
    parser = argparse.ArgumentParser(prog="tinygl", description=__doc__.splitlines()[0], parents=[common])
    sub = parser.add_subparsers(dest="command", required=True)
    p_demo = sub.add_parser("demo", parents=[common],
                            help="the spinning cube on the simulated panel, saved as PNG and GIF")
    p_demo.add_argument("--display", default="sim")
    p_demo.add_argument("--frames", type=int, default=DEMO_FRAMES)
    p_demo.add_argument("--out", type=Path, default=Path("out"))
    p_run = sub.add_parser("run", parents=[common], help="run an example (name in examples/ or a path)")
    p_run.add_argument("example")
    sub.add_parser("list", parents=[common], help="list the examples")
    from tinygl.hostsim.board import board_names
    p_flash = sub.add_parser("flash", parents=[common], help="copy the firmware to a MicroPython board and check it")
    p_flash.add_argument("--board", required=True, choices=board_names())
    p_flash.add_argument("--port", help="serial port or pyserial URL (default: the only serial port)")
    p_flash.add_argument("--mpy", action="store_true", help="precompile with mpy-cross for the board's CPU")
    p_devices = sub.add_parser("devices", parents=[common], help="list the boards that answer the handshake")
    p_devices.add_argument("--port", action="append", default=[], help="also try this port or URL (repeatable)")
    args, rest = parser.parse_known_args(argv)
    if args.command != "run" and rest:
        parser.error("unrecognized arguments: " + " ".join(rest))

    from tinygl.compile_notice import compile_notice

    try:
        with compile_notice():
            return dispatch(args, rest)
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # stdout closed early (`tinygl list | head`): stop quietly, as other tools do
        sys.stdout = open(os.devnull, "w")
        return 1
    except Exception as e:
        explained = None if args.debug else explain(e)
        if explained is None:
            raise
        message, hint = explained
        print(f"tinygl: {message}\n  hint: {hint} (--debug shows the traceback)", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
