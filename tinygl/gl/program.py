"""Programs made of Python shader functions: the decorators, linking, locations and the checked shader calls.

This is the book's initShaders (Appendix A) with Python functions in place of GLSL source: a
``@vertex_shader``/``@fragment_shader`` declaration plays the part of the shader's
``attribute``/``uniform``/``varying`` lines, and :class:`Program` links two of them the way
``gl.linkProgram`` does (varyings matched by name and type, uniforms shared by name).
The pipeline calls :meth:`Program.run_vertex` / :meth:`Program.run_fragment`, which check what
the shader returns so that a wrong shape fails here, naming the shader, not deep in the rasterizer.
"""
from __future__ import annotations

import keyword
import re
from dataclasses import dataclass, replace
from typing import Any, Callable, Mapping

import numpy as np

from tinygl.core import enums as E
from tinygl.core.builtins import FragmentBuiltins
from tinygl.gl.buffers import fill_to_width
from tinygl.shaders.glsl_texture import in_quads

MAX_VERTEX_ATTRIBS = 16  # WebGL guarantees at least 8


def _frozen(value: Any) -> Any:
    """value, made read-only if an array: every value a program stores is (the uniform setters store read-only
    arrays), so a draw's uniform table is a plain copy of them."""
    if isinstance(value, np.ndarray):
        value.flags.writeable = False
    return value


class ShaderError(Exception):
    """A shader declaration, call or result broke the shader contract (the GLSL compiler's or driver's error)."""


class LinkError(ShaderError):
    """Two shaders do not link: a varying or uniform disagrees between them (gl.linkProgram's LINK_STATUS false)."""


@dataclass(frozen=True)
class GLSLType:
    """One GLSL ES 1.00 type as the shader contract sees it: its WebGL enum, kind and component count."""

    name: str
    enum: int
    kind: str  # "float", "int", "bool", "mat" or "sampler"
    components: int  # number of scalars (mat4: 16)
    setter_size: int  # the N of uniformN{f,i} (matN: the N of uniformMatrixNfv)
    length: int = 0  # an array uniform's element count (GLSL ``uniform vec4 lights[3]``: "vec4[3]"); 0: no array

    def default(self) -> Any:
        """The value of a uniform that was never set: zero, as GL initialises uniforms; an array uniform is
        (length,) for scalars and samplers (texture units), (length, components) for vectors and
        (length, N, N) for matrices."""
        if self.length:
            if self.kind == "mat":
                return np.zeros((self.length, self.setter_size, self.setter_size))
            shape = (self.length,) if self.components == 1 else (self.length, self.components)
            return np.zeros(shape, dtype={"float": np.float64, "int": np.int64, "bool": bool,
                                          "sampler": np.int64}[self.kind])
        if self.kind == "mat":
            return np.zeros((self.setter_size, self.setter_size))
        if self.components == 1:
            return {"float": 0.0, "int": 0, "bool": False, "sampler": 0}[self.kind]
        return np.zeros(self.components, dtype={"float": np.float64, "int": np.int64, "bool": bool}[self.kind])

    def coerce(self, value: Any) -> Any:
        """A uniform value in the form shaders receive (float, int, bool, (N,) array or (N,N) matrix; an array
        uniform as (length,), (length, N) or (length, N, N))."""
        if self.length:
            return np.array(value, dtype=self.default().dtype).reshape(self.default().shape)
        if self.kind == "mat":
            return np.array(value, dtype=np.float64).reshape(self.setter_size, self.setter_size)
        if self.components == 1:
            scalar = np.asarray(value).reshape(-1)[0]
            return {"float": float, "int": int, "bool": bool, "sampler": int}[self.kind](scalar)
        dtype = {"float": np.float64, "int": np.int64, "bool": bool}[self.kind]
        return np.array(value, dtype=dtype).reshape(self.components)


