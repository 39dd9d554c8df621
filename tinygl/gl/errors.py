"""WebGL's error model for the context: the first recorded error kept for getError, and the object-argument checks.

A failing call records INVALID_ENUM / INVALID_VALUE / INVALID_OPERATION / OUT_OF_MEMORY and does
nothing; every other part of the context (the mixins that inherit ErrorState) records through here.
"""
from __future__ import annotations

from typing import Any

from tinygl.core import enums as E
from tinygl.gl.program import Program


class ErrorState:
    """The context's error flag and the checks of WebGL object arguments that record into it."""

    _error: int

    def _init_errors(self) -> None:
        """No error recorded yet."""
        self._error = E.NO_ERROR

    def _record(self, code: int) -> None:
        """Record an error; WebGL keeps the first one until getError reads it."""
        if self._error == E.NO_ERROR:
            self._error = code

    def getError(self) -> int:
        """The first error recorded since the last call (NO_ERROR if none), then clear it."""
        code, self._error = self._error, E.NO_ERROR
        return code

    def _owned(self, obj: Any, cls: type, what: str) -> bool:
        """Type-check a WebGL object argument (TypeError) and record INVALID_OPERATION if it is foreign or deleted."""
        if not isinstance(obj, cls):
            raise TypeError(f"expected a {what} or None, got {type(obj).__name__}")
        if getattr(obj, "context", None) not in (None, self) or getattr(obj, "deleted", False):
            self._record(E.INVALID_OPERATION)
            return False
        return True

    def _linked(self, program: Program) -> bool:
        """A program argument that must be this context's and linked (INVALID_OPERATION if it is not linked)."""
        if type(program) is Program and program.linked and not program.deleted and (
                program.context is self or program.context is None):
            return True  # the usual case, decided without the general checks below
        if not self._owned(program, Program, "WebGLProgram"):
            return False
        if not program.linked:
            self._record(E.INVALID_OPERATION)
            return False
        return True
