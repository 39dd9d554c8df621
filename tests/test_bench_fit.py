"""bench/raster.py --model's least squares: frame times made from known costs give those costs back, and a frame
time the model cannot describe shows in the residuals."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench"))
import raster as R  # noqa: E402 - bench/raster.py

# (triangles, fragments, panel pixels) of a sweep like --model's: fragments and pixels varying apart
POINTS = [(t, f, p) for t in (64, 1024, 16384) for p in (256, 57600, 153600) for f in (p // 2, p // 8)]


def _rows(t: int, f: int) -> int:
    """Rows of the point's front triangles (any count that does not move with the others in step will do)."""
    return int(t / 2 * math.sqrt(f / (t / 2)))


def _ms(t: int, f: int, p: int) -> float:
    """0.1 ms a frame, 0.25 us a triangle, 0.03 us a fragment, 0.002 us a pixel, 0.3 us a triangle row."""
    return 0.1 + 0.25e-3 * t + 0.03e-3 * f + 0.002e-3 * p + 0.3e-3 * _rows(t, f)


def test_exact_costs_come_back_with_zero_residuals() -> None:
    fit = R._least_squares([(t, f, p, _rows(t, f), _ms(t, f, p)) for t, f, p in POINTS], 5)
    assert fit["fixed_ms"] == pytest.approx(0.1, abs=1e-4)
    assert fit["per_triangle_us"] == pytest.approx(0.25, abs=1e-4)
    assert fit["per_fragment_us"] == pytest.approx(0.03, abs=1e-5)
    assert fit["per_pixel_us"] == pytest.approx(0.002, abs=1e-5)
    assert fit["per_row_us"] == pytest.approx(0.3, abs=1e-4)
    assert fit["residual_max_rel"] < 1e-3


def test_a_missing_term_shows_in_the_residuals() -> None:
    three = R._least_squares([(t, f, p, _rows(t, f), _ms(t, f, p)) for t, f, p in POINTS], 3)
    assert three["residual_max_rel"] > 0.05


def test_the_weights_keep_the_small_frames_intercept() -> None:
    """One long frame 30 % off (preemption) barely moves the fixed cost the short frames pin down (unweighted, the
    same rows give -0.18 ms)."""
    rows = [(t, f, p, _rows(t, f), _ms(t, f, p) * (1.3 if (t, p) == (16384, 153600) else 1.0)) for t, f, p in POINTS]
    assert R._least_squares(rows, 5)["fixed_ms"] == pytest.approx(0.1, abs=0.01)
