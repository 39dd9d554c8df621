"""ImageDisplay: PNG per frame decoding back to the RGB565 frame, and the animated GIF."""
import numpy as np
import pytest
from PIL import Image

from tinygl.display import open_display
from tinygl.display.image import ImageDisplay


def test_png_frames_and_gif(tmp_path):
    frames = []
    with open_display("png:%s" % (tmp_path / "out"), width=24, height=16) as disp:
        for k in range(3):
            fb = np.zeros((16, 24), np.uint16)
            fb[k:k + 4, 2:10] = 0xF800   # pure red
            fb[10:, :] = 0x07E0 | k       # green plus a little blue
            st = disp.show(fb)
            frames.append(fb)
            assert st["path"].endswith("frame_%05d.png" % k)
            # a file, not a link: no bytes "sent", the PNG's size reported as such
            assert st["bytes_sent"] == 0 and st["file_bytes"] == (tmp_path / "out" / ("frame_%05d.png" % k)).stat().st_size
    for k, fb in enumerate(frames):
        rgb = np.asarray(Image.open(tmp_path / "out" / ("frame_%05d.png" % k)).convert("RGB"))
        assert rgb.shape == (16, 24, 3)
        assert tuple(rgb[k, 2]) == (255, 0, 0)
        assert tuple(rgb[12, 0]) == (0, 255, (k << 3) | (k >> 2))
        assert tuple(rgb[0 if k else 15, 23]) == ((0, 0, 0) if k else (0, 255, 0))
    gif = Image.open(tmp_path / "out" / "animation.gif")
    assert gif.n_frames == 3 and gif.size == (24, 16)


def test_wrong_frame_is_rejected(tmp_path):
    disp = ImageDisplay(tmp_path, 8, 8)
    with pytest.raises(ValueError, match="8x8"):
        disp.show(np.zeros((8, 9), np.uint16))
    with pytest.raises(TypeError, match="uint16"):
        disp.show(np.zeros((8, 8), np.int32))
    disp.close()
    assert not (tmp_path / "animation.gif").exists()  # nothing shown, no GIF
