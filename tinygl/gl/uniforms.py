"""The context's uniform calls: uniform{1,2,3,4}{f,i}[v], uniformMatrix{2,3,4}fv and getUniform.

Values are checked against the uniform's GLSL type as WebGL does (setter kind and size must fit;
several elements only into an array uniform, from the location's element on: vectors, matrices, sampler
units), rounded to GLfloat / truncated to GLint, and stored in the program's
uniform_values in the form shaders receive them; matrices arrive column-major, as mv.flatten gives them.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from tinygl.core import enums as E
from tinygl.gl.arguments import as_float_array, as_glboolean, as_glfloat, round_to_glfloat
from tinygl.gl.errors import ErrorState
from tinygl.gl.limits import MAX_TEXTURE_UNITS
from tinygl.gl.program import Program, UniformLocation


def _plain_number(v: Any) -> bool:
    """A float, or an int float64 holds exactly: what the uniform{n}{f,i} fast path converts without numpy."""
    return type(v) is float or (type(v) is int and -(1 << 53) <= v <= 1 << 53)


_SCALAR_OF_KIND = {"float": float, "int": int, "bool": bool, "sampler": int}  # as GLSLType.coerce stores them
_FLOAT32 = np.dtype(np.float32)  # a native float32 array's dtype is this object (others take the general path)


def _glint_value(x: float | int) -> float:
    """WebGL's ToInt32 of one number as the setters store it: truncated toward zero, NaN and infinities -> 0."""
    v = float(x)
    return float(int(v)) if v - v == 0.0 else 0.0  # v - v is NaN for NaN and +-inf


