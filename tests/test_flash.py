"""`tinygl flash` / `tinygl devices` against a simulated MicroPython board on a pty (hostsim.mprepl):
the bytes are the raw REPL's, the files land on the board's filesystem, main.py then runs the firmware."""
import ast
import itertools
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
import serial

import tinygl
from tinygl.__main__ import main
from tinygl.device_files import FIRMWARE_DIR, board_files, boot_grace_ms, device_wire_source, firmware_modules
from tinygl.display.serial import SerialDisplay
from tinygl.firmware import tglwire as w
from tinygl.flash import devices, flash, wait_for_boot
from tinygl.link import session
from tinygl.hostsim.link import StreamServer
from tinygl.hostsim.mprepl import PASTE_WINDOW, ReplBoard
from tinygl.rawrepl import CTRL_C, RAW_BANNER, RawRepl, ReplError


@pytest.fixture
def pico():
    """A blank MicroPython Pico with an ST7789, served on a pty: (ReplBoard, pty path)."""
    board = ReplBoard("pico-st7789")
    server = StreamServer(board, pty=True).start()
    yield board, server.url
    server.stop()
    board.board.close()


def hello_with_ctrl_c() -> int:
    """The first session id whose HELLO packet carries a 0x03 byte (Ctrl-C to a REPL)."""
    return next(sid for sid in itertools.count(1)
                if CTRL_C in w.build_packet(w.HELLO, 0, w.pack_hello(w.MIN_VERSION, w.MAX_VERSION, sid)))


def install_and_boot(board: ReplBoard, port: str, grace_ms: int | None = None) -> None:
    """The firmware on the board's filesystem (as an earlier flash leaves it; ``grace_ms``: a shorter
    boot grace in config.py), then the reset button, returning once the firmware announced itself."""
    for path, data in board_files("pico-st7789").items():
        if path == "config.py" and grace_ms is not None:
            data += f"BOOT_GRACE_MS = {grace_ms}\n".encode()
        (board.board.fs_dir / path).parent.mkdir(exist_ok=True)
        (board.board.fs_dir / path).write_bytes(data)
    with serial.serial_for_url(port, timeout=0.05) as stream:
        board.reset()
        wait_for_boot(stream, boot_grace_ms() / 1000 + 15)


def test_flash_copies_verifies_resets_and_reports_the_handshake(pico, capsys, monkeypatch):
    """Also: a HELLO's bytes depend on its session id (a per-process counter) and some carry 0x03.
    Inside main.py's boot grace that would stop main.py (a second soft reset), so flash sends nothing
    before the firmware's INFO(BOOT), which main.py sends only once Ctrl-C is off."""
    board, port = pico
    sid = hello_with_ctrl_c()
    monkeypatch.setattr(session, "_session_ids", itertools.count(sid))
    assert main(["flash", "--board", "pico-st7789", "--port", port]) == 0
    out = capsys.readouterr().out
    assert "copied and verified 25 files" in out   # 19 + tdelta, shadowcrc and hdelta (.py and _fast.py each)
    assert "firmware tinygl-fw" in out and "pico-st7789: st7789 240x240" in out and "inputs buttons" in out
    # the board's filesystem holds exactly what board_files chose, byte for byte
    on_board = {p.relative_to(board.board.fs_dir).as_posix(): p.read_bytes()
                for p in board.board.fs_dir.rglob("*.py")}
    assert on_board == board_files("pico-st7789")
    assert board.flow_violations == [] and board.soft_resets == 1 and board.mode == "firmware"
    assert board.bytes_in_grace == 0 and board.board.infos[-1]["session"] == sid
    # every file went through raw paste in windows (the biggest file is many windows long)
    assert max(len(c) for c in board.executed) > 10 * PASTE_WINDOW
    # and the firmware it booted from those files draws a frame that the glass shows
    with SerialDisplay(port) as display:
        fb = np.full((240, 240), 0x07E0, np.uint16)
        fb[100:140, 20:200] = 0xF800
        assert display.show(fb)["status"] == "match"
    assert tinygl.frame_crc32(board.board.glass()) == tinygl.frame_crc32(fb)


