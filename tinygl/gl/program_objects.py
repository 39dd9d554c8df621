"""The context's WebGLProgram calls (initShaders' steps; tinygl.create_program does all of them).

Attach, link, use and query programs; linking itself, locations and the shader calls live in
tinygl.gl.program.
"""
from __future__ import annotations

import re

from typing import Any

from tinygl.core import enums as E
from tinygl.gl.arguments import as_glint
from tinygl.gl.errors import ErrorState
from tinygl.gl.program import MAX_VERTEX_ATTRIBS, ActiveInfo, Program, UniformLocation
from tinygl.gl.shader_objects import Shader


_ELEMENT = re.compile(r"^(\w+)\[(\d+)\]$")

class ProgramObjects(ErrorState):
    """createProgram, attach/detachShader, linkProgram, useProgram, locations, getProgramParameter and kin."""

    _program: Program | None

    def _init_programs(self) -> None:
        """No current program: drawing is INVALID_OPERATION until useProgram."""
        self._program = None

    def createProgram(self) -> Program:
        """An empty WebGLProgram to attach shaders to."""
        program = Program()
        program.context = self
        return program

    def attachShader(self, program: Program, shader: Shader) -> None:
        """Attach a shader; a second shader of the same type is INVALID_OPERATION."""
        if not (self._owned(program, Program, "WebGLProgram") and self._owned(shader, Shader, "WebGLShader")):
            return
        slot = "vertex" if shader.type == E.VERTEX_SHADER else "fragment"
        attached = program.attached
        if slot in attached:
            return self._record(E.INVALID_OPERATION)
        attached[slot] = shader
        return None

    def detachShader(self, program: Program, shader: Shader) -> None:
        """Detach a shader attached to program (INVALID_OPERATION if it is not)."""
        if not (self._owned(program, Program, "WebGLProgram") and self._owned(shader, Shader, "WebGLShader")):
            return
        attached = program.attached
        slot = next((k for k, v in attached.items() if v is shader), None)
        if slot is None:
            return self._record(E.INVALID_OPERATION)
        del attached[slot]
        return None

    def getAttachedShaders(self, program: Program) -> list[Shader] | None:
        """The shaders attached to program (vertex first)."""
        if not self._owned(program, Program, "WebGLProgram"):
            return None
        attached = program.attached
        return [attached[k] for k in ("vertex", "fragment") if k in attached]

    def linkProgram(self, program: Program) -> None:
        """Link the attached compiled shaders; failures set LINK_STATUS false and the info log, as in GL."""
        if not self._owned(program, Program, "WebGLProgram"):
            return
        if program.attached:  # else a Program(vs, fs) made directly: relink the shaders it was made with
            shaders = {slot: s.source if s.compiled else None for slot, s in program.attached.items()}
            program.vertex, program.fragment = shaders.get("vertex"), shaders.get("fragment")
        program.link()

    def bindAttribLocation(self, program: Program, index: int, name: str) -> None:
        """Ask for attribute name at location index at the next link."""
        index = as_glint(index)
        if not self._owned(program, Program, "WebGLProgram"):
            return None
        if not 0 <= index < MAX_VERTEX_ATTRIBS:
            return self._record(E.INVALID_VALUE)
        if str(name).startswith("gl_"):
            return self._record(E.INVALID_OPERATION)
        program.pending_bindings[str(name)] = index
        return None

    def getProgramParameter(self, program: Program, pname: int) -> Any:
        """LINK_STATUS, DELETE_STATUS, VALIDATE_STATUS, ATTACHED_SHADERS, ACTIVE_ATTRIBUTES or ACTIVE_UNIFORMS."""
        if not self._owned(program, Program, "WebGLProgram"):
            return None
        linked = program.linked
        fields = {
            E.LINK_STATUS: lambda: linked,
            E.DELETE_STATUS: lambda: program.deleted,
            E.VALIDATE_STATUS: lambda: linked,
            E.ATTACHED_SHADERS: lambda: len(program.attached),
            E.ACTIVE_ATTRIBUTES: lambda: len(program.attrib_locations) if linked else 0,
            E.ACTIVE_UNIFORMS: lambda: len(program.uniform_types) if linked else 0,
        }
        getter = fields.get(as_glint(pname))
        if getter is None:
            self._record(E.INVALID_ENUM)
            return None
        return getter()

    def getProgramInfoLog(self, program: Program) -> str | None:
        """Why the last link failed ("" after success)."""
        return program.info_log if self._owned(program, Program, "WebGLProgram") else None

    def validateProgram(self, program: Program) -> None:
        """Nothing to validate beyond linking (VALIDATE_STATUS mirrors LINK_STATUS)."""
        self._owned(program, Program, "WebGLProgram")

    def isProgram(self, program: Any) -> bool:
        """True for a live program object of this context."""
        return isinstance(program, Program) and getattr(program, "context", self) is self and not program.deleted

    def deleteProgram(self, program: Program | None) -> None:
        """Mark a program deleted; if it is current it stays usable until another useProgram."""
        if program is not None and self._owned(program, Program, "WebGLProgram"):
            program.deleted = True

    def useProgram(self, program: Program | None) -> None:
        """Make a linked program current (None: no program; drawing is then INVALID_OPERATION)."""
        if program is not None and not self._linked(program):
            return
        self._program = program

    def getAttribLocation(self, program: Program, name: str) -> int:
        """The location of attribute name in a linked program, -1 if it has none."""
        if not self._linked(program):
            return -1
        return program.attrib_locations.get(name if type(name) is str else str(name), -1)

    def getUniformLocation(self, program: Program, name: str) -> UniformLocation | None:
        """A WebGLUniformLocation for uniform name of a linked program, None if it has none; for an array
        uniform, "name" and "name[0]" name its first element, "name[i]" element i."""
        if not self._linked(program):
            return None
        name = name if type(name) is str else str(name)
        known = program.uniform_locations.get(name)
        if known is not None:
            return known   # asked before in this link: the same location
        base, index = name, 0
        match = _ELEMENT.match(name) if "[" in name else None
        if match is not None:  # "lights[2]": element 2 of an array uniform (WebGL 1.0 5.14.10)
            base, index = match.group(1), int(match.group(2))
        gtype = program.uniform_types.get(base)
        if gtype is None or (match is not None and not index < gtype.length):
            return None
        location = program.uniform_locations[name] = UniformLocation(program, base, gtype, program.generation, index)
        return location

    def getActiveAttrib(self, program: Program, index: int) -> ActiveInfo | None:
        """WebGLActiveInfo of active attribute index (INVALID_VALUE past the end)."""
        return self._active(program, index, "active_attributes")

    def getActiveUniform(self, program: Program, index: int) -> ActiveInfo | None:
        """WebGLActiveInfo of active uniform index (INVALID_VALUE past the end)."""
        return self._active(program, index, "active_uniforms")

    def _active(self, program: Program, index: int, which: str) -> ActiveInfo | None:
        """Entry index of a linked program's active_attributes() or active_uniforms() list."""
        if not self._linked(program):
            return None
        infos = getattr(program, which)()
        index = as_glint(index)
        if not 0 <= index < len(infos):
            self._record(E.INVALID_VALUE)
            return None
        return infos[index]
