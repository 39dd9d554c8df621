"""The unmodified firmware running in hostsim: frames it decodes show on the simulated glass, and a
tap at a screen position arrives as a touch event within one pixel (after calibration) in every
rotation."""
import zlib

import numpy as np
import pytest

from tinygl.firmware import tglwire as w
from tinygl.hostsim.board import SimBoard
from tinygl import frame_crc32


class Host:
    """A minimal in-order host: numbers sequenced packets and feeds them straight to the device."""

    def __init__(self, board):
        self.board = board
        self.seq = 0
        self.events_seen = 0
        board.feed(w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 99)))

    def send(self, ptype, payload):
        self.board.feed(w.build_packet(ptype, self.seq, payload))
        self.seq += 1

    def rotate(self, r):
        self.send(w.ROTATION, bytes([r]))
        info = self.board.infos[-1]
        return info["width"], info["height"]

    def frame(self, fb, frame_no, rects=None):
        """Send fb (H, W) uint16: whole as RAW bands, or the given (x, y, w, h, encoding) rects."""
        h, wd = fb.shape
        be = fb.astype(">u2")
        if rects is None:
            rows = max(1, 2000 // (wd * 2))
            rects = [(0, y, wd, min(rows, h - y), w.ENC_RAW) for y in range(0, h, rows)]
        for x, y, rw, rh, enc in rects:
            block = be[y:y + rh, x:x + rw]
            if enc == w.ENC_RAW:
                data = block.tobytes()
            elif enc == w.ENC_RLE:
                data = w.rle_encode(block.tobytes())
            else:
                assert (block == block.flat[0]).all()
                data = block.tobytes()[:2]
            self.send(w.RECT, w.pack_rect_header(x, y, rw, rh, enc) + data)
        self.send(w.FRAME_END, w.pack_frame_end(frame_no, zlib.crc32(be.tobytes())))
        return self.board.frames_done[-1]

    def ack_events(self):
        n = len(self.board.events)
        self.board.feed(w.build_packet(w.UP_ACK, 0, w.pack_up_ack(n & 0xFFFF)))


BOARDS = ["pico-st7789", "pico-ili9341", "esp32s3-st7789"]


@pytest.mark.parametrize("name", BOARDS)
def test_frames_show_on_the_glass_in_every_rotation(name):
    rng = np.random.default_rng(1)
    with SimBoard(name, seed=3) as board:
        host = Host(board)
        for r in range(4):
            wd, h = host.rotate(r)
            fb = rng.integers(0, 65536, size=(h, wd), dtype=np.uint16)
            done = host.frame(fb, 10 * r)
            assert done[0] == 10 * r and done[2] == w.DONE_MATCH
            np.testing.assert_array_equal(board.glass(), fb)
            # Partial update: an RLE block with runs, a SOLID bar, a RAW patch.
            fb[5:45, 7:107] = np.repeat(np.arange(100, dtype=np.uint16) // 7 * 0x0841, 40).reshape(100, 40).T
            fb[h - 20:h - 10, :] = 0xFFE0
            fb[50:60, wd - 30:wd - 1] = rng.integers(0, 65536, size=(10, 29), dtype=np.uint16)
            done = host.frame(fb, 10 * r + 1, rects=[(7, 5, 100, 40, w.ENC_RLE), (0, h - 20, wd, 10, w.ENC_SOLID),
                                                     (wd - 30, 50, 29, 10, w.ENC_RAW)])
            assert done[2] == w.DONE_MATCH
            assert board.crc32() == frame_crc32(fb)
            np.testing.assert_array_equal(board.glass(), fb)
        assert board.panel.log.ignored == []


def run_calibration(board):
    """Run the firmware's 3-point calibration with scripted taps on its targets."""
    cal = board.firmware.import_module("calibrate")
    panel = board.device.panel
    w0, h0 = panel.variant["rotations"][0][1:3]
    t = board.clock.now_us // 1000 + 50
    for fx, fy in cal.TARGETS:
        board.gestures.tap(int(fx * w0), int(fy * h0), at_ms=t, hold_ms=250)
        t += 600
    m = cal.run(panel, board.device.inputs.touch, path="touch_cal.txt", timeout_ms=5000)
    assert m is not None
    board.device.inputs.matrix = m
    return m


TOUCH_BOARDS = [("pico-ili9341", None), ("esp32s3-st7789", "ft6x36"), ("esp32s3-st7789", "cst816s")]


@pytest.mark.parametrize("name,driver", TOUCH_BOARDS)
def test_tap_arrives_within_one_pixel_in_every_rotation(name, driver):
    with SimBoard(name, seed=5, touch_driver=driver) as board:
        if board.config["touch"]["driver"] == "xpt2046":
            run_calibration(board)
            assert (board.fs_dir / "touch_cal.txt").is_file()
        host = Host(board)
        for r in range(4):
            wd, h = host.rotate(r)
            for sx, sy in [(10, 12), (wd - 11, h - 9), (wd // 2, h // 3)]:
                before = len(board.events)
                end = board.gestures.tap(sx, sy, at_ms=board.clock.now_us / 1000 + 30, hold_ms=120)
                board.clock.run_until(end + 60_000)
                new = board.events[before:]
                downs = [f for kind, _t, f in new if kind == w.EV_TOUCH_DOWN]
                ups = [f for kind, _t, f in new if kind == w.EV_TOUCH_UP]
                assert downs and ups, f"rotation {r}: no down/up for a tap at {(sx, sy)}: {new}"
                x, y = downs[0][:2]
                assert abs(x - sx) <= 1 and abs(y - sy) <= 1, f"rotation {r}: tap {(sx, sy)} -> {(x, y)}"
                host.ack_events()
        assert all(not bus.log for bus in board.hw.spi.values())   # touch reads re-clocked the shared bus


def test_buttons_debounce_through_the_firmware():
    with SimBoard("pico-st7789", seed=2) as board:
        Host(board)
        board.buttons["A"].click(hold_ms=200)
        board.run_for(400)
        kinds = [(kind, f[0]) for kind, _t, f in board.events]
        names = sorted(board.config["buttons"])
        a = names.index("A")
        assert kinds == [(w.EV_BUTTON_DOWN, a), (w.EV_BUTTON_UP, a)]   # bounce filtered: one press


def test_board_errors_are_clear():
    with pytest.raises(ValueError, match="unknown board"):
        SimBoard("pico-nothing")
    with pytest.raises(ValueError, match="no I2C touch"):
        SimBoard("pico-st7789", touch_driver="cst816s", sim_touch=False)


def test_cst816s_sleep_is_survived():
    """The CST816S NAKs after 2 s idle; the firmware treats that as 'not touched' and a tap wakes it."""
    with SimBoard("esp32s3-st7789", seed=1, touch_driver="cst816s") as board:
        Host(board)
        board.run_for(2500)
        assert board.touch.naks > 0
        before = len(board.events)
        end = board.gestures.tap(100, 100, hold_ms=100)
        board.clock.run_until(end + 50_000)
        assert any(kind == w.EV_TOUCH_DOWN for kind, _t, _f in board.events[before:])


def test_runtime_isolates_devices_and_refuses_cpython_only_modules():
    import binascii
    import sys
    import time

    with SimBoard("pico-st7789", seed=1) as a, SimBoard("pico-st7789", seed=1) as b:
        ta, tb = a.firmware.import_module("tglwire"), b.firmware.import_module("tglwire")
        assert ta is not tb and ta.crc32 is binascii.crc32        # zlib is not MicroPython: binascii chosen
        assert a.firmware.import_module("time") is not b.firmware.import_module("time")
        assert sys.modules["time"] is time and "ticks_ms" not in vars(time)
        with pytest.raises(ImportError):
            a.firmware.import_module("numpy")
        before = b.clock.now_us
        a.run_for(1000)
        assert b.clock.now_us == before and a.clock.now_us - before >= 1_000_000   # separate clocks


def test_stand_in_semantics():
    with SimBoard("pico-st7789") as board:
        fw = board.firmware
        mp, tm, machine = fw.import_module("micropython"), fw.import_module("time"), fw.import_module("machine")
        buf = bytearray(8)
        p16 = fw.builtins["ptr16"](buf)
        p16[1] = 0x12345                                       # truncated to 16 bits, little-endian
        assert buf[2:4] == b"\x45\x23"
        p32 = fw.builtins["ptr32"](buf)
        p32[1] = -1
        assert p32[1] == -1 and buf[4:] == b"\xff" * 4
        assert mp.const(7) == 7 and mp.viper(len) is len
        assert tm.ticks_diff(tm.ticks_add(5, -10), 5) == -10
        assert tm.ticks_diff(1, (1 << 30) - 1) == 2                   # wraps at 2**30
        assert tm.mktime((2000, 1, 2, 0, 0, 0, 0, 0)) == 86400           # MicroPython's 2000 epoch
        assert tm.gmtime(86400)[:3] == (2000, 1, 2)
        seen = []
        pin = machine.Pin(27, machine.Pin.IN, machine.Pin.PULL_UP)
        pin.irq(lambda p: seen.append(p.value()), trigger=machine.Pin.IRQ_FALLING)
        board.hw.nets[27].drive_ext(0)
        board.hw.nets[27].drive_ext(None)
        assert seen == [0] and pin.value() == 1
        spi = machine.SPI(1)
        with pytest.raises(ValueError):
            spi.write_readinto(b"ab", bytearray(1))
        with pytest.raises(ValueError, match="no such bus"):
            machine.I2C(0, scl=machine.Pin(5), sda=machine.Pin(4))
        fired = []
        t0 = board.clock.now_us
        timer = machine.Timer(-1, mode=machine.Timer.PERIODIC, period=10, callback=lambda t: fired.append(board.clock.now_us - t0))
        board.run_for(35)
        timer.deinit()
        board.run_for(30)
        assert fired == [10_000, 20_000, 30_000]
        pwm = machine.PWM(machine.Pin(13), freq=1000, duty_u16=32768)
        assert board.backlight() == 32768 / 65535 and pwm.duty_ns() == 32768 * 10**6 // 65535   # 1 ms period


def test_same_seed_same_run():
    def run():
        with SimBoard("esp32s3-st7789", seed=4) as board:
            host = Host(board)
            fb = np.random.default_rng(0).integers(0, 65536, size=(320, 240), dtype=np.uint16)
            host.frame(fb, 1)
            board.gestures.drag(20, 30, 200, 280, duration_ms=200)
            board.joystick.set(0.8, -0.3)
            board.run_for(400)
            return board.crc32(), board.events, board.clock.now_us
    assert run() == run()


def test_joystick_through_the_firmware():
    """Full right deflection reads +32767 on x, the rest position is inside the 5 % dead zone."""
    with SimBoard("esp32s3-st7789", seed=6) as board:
        host = Host(board)
        board.joystick.set(1.0, 0.0)
        board.run_for(100)
        sticks = [f for kind, _t, f in board.events if kind == w.EV_JOYSTICK]
        assert sticks and sticks[-1] == (32767, 0)
        host.ack_events()
        board.joystick.set(0.0, -0.5)
        board.run_for(100)
        x, y = [f for kind, _t, f in board.events if kind == w.EV_JOYSTICK][-1]
        # half travel up: (0.5 - 0.05) / 0.95 of full scale, within the ADC noise
        assert x == 0 and abs(y + 32767 * 0.45 / 0.95) < 400


def test_main_py_runs_the_usb_loop():
    """firmware/main.py itself: boot grace, INFO(BOOT) on sys.stdout, HELLO and a frame through
    sys.stdin.buffer and select.poll, then the glass shows the frame."""
    with SimBoard("pico-st7789", boot=False) as board:
        fb = np.zeros((240, 240), dtype=np.uint16)
        fb[:, 100:] = 0x07E0
        be = fb.astype(">u2").tobytes()
        hello = w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 321))
        rect = w.build_packet(w.RECT, 0, w.pack_rect_header(100, 0, 140, 240, w.ENC_SOLID) + b"\x07\xe0")
        black = w.build_packet(w.RECT, 1, w.pack_rect_header(0, 0, 100, 240, w.ENC_SOLID) + b"\x00\x00")
        end = w.build_packet(w.FRAME_END, 2, w.pack_frame_end(4, zlib.crc32(be)))
        board.run_main(3000, [(2500, hello), (2600, rect + black + end)])
        assert [i["session"] for i in board.infos] == [0, 321] and board.infos[0]["flags"] & w.INFO_BOOT
        assert board.frames_done == [(4, zlib.crc32(be), w.DONE_MATCH)]
        np.testing.assert_array_equal(board.glass(), fb)


def test_main_py_safe_mode_with_a_button_held():
    with SimBoard("pico-st7789", boot=False) as board:
        board.buttons["A"].press()
        board.run_main(3000)
        assert board.infos == [] and board.clock.now_us >= 2_000_000   # stayed in the REPL


class DirectBus:
    """The firmware's PanelBus contract straight onto a simulated SPI bus (no MCU in between)."""

    def __init__(self, variant):
        from tinygl.hostsim.bus import Nets, SpiBus
        from tinygl.hostsim.clock import SimClock
        from tinygl.hostsim.panels import Panel

        self.clock = SimClock()
        nets = Nets()
        self.cs, self.dc, self.rst = nets["cs"], nets["dc"], nets["rst"]
        for n in (self.cs, self.rst):
            n.drive_mcu(1)
        self.spi = SpiBus(self.clock)
        self.spi.baudrate = 40_000_000
        self.chip = Panel(variant, self.clock, self.dc, self.rst)
        self.spi.attach(self.chip, self.cs)

    def command(self, cmd, data=None):
        self.cs.drive_mcu(0)
        self.dc.drive_mcu(0)
        self.spi.transfer(bytes([cmd]))
        if data:
            self.dc.drive_mcu(1)
            self.spi.transfer(bytes(data))
        self.cs.drive_mcu(1)

    def write_data(self, buf):
        self.cs.drive_mcu(0)
        self.dc.drive_mcu(1)
        self.spi.transfer(bytes(buf))
        self.cs.drive_mcu(1)

    def hard_reset(self):
        self.rst.drive_mcu(0)
        self.clock.advance(1000)
        self.rst.drive_mcu(1)
        self.clock.advance(120_000)

    def sleep_ms(self, ms):
        self.clock.advance(ms * 1000)

    def set_backlight(self, level):
        pass


def firmware_variants():
    from tinygl.firmware import panels as fw_panels
    from tinygl.hostsim.panels import VARIANTS
    return sorted(set(fw_panels.VARIANTS) & set(VARIANTS))


@pytest.mark.parametrize("variant", firmware_variants())
def test_firmware_rotation_tables_fit_the_simulated_modules(variant):
    """Every firmware rotation row, through the firmware's own driver, shows the image upright on
    hostsim's model of that module (glass position, mirroring, colour filter, IPS)."""
    from tinygl.firmware import panels as fw_panels
    from tinygl.firmware.panel import Panel as Driver

    rows = fw_panels.VARIANTS[variant]["rotations"]
    bus = DirectBus(variant)
    drv = Driver(bus, rows[0][1], rows[0][2], 0, variant, controller=fw_panels.VARIANTS[variant]["controller"])
    drv.init()
    rng = np.random.default_rng(7)
    k0 = bus.chip.orientation()
    for r in range(4):
        drv.set_rotation(r)
        img = rng.integers(0, 65536, size=(drv.height, drv.width), dtype=np.uint16)
        drv.blit(0, 0, drv.width, drv.height, img.astype(">u2").tobytes())
        assert bus.chip.orientation() == (k0 + r) % 4          # successive quarter turns, no mirror
        np.testing.assert_array_equal(bus.chip.visible(), img)
    assert bus.chip.log.ignored == []
