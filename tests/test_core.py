"""The neutral core: tinygl.pipeline loads without the WebGL context, and render targets hold what
targets.py documents (panel plane top-down, images bottom-up, absent planes empty)."""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from tinygl.core.targets import BITS_RGB565, BITS_RGBA4, ColorImage, Framebuffer, RenderTarget, kernel_args


@pytest.mark.parametrize("module", ["tinygl.pipeline.raster", "tinygl.pipeline.draw", "tinygl.pipeline.ops",
                                    "tinygl.core.targets"])
def test_pipeline_does_not_import_the_webgl_context(module):
    code = f"import sys, {module}; print(sorted(m for m in sys.modules if m.startswith('tinygl.gl')))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_default_framebuffer_planes():
    fb = Framebuffer(5, 3, stencil=True)
    assert fb.color.shape == (3, 5) and fb.color.dtype == np.uint16 and fb.flip_y
    assert (fb.depth == 0xFFFF).all() and fb.stencil.shape == (3, 5) and fb.bits == BITS_RGB565
    assert not Framebuffer(5, 3).has_stencil


def test_image_target_without_depth():
    img = ColorImage(4, 2, BITS_RGBA4)
    t = RenderTarget(4, 2, color8=img)
    assert t.color is img.data and not t.has_depth and not t.flip_y and t.bits == BITS_RGBA4
    color565, color8, depth, stencil, info = kernel_args(t)
    assert color565.size == 0 and depth.size == 0 and stencil.size == 0 and color8 is img.data
    assert info.tolist() == [4, 2, 0, 0, 1, 4, 4, 4, 4, 0, 0]
    assert (ColorImage(2, 2, (8, 8, 8, 0)).data[..., 3] == 255).all()  # no alpha bits: alpha reads 1


def test_bad_plane_shapes_are_rejected():
    with pytest.raises(ValueError):
        RenderTarget(4, 2, depth=np.zeros((3, 4), np.uint16))
    with pytest.raises(ValueError):
        RenderTarget(4, 2, color8=ColorImage(2, 2))
