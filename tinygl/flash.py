"""``tinygl flash`` and ``tinygl devices``: put the firmware on a MicroPython board through its raw REPL,
check every file by its SHA-256 read back from the board, soft-reset it and run the handshake.

The raw REPL is spoken here (tinygl.rawrepl) rather than through mpremote: the protocol is small and
documented, and a plain byte-stream interface lets the same code drive a USB port, a pty or a
socket (the simulated boards of hostsim.mprepl) without a subprocess.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable

from tinygl.device_files import board_files, boot_grace_ms, mpy_mismatch, precompiled, sha256_hex
from tinygl.firmware import tglwire as w
from tinygl.rawrepl import ByteStream, RawRepl, ReplError

REPL_PROMPT = b"\r\n>>> "   # MicroPython's normal REPL, back after main.py ended (a traceback, safe mode)
CHUNK = 192          # file bytes per write() line sent to the board
HANDSHAKE_S = 4.0    # for the first INFO once the boot grace is over
BOOT_S = 15.0        # at most, for INFO(BOOT) after the boot grace (imports, panel init); it returns on INFO(BOOT)
ENCODING_NAMES = ((w.ENCMASK_RAW, "raw"), (w.ENCMASK_RLE, "rle"), (w.ENCMASK_SOLID, "solid"),
                  (w.ENCMASK_DELTA, "delta"), (w.ENCMASK_TDELTA, "tdelta"))
INPUT_NAMES = ((w.INPUT_TOUCH, "touch"), (w.INPUT_JOYSTICK, "joystick"), (w.INPUT_BUTTONS, "buttons"))


@dataclass
class FlashReport:
    board: str
    port: str
    files: dict[str, int] = field(default_factory=dict)   # device path -> bytes, all verified
    info: dict | None = None

    def lines(self) -> list[str]:
        out = [f"copied and verified {len(self.files)} files ({sum(self.files.values())} bytes) to {self.port}"]
        if self.info is not None:
            out.append(describe(self.info))
        return out


def describe(info: dict) -> str:
    """One line of a device's INFO: firmware, board, panel and what it can do."""
    encodings = ",".join(n for bit, n in ENCODING_NAMES if info["encodings"] & bit)
    inputs = ",".join(n for bit, n in INPUT_NAMES if info["inputs"] & bit) or "none"
    checks = "checks frame CRCs" if info["flags"] & w.INFO_CHECKS_CRC else "no frame CRC check"
    return (f"firmware {info['firmware']} on {info['board']}: {info['panel']} {info['width']}x{info['height']}, "
            f"encodings {encodings}, inputs {inputs}, {checks}, max payload {info['max_payload']}, "
            f"window {info['window']}")


def write_file_code(path: str, data: bytes) -> str:
    """MicroPython code that writes ``data`` to ``path`` (its directory made first)."""
    lines = []
    if "/" in path:
        lines.append(f"import os\ntry:\n os.mkdir({path.rsplit('/', 1)[0]!r})\nexcept OSError:\n pass")
    lines.append(f"f=open({path!r},'wb')\nw=f.write")
    lines += [f"w({data[i:i + CHUNK]!r})" for i in range(0, len(data), CHUNK)]
    lines.append("f.close()")
    return "\n".join(lines)


def hash_code(path: str) -> str:
    """MicroPython code printing the SHA-256 (hex) of a file on the board."""
    return ("import hashlib,binascii\nh=hashlib.sha256()\n"
            f"f=open({path!r},'rb')\nwhile 1:\n b=f.read(512)\n if not b:\n  break\n h.update(b)\n"
            "f.close()\nprint(binascii.hexlify(h.digest()).decode())")


def copy_files(repl: RawRepl, files: dict[str, bytes], progress: Callable[[str], None]) -> dict[str, int]:
    """Write and verify each file; ReplError naming the first whose read-back hash differs."""
    done = {}
    for path, data in files.items():
        repl.exec(write_file_code(path, data))
        got = repl.exec(hash_code(path)).decode().strip()
        if got != sha256_hex(data):
            raise ReplError(f"{path}: the board holds sha256 {got}, not {sha256_hex(data)}")
        done[path] = len(data)
        progress(f"  {path} ({len(data)} bytes, sha256 ok)")
    return done


def handshake(url: str, timeout: float = HANDSHAKE_S, hello_s: float = 0.3) -> dict:
    """INFO from the tinygl firmware on ``url``, retrying while it boots (``hello_s`` per HELLO)."""
    from tinygl.display.serial import SerialTransport
    from tinygl.link.errors import LinkError
    from tinygl.link.session import Session

    deadline = time.monotonic() + timeout
    while True:
        transport = SerialTransport(url, reconnect_s=0.0)
        try:
            return Session(transport, url, ack_timeout=hello_s, max_retries=1).handshake()
        except LinkError:
            if time.monotonic() > deadline:
                raise
        finally:
            transport.close()


