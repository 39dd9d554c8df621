"""Dither methods on RGB565: mean error and banding per method, on the gradient ramp and the landscape.

One JSON line per (image, method):
  mean_error    mean |blurred(result) - blurred(original)| in 8-bit units, blur a Gaussian of sigma 1 px
                (what the eye integrates at a small panel's pixel pitch)
  raw_error     mean |result - original| in 8-bit units (no blur: dithers trade this for the above)
  visible_steps banding of the ramp: column-to-column jumps of each blurred ramp's row-averaged profile
                exceeding the original's by more than one 8-bit level, summed over the four ramps and
                three channels; max_step is the largest such excess jump (8-bit units; ramp only)
  ms            time to quantise the 240x240 image (best of 5)
"""
from __future__ import annotations

import json
import time

import numpy as np

from tinygl import dither, samples
from tinygl.color import rgb565_to_float


def blur(img: np.ndarray, sigma: float = 1.0) -> np.ndarray:
    """Separable Gaussian blur, edges clamped."""
    r = int(3 * sigma)
    k = np.exp(-(np.arange(-r, r + 1) ** 2) / (2 * sigma * sigma))
    k /= k.sum()
    pad = np.pad(img, ((r, r), (r, r), (0, 0)), mode="edge")
    rows = sum(k[i] * pad[:, i:i + img.shape[1]] for i in range(2 * r + 1))
    return sum(k[i] * rows[i:i + img.shape[0]] for i in range(2 * r + 1))


def banding(result: np.ndarray, original: np.ndarray) -> tuple[int, float]:
    """(visible steps, largest excess jump) of the ramp image, both blurred as for mean_error."""
    got, want = blur(result) * 255, blur(original) * 255
    band = result.shape[0] // 4
    excess = []
    for k in range(4):
        rows = slice(k * band + 8, (k + 1) * band - 8)          # away from the blur's mixing of bands
        g, w = got[rows].mean(axis=0), want[rows].mean(axis=0)
        excess.append(np.abs(np.diff(g, axis=0)) - np.abs(np.diff(w, axis=0)))
    e = np.concatenate(excess)
    return int(np.count_nonzero(e > 1.0)), round(float(e.max()), 2)


def main() -> None:
    images = {"ramp": samples.ramp(), "landscape": samples.landscape()}
    dither.blue_noise_mask()                # generated once, outside the timing
    for name, img in images.items():
        for method in dither.METHODS:
            times = []
            for _ in range(5):
                t0 = time.perf_counter()
                q = dither.quantize(img, method)
                times.append(time.perf_counter() - t0)
            got = rgb565_to_float(q)
            rec = dict(bench="dither", image=name, method=method,
                       mean_error=round(float(np.abs(blur(got) - blur(img)).mean() * 255), 3),
                       raw_error=round(float(np.abs(got - img).mean() * 255), 3),
                       ms=round(min(times) * 1e3, 2))
            if name == "ramp":
                rec["visible_steps"], rec["max_step"] = banding(got, img)
            print(json.dumps(rec))


if __name__ == "__main__":
    main()
