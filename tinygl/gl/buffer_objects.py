"""The context's WebGLBuffer calls: create, bind, fill (bufferData / bufferSubData), query and delete buffers.

The byte stores and their decoding live in tinygl.gl.buffers; this is the binding state and the
WebGL 1.0 validation around it (section 5.14.5: a buffer keeps the first target it is bound to).
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable

import numpy as np

from tinygl.gl import buffers as B
from tinygl.core import enums as E
from tinygl.gl.arguments import as_glint
from tinygl.gl.errors import ErrorState
from tinygl.gl.limits import MAX_BUFFER_BYTES

if TYPE_CHECKING:
    from tinygl.gl.vertex_arrays import VertexAttrib


class BufferObjects(ErrorState):
    """createBuffer, bindBuffer, bufferData, bufferSubData, getBufferParameter, isBuffer, deleteBuffer."""

    _bindings: dict[int, B.Buffer | None]
    _attribs: list[VertexAttrib]  # vertex_arrays.VertexArrays: deleteBuffer detaches pointers to the buffer
    _vertices_changed: Callable[[], None]  # vertex_arrays.VertexArrays: a buffer's store changed

    def _init_buffers(self) -> None:
        """Nothing bound to ARRAY_BUFFER or ELEMENT_ARRAY_BUFFER."""
        self._bindings = {E.ARRAY_BUFFER: None, E.ELEMENT_ARRAY_BUFFER: None}

    def createBuffer(self) -> B.Buffer:
        """A new, unbound WebGLBuffer."""
        return B.Buffer(self)

    def isBuffer(self, buffer: Any) -> bool:
        """True for a live buffer of this context that has been bound at least once."""
        return (isinstance(buffer, B.Buffer) and buffer.context is self and not buffer.deleted
                and buffer.target is not None)

    def bindBuffer(self, target: int, buffer: B.Buffer | None) -> None:
        """Bind buffer (or None) to ARRAY_BUFFER / ELEMENT_ARRAY_BUFFER; a buffer keeps its first target for life."""
        target = target if type(target) is int else as_glint(target)
        if target not in B.TARGETS:
            return self._record(E.INVALID_ENUM)
        if buffer is not None:
            if not (type(buffer) is B.Buffer and buffer.context is self and not buffer.deleted) and not self._owned(
                    buffer, B.Buffer, "WebGLBuffer"):
                return None
            if buffer.target not in (None, target):
                return self._record(E.INVALID_OPERATION)
            buffer.target = target
        self._bindings[target] = buffer
        return None

    def deleteBuffer(self, buffer: B.Buffer | None) -> None:
        """Delete a buffer: it is unbound from every binding point and attribute pointer of this context."""
        if buffer is None or not self._owned(buffer, B.Buffer, "WebGLBuffer"):
            return
        buffer.deleted = True
        buffer.version += 1
        self._vertices_changed()
        for target, bound in self._bindings.items():
            if bound is buffer:
                self._bindings[target] = None
        for attrib in self._attribs:
            if attrib.buffer is buffer:
                attrib.buffer = None
                attrib.decoded = None  # the cached decode of its bytes goes with it

    def _bound(self, target: int) -> B.Buffer | None:
        """The buffer bound to target, recording INVALID_ENUM / INVALID_OPERATION when there is none."""
        target = as_glint(target)
        if target not in B.TARGETS:
            self._record(E.INVALID_ENUM)
            return None
        buffer = self._bindings[target]
        if buffer is None:
            self._record(E.INVALID_OPERATION)
        return buffer

    def bufferData(self, target: int, data: Any, usage: int) -> None:
        """Replace the bound buffer's store: with data's bytes, or with ``data`` zero bytes when it is an int."""
        if isinstance(data, (int, np.integer)) and not isinstance(data, bool):
            size = int(data)
            payload = None
        else:
            if data is None:
                return self._record(E.INVALID_VALUE)
            payload = B.as_bytes(data)
            size = len(payload)
        usage = as_glint(usage)
        if as_glint(target) not in B.TARGETS or usage not in B.USAGES:
            return self._record(E.INVALID_ENUM)
        if size < 0:
            return self._record(E.INVALID_VALUE)
        buffer = self._bound(target)
        if buffer is None:
            return None
        if size > MAX_BUFFER_BYTES:
            return self._record(E.OUT_OF_MEMORY)
        buffer.data = bytearray(size) if payload is None else bytearray(payload)
        buffer.usage = usage
        buffer.version += 1
        self._vertices_changed()
        return None

    def bufferSubData(self, target: int, offset: int, data: Any) -> None:
        """Overwrite bytes offset..offset+len(data) of the bound buffer (INVALID_VALUE past its end)."""
        offset = as_glint(offset)
        if data is None:
            return self._record(E.INVALID_VALUE)
        payload = B.as_bytes(data)
        buffer = self._bound(target)
        if buffer is None:
            return None
        if offset < 0 or offset + len(payload) > len(buffer.data):
            return self._record(E.INVALID_VALUE)
        buffer.data[offset:offset + len(payload)] = payload
        buffer.version += 1
        self._vertices_changed()
        return None

    def getBufferParameter(self, target: int, pname: int) -> int | None:
        """BUFFER_SIZE (bytes) or BUFFER_USAGE of the buffer bound to target."""
        pname = as_glint(pname)
        if as_glint(target) not in B.TARGETS or pname not in (E.BUFFER_SIZE, E.BUFFER_USAGE):
            self._record(E.INVALID_ENUM)
            return None
        buffer = self._bound(target)
        if buffer is None:
            return None
        return len(buffer.data) if pname == E.BUFFER_SIZE else buffer.usage