def test_flash_sends_nothing_to_a_board_that_does_not_announce_its_firmware(monkeypatch):
    """However slow the boot: a board whose clock stands still never ends main.py's boot grace, so
    flash gives up with a clear error and no byte (no HELLO, no Ctrl-C) went to main.py."""
    monkeypatch.setattr(session, "_session_ids", itertools.count(hello_with_ctrl_c()))
    board = ReplBoard("pico-st7789")
    server = StreamServer(board, pty=True, max_step_us=0).start()   # its simulated time does not move
    try:
        with pytest.raises(ReplError, match="no INFO.BOOT. from the tinygl firmware within 1 s"):
            flash("pico-st7789", server.url, progress=lambda line: None, boot_s=1 - boot_grace_ms() / 1000)
    finally:
        server.stop()
        board.board.close()
    assert board.mode == "grace" and board.bytes_in_grace == 0 and board.soft_resets == 1


def test_devices_lists_the_boards_that_answer(pico, capsys):
    board, port = pico
    install_and_boot(board, port, grace_ms=100)
    found = devices([port, "/dev/tinygl-no-such-port"])
    assert [(p, info["board"], info["panel"]) for p, info in found] == [(port, "pico-st7789", "st7789")]
    assert main(["devices", "--port", port]) == 0
    assert f"{port}: firmware tinygl-fw" in capsys.readouterr().out


def test_a_blank_board_answers_nothing_to_devices(pico):
    assert devices([pico[1]], timeout=0.2) == []


def test_a_port_without_micropython_fails_with_a_hint(capsys):
    with serial.serial_for_url("loop://", timeout=0.05) as silent:  # echoes, never answers
        with pytest.raises(ReplError, match="no MicroPython raw REPL.*press reset"):
            flash("pico-st7789", "loop://", stream=silent, progress=lambda line: None, timeout=0.5)


class Corrupting:
    """A stream that flips one byte of the first file chunk on its way to the board."""

    def __init__(self, port):
        self.port, self.done = port, False

    def write(self, data):
        if not self.done and b"w(b'" in data:
            i = data.index(b"w(b'") + 10
            data = data[:i] + bytes([data[i] ^ 0x01]) + data[i + 1:]
            self.done = True
        return self.port.write(data)

    def __getattr__(self, name):
        return getattr(self.port, name)


def test_a_file_that_arrives_different_is_caught_by_its_hash(pico):
    board, port = pico
    with serial.serial_for_url(port, timeout=0.05) as stream:
        with pytest.raises(ReplError, match="bus.py: the board holds sha256"):
            flash("pico-st7789", port, stream=Corrupting(stream), progress=lambda line: None)


def test_the_simulated_board_flags_a_host_that_ignores_the_paste_window(pico):
    board, port = pico
    with serial.serial_for_url(port, timeout=0.05) as stream:
        repl = RawRepl(stream)
        repl.enter()
        stream.write(b"\x05A\x01")
        assert repl._read_exact(4) == b"R\x01" + PASTE_WINDOW.to_bytes(2, "little")
        stream.write(b"x = 1\n" + b"#" * (3 * PASTE_WINDOW) + b"\x04")   # no waiting for grants
        time.sleep(0.3)
    assert board.flow_violations and "past the granted window" in board.flow_violations[0]


def test_raw_repl_runs_code_reports_errors_and_soft_resets(pico):
    board, port = pico
    with serial.serial_for_url(port, timeout=0.05) as stream:
        repl = RawRepl(stream)
        repl.enter()
        assert repl.exec("print(6 * 7)") == b"42\r\n"
        with pytest.raises(ReplError, match="OSError"):
            repl.exec("open('missing.txt')")
        assert repl.exec("import os\nprint(os.listdir(''))") == b"[]\r\n"
        repl.raw_paste = False                  # plain raw mode ("OK" then the output) works as well
        repl.exec("f=open('main.py','w')\nf.write('x=1')\nf.close()")
        stream.write(b"\x04")                   # Ctrl-D on an empty raw buffer: soft reset, stays raw
        assert repl.read_until(RAW_BANNER).endswith(b"MPY: soft reboot\r\n" + RAW_BANNER)
    assert board.mode == "raw" and board.soft_resets == 1


