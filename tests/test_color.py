"""RGB565 conversions against hand-computed values."""
import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from tinygl.color import from_image, rgb565_to_rgb888, rgb888_to_rgb565, to_image


def test_expansion_by_bit_replication():
    fb = np.array([[0xF800, 0x07E0, 0x001F, 0xFFFF, 0x0000, 0x8410]], dtype=np.uint16)
    rgb = rgb565_to_rgb888(fb)
    assert rgb[0].tolist() == [[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 255], [0, 0, 0],
                               [0x84, 0x82, 0x84]]  # 0x8410: r5=16 -> 132, g6=32 -> 130, b5=16 -> 132


def test_exact_rounding_thresholds():
    # r5 = round(r8 * 31 / 255): 4 -> 0 (0.486), 5 -> 1 (0.608); g6: 2 -> 0 (0.494), 3 -> 1 (0.741)
    rgb = np.array([[4, 2, 4], [5, 3, 5], [255, 255, 255]], dtype=np.uint8)
    assert rgb888_to_rgb565(rgb).tolist() == [0x0000, (1 << 11) | (1 << 5) | 1, 0xFFFF]


@given(st.lists(st.integers(0, 0xFFFF), min_size=1, max_size=64))
def test_image_round_trip_is_lossless(pixels):
    fb = np.array(pixels, dtype=np.uint16).reshape(1, -1)
    assert np.array_equal(from_image(to_image(fb)), fb)
    assert np.array_equal(rgb888_to_rgb565(rgb565_to_rgb888(fb)), fb)


def test_zoom_enlarges_by_nearest():
    fb = np.array([[0xF800, 0x001F]], dtype=np.uint16)
    img = to_image(fb, zoom=3)
    assert img.size == (6, 3)
    assert img.getpixel((2, 2)) == (255, 0, 0) and img.getpixel((3, 0)) == (0, 0, 255)


def test_from_image_takes_any_pillow_mode():
    from PIL import Image
    rgba = Image.new("RGBA", (2, 1), (255, 128, 0, 10))         # alpha dropped
    assert from_image(rgba).tolist() == [[(31 << 11) | (32 << 5), (31 << 11) | (32 << 5)]]  # 128*63/255 = 31.6
    grey = Image.new("L", (1, 1), 200)                           # 200 -> r5 24 (24.3), g6 49 (49.4)
    assert from_image(grey).tolist() == [[(24 << 11) | (49 << 5) | 24]]


def test_every_display_shows_a_pillow_image(tmp_path):
    from PIL import Image
    from tinygl.display import open_display
    img = Image.new("RGB", (8, 4), (0, 0, 255))
    with open_display(f"png:{tmp_path}", width=8, height=4) as display:
        display.show(img)
    assert from_image(Image.open(tmp_path / "frame_00000.png")).tolist() == [[0x001F] * 8] * 4
    import pytest
    with open_display(f"png:{tmp_path}", width=9, height=4) as display, pytest.raises(ValueError, match="9x4"):
        display.show(img)                                        # an 8x4 image on a 9x4 panel
