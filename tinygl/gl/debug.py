"""A debug context: the first GL error raises, naming the call and why, as WebGL debug wrappers do.

``create_context(w, h, debug=True)`` returns a ``DebugContext``: where the default context records
INVALID_ENUM / INVALID_VALUE / INVALID_OPERATION / OUT_OF_MEMORY silently for getError (WebGL's
behaviour), this one records it and raises ``GLDebugError`` at once with the public call, its
arguments, the check that failed and, for draws, which attribute's buffer is too short. It also
refuses float64 buffer data, which WebGL accepts but no vertex attribute can read (gl.FLOAT
reads it as float32 pairs of garbage, so the draw silently shows nothing).
"""
from __future__ import annotations

import linecache
import sys
from typing import Any

import numpy as np

from tinygl.gl import buffers as B
from tinygl.gl import enums as E
from tinygl.gl.context import WebGLRenderingContext

ERROR_NAMES = {E.INVALID_ENUM: "INVALID_ENUM", E.INVALID_VALUE: "INVALID_VALUE",
               E.INVALID_OPERATION: "INVALID_OPERATION", E.OUT_OF_MEMORY: "OUT_OF_MEMORY"}
TYPE_NAMES = {getattr(E, n): n for n in ("BYTE", "UNSIGNED_BYTE", "SHORT", "UNSIGNED_SHORT", "FLOAT")}


class GLDebugError(Exception):
    """A GL error in a debug context: ``call`` (e.g. "drawArrays(4, 0, 6)"), ``code`` and ``reason``."""

    def __init__(self, call: str, code: int | None, reason: str) -> None:
        self.call, self.code, self.reason = call, code, reason
        what = ERROR_NAMES.get(code, "error") if code is not None else "refused"
        super().__init__(f"{call}: {what}: {reason}")


def _public_frame(ctx: WebGLRenderingContext) -> tuple[str, Any] | None:
    """The outermost frame of a public context method running on ``ctx``: (name, frame)."""
    found = None
    frame = sys._getframe(2)
    while frame is not None:
        name = frame.f_code.co_name
        if frame.f_locals.get("self") is ctx and not name.startswith("_") and hasattr(WebGLRenderingContext, name):
            found = (name, frame)
        frame = frame.f_back
    return found


def _call_text(name: str, frame: Any) -> str:
    code = frame.f_code
    args = [repr(frame.f_locals.get(v)) for v in code.co_varnames[1:code.co_argcount]]
    return f"{name}({', '.join(args)})"


def _failed_check(frame: Any) -> str:
    """The source of the check whose failure recorded the error: the ``if`` at or just above the _record line."""
    for lineno in range(frame.f_lineno, max(0, frame.f_lineno - 4), -1):
        line = linecache.getline(frame.f_code.co_filename, lineno).strip()
        if line.startswith(("if ", "elif ")):
            return line.split(" ", 1)[1].split(":")[0].strip()
    return linecache.getline(frame.f_code.co_filename, frame.f_lineno).strip()


def vertices_held(attrib: Any) -> int:
    """How many whole vertices an attribute pointer's buffer holds from its offset."""
    item = B.ATTRIB_DTYPES[attrib.type].itemsize
    stride = B.effective_stride(attrib.size, attrib.type, attrib.stride)
    room = len(attrib.buffer.data) - attrib.offset - attrib.size * item
    return 0 if room < 0 else room // stride + 1


def _draw_reason(ctx: WebGLRenderingContext) -> str | None:
    """Which enabled attribute stops the draw: no buffer, or fewer vertices than the draw reads."""
    program = ctx._program
    if program is None or not program.linked:
        return "no linked program is in use (useProgram)"
    names = {loc: name for name, loc in program.attrib_locations.items()}
    for index, attrib in enumerate(ctx._attribs):
        if not attrib.enabled:
            continue
        label = f"attribute {names.get(index, '(unused)')!r} (location {index})"
        if attrib.buffer is None:
            return f"{label} is enabled but has no buffer (vertexAttribPointer with nothing bound)"
        if index in names:
            return (f"{label} buffer holds {vertices_held(attrib)} vertices ({len(attrib.buffer.data)} bytes of "
                    f"{attrib.size} x {TYPE_NAMES.get(attrib.type, attrib.type)}, offset {attrib.offset}, "
                    f"stride {attrib.stride}); the draw reads more")
    return None


class DebugContext(WebGLRenderingContext):
    """A WebGL context whose first recorded error raises GLDebugError (see the module docstring)."""

    def _record(self, code: int) -> None:
        super()._record(code)
        recorder = sys._getframe(1)
        public = _public_frame(self)
        call = _call_text(*public) if public else recorder.f_code.co_name
        reason = None
        if public and public[0] in ("drawArrays", "drawElements") and recorder.f_code.co_name == "_attribs_cover":
            reason = _draw_reason(self)
        raise GLDebugError(call, code, reason or f"failed check `{_failed_check(recorder)}` in "
                           f"{recorder.f_code.co_name}")

    def bufferData(self, target: int, data: Any, usage: int) -> None:
        if isinstance(data, np.ndarray) and data.dtype == np.float64:
            raise GLDebugError(f"bufferData({target!r}, <float64 array {data.shape}>, {usage!r})", None,
                               "float64 data: no vertex attribute reads doubles and gl.FLOAT would read its "
                               "bytes as float32 garbage; use mv.flatten(...) or np.float32")
        super().bufferData(target, data, usage)