def test_device_wire_module_has_only_what_the_device_runs():
    modules = firmware_modules("pico-st7789")
    src = device_wire_source(modules)
    defined = {n.name for n in ast.parse(src).body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    # the host's encoders and its side of the packets (written down from docs/protocol.md, not from the code)
    for host_only in ("rle_encode", "delta_encode", "pack_hello", "pack_rect_header", "pack_frame_end",
                      "unpack_info", "unpack_ack", "unpack_nak", "unpack_frame_done", "unpack_event"):
        assert host_only not in defined
    # what the device's modules call on it is all there
    for name in ("Parser", "build_packet", "check_header", "pack_info", "pack_event", "pack_error",
                 "unpack_frame_end", "seq_diff"):
        assert name in defined
    # the encoders' tables are not built on the device; the decoders' are
    assigned = {t.id for n in ast.parse(src).body if isinstance(n, ast.Assign)
                for e in n.targets for t in (e.elts if isinstance(e, ast.Tuple) else [e])}
    assert not {"DELTA_NIB_OF_CODE", "SEQUENCED_TYPES"} & assigned
    assert {"DELTA_SINGLE", "DELTA_NIBBLE"} <= assigned
    full = (FIRMWARE_DIR / "tglwire.py").read_text()
    assert len(src) < 0.7 * len(full)
    # no driver the board does not have, and its own is there
    assert "st7789" in modules and not {"ili9341", "st7735", "xpt2046", "ft6x36", "cst816s"} & set(modules)
    assert {"ili9341", "xpt2046"} <= set(firmware_modules("pico-ili9341"))


def test_device_wire_module_compiles_with_micropythons_compiler(tmp_path):
    mpy_cross = pytest.importorskip("mpy_cross", reason="pip install mpy-cross (MicroPython's compiler)")
    src = tmp_path / "tglwire.py"
    src.write_text(device_wire_source(firmware_modules("pico-st7789")))
    exe = Path(mpy_cross.__file__).parent / "mpy-cross"
    r = subprocess.run([str(exe), "-march=armv6m", str(src)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr


RP2_MICROPYTHON_1_23 = 6 | 3 << 8 | 4 << 10   # sys.implementation._mpy: mpy v6.3, arch 4 (armv6m)


def test_precompiled_files_are_mpy_for_the_boards_cpu():
    pytest.importorskip("mpy_cross", reason="pip install mpy-cross (MicroPython's compiler)")
    from tinygl.device_files import mpy_mismatch, precompiled
    files = precompiled(board_files("pico-st7789"), "pico-st7789")
    assert {"main.py", "config.py", "boards/pico_st7789.py", "device.mpy", "tglwire.mpy", "rle_fast.mpy"} <= set(files)
    assert "device.py" not in files and all(files[p][:2] == b"M\x06" for p in files if p.endswith(".mpy"))
    assert files["rle_fast.mpy"][2] >> 2 == 4                    # viper code compiled for armv6m
    assert all(mpy_mismatch(files[p], RP2_MICROPYTHON_1_23) is None for p in files if p.endswith(".mpy"))
    esp32 = 6 | 3 << 8 | 10 << 10
    assert "arch 4" in mpy_mismatch(files["rle_fast.mpy"], esp32)
    assert "version 6, the board reads version 5" in mpy_mismatch(files["device.mpy"], 5 | 4 << 10)


def test_flash_mpy_checks_the_boards_mpy_version_and_replaces_sources(pico):
    pytest.importorskip("mpy_cross", reason="pip install mpy-cross (MicroPython's compiler)")
    from tinygl.device_files import precompiled
    board, port = pico
    install_and_boot(board, port, grace_ms=100)                 # source on the board, the firmware running:
    with serial.serial_for_url(port, timeout=0.05) as stream:   # it ignores Ctrl-C, the hint says what to do
        with pytest.raises(ReplError, match="press reset and flash within 2 s"):
            flash("pico-st7789", port, stream=stream, progress=lambda line: None, mpy=True, timeout=0.5)
    (board.board.fs_dir / "config.py").write_bytes(board_files("pico-st7789")["config.py"])   # main.py's grace
    board.reset()                                                # the reset button, then at once:
    with serial.serial_for_url(port, timeout=0.05) as stream:
        repl = RawRepl(stream)
        repl.enter()                                             # Ctrl-C within the boot grace: the REPL
        repl.exec(f"import sys\nsys.implementation._mpy = {RP2_MICROPYTHON_1_23}")   # an RP2040 on 1.23
        # hostsim runs .py only: the copy and the checks are real; main.py then fails to import,
        # which flash reports with the board's traceback instead of sending a HELLO
        with pytest.raises(ReplError, match="main.py ended without starting the tinygl firmware(.|\n)*ImportError"):
            flash("pico-st7789", port, stream=stream, progress=lambda line: None, mpy=True)
    on_board = {p.relative_to(board.board.fs_dir).as_posix(): p.read_bytes()
                for p in board.board.fs_dir.rglob("*") if p.is_file()}
    assert on_board == precompiled(board_files("pico-st7789"), "pico-st7789")   # and no stale .py left
