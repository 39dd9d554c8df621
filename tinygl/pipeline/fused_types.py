"""The named tuples compiled shaders receive (attributes, uniforms, varyings, built-ins), one class per field list.

numba's disk cache refers to a class by module and name, so each class must be found again by name in a
new process, before any program has asked for it: the name encodes the fields ("FsVaryings__N__L__E"),
and this module's ``__getattr__`` creates the class from it on first use. Programs with the same fields
share the class, and so share compiled shader code.
"""
from __future__ import annotations

from collections import namedtuple

_SEPARATOR = "__"


def record(kind: str, fields: list[str]) -> type:
    """The named tuple class ``kind`` with these fields, in this order."""
    return __getattr__(_SEPARATOR.join([kind, *fields]))


def __getattr__(name: str) -> type:
    if name.startswith("_"):
        raise AttributeError(name)
    kind, *fields = name.split(_SEPARATOR)
    cls = namedtuple(kind, fields)
    cls.__qualname__ = name
    cls.__module__ = __name__
    globals()[name] = cls
    return cls


# The fields of a sampler uniform's value in a compiled shader (tinygl.shaders.scalar_texture reads them): the
# texture as tinygl.pipeline.sampler packs it, whether the uniform is a samplerCube, quad_lod's ctx and rec,
# ``recorder``: None, or 0 in the samplers of a fragment shader's recording runs (a type, so numba compiles that
# run apart and drops what does not feed a lookup's coordinate), and ``arrays``: texels, levels, params, ctx and rec
# behind one pointer (scalar_texture.LOOKUP_ARRAYS), which a lookup's call passes in place of their fields.
SAMPLER_FIELDS = ["texels", "levels", "params", "cube", "ctx", "rec", "recorder", "arrays"]
