"""The context's WebGL extensions (getSupportedExtensions / getExtension) and getShaderPrecisionFormat.

Only extensions that work are listed, each enabled by asking for it (WebGL's rule): OES_element_index_uint
(drawElements takes UNSIGNED_INT indices), OES_vertex_array_object and ANGLE_instanced_arrays (their
objects' methods; tinygl.gl.vertex_array_objects).
"""
from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any

import numpy as np

from tinygl.core import enums as E
from tinygl.gl import buffers as B
from tinygl.gl.arguments import as_glint
from tinygl.gl.errors import ErrorState
from tinygl.gl.vertex_array_objects import ANGLEInstancedArrays, OESVertexArrayObject

UINT_INDEX = np.dtype("<u4")
SUPPORTED_EXTENSIONS = {"OES_element_index_uint": lambda gl: SimpleNamespace(name="OES_element_index_uint"),
                        "OES_vertex_array_object": OESVertexArrayObject, "ANGLE_instanced_arrays": ANGLEInstancedArrays}
PRECISIONS = (E.LOW_FLOAT, E.MEDIUM_FLOAT, E.HIGH_FLOAT, E.LOW_INT, E.MEDIUM_INT, E.HIGH_INT)


@dataclass(frozen=True)
class ShaderPrecisionFormat:
    """WebGLShaderPrecisionFormat: log2 of the representable range's ends and the bits of precision."""

    rangeMin: int
    rangeMax: int
    precision: int


# Shaders are Python over float64 numpy arrays at every precision qualifier: IEEE double's exponent range
# and 52-bit mantissa; integers are GLint (32-bit two's complement) where the API passes them.
FLOAT_FORMAT = ShaderPrecisionFormat(1023, 1023, 52)
INT_FORMAT = ShaderPrecisionFormat(31, 30, 0)


class Extensions(ErrorState):
    """getSupportedExtensions, getExtension, getShaderPrecisionFormat; the index types drawElements takes."""

    _enabled_extensions: dict[str, Any]

    def _init_extensions(self) -> None:
        """No extension enabled."""
        self._enabled_extensions = {}

    def getSupportedExtensions(self) -> list[str]:
        """The names getExtension enables."""
        return list(SUPPORTED_EXTENSIONS)

    def getExtension(self, name: str) -> Any:
        """Enable and return a supported extension's object (the same one each time), or None (case-insensitive,
        as WebGL matches names)."""
        for known in SUPPORTED_EXTENSIONS:
            if str(name).lower() == known.lower():
                if known not in self._enabled_extensions:
                    self._enabled_extensions[known] = SUPPORTED_EXTENSIONS[known](self)
                return self._enabled_extensions[known]
        return None

    def _index_dtypes(self) -> dict[int, np.dtype]:
        """drawElements' index types: UNSIGNED_BYTE and UNSIGNED_SHORT, plus UNSIGNED_INT with OES_element_index_uint."""
        if "OES_element_index_uint" in self._enabled_extensions:
            return {**B.INDEX_DTYPES, E.UNSIGNED_INT: UINT_INDEX}
        return B.INDEX_DTYPES

    def getShaderPrecisionFormat(self, shadertype: int, precisiontype: int) -> ShaderPrecisionFormat | None:
        """The range and precision a shader computes with (float64 for every float precision)."""
        shadertype, precisiontype = as_glint(shadertype), as_glint(precisiontype)
        if shadertype not in (E.VERTEX_SHADER, E.FRAGMENT_SHADER) or precisiontype not in PRECISIONS:
            self._record(E.INVALID_ENUM)
            return None
        return FLOAT_FORMAT if precisiontype in PRECISIONS[:3] else INT_FORMAT
