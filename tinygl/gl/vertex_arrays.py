"""The context's generic vertex attributes: array pointers (vertexAttribPointer, enable/disable) and current values.

Draws read an enabled attribute from its buffer and a disabled one from its current value
(vertexAttrib*); tinygl.gl.draws decodes them and keeps each attribute's latest decode on it.
"""
from __future__ import annotations

import dataclasses
from typing import Any, Sequence

import numpy as np

from tinygl.gl import buffers as B
from tinygl.core import enums as E
from tinygl.gl.arguments import as_float_array, as_glboolean, as_glfloat, as_glint
from tinygl.gl.errors import ErrorState
from tinygl.gl.program import MAX_VERTEX_ATTRIBS

_type_of = type  # vertexAttribPointer's argument named ``type`` (WebGL's name) hides the builtin there
VERTEX_ATTRIB_ARRAY_DIVISOR_ANGLE = 0x88FE  # ANGLE_instanced_arrays' pname, answered once it is enabled


@dataclasses.dataclass
class VertexAttrib:
    """One generic vertex attribute: its array pointer (vertexAttribPointer) and its current value (vertexAttrib4f)."""

    enabled: bool = False
    buffer: B.Buffer | None = None
    size: int = 4
    type: int = E.FLOAT
    normalized: bool = False
    stride: int = 0
    offset: int = 0
    current: tuple[float, float, float, float] = B.ATTRIB_DEFAULT
    divisor: int = 0  # ANGLE_instanced_arrays: advance once per this many instances (0: per vertex)
    # The last draw's decoded rows, (key, read-only (N, width) float64), reused while the key matches (gl.draws).
    decoded: tuple[tuple, np.ndarray] | None = dataclasses.field(default=None, repr=False, compare=False)


