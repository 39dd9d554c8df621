"""The context's WebGLShader calls: createShader, shaderSource, compileShader and the shader queries.

A shader's "source" is a @vertex_shader / @fragment_shader decorated Python function (tinygl.gl.program);
compiling checks that it is one of the right kind and reports otherwise in the info log, as GL does.
"""
from __future__ import annotations

from typing import Any

from tinygl.core import enums as E
from tinygl.gl.arguments import as_glint
from tinygl.gl.errors import ErrorState
from tinygl.gl.program import FragmentShader, VertexShader


class Shader:
    """WebGLShader: holds a decorated Python shader function as its "source"; compiling checks its kind."""

    def __init__(self, context: ShaderObjects, shader_type: int) -> None:
        self.context = context
        self.type = shader_type
        self.source: Any = None
        self.compiled = False
        self.info_log = ""
        self.deleted = False


class ShaderObjects(ErrorState):
    """createShader, shaderSource, compileShader, getShaderParameter/InfoLog/Source, isShader, deleteShader."""

    def createShader(self, shader_type: int) -> Shader | None:
        """A WebGLShader of VERTEX_SHADER or FRAGMENT_SHADER type."""
        shader_type = as_glint(shader_type)
        if shader_type not in (E.VERTEX_SHADER, E.FRAGMENT_SHADER):
            self._record(E.INVALID_ENUM)
            return None
        return Shader(self, shader_type)

    def shaderSource(self, shader: Shader, source: Any) -> None:
        """Set a shader's source: a @vertex_shader / @fragment_shader decorated function."""
        if self._owned(shader, Shader, "WebGLShader"):
            shader.source = source
            shader.compiled = False

    def compileShader(self, shader: Shader) -> None:
        """"Compile": check that the source is a decorated shader of the right kind; errors go to the info log."""
        if not self._owned(shader, Shader, "WebGLShader"):
            return
        want = VertexShader if shader.type == E.VERTEX_SHADER else FragmentShader
        shader.compiled = isinstance(shader.source, want)
        shader.info_log = "" if shader.compiled else (
            f"source must be a @{want.role}_shader(...) decorated function, got {shader.source!r}")

    def getShaderParameter(self, shader: Shader, pname: int) -> Any:
        """COMPILE_STATUS, SHADER_TYPE or DELETE_STATUS of a shader."""
        if not self._owned(shader, Shader, "WebGLShader"):
            return None
        fields = {E.COMPILE_STATUS: shader.compiled, E.SHADER_TYPE: shader.type, E.DELETE_STATUS: shader.deleted}
        if as_glint(pname) not in fields:
            self._record(E.INVALID_ENUM)
            return None
        return fields[as_glint(pname)]

    def getShaderInfoLog(self, shader: Shader) -> str | None:
        """Why compileShader failed ("" after success)."""
        return shader.info_log if self._owned(shader, Shader, "WebGLShader") else None

    def getShaderSource(self, shader: Shader) -> Any:
        """The decorated function given to shaderSource (None before)."""
        return shader.source if self._owned(shader, Shader, "WebGLShader") else None

    def deleteShader(self, shader: Shader | None) -> None:
        """Mark a shader deleted (attached programs keep their function)."""
        if shader is not None and self._owned(shader, Shader, "WebGLShader"):
            shader.deleted = True

    def isShader(self, shader: Any) -> bool:
        """True for a live shader object of this context."""
        return isinstance(shader, Shader) and shader.context is self and not shader.deleted
