"""The context's fixed-function state: enable/disable, viewport, scissor, depth, culling, polygon offset, blending.

The setters validate as WebGL 1.0 does and write a live RenderState (tinygl.core.state); draws
and clears hand the pipeline a copy of it (snapshot), so later calls never change a past draw.
"""
from __future__ import annotations

import copy
from typing import Any

from tinygl.core import enums as E
from tinygl.gl.arguments import (INT32_MAX, INT32_MIN, as_finite_glfloat, as_glboolean, as_glclampf, as_glfloat,
                                 as_glint)
from tinygl.gl.errors import ErrorState
from tinygl.gl.limits import MAX_VIEWPORT, VIEWPORT_BOUNDS
from tinygl.core.state import RenderState

DEPTH_FUNCS = (E.NEVER, E.LESS, E.EQUAL, E.LEQUAL, E.GREATER, E.NOTEQUAL, E.GEQUAL, E.ALWAYS)
BLEND_FACTORS = (E.ZERO, E.ONE, E.SRC_COLOR, E.ONE_MINUS_SRC_COLOR, E.DST_COLOR, E.ONE_MINUS_DST_COLOR,
                 E.SRC_ALPHA, E.ONE_MINUS_SRC_ALPHA, E.DST_ALPHA, E.ONE_MINUS_DST_ALPHA, E.CONSTANT_COLOR,
                 E.ONE_MINUS_CONSTANT_COLOR, E.CONSTANT_ALPHA, E.ONE_MINUS_CONSTANT_ALPHA, E.SRC_ALPHA_SATURATE)
BLEND_EQUATIONS = (E.FUNC_ADD, E.FUNC_SUBTRACT, E.FUNC_REVERSE_SUBTRACT)
# Every capability of enable/disable/isEnabled, as its RenderState field.
CAP_FIELDS = {E.BLEND: "blend", E.CULL_FACE: "cull_face", E.DEPTH_TEST: "depth_test", E.DITHER: "dither",
              E.POLYGON_OFFSET_FILL: "polygon_offset_fill", E.SCISSOR_TEST: "scissor_test",
              E.STENCIL_TEST: "stencil_test", E.SAMPLE_ALPHA_TO_COVERAGE: "sample_alpha_to_coverage",
              E.SAMPLE_COVERAGE: "sample_coverage"}


def snapshot(state: RenderState) -> RenderState:
    """A copy of the fixed-function state for one pipeline call."""
    return copy.copy(state)  # every field is immutable (ints, tuples, frozen StencilFace)


