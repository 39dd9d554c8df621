"""A simulated board fresh from the MicroPython installer: its REPL on the USB byte stream, raw mode
and raw-paste included, an empty filesystem, and main.py run by a soft reset.

This is what ``tinygl flash`` (and mpremote) talk to on a real board, modelled byte for byte from
MicroPython's documented behaviour (docs/reference/repl.rst; ports' main.c and shared/runtime/pyexec.c):

- normal REPL: echo, a line runs when Enter is typed, ``>>> `` prompt; Ctrl-A enters raw mode,
  Ctrl-D soft-resets ("MPY: soft reboot") and then runs main.py if the filesystem has one.
- raw mode: "raw REPL; CTRL-B to exit" and ">"; code until Ctrl-D, answered "OK", the output,
  Ctrl-D, the exception, Ctrl-D, ">". Ctrl-D on an empty buffer soft-resets and stays in raw mode
  (main.py does not run: only the normal REPL runs it). Ctrl-B goes back to the normal REPL.
- raw-paste: Ctrl-E "A" Ctrl-A answered "R\\x01" and the window (u16, little-endian); the host may
  send one window, and one more per \\x01 the board sends after it has taken a window. Bytes past
  the granted window overflow the board's receive buffer: they are dropped and listed in
  ``flow_violations``. Ctrl-D ends the code (acknowledged with Ctrl-D); then it runs as in raw mode.
- main.py first sleeps its boot grace (firmware/main.py BOOT_GRACE_MS, or config.py's): a Ctrl-C then stops it
  (KeyboardInterrupt, back to the normal REPL); other bytes wait in the receive buffer. Then it
  turns Ctrl-C off, starts the tinygl firmware (which announces itself with INFO(BOOT)) and hands
  it the waiting bytes; from then on every byte is the wire protocol's. ``bytes_in_grace`` counts
  the host bytes that arrived while main.py could still be interrupted.

Code runs in the device's namespace (hostsim.runtime: its filesystem, ``os``, ``hashlib``...);
``python -m tinygl.hostsim.mprepl --pty`` serves one over a pseudo-terminal.
"""
from __future__ import annotations

import argparse
import errno
import shutil
import sys
import threading
import traceback
from typing import Any, Callable

from tinygl.device_files import boot_grace_ms
from tinygl.hostsim.board import SimBoard
from tinygl.hostsim.runtime import load_firmware

RAW_BANNER = b"raw REPL; CTRL-B to exit\r\n>"
PASTE_WINDOW = 128          # bytes per raw-paste window (a board's stdin ring buffer)
CTRL_A, CTRL_B, CTRL_C, CTRL_D, CTRL_E = 1, 2, 3, 4, 5


def cooked(text: str) -> bytes:
    """MicroPython's stdout on the REPL: "\\n" goes out as "\\r\\n"."""
    return text.replace("\r\n", "\n").replace("\n", "\r\n").encode()


def micropython_error(e: BaseException) -> str:
    """An exception as MicroPython prints it: OSError subclasses are plain OSError with the errno name."""
    if isinstance(e, OSError) and e.errno is not None:
        return f"OSError: [Errno {e.errno}] {errno.errorcode.get(e.errno, '')}"
    return f"{type(e).__name__}: {e}"


