"""OES_vertex_array_object and ANGLE_instanced_arrays, the two WebGL 1 extensions over vertex attribute state.

A vertex array object holds the attribute array pointers (with their divisors) and the
ELEMENT_ARRAY_BUFFER binding; the attributes' current values (vertexAttrib*) stay context state, as
OES_vertex_array_object specifies, so binding a VAO carries them over. Instanced draws run the pipeline
once per instance, in instance order: attributes with divisor d read element instance // d of their array
for every vertex (WebGL 1 has no gl_InstanceID).
"""
from __future__ import annotations

from typing import Any, Callable

from tinygl.core import enums as E
from tinygl.gl.arguments import as_glint
from tinygl.gl.errors import ErrorState
from tinygl.gl.program import MAX_VERTEX_ATTRIBS
from tinygl.gl.vertex_arrays import VERTEX_ATTRIB_ARRAY_DIVISOR_ANGLE, VertexAttrib

VERTEX_ARRAY_BINDING_OES = 0x85B5


class VertexArrayObject:
    """WebGLVertexArrayObjectOES: MAX_VERTEX_ATTRIBS attribute pointers and an ELEMENT_ARRAY_BUFFER binding."""

    def __init__(self, context: Any) -> None:
        self.context = context
        self.deleted = False
        self.bound_once = False
        self.attribs = [VertexAttrib() for _ in range(MAX_VERTEX_ATTRIBS)]
        self.element_buffer: Any = None

    def __repr__(self) -> str:
        return f"<WebGLVertexArrayObjectOES{' deleted' if self.deleted else ''}>"


class VertexArrayObjects(ErrorState):
    """The context side of both extensions: the bound VAO (None: the default one) and its switching."""

    _attribs: list[VertexAttrib]
    _bindings: dict[int, Any]
    _vao: VertexArrayObject | None
    _vertices_changed: Callable[[], None]  # vertex_arrays.VertexArrays

    def _init_vertex_array_objects(self) -> None:
        """The default vertex array object is bound: it is the context's own attribute list."""
        self._vao = None
        self._default_vao = VertexArrayObject(self)
        self._default_vao.attribs = self._attribs

    def _bind_vertex_array(self, vao: VertexArrayObject | None) -> None:
        """bindVertexArrayOES: save the bound VAO's element binding, switch attribute lists, keep current values."""
        if vao is not None:
            if not self._owned(vao, VertexArrayObject, "WebGLVertexArrayObjectOES"):
                return
            vao.bound_once = True
        old = self._vao or self._default_vao
        new = vao or self._default_vao
        old.element_buffer = self._bindings[E.ELEMENT_ARRAY_BUFFER]
        for before, after in zip(old.attribs, new.attribs):
            after.current = before.current
        self._attribs = new.attribs
        self._bindings[E.ELEMENT_ARRAY_BUFFER] = new.element_buffer
        self._vao = vao
        self._vertices_changed()  # vertex_arrays.VertexArrays

    def _delete_vertex_array(self, vao: VertexArrayObject | None) -> None:
        """deleteVertexArrayOES: deleting the bound one binds the default VAO."""
        if vao is None or not self._owned(vao, VertexArrayObject, "WebGLVertexArrayObjectOES"):
            return
        if self._vao is vao:
            self._bind_vertex_array(None)
        vao.deleted = True

    def _vertex_attrib_divisor(self, index: int, divisor: int) -> None:
        """vertexAttribDivisorANGLE: attribute index advances once per divisor instances (0: per vertex)."""
        index, divisor = as_glint(index), as_glint(divisor)
        if not 0 <= index < MAX_VERTEX_ATTRIBS or divisor < 0:
            return self._record(E.INVALID_VALUE)
        if self._attribs[index].divisor != divisor:
            self._attribs[index].divisor = divisor
            self._vertices_changed()  # vertex_arrays.VertexArrays
        return None


class OESVertexArrayObject:
    """The object getExtension("OES_vertex_array_object") returns."""

    VERTEX_ARRAY_BINDING_OES = VERTEX_ARRAY_BINDING_OES

    def __init__(self, gl: Any) -> None:
        self._gl = gl

    def createVertexArrayOES(self) -> VertexArrayObject:
        """A new vertex array object (every attribute disabled, no element buffer)."""
        return VertexArrayObject(self._gl)

    def bindVertexArrayOES(self, vao: VertexArrayObject | None) -> None:
        """Make vao (None: the default) the one attribute calls and draws use."""
        self._gl._bind_vertex_array(vao)

    def deleteVertexArrayOES(self, vao: VertexArrayObject | None) -> None:
        """Delete a vertex array object."""
        self._gl._delete_vertex_array(vao)

    def isVertexArrayOES(self, vao: Any) -> bool:
        """True for a live vertex array object of this context that has been bound."""
        return (isinstance(vao, VertexArrayObject) and vao.context is self._gl and not vao.deleted
                and vao.bound_once)


class ANGLEInstancedArrays:
    """The object getExtension("ANGLE_instanced_arrays") returns."""

    VERTEX_ATTRIB_ARRAY_DIVISOR_ANGLE = VERTEX_ATTRIB_ARRAY_DIVISOR_ANGLE

    def __init__(self, gl: Any) -> None:
        self._gl = gl

    def vertexAttribDivisorANGLE(self, index: int, divisor: int) -> None:
        """Attribute index advances once per ``divisor`` instances (0: once per vertex)."""
        self._gl._vertex_attrib_divisor(index, divisor)

    def drawArraysInstancedANGLE(self, mode: int, first: int, count: int, primcount: int) -> None:
        """drawArrays primcount times, instance by instance."""
        self._gl._draw_arrays(mode, first, count, as_glint(primcount))

    def drawElementsInstancedANGLE(self, mode: int, count: int, type: int, offset: int, primcount: int) -> None:
        """drawElements primcount times, instance by instance."""
        self._gl._draw_elements(mode, count, type, offset, as_glint(primcount))
