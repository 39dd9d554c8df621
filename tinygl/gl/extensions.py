"""The context's WebGL extensions (getSupportedExtensions / getExtension) and getShaderPrecisionFormat.

Only extensions that work are listed. OES_element_index_uint: once getExtension has returned it,
drawElements accepts UNSIGNED_INT indices (WebGL's rule: an extension is enabled by asking for it).
OES_standard_derivatives: glsl.dFdx / dFdy / fwidth in fragment shaders (Python shaders have no #extension
line, so they work whether or not it was asked for); its FRAGMENT_SHADER_DERIVATIVE_HINT is not offered.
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

UINT_INDEX = np.dtype("<u4")
SUPPORTED_EXTENSIONS = ("OES_element_index_uint", "OES_standard_derivatives")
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
                return self._enabled_extensions.setdefault(known, SimpleNamespace(name=known))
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
