"""The context's fixed-function state: enable/disable, viewport, scissor, depth, culling, polygon offset, blending.

The setters validate as WebGL 1.0 does (against precomputed tables) and write a live RenderState
(tinygl.core.state). A setter that changes a value bumps ``state_version`` and drops the cached
snapshot; draws and clears hand the pipeline that snapshot (a copy made once per change, never
mutated), so later calls never change a past draw and an unchanged state costs nothing to hand over.
A state that comes back to one of the few last used gets that snapshot again (a frame that sets up its
clear's state and then its draw's finds the pipeline's plans for both). Arguments already of the WebGL
type (ints, bools, floats) skip the general conversions, and arguments already in place (ints equal to the
valid field; for the float setters the very number objects of the last call, its values still in place) return
after a short check: a frame that sets its whole state again pays a few tenths of a microsecond per call.
"""
from __future__ import annotations

import math
import struct
from typing import Any

from tinygl.core import enums as E
from tinygl.gl.arguments import (INT32_MAX, INT32_MIN, as_glboolean, as_glclampf, as_glclampf_quad, as_glfloat,
                                 as_glfloat_pair, as_glint, clamp01)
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
# WebGL 1.0 section 6.13: a constant-colour and a constant-alpha factor together in the RGB pair is INVALID_OPERATION.
_CONSTANT_COLOR = frozenset((E.CONSTANT_COLOR, E.ONE_MINUS_CONSTANT_COLOR))
_CONSTANT_ALPHA = frozenset((E.CONSTANT_ALPHA, E.ONE_MINUS_CONSTANT_ALPHA))
# The fields each float setter writes (the keys of its remembered last call).
_DEPTH_RANGE, _POLYGON_OFFSET, _BLEND_COLOR = ("depth_range",), ("polygon_offset_factor", "polygon_offset_units"), \
    ("blend_color",)


def _blend_factor_error(src: int, dst: int) -> int:
    """The error blendFuncSeparate records for one (source, destination) pair, or NO_ERROR."""
    if src not in BLEND_FACTORS or dst not in BLEND_FACTORS or dst == E.SRC_ALPHA_SATURATE:
        return E.INVALID_ENUM
    return E.NO_ERROR


# Every valid (src_rgb, dst_rgb) pair -> NO_ERROR or INVALID_OPERATION (the constant rule); pairs absent are invalid enums.
_RGB_PAIRS = {(s, d): (E.INVALID_OPERATION if {s, d} & _CONSTANT_COLOR and {s, d} & _CONSTANT_ALPHA else E.NO_ERROR)
              for s in BLEND_FACTORS for d in BLEND_FACTORS if _blend_factor_error(s, d) == E.NO_ERROR}
_ALPHA_PAIRS = frozenset(_RGB_PAIRS)


_PLAIN = (int, bool)  # equal values of these types are the same value (no signed zero)
# n doubles packed: the float tuples of the state (depth range, blend colour) and a float setter's arguments
_DOUBLES = {n: struct.Struct(f"<{n}d") for n in (2, 4)}
RECENT_SNAPSHOTS = 4  # snapshots a context keeps to hand out again when its state returns to one of them
_FLOAT_BITS = struct.Struct("<12d")  # every float of a RenderState, packed: equal bytes are the same values


def _arg_bits(*args: Any) -> bytes | None:
    """The bits of a float setter's arguments as doubles, or None if one is not a number struct converts (a double
    is what every conversion of a GLfloat argument starts from, so equal bits give equal results)."""
    try:
        return _DOUBLES[len(args)].pack(*args)
    except (struct.error, OverflowError):
        return None


def _float_bits(fields: dict[str, Any]) -> bytes:
    """The bits of a RenderState's floats (two states whose fields are == may still differ in a zero's sign)."""
    (n, f), (r, g, b, a), (sx, sy) = fields["depth_range"], fields["blend_color"], fields["sample_offset"]
    return _FLOAT_BITS.pack(n, f, r, g, b, a, sx, sy, fields["polygon_offset_factor"],
                            fields["polygon_offset_units"], fields["line_width"], fields["sample_coverage_value"])