_TYPES = {
    t.name: t
    for t in (
        GLSLType("float", E.FLOAT, "float", 1, 1),
        GLSLType("vec2", E.FLOAT_VEC2, "float", 2, 2),
        GLSLType("vec3", E.FLOAT_VEC3, "float", 3, 3),
        GLSLType("vec4", E.FLOAT_VEC4, "float", 4, 4),
        GLSLType("int", E.INT, "int", 1, 1),
        GLSLType("ivec2", E.INT_VEC2, "int", 2, 2),
        GLSLType("ivec3", E.INT_VEC3, "int", 3, 3),
        GLSLType("ivec4", E.INT_VEC4, "int", 4, 4),
        GLSLType("bool", E.BOOL, "bool", 1, 1),
        GLSLType("bvec2", E.BOOL_VEC2, "bool", 2, 2),
        GLSLType("bvec3", E.BOOL_VEC3, "bool", 3, 3),
        GLSLType("bvec4", E.BOOL_VEC4, "bool", 4, 4),
        GLSLType("mat2", E.FLOAT_MAT2, "mat", 4, 2),
        GLSLType("mat3", E.FLOAT_MAT3, "mat", 9, 3),
        GLSLType("mat4", E.FLOAT_MAT4, "mat", 16, 4),
        GLSLType("sampler2D", E.SAMPLER_2D, "sampler", 1, 1),
        GLSLType("samplerCube", E.SAMPLER_CUBE, "sampler", 1, 1),
    )
}
# GLSL ES 1.00 section 4.3.3/4.3.5: attributes and varyings are float scalars, vectors or matrices;
# tinygl supports the scalar and vector ones (matrix attributes would take several locations).
PER_VERTEX_WIDTHS = {"float": 1, "vec2": 2, "vec3": 3, "vec4": 4}


def glsl_type(name: str) -> GLSLType:
    """The GLSLType called ``name`` (KeyError for a type the shader contract does not know), including
    arrays of any of them as uniforms declare them ("vec4[3]": GLSL ``uniform vec4 name[3]``; "mat4[4]",
    "sampler2D[2]")."""
    if name in _TYPES:
        return _TYPES[name]
    match = _ARRAY_TYPE.match(name)
    if match is None or match.group(1) not in _ARRAY_ELEMENTS or int(match.group(2)) < 1:
        raise KeyError(name)
    return replace(_TYPES[match.group(1)], name=name, length=int(match.group(2)))


_ARRAY_TYPE = re.compile(r"^(\w+)\[(\d+)\]$")
# A uniform's name: an identifier, or a struct leaf "light.position" / "lights[2].position".
_LEAF = re.compile(r"^[A-Za-z_]\w*((\[\d+\])?\.[A-Za-z_]\w*)?$")
# Array uniforms: of every uniform type (GLSL ES 1.00 4.1.9: scalars, vectors, matrices and samplers).
_ARRAY_ELEMENTS = tuple(_TYPES)


class _UniformTypes(Mapping):
    """The type names a uniform may be declared with: _TYPES plus arrays "T[n]" of _ARRAY_ELEMENTS."""

    def __getitem__(self, name: str) -> GLSLType:
        return glsl_type(name)

    def __iter__(self):
        return iter([*_TYPES, *(f"{t}[n]" for t in _ARRAY_ELEMENTS)])

    def __len__(self) -> int:
        return len(_TYPES) + len(_ARRAY_ELEMENTS)

    def __contains__(self, name: object) -> bool:
        try:
            glsl_type(str(name))
        except KeyError:
            return False
        return isinstance(name, str)


UNIFORM_TYPES = _UniformTypes()


def _check_declarations(role: str, fn_name: str, kind: str, decl: Mapping[str, str] | None,
                        allowed: Mapping[str, Any]) -> dict[str, str]:
    """Validate one declaration block (as the GLSL compiler would) and return it as an ordered dict."""
    if decl is None:
        return {}
    if not isinstance(decl, Mapping):
        raise ShaderError(f"{role} shader '{fn_name}': {kind} must be a dict name -> type, got {type(decl).__name__}")
    out: dict[str, str] = {}
    for name, type_name in decl.items():
        named = isinstance(name, str) and (name.isidentifier() or (kind == "uniforms" and _LEAF.match(name)))
        if not named or keyword.iskeyword(name.split(".")[0]):
            raise ShaderError(f"{role} shader '{fn_name}': {kind[:-1]} name {name!r} is not an identifier")
        if name.startswith("gl_"):
            raise ShaderError(f"{role} shader '{fn_name}': {kind[:-1]} name {name!r} uses the reserved prefix 'gl_'")
        if type_name not in allowed:
            raise ShaderError(f"{role} shader '{fn_name}': {kind[:-1]} {name!r} has type {type_name!r}; "
                              f"allowed: {', '.join(allowed)}")
        out[name] = type_name
    return out