class FixedFunctionState(ErrorState):
    """The state setters of WebGL 1.0 chapter 5.14.3 and isEnabled, over a live RenderState."""

    _state: RenderState
    _hint: int

    def _init_state(self, width: int, height: int) -> None:
        """WebGL's initial state, with viewport and scissor box covering the width x height drawing buffer."""
        self._state = RenderState(viewport=(0, 0, width, height), scissor_box=(0, 0, width, height))
        self._hint = E.DONT_CARE

    def _set(self, **fields: Any) -> None:
        """Update the live state; draws and clears hand the pipeline a copy (snapshot)."""
        for name, value in fields.items():
            setattr(self._state, name, value)

    def enable(self, cap: int) -> None:
        """Turn a capability on (DEPTH_TEST, CULL_FACE, BLEND, SCISSOR_TEST, DITHER, POLYGON_OFFSET_FILL, ...)."""
        self._set_cap(cap, True)

    def disable(self, cap: int) -> None:
        """Turn a capability off."""
        self._set_cap(cap, False)

    def _set_cap(self, cap: int, on: bool) -> None:
        """enable / disable: a RenderState capability, or INVALID_ENUM."""
        cap = as_glint(cap)
        if cap in CAP_FIELDS:
            self._set(**{CAP_FIELDS[cap]: on})
        else:
            self._record(E.INVALID_ENUM)

    def isEnabled(self, cap: int) -> bool:
        """Whether a capability is on (INVALID_ENUM and False for a non-capability)."""
        cap = as_glint(cap)
        if cap in CAP_FIELDS:
            return bool(getattr(self._state, CAP_FIELDS[cap]))
        self._record(E.INVALID_ENUM)
        return False

    def _rect(self, x: int, y: int, width: int, height: int) -> tuple[int, int, int, int] | None:
        """A window rectangle argument, clamped to GLint range; a negative size is INVALID_VALUE (None)."""
        x, y, width, height = (min(max(as_glint(v), INT32_MIN), INT32_MAX) for v in (x, y, width, height))
        if width < 0 or height < 0:
            self._record(E.INVALID_VALUE)
            return None
        return x, y, width, height

    def viewport(self, x: int, y: int, width: int, height: int) -> None:
        """Map NDC to window rectangle (x, y, width, height); sizes clamp to MAX_VIEWPORT_DIMS, x/y to the bounds range."""
        rect = self._rect(x, y, width, height)
        if rect is not None:
            lo, hi = VIEWPORT_BOUNDS
            x, y, w, h = rect
            self._set(viewport=(min(max(x, lo), hi), min(max(y, lo), hi), min(w, MAX_VIEWPORT), min(h, MAX_VIEWPORT)))

    def scissor(self, x: int, y: int, width: int, height: int) -> None:
        """Set the scissor box (used while SCISSOR_TEST is enabled)."""
        rect = self._rect(x, y, width, height)
        if rect is not None:
            self._set(scissor_box=rect)


    def depthFunc(self, func: int) -> None:
        """The depth test's comparison (all eight: NEVER, LESS, EQUAL, LEQUAL, GREATER, NOTEQUAL, GEQUAL, ALWAYS)."""
        func = as_glint(func)
        if func not in DEPTH_FUNCS:
            return self._record(E.INVALID_ENUM)
        return self._set(depth_func=func)

    def depthMask(self, flag: bool) -> None:
        """Whether fragments write depth."""
        self._set(depth_mask=as_glboolean(flag))

    def depthRange(self, z_near: float, z_far: float) -> None:
        """Window depth range, each end clamped to [0, 1]; near > far is INVALID_OPERATION (WebGL 1.0 section 6.12)."""
        n, f = as_glclampf(z_near), as_glclampf(z_far)
        if as_glfloat(z_near) > as_glfloat(z_far):
            return self._record(E.INVALID_OPERATION)
        return self._set(depth_range=(n, f))

    def colorMask(self, r: bool, g: bool, b: bool, a: bool) -> None:
        """Which colour channels fragments and clear() write."""
        self._set(color_mask=(as_glboolean(r), as_glboolean(g), as_glboolean(b), as_glboolean(a)))

    def cullFace(self, mode: int) -> None:
        """Which faces CULL_FACE removes: FRONT, BACK or FRONT_AND_BACK."""
        mode = as_glint(mode)
        if mode not in (E.FRONT, E.BACK, E.FRONT_AND_BACK):
            return self._record(E.INVALID_ENUM)
        return self._set(cull_face_mode=mode)

    def frontFace(self, mode: int) -> None:
        """Which winding is front-facing: CCW (default) or CW."""
        mode = as_glint(mode)
        if mode not in (E.CW, E.CCW):
            return self._record(E.INVALID_ENUM)
        return self._set(front_face=mode)

    def lineWidth(self, width: float) -> None:
        """Stored as given (positive); lines rasterize at width 1 (ALIASED_LINE_WIDTH_RANGE is [1, 1])."""
        width = as_glfloat(width)
        if not width > 0:  # also NaN
            return self._record(E.INVALID_VALUE)
        return self._set(line_width=width)

    def polygonOffset(self, factor: float, units: float) -> None:
        """Depth offset factor * max slope + units * r for filled triangles when POLYGON_OFFSET_FILL is on (NaN -> 0)."""
        self._set(polygon_offset_factor=as_finite_glfloat(factor), polygon_offset_units=as_finite_glfloat(units))

    def blendFunc(self, sfactor: int, dfactor: int) -> None:
        """Source and destination factors for RGB and alpha."""
        self.blendFuncSeparate(sfactor, dfactor, sfactor, dfactor)

    def blendFuncSeparate(self, src_rgb: int, dst_rgb: int, src_alpha: int, dst_alpha: int) -> None:
        """Blend factors, RGB and alpha separately (ES 2.0 section 4.1.6 plus WebGL 1.0 section 6.13's constant rule)."""
        factors = tuple(as_glint(f) for f in (src_rgb, dst_rgb, src_alpha, dst_alpha))
        if any(f not in BLEND_FACTORS for f in factors) or E.SRC_ALPHA_SATURATE in factors[1::2]:
            return self._record(E.INVALID_ENUM)
        constant_color = {E.CONSTANT_COLOR, E.ONE_MINUS_CONSTANT_COLOR}
        constant_alpha = {E.CONSTANT_ALPHA, E.ONE_MINUS_CONSTANT_ALPHA}
        rgb = set(factors[:2])
        if (rgb & constant_color) and (rgb & constant_alpha):
            return self._record(E.INVALID_OPERATION)
        return self._set(blend_src_rgb=factors[0], blend_dst_rgb=factors[1],
                         blend_src_alpha=factors[2], blend_dst_alpha=factors[3])

    def blendEquation(self, mode: int) -> None:
        """Blend equation for RGB and alpha: FUNC_ADD, FUNC_SUBTRACT or FUNC_REVERSE_SUBTRACT."""
        self.blendEquationSeparate(mode, mode)

    def blendEquationSeparate(self, mode_rgb: int, mode_alpha: int) -> None:
        """Blend equations, RGB and alpha separately."""
        mode_rgb, mode_alpha = as_glint(mode_rgb), as_glint(mode_alpha)
        if mode_rgb not in BLEND_EQUATIONS or mode_alpha not in BLEND_EQUATIONS:
            return self._record(E.INVALID_ENUM)
        return self._set(blend_equation_rgb=mode_rgb, blend_equation_alpha=mode_alpha)

    def blendColor(self, r: float, g: float, b: float, a: float) -> None:
        """The constant colour of the CONSTANT_* blend factors, clamped to [0, 1]."""
        self._set(blend_color=(as_glclampf(r), as_glclampf(g), as_glclampf(b), as_glclampf(a)))


    def hint(self, target: int, mode: int) -> None:
        """GENERATE_MIPMAP_HINT (DONT_CARE, FASTEST, NICEST): remembered for getParameter, no effect."""
        target, mode = as_glint(target), as_glint(mode)
        if target != E.GENERATE_MIPMAP_HINT or mode not in (E.DONT_CARE, E.FASTEST, E.NICEST):
            return self._record(E.INVALID_ENUM)
        self._hint = mode
        return None

    def sampleCoverage(self, value: float, invert: bool) -> None:
        """Accepted state only: stored for getParameter, but with no multisample buffer (SAMPLE_BUFFERS 0) the
        coverage mask has no effect on rendering, as ES 2.0 section 4.1.3 specifies."""
        self._set(sample_coverage_value=as_glclampf(value), sample_coverage_invert=as_glboolean(invert))