def snapshot(state: RenderState) -> RenderState:
    """A copy of the fixed-function state for one pipeline call (every field is immutable: ints, tuples, frozen
    StencilFace, so copying the field dict is a full copy; a third of copy.copy's cost)."""
    copied = object.__new__(RenderState)
    copied.__dict__.update(state.__dict__)
    return copied


def same_value(a: Any, b: Any) -> bool:
    """a == b, telling -0.0 from 0.0 (getParameter returns the sign, so a change of it is a change)."""
    if a != b:
        return False
    kind = type(a)
    if kind is float:
        return a != 0.0 or math.copysign(1.0, a) == math.copysign(1.0, b)
    if kind is tuple and 0.0 in a and type(a[0]) is float:  # depth range, blend colour with a zero: by the bits
        doubles = _DOUBLES.get(len(a)) or struct.Struct(f"<{len(a)}d")
        return doubles.pack(*a) == doubles.pack(*b)
    return True


class FixedFunctionState(ErrorState):
    """The state setters of WebGL 1.0 chapter 5.14.3 and isEnabled, over a live RenderState."""

    _state: RenderState
    _hint: int
    state_version: int  # bumped by every change of the live RenderState
    _snapshot: RenderState | None

    def _init_state(self, width: int, height: int) -> None:
        """WebGL's initial state, with viewport and scissor box covering the width x height drawing buffer."""
        self._state = RenderState(viewport=(0, 0, width, height), scissor_box=(0, 0, width, height))
        self._hint = E.DONT_CARE
        self.state_version = 0
        self._snapshot = None
        self._recent: list[tuple[RenderState, bytes]] = []  # (snapshot, _float_bits of it)
        self._float_calls: dict[tuple[str, ...], tuple[bytes, tuple]] = {}  # fields -> (argument bits, values left)
        # The last successful depthRange / polygonOffset / blendColor call whose arguments were all floats or ints:
        # (its argument objects..., the values its fields held after it). The very same objects again, with those
        # values still in place, change nothing (numbers are immutable): a check cheaper than the bits above.
        self._depth_range_call: tuple = ()
        self._polygon_offset_call: tuple = ()
        self._blend_color_call: tuple = ()

    def _same_float_call(self, bits: bytes | None, names: tuple[str, ...]) -> bool:
        """True when a float setter (depthRange, polygonOffset, blendColor) gets the argument bits of its last
        successful call and its fields ``names`` still hold the very values that call left: it would change nothing
        (a frame setting its whole state again pays a struct call, not the conversions and comparisons)."""
        last = self._float_calls.get(names)
        if last is None or last[0] != bits or bits is None:
            return False
        fields = self._state.__dict__
        values = last[1]
        return fields[names[0]] is values[0] and (len(names) == 1 or fields[names[1]] is values[1])

    def _remember_float_call(self, bits: bytes | None, names: tuple[str, ...]) -> None:
        """After a successful float setter call: its argument bits and the values its fields hold now."""
        if bits is not None:
            fields = self._state.__dict__
            self._float_calls[names] = (bits, tuple(fields[name] for name in names))

    def _identity_memo(self, args: tuple, names: tuple[str, ...]) -> tuple:
        """(args..., the values of fields ``names`` now) for a float setter's identity check, or () when an argument
        is not a float or an int (an object converting to a number may convert differently next time)."""
        for arg in args:
            if type(arg) is not float and type(arg) is not int:
                return ()
        fields = self._state.__dict__
        return (*args, *(fields[name] for name in names))

    def _set(self, name: str, value: Any) -> None:
        """Update one field of the live state; only a real change bumps the version and drops the snapshot."""
        fields = self._state.__dict__
        old = fields[name]
        if old == value and (type(value) in _PLAIN or same_value(old, value)):
            return
        fields[name] = value
        self._state_changed()

    def _state_changed(self) -> None:
        """The live state was just changed: a new version, and the next draw or clear takes a new snapshot."""
        self.state_version += 1
        self._snapshot = None

    def _render_state(self) -> RenderState:
        """The snapshot draws and clears hand the pipeline: made once per change of the state, never mutated. A
        state equal to one of the RECENT_SNAPSHOTS last used (every field, floats by their bits) gets that snapshot
        again, so what the pipeline keeps per snapshot survives a frame that switches between a few states."""
        snap = self._snapshot
        if snap is None:
            fields = self._state.__dict__
            bits = _float_bits(fields)
            recent = self._recent
            for i, (known, known_bits) in enumerate(recent):
                if known_bits == bits and known.__dict__ == fields:
                    snap = known
                    del recent[i]
                    break
            if snap is None:
                snap = snapshot(self._state)
                del recent[RECENT_SNAPSHOTS - 1:]
            recent.insert(0, (snap, bits))  # most recently used first
            self._snapshot = snap
        return snap

    def enable(self, cap: int) -> None:
        """Turn a capability on (DEPTH_TEST, CULL_FACE, BLEND, SCISSOR_TEST, DITHER, POLYGON_OFFSET_FILL, ...)."""
        name = CAP_FIELDS.get(cap) if type(cap) is int else None
        if name is None:
            return self._set_cap(cap, True)   # converted, or INVALID_ENUM
        fields = self._state.__dict__
        if fields[name] is not True:
            fields[name] = True
            self._state_changed()
        return None

    def disable(self, cap: int) -> None:
        """Turn a capability off."""
        name = CAP_FIELDS.get(cap) if type(cap) is int else None
        if name is None:
            return self._set_cap(cap, False)
        fields = self._state.__dict__
        if fields[name] is not False:
            fields[name] = False
            self._state_changed()
        return None

    def _set_cap(self, cap: int, on: bool) -> None:
        """enable / disable: a RenderState capability, or INVALID_ENUM."""
        name = CAP_FIELDS.get(cap if type(cap) is int else as_glint(cap))
        if name is None:
            return self._record(E.INVALID_ENUM)
        fields = self._state.__dict__
        if fields[name] is not on:
            fields[name] = on
            self._state_changed()
        return None

    def isEnabled(self, cap: int) -> bool:
        """Whether a capability is on (INVALID_ENUM and False for a non-capability)."""
        cap = as_glint(cap)
        if cap in CAP_FIELDS:
            return bool(getattr(self._state, CAP_FIELDS[cap]))
        self._record(E.INVALID_ENUM)
        return False

    def _rect(self, x: int, y: int, width: int, height: int) -> tuple[int, int, int, int] | None:
        """A window rectangle argument, clamped to GLint range; a negative size is INVALID_VALUE (None)."""
        rect = (x, y, width, height)
        ints = type(x) is int and type(y) is int and type(width) is int and type(height) is int
        if ints and (INT32_MIN <= x <= INT32_MAX and INT32_MIN <= y <= INT32_MAX
                     and 0 <= width <= INT32_MAX and 0 <= height <= INT32_MAX):
            return rect   # nothing to convert or clamp
        if not ints:
            rect = tuple(as_glint(0 if isinstance(v, float) and not math.isfinite(v) else v)  # WebIDL: NaN, inf -> 0
                         for v in rect)
        if not (INT32_MIN <= min(rect) and max(rect) <= INT32_MAX):
            rect = tuple(min(max(v, INT32_MIN), INT32_MAX) for v in rect)
        if rect[2] < 0 or rect[3] < 0:
            self._record(E.INVALID_VALUE)
            return None
        return rect  # type: ignore[return-value]

    def viewport(self, x: int, y: int, width: int, height: int) -> None:
        """Map NDC to window rectangle (x, y, width, height); sizes clamp to MAX_VIEWPORT_DIMS, x/y to the bounds range."""
        if (type(x) is int and type(y) is int and type(width) is int and type(height) is int
                and (x, y, width, height) == self._state.viewport):
            return   # ints equal to the valid rectangle in place: they convert and clamp to it
        rect = self._rect(x, y, width, height)
        if rect is not None:
            lo, hi = VIEWPORT_BOUNDS
            x, y, w, h = rect
            if not (lo <= x <= hi and lo <= y <= hi and w <= MAX_VIEWPORT and h <= MAX_VIEWPORT):
                rect = (min(max(x, lo), hi), min(max(y, lo), hi), min(w, MAX_VIEWPORT), min(h, MAX_VIEWPORT))
            self._set_int("viewport", rect)

    def scissor(self, x: int, y: int, width: int, height: int) -> None:
        """Set the scissor box (used while SCISSOR_TEST is enabled)."""
        if (type(x) is int and type(y) is int and type(width) is int and type(height) is int
                and (x, y, width, height) == self._state.scissor_box):
            return None   # as in viewport
        rect = self._rect(x, y, width, height)
        if rect is not None:
            self._set_int("scissor_box", rect)
        return None

    def depthFunc(self, func: int) -> None:
        """The depth test's comparison (all eight: NEVER, LESS, EQUAL, LEQUAL, GREATER, NOTEQUAL, GEQUAL, ALWAYS)."""
        if type(func) is int and func == self._state.depth_func:
            return None   # the valid value in place
        func = func if type(func) is int else as_glint(func)
        if func not in DEPTH_FUNCS:
            return self._record(E.INVALID_ENUM)
        return self._set_int("depth_func", func)

    def _set_int(self, name: str, value: int | tuple[int, ...]) -> None:
        """Set a field of an int or a tuple of ints (equal ints are the same value: a plain comparison decides)."""
        fields = self._state.__dict__
        if fields[name] != value:
            fields[name] = value
            self._state_changed()
        return None

    def depthMask(self, flag: bool) -> None:
        """Whether fragments write depth."""
        flag = flag if type(flag) is bool else as_glboolean(flag)
        fields = self._state.__dict__
        if fields["depth_mask"] is not flag:
            fields["depth_mask"] = flag
            self._state_changed()

    def depthRange(self, z_near: float, z_far: float) -> None:
        """Window depth range, each end clamped to [0, 1]; near > far is INVALID_OPERATION (WebGL 1.0 section 6.12)."""
        last = self._depth_range_call
        if last and last[0] is z_near and last[1] is z_far and self._state.depth_range is last[2]:
            return None
        bits = _arg_bits(z_near, z_far)
        if self._same_float_call(bits, _DEPTH_RANGE):
            return None
        near, far = as_glfloat_pair(z_near, z_far)
        if near > far:
            return self._record(E.INVALID_OPERATION)
        self._set("depth_range", (clamp01(near), clamp01(far)))
        self._depth_range_call = self._identity_memo((z_near, z_far), _DEPTH_RANGE)
        return self._remember_float_call(bits, _DEPTH_RANGE)

    def colorMask(self, r: bool, g: bool, b: bool, a: bool) -> None:
        """Which colour channels fragments and clear() write."""
        mask = (r, g, b, a)
        if not (type(r) is bool and type(g) is bool and type(b) is bool and type(a) is bool):
            mask = (as_glboolean(r), as_glboolean(g), as_glboolean(b), as_glboolean(a))
        fields = self._state.__dict__
        if fields["color_mask"] != mask:
            fields["color_mask"] = mask
            self._state_changed()

    def cullFace(self, mode: int) -> None:
        """Which faces CULL_FACE removes: FRONT, BACK or FRONT_AND_BACK."""
        if type(mode) is int and mode == self._state.cull_face_mode:
            return None
        mode = mode if type(mode) is int else as_glint(mode)
        if mode not in (E.FRONT, E.BACK, E.FRONT_AND_BACK):
            return self._record(E.INVALID_ENUM)
        return self._set_int("cull_face_mode", mode)

    def frontFace(self, mode: int) -> None:
        """Which winding is front-facing: CCW (default) or CW."""
        if type(mode) is int and mode == self._state.front_face:
            return None
        mode = mode if type(mode) is int else as_glint(mode)
        if mode not in (E.CW, E.CCW):
            return self._record(E.INVALID_ENUM)
        return self._set_int("front_face", mode)

    def lineWidth(self, width: float) -> None:
        """Stored as given (positive); lines rasterize at width 1 (ALIASED_LINE_WIDTH_RANGE is [1, 1])."""
        width = as_glfloat(width)
        if not width > 0:  # also NaN
            return self._record(E.INVALID_VALUE)
        return self._set("line_width", width)

    def polygonOffset(self, factor: float, units: float) -> None:
        """Depth offset factor * max slope + units * r for filled triangles when POLYGON_OFFSET_FILL is on (NaN -> 0)."""
        last = self._polygon_offset_call
        if (last and last[0] is factor and last[1] is units and self._state.polygon_offset_factor is last[2]
                and self._state.polygon_offset_units is last[3]):
            return None
        bits = _arg_bits(factor, units)
        if self._same_float_call(bits, _POLYGON_OFFSET):
            return None
        given = (factor, units)
        factor, units = as_glfloat_pair(factor, units)
        self._set("polygon_offset_factor", factor if factor == factor else 0.0)  # NaN -> 0: GL leaves it undefined
        self._set("polygon_offset_units", units if units == units else 0.0)
        self._polygon_offset_call = self._identity_memo(given, _POLYGON_OFFSET)
        return self._remember_float_call(bits, _POLYGON_OFFSET)

    def blendFunc(self, sfactor: int, dfactor: int) -> None:
        """Source and destination factors for RGB and alpha."""
        self.blendFuncSeparate(sfactor, dfactor, sfactor, dfactor)

    def blendFuncSeparate(self, src_rgb: int, dst_rgb: int, src_alpha: int, dst_alpha: int) -> None:
        """Blend factors, RGB and alpha separately (ES 2.0 section 4.1.6 plus WebGL 1.0 section 6.13's constant rule)."""
        state = self._state
        if (type(src_rgb) is int and type(dst_rgb) is int and type(src_alpha) is int and type(dst_alpha) is int
                and src_rgb == state.blend_src_rgb and dst_rgb == state.blend_dst_rgb
                and src_alpha == state.blend_src_alpha and dst_alpha == state.blend_dst_alpha):
            return None   # the valid factors in place
        rgb, alpha = (src_rgb, dst_rgb), (src_alpha, dst_alpha)
        if not (type(src_rgb) is int and type(dst_rgb) is int and type(src_alpha) is int and type(dst_alpha) is int):
            rgb = (as_glint(src_rgb), as_glint(dst_rgb))
            alpha = (as_glint(src_alpha), as_glint(dst_alpha))
        error = _RGB_PAIRS.get(rgb, E.INVALID_ENUM)
        if error == E.INVALID_ENUM or alpha not in _ALPHA_PAIRS:
            return self._record(E.INVALID_ENUM)
        if error != E.NO_ERROR:
            return self._record(error)
        if (state.blend_src_rgb, state.blend_dst_rgb, state.blend_src_alpha, state.blend_dst_alpha) != rgb + alpha:
            state.blend_src_rgb, state.blend_dst_rgb = rgb
            state.blend_src_alpha, state.blend_dst_alpha = alpha
            self._state_changed()
        return None

    def blendEquation(self, mode: int) -> None:
        """Blend equation for RGB and alpha: FUNC_ADD, FUNC_SUBTRACT or FUNC_REVERSE_SUBTRACT."""
        state = self._state
        if type(mode) is int and mode == state.blend_equation_rgb and mode == state.blend_equation_alpha:
            return
        self.blendEquationSeparate(mode, mode)

    def blendEquationSeparate(self, mode_rgb: int, mode_alpha: int) -> None:
        """Blend equations, RGB and alpha separately."""
        if not (type(mode_rgb) is int and type(mode_alpha) is int):
            mode_rgb, mode_alpha = as_glint(mode_rgb), as_glint(mode_alpha)
        if mode_rgb not in BLEND_EQUATIONS or mode_alpha not in BLEND_EQUATIONS:
            return self._record(E.INVALID_ENUM)
        fields = self._state.__dict__
        if fields["blend_equation_rgb"] != mode_rgb or fields["blend_equation_alpha"] != mode_alpha:
            fields["blend_equation_rgb"], fields["blend_equation_alpha"] = mode_rgb, mode_alpha
            self._state_changed()
        return None

    def blendColor(self, r: float, g: float, b: float, a: float) -> None:
        """The constant colour of the CONSTANT_* blend factors, clamped to [0, 1]."""
        last = self._blend_color_call
        if (last and last[0] is r and last[1] is g and last[2] is b and last[3] is a
                and self._state.blend_color is last[4]):
            return None
        bits = _arg_bits(r, g, b, a)
        if self._same_float_call(bits, _BLEND_COLOR):
            return None
        self._set("blend_color", as_glclampf_quad(r, g, b, a))
        self._blend_color_call = self._identity_memo((r, g, b, a), _BLEND_COLOR)
        return self._remember_float_call(bits, _BLEND_COLOR)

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
        value, invert = as_glclampf(value), as_glboolean(invert)
        self._set("sample_coverage_value", value)
        self._set("sample_coverage_invert", invert)