def _flatten_structs(role: str, fn_name: str,
                     uniforms: Mapping[str, Any] | None) -> tuple[dict[str, tuple[dict, int]], dict[str, Any] | None]:
    """Struct uniforms as GLSL lays them out: ``{"light": {"position": "vec4", ...}}`` (a struct) or
    ``{"lights": ({"position": "vec4", ...}, 3)}`` (an array of structs) become the leaf uniforms
    "light.position" / "lights[0].position", ... (each its own location and active uniform, as in GL).
    Returns (struct name -> (fields, length; 0 for a single struct), the declarations with leaves)."""
    if not isinstance(uniforms, Mapping):
        return {}, uniforms  # type: ignore[return-value]
    structs: dict[str, tuple[dict, int]] = {}
    leaves: dict[str, Any] = {}
    for name, decl in uniforms.items():
        if isinstance(decl, tuple) and len(decl) == 2 and isinstance(decl[0], Mapping):
            fields, length = dict(decl[0]), decl[1]
            if not isinstance(length, int) or length < 1:
                raise ShaderError(f"{role} shader '{fn_name}': struct array {name!r} needs a length >= 1")
            prefixes = [f"{name}[{i}]" for i in range(length)]
        elif isinstance(decl, Mapping):
            fields, length, prefixes = dict(decl), 0, [str(name)]
        else:
            leaves[name] = decl
            continue
        if not fields or not all(isinstance(f, str) and f.isidentifier() for f in fields):
            raise ShaderError(f"{role} shader '{fn_name}': struct uniform {name!r} needs named fields")
        structs[name] = (fields, length)
        for prefix in prefixes:
            leaves.update({f"{prefix}.{field}": t for field, t in fields.items()})
    return structs, leaves


class _Shader:
    """A Python function plus its GLSL-style declarations; calling it calls the function unchanged."""

    role = ""

    def __init__(self, fn: Callable, attributes: Mapping[str, str] | None, uniforms: Mapping[str, str] | None,
                 varyings: Mapping[str, str] | None) -> None:
        if not callable(fn):
            raise TypeError(f"@{self.role}_shader(...) must decorate a function, got {type(fn).__name__}")
        self.fn = fn
        self.name = getattr(fn, "__name__", repr(fn))
        self.attributes = _check_declarations(self.role, self.name, "attributes", attributes, PER_VERTEX_WIDTHS)
        self.structs, leaves = _flatten_structs(self.role, self.name, uniforms)
        self.uniforms = _check_declarations(self.role, self.name, "uniforms", leaves, UNIFORM_TYPES)
        self.varyings = _check_declarations(self.role, self.name, "varyings", varyings, PER_VERTEX_WIDTHS)
        if len(self.attributes) > MAX_VERTEX_ATTRIBS:
            raise ShaderError(f"{self.role} shader '{self.name}' declares {len(self.attributes)} attributes; "
                              f"MAX_VERTEX_ATTRIBS is {MAX_VERTEX_ATTRIBS}")
        self.__doc__ = getattr(fn, "__doc__", None)
        self.__wrapped__ = fn

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return self.fn(*args, **kwargs)

    def __repr__(self) -> str:
        return f"<{self.role} shader '{self.name}'>"


class VertexShader(_Shader):
    """A vertex shader: ``fn(a, u) -> position (N,4)`` or ``(position, varyings dict)``."""

    role = "vertex"


class FragmentShader(_Shader):
    """A fragment shader: ``fn(v, u, b) -> colors (M,4)``, or ``(colors, discard (M,) bool)`` if declared ``discard``.

    ``discard`` plays the part of a ``discard`` statement in GLSL source, which the compiler sees
    statically: a shader that cannot discard lets the rasterizer run the exact depth test before
    shading, so hidden fragments are never shaded (see tinygl.pipeline.draw). ``derivatives`` plays the
    part of ``#extension GL_OES_standard_derivatives : enable``: the shader calls dFdx / dFdy / fwidth.
    """

    role = "fragment"

    def __init__(self, fn: Callable, attributes: Mapping[str, str] | None, uniforms: Mapping[str, str] | None,
                 varyings: Mapping[str, str] | None, discard: bool = False, derivatives: bool = False) -> None:
        super().__init__(fn, attributes, uniforms, varyings)
        for flag, value in (("discard", discard), ("derivatives", derivatives)):
            if not isinstance(value, bool):
                raise ShaderError(f"fragment shader '{self.name}': {flag} must be True or False, got {value!r}")
        self.discard = discard
        self.derivatives = derivatives

    @property
    def needs_quads(self) -> bool:
        """Whether its fragments must come as 2x2 quads: it samples a texture (implicit LOD) or takes derivatives."""
        return self.derivatives or any(glsl_type(t).kind == "sampler" for t in self.uniforms.values())