class UniformCalls(ErrorState):
    """Setting and reading the uniforms of the current program through WebGLUniformLocations."""

    _program: Program | None  # program_objects.ProgramObjects: uniform setters write the current program
    uniform_version = 0  # bumped by every uniform set (draw plans compare it; linking bumps the program's generation)

    def _uniform_target(self, location: UniformLocation | None) -> UniformLocation | None:
        """The location if it belongs to the current program's current link; records INVALID_OPERATION if not."""
        if location is None:
            return None
        if not isinstance(location, UniformLocation):
            raise TypeError(f"expected a WebGLUniformLocation or None, got {type(location).__name__}")
        if (self._program is None or location.program is not self._program
                or location.generation != self._program.generation):
            self._record(E.INVALID_OPERATION)
            return None
        return location

    def _set_uniform(self, location: UniformLocation | None, kind: str, n: int, values: Any) -> None:
        """Set a uniform from n values given to uniform{n}{f,i}[v]; the setter's kind and size must fit the type."""
        if (type(values) is np.ndarray and values.dtype is _FLOAT32 and kind == "f"
                and type(location) is UniformLocation):   # one Float32Array vector into a float uniform of the
            program, gtype = self._program, location.type   # current link: stored in one step
            if (location.program is program and location.generation == program.generation
                    and gtype.kind == "float" and gtype.setter_size == n and not gtype.length and values.shape == (n,)):
                if n == 1:
                    program.uniform_values[location.name] = float(values[0])
                else:
                    value = values.astype(np.float64)
                    value.setflags(write=False)   # as _store
                    program.uniform_values[location.name] = value
                self.uniform_version += 1
                return None
            return self._set_values(location, kind, n, values)
        if type(values) is tuple and len(values) == n and all(map(_plain_number, values)):
            return self._set_scalars(location, kind, values)
        return self._set_values(location, kind, n, values)

    def _set_values(self, location: UniformLocation | None, kind: str, n: int, values: Any) -> None:
        """_set_uniform through numpy: any array-like of values (also several elements of an array uniform)."""
        flat = as_float_array(values)
        location = self._uniform_target(location)
        if location is None:
            return None
        if flat.size == 0 or flat.size % n:
            return self._record(E.INVALID_VALUE)
        gtype = location.type
        fits = gtype.setter_size == n and gtype.kind != "mat" and (
            gtype.kind == "bool" or (gtype.kind == "float") == (kind == "f"))
        if not fits or (flat.size != n and not gtype.length):  # several elements need an array uniform
            return self._record(E.INVALID_OPERATION)
        if gtype.kind == "sampler" and not np.all((flat >= 0) & (flat < MAX_TEXTURE_UNITS)):
            return self._record(E.INVALID_VALUE)  # every element of a sampler array too
        if kind == "f":
            flat = round_to_glfloat(flat)
        else:  # GLint: truncated toward zero, NaN -> 0, as WebGL's ToInt32 conversion
            flat = np.trunc(np.nan_to_num(flat, nan=0.0, posinf=0.0, neginf=0.0))
        if gtype.kind == "bool":
            flat = flat != 0
        if gtype.length:  # elements index.. of the array; values past its end are ignored (ES 2.0 2.10.4)
            array = np.array(location.program.uniform_values[location.name])
            rows = flat.reshape(-1, n)[:gtype.length - location.index]
            array[location.index:location.index + len(rows)] = rows if n > 1 else rows[:, 0]
            return self._store(location, array)
        return self._store(location, gtype.coerce(flat))

    def _store(self, location: UniformLocation, value: Any) -> None:
        """Store a uniform's new value (an array made read-only: draws hand it to shaders as it is, and a new set
        replaces it rather than writing into it) and bump uniform_version."""
        if isinstance(value, np.ndarray):
            value.setflags(write=False)   # a third cheaper than the flags attribute
        location.program.uniform_values[location.name] = value
        self.uniform_version += 1

    def _set_scalars(self, location: UniformLocation | None, kind: str, values: tuple) -> None:
        """_set_uniform for uniform{n}{f,i}'s n plain Python numbers: the same checks and stored values, no numpy
        on the way except the vector a vecN/ivecN/bvecN uniform stores."""
        location = self._uniform_target(location)
        if location is None:
            return None
        n, gtype = len(values), location.type
        if gtype.length:  # one element of an array uniform
            return self._set_values(location, kind, n, values)
        fits = gtype.setter_size == n and gtype.kind != "mat" and (
            gtype.kind == "bool" or (gtype.kind == "float") == (kind == "f"))
        if not fits:
            return self._record(E.INVALID_OPERATION)
        if gtype.kind == "sampler" and not 0 <= values[0] < MAX_TEXTURE_UNITS:
            return self._record(E.INVALID_VALUE)
        flat = [as_glfloat(v) for v in values] if kind == "f" else [_glint_value(v) for v in values]
        if gtype.kind == "bool":
            flat = [v != 0 for v in flat]
        return self._store(location, _SCALAR_OF_KIND[gtype.kind](flat[0]) if gtype.components == 1
                           else gtype.coerce(flat))

    def _set_matrix(self, location: UniformLocation | None, n: int, transpose: bool, values: Any) -> None:
        """uniformMatrix{n}fv: column-major data (what mv.flatten gives) -> the mathematical (n, n) matrix; into a
        matrix array (``mat4[4]``) several matrices one after the other, from the location's element on."""
        if (type(values) is np.ndarray and values.dtype is _FLOAT32 and transpose is False
                and type(location) is UniformLocation):   # one float32 matrix (what mv.flatten gives): nothing to round
            program, gtype = self._program, location.type
            if (location.program is program and location.generation == program.generation and gtype.kind == "mat"
                    and gtype.setter_size == n and not gtype.length and values.shape == (n * n,)):
                value = values.reshape(n, n).T.astype(np.float64, order="C")
                value.setflags(write=False)   # as _store
                program.uniform_values[location.name] = value
                self.uniform_version += 1
                return None
        if values is None or isinstance(values, (str, bytes)):
            raise TypeError(f"uniformMatrix{n}fv expects an array of numbers, got {type(values).__name__}")
        try:
            arr = np.asarray(values, dtype=np.float64)
        except (TypeError, ValueError, OverflowError):
            raise TypeError(f"uniformMatrix{n}fv expects an array of numbers") from None
        if arr.ndim != 1:
            raise TypeError(f"uniformMatrix{n}fv expects flat column-major data (use mv.flatten(m)), "
                            f"got an array of shape {arr.shape}")
        location = self._uniform_target(location)
        if location is None:
            return None
        if as_glboolean(transpose):  # WebGL 1.0 section 5.14.10: transpose must be false
            return self._record(E.INVALID_VALUE)
        if arr.size == 0 or arr.size % (n * n):
            return self._record(E.INVALID_VALUE)
        gtype = location.type
        if gtype.kind != "mat" or gtype.setter_size != n or (arr.size != n * n and not gtype.length):
            return self._record(E.INVALID_OPERATION)
        if not (isinstance(values, np.ndarray) and values.dtype == np.float32):  # float32 needs no rounding
            arr = round_to_glfloat(arr)
        matrices = arr.reshape(-1, n, n).transpose(0, 2, 1)  # matrices[k] is matrix k (the data is column-major)
        if gtype.length:  # elements index.. of the array; matrices past its end are ignored (ES 2.0 2.10.4)
            array = np.array(location.program.uniform_values[location.name])
            rows = matrices[:gtype.length - location.index]
            array[location.index:location.index + len(rows)] = rows
            return self._store(location, array)
        return self._store(location, matrices[0].copy())

    def uniform1f(self, location: UniformLocation | None, x: float) -> None:
        """Set a float (or bool) uniform."""
        if type(x) is float and type(location) is UniformLocation:  # a float into a float of the current link
            program, gtype = self._program, location.type
            if (location.program is program and location.generation == program.generation and gtype.kind == "float"
                    and gtype.components == 1 and not gtype.length):
                program.uniform_values[location.name] = as_glfloat(x)
                self.uniform_version += 1
                return
        self._set_uniform(location, "f", 1, (x,))

    def uniform2f(self, location: UniformLocation | None, x: float, y: float) -> None:
        """Set a vec2 (or bvec2) uniform."""
        self._set_uniform(location, "f", 2, (x, y))

    def uniform3f(self, location: UniformLocation | None, x: float, y: float, z: float) -> None:
        """Set a vec3 (or bvec3) uniform."""
        self._set_uniform(location, "f", 3, (x, y, z))

    def uniform4f(self, location: UniformLocation | None, x: float, y: float, z: float, w: float) -> None:
        """Set a vec4 (or bvec4) uniform."""
        self._set_uniform(location, "f", 4, (x, y, z, w))

    def uniform1i(self, location: UniformLocation | None, x: int) -> None:
        """Set an int, bool or sampler uniform."""
        self._set_uniform(location, "i", 1, (x,))

    def uniform2i(self, location: UniformLocation | None, x: int, y: int) -> None:
        """Set an ivec2 (or bvec2) uniform."""
        self._set_uniform(location, "i", 2, (x, y))

    def uniform3i(self, location: UniformLocation | None, x: int, y: int, z: int) -> None:
        """Set an ivec3 (or bvec3) uniform."""
        self._set_uniform(location, "i", 3, (x, y, z))

    def uniform4i(self, location: UniformLocation | None, x: int, y: int, z: int, w: int) -> None:
        """Set an ivec4 (or bvec4) uniform."""
        self._set_uniform(location, "i", 4, (x, y, z, w))

    def uniform1fv(self, location: UniformLocation | None, v: Any) -> None:
        """uniform1f from an array."""
        self._set_uniform(location, "f", 1, v)

    def uniform2fv(self, location: UniformLocation | None, v: Any) -> None:
        """uniform2f from an array."""
        self._set_uniform(location, "f", 2, v)

    def uniform3fv(self, location: UniformLocation | None, v: Any) -> None:
        """uniform3f from an array."""
        self._set_uniform(location, "f", 3, v)

    def uniform4fv(self, location: UniformLocation | None, v: Any) -> None:
        """uniform4f from an array (e.g. an mv.vec4)."""
        self._set_uniform(location, "f", 4, v)

    def uniform1iv(self, location: UniformLocation | None, v: Any) -> None:
        """uniform1i from an array."""
        self._set_uniform(location, "i", 1, v)

    def uniform2iv(self, location: UniformLocation | None, v: Any) -> None:
        """uniform2i from an array."""
        self._set_uniform(location, "i", 2, v)

    def uniform3iv(self, location: UniformLocation | None, v: Any) -> None:
        """uniform3i from an array."""
        self._set_uniform(location, "i", 3, v)

    def uniform4iv(self, location: UniformLocation | None, v: Any) -> None:
        """uniform4i from an array."""
        self._set_uniform(location, "i", 4, v)

    def uniformMatrix2fv(self, location: UniformLocation | None, transpose: bool, v: Any) -> None:
        """Set a mat2 from 4 column-major values."""
        self._set_matrix(location, 2, transpose, v)

    def uniformMatrix3fv(self, location: UniformLocation | None, transpose: bool, v: Any) -> None:
        """Set a mat3 from 9 column-major values."""
        self._set_matrix(location, 3, transpose, v)

    def uniformMatrix4fv(self, location: UniformLocation | None, transpose: bool, v: Any) -> None:
        """Set a mat4 from 16 column-major values (``flatten(modelViewMatrix)``)."""
        self._set_matrix(location, 4, transpose, v)

    def getUniform(self, program: Program, location: UniformLocation) -> Any:
        """A uniform's value as WebGL returns it: numbers, float32/int32 arrays, matrices column-major."""
        if not self._linked(program):
            return None
        if not isinstance(location, UniformLocation):
            raise TypeError(f"expected a WebGLUniformLocation, got {type(location).__name__}")
        if location.program is not program or location.generation != program.generation:
            self._record(E.INVALID_OPERATION)
            return None
        value, gtype = program.uniform_values[location.name], location.type
        if gtype.length:  # one element, as WebGL's getUniform of "name[i]"
            value = value[location.index]
        if gtype.kind == "mat":
            return np.asarray(value, dtype=np.float32).T.reshape(-1)
        if gtype.components == 1:
            return value.item() if isinstance(value, np.generic) else value   # an array element: a Python number
        if gtype.kind == "bool":
            return [bool(b) for b in value]
        return np.asarray(value, dtype=np.float32 if gtype.kind == "float" else np.int32)
