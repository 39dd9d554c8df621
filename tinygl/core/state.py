"""The render state a draw call hands to the pipeline: a snapshot of the context's fixed-function settings.

The context (tinygl.gl) owns and validates this state; the pipeline stages only read it. Every field is
explicit (no side channel); enum-valued fields hold WebGL's numeric values (tinygl.core.enums).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from tinygl.core import enums as E


@dataclass(frozen=True)
class StencilFace:
    """One face's stencil state (ES 2.0 section 4.1.4): the test func, ref and value mask, the write mask
    and the ops on stencil fail, depth fail and depth pass."""

    func: int = E.ALWAYS
    ref: int = 0
    value_mask: int = 0xFFFFFFFF
    write_mask: int = 0xFFFFFFFF
    fail: int = E.KEEP
    zfail: int = E.KEEP
    zpass: int = E.KEEP


@dataclass
class RenderState:
    """Fixed-function state for one draw call; window rectangles are (x, y, width, height), bottom-left origin."""

    viewport: tuple[int, int, int, int] = (0, 0, 0, 0)
    depth_range: tuple[float, float] = (0.0, 1.0)
    scissor_test: bool = False
    scissor_box: tuple[int, int, int, int] = (0, 0, 0, 0)
    depth_test: bool = False
    depth_func: int = E.LESS
    depth_mask: bool = True
    stencil_test: bool = False
    stencil_front: StencilFace = field(default_factory=StencilFace)
    stencil_back: StencilFace = field(default_factory=StencilFace)
    cull_face: bool = False
    cull_face_mode: int = E.BACK
    front_face: int = E.CCW
    blend: bool = False
    blend_src_rgb: int = E.ONE
    blend_dst_rgb: int = E.ZERO
    blend_src_alpha: int = E.ONE
    blend_dst_alpha: int = E.ZERO
    blend_equation_rgb: int = E.FUNC_ADD
    blend_equation_alpha: int = E.FUNC_ADD
    blend_color: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    dither: bool = True  # WebGL's default, as in OpenGL ES 2.0 (section 4.1.6)
    color_mask: tuple[bool, bool, bool, bool] = (True, True, True, True)
    polygon_offset_fill: bool = False
    polygon_offset_factor: float = 0.0
    polygon_offset_units: float = 0.0
    line_width: float = 1.0
    # Multisample state (ES 2.0 section 4.1.3): with no multisample buffer (SAMPLE_BUFFERS 0) the spec says
    # it has no effect on rendering; on an antialiased default framebuffer sample_coverage masks samples.
    sample_alpha_to_coverage: bool = False
    sample_coverage: bool = False
    sample_coverage_value: float = 1.0
    sample_coverage_invert: bool = False
    # The window-coordinate offset from the pixel centre of the sample a draw rasterizes (an antialiased default
    # framebuffer draws once per sample, tinygl.core.multisample); the geometry moves by minus this.
    sample_offset: tuple[float, float] = (0.0, 0.0)
    # Set by the draw from the program, not by the user: the fragment shader cannot discard, so the
    # rasterizer may run the exact depth test before shading (raster._early_depth).
    fragment_never_discards: bool = False


class FrozenUniforms(dict):
    """A draw's uniform table (name -> value) that cannot change once made: the context makes a new one after
    each uniform set or relink, so the pipeline may key what it derives from the table (the packed float64
    array of a compiled program) on the table itself."""

    def _frozen(self, *args: object, **kwargs: object) -> None:
        raise TypeError("a draw's uniform table is read-only (set uniforms through the context)")

    __setitem__ = __delitem__ = __ior__ = clear = pop = popitem = setdefault = update = _frozen  # type: ignore[assignment]