def vertex_shader(attributes: Mapping[str, str] | Callable | None = None, uniforms: Mapping[str, str] | None = None,
                  varyings: Mapping[str, str] | None = None) -> Any:
    """Declare a Python function as a vertex shader (GLSL's ``attribute``/``uniform``/``varying`` lines).

    Use as ``@vertex_shader(attributes={...}, uniforms={...}, varyings={...})``, or bare
    ``@vertex_shader`` for a shader with no declarations.
    """
    if callable(attributes) and uniforms is None and varyings is None:
        return VertexShader(attributes, None, None, None)
    return lambda fn: VertexShader(fn, attributes, uniforms, varyings)  # type: ignore[arg-type]


def fragment_shader(varyings: Mapping[str, str] | Callable | None = None,
                    uniforms: Mapping[str, str] | None = None, discard: bool = False,
                    derivatives: bool = False) -> Any:
    """Declare a Python function as a fragment shader reading ``varyings`` and ``uniforms``.

    Use as ``@fragment_shader(varyings={...}, uniforms={...})``, or bare ``@fragment_shader``.
    ``discard=True`` declares that the shader may discard (return ``(colors, discard_mask)``), as a
    ``discard`` statement in GLSL source would; without it, returning a mask is a ShaderError.
    ``derivatives=True`` declares calls of glsl.dFdx / dFdy / fwidth (GLSL's ``#extension
    GL_OES_standard_derivatives : enable``); without it they raise. A shader with a sampler uniform has
    derivatives for its texture lookups either way.
    """
    if callable(varyings) and uniforms is None:
        return FragmentShader(varyings, None, None, None, discard, derivatives)
    return lambda fn: FragmentShader(fn, None, uniforms, varyings, discard, derivatives)  # type: ignore[arg-type]


class UniformLocation:
    """WebGLUniformLocation: names one uniform of one linking of one program (an array's element ``index``)."""

    def __init__(self, program: "Program", name: str, gtype: GLSLType, generation: int, index: int = 0) -> None:
        self.program = program
        self.name = name
        self.type = gtype
        self.generation = generation
        self.index = index

    def __repr__(self) -> str:
        element = f"[{self.index}]" if self.type.length else ""
        return f"<WebGLUniformLocation {self.name!r}{element} ({self.type.name})>"


@dataclass(frozen=True)
class ActiveInfo:
    """WebGLActiveInfo: name (an array's as "name[0]"), size (array length, else 1) and type enum of an active
    attribute or uniform."""

    name: str
    size: int
    type: int


def _shape_of(value: Any) -> str:
    shape = getattr(value, "shape", None)
    return str(tuple(shape)) if shape is not None else f"a {type(value).__name__}"


def _as_rows(shader: _Shader, what: str, value: Any, n: int, width: int) -> np.ndarray:
    """``value`` as a float64 (n, width) array: (n, width) as is, (width,) / (1, width) broadcast,
    and for width 1 also (n,) or a scalar; anything else is a ShaderError naming the shader.

    Not copied when it already is float64 (a 65536-fragment colour copy costs 0.15 ms): the result may be
    the shader's own array or a read-only view of it, which the pipeline only reads."""
    try:
        arr = np.asarray(value)
    except Exception as exc:  # noqa: BLE001 - any conversion failure is the shader's fault
        raise ShaderError(f"{shader.role} shader '{shader.name}' returned {what} that is not an array: {exc}") from exc
    if arr.dtype.kind not in "biuf":
        raise ShaderError(f"{shader.role} shader '{shader.name}' returned {what} of dtype {arr.dtype}, "
                          f"expected real numbers")
    if width == 1 and arr.shape in ((), (n,), (1,)):
        arr = arr.reshape(-1, 1)
    if arr.shape in ((width,), (1, width)):
        arr = np.broadcast_to(arr.reshape(1, width), (n, width))
    if arr.shape != (n, width):
        raise ShaderError(f"{shader.role} shader '{shader.name}' returned {what} of shape {_shape_of(arr)}, "
                          f"expected (N, {width}) with N={n}")
    return arr if arr.dtype == np.float64 else arr.astype(np.float64)