class ReplBoard:
    """A SimBoard behind MicroPython's REPL. ``feed(bytes)`` is the host's input; output goes to
    ``on_upstream`` (the interface hostsim.link.StreamServer serves: feed, clock, lock, on_upstream)."""

    def __init__(self, name: str = "pico-st7789", *, seed: int = 0) -> None:
        self.board = SimBoard(name, seed=seed, boot=False)
        for entry in self.board.fs_dir.iterdir():   # a freshly installed MicroPython: nothing on it
            shutil.rmtree(entry) if entry.is_dir() else entry.unlink()
        self.clock = self.board.clock
        self.lock = self.board.lock
        self.mode = "normal"
        self.flow_violations: list[str] = []
        self.soft_resets = 0
        self.bytes_in_grace = 0
        self._waiting = bytearray()               # bytes received during the boot grace
        self._grace_generation = 0                # a newer soft reset or a Ctrl-C cancels the grace's end
        self.executed: list[str] = []             # every piece of code the board ran, in order
        self._out: Callable[[bytes], None] = lambda data: None
        self._line = bytearray()
        self._paste_state = 0                     # how much of Ctrl-E "A" Ctrl-A has arrived
        self._credit = self._taken = self._granted = 0
        self._new_namespace()
        self._banner()

    # -- the StreamServer interface ----------------------------------------------------------
    @property
    def on_upstream(self) -> Callable[[bytes], None]:
        return self._out

    @on_upstream.setter
    def on_upstream(self, fn: Callable[[bytes], None]) -> None:
        self._out = fn
        self.board.on_upstream = fn

    def feed(self, data: bytes) -> None:
        with self.lock:
            # Grants sent while the previous bytes arrived reach the host only now: bytes that came
            # in the same arrival were already on their way and could not have waited for them.
            self._credit += self._granted
            self._granted = 0
            data = bytes(data)
            for i, byte in enumerate(data):
                if self.mode == "firmware":
                    self.board.feed(data[i:])
                    return
                {"normal": self._normal, "raw": self._raw, "paste": self._paste, "grace": self._grace}[self.mode](byte)

    def reset(self) -> None:
        """The reset button: MicroPython starts again and runs main.py (the USB port stays, as a
        soft reset keeps it; the REPL state is lost)."""
        with self.lock:
            self._stop_main()
            self.mode = "normal"
            self._soft_reset(run_main=True)

    def _stop_main(self) -> None:
        self._grace_generation += 1        # a pending end of the boot grace does nothing now
        self._waiting = bytearray()
        if self.mode == "firmware":
            self.board.device = None
            self.board.boots += 1          # ends the firmware's tick loop (SimBoard checks its generation)

    # -- modes ---------------------------------------------------------------------------------
    def _banner(self) -> None:
        hw = self.board.hw
        self._out(cooked(f"MicroPython v1.23.0 on 2024-06-02; {hw.machine_name}\n"
                         'Type "help()" for more information.\n>>> '))

    def _normal(self, c: int) -> None:
        if c == CTRL_A:
            self.mode, self._line = "raw", bytearray()
            self._out(b"\r\n" + RAW_BANNER)
        elif c == CTRL_D and not self._line:
            self._soft_reset(run_main=True)
        elif c == CTRL_C:
            self._line = bytearray()
            self._out(b"\r\n>>> ")
        elif c == CTRL_B:
            self._out(b"\r\n")
            self._banner()
        elif c == 0x0D:
            self._out(b"\r\n")
            line, self._line = bytes(self._line), bytearray()
            if line.strip():
                out, err = self._run(line.decode(errors="replace"))
                self._out(out + err)
            self._out(b">>> ")
        elif c >= 0x20 or c == 0x09:
            self._line.append(c)
            self._out(bytes((c,)))

    def _raw(self, c: int) -> None:
        if self._paste_state == 0 and c == CTRL_E and not self._line:
            self._paste_state = 1
            return
        if self._paste_state:
            expected = b"A\x01"[self._paste_state - 1]
            if c == expected and self._paste_state == 2:
                self._paste_state = 0
                self._start_paste()
                return
            if c == expected:
                self._paste_state = 2
                return
            self._paste_state = 0          # not the raw-paste request: those bytes were code
        if c == CTRL_A:
            self._line = bytearray()
            self._out(b"\r\n" + RAW_BANNER)
        elif c == CTRL_B:
            self.mode, self._line = "normal", bytearray()
            self._out(b"\r\n")
            self._banner()
        elif c == CTRL_C:
            self._line = bytearray()
        elif c == CTRL_D:
            self._out(b"OK")
            if not self._line:
                self._out(b"\r\n")
                self._soft_reset(run_main=False)
                return
            code, self._line = bytes(self._line), bytearray()
            self._finish(code)
        else:
            self._line.append(c)

    def _start_paste(self) -> None:
        self.mode, self._line = "paste", bytearray()
        self._credit, self._taken, self._granted = PASTE_WINDOW, 0, 0
        self._out(b"R\x01" + PASTE_WINDOW.to_bytes(2, "little"))

    def _paste(self, c: int) -> None:
        if c == CTRL_D:
            self._out(CTRL_D.to_bytes(1, "little"))
            self.mode = "raw"
            code, self._line = bytes(self._line), bytearray()
            self._finish(code)
            return
        if self._credit == 0:
            self.flow_violations.append(f"byte {len(self._line) + 1} of the paste sent past the granted window")
            return                          # the receive buffer is full: the byte is lost
        self._credit -= 1
        self._line.append(c)
        self._taken += 1
        if self._taken == PASTE_WINDOW:    # a window consumed: grant the next one
            self._taken = 0
            self._granted += PASTE_WINDOW
            self._out(b"\x01")

    def _finish(self, code: bytes) -> None:
        out, err = self._run(code.decode(errors="replace"))
        self._out(out + b"\x04" + err + b"\x04>")

    # -- running code ---------------------------------------------------------------------------
    def _new_namespace(self) -> None:
        self.firmware = load_firmware(self.board.hw)
        self._captured: list[str] = []
        builtins = dict(self.firmware.builtins)
        builtins["print"] = lambda *a, sep=" ", end="\n", **_kw: self._captured.append(sep.join(map(str, a)) + end)
        self.namespace: dict[str, Any] = {"__builtins__": builtins, "__name__": "__main__"}

    def _run(self, code: str) -> tuple[bytes, bytes]:
        """(output, exception text) of running ``code`` on the board, MicroPython's traceback format."""
        self.executed.append(code)
        self._captured = []
        err = ""
        try:
            exec(compile(code, "<stdin>", "exec"), self.namespace)
        except SyntaxError as e:
            err = (f'Traceback (most recent call last):\n  File "<stdin>", line {e.lineno}\n'
                   "SyntaxError: invalid syntax\n")
        except Exception as e:  # the board's code raised: report it the way MicroPython prints it
            line = [f.lineno for f in traceback.extract_tb(e.__traceback__) if f.filename == "<stdin>"][-1]
            err = (f'Traceback (most recent call last):\n  File "<stdin>", line {line}, in <module>\n'
                   f"{micropython_error(e)}\n")
        return cooked("".join(self._captured)), cooked(err)

    def _soft_reset(self, run_main: bool) -> None:
        """MPY: soft reboot; a fresh interpreter; main.py only from the normal REPL."""
        self.soft_resets += 1
        self._out(cooked("MPY: soft reboot\n"))
        self._new_namespace()
        self._line = bytearray()
        if not run_main:
            self._out(RAW_BANNER)
            return
        if not (self.board.fs_dir / "main.py").is_file():
            self._banner()
            return
        self.mode = "grace"                # main.py sleeps its boot grace, Ctrl-C still on
        self._grace_generation += 1
        generation = self._grace_generation
        self.clock.call_later(self._grace_ms() * 1000, lambda: self._start_firmware(generation), isr=False)

    def _grace_ms(self) -> int:
        """main.py's boot grace: config.py's BOOT_GRACE_MS if it sets one, else main.py's own."""
        try:
            return int(getattr(self.firmware.import_module("config"), "BOOT_GRACE_MS", boot_grace_ms()))
        except Exception:  # no or a broken config.py: main.py fails at its import, after the default
            return boot_grace_ms()

    def _grace(self, c: int) -> None:
        """A byte during main.py's boot grace: Ctrl-C stops main.py, anything else waits for the firmware."""
        self.bytes_in_grace += 1
        if c != CTRL_C:
            self._waiting.append(c)
            return
        self._stop_main()
        self.mode = "normal"
        self._out(cooked('Traceback (most recent call last):\n  File "main.py", in <module>\n'
                         "KeyboardInterrupt: \n"))
        self._banner()

    def _start_firmware(self, generation: int) -> None:
        """The boot grace is over: Ctrl-C off, the board from config.py, Device on the USB link (its
        INFO(BOOT)), then the bytes that waited in the receive buffer."""
        with self.lock:
            if generation != self._grace_generation or self.mode != "grace":
                return
            waiting, self._waiting = bytes(self._waiting), bytearray()
            try:
                self.board.boot()
            except Exception as e:
                self.mode = "normal"
                self._out(cooked(f'Traceback (most recent call last):\n  File "main.py", in <module>\n'
                                 f"{type(e).__name__}: {e}\n"))
                self._banner()
                return
            self.mode = "firmware"
            if waiting:
                self.board.feed(waiting)


def main(argv: list[str] | None = None) -> int:
    from tinygl.hostsim.link import StreamServer

    p = argparse.ArgumentParser(prog="python -m tinygl.hostsim.mprepl", description=__doc__.splitlines()[0])
    p.add_argument("--board", default="pico-st7789")
    where = p.add_mutually_exclusive_group(required=True)
    where.add_argument("--listen", metavar="URL", help="socket://HOST:PORT")
    where.add_argument("--pty", action="store_true")
    args = p.parse_args(argv)
    board = ReplBoard(args.board)
    server = StreamServer(board, listen=args.listen, pty=args.pty)
    print(f"hostsim: MicroPython REPL of {args.board} on {server.url}", flush=True)
    stop = threading.Event()
    server.start()
    try:
        stop.wait()
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
