"""EmuPicoBoard: a Raspberry Pi Pico emulated instruction by instruction (rp2040js, in a Node
process) running MicroPython's own rp2 firmware and, on its littlefs, the project's firmware.

The chips around it are hostsim's: the emulated SPI bytes with the CS/DC/RST pin levels drive
the same ST7789/ILI9341 panel model (hostsim.panels) and XPT2046 model (hostsim.touch) a SimBoard
wires, by the same code (SimBoard's wiring methods), so glass, CRC and the datasheet-timing checks
are identical. The firmware is installed as mpremote would (raw REPL, raw-paste, open().write()),
once per firmware version (the flash image is cached), then the board resets and main.py runs.
Host bytes reach the USB CDC as SimLink delivers them and the device reads them (USB flow
control); emulated time is the board's time and drives the hostsim clock (``EmuClock``).

Needs node and, in TINYGL_RP2040, a folder with ``micropython-v1.28.0-RPI_PICO.bin`` and
``bootrom-b1.bin``; rp2040js is installed from hostsim/rp2040js/package-lock.json (npm ci).
"""
from __future__ import annotations

import hashlib
import json
import os
import shutil
import struct
import subprocess
import tempfile
import threading
from pathlib import Path
from typing import Callable

from tinygl.firmware import tglwire
from tinygl.rawrepl import RawRepl, ReplError
from tinygl.device_files import board_files, precompiled
from tinygl.hostsim.board import SimBoard, board_module_name, board_names, load_board_config
from tinygl.hostsim.clock import SimClock
from tinygl.hostsim.hardware import Hardware
from tinygl.hostsim.touch import RawMapping

HARNESS = Path(__file__).resolve().parent / "rp2040js"
ENV_TOOLS = "TINYGL_RP2040"
FIRMWARE_IMAGE = "micropython-v1.28.0-RPI_PICO.bin"
BOOTROM = "bootrom-b1.bin"
SLICE_US = 250                 # longest emulator run between two looks at the hostsim clock


EMU_SUFFIX = "-emu"             # "pico-st7789-emu": the pico-st7789 board on the emulated RP2040


class EmulatorError(RuntimeError):
    """The emulator is missing, died, or the device did not answer as MicroPython does."""


def tools_dir() -> Path:
    """The folder named by TINYGL_RP2040 holding the MicroPython image and the boot ROM."""
    d = os.environ.get(ENV_TOOLS)
    if not d or not (Path(d) / FIRMWARE_IMAGE).is_file() or not (Path(d) / BOOTROM).is_file():
        raise EmulatorError(f"set {ENV_TOOLS} to a folder with {FIRMWARE_IMAGE} and {BOOTROM} (now: {d!r})")
    return Path(d)


