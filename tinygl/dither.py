"""Dithering to RGB565: ordered (Bayer 4x4, 8x8), blue noise (a void-and-cluster mask) and
Floyd-Steinberg error diffusion, beside plain exact rounding (book 8.13.4).

Ordered and blue-noise dithers add a per-pixel threshold that depends only on the pixel's
position, so an animation's still parts never shimmer; Floyd-Steinberg is for still images.
Input is (H, W, 3) RGB: uint8, or floats in [0, 1]; values are quantised as given (gamma-encoded,
as the panel expects them).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
from numba import njit

from tinygl.color import float_to_rgb565

LEVELS = np.array([31, 63, 31])          # the top level of each 5-6-5 channel
METHODS = ("round", "bayer4", "bayer8", "bluenoise", "floyd-steinberg")
BLUE_NOISE_SIZE = 64
BLUE_NOISE_SIGMA = 1.5                   # Ulichney's Gaussian for the void-and-cluster energy
BLUE_NOISE_SEED = 565


def bayer_matrix(n: int) -> np.ndarray:
    """The n x n Bayer index matrix (n a power of two): M2 = [[0, 2], [3, 1]], M2n = [[4M, 4M+2], [4M+3, 4M+1]]."""
    if n < 2 or n & (n - 1):
        raise ValueError("Bayer matrix size must be a power of two >= 2, got %r" % (n,))
    m = np.array([[0, 2], [3, 1]])
    while m.shape[0] < n:
        m = np.block([[4 * m, 4 * m + 2], [4 * m + 3, 4 * m + 1]])
    return m


def _toroidal_kernel(size: int, sigma: float) -> np.ndarray:
    """Integer Gaussian weights (scaled by 2**20) of the toroidal distance to pixel (0, 0): integer
    energies make the mask the same on every machine."""
    d = np.minimum(np.arange(size), size - np.arange(size))
    r2 = d[:, None] ** 2 + d[None, :] ** 2
    return np.round(np.exp(-r2 / (2 * sigma * sigma)) * (1 << 20)).astype(np.int64)


@lru_cache(maxsize=None)
def blue_noise_mask(size: int = BLUE_NOISE_SIZE, sigma: float = BLUE_NOISE_SIGMA, seed: int = BLUE_NOISE_SEED) -> np.ndarray:
    """A (size, size) blue-noise rank mask (each of 0..size*size-1 once) by Ulichney's void-and-cluster:
    a seeded random tenth of the pixels relaxed by moving the tightest cluster into the largest void
    until stable, then ranks given by removing clusters (below) and filling voids (above)."""
    kernel = _toroidal_kernel(size, sigma)
    n = size * size

    def energy_of(pattern: np.ndarray) -> np.ndarray:
        e = np.zeros((size, size), np.int64)
        for y, x in zip(*np.nonzero(pattern)):
            e += np.roll(kernel, (y, x), axis=(0, 1))
        return e

    def flip(pattern, energy, idx, value):
        y, x = divmod(int(idx), size)
        pattern[y, x] = value
        energy += np.roll(kernel, (y, x), axis=(0, 1)) * (1 if value else -1)

    big = np.iinfo(np.int64).max
    rng = np.random.default_rng(seed)
    pattern = np.zeros((size, size), bool)
    pattern.flat[rng.choice(n, n // 10, replace=False)] = True
    energy = energy_of(pattern)
    while True:                                   # relax: tightest cluster -> largest void
        cluster = int(np.argmax(np.where(pattern, energy, -big)))
        flip(pattern, energy, cluster, False)
        void = int(np.argmin(np.where(pattern, big, energy)))
        flip(pattern, energy, void, True)
        if void == cluster:
            break
    ranks = np.zeros(n, np.int64)
    ones = int(pattern.sum())
    p, e = pattern.copy(), energy.copy()
    for rank in range(ones - 1, -1, -1):          # phase 1: ranks of the initial pattern, clusters first out
        cluster = int(np.argmax(np.where(p, e, -big)))
        flip(p, e, cluster, False)
        ranks[cluster] = rank
    for rank in range(ones, n):                   # phases 2 and 3: fill the largest void each time
        void = int(np.argmin(np.where(pattern, big, energy)))
        flip(pattern, energy, void, True)
        ranks[void] = rank
    return ranks.reshape(size, size)


def _as_float(rgb) -> np.ndarray:
    a = np.asarray(rgb)
    if a.ndim != 3 or a.shape[2] != 3:
        raise ValueError("need an (H, W, 3) RGB image, got shape %s" % (a.shape,))
    if a.dtype == np.uint8:
        return a / 255.0
    a = a.astype(np.float64)
    if not np.isfinite(a).all():
        raise ValueError("RGB values must be finite")
    return np.clip(a, 0.0, 1.0)


def threshold_dither(rgb, thresholds: np.ndarray) -> np.ndarray:
    """Quantise each channel to floor(v * L + t) with t in (0, 1) from the tiled ``thresholds`` matrix
    (t = 1/2 everywhere is exact rounding), packed as RGB565."""
    c = _as_float(rgb)
    h, w, _ = c.shape
    th, tw = thresholds.shape
    t = np.tile(thresholds, (-(-h // th), -(-w // tw)))[:h, :w, None]
    q = np.minimum(np.floor(c * LEVELS + t), LEVELS).astype(np.uint16)
    return (q[..., 0] << 11) | (q[..., 1] << 5) | q[..., 2]


@njit(cache=True)
def _floyd_steinberg(c, levels):
    """Error diffusion in place over (H, W, 3) floats in level units; returns the (H, W, 3) levels."""
    h, w, _ = c.shape
    out = np.zeros((h, w, 3), np.uint16)
    for y in range(h):
        for x in range(w):
            for k in range(3):
                v = c[y, x, k]
                q = np.floor(v + 0.5)
                q = min(max(q, 0.0), levels[k])
                out[y, x, k] = np.uint16(q)
                err = v - q
                if x + 1 < w:
                    c[y, x + 1, k] += err * (7.0 / 16.0)
                if y + 1 < h:
                    if x > 0:
                        c[y + 1, x - 1, k] += err * (3.0 / 16.0)
                    c[y + 1, x, k] += err * (5.0 / 16.0)
                    if x + 1 < w:
                        c[y + 1, x + 1, k] += err * (1.0 / 16.0)
    return out


def floyd_steinberg(rgb) -> np.ndarray:
    """Floyd-Steinberg error diffusion (7, 3, 5, 1 sixteenths) to RGB565, rows left to right."""
    c = np.ascontiguousarray(_as_float(rgb) * LEVELS)
    q = _floyd_steinberg(c, LEVELS.astype(np.float64))
    return (q[..., 0] << 11) | (q[..., 1] << 5) | q[..., 2]


def quantize(rgb, method: str = "round") -> np.ndarray:
    """(H, W, 3) RGB -> (H, W) RGB565 by ``method``: 'round' (exact rounding), 'bayer4', 'bayer8',
    'bluenoise' (thresholds from blue_noise_mask) or 'floyd-steinberg'."""
    if method == "round":
        return float_to_rgb565(_as_float(rgb))
    if method in ("bayer4", "bayer8"):
        m = bayer_matrix(int(method[5:]))
        return threshold_dither(rgb, (m + 0.5) / m.size)
    if method == "bluenoise":
        m = blue_noise_mask()
        return threshold_dither(rgb, (m + 0.5) / m.size)
    if method == "floyd-steinberg":
        return floyd_steinberg(rgb)
    raise ValueError("dither method must be one of %s, got %r" % (METHODS, method))