def _call(shader: _Shader, *args: Any) -> Any:
    """Call a shader function; an exception inside it becomes a ShaderError naming the shader."""
    try:
        return shader.fn(*args)
    except ShaderError:
        raise
    except Exception as exc:
        raise ShaderError(f"{shader.role} shader '{shader.name}' raised {type(exc).__name__}: {exc}") from exc


class Program:
    """WebGLProgram: two attached shaders, linked into attribute locations, a uniform table and a varying layout.

    ``Program(vs, fs)`` attaches and links at once (raising LinkError); ``Program()`` is what
    ``gl.createProgram()`` returns, linked later by ``gl.linkProgram``.
    """

    def __init__(self, vertex: VertexShader | None = None, fragment: FragmentShader | None = None) -> None:
        self.vertex: VertexShader | None = vertex
        self.fragment: FragmentShader | None = fragment
        self.pending_bindings: dict[str, int] = {}
        self.attached: dict[str, Any] = {}  # "vertex"/"fragment" -> WebGLShader (gl.attachShader)
        self.context: Any = None  # the context that created it (gl.createProgram); None: usable in any
        self.linked = False
        self.deleted = False
        self.info_log = ""
        self.generation = 0
        self.attrib_locations: dict[str, int] = {}
        self.uniform_types: dict[str, GLSLType] = {}
        self.uniform_values: dict[str, Any] = {}
        # getUniformLocation's answers for this link, by the name asked for (a location never changes; linking
        # again starts a new table)
        self.uniform_locations: dict[str, UniformLocation] = {}
        self.varying_layout: list[tuple[str, int]] = []
        if vertex is not None or fragment is not None:
            error = self.link()
            if error:
                raise LinkError(error)

    def link(self) -> str:
        """Link the attached shaders; return "" on success or the info log of the failure (and stay unlinked)."""
        self.linked = False
        self.uniform_locations = {}
        error = self._link_error()
        self.info_log = error
        if error:
            return error
        vs, fs = self.vertex, self.fragment
        assert vs is not None and fs is not None
        self.attrib_locations = self._assign_locations(list(vs.attributes))
        self.uniform_types = {name: glsl_type(t) for name, t in {**vs.uniforms, **fs.uniforms}.items()}
        self.uniform_values = {name: _frozen(t.default()) for name, t in self.uniform_types.items()}
        self.varying_layout = [(name, PER_VERTEX_WIDTHS[t]) for name, t in vs.varyings.items() if name in fs.varyings]
        self.generation += 1
        self.linked = True
        return ""

    def _link_error(self) -> str:
        vs, fs = self.vertex, self.fragment
        if not isinstance(vs, VertexShader):
            return f"link failed: no @vertex_shader attached (got {vs!r})"
        if not isinstance(fs, FragmentShader):
            return f"link failed: no @fragment_shader attached (got {fs!r})"
        pair = f"vertex shader '{vs.name}' and fragment shader '{fs.name}'"
        for name, t in fs.varyings.items():
            if name not in vs.varyings:
                return (f"link failed ({pair}): fragment shader '{fs.name}' reads varying {name!r} ({t}) "
                        f"that vertex shader '{vs.name}' does not write")
            if vs.varyings[name] != t:
                return (f"link failed ({pair}): varying {name!r} is {vs.varyings[name]} in vertex shader "
                        f"'{vs.name}' but {t} in fragment shader '{fs.name}'")
        for name, t in fs.uniforms.items():
            if name in vs.uniforms and vs.uniforms[name] != t:
                return (f"link failed ({pair}): uniform {name!r} is {vs.uniforms[name]} in vertex shader "
                        f"'{vs.name}' but {t} in fragment shader '{fs.name}'")
        bound = [self.pending_bindings[n] for n in vs.attributes if n in self.pending_bindings]
        if len(bound) != len(set(bound)):  # WebGL 1.0 ("Attribute aliasing"): the link fails
            return f"link failed ({pair}): two attributes are bound to the same location by bindAttribLocation"
        if set(vs.attributes) & set(fs.uniforms):
            clash = sorted(set(vs.attributes) & set(fs.uniforms))[0]
            return f"link failed ({pair}): {clash!r} is both an attribute and a uniform"
        return ""

    def _assign_locations(self, names: list[str]) -> dict[str, int]:
        """bindAttribLocation's choices first, then the lowest free locations in declaration order."""
        locations = {n: self.pending_bindings[n] for n in names if n in self.pending_bindings}
        free = (i for i in range(MAX_VERTEX_ATTRIBS) if i not in locations.values())
        for n in names:
            if n not in locations:
                locations[n] = next(free)
        return locations

    @property
    def needs_quads(self) -> bool:
        """Whether draws must shade 2x2 quads (the fragment shader samples a texture or takes derivatives)."""
        return getattr(self.fragment, "needs_quads", False)

    @property
    def may_discard(self) -> bool:
        """Whether the fragment shader was declared ``discard=True`` (True while there is none, the safe answer)."""
        return getattr(self.fragment, "discard", True)

    # -- the two checked shader calls the pipeline makes -------------------------------------------

    def run_vertex(self, attributes: Mapping[str, np.ndarray], uniforms: Mapping[str, Any],
                   n: int | None = None) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray | None]:
        """Run the vertex shader over N vertices; return (position (N,4), varyings name->(N,k), point_size (N,) or None).

        ``attributes`` holds each declared attribute as (N, width) (narrower arrays are filled with
        the defaults (0, 0, 0, 1)); ``n`` gives N when the shader declares no attributes.
        Returned varyings are those of :attr:`varying_layout`, in its order.
        """
        vs = self._linked_shader(self.vertex)
        a = {}
        for name, t in vs.attributes.items():
            if name not in attributes:
                raise ValueError(f"run_vertex: attribute {name!r} of vertex shader '{vs.name}' was not supplied")
            a[name] = fill_to_width(np.asarray(attributes[name], dtype=np.float64), PER_VERTEX_WIDTHS[t])
        counts = {arr.shape[0] for arr in a.values()}
        if n is not None:
            counts.add(int(n))
        if len(counts) != 1:
            raise ValueError(f"run_vertex: vertex counts disagree or are unknown: {sorted(counts)}")
        count = counts.pop()
        result = _call(vs, a, self._uniforms_for(vs, uniforms))
        if isinstance(result, tuple) and len(result) == 2 and isinstance(result[1], Mapping):
            position, outputs = result
        elif isinstance(result, tuple):
            raise ShaderError(f"vertex shader '{vs.name}' returned a tuple of {len(result)} items; "
                              f"expected position or (position, varyings dict)")
        else:
            position, outputs = result, {}
        position = _as_rows(vs, "position", position, count, 4)
        unknown = sorted(set(outputs) - set(vs.varyings) - {"gl_PointSize"})
        if unknown:
            raise ShaderError(f"vertex shader '{vs.name}' returned undeclared varying(s) {unknown}; "
                              f"declared: {list(vs.varyings)}")
        missing = [name for name in vs.varyings if name not in outputs]
        if missing:
            raise ShaderError(f"vertex shader '{vs.name}' did not return declared varying(s) {missing}")
        varyings = {name: _as_rows(vs, f"varying {name!r}", outputs[name], count, width)
                    for name, width in self.varying_layout}
        point_size = None
        if "gl_PointSize" in outputs:
            point_size = _as_rows(vs, "gl_PointSize", outputs["gl_PointSize"], count, 1)[:, 0]
        return position, varyings, point_size

    def run_fragment(self, varyings: Mapping[str, np.ndarray], uniforms: Mapping[str, Any],
                     builtins: FragmentBuiltins) -> tuple[np.ndarray, np.ndarray | None]:
        """Run the fragment shader over M fragments; return (colors (M,4) float64, discard (M,) bool or None).

        A NaN in the colour of a kept fragment is a ShaderError: GL leaves its conversion undefined,
        and tinygl must stay deterministic.
        """
        fs = self._linked_shader(self.fragment)
        m = int(np.shape(builtins.FrontFacing)[0])  # not FragCoord: the pipeline builds it only if the shader reads it
        v = {}
        for name, t in fs.varyings.items():
            arr = np.asarray(varyings[name], dtype=np.float64)
            v[name] = arr.reshape(m, PER_VERTEX_WIDTHS[t])
        with in_quads(builtins.HelperInvocation is not None and fs.needs_quads):
            result = _call(fs, v, self._uniforms_for(fs, uniforms), builtins)
        discard = None
        if isinstance(result, tuple):
            if len(result) != 2:
                raise ShaderError(f"fragment shader '{fs.name}' returned a tuple of {len(result)} items; "
                                  f"expected colors or (colors, discard mask)")
            result, mask = result
            mask = np.asarray(mask)
            if mask.dtype != bool or mask.shape not in ((m,), ()):
                raise ShaderError(f"fragment shader '{fs.name}' returned a discard mask of shape {_shape_of(mask)} "
                                  f"and dtype {mask.dtype}, expected (M,) bool with M={m}")
            if not fs.discard:
                raise ShaderError(f"fragment shader '{fs.name}' returned a discard mask but was declared without "
                                  f"discard: declare it @fragment_shader(..., discard=True)")
            discard = np.array(np.broadcast_to(mask, (m,)))
        colors = _as_rows(fs, "colors", result, m, 4)
        if np.isnan(colors).any():  # flat first: the per-row reduction costs 20x more and is rarely needed
            nan_rows = np.isnan(colors).any(axis=1)
            if discard is not None:
                nan_rows &= ~discard
            if builtins.HelperInvocation is not None:  # helpers are never written: their colour is never used
                nan_rows &= ~builtins.HelperInvocation
            if nan_rows.any():
                raise ShaderError(f"fragment shader '{fs.name}' returned NaN colour components for "
                                  f"{int(nan_rows.sum())} of {m} fragments")
        return colors, discard

    def _linked_shader(self, shader: _Shader | None) -> Any:
        if not self.linked or shader is None:
            raise ShaderError(f"program is not linked: {self.info_log or 'never linked'}")
        return shader

    def _uniforms_for(self, shader: _Shader, uniforms: Mapping[str, Any]) -> dict[str, Any]:
        """The uniforms one shader declared, each in its contract form, zero where unset (as in GL)."""
        out = {}
        for name, t in shader.uniforms.items():
            gtype = glsl_type(t)
            value = uniforms.get(name)
            if gtype.kind == "sampler" and hasattr(value, "in_stage"):  # sampler.BoundTexture, as this stage sees it
                out[name] = value.in_stage(shader.role)
            elif gtype.kind == "sampler" and isinstance(value, tuple):  # a sampler array: one BoundTexture each
                out[name] = tuple(v.in_stage(shader.role) for v in value)
            else:
                out[name] = gtype.coerce(value) if name in uniforms else gtype.default()
        for name, (fields, length) in shader.structs.items():  # u["light"]["position"]; arrays stacked (n, k)
            if length:
                out[name] = {f: np.stack([out[f"{name}[{i}].{f}"] for i in range(length)]) for f in fields}
            else:
                out[name] = {f: out[f"{name}.{f}"] for f in fields}
        return out

    # -- queries --------------------------------------------------------------------------------

    def active_attributes(self) -> list[ActiveInfo]:
        """The linked program's attributes (all declared ones count as active) in location order."""
        assert self.vertex is not None
        names = sorted(self.attrib_locations, key=self.attrib_locations.__getitem__)
        return [ActiveInfo(n, 1, _TYPES[self.vertex.attributes[n]].enum) for n in names]

    def active_uniforms(self) -> list[ActiveInfo]:
        """The linked program's uniforms, vertex shader's first, in declaration order."""
        return [ActiveInfo(f"{n}[0]" if t.length else n, t.length or 1, t.enum) for n, t in self.uniform_types.items()]

    def __repr__(self) -> str:
        names = f"{getattr(self.vertex, 'name', None)}, {getattr(self.fragment, 'name', None)}"
        return f"<WebGLProgram ({names}) {'linked' if self.linked else 'unlinked'}>"


def create_program(gl: Any, vertex: VertexShader, fragment: FragmentShader) -> Program:
    """The book's initShaders(gl, vs, fs): create, "compile", attach and link; raise on failure, as its alert does.

    Raises ShaderError when an argument is not a decorated shader of the right kind and
    LinkError (a ShaderError) naming both shaders when they do not link.
    """
    program = gl.createProgram()
    for source, shader_type in ((vertex, E.VERTEX_SHADER), (fragment, E.FRAGMENT_SHADER)):
        shader = gl.createShader(shader_type)
        gl.shaderSource(shader, source)
        gl.compileShader(shader)
        if not gl.getShaderParameter(shader, E.COMPILE_STATUS):
            raise ShaderError(f"create_program: {gl.getShaderInfoLog(shader)}")
        gl.attachShader(program, shader)
    gl.linkProgram(program)
    if not gl.getProgramParameter(program, E.LINK_STATUS):
        raise LinkError(gl.getProgramInfoLog(program))
    return program