def wait_for_boot(stream: ByteStream, timeout: float) -> None:
    """Read ``stream`` until the firmware's INFO(BOOT) packet. ReplError if main.py ended first (the
    REPL's prompt came back) or nothing came within ``timeout`` s; the caller then sends nothing."""
    parser = w.Parser(w.UPSTREAM_MAX_PAYLOAD)
    printed = bytearray()
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        data = stream.read(256)
        for ptype, _, _, payload in parser.packets(data):
            try:
                if ptype == w.INFO and w.unpack_info(payload)["flags"] & w.INFO_BOOT:
                    return
            except ValueError:        # a malformed INFO is not the announcement
                continue
        printed += data
        if REPL_PROMPT in printed:
            raise ReplError("main.py ended without starting the tinygl firmware; the board printed:\n"
                            + printed.decode(errors="replace").strip())
    raise ReplError(f"no INFO(BOOT) from the tinygl firmware within {timeout:.0f} s of the soft reset "
                    f"(the board printed {bytes(printed[-200:])!r}); nothing was sent to it, since a byte "
                    "0x03 would stop main.py during its boot grace")


def check_mpy(repl: RawRepl, files: dict[str, bytes]) -> None:
    """ReplError if the board's MicroPython cannot load the .mpy files (version, or arch of viper code)."""
    device_mpy = int(repl.exec("import sys\nprint(getattr(sys.implementation, '_mpy', 0))").decode().strip() or 0)
    for path, data in files.items():
        why = path.endswith(".mpy") and mpy_mismatch(data, device_mpy)
        if why:
            raise ReplError(f"{path}: {why}; use the mpy-cross of the board's MicroPython version, or flash "
                            "without --mpy")


def remove_code(paths: list[str]) -> str:
    """MicroPython code deleting files if present (a stale X.py would be imported before X.mpy)."""
    return f"import os\nfor n in {paths!r}:\n try:\n  os.remove(n)\n except OSError:\n  pass"


def flash(board: str, port: str, stream: ByteStream | None = None,
          progress: Callable[[str], None] = print, mpy: bool = False, timeout: float = 5.0,
          handshake_s: float = HANDSHAKE_S, hello_s: float = 0.3, boot_s: float = BOOT_S) -> FlashReport:
    """Copy ``board``'s firmware to the board on ``port`` (``mpy``: precompiled with mpy-cross for its
    CPU), verify, soft-reset, wait for the firmware's INFO(BOOT) (ReplError if main.py ends or it
    does not come: no byte is sent before it), handshake. ``timeout``: seconds to
    wait for each raw-REPL answer, ``boot_s`` for the boot after the boot grace, ``hello_s`` for each
    HELLO's INFO (a slower-than-real board, e.g. an emulated one, passes longer waits)."""
    import serial

    files = board_files(board)            # ValueError for an unknown board, before touching the port
    if mpy:
        files = precompiled(files, board)
    own = stream is None
    stream = stream or serial.serial_for_url(port, baudrate=115200, timeout=0.05)
    report = FlashReport(board, port)
    try:
        repl = RawRepl(stream, timeout=timeout)
        try:
            repl.enter()
        except ReplError as e:
            raise ReplError(f"{port}: no MicroPython raw REPL ({e}); if the board runs tinygl firmware, "
                            "press reset and flash within 2 s, or hold a board button while it boots") from e
        progress(f"{port}: MicroPython raw REPL; copying the {board} firmware")
        if mpy:
            check_mpy(repl, files)
            repl.exec(remove_code([p[:-4] + ".py" for p in files if p.endswith(".mpy")]))
        report.files = copy_files(repl, files, progress)
        repl.leave_and_soft_reset()
        # main.py runs now; until its boot grace ends a 0x03 in any packet would stop it (Ctrl-C), so
        # nothing is sent before the firmware announces itself (it sends INFO(BOOT) once Ctrl-C is off)
        wait_for_boot(stream, boot_grace_ms() / 1000 + boot_s)
    finally:
        if own:
            stream.close()
    report.info = handshake(port, handshake_s, hello_s)
    return report


def devices(candidates: list[str] | None = None, timeout: float = 0.5) -> list[tuple[str, dict]]:
    """(port, INFO) of every serial port whose device answers the handshake."""
    from tinygl.display.serial import SerialTransport, candidate_ports
    from tinygl.link.errors import LinkError
    from tinygl.link.session import Session

    found = []
    for url in candidate_ports() if candidates is None else candidates:
        try:
            transport = SerialTransport(url, reconnect_s=0.0)
        except OSError:
            continue
        try:
            found.append((url, Session(transport, url, ack_timeout=timeout, max_retries=1).handshake()))
        except (LinkError, OSError):
            pass
        finally:
            transport.close()
    return found