class VertexArrays(ErrorState):
    """vertexAttribPointer, enable/disableVertexAttribArray, vertexAttrib{1,2,3,4}f[v], getVertexAttrib[Offset]."""

    _attribs: list[VertexAttrib]
    _bindings: dict[int, B.Buffer | None]  # buffer_objects.BufferObjects: the ARRAY_BUFFER a pointer captures

    vertex_version: int  # bumped by every change of what draws read as vertices (pointers, values, buffers, VAO, enabling)
    pointer_version: int  # the same, except enabling and disabling arrays (vertex_key adds which are enabled)

    def _init_vertex_arrays(self) -> None:
        """MAX_VERTEX_ATTRIBS attributes, all disabled, with current value (0, 0, 0, 1)."""
        self._attribs = [VertexAttrib() for _ in range(MAX_VERTEX_ATTRIBS)]
        self.vertex_version = self.pointer_version = 0
        self._vertex_key: tuple[int, tuple[int, int]] = (-1, (0, 0))  # (vertex_version, vertex_key then)

    def _vertices_changed(self) -> None:
        """An attribute pointer, current value, divisor, buffer store or the bound VAO changed: draw plans
        made before are stale."""
        self.vertex_version += 1
        self.pointer_version += 1

    def vertex_key(self) -> tuple[int, int]:
        """(pointer_version, the enabled arrays as a bit mask): what draws read as vertices. An array disabled and
        enabled again (a frame that turns its arrays off after drawing) gives the key it had, so what draws
        derived from it (tinygl.gl.draws: the checks, the attribute rows) is used again."""
        version, key = self._vertex_key
        if version != self.vertex_version:
            mask = 0
            for index, attrib in enumerate(self._attribs):
                if attrib.enabled:
                    mask |= 1 << index
            key = (self.pointer_version, mask)
            self._vertex_key = (self.vertex_version, key)
        return key

    def _attrib(self, index: int) -> VertexAttrib | None:
        """Attribute index, or INVALID_VALUE and None past MAX_VERTEX_ATTRIBS."""
        index = as_glint(index)
        if not 0 <= index < MAX_VERTEX_ATTRIBS:
            self._record(E.INVALID_VALUE)
            return None
        return self._attribs[index]

    def vertexAttribPointer(self, index: int, size: int, type: int, normalized: bool, stride: int,
                            offset: int) -> None:
        """Point attribute index at the ARRAY_BUFFER: size 1-4 components of type, stride/offset in bytes.

        WebGL 1.0 section 6.4: offset and stride must be multiples of the type's size
        (INVALID_OPERATION), stride at most 255 (INVALID_VALUE); with no ARRAY_BUFFER bound,
        a non-zero offset is INVALID_OPERATION.
        """
        if _type_of(index) is int and 0 <= index < MAX_VERTEX_ATTRIBS:
            attrib = self._attribs[index]
            buffer = self._bindings[E.ARRAY_BUFFER]
            if (buffer is not None and attrib.buffer is buffer and _type_of(size) is int and _type_of(type) is int
                    and _type_of(stride) is int and _type_of(offset) is int and size == attrib.size
                    and type == attrib.type and normalized is attrib.normalized and stride == attrib.stride
                    and offset == attrib.offset):
                return None   # the valid pointer in place, into the bound buffer
        if not (_type_of(size) is int and _type_of(type) is int and _type_of(stride) is int
                and _type_of(offset) is int):
            size, type, stride, offset = as_glint(size), as_glint(type), as_glint(stride), as_glint(offset)
        gl_type = type
        if _type_of(index) is int and 0 <= index < MAX_VERTEX_ATTRIBS:
            attrib = self._attribs[index]
        else:
            attrib = self._attrib(index)
            if attrib is None:
                return None
        if gl_type not in B.ATTRIB_DTYPES:
            return self._record(E.INVALID_ENUM)
        if not 1 <= size <= 4 or not 0 <= stride <= 255 or offset < 0:
            return self._record(E.INVALID_VALUE)
        item = B.ATTRIB_DTYPES[gl_type].itemsize
        if offset % item or stride % item:
            return self._record(E.INVALID_OPERATION)
        buffer = self._bindings[E.ARRAY_BUFFER]
        if buffer is None and offset != 0:
            return self._record(E.INVALID_OPERATION)
        pointer = (buffer, size, gl_type, normalized if _type_of(normalized) is bool else as_glboolean(normalized),
                   stride, offset)
        if pointer != (attrib.buffer, attrib.size, attrib.type, attrib.normalized, attrib.stride, attrib.offset):
            attrib.buffer, attrib.size, attrib.type, attrib.normalized, attrib.stride, attrib.offset = pointer
            self._vertices_changed()
        return None

    def enableVertexAttribArray(self, index: int) -> None:
        """Read attribute index from its array pointer in draws."""
        attrib = (self._attribs[index] if _type_of(index) is int and 0 <= index < MAX_VERTEX_ATTRIBS
                  else self._attrib(index))
        if attrib is not None and not attrib.enabled:
            attrib.enabled = True
            self._enabled_changed(as_glint(index))  # the pointer stays: vertex_key tells this state by its arrays

    def disableVertexAttribArray(self, index: int) -> None:
        """Read attribute index's current value (vertexAttrib*) in draws."""
        attrib = (self._attribs[index] if _type_of(index) is int and 0 <= index < MAX_VERTEX_ATTRIBS
                  else self._attrib(index))
        if attrib is not None and attrib.enabled:
            attrib.enabled = False
            self._enabled_changed(as_glint(index))

    def _enabled_changed(self, index: int) -> None:
        """Array index was just enabled or disabled: a new vertex_version, and vertex_key's cached key, when it was
        up to date, with that array's bit flipped (rather than all arrays scanned again at the next draw)."""
        version, (pointers, mask) = self._vertex_key
        current = version == self.vertex_version
        self.vertex_version += 1
        if current:
            self._vertex_key = (self.vertex_version, (pointers, mask ^ (1 << index)))

    def _set_current(self, index: int, values: Sequence[float]) -> None:
        """Attribute index's current value: values as GLfloats, the missing components from (0, 0, 0, 1)."""
        attrib = self._attrib(index)
        if attrib is not None:
            filled = tuple(as_glfloat(v) for v in values) + B.ATTRIB_DEFAULT[len(values):]
            attrib.current = filled  # type: ignore[assignment]
            self._vertices_changed()

    def vertexAttrib1f(self, index: int, x: float) -> None:
        """Current value (x, 0, 0, 1)."""
        self._set_current(index, (x,))

    def vertexAttrib2f(self, index: int, x: float, y: float) -> None:
        """Current value (x, y, 0, 1)."""
        self._set_current(index, (x, y))

    def vertexAttrib3f(self, index: int, x: float, y: float, z: float) -> None:
        """Current value (x, y, z, 1)."""
        self._set_current(index, (x, y, z))

    def vertexAttrib4f(self, index: int, x: float, y: float, z: float, w: float) -> None:
        """Current value (x, y, z, w)."""
        self._set_current(index, (x, y, z, w))

    def _set_current_v(self, index: int, n: int, values: Any) -> None:
        """vertexAttrib{n}fv: the first n values of an array (INVALID_VALUE if it has fewer)."""
        flat = as_float_array(values)
        if flat.size < n:
            return self._record(E.INVALID_VALUE)
        return self._set_current(index, flat[:n])

    def vertexAttrib1fv(self, index: int, values: Any) -> None:
        """vertexAttrib1f from the first value of an array."""
        self._set_current_v(index, 1, values)

    def vertexAttrib2fv(self, index: int, values: Any) -> None:
        """vertexAttrib2f from the first 2 values of an array."""
        self._set_current_v(index, 2, values)

    def vertexAttrib3fv(self, index: int, values: Any) -> None:
        """vertexAttrib3f from the first 3 values of an array."""
        self._set_current_v(index, 3, values)

    def vertexAttrib4fv(self, index: int, values: Any) -> None:
        """vertexAttrib4f from the first 4 values of an array."""
        self._set_current_v(index, 4, values)

    def getVertexAttrib(self, index: int, pname: int) -> Any:
        """One field of attribute index's state (CURRENT_VERTEX_ATTRIB as a float32 (4,) array)."""
        attrib = self._attrib(index)
        if attrib is None:
            return None
        fields = {
            E.VERTEX_ATTRIB_ARRAY_BUFFER_BINDING: lambda: attrib.buffer,
            E.VERTEX_ATTRIB_ARRAY_ENABLED: lambda: attrib.enabled,
            E.VERTEX_ATTRIB_ARRAY_SIZE: lambda: attrib.size,
            E.VERTEX_ATTRIB_ARRAY_STRIDE: lambda: attrib.stride,
            E.VERTEX_ATTRIB_ARRAY_TYPE: lambda: attrib.type,
            E.VERTEX_ATTRIB_ARRAY_NORMALIZED: lambda: attrib.normalized,
            E.CURRENT_VERTEX_ATTRIB: lambda: np.array(attrib.current, dtype=np.float32),
        }
        if "ANGLE_instanced_arrays" in getattr(self, "_enabled_extensions", {}):
            fields[VERTEX_ATTRIB_ARRAY_DIVISOR_ANGLE] = lambda: attrib.divisor
        getter = fields.get(as_glint(pname))
        if getter is None:
            self._record(E.INVALID_ENUM)
            return None
        return getter()

    def getVertexAttribOffset(self, index: int, pname: int) -> int | None:
        """The byte offset of attribute index's pointer (pname VERTEX_ATTRIB_ARRAY_POINTER)."""
        attrib = self._attrib(index)
        if attrib is None:
            return None
        if as_glint(pname) != E.VERTEX_ATTRIB_ARRAY_POINTER:
            self._record(E.INVALID_ENUM)
            return None
        return attrib.offset
