"""SimBoard: a board from firmware/boards/*.py wired up in simulation, with its firmware running.

Reads the board's BOARD dict, creates the chips (panel, touch, joystick, buttons) and attaches
them to the simulated buses and nets by the board's pin numbers, copies the firmware files onto
the device's filesystem (as ``mpremote cp`` would, plus a config.py naming the board), loads
them with hostsim.runtime and creates ``Device(board, write)`` exactly as firmware/main.py does.
Bytes for the device go to ``feed``; bytes the device sends go to ``on_upstream``.
"""
from __future__ import annotations

import shutil
import tempfile
import threading
from pathlib import Path
from typing import Any, Callable

import numpy as np

from tinygl.firmware import tglwire
from tinygl.firmware.boards import NAMES as KNOWN_BOARDS
from tinygl.hostsim.clock import SimClock
from tinygl.hostsim.gestures import Gestures
from tinygl.hostsim.hardware import DeviceReset, Hardware, SimulationStopped
from tinygl.hostsim.inputs import Button, Joystick
from tinygl.hostsim.panels import Panel, variant_for
from tinygl.hostsim.runtime import Firmware, load_firmware
from tinygl.hostsim.touch import (
    CST816S,
    XPT2046,
    FT6x36,
    PointMapping,
    RawMapping,
    TouchSurface,
)

FIRMWARE_DIR = Path(tglwire.__file__).resolve().parent  # the firmware package, in a checkout or installed
# A resistive film mounted turned against the glass, as on common ILI9341 modules.
DEFAULT_XPT_MAPPING = RawMapping(x_range=(240, 3860), y_range=(190, 3880), swap_xy=True, invert_x=True)


# I2C (id, sda, scl) choices for a touch controller added in simulation (RP2040 datasheet 1.4.3
# function table: I2C1 on GP2/3, GP6/7, GP10/11, GP14/15, GP18/19, GP26/27).
ADDED_TOUCH_I2C = ((1, 6, 7), (1, 2, 3), (1, 14, 15), (1, 26, 27), (1, 10, 11), (1, 18, 19))


def _pins_used(value: Any) -> set[int]:
    if isinstance(value, dict):
        return set().union(*(_pins_used(v) for k, v in value.items() if k not in ("id", "baudrate", "freq",
                                                                                  "width", "height", "rotation")))
    return {value} if isinstance(value, int) and not isinstance(value, bool) else set()


def added_touch(config: dict, platform: str) -> dict:
    """An FT6x36 touch entry on pins the board leaves free: what the simulator gives every board
    whose real hardware has no touch screen (the capacitive module's INT and RST on free GPIOs)."""
    used = set().union(*(_pins_used(config.get(k) or {}) for k in ("panel", "joystick", "buttons")))
    for bus_id, sda, scl in ADDED_TOUCH_I2C:
        if {sda, scl} & used or any(bus_id == (v or {}).get("i2c", {}).get("id") for v in config.values()
                                    if isinstance(v, dict)):
            continue
        spare = [p for p in range(29 if platform == "rp2" else 48) if p not in used | {sda, scl}]
        return {"driver": "ft6x36", "i2c": {"id": bus_id, "scl": scl, "sda": sda, "freq": 400_000},
                "irq": spare[0], "rst": spare[1]}
    raise ValueError(f"board {config.get('name')!r}: no free I2C pins for a simulated touch controller")


def board_names() -> list[str]:
    """The boards firmware/boards/__init__.py lists, as the host spells them ("pico-st7789")."""
    return sorted(n.replace("_", "-") for n in KNOWN_BOARDS)


def board_module_name(name: str) -> str:
    """"pico-st7789" -> "pico_st7789" (the file name in firmware/boards/); ValueError for any
    name that is not one of the known boards, so no string reaches a path, exec or import."""
    module = name.replace("-", "_") if isinstance(name, str) else None
    if module not in KNOWN_BOARDS:
        raise ValueError(f"unknown board {name!r}; known: {', '.join(board_names())}")
    return module


