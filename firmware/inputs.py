"""The board's input devices (touch, joystick, buttons) turned into protocol events.

Touch readings go raw -> rotation-0 pixels (calibration matrix) -> current rotation (rotation r
shows the image turned r quarter turns clockwise, panels.py), clamped to the panel. Polling is
rate-limited so a tight main loop does not spend its time on I2C/SPI reads.
"""
import machine
import time

import buttons as _buttons
import tglwire as w

TOUCH_POLL_MS = 10
JOYSTICK_POLL_MS = 20
RAW_RANGE = (200, 3900)  # XPT2046 raw span used until the device is calibrated


def _i2c(cfg):
    return machine.I2C(cfg["id"], scl=machine.Pin(cfg["scl"]), sda=machine.Pin(cfg["sda"]),
                       freq=cfg.get("freq", 400_000))


def make_touch(cfg, panel_cfg):
    """Touch driver for a board's "touch" entry, or None."""
    if not cfg:
        return None
    kind = cfg["driver"]
    if kind == "xpt2046":
        import bus
        import xpt2046
        tspi = cfg.get("spi") or panel_cfg["spi"]
        shared = tspi["id"] == panel_cfg["spi"]["id"]  # same bus as the panel: restore its clock
        restore = panel_cfg["spi"].get("baudrate") if shared else None
        return xpt2046.XPT2046(bus.spi_from_config(tspi), cfg["cs"], cfg.get("irq"), restore)
    if kind == "ft6x36":
        import ft6x36
        return ft6x36.FT6x36(_i2c(cfg["i2c"]), cfg.get("irq"), cfg.get("rst"))
    if kind == "cst816s":
        import cst816s
        return cst816s.CST816S(_i2c(cfg["i2c"]), cfg.get("irq"), cfg.get("rst"))
    raise ValueError("unknown touch driver %r" % (kind,))


def default_matrix(cfg, width, height):
    """Raw -> rotation-0 pixels before calibration: identity for capacitive controllers
    (they report pixels), the nominal raw span stretched over the glass for XPT2046, with the
    board's ``swap_xy`` / ``invert_x`` / ``invert_y`` saying how its film is mounted."""
    if cfg["driver"] != "xpt2046":
        return (1.0, 0.0, 0.0, 0.0, 1.0, 0.0)
    lo, hi = RAW_RANGE
    # Each screen axis is one raw channel stretched over the glass: x from raw X (raw Y when
    # swap_xy), reversed when the film is mounted mirrored on that axis (invert_x / invert_y).
    sx = (width - 1) / (hi - lo)
    sy = (height - 1) / (hi - lo)
    ax, cx = (-sx, (width - 1) + lo * sx) if cfg.get("invert_x") else (sx, -lo * sx)
    ay, cy = (-sy, (height - 1) + lo * sy) if cfg.get("invert_y") else (sy, -lo * sy)
    if cfg.get("swap_xy"):
        return (0.0, ax, cx, ay, 0.0, cy)
    return (ax, 0.0, cx, 0.0, ay, cy)


def rotate_point(u, v, rotation, w0, h0):
    """Rotation-0 pixel (u, v) of a w0 x h0 panel -> logical pixel in the given rotation."""
    if rotation == 1:
        return v, w0 - 1 - u
    if rotation == 2:
        return w0 - 1 - u, h0 - 1 - v
    if rotation == 3:
        return h0 - 1 - v, u
    return u, v


class Inputs:
    """poll(now, emit) calls emit(kind, timestamp_ms, a, b, c) for each new input event."""

    def __init__(self, board, panel, cal_path=None):
        self.panel = panel
        r0 = panel.variant["rotations"][0]
        self.w0 = r0[1]
        self.h0 = r0[2]
        tcfg = board.get("touch")
        self.touch = make_touch(tcfg, board["panel"])
        self.matrix = None
        if self.touch is not None:
            import calibrate  # only with touch: a board without it keeps that module's heap
            self._apply = calibrate.apply
            self.matrix = calibrate.load(cal_path or calibrate.CAL_FILE) or default_matrix(tcfg, self.w0, self.h0)
        jcfg = board.get("joystick")
        self.joystick = None
        if jcfg:
            import joystick
            self.joystick = joystick.Joystick(jcfg["x_adc"], jcfg["y_adc"],
                                              jcfg.get("invert_x", False), jcfg.get("invert_y", False))
        bcfg = board.get("buttons") or {}
        self.buttons = _buttons.Buttons(bcfg) if bcfg else None
        self.mask = ((w.INPUT_TOUCH if self.touch else 0) | (w.INPUT_JOYSTICK if self.joystick else 0)
                     | (w.INPUT_BUTTONS if self.buttons else 0))
        now = time.ticks_ms()
        self._t_touch = now
        self._t_joy = now
        self.down = False
        self.x = 0
        self.y = 0
        self._u = 0  # the last touch on the glass (rotation 0)
        self._v = 0

    def glass_point(self, rx, ry):
        """Raw touch reading -> pixel of the glass in rotation 0, clamped."""
        u, v = self._apply(self.matrix, rx, ry)
        u = int(u + 0.5)
        v = int(v + 0.5)
        u = 0 if u < 0 else (self.w0 - 1 if u >= self.w0 else u)
        v = 0 if v < 0 else (self.h0 - 1 if v >= self.h0 else v)
        return u, v

    def screen_point(self, rx, ry):
        """Raw touch reading -> logical pixel in the panel's current rotation, clamped."""
        u, v = self.glass_point(rx, ry)
        return rotate_point(u, v, self.panel.rotation, self.w0, self.h0)

    def poll(self, now, emit):
        if self.touch is not None and time.ticks_diff(now, self._t_touch) >= TOUCH_POLL_MS:
            self._t_touch = now
            self._poll_touch(now, emit)
        if self.joystick is not None and time.ticks_diff(now, self._t_joy) >= JOYSTICK_POLL_MS:
            self._t_joy = now
            j = self.joystick.poll()
            if j is not None:
                emit(w.EV_JOYSTICK, now, j[0], j[1], 0)
        if self.buttons is not None:
            for what, i, t in self.buttons.poll(now):
                kind = (w.EV_BUTTON_DOWN if what == _buttons.DOWN else
                        w.EV_BUTTON_UP if what == _buttons.UP else w.EV_BUTTON_LONG)
                emit(kind, t, i, 0, 0)

    def _poll_touch(self, now, emit):
        r = self.touch.read()
        if r is None:
            if self.down:  # where the touch left, in the rotation of now (it may have changed)
                self.down = False
                x, y = rotate_point(self._u, self._v, self.panel.rotation, self.w0, self.h0)
                emit(w.EV_TOUCH_UP, now, x, y, 0)
            return
        self._u, self._v = self.glass_point(r[0], r[1])
        x, y = rotate_point(self._u, self._v, self.panel.rotation, self.w0, self.h0)
        z = r[2] if r[2] < 0xFFFF else 0xFFFF
        if not self.down:
            self.down = True
            self.x, self.y = x, y
            emit(w.EV_TOUCH_DOWN, now, x, y, z)
        elif x != self.x or y != self.y:
            self.x, self.y = x, y
            emit(w.EV_TOUCH_MOVE, now, x, y, z)
