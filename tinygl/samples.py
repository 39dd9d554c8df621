"""Test pictures for colour work, generated (so no licence question and the same pixels everywhere):
a grey-and-colour gradient ramp and a landscape standing in for a photograph (smooth sky gradients
where banding shows, textured ground where noise hides it)."""
from __future__ import annotations

import numpy as np


def ramp(width: int = 240, height: int = 240) -> np.ndarray:
    """(H, W, 3) floats: four horizontal ramps from black: grey, red, green, blue."""
    t = np.linspace(0.0, 1.0, width)
    out = np.zeros((height, width, 3))
    band = height // 4
    for k, rgb in enumerate([(1, 1, 1), (1, 0, 0), (0, 1, 0), (0, 0, 1)]):
        out[k * band:(k + 1) * band if k < 3 else height] = t[:, None] * np.array(rgb, float)
    return out


def _fractal_profile(n: int, rng: np.random.Generator, roughness: float = 0.55) -> np.ndarray:
    """A 1D midpoint-displacement ridge line of n points in [0, 1]."""
    size = 1
    while size < n - 1:
        size *= 2
    h = np.zeros(size + 1)
    h[0], h[-1] = rng.uniform(0.3, 0.7, 2)
    step, amp = size, 0.5
    while step > 1:
        half = step // 2
        mid = (h[:-step:step] + h[step::step]) / 2 + rng.uniform(-amp, amp, size // step)
        h[half::step] = mid
        step, amp = half, amp * roughness
    return np.clip(h[:n], 0, 1)


def _value_noise(h: int, w: int, cell: int, rng: np.random.Generator) -> np.ndarray:
    """Smooth noise in [0, 1]: random values on a grid of ``cell`` pixels, bicubically eased between."""
    gy, gx = h // cell + 2, w // cell + 2
    g = rng.uniform(0, 1, (gy, gx))
    y, x = np.mgrid[:h, :w] / cell
    iy, ix = y.astype(int), x.astype(int)
    fy, fx = y - iy, x - ix
    fy, fx = fy * fy * (3 - 2 * fy), fx * fx * (3 - 2 * fx)
    top = g[iy, ix] * (1 - fx) + g[iy, ix + 1] * fx
    bottom = g[iy + 1, ix] * (1 - fx) + g[iy + 1, ix + 1] * fx
    return top * (1 - fy) + bottom * fy


def landscape(width: int = 240, height: int = 240, seed: int = 8) -> np.ndarray:
    """(H, W, 3) floats in [0, 1]: sunset sky, sun, hazy mountains, green hills and a lake mirroring them."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[:height, :width] / np.array([height, width])[:, None, None]
    horizon = 0.62
    # sky: deep blue overhead to warm orange at the horizon, a glow around the sun
    s = np.clip(y / horizon, 0, 1)[..., None]
    sky = (1 - s) * np.array([0.10, 0.22, 0.52]) + s * np.array([0.98, 0.62, 0.36])
    sun_x, sun_y = 0.68, 0.47
    d = np.hypot((x - sun_x) * width / height, y - sun_y)[..., None]
    sky = sky + np.exp(-(d / 0.12) ** 2) * np.array([0.5, 0.35, 0.15]) + (d < 0.045) * np.array([0.6, 0.5, 0.4])
    img = np.clip(sky, 0, 1)
    # far mountains (hazy blue) and near hills (green, textured)
    cols = np.arange(width)
    far = horizon - 0.22 * _fractal_profile(width, rng)
    near = horizon - 0.09 * _fractal_profile(width, rng, 0.6)
    texture = _value_noise(height, width, 6, rng) * 0.6 + _value_noise(height, width, 2, rng) * 0.4
    row = y[:, 0][:, None]
    far_mask = (row >= far[cols][None, :]) & (row < horizon)
    img[far_mask] = (np.array([0.36, 0.40, 0.58]) * (0.9 + 0.2 * texture[..., None]))[far_mask]
    near_mask = (row >= near[cols][None, :]) & (row < horizon)
    shade = np.clip((row - near[cols][None, :]) / 0.1, 0, 1)[..., None]
    hills = (np.array([0.22, 0.42, 0.16]) * (1 - 0.5 * shade) * (0.7 + 0.6 * texture[..., None]))
    img[near_mask] = hills[near_mask]
    # lake: the scene above the horizon mirrored, darker and bluer, rippled
    lake = row >= horizon
    src = np.clip(2 * horizon - row - 1.5 / height, 0, horizon - 1.5 / height)
    ripple = np.sin(row * 220 + 3 * np.sin(x * 40)) * 0.004 * np.clip((row - horizon) / 0.05, 0, 1)
    src_rows = np.clip(((src + ripple) * height).astype(int), 0, height - 1)
    mirrored = img[src_rows, np.arange(width)[None, :]]
    img = np.where(lake[..., None], mirrored * np.array([0.7, 0.78, 0.9]) + 0.03, img)
    return np.clip(img, 0, 1)
