"""Colour on 16 bits: gamma (sRGB, power law), the colour matrix, HSV/YUV, exact RGB565 rounding and
the dithers, against published constants, colorsys (the standard library's reference) and hand counts."""
import colorsys

import numpy as np
import pytest

from tinygl import color, dither


def test_srgb_known_values_and_round_trip():
    assert color.srgb_to_linear(0.5) == pytest.approx(0.214041, abs=1e-6)     # ((0.5 + 0.055) / 1.055) ** 2.4
    assert color.srgb_to_linear(0.04045) == pytest.approx(0.04045 / 12.92)
    assert color.linear_to_srgb(0.0031308) == pytest.approx(0.04045, abs=1e-6)
    v = np.linspace(0, 1, 101)
    assert np.allclose(color.linear_to_srgb(color.srgb_to_linear(v)), v, atol=1e-12)


def test_power_law_gamma():
    assert color.gamma_encode(0.25, 2.0) == pytest.approx(0.5)
    assert color.gamma_decode(0.5, 2.0) == pytest.approx(0.25)
    with pytest.raises(ValueError):
        color.gamma_encode(0.5, 0)


def test_color_matrix_subtractive_and_saturation():
    rgba = np.array([0.2, 0.3, 0.4, 1.0])
    assert np.allclose(color.apply_color_matrix(rgba, color.SUBTRACTIVE_MATRIX), [0.8, 0.7, 0.6, 1.0])
    grey = color.apply_color_matrix([1.0, 0.0, 0.0], color.saturation_matrix(0.0))
    assert np.allclose(grey, [0.299] * 3)
    assert np.allclose(color.apply_color_matrix([0.1, 0.5, 0.9], color.saturation_matrix(1.0)), [0.1, 0.5, 0.9])


def test_hsv_matches_colorsys():
    rng = np.random.default_rng(0)
    rgb = rng.uniform(0, 1, (500, 3))
    rgb[:5] = [[0, 0, 0], [1, 1, 1], [1, 0, 0], [0.5, 0.5, 0.5], [0, 1, 1]]
    hsv = color.rgb_to_hsv(rgb)
    want = np.array([colorsys.rgb_to_hsv(*c) for c in rgb])
    assert np.allclose(hsv, want, atol=1e-12)
    assert np.allclose(color.hsv_to_rgb(hsv), rgb, atol=1e-12)
    assert np.allclose(color.hsv_to_rgb(want), [colorsys.hsv_to_rgb(*c) for c in want], atol=1e-12)


def test_yuv_bt601_by_hand():
    # red: Y = 0.299, U = 0.492 * (0 - 0.299) = -0.14711, V = 0.877 * (1 - 0.299) = 0.61478
    assert np.allclose(color.rgb_to_yuv([1, 0, 0]), [0.299, -0.147108, 0.614777], atol=1e-6)
    assert np.allclose(color.rgb_to_yuv([1, 1, 1]), [1, 0, 0], atol=1e-12)
    rgb = np.random.default_rng(1).uniform(0, 1, (100, 3))
    assert np.allclose(color.yuv_to_rgb(color.rgb_to_yuv(rgb)), rgb, atol=1e-12)


def test_float_quantisation_rounds_exactly_like_the_8_bit_path():
    v = np.arange(256, dtype=np.uint8)
    rgb8 = np.stack([v, v, v], axis=1)
    assert np.array_equal(color.float_to_rgb565(rgb8 / 255.0), color.rgb888_to_rgb565(rgb8))
    assert int(color.float_to_rgb565([0.5, 0.5, 0.5])) == (16 << 11) | (32 << 5) | 16   # 15.5 -> 16, 31.5 -> 32
    fb = np.arange(0, 65536, 97, dtype=np.uint16)
    assert np.array_equal(color.float_to_rgb565(color.rgb565_to_float(fb)), fb)


def test_bayer_4x4_is_the_standard_matrix():
    assert dither.bayer_matrix(4).tolist() == [[0, 8, 2, 10], [12, 4, 14, 6], [3, 11, 1, 9], [15, 7, 13, 5]]
    assert sorted(dither.bayer_matrix(8).ravel().tolist()) == list(range(64))
    with pytest.raises(ValueError):
        dither.bayer_matrix(6)


def test_ordered_dither_keeps_the_mean_of_a_flat_colour():
    """10.25 levels of red: floor(10.25 + (M + 1/2) / 16) is 11 exactly where M >= 12: 4 pixels of 16."""
    img = np.full((8, 8, 3), 0.0)
    img[..., 0] = 10.25 / 31
    q = dither.quantize(img, "bayer4")
    red = q >> 11
    assert np.count_nonzero(red == 11) == 16 and np.count_nonzero(red == 10) == 48
    assert dither.quantize(img, "round")[0, 0] >> 11 == 10


def test_blue_noise_mask_is_a_permutation_with_little_low_frequency_power():
    m = dither.blue_noise_mask()
    assert sorted(m.ravel().tolist()) == list(range(4096))
    white = np.random.default_rng(0).permutation(4096).reshape(64, 64)

    def low(mask):
        p = np.abs(np.fft.fft2((mask < 2048) - 0.5)) ** 2
        k = np.fft.fftfreq(64)
        r = np.hypot(k[:, None], k[None, :])
        return p[(r > 0) & (r < 0.1)].sum() / p[r > 0].sum()
    assert low(m) < 0.1 * low(white)
    assert np.array_equal(dither.blue_noise_mask.__wrapped__(), m)     # deterministic


# the largest error of a 64x64 flat patch's mean, in levels: ordered dithers with n*n thresholds
# reproduce the fraction to within half of 1/n**2; error diffusion to a small fraction of a level
MEAN_ERROR = {"bayer4": 0.5 / 16, "bayer8": 0.5 / 64, "bluenoise": 0.5 / 4096, "floyd-steinberg": 0.02}


@pytest.mark.parametrize("method", sorted(MEAN_ERROR))
def test_dithers_keep_the_mean_of_flat_patches_rounding_does_not(method):
    levels = np.array([31, 63, 31])
    for f in (0.1, 0.3, 0.5, 0.7, 0.9):
        img = np.broadcast_to((np.array([10, 40, 20]) + f) / levels, (64, 64, 3))
        got = color.rgb565_to_float(dither.quantize(img, method)) * levels
        assert np.abs(got.mean(axis=(0, 1)) - (np.array([10, 40, 20]) + f)).max() <= MEAN_ERROR[method] + 1e-9
        assert np.all(np.floor(got) >= [10, 40, 20]) and np.all(got <= [11, 41, 21])   # adjacent levels only
        plain = color.rgb565_to_float(dither.quantize(img, "round")) * levels
        assert np.abs(plain.mean(axis=(0, 1)) - (np.array([10, 40, 20]) + f)).max() == pytest.approx(min(f, 1 - f))


def test_quantize_rejects_bad_input():
    with pytest.raises(ValueError):
        dither.quantize(np.zeros((4, 4)), "round")
    with pytest.raises(ValueError):
        dither.quantize(np.zeros((4, 4, 3)), "sierra")
    with pytest.raises(ValueError):
        dither.quantize(np.full((2, 2, 3), np.nan), "bayer4")
