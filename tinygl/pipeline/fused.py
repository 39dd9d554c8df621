"""The fused path: one compiled module per program of compiled shaders, and the draw steps that call it.

For a program whose shaders are compiled (tinygl.shaders.compiled), ``kernel_module`` writes one Python file:
a header generated from the program's declarations (how to unpack its uniforms from one float64 array,
its attributes from one table row, its varyings from the vertex table) above the source of
fused_template.py, and imports it. numba caches that file's machine code on disk (``cache=True``), so a
program compiles once per machine; the file's name is a hash of everything its code depends on (the
shaders' source, tinygl's kernels, numba's version), so a changed shader gets a new file and compiles again.

Uniforms arrive packed in one float64 array (``uniform_layout`` gives each one's offset; a matrix is its
mathematical (i, j) matrix row-major); varyings are the (N, K) float64 vertex table of the batch path.
A program with sampler uniforms gets, in place of that array, the tuple (floats, textures, fragment ctx, rec,
vertex ctx): textures holds each sampler's (texels, levels, params) in declaration order, and the ctx / rec
arrays are tinygl.pipeline.quad_lod's, through which a compiled fragment shader's lookups find their level of
detail; such a program's triangles take the fragment loop of fused_quad_template.py (``shade_quads``, which runs
each 2x2 quad's recording runs before its fragments) in place of fused_template.py's ``shade_run``.
"""
from __future__ import annotations

import contextlib
import hashlib
import importlib.util
import inspect
import os
import sys
import tempfile
from functools import partial
from pathlib import Path
from typing import Any, NamedTuple

import numba
import numpy as np

from tinygl.core import enums as E
from tinygl.core.targets import INFO_WIDTH
from tinygl.pipeline import band_threads, fused_draw, fused_raster, fused_types
from tinygl.pipeline import quad_lod as Q
from tinygl.pipeline.band_threads import BandPool, split_bands
from tinygl.pipeline.fused_calls import jit_address
from tinygl.pipeline.fixed import INCLUDE_LOWER_HORIZONTAL_EDGES
from tinygl.pipeline.raster import _clip_rect
from tinygl.shaders import libm

# Bump when the generated header's form changes.
_HEADER_VERSION = 8
_MODULES: dict[tuple, Any] = {}
_SHARED_ADDRESSES: dict[int, Any] = {}   # id of a kernel compiled once for every program -> its address
_TEMPLATE = Path(__file__).resolve().parent / "fused_template.py"
_QUAD_TEMPLATE = Path(__file__).resolve().parent / "fused_quad_template.py"   # a textured program's fragment loop
_VERTEX_TEMPLATE = Path(__file__).resolve().parent / "vertex_template.py"   # the compiled vertex stage
# The code a generated module compiles in (numba's cache does not notice when these change; the file name does).
_DEPENDENCIES = ("pipeline/raster.py", "pipeline/ops.py", "pipeline/fixed.py", "pipeline/clip.py", "core/targets.py",
                 "pipeline/fused_draw.py",
                 "shaders/scalar.py", "shaders/libm.py", "pipeline/fused_types.py", "shaders/scalar_texture.py",
                 "pipeline/sampler.py", "pipeline/quad_lod.py", "pipeline/fused_calls.py", "pipeline/fused_raster.py")
# np.errstate(over="ignore", invalid="ignore") where numba's kernels run as Python (NUMBA_DISABLE_JIT=1), else a
# context that costs nothing: compiled kernels raise no floating-point warnings.
quiet_under_python = ((lambda: np.errstate(over="ignore", invalid="ignore")) if numba.config.DISABLE_JIT
                      else contextlib.nullcontext)
# Components of the per-vertex types (attributes and varyings).
_WIDTHS = {"float": 1, "vec2": 2, "vec3": 3, "vec4": 4}


def is_compiled(shader: Any) -> bool:
    """True for a shader of the compiled form (it carries its per-vertex / per-fragment ``kernel``)."""
    return getattr(shader, "kernel", None) is not None


def uniform_layout(uniform_types: dict[str, Any]) -> dict[str, tuple[int, Any]]:
    """name -> (offset, GLSLType) in the packed float64 uniform array, in declaration order."""
    layout, offset = {}, 0
    for name, gtype in uniform_types.items():
        layout[name] = (offset, gtype)
        offset += gtype.components
    return layout


