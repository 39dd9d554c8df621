"""Every board, every rotation: a tap on the simulated glass comes back as the pixel under the finger.

The finger taps in screen coordinates (what a person sees, hostsim.gestures), the touch chip
reports through the unmodified firmware (calibration matrix, rotation), and the host receives
the event over the modelled link. Resistive touch is calibrated first with the firmware's own
on-panel 3-point screen (the finger taps the crosshairs it sees on the glass).
"""
import pytest

from tinygl.display import open_display
from tinygl.hostsim.board import SimBoard, board_names
from tinygl.hostsim.calibration import calibrate, crosshair

POINTS = ((0.0, 0.0), (1.0, 1.0), (0.5, 0.5), (0.02, 0.97), (0.97, 0.03), (0.3, 0.7))
CALIBRATED = {}


def matrix_for(board):
    """The matrix the board's calibration screen stores (None for capacitive touch: needs none)."""
    if board not in CALIBRATED:
        with SimBoard(board) as b:
            CALIBRATED[board] = calibrate(b) if b.config["touch"]["driver"] == "xpt2046" else None
    return CALIBRATED[board]


def taps(display, points):
    """Tap each point (fractions of the current size) -> list of (asked, reported) pixel pairs."""
    out = []
    w, h = display.width, display.height
    for fx, fy in points:
        x, y = round(fx * (w - 1)), round(fy * (h - 1))
        display.board.gestures.tap(x, y, at_ms=display.clock() * 1000 + 5, hold_ms=60)
        got = []
        for _ in range(60):
            got += [e for e in display.events() if e.kind == "touch_down"]
            if got:
                break
        assert got, f"no touch_down for a tap at {(x, y)}"
        for _ in range(60):                       # let the release arrive before the next tap
            if any(e.kind == "touch_up" for e in display.events()):
                break
        out.append(((x, y), (got[0].x, got[0].y)))
    return out


@pytest.mark.parametrize("board", board_names())
def test_every_rotation_maps_a_tap_to_within_one_pixel(board):
    with open_display(f"sim:{board}", calibration=matrix_for(board)) as d:
        assert d.info["inputs"] & 1, "every simulated board has touch"
        for rotation in range(4):
            d.set_rotation(rotation)
            for asked, got in taps(d, POINTS):
                assert abs(got[0] - asked[0]) <= 1 and abs(got[1] - asked[1]) <= 1, \
                    f"{board} rotation {rotation}: tap {asked} reported at {got}"


def test_ili9341_uncalibrated_is_upright_and_within_four_pixels():
    """Before calibration the XPT2046 maps through the nominal raw span and the board's film flags
    (invert_x, invert_y): no longer rotated 180 degrees (tap(10, 10) came back as (306, 227))."""
    with open_display("sim:pico-ili9341") as d:
        for rotation in range(4):
            d.set_rotation(rotation)
            for asked, got in taps(d, POINTS):
                assert abs(got[0] - asked[0]) <= 4 and abs(got[1] - asked[1]) <= 4, \
                    f"rotation {rotation}: tap {asked} reported at {got}"


def test_calibration_is_stored_and_reloaded_at_boot(tmp_path):
    """The calibration screen stores touch_cal.txt on the device; the next boot uses it."""
    with SimBoard("pico-ili9341", fs_dir=tmp_path) as b:
        m = calibrate(b)
        assert m is not None and len(m) == 6
        stored = (tmp_path / "touch_cal.txt").read_text().split()
        assert tuple(float(v) for v in stored) == m
        assert b.device.inputs.matrix == m
        b.reset()
        assert b.device.inputs.matrix == m           # reloaded by firmware/inputs.py at boot
        # the fit sends the three targets' raw readings onto the crosshairs (calibrate.TARGETS)
        assert crosshair(b.glass()) is None            # the screen was cleared afterwards


def test_calibration_times_out_without_a_finger():
    with SimBoard("pico-ili9341") as b:
        b.gestures.tap = lambda *a, **k: None        # nobody touches the panel
        assert calibrate(b, timeout_ms=500) is None


def test_calibration_option_is_checked():
    with pytest.raises(ValueError, match="6 numbers"):
        open_display("sim:pico-ili9341", calibration=(1.0, 0.0))
    with pytest.raises(ValueError, match="simulated boards only"):
        open_display("png:/tmp/x", calibration=(1, 0, 0, 0, 1, 0))