def ensure_harness() -> str:
    """node's path, after npm ci in hostsim/rp2040js if rp2040js is not installed yet."""
    node, npm = shutil.which("node"), shutil.which("npm")
    if node is None or npm is None:
        raise EmulatorError("node/npm not installed: the emulated Pico needs them")
    import fcntl
    with open(Path(tempfile.gettempdir()) / "tinygl-rp2040js-install.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not (HARNESS / "node_modules" / "rp2040js" / "package.json").exists():
            r = subprocess.run([npm, "ci", "--no-audit", "--no-fund"], cwd=HARNESS, capture_output=True,
                               text=True, timeout=300)
            if r.returncode:
                raise EmulatorError("npm ci in hostsim/rp2040js failed:\n" + r.stdout + r.stderr)
    return node


class EmuClock(SimClock):
    """A SimClock whose time is the emulator's: running it runs the emulated chip in slices of at
    most SLICE_US up to each hostsim event, so events (link bytes, touches) land at their times.
    ``next_event_us`` never looks further than one slice ahead, so a host waiting for bytes
    (SimLink.read) sees them as soon as the device sends them."""

    def __init__(self) -> None:
        super().__init__(0)
        self.runner: Callable[[int], None] | None = None
        self.dispatching = False       # applying the emulator's output: bus time is already spent

    def set_now(self, t_us: int) -> None:
        self._now = max(self._now, int(t_us))

    def next_event_us(self) -> int | None:
        t = super().next_event_us()
        if self.runner is None:
            return t
        cap = self._now + SLICE_US
        return cap if t is None else min(t, cap)

    def advance(self, us: float) -> None:
        if not self.dispatching:
            super().advance(us)

    def run_until(self, t_us: int) -> None:
        if self.runner is None or self.dispatching or self._depth:
            return super().run_until(t_us)
        t_us = int(t_us)
        while True:
            stop = min(t_us, self._now + SLICE_US)
            nxt = SimClock.next_event_us(self)
            if nxt is not None and nxt < stop:
                stop = max(nxt, self._now)
            if stop > self._now:
                self.runner(stop)
            super().run_until(stop)
            if self._now >= t_us:
                return


class Emulator:
    """The Node process (hostsim/rp2040js/emulator.mjs) and its framed protocol."""

    def __init__(self) -> None:
        node = ensure_harness()
        self.proc = subprocess.Popen([node, str(HARNESS / "emulator.mjs")], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, bufsize=0)
        self.notes: list[str] = []

    def send(self, kind: str, payload: bytes = b"") -> None:
        try:
            self.proc.stdin.write(kind.encode() + struct.pack("<I", len(payload)) + payload)
        except (BrokenPipeError, OSError) as e:
            raise EmulatorError(f"the emulator process is gone: {self._stderr()}") from e

    def command(self, **msg) -> None:
        self.send("J", json.dumps(msg).encode())

    def _read(self, n: int) -> bytes:
        buf = bytearray()
        while len(buf) < n:
            got = self.proc.stdout.read(n - len(buf))
            if not got:
                raise EmulatorError(f"the emulator process ended: {self._stderr()}")
            buf += got
        return bytes(buf)

    def receive(self) -> tuple[str, bytes]:
        head = self._read(5)
        n = struct.unpack_from("<I", head, 1)[0]
        return chr(head[0]), self._read(n) if n else b""

    def _stderr(self) -> str:
        if self.proc.poll() is None:
            return "still running"
        return (self.proc.stderr.read() or b"").decode(errors="replace")[-2000:]

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.stdin.close()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        for f in (self.proc.stdout, self.proc.stderr):
            f.close()


# GPIOPinState of rp2040js -> (MCU drive, MCU pull)
_PIN_STATES = {0: (0, None), 1: (1, None), 2: (None, None), 3: (None, 1), 4: (None, 0), 5: (None, None)}


def firmware_files(board: str, calibration: tuple[float, ...] | None = None, *, precompile: bool = True,
                   boot_grace_ms: int | None = None) -> dict[str, bytes]:
    """Device path -> contents: what ``tinygl flash`` copies for ``board`` (``precompile``: as
    ``--mpy`` does, every module but main.py and config.py through mpy-cross -march=armv6m, so
    the viper code becomes Cortex-M0+ code), config.py with BOOT_GRACE_MS when given, and a
    touch calibration file when given."""
    files = board_files(board)
    if precompile:
        files = precompiled(files, board)
    if boot_grace_ms is not None:
        files["config.py"] += f"BOOT_GRACE_MS = {int(boot_grace_ms)}\n".encode()
    if calibration is not None:
        files["touch_cal.txt"] = (" ".join(repr(float(v)) for v in calibration) + "\n").encode()
    return files


class ConsoleStream:
    """The emulated Pico's USB CDC as tinygl.rawrepl's ByteStream: writes reach the device, reads
    take what it printed (``board.console``), running emulated time (1 ms) when nothing is there."""

    def __init__(self, board: "EmuPicoBoard") -> None:
        self.board = board

    def write(self, data: bytes) -> None:
        self.board.feed(data)

    def read(self, size: int = 1) -> bytes:
        b = self.board
        if not b.console:
            b.clock.run_until(b.clock.now_us + 1000)
        out = bytes(b.console[:size])
        del b.console[:size]
        return out

    def reset_input_buffer(self) -> None:
        self.board.console.clear()


class EmuPicoBoard(SimBoard):
    """A Pico board (firmware/boards/pico_*.py) on the emulated RP2040. Same attributes as a
    SimBoard (clock, panel, touch, buttons, gestures, frames_done, events, infos, glass(), crc32(),
    feed/reset/run_for, on_upstream), so SimLink and SimDisplay drive it unchanged; ``device`` and
    ``firmware`` are None (the firmware lives in the emulated chip)."""

    def __init__(self, name: str = "pico-st7789", *, seed: int = 0, touch_mapping: RawMapping | None = None,
                 calibration: tuple[float, ...] | None = None, boot: bool = True, precompile: bool = True,
                 boot_grace_ms: int | None = None, cache_dir: str | Path | None = None,
                 firmware: bool = True) -> None:
        if not name.startswith("pico"):
            raise ValueError(f"the emulated RP2040 runs Pico boards only, not {name!r}")
        self.name = name
        self.config = load_board_config(name)
        self._touch_override = None
        self.module = board_module_name(name)
        self.seed = seed
        self.clock = EmuClock()
        self.lock = threading.RLock()
        self._tmp = None
        self.fs_dir = Path(tempfile.gettempdir())
        self.hw = Hardware(self.clock, self.fs_dir, platform="rp2", seed=seed)
        self.on_upstream: Callable[[bytes], None] = lambda data: None
        self.frame_listeners: list[Callable[[int, int], None]] = []
        self._up_parser = tglwire.Parser(tglwire.UPSTREAM_MAX_PAYLOAD)
        self.frames_done: list[tuple[int, int, int]] = []
        self.events: list[tuple[int, int, tuple]] = []
        self._event_seqs: set[int] = set()
        self.infos: list[dict] = []
        self.boots = 0
        self.firmware = None
        self.device = None
        # what install writes (none on a blank chip: mpy-cross is not run for nothing)
        self.files = firmware_files(name, calibration, precompile=precompile,
                                    boot_grace_ms=boot_grace_ms) if firmware else {}
        self.with_firmware = firmware           # False: plain MicroPython on a blank flash (to flash it)
        self.boot_output = bytearray()          # what the device printed before its first packet
        self._boots_seen = 0                    # INFO(BOOT) packets received
        self.install_facts: dict = {}           # measured in the raw REPL right after installing
        self.spi_hz: dict[int, int] = {}        # SPI id -> SCK of its last transfer (the dividers' rate)
        self.upstream_log: bytearray | None = None  # set to a bytearray to keep every CDC byte sent
        self.cache_dir = Path(cache_dir or Path(tempfile.gettempdir()) / "tinygl-emupico")
        self._wire_panel()
        self._wire_touch(touch_mapping)
        self._wire_joystick_buttons()
        self.tools = tools_dir()
        self.emulator = Emulator()
        self.console: bytearray | None = None   # raw-REPL output while installing, else None
        self.repl: RawRepl | None = None        # the raw-REPL conversation (enter_raw_repl)
        self.notes = self.emulator.notes
        self._watch_inputs()
        self.clock.runner = self._run_emulator
        if boot:
            try:
                self.boot()
            except BaseException:
                self.close()
                raise

    # -- wiring to the emulated pins ---------------------------------------------------------
    def _watch_inputs(self) -> None:
        """Pins a chip or a button drives (touch PENIRQ, buttons) follow their nets into the chip."""
        pins = list((self.config.get("buttons") or {}).values())
        t = self.config.get("touch") or {}
        if t.get("irq") is not None:
            pins.append(t["irq"])
        self._input_pins = pins
        for pin in pins:
            self.hw.nets[pin].watch(lambda level, p=pin: self._set_input(p))

    def _set_input(self, pin: int) -> None:
        """Tell the chip what the board drives on ``pin`` (a chip, a button, a resistor, or
        nothing: then the MCU's own pull decides, inside the emulator)."""
        net = self.hw.nets[pin]
        drive = net.ext if net.ext is not None else net.board_pull
        self.emulator.send("I", bytes((pin, 2 if drive is None else (1 if drive else 0))))

    def _reply_cs(self) -> list[int]:
        """Chip selects of chips whose MISO the firmware reads (the XPT2046)."""
        t = self.config.get("touch") or {}
        return [t["cs"]] if t.get("driver") == "xpt2046" else []

    # -- running the chip ---------------------------------------------------------------------
    def _run_emulator(self, t_us: int) -> None:
        """Run the chip to t_us, applying what it does (pins, SPI, USB) at its times."""
        self.emulator.send("R", struct.pack("<d", t_us * 1000.0))
        clock = self.clock
        while True:
            kind, p = self.emulator.receive()
            if kind == "D":
                clock.set_now(int(struct.unpack("<d", p)[0] // 1000))
                return
            clock.dispatching = True
            try:
                if kind == "B":
                    spi, hz, t = struct.unpack_from("<BId", p)
                    clock.set_now(int(t // 1000))
                    self.spi_hz[spi] = hz
                    self.hw.spi_bus(spi).transfer(p[13:], hz)
                elif kind == "G":
                    pin, state, t = struct.unpack_from("<BBd", p)
                    clock.set_now(int(t // 1000))
                    drive, pull = _PIN_STATES.get(state, (None, None))
                    net = self.hw.nets[pin]
                    net.set_pull(pull)
                    net.drive_mcu(drive)
                elif kind == "Q":
                    spi, hz, t, mosi = struct.unpack_from("<BIdB", p)
                    clock.set_now(int(t // 1000))
                    self.spi_hz[spi] = hz
                    miso = self.hw.spi_bus(spi).transfer(bytes((mosi,)), hz)
                    self.emulator.send("S", miso[:1])
                elif kind == "C":
                    clock.set_now(int(struct.unpack_from("<d", p)[0] // 1000))
                    if self.console is not None:
                        self.console += p[8:]
                    else:
                        if len(self.boot_output) < 4096:
                            self.boot_output += p[8:]
                        if self.upstream_log is not None:
                            self.upstream_log += p[8:]
                        self._upstream(p[8:])
                elif kind == "T":
                    self.notes.append(p.decode(errors="replace"))
            finally:
                clock.dispatching = False

    def _start(self, **image: str) -> None:
        self.hw.release_pins()
        self._up_parser.reset()
        self.emulator.command(cmd="boot", bootrom=str(self.tools / BOOTROM), reply_cs=self._reply_cs(), **image)
        for pin in self._input_pins:
            self._set_input(pin)
        self.boots += 1

    def boot(self, timeout_s: float = 15) -> None:
        """Power on with the project's firmware installed (installed now unless cached) and run
        until main.py announces the device with INFO(BOOT), at most ``timeout_s`` emulated;
        with ``firmware=False``: MicroPython alone on a blank flash, at its REPL."""
        with self.lock:
            if not self.with_firmware:
                self._start(image=str(self.tools / FIRMWARE_IMAGE))
                self.clock.run_until(self.clock.now_us + 100_000)   # littlefs formatted, USB up
                return
            self.power_on()
            self.wait_ready(timeout_s)

    def power_on(self) -> None:
        """Start the chip from the cached flash image (installing the firmware first when there
        is none); main.py starts as on a real board."""
        image = self._cached_image()
        facts = image.with_suffix(".json")
        if image.exists() and facts.exists():
            self.install_facts = json.loads(facts.read_text())
            self._start(flash=str(image))
            return
        self._start(image=str(self.tools / FIRMWARE_IMAGE))
        self.install(self.files)
        image.parent.mkdir(parents=True, exist_ok=True)
        tmp = image.with_suffix(f".{os.getpid()}.tmp")
        self.emulator.command(cmd="save_flash", path=str(tmp))
        self.clock.run_until(self.clock.now_us + 1)     # the command is done once a run is
        os.replace(tmp, image)
        facts.write_text(json.dumps(self.install_facts))
        self.reset()

    def wait_ready(self, timeout_s: float = 15) -> None:
        """Run until the firmware sends INFO(BOOT) after the last boot or reset."""
        want = self._boots_seen + 1
        deadline = self.clock.now_us + int(timeout_s * 1e6)
        while self._boots_seen < want:
            if self.clock.now_us >= deadline:
                raise EmulatorError(f"no INFO(BOOT) within {timeout_s} s; the device printed "
                                    f"{bytes(self.boot_output[:500])!r}")
            self.clock.run_until(self.clock.now_us + 10_000)

    def _cached_image(self) -> Path:
        h = hashlib.sha256((self.tools / FIRMWARE_IMAGE).read_bytes())
        for path, data in sorted(self.files.items()):
            h.update(path.encode() + b"\0" + data + b"\0")
        return self.cache_dir / f"{self.module}-{h.hexdigest()[:16]}.flash"

    def reset(self) -> None:
        """Reset the chip (core and peripherals restart, flash kept): main.py runs again."""
        with self.lock:
            self.boot_output.clear()
            self.hw.release_pins()
            self._up_parser.reset()
            self.emulator.command(cmd="reset")
            for pin in self._input_pins:
                self._set_input(pin)
            self.boots += 1

    def _upstream(self, data: bytes) -> None:
        before = len(self.infos)
        super()._upstream(data)
        self._boots_seen += sum(1 for i in self.infos[before:] if i["flags"] & tglwire.INFO_BOOT)

    def feed(self, data: bytes) -> None:
        """Bytes the host sent reach the USB CDC now (the device takes them as it reads)."""
        self.emulator.send("U", bytes(data))

    def tick(self) -> None:
        """Nothing to do: the emulated firmware runs its own main loop."""

    def run_main(self, ms: float, host_bytes: list[tuple[float, bytes]] = ()) -> None:
        raise NotImplementedError("EmuPicoBoard always runs main.py: use run_for and feed")

    def backlight(self) -> float:
        pin = self.backlight_pin
        return 1.0 if pin is None else float(self.hw.nets[pin].level())

    def set_calibration(self, matrix: tuple[float, ...]) -> None:
        raise NotImplementedError("pass calibration= to EmuPicoBoard (it is installed with the firmware)")

    # -- the raw REPL, as mpremote talks to it (tinygl.rawrepl, in emulated time) --------------
    def enter_raw_repl(self, soft_reset: bool = True) -> RawRepl:
        """Interrupt whatever runs (Ctrl-C twice), enter the raw REPL (Ctrl-A) and, as mpremote
        does, soft-reset there (a fresh interpreter, main.py not run), so no module that main.py
        was importing when interrupted stays half-initialised. Returns the conversation; its
        bytes are the board's console until ``console`` is set back to None."""
        self.console = bytearray()
        self.clock.run_until(self.clock.now_us + 50_000)     # USB enumeration
        self.repl = RawRepl(ConsoleStream(self), timeout=20.0, clock=lambda: self.clock.now_us / 1e6,
                            sleep=lambda s: self.clock.run_until(self.clock.now_us + int(s * 1e6)))
        self._repl_call(self.repl.enter, soft_reset)
        return self.repl

    def _repl_call(self, fn: Callable, *args):
        try:
            return fn(*args)
        except ReplError as e:
            raise EmulatorError(f"the emulated Pico's raw REPL: {e}") from e

    def exec_raw(self, code: str) -> bytes:
        """Run ``code`` in the raw REPL (entered first); its stdout. A Python error on the
        device raises EmulatorError with its traceback."""
        return self._repl_call(self.repl.exec, code)

    def paste_raw(self, code: str) -> None:
        """Send ``code`` to the raw REPL and return once the device runs it (its output follows)."""
        self._repl_call(self.repl.start, code)

    def install(self, files: dict[str, bytes]) -> None:
        """Write ``files`` (device path -> bytes) as ``tinygl flash`` does (each read back by its
        SHA-256), then record what the firmware picked and the heap (``install_facts``)."""
        from tinygl.flash import copy_files
        repl = self.enter_raw_repl()
        self._repl_call(copy_files, repl, files, lambda line: None)
        out = self.exec_raw("import gc\ngc.collect()\nfree0 = gc.mem_free()\nimport rle, delta, main, device\n"
                            "gc.collect()\nprint(rle.EMITTER, delta.EMITTER, free0, gc.mem_free())").split()
        self.install_facts = {"rle_emitter": out[0].decode(), "delta_emitter": out[1].decode(),
                              "heap_free_at_start": int(out[2]), "heap_free_with_firmware": int(out[3])}
        self.console = None

    def close(self) -> None:
        self.clock.runner = None
        self.emulator.close()


def emulated_board_names() -> list[str]:
    """The boards that also exist on the emulated RP2040: "<pico board>-emu"."""
    return [n + EMU_SUFFIX for n in board_names() if n.startswith("pico")]


def open_board(name: str, *, seed: int = 0, **kw) -> SimBoard:
    """A SimBoard for a firmware board name, an EmuPicoBoard for "<pico board>-emu" (SimBoard's
    touch_driver/tick_us do not apply to it; ``firmware=False``, a blank chip, only to it)."""
    if not name.endswith(EMU_SUFFIX):
        if kw.pop("firmware", True) is False:
            raise ValueError(f"only the emulated boards ({', '.join(emulated_board_names())}) start blank")
        return SimBoard(name, seed=seed, **kw)
    if kw.pop("touch_driver", None):
        raise ValueError("the emulated Pico boards have no I2C touch controller to swap")
    kw.pop("tick_us", None)
    return EmuPicoBoard(name[:-len(EMU_SUFFIX)], seed=seed, **kw)