def pack_uniforms(layout: dict[str, tuple[int, Any]], uniforms: dict[str, Any]) -> np.ndarray | tuple:
    """The uniform values (defaults where unset, as GL's zero) packed as ``layout`` says; with sampler uniforms
    (floats, textures), textures each sampler's bound (texels, levels, params) in declaration order."""
    size = sum(gtype.components for _, gtype in layout.values())
    out = np.zeros(max(size, 1), np.float64)
    textures = []
    for name, (offset, gtype) in layout.items():
        if gtype.kind == "sampler":
            textures.append(_texture_arrays(uniforms.get(name)))
            continue
        value = gtype.coerce(uniforms[name]) if name in uniforms else gtype.default()
        out[offset:offset + gtype.components] = np.asarray(value, np.float64).reshape(-1)
    return (out, tuple(textures)) if textures else out


def _texture_arrays(bound: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(texels, levels, params) of a sampler uniform's value: a sampler.BoundTexture, else incomplete (a unit
    number outside a GL context, or unset)."""
    if hasattr(bound, "texels"):
        return bound.texels, bound.levels, bound.params
    from tinygl.pipeline import sampler as S
    return S.INCOMPLETE_TEXELS, S.INCOMPLETE_LEVELS, S.INCOMPLETE_PARAMS


def _samplers(layout: dict[str, tuple[int, Any]]) -> list[str]:
    """The sampler uniforms of a layout, in declaration order (their index in the textures tuple)."""
    return [name for name, (_, gtype) in layout.items() if gtype.kind == "sampler"]


def kernel_uniforms(uarr: np.ndarray | tuple, columns: int = 0) -> Any:
    """What a kernel's ``uarr`` argument gets: the packed array as it is, or for a program with samplers the
    tuple (floats, textures, fragment ctx, rec, vertex ctx) with a fresh quad_lod context of ``columns``."""
    if not isinstance(uarr, tuple):
        return uarr
    ctx, rec = Q.new_context(max(columns, 1))
    vctx, _ = Q.vertex_context()
    return (uarr[0], uarr[1], ctx, rec, vctx)


def _lookup_errors(module: Any, ctx: np.ndarray) -> None:
    """ValueError if the fragment shader's lookups could not get their quad's level of detail (quad_lod)."""
    name = getattr(module, "fragment_name", "?")
    if ctx[Q.C_OVERFLOW]:
        raise ValueError(f"fragment shader '{name}': more than {Q.MAX_LOOKUPS} texture lookups in one run; the "
                         f"compiled form records at most {Q.MAX_LOOKUPS} per fragment (use the batch form)")
    if ctx[Q.C_MISMATCH]:
        raise ValueError(f"fragment shader '{name}': {int(ctx[Q.C_MISMATCH])} texture lookups got coordinates "
                         f"that depend on an earlier lookup's result or differ in which lookups the pixels of a "
                         f"2x2 quad make; the compiled form computes a lookup's level of detail from the same "
                         f"lookup at the quad's other pixels and cannot do that (use the batch form)")


# -- the generated header --------------------------------------------------------------------------------------

def _scalar(kind: str, expr: str) -> str:
    return {"int": f"int({expr})", "sampler": f"int({expr})", "bool": f"({expr} != 0.0)"}.get(kind, expr)


def _uniform_expr(offset: int, gtype: Any, sampler: str | None = None) -> str:
    """The expression unpacking one uniform from ``u`` (the float array), or a sampler (``sampler``: its
    Sampler(...) expression over the kernel's uniform tuple ``uarr``)."""
    if gtype.kind == "sampler" and sampler is not None:
        return sampler
    if gtype.components == 1:
        return _scalar(gtype.kind, f"u[{offset}]")
    items = ", ".join(_scalar(gtype.kind, f"u[{offset + k}]") for k in range(gtype.components))
    return f"({items})"


def _tuple_class(name: str, fields: list[str]) -> str:
    return f"{name} = fused_types.record({name!r}, {fields!r})\n"


def _uniform_unpacker(fn_name: str, cls: str, names: list[str], layout: dict[str, tuple[int, Any]],
                      ctx: int = 2, recording: bool = False) -> str:
    """``fn_name(uarr)``: the named tuple of a shader's uniforms; with samplers in the program, uarr is the tuple
    of ``kernel_uniforms`` and each sampler a Sampler over its texture and the ctx at ``uarr[ctx]`` (its ``arrays``
    pointer to a copy of them in the kernel's frame: the unpacker is inlined into kernels only). With
    ``recording`` (a fragment shader's), the pair (uniforms, the same with recording samplers: quad_lod)."""
    samplers = _samplers(layout)
    if not samplers:
        args = ", ".join(_uniform_expr(*layout[n]) for n in names)
        return f"@njit(cache=CACHE, inline='always')\ndef {fn_name}(u):\n    return {cls}({args})\n\n"

    def unpacked(recorder: str) -> str:
        exprs = []
        for n in names:
            offset, gtype = layout[n]
            j = samplers.index(n) if n in samplers else -1
            arrays = f"uarr[1][{j}][0], uarr[1][{j}][1], uarr[1][{j}][2]"
            exprs.append(_uniform_expr(offset, gtype, f"Sampler({arrays}, {gtype.name == 'samplerCube'}, uarr[{ctx}], "
                                                      f"uarr[3], {recorder}, fused_calls.stash(({arrays}, uarr[{ctx}], "
                                                      "uarr[3]), ST.LOOKUP_ARRAYS))"))
        return f"{cls}({', '.join(exprs)})"
    value = f"({unpacked('None')}, {unpacked('0')})" if recording else unpacked("None")
    deco = "@njit(cache=CACHE, inline='always', _nrt=False)" if recording else "@njit(cache=CACHE, inline='always')"   # see KERNEL_NRT
    return f"{deco}\ndef {fn_name}(uarr):\n    u = uarr[0]\n    return {value}\n\n"


def _vector(width: int, element) -> str:
    """A scalar expression for width 1, else a tuple of width element expressions."""
    if width == 1:
        return element(0)
    return "(" + ", ".join(element(k) for k in range(width)) + ")"


def _header(vs: Any, fs: Any, varyings: list[tuple[str, int]], layout: dict[str, tuple[int, Any]]) -> str:
    """The generated definitions fused_template.py's kernels call (see its docstring)."""
    columns, col = {}, 0
    for name, width in varyings:
        columns[name] = (col, width)
        col += width
    src = [f"# Generated by tinygl.pipeline.fused for {getattr(vs, 'name', None)} + {getattr(fs, 'name', None)}.\n",
           "from numba import njit\n", "from tinygl.pipeline import fused_calls, fused_types\n", "CACHE = True\n",
           f"UARR = fused_calls.uniform_type({len(_samplers(layout))})\n"]
    if _samplers(layout):
        src.append("import numpy as np\nfrom tinygl.pipeline import quad_lod as Q\n"
                   "from tinygl.shaders import scalar_texture as ST\n")
        src.append(_tuple_class("Sampler", fused_types.SAMPLER_FIELDS))
    if vs is not None:
        attrs = list(vs.attributes)
        src.append(_tuple_class("VsAttributes", attrs))
        src.append(_tuple_class("VsUniforms", list(vs.uniforms)))
        src.append(_uniform_unpacker("vs_uniforms", "VsUniforms", list(vs.uniforms), layout, ctx=4))
        items, acol = [], 0
        for name in attrs:
            w = _WIDTHS[vs.attributes[name]]
            items.append(_vector(w, lambda k, c=acol: f"t[i, {c + k}]"))
            acol += w
        src.append(f"@njit(cache=CACHE, inline='always', _nrt=False)\ndef vs_attributes(t, i):\n    return VsAttributes({', '.join(items)})\n\n")
        body = []
        order = list(vs.varyings)
        for name, (c, w) in columns.items():
            k = order.index(name)
            if w == 1:
                body.append(f"    out[i, {c}] = vo[{k}]\n")
            else:
                body += [f"    out[i, {c + j}] = vo[{k}][{j}]\n" for j in range(w)]
        src.append("@njit(cache=CACHE, inline='always', _nrt=False)\ndef store_varyings(out, i, vo):\n" + ("".join(body) or "    pass\n") + "\n")
    textured = fs is not None and any(n in fs.uniforms for n in _samplers(layout))
    # A textured fragment shader's per-fragment values hold arrays (the samplers'), which numba would count
    # references of at every fragment (atomic increments and decrements: most of a lookup's cost); its kernels and
    # the helpers handing them arrays are compiled without reference counting (they allocate nothing).
    src.append(f"KERNEL_NRT = {not textured}\n")
    # fused_template.shade_run's direct loop: each fragment stored where it is shaded (calls_libm)
    src.append(f"SHADE_AND_STORE = {fs is not None and calls_libm(fs.kernel_py)}\n")
    if fs is not None:
        names = list(fs.varyings)
        src.append(_tuple_class("FsVaryings", names))
        src.append(_tuple_class("FsUniforms", list(fs.uniforms)))
        src.append(_uniform_unpacker("fs_uniforms", "FsUniforms", list(fs.uniforms), layout, recording=textured))
        rows = [_vector(columns[n][1], lambda k, c=columns[n][0]: f"vals[m, {c + k}]") for n in names]
        src.append(f"@njit(cache=CACHE, inline='always', _nrt=False)\ndef fs_varyings_row(vals, m):\n    return FsVaryings({', '.join(rows)})\n\n")
        src.append(_triangle_varyings(names, columns))
        src.append(_builtins(fs, names, columns, layout))
        if fs.discard:
            src.append("@njit(cache=CACHE, inline='always')\ndef fs_result(res):\n    c, kill = res\n"
                       "    return c[0], c[1], c[2], c[3], kill\n\n")
        else:
            src.append("@njit(cache=CACHE, inline='always')\ndef fs_result(res):\n    return res[0], res[1], res[2], res[3], False\n\n")
    return "".join(src)


def _triangle_varyings(names: list[str], columns: dict[str, tuple[int, int]]) -> str:
    """``fs_vertex_values(t, i0, i1, i2)``: the varying table's values of a triangle's three vertices that the
    fragment shader reads, one flat tuple (loaded once per triangle: inside the pixel loop the compiler reloads
    them, as the stores between might change the table for all it knows); ``fs_varyings_at(a, q0, q1, q2)``: the
    varyings at weights q0..q2 from that tuple, (q0 a0 + q1 a1) + q2 a2; ``fs_varyings_tri`` both in one."""
    used = [columns[n][0] + k for n in names for k in range(columns[n][1])]
    loads = [f"t[{i}, {c}]" for i in ("i0", "i1", "i2") for c in used]
    slot = {c: j for j, c in enumerate(used)}
    size = len(used)
    tri = [_vector(columns[n][1], lambda k, c=columns[n][0]:
                   f"(q0 * a[{slot[c + k]}] + q1 * a[{size + slot[c + k]}]) + q2 * a[{2 * size + slot[c + k]}]")
           for n in names]
    deco = "@njit(cache=CACHE, inline='always', _nrt=False)\n"
    return (f"{deco}def fs_vertex_values(t, i0, i1, i2):\n    return ({''.join(x + ', ' for x in loads)})\n\n"
            f"{deco}def fs_varyings_at(a, q0, q1, q2):\n    return FsVaryings({', '.join(tri)})\n\n"
            f"{deco}def fs_varyings_tri(t, i0, i1, i2, q0, q1, q2):\n"
            "    return fs_varyings_at(fs_vertex_values(t, i0, i1, i2), q0, q1, q2)\n\n")


def _builtins(fs: Any, names: list[str], columns: dict[str, tuple[int, int]],
              layout: dict[str, tuple[int, Any]]) -> str:
    """Builtins and how the template builds them: with ``derivatives``, dFdx / dFdy of every varying over the
    fragment's 2x2 quad, coarse as llvmpipe's: the values at window pixels (x0 + 1, y0) and (x0, y0 + 1) minus
    those at the quad's origin (x0, y0), x0 and y0 even, each evaluated as if that pixel were covered.
    A fragment shader with samplers also gets _quad_wrapper's helpers."""
    derivatives = getattr(fs, "derivatives", False)
    samplers = [n for n in _samplers(layout) if n in fs.uniforms]
    fields = ["FragCoord", "FrontFacing", "PointCoord"] + (["dFdx", "dFdy"] if derivatives else [])
    tri_deco, row_deco = "@njit(cache=CACHE, inline='always', _nrt=False)", "@njit(cache=CACHE, inline='always')"
    src = _tuple_class("Builtins", fields)
    if not derivatives:
        src += (f"{tri_deco}\ndef fs_builtins_tri(fc, ff, t, i0, i1, i2, g, w0, w1, w2, ix, iy):\n"
                "    return Builtins(fc, ff, (0.0, 0.0))\n\n"
                f"{row_deco}\ndef fs_builtins_row(fc, ff, pc):\n    return Builtins(fc, ff, pc)\n\n")
    else:
        diffs = [_vector(columns[n][1], lambda k, n=n: f"a.{n}[{k}] - b.{n}[{k}]") if columns[n][1] > 1
                 else f"a.{n} - b.{n}" for n in names]
        zeros = [_vector(columns[n][1], lambda k: "0.0") for n in names]
        src += (f"@njit(cache=CACHE, inline='always')\ndef fs_diff(a, b):\n    return FsVaryings({', '.join(diffs)})\n\n"
                + f"{tri_deco}\ndef fs_builtins_tri(fc, ff, t, i0, i1, i2, g, w0, w1, w2, ix, iy):\n"
                "    qx, qy = ix - (ix & 1), iy - (iy & 1)\n"
                "    a0, a1, a2, _ = quad_weights(g, w0, w1, w2, qx, qy)\n"
                "    b0, b1, b2, _ = quad_weights(g, w0, w1, w2, qx + 1, qy)\n"
                "    c0, c1, c2, _ = quad_weights(g, w0, w1, w2, qx, qy + 1)\n"
                "    tl = fs_varyings_tri(t, i0, i1, i2, a0, a1, a2)\n"
                "    dx = fs_diff(fs_varyings_tri(t, i0, i1, i2, b0, b1, b2), tl)\n"
                "    dy = fs_diff(fs_varyings_tri(t, i0, i1, i2, c0, c1, c2), tl)\n"
                "    return Builtins(fc, ff, (0.0, 0.0), dx, dy)\n\n"
                f"{row_deco}\ndef fs_builtins_row(fc, ff, pc):\n"
                f"    zero = FsVaryings({', '.join(zeros)})\n    return Builtins(fc, ff, pc, zero, zero)\n\n")
    if samplers:
        src += _quad_wrapper(samplers[0])
    return src


def _quad_wrapper(sampler: str) -> str:
    """``fragment_main`` of the row form (fused_template.shade_rows: rows in whole 2x2 quads, a recording pass and a
    final one, tinygl.pipeline.quad_lod.begin_row), and for the quad loop (fused_quad_template.shade_quads)
    ``quad_context(u)``, the quad_lod ctx of the samplers. The program's fragment shader is ``shader_fragment``; ``uu``
    is fs_uniforms' pair: the uniforms, and the same with the recording runs' samplers."""
    return ("@njit(cache=CACHE, inline='always')\ndef fragment_main(v, uu, b):\n"
            "    u, recording = uu\n"
            f"    if Q.begin_row(u.{sampler}.ctx):\n        return shader_fragment(v, recording, b)\n"
            "    return shader_fragment(v, u, b)\n\n"
            f"@njit(cache=CACHE, inline='always', _nrt=False)\ndef quad_context(u):\n    return u.{sampler}.ctx\n\n")


def _source_of(fn: Any) -> str:
    try:
        return inspect.getsource(fn)
    except (OSError, TypeError):
        return repr(fn)


def _code_names(code: Any) -> set[str]:
    """The global and attribute names a code object and the code objects nested in it use."""
    names = set(code.co_names)
    for const in code.co_consts:
        if inspect.iscode(const):
            names |= _code_names(const)
    return names


def _reached_functions(fn: Any) -> list[tuple[Any, list[Any]]]:
    """The Python functions of a shader function and of the numba functions it calls, transitively (through globals
    and module attributes), each with the values its global and attribute names resolve to."""
    reached = []
    seen: set[int] = set()
    stack = [fn]
    while stack:
        item = stack.pop()
        f = getattr(item, "py_func", item)
        if id(f) in seen or not hasattr(f, "__code__"):
            continue
        seen.add(id(f))
        names = _code_names(f.__code__)
        found = []
        for value in (f.__globals__.get(n) for n in names):
            found += [value] + ([getattr(value, n, None) for n in names] if inspect.ismodule(value) else [])
        reached.append((f, found))
        stack.extend(v for v in found if hasattr(v, "py_func"))
    return reached


def shader_code_files(fn: Any) -> list[str]:
    """The source files of a shader function and of the numba functions it calls, transitively (through globals
    and module attributes): a generated module inlines them all, so an edit to any of them must change its name."""
    return sorted({path for f, _ in _reached_functions(fn) if (path := inspect.getsourcefile(f))})


def calls_libm(fn: Any) -> bool:
    """Whether a compiled shader function or a numba function it calls (transitively) uses C's libm
    (tinygl.shaders.libm: sin, pow, ...; glsl's pow through it). LLVM has no vector form of those calls here, so a
    loop over fragments that makes them stays scalar; fused_template.shade_run then stores each fragment in the
    loop that shades it (SHADE_AND_STORE). A reading of the code's names, not of LLVM's result: a shader kept
    scalar by something else (a loop of its own) is not noticed, and either loop gives the same frames."""
    return any(v is libm or getattr(v, "__module__", None) == libm.__name__
               for _, found in _reached_functions(fn) for v in found)


def _shader_code(fn: Any) -> str:
    """What a generated module's name covers of one shader: its function's source and the files it calls into."""
    if fn is None:
        return ""
    texts = []
    for path in shader_code_files(fn):
        try:
            texts.append(Path(path).read_text())
        except OSError:
            texts.append(path)
    return "\0".join([_source_of(fn), *texts])


def _cache_dir() -> Path:
    """Where generated modules live: beside tinygl's own numba cache, else a per-user temporary directory."""
    here = Path(__file__).resolve().parent / "__pycache__" / "fused"
    for d in (here, Path(tempfile.gettempdir()) / f"tinygl-fused-{os.getuid() if hasattr(os, 'getuid') else 0}"):
        try:
            d.mkdir(parents=True, exist_ok=True)
            if os.access(d, os.W_OK):
                return d
        except OSError:
            continue
    raise OSError("no writable directory for tinygl's compiled shader modules")


def module_name(source: str, vs: Any, fs: Any) -> str:
    """A generated module's name: a digest of its source and of all the code it compiles in (the pipeline's files,
    the shaders and the files they call into), so that an edit to any of them gives a new module."""
    root = Path(__file__).resolve().parent.parent
    digest = hashlib.sha256("\0".join(
        [source, str(_HEADER_VERSION), numba.__version__, *((root / d).read_text() for d in _DEPENDENCIES),
         _shader_code(getattr(vs, "kernel_py", None)), _shader_code(getattr(fs, "kernel_py", None))]).encode())
    return f"tinygl_fused_{digest.hexdigest()[:24]}"


def kernel_module(vs: Any, fs: Any, varyings: list[tuple[str, int]], uniform_types: dict[str, Any]) -> Any:
    """The compiled module of a vertex and/or fragment shader (either may be None) with this varying layout
    and these uniforms; generated, written and imported once per process, compiled once per machine."""
    key = (vs, fs, tuple(varyings), tuple((n, t.name) for n, t in uniform_types.items()))
    module = _MODULES.get(key)
    if module is not None:
        return module
    layout = uniform_layout(uniform_types)
    textured = fs is not None and any(n in fs.uniforms for n in _samplers(layout))
    source = (_header(vs, fs, varyings, layout) + _TEMPLATE.read_text() + _VERTEX_TEMPLATE.read_text()
              + (_QUAD_TEMPLATE.read_text() if textured else ""))
    name = module_name(source, vs, fs)
    path = _cache_dir() / f"{name}.py"
    if not path.exists() or path.read_text() != source:
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(source)
        os.replace(tmp, path)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    # inlined into run_vertices' loop: called, the shader took its uniforms by value (a copy of each per vertex)
    module.vertex_main = numba.njit(inline="always")(vs.kernel_py) if vs is not None else None
    if textured:
        # called by shade_quads and the header's fragment_main (_quad_wrapper), inlined into the loops, so the
        # sampler arrays in u are not reference-counted per call
        module.shader_fragment = numba.njit(inline="always")(fs.kernel_py)
    else:   # inlined too: LLVM called a large shader out of line, once per fragment
        module.fragment_main = numba.njit(inline="always")(fs.kernel_py) if fs is not None else None
    module.fragment_name = getattr(fs, "name", None)
    module.textured_fragment = textured
    sys.modules[name] = module          # numba's cache refers to the module's functions by module name
    spec.loader.exec_module(module)
    _MODULES[key] = module
    return module


def program_module(program: Any) -> Any:
    """The compiled module of a linked program (its compiled shaders; the other one None)."""
    vs = program.vertex if is_compiled(program.vertex) else None
    fs = program.fragment if is_compiled(program.fragment) else None
    return kernel_module(vs, fs, list(program.varying_layout), dict(program.uniform_types))


def attribute_table(attributes: dict[str, np.ndarray], declared: dict[str, str], n: int) -> np.ndarray:
    """The declared attributes side by side as one (n, A) float64 table (each already filled to its width)."""
    parts = [np.asarray(attributes[name], np.float64).reshape(n, _WIDTHS[t]) for name, t in declared.items()]
    return np.ascontiguousarray(np.concatenate(parts, axis=1)) if parts else np.zeros((n, 1))


def run_vertices(module: Any, vs: Any, attributes: dict[str, np.ndarray], uarr: np.ndarray, n: int,
                 width: int) -> tuple[np.ndarray, np.ndarray]:
    """A compiled vertex shader over n vertices: clip positions (n, 4) and the packed varying table (n, width)."""
    position = np.empty((n, 4), np.float64)
    varyings = np.empty((n, width), np.float64)
    module.run_vertices(attribute_table(attributes, vs.attributes, n), kernel_uniforms(uarr), position, varyings)
    return position, varyings


def shade_rows(module: Any, values: np.ndarray, coord: np.ndarray, front: np.ndarray, point_coord: np.ndarray,
               uarr: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A compiled fragment shader over M rows (the batch path: points, lines): colours (M, 4), discard (M,)."""
    m = values.shape[0]
    colors = np.empty((m, 4), np.float64)
    discard = np.empty(m, np.bool_)
    args = (np.ascontiguousarray(values, np.float64), np.ascontiguousarray(coord, np.float64),
            np.ascontiguousarray(front, np.bool_), np.ascontiguousarray(point_coord, np.float64))
    if not module.textured_fragment:
        module.shade_rows(*args, kernel_uniforms(uarr), colors, discard)
        return colors, discard
    if m % 4:
        raise ValueError(f"fragment shader '{module.fragment_name}': texture lookups need rows in whole 2x2 quads, "
                         f"got {m} rows")
    kernel_uarr = kernel_uniforms(uarr, min(m, Q.ROW_CHUNK) // 4)
    ctx = kernel_uarr[2]
    for lo in range(0, m, Q.ROW_CHUNK):   # per chunk: the recording pass, then the final one (quad_lod)
        hi = min(lo + Q.ROW_CHUNK, m)
        part = tuple(a[lo:hi] for a in args)
        for mode in (Q.MODE_RECORD, Q.MODE_FINAL):
            ctx[Q.C_PASS] = mode
            ctx[Q.C_ROW] = 0.0
            module.shade_rows(*part, kernel_uarr, colors[lo:hi], discard[lo:hi])
    _lookup_errors(module, ctx)
    return colors, discard


def triangle_params(state: Any, target: Any) -> tuple[np.ndarray, np.ndarray]:
    """What the fused draw_triangles takes of the state besides the ops codes: int64 [clip rectangle x0, y0, x1, y1
    (raster._clip_rect), cull front, cull back, front is CCW, lower-edge fill rule, polygon offset on] and float64
    [polygon offset factor, units]."""
    cull = bool(state.cull_face)
    params = np.concatenate((_clip_rect(state, target.width, target.height), np.array([
        cull and state.cull_face_mode in (E.FRONT, E.FRONT_AND_BACK), cull and state.cull_face_mode in (E.BACK, E.FRONT_AND_BACK),
        state.front_face == E.CCW, INCLUDE_LOWER_HORIZONTAL_EDGES, bool(state.polygon_offset_fill)], np.int64)))
    return params, np.array([state.polygon_offset_factor, state.polygon_offset_units], np.float64)


def read_only(prims: np.ndarray) -> np.ndarray:
    """A read-only view of prims: numba compiles a kernel once per writability of its arguments, and the draw's
    primitives come either way (an assembled view of the context's read-only stream, or a new array)."""
    view = prims.view()
    view.flags.writeable = False
    return view


def _shared_address(kernel: Any, signature: Any) -> Any:
    """The address of a kernel compiled once for every program (fused_raster.draw_rows, fused_draw.draw_program or
    draw_banded), compiled or loaded from numba's cache on its first use."""
    address = _SHARED_ADDRESSES.get(id(kernel))
    if address is None:
        address = _SHARED_ADDRESSES[id(kernel)] = jit_address(kernel, signature)
    return address


def _rows_address() -> Any:
    """fused_raster.draw_rows' address."""
    return _shared_address(fused_raster.draw_rows, fused_raster.DRAW_ROWS)


def _vertices_address(module: Any) -> Any:
    """The address of a module's run_vertices_from (compiled, or loaded from numba's cache, on its first draw)."""
    address = getattr(module, "run_vertices_address", None)
    if address is None:
        address = module.run_vertices_address = jit_address(module.run_vertices_from, fused_draw.RUN_VERTICES)
    return address


def _shader_address(module: Any) -> Any:
    """The address of a module's fragment loop over a triangle's row runs (shade_run, or shade_quads for a textured
    fragment shader), compiled or loaded from numba's cache on its first draw."""
    address = getattr(module, "shade_run_address", None)
    if address is None:
        loop = module.shade_quads if module.textured_fragment else module.shade_run
        address = module.shade_run_address = jit_address(loop, fused_raster.SHADE_RUN)
    return address


def draw_triangles(module: Any, win: np.ndarray, inv_w: np.ndarray, prims: np.ndarray, varyings: np.ndarray,
                   uarr: np.ndarray | tuple, plan: tuple, bands: BandPool | None = None) -> int:
    """Rasterize, shade and store clipped triangles: prims (T, 3) are rows of the vertex tables win (N, 3), inv_w (N,)
    and varyings (N, K); plan = (ops codes, triangle_params, core.targets.kernel_args of the target); ``bands``: the
    context's band threads, if any (band_threads). Rasterizing is fused_raster.draw_rows, compiled once for every
    program; the module compiles its shaders and fragment loop (a band is one call of its draw_triangles). Returns
    how many kept fragments had a NaN colour."""
    codes, (params, offsets), target = plan
    tables = (_float64_c(win), _float64_c(inv_w), _float64_c(varyings))
    prims = read_only(np.ascontiguousarray(prims, np.int64))
    if bands is not None:
        edges, out, counts = split_bands(tables[0], prims, int(params[1]), int(params[3]), bands.threads)
        if edges.shape[0] > 2:
            return _draw_bands(module, uarr, plan, bands, *tables, edges, out, counts)
    return _draw_band(module, (*tables, prims), params, offsets, codes, target, uarr, _columns(target))


def _draw_bands(module: Any, uarr: np.ndarray | tuple, plan: tuple, bands: BandPool, win: np.ndarray,
                inv_w: np.ndarray, varyings: np.ndarray, edges: np.ndarray, out: np.ndarray, counts: np.ndarray) -> int:
    """The bands band_threads.split_bands made of a draw (edges (B + 1,), triangles out[b, :counts[b]]), each band
    that has triangles one _draw_band on the pool; their NaN colour count."""
    codes, (params, offsets), target = plan
    columns = _columns(target)
    calls = []
    for b, count in enumerate(counts.tolist()):
        if count:
            band_params = params.copy()
            band_params[1], band_params[3] = edges[b], edges[b + 1]   # the clip rectangle's rows (raster._clip_rect)
            calls.append(partial(_draw_band, module, (win, inv_w, varyings, read_only(out[b, :count])), band_params,
                                 offsets, codes, target, uarr, columns))
    return sum(bands.run(calls)) if calls else 0


def _draw_band(module: Any, args: tuple, params: np.ndarray, offsets: np.ndarray, codes: np.ndarray, target: tuple,
               uarr: np.ndarray | tuple, columns: int) -> int:
    """One call of the module's draw_triangles over the clip rectangle in params (with its own texture lookup
    context, so bands never share one); the kept fragments' NaN colour count."""
    kernel_uarr = kernel_uniforms(uarr, columns)
    with quiet_under_python():   # per thread: numpy's error state is each thread's own
        nan_colors = int(module.draw_triangles(_rows_address(), _shader_address(module), *args, params, offsets,
                                               codes, *target, kernel_uarr))
    if module.textured_fragment:
        _lookup_errors(module, kernel_uarr[2])
    return nan_colors


def _columns(target: tuple) -> int:
    """Quad columns of a quad_lod context for the target of these kernel_args (its width in 2x2 quads, and one)."""
    return int(target[4][INFO_WIDTH]) // 2 + 1


class ProgramDraw(NamedTuple):
    """A draw of triangles by a program of compiled shaders, as program_draw_args derives it: ``call``, what the
    module's draw_program (vertex_template.py) takes after the uniforms; ``plan``, the draw's (ops codes,
    (triangle_params, offsets), core.targets.kernel_args of the target) as draw_triangles takes it."""

    call: tuple
    plan: tuple

    @property
    def target(self) -> tuple:
        """The target's kernel_args (its planes and info)."""
        return self.plan[2]


def program_draw_args(module: Any, table: np.ndarray, prims: np.ndarray, width: int, plan: tuple, clip_inputs: tuple,
                      max_coord: float, bands: BandPool | None = None) -> ProgramDraw:
    """The ProgramDraw of a draw of triangles prims (T, 3) (int64 C-contiguous and writable: numba compiles a kernel
    once per writability), rows of the attribute table (N, A), ``width`` floats of varyings per vertex: plan as for
    draw_triangles, clip_inputs = (the viewport's clip planes as float32, its kernel_params), max_coord =
    vertex.MAX_CLIP_COORD; with ``bands`` (a context's band threads) its call is fused_draw.draw_banded's, else
    fused_draw.draw_program's."""
    codes, (params, offsets), target = plan
    planes, view = clip_inputs
    drawer = _shared_address(fused_draw.draw_program if bands is None else fused_draw.draw_banded,
                             fused_draw.DRAW_PROGRAM)
    if bands is not None:
        params = np.append(params, np.int64(bands.threads))   # at band_threads.P_BANDS
    return ProgramDraw((drawer, _vertices_address(module), _rows_address(), _shader_address(module), width, table,
                        prims, view, max_coord, planes, params, offsets, codes, *target), plan)


def draw_program(module: Any, uarr: np.ndarray | tuple, draw: ProgramDraw, bands: BandPool | None = None) -> int:
    """A whole draw of triangles by a program whose shaders are both compiled, in one call of the module's
    draw_program: vertices, clipping, rasterizing, shading and stores. ``draw``: program_draw_args' (with ``bands``
    when it got them: the bands are drawn on that pool, from inside the call). Returns how many kept fragments had
    a NaN colour."""
    kernel_uarr = uarr
    if type(uarr) is tuple:   # samplers: a fresh quad_lod context as wide as the target
        kernel_uarr = kernel_uniforms(uarr, _columns(draw.target))
    with quiet_under_python():   # invalid vertices overflow float32 (they are unused); so can clipping (as in Mesa)
        if bands is None:
            nan_colors = module.draw_program(kernel_uarr, *draw.call)
        else:
            with band_threads.bands_job(partial(_draw_bands, module, uarr, draw.plan, bands)) as raised:
                nan_colors = module.draw_program(kernel_uarr, *draw.call)
            if raised:
                raise raised[0]
    if module.textured_fragment:
        _lookup_errors(module, kernel_uarr[2])
    return nan_colors


def _float64_c(a: np.ndarray) -> np.ndarray:
    """a as the C-contiguous float64 array draw_rows takes (itself when it is one)."""
    return np.ascontiguousarray(a, np.float64)
