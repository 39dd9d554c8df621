"""Buffer objects and vertex-array decoding: bytes in a WebGLBuffer -> (N, size) float64 attribute arrays.

Buffers hold raw little-endian bytes, as a WebGL implementation on a little-endian machine does;
``vertexAttribPointer``'s (size, type, normalized, stride, offset) is applied with one strided
numpy view per attribute (no per-vertex Python loop).

Normalized signed integers use the OpenGL ES 3.0 / WebGL 2 rule (ES 3.0 section 2.1.6.1,
also OpenGL 4.2+): ``max(c / (2**(b-1) - 1), -1)``, so 0 maps to exactly 0 and both -128 and
-127 map to -1. OpenGL ES 2.0 section 2.1.2 prints ``(2c + 1) / (2**b - 1)``; current WebGL 1
implementations (ANGLE, Mesa) use the newer rule, and tinygl follows them. Unsigned integers
use ``c / (2**b - 1)`` under both.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from tinygl.core import enums as E

# vertexAttribPointer's types (WebGL 1.0 section 6.x: no INT/UNSIGNED_INT attributes) as little-endian dtypes.
ATTRIB_DTYPES: dict[int, np.dtype] = {
    E.BYTE: np.dtype("i1"),
    E.UNSIGNED_BYTE: np.dtype("u1"),
    E.SHORT: np.dtype("<i2"),
    E.UNSIGNED_SHORT: np.dtype("<u2"),
    E.FLOAT: np.dtype("<f4"),
}
# drawElements' index types in WebGL 1 without OES_element_index_uint.
INDEX_DTYPES: dict[int, np.dtype] = {E.UNSIGNED_BYTE: np.dtype("u1"), E.UNSIGNED_SHORT: np.dtype("<u2")}
USAGES = (E.STREAM_DRAW, E.STATIC_DRAW, E.DYNAMIC_DRAW)
TARGETS = (E.ARRAY_BUFFER, E.ELEMENT_ARRAY_BUFFER)
ATTRIB_DEFAULT = (0.0, 0.0, 0.0, 1.0)  # what a vec4 attribute reads where the data has fewer components


class Buffer:
    """WebGLBuffer: a byte store, its usage hint and the one target it was first bound to (WebGL 1.0 section 5.14.5)."""

    def __init__(self, context: Any) -> None:
        self.context = context
        self.data = bytearray()
        self.usage = E.STATIC_DRAW
        self.target: int | None = None
        self.deleted = False
        self.version = 0  # bumped by every change of data: draws reuse a decode only of the same version

    def __repr__(self) -> str:
        return f"<WebGLBuffer {len(self.data)} bytes{' deleted' if self.deleted else ''}>"


def as_bytes(data: Any) -> bytes:
    """The bytes a BufferSource holds: numpy arrays of any dtype (stored little-endian), bytes,
    bytearray or memoryview (as is). Anything else is a TypeError, as WebGL's bindings raise.

    A float64 array stores 8 bytes per value, exactly like a JavaScript Float64Array: read it
    with gl.FLOAT and you get garbage, in tinygl as in a browser. ``mv.flatten`` gives float32.
    """
    if isinstance(data, np.ndarray):
        if data.dtype.kind not in "biuf" or data.dtype.fields is not None:
            raise TypeError(f"buffer data must be a numeric numpy array, got dtype {data.dtype}")
        return np.ascontiguousarray(data, dtype=data.dtype.newbyteorder("<")).tobytes()
    if isinstance(data, (bytes, bytearray)):
        return bytes(data)
    if isinstance(data, memoryview):
        return data.tobytes()
    raise TypeError(f"buffer data must be a numpy array, bytes, bytearray or memoryview (use mv.flatten(...) "
                    f"or np.asarray(..., dtype=np.float32)), got {type(data).__name__}")


def effective_stride(size: int, gl_type: int, stride: int) -> int:
    """Stride 0 means tightly packed: size components of the type."""
    return stride if stride else size * ATTRIB_DTYPES[gl_type].itemsize


def attrib_bytes_needed(size: int, gl_type: int, stride: int, offset: int, count: int) -> int:
    """Bytes a buffer must hold for vertices 0..count-1 of this pointer (0 when count is 0)."""
    if count <= 0:
        return 0
    return offset + (count - 1) * effective_stride(size, gl_type, stride) + size * ATTRIB_DTYPES[gl_type].itemsize


def decode_attribute(data: bytes | bytearray, size: int, gl_type: int, normalized: bool, stride: int,
                     offset: int, first: int, count: int) -> np.ndarray:
    """Vertices first..first+count-1 of one attribute pointer as (count, size) float64.

    The caller has checked the range (attrib_bytes_needed(first + count) <= len(data)).
    """
    dtype = ATTRIB_DTYPES[gl_type]
    step = effective_stride(size, gl_type, stride)
    if count <= 0:
        return np.zeros((0, size))
    start = offset + first * step
    raw = np.frombuffer(data, dtype=np.uint8)
    view = np.ndarray(shape=(count, size), dtype=dtype, buffer=raw, offset=start, strides=(step, dtype.itemsize))
    with np.errstate(invalid="ignore"):   # a signalling NaN in the bytes becomes a quiet one, without a warning
        values = view.astype(np.float64)
    if normalized and gl_type != E.FLOAT:
        bits = dtype.itemsize * 8
        if dtype.kind == "u":
            values /= float(2**bits - 1)
        else:
            values = np.maximum(values / float(2 ** (bits - 1) - 1), -1.0)
    return values


def fill_to_width(values: np.ndarray, width: int) -> np.ndarray:
    """(N, k) float64 -> (N, width): missing components take the defaults (0, 0, 0, 1), extra ones are dropped."""
    values = np.asarray(values, dtype=np.float64)
    if values.ndim == 1:
        values = values.reshape(-1, 1)
    k = values.shape[1]
    if k == width:
        return values
    if k > width:
        return np.ascontiguousarray(values[:, :width])
    out = np.empty((values.shape[0], width))
    out[:, :k] = values
    out[:, k:] = ATTRIB_DEFAULT[k:width]
    return out


def decode_indices(data: bytes | bytearray, dtype: np.dtype, offset: int, count: int) -> np.ndarray:
    """count indices of drawElements' index dtype from byte offset, as int64 (the caller checked the range)."""
    return np.frombuffer(data, dtype=dtype, count=count, offset=offset).astype(np.int64)