def load_board_config(name: str) -> dict:
    """The BOARD dict of firmware/boards/<name>.py, read on the host (known boards only)."""
    path = FIRMWARE_DIR / "boards" / f"{board_module_name(name)}.py"
    ns: dict[str, Any] = {}
    exec(compile(path.read_text(), str(path), "exec"), ns)
    return ns["BOARD"]


class SimBoard:
    """One simulated board. Attributes: clock, hw, panel, touch_surface, touch (chip or None),
    joystick, buttons (name -> Button), gestures, firmware, device, lock."""

    def __init__(self, name: str = "pico-st7789", *, seed: int = 0, clock: SimClock | None = None,
                 touch_driver: str | None = None, touch_mapping: RawMapping | None = None,
                 calibration: tuple[float, ...] | None = None, fs_dir: str | Path | None = None,
                 tick_us: int | None = 2_000, boot: bool = True, sim_touch: bool = True) -> None:
        self.name = name
        self.config = load_board_config(name)
        self._touch_override = None
        self.sim_touch = None         # the touch entry added to a board that has none (sim_touch=True)
        if sim_touch and not self.config.get("touch"):
            self.sim_touch = added_touch(self.config, "esp32" if name.startswith("esp32") else "rp2")
            self.config["touch"] = self.sim_touch
        if touch_driver and touch_driver != (self.config.get("touch") or {}).get("driver"):
            if touch_driver not in ("ft6x36", "cst816s") or "i2c" not in (self.config.get("touch") or {}):
                raise ValueError(f"board {name!r} has no I2C touch controller to replace with {touch_driver!r}")
            self.config["touch"] = dict(self.config["touch"], driver=touch_driver)
            self._touch_override = touch_driver
        self.module = board_module_name(name)
        self.seed = seed
        self.clock = clock or SimClock()
        self.lock = threading.RLock()
        self._tmp = None if fs_dir else tempfile.TemporaryDirectory(prefix=f"hostsim-{self.module}-")
        self.fs_dir = Path(fs_dir) if fs_dir else Path(self._tmp.name)
        platform = "esp32" if name.startswith("esp32") else "rp2"
        self.hw = Hardware(self.clock, self.fs_dir, platform=platform, seed=seed)
        self.hw.stdout = self._upstream
        self.on_upstream: Callable[[bytes], None] = lambda data: None
        self.frame_listeners: list[Callable[[int, int], None]] = []
        self._up_parser = tglwire.Parser(tglwire.UPSTREAM_MAX_PAYLOAD)
        self.frames_done: list[tuple[int, int, int]] = []     # (frame_no, device_crc, status)
        self.events: list[tuple[int, int, tuple]] = []        # (kind, timestamp_ms, fields), re-sends dropped
        self._event_seqs: set[int] = set()
        self.infos: list[dict] = []
        self.boots = 0
        link = self.config.get("link") or {}
        if link.get("kind") == "uart":                 # host bytes arrive in the UART's receive buffer
            self.hw.uart_rx[link.get("id", 0)] = self.hw.stdin
            self.hw.uart_tx[link.get("id", 0)] = self._upstream
        self._wire_panel()
        self._wire_touch(touch_mapping)
        self._wire_joystick_buttons()
        self._install_files(calibration)
        self.firmware: Firmware | None = None
        self.device: Any = None
        self._tick_us = tick_us
        if boot:
            self.boot()

    # -- wiring --------------------------------------------------------------------------------
    def _wire_panel(self) -> None:
        p = self.config["panel"]
        bus = self.hw.spi_bus(p["spi"]["id"], p["spi"].get("sck"))
        rst = self.hw.nets[p["rst"]] if p.get("rst") is not None else None
        if rst is not None:
            rst.set_board_pull(1)                  # modules pull RST up
        cs = self.hw.nets[p["cs"]]
        cs.set_board_pull(1)
        self.panel = Panel(variant_for(p["driver"], p["width"], p["height"], p.get("variant")),
                           self.clock, self.hw.nets[p["dc"]], rst, seed=self.seed)
        bus.attach(self.panel, cs)
        self.backlight_pin = p.get("bl")

    def _wire_touch(self, mapping: RawMapping | None) -> None:
        g = self.panel.glass
        self.touch_surface = TouchSurface(self.clock, g.width, g.height)
        self.gestures = Gestures(self.clock, self.touch_surface, self.screen_to_glass)
        t = self.config.get("touch")
        self.touch: Any = None
        if not t:
            return
        irq = self.hw.nets[t["irq"]] if t.get("irq") is not None else None
        if t["driver"] == "xpt2046":
            spi = t.get("spi") or self.config["panel"]["spi"]
            bus = self.hw.spi_bus(spi["id"], spi.get("sck"))
            cs = self.hw.nets[t["cs"]]
            cs.set_board_pull(1)
            self.touch = XPT2046(self.clock, self.touch_surface, irq, mapping=mapping or DEFAULT_XPT_MAPPING,
                                 seed=self.seed + 1)
            bus.attach(self.touch, cs)
            return
        i2c = t["i2c"]
        bus = self.hw.i2c_bus(i2c["id"], i2c.get("scl"))
        rst = self.hw.nets[t["rst"]] if t.get("rst") is not None else None
        if rst is not None:
            rst.set_board_pull(1)
        points = PointMapping(g.width, g.height)
        if t["driver"] == "ft6x36":
            self.touch = FT6x36(self.clock, self.touch_surface, irq, mapping=points, seed=self.seed + 1)
        elif t["driver"] == "cst816s":
            self.touch = CST816S(self.clock, self.touch_surface, irq, rst, mapping=points)
        else:
            raise ValueError(f"unknown touch driver {t['driver']!r}")
        bus.attach(self.touch.address, self.touch)

    def _wire_joystick_buttons(self) -> None:
        j = self.config.get("joystick")
        self.joystick = None
        if j:
            self.joystick = Joystick(seed=self.seed + 2)
            self.hw.adc[j["x_adc"]] = lambda: self.joystick.read_u16(0)
            self.hw.adc[j["y_adc"]] = lambda: self.joystick.read_u16(1)
        self.buttons = {name: Button(self.clock, self.hw.nets[pin], seed=self.seed + 10 + i)
                        for i, (name, pin) in enumerate(sorted((self.config.get("buttons") or {}).items()))}

    def _install_files(self, calibration: tuple[float, ...] | None) -> None:
        """Copy the firmware onto the device's filesystem and name the board in config.py."""
        for src in FIRMWARE_DIR.glob("*.py"):
            if src.name != "__init__.py":
                shutil.copy(src, self.fs_dir / src.name)
        (self.fs_dir / "boards").mkdir(exist_ok=True)
        for src in (FIRMWARE_DIR / "boards").glob("*.py"):
            shutil.copy(src, self.fs_dir / "boards" / src.name)
        (self.fs_dir / "config.py").write_text(f'BOARD = "{self.module}"\n')
        if self.sim_touch:
            # As a user would who adds a touch module to the board: one more entry in its file.
            with open(self.fs_dir / "boards" / f"{self.module}.py", "a") as f:
                f.write(f"\nBOARD[\"touch\"] = {self.sim_touch!r}\n")
        if self._touch_override:
            # The board file's own advice for other touch modules: change its touch driver.
            with open(self.fs_dir / "boards" / f"{self.module}.py", "a") as f:
                f.write(f'\nBOARD["touch"]["driver"] = "{self._touch_override}"\n')
        if calibration is not None:
            self.set_calibration(calibration)

    def set_calibration(self, matrix: tuple[float, ...]) -> None:
        """Store a touch calibration file on the device (firmware/calibrate.py's format)."""
        (self.fs_dir / "touch_cal.txt").write_text(" ".join(repr(float(v)) for v in matrix) + "\n")

    # -- running -------------------------------------------------------------------------------
    def boot(self) -> None:
        """Power on / reset the MCU: fresh firmware namespace, board from config.py, Device()."""
        with self.lock:
            self.hw.release_pins()
            self._up_parser.reset()
            self.firmware = load_firmware(self.hw)
            boards = self.firmware.import_module("boards")
            config = self.firmware.import_module("config")
            device_mod = self.firmware.import_module("device")
            self.boots += 1
            self.device = device_mod.Device(boards.load(config.BOARD), self._upstream)
            if self._tick_us:
                self._schedule_tick(self.boots)

    def _schedule_tick(self, generation: int) -> None:
        def tick() -> None:
            if generation != self.boots:
                return                              # an older firmware's tick loop
            self.tick()
            self.clock.call_later(self._tick_us, tick, isr=False)
        self.clock.call_later(self._tick_us, tick, isr=False)

    def run_main(self, ms: float, host_bytes: list[tuple[float, bytes]] = ()) -> None:
        """Reset the MCU and run firmware/main.py's ``run()`` itself (boot grace, safe mode, USB link
        via sys.stdin/stdout and select, the forever loop) for ``ms`` of simulated time.
        ``host_bytes``: (time_ms from now, data) arriving in the USB receive buffer. Afterwards
        ``device`` is None (main.py keeps its Device to itself); use frames_done/infos/glass()."""
        with self.lock:
            self.hw.release_pins()
            self._up_parser.reset()
            self.firmware = load_firmware(self.hw)
            self.device = None
            self.boots += 1
            t0 = self.clock.now_us
            for t_ms, data in host_bytes:
                self.clock.call_at(t0 + int(t_ms * 1000), lambda d=bytes(data): self.hw.stdin.push(d))
            self.hw.stop_at_us = t0 + int(ms * 1000)
            try:
                self.firmware.import_module("main").run()
            except SimulationStopped:
                pass
            finally:
                self.hw.stop_at_us = None

    def reset(self) -> None:
        """Reset the MCU (as the reset button or machine.reset() would); the panel keeps power."""
        self.boot()

    def _guard(self, fn: Callable[[], None]) -> None:
        with self.lock:
            try:
                fn()
            except DeviceReset:
                self.boot()

    def feed(self, data: bytes) -> None:
        """Bytes the host sent arrive at the device now."""
        self._guard(lambda: self.device.feed(bytes(data)))

    def tick(self) -> None:
        """One pass of the firmware main loop's input polling."""
        self._guard(self.device.tick)

    def run_for(self, ms: float) -> None:
        """Let simulated time pass (ticks, gestures, scheduled deliveries all happen)."""
        self.clock.advance(ms * 1000)

    def _upstream(self, data: bytes) -> None:
        data = bytes(data)
        for ptype, _flags, seq, payload in self._up_parser.packets(data):
            if ptype == tglwire.FRAME_DONE:
                done = tglwire.unpack_frame_done(payload)
                repeat = bool(self.frames_done) and self.frames_done[-1][0] == done[0]
                self.frames_done.append(done)
                if not repeat:
                    for fn in list(self.frame_listeners):
                        fn(done[0], done[2])
            elif ptype == tglwire.EVENT:
                if seq not in self._event_seqs:          # re-sent until UP_ACK: keep one copy
                    self._event_seqs.add(seq)
                    self.events.append(tglwire.unpack_event(payload))
            elif ptype == tglwire.INFO:
                self.infos.append(tglwire.unpack_info(payload))
                self._event_seqs.clear()                 # a handshake restarts the event numbers
        self.on_upstream(data)

    # -- looking at it -------------------------------------------------------------------------
    def glass(self) -> np.ndarray:
        """(H, W) RGB565 of what the glass shows, upright in the orientation the firmware set."""
        with self.lock:
            return self.panel.visible()

    def crc32(self) -> int:
        """tinygl.frame_crc32 of ``glass()`` (imported here: the GL package loads numba, which hostsim needs not)."""
        from tinygl.gl.framebuffer import frame_crc32
        return frame_crc32(self.glass())

    def screen_to_glass(self, x: float, y: float) -> tuple[float, float]:
        return self.panel.screen_to_glass(x, y)

    def backlight(self) -> float:
        """Backlight level 0..1 from the PWM duty (or the pin level) on the board's BL pin."""
        pin = self.backlight_pin
        if pin is None:
            return 1.0
        if pin in self.hw.pwm:
            return self.hw.pwm[pin][1] / 65535
        return float(self.hw.nets[pin].level())

    def close(self) -> None:
        if self._tmp is not None:
            self._tmp.cleanup()
            self._tmp = None

    def __enter__(self) -> "SimBoard":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
