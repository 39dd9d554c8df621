"""MicroPython's raw REPL, host side: enter it, run code (raw-paste with flow control, or plain raw
mode), leave it and soft-reset the board, over any byte stream.

The stream is anything with ``write(bytes)``, ``read(n) -> bytes`` (returning what arrived within
its timeout, possibly less) and ``reset_input_buffer()``: a pyserial port (``serial_for_url``:
a USB CDC port, a pty, ``socket://``) satisfies it. The protocol is MicroPython's documented one
(docs/reference/repl.rst, "Raw mode and raw-paste mode"): Ctrl-A enters raw mode (banner
"raw REPL; CTRL-B to exit" then ">"); code ends with Ctrl-D and is answered "OK", the output,
Ctrl-D, the exception text, Ctrl-D, ">". Raw-paste: Ctrl-E "A" Ctrl-A is answered "R\\x01" and a
little-endian u16 window; the host may send that many bytes, then one more window per \\x01 the
board sends; Ctrl-D ends the code, which the board acknowledges with Ctrl-D.

Time is the wall clock by default; ``clock``/``sleep`` may name another (the emulated Pico of
hostsim.emupico runs the raw REPL in its emulated time).
"""
from __future__ import annotations

import struct
import time
from typing import Callable, Protocol

CTRL_A, CTRL_B, CTRL_C, CTRL_D, CTRL_E = b"\x01", b"\x02", b"\x03", b"\x04", b"\x05"
RAW_BANNER = b"raw REPL; CTRL-B to exit\r\n>"
SOFT_REBOOT = b"soft reboot\r\n"
RAW_PASTE_REQUEST = CTRL_E + b"A" + CTRL_A


class ByteStream(Protocol):
    def write(self, data: bytes) -> int | None: ...
    def read(self, size: int = 1) -> bytes: ...
    def reset_input_buffer(self) -> None: ...


class ReplError(Exception):
    """The board did not answer as MicroPython's raw REPL does (or the code raised on the board)."""


class RawRepl:
    """One raw-REPL conversation with a board on ``stream``."""

    def __init__(self, stream: ByteStream, timeout: float = 5.0, clock: Callable[[], float] = time.monotonic,
                 sleep: Callable[[float], None] = time.sleep) -> None:
        self.stream = stream
        self.timeout = timeout
        self.clock = clock
        self.sleep = sleep
        self.raw_paste: bool | None = None  # learnt at the first exec
        self._prompt_due = False  # the ">" the board prints after each exec is still unread

    def read_until(self, ending: bytes, timeout: float | None = None) -> bytes:
        """Bytes up to and including ``ending``; ReplError with what did arrive if it does not come in time."""
        deadline = self.clock() + (self.timeout if timeout is None else timeout)
        data = b""
        while not data.endswith(ending):
            chunk = self.stream.read(1)
            if chunk:
                data += chunk
            elif self.clock() > deadline:
                raise ReplError(f"expected {ending!r}, got {data[-80:]!r}")
        return data

    def enter(self, soft_reset: bool = False) -> None:
        """Interrupt whatever runs (Ctrl-C twice) and enter raw mode; ``soft_reset``: then, as
        mpremote does, Ctrl-D there (a fresh interpreter; main.py does not run from raw mode)."""
        self.stream.write(b"\r" + CTRL_C + CTRL_C)
        self.sleep(0.1)
        self.stream.reset_input_buffer()
        self.stream.write(b"\r" + CTRL_A)
        self.read_until(RAW_BANNER, timeout=min(self.timeout, 3.0))
        if soft_reset:
            self.stream.write(CTRL_D)
            self.read_until(SOFT_REBOOT)
            self.read_until(RAW_BANNER)
        self._prompt_due = False

    def exec(self, code: str | bytes) -> bytes:
        """Run ``code`` on the board; its printed output. ReplError carries the board's traceback."""
        self.start(code)
        return self._follow()

    def start(self, code: str | bytes) -> None:
        """Send ``code`` and return once the board runs it; its output then follows on the stream
        (``exec`` reads it; a caller of ``start`` reads it itself)."""
        code = code.encode() if isinstance(code, str) else code
        if self._prompt_due:
            self.read_until(b">")
        self._prompt_due = True
        if self.raw_paste is not False:
            self.stream.write(RAW_PASTE_REQUEST)
            answer = self._read_exact(2)
            if answer == b"R\x01":
                self.raw_paste = True
                self._paste(code)
                return
            if answer != b"R\x00":  # an old MicroPython echoes the request and re-prints the raw banner
                self.read_until(RAW_BANNER)
            self.raw_paste = False
        for i in range(0, len(code), 256):
            self.stream.write(code[i:i + 256])
            self.sleep(0.01)
        self.stream.write(CTRL_D)
        if self._read_exact(2) != b"OK":
            raise ReplError("the board did not accept the code (no OK)")

    def _read_exact(self, n: int) -> bytes:
        deadline = self.clock() + self.timeout
        data = b""
        while len(data) < n:
            data += self.stream.read(n - len(data))
            if len(data) < n and self.clock() > deadline:
                raise ReplError(f"expected {n} bytes, got {data!r}")
        return data

    def _paste(self, code: bytes) -> None:
        """Send ``code`` in raw-paste mode, never more than the board's granted window."""
        window = struct.unpack("<H", self._read_exact(2))[0]
        credit, i = window, 0
        while i < len(code):
            while credit == 0:
                grant = self._read_exact(1)
                if grant == b"\x01":
                    credit += window
                elif grant == CTRL_D:  # the board ends the paste early (e.g. a compile error)
                    self.stream.write(CTRL_D)
                    return
                else:
                    raise ReplError(f"unexpected {grant!r} during raw paste")
            part = code[i:i + credit]
            self.stream.write(part)
            credit -= len(part)
            i += len(part)
        self.stream.write(CTRL_D)
        data = self.read_until(CTRL_D)
        if data.strip(b"\x01") != CTRL_D:
            raise ReplError(f"raw paste not acknowledged: {data!r}")

    def _follow(self) -> bytes:
        output = self.read_until(CTRL_D)[:-1]
        error = self.read_until(CTRL_D)[:-1]
        if error:
            raise ReplError(error.decode(errors="replace").strip())
        return output

    def leave_and_soft_reset(self) -> bytes:
        """Ctrl-B back to the normal REPL, then Ctrl-D: a soft reset, which runs main.py. Returns what it printed."""
        self.stream.write(CTRL_B)
        self.sleep(0.1)
        self.stream.reset_input_buffer()
        self.stream.write(CTRL_D)
        return self.read_until(SOFT_REBOOT)
