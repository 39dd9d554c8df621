"""3-point touch calibration: draw targets, fit the affine raw -> screen matrix, keep it in a file.

The matrix (a, b, c, d, e, f) maps a raw touch reading to rotation-0 panel pixels:
x = a*rx + b*ry + c, y = d*rx + e*ry + f (XPT2046 axes are rotated or mirrored
against the glass). Three non-collinear targets determine it exactly (Cramer's rule). The file is
one line of six numbers on the device filesystem, read back by inputs.py at boot.
"""
import time

CAL_FILE = "touch_cal.txt"
TARGETS = ((0.15, 0.15), (0.85, 0.5), (0.5, 0.85))  # fractions of rotation-0 width/height
SAMPLES = 8  # readings averaged per target
TARGET_COLOUR = 0xFFFF
ARM = 10  # crosshair half length in pixels


def fit(raw, screen):
    """Affine (a, b, c, d, e, f) taking the three raw points onto the three screen points."""
    (x1, y1), (x2, y2), (x3, y3) = raw
    det = x1 * (y2 - y3) - x2 * (y1 - y3) + x3 * (y1 - y2)
    if det == 0:
        raise ValueError("calibration points are collinear")
    out = []
    for k in (0, 1):
        s1, s2, s3 = screen[0][k], screen[1][k], screen[2][k]
        a = (s1 * (y2 - y3) - s2 * (y1 - y3) + s3 * (y1 - y2)) / det
        b = (x1 * (s2 - s3) - x2 * (s1 - s3) + x3 * (s1 - s2)) / det
        c = (x1 * (y2 * s3 - y3 * s2) - x2 * (y1 * s3 - y3 * s1) + x3 * (y1 * s2 - y2 * s1)) / det
        out.extend((a, b, c))
    return tuple(out)


def apply(m, rx, ry):
    """Raw reading -> rotation-0 screen point (floats)."""
    return m[0] * rx + m[1] * ry + m[2], m[3] * rx + m[4] * ry + m[5]


def save(m, path=CAL_FILE):
    with open(path, "w") as f:
        f.write(" ".join(repr(float(v)) for v in m) + "\n")


def load(path=CAL_FILE):
    """The stored matrix, or None if there is no (valid) calibration file."""
    try:
        with open(path) as f:
            parts = f.read().split()
    except OSError:
        return None
    if len(parts) != 6:
        return None
    try:
        return tuple(float(p) for p in parts)
    except ValueError:
        return None


def draw_target(panel, x, y, colour):
    """A crosshair centred on (x, y), clipped to the panel."""
    x0 = max(0, x - ARM)
    y0 = max(0, y - ARM)
    panel.fill(x0, y, min(panel.width, x + ARM + 1) - x0, 1, colour)
    panel.fill(x, y0, 1, min(panel.height, y + ARM + 1) - y0, colour)


def _wait_touch(touch, poll_ms, timeout_ms):
    """Average SAMPLES readings of one press, then wait for the release; None on timeout."""
    t0 = time.ticks_ms()
    sx = sy = n = 0
    while n < SAMPLES:
        if timeout_ms is not None and time.ticks_diff(time.ticks_ms(), t0) > timeout_ms:
            return None
        r = touch.read()
        if r is None:
            if n:  # released early: use what was collected
                break
        else:
            sx += r[0]
            sy += r[1]
            n += 1
        time.sleep_ms(poll_ms)
    while touch.read() is not None:
        if timeout_ms is not None and time.ticks_diff(time.ticks_ms(), t0) > timeout_ms:
            break
        time.sleep_ms(poll_ms)
    return sx / n, sy / n


def run(panel, touch, path=CAL_FILE, poll_ms=10, timeout_ms=None):
    """Show three targets in rotation 0, fit and store the matrix; returns it (None on timeout).

    The panel's rotation is restored and the screen cleared afterwards.
    """
    rotation = panel.rotation
    panel.set_rotation(0)
    w, h = panel.width, panel.height
    screen = [(int(fx * w), int(fy * h)) for fx, fy in TARGETS]
    raw = []
    m = None
    try:
        for x, y in screen:
            panel.fill(0, 0, w, h, 0)
            draw_target(panel, x, y, TARGET_COLOUR)
            r = _wait_touch(touch, poll_ms, timeout_ms)
            if r is None:
                return None
            raw.append(r)
        m = fit(raw, screen)
        if path:
            save(m, path)
        return m
    finally:
        panel.set_rotation(rotation)
        panel.fill(0, 0, panel.width, panel.height, 0)
