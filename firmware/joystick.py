"""Analog joystick on two ADC channels: centre calibration, dead zone, change threshold.

The centre is the average of CENTRE_READS readings at start; deflection is scaled separately on
each side of the centre to -32767..32767, values inside the dead zone read 0, and poll()
reports a new value only when it moved by more than the change threshold (or returned to 0).
"""
import machine

CENTRE_READS = 10  # centre = average of ~10 reads at start
DEAD_ZONE = 0.05  # 5 % of full deflection reads as centred
CHANGE = 0.03  # report only changes larger than 3 % of full scale
FULL = 32767


def scale(raw, centre, dead=DEAD_ZONE):
    """One axis: 16-bit ADC reading -> -32767..32767 with the dead zone removed."""
    d = raw - centre
    span = (65535 - centre) if d > 0 else centre
    if span <= 0:
        return 0
    f = d / span
    if f > 1.0:
        f = 1.0
    elif f < -1.0:
        f = -1.0
    if -dead < f < dead:
        return 0
    f = (f - dead) / (1.0 - dead) if f > 0 else (f + dead) / (1.0 - dead)
    return int(f * FULL)


class Joystick:
    """poll() -> (x, y) when the stick moved enough since the last report, else None."""

    def __init__(self, x_adc, y_adc, invert_x=False, invert_y=False):
        self.ax = machine.ADC(machine.Pin(x_adc))
        self.ay = machine.ADC(machine.Pin(y_adc))
        self.invert_x = invert_x
        self.invert_y = invert_y
        self.cx, self.cy = self.calibrate()
        self.x = 0
        self.y = 0

    def calibrate(self):
        """Measure the resting centre of both axes."""
        sx = 0
        sy = 0
        for _ in range(CENTRE_READS):
            sx += self.ax.read_u16()
            sy += self.ay.read_u16()
        return sx // CENTRE_READS, sy // CENTRE_READS

    def read(self):
        """Current (x, y) in -32767..32767."""
        x = scale(self.ax.read_u16(), self.cx)
        y = scale(self.ay.read_u16(), self.cy)
        return (-x if self.invert_x else x), (-y if self.invert_y else y)

    def poll(self):
        x, y = self.read()
        t = int(CHANGE * FULL)
        moved = abs(x - self.x) > t or abs(y - self.y) > t
        recentred = (x == 0 and y == 0) and (self.x != 0 or self.y != 0)
        if not (moved or recentred):
            return None
        self.x = x
        self.y = y
        return x, y
