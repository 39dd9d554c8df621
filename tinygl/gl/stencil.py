"""The context's stencil calls: stencilFunc(Separate), stencilOp(Separate), stencilMask(Separate), clearStencil.

Each call validates as WebGL 1.0 does and replaces the face's StencilFace in the live RenderState
(tinygl.core.state); the test and ops themselves run in tinygl.pipeline.ops.store_fragments.
"""
from __future__ import annotations

from dataclasses import replace
from operator import attrgetter
from typing import Callable

from tinygl.core import enums as E
from tinygl.core.state import RenderState, StencilFace
from tinygl.gl.arguments import as_glint
from tinygl.gl.errors import ErrorState

STENCIL_FUNCS = (E.NEVER, E.LESS, E.EQUAL, E.LEQUAL, E.GREATER, E.NOTEQUAL, E.GEQUAL, E.ALWAYS)
STENCIL_OPS = (E.KEEP, E.ZERO, E.REPLACE, E.INCR, E.DECR, E.INVERT, E.INCR_WRAP, E.DECR_WRAP)
FACES = {E.FRONT: ("stencil_front",), E.BACK: ("stencil_back",), E.FRONT_AND_BACK: ("stencil_front", "stencil_back")}
GLUINT_MASK = 0xFFFFFFFF
# What each setter writes, read back as a tuple in its keyword order (to skip a face that would not change).
_TEST_FIELDS = ("func", "ref", "value_mask")
_OP_FIELDS = ("fail", "zfail", "zpass")
_MASK_FIELDS = ("write_mask",)
_FIELD_READERS = {fields: attrgetter(*fields) for fields in (_TEST_FIELDS, _OP_FIELDS, _MASK_FIELDS)}
_ONE_FACE = {E.FRONT: "stencil_front", E.BACK: "stencil_back"}  # a face the Separate setters' check of no change reads


class StencilCalls(ErrorState):
    """The stencil setters over the live RenderState (state.FixedFunctionState._state)."""

    _state: RenderState
    _clear_stencil: int
    _state_changed: Callable[[], None]  # state.FixedFunctionState

    def _init_stencil(self) -> None:
        """clearStencil's value starts at 0 (the faces' defaults are StencilFace's)."""
        self._clear_stencil = 0

    def _set_faces(self, face: int, fields: tuple[str, ...], values: tuple[int, ...]) -> None:
        """Set ``fields`` of the faces ``face`` names (FRONT, BACK, FRONT_AND_BACK; else INVALID_ENUM) to ``values``;
        a face already holding them is left as it is (no new StencilFace, no state change)."""
        names = FACES.get(face)
        if names is None:
            return self._record(E.INVALID_ENUM)
        state_fields = self._state.__dict__
        read = _FIELD_READERS[fields]
        for name in names:
            old = state_fields[name]
            current = read(old)
            if (current if len(fields) > 1 else (current,)) != values:  # one field: attrgetter gives it bare
                state_fields[name] = replace(old, **dict(zip(fields, values)))
                self._state_changed()  # state.FixedFunctionState
        return None

    def stencilFunc(self, func: int, ref: int, mask: int) -> None:
        """The stencil test of both faces: pass when (ref & mask) func (stored & mask)."""
        self.stencilFuncSeparate(E.FRONT_AND_BACK, func, ref, mask)

    def stencilFuncSeparate(self, face: int, func: int, ref: int, mask: int) -> None:
        """The stencil test of one face (FRONT, BACK or FRONT_AND_BACK); ref is clamped to the stencil range at use."""
        name = _ONE_FACE.get(face) if type(face) is int else None
        if name is not None and type(func) is int and type(ref) is int and type(mask) is int:
            old = self._state.__dict__[name]
            if func == old.func and ref == old.ref and mask & GLUINT_MASK == old.value_mask:
                return None   # the face's valid test in place
        if not (type(face) is int and type(func) is int and type(ref) is int and type(mask) is int):
            face, func, ref, mask = as_glint(face), as_glint(func), as_glint(ref), as_glint(mask)
        if func not in STENCIL_FUNCS:
            return self._record(E.INVALID_ENUM)
        return self._set_faces(face, _TEST_FIELDS, (func, ref, mask & GLUINT_MASK))

    def stencilOp(self, fail: int, zfail: int, zpass: int) -> None:
        """What both faces do to the stored value on stencil fail, depth fail and depth pass."""
        self.stencilOpSeparate(E.FRONT_AND_BACK, fail, zfail, zpass)

    def stencilOpSeparate(self, face: int, fail: int, zfail: int, zpass: int) -> None:
        """Stencil ops of one face: KEEP, ZERO, REPLACE, INCR, DECR, INVERT, INCR_WRAP, DECR_WRAP."""
        name = _ONE_FACE.get(face) if type(face) is int else None
        if name is not None and type(fail) is int and type(zfail) is int and type(zpass) is int:
            old = self._state.__dict__[name]
            if fail == old.fail and zfail == old.zfail and zpass == old.zpass:
                return None   # the face's valid ops in place
        ops = (fail, zfail, zpass)
        if not (type(face) is int and type(fail) is int and type(zfail) is int and type(zpass) is int):
            face, ops = as_glint(face), (as_glint(fail), as_glint(zfail), as_glint(zpass))
        if ops[0] not in STENCIL_OPS or ops[1] not in STENCIL_OPS or ops[2] not in STENCIL_OPS:
            return self._record(E.INVALID_ENUM)
        return self._set_faces(face, _OP_FIELDS, ops)

    def stencilMask(self, mask: int) -> None:
        """Which stencil bits both faces (and clear, through the front mask) write."""
        self.stencilMaskSeparate(E.FRONT_AND_BACK, mask)

    def stencilMaskSeparate(self, face: int, mask: int) -> None:
        """The stencil write mask of one face."""
        name = _ONE_FACE.get(face) if type(face) is int else None
        if name is not None and type(mask) is int and mask & GLUINT_MASK == self._state.__dict__[name].write_mask:
            return None   # the face's mask in place
        if not (type(face) is int and type(mask) is int):
            face, mask = as_glint(face), as_glint(mask)
        return self._set_faces(face, _MASK_FIELDS, (mask & GLUINT_MASK,))

    def clearStencil(self, s: int) -> None:
        """The value clear(STENCIL_BUFFER_BIT) writes (its low 8 bits reach the STENCIL_INDEX8 plane)."""
        self._clear_stencil = as_glint(s)

    def _stencil_faces_agree(self, bits: int) -> bool:
        """WebGL 1.0 section 6.11: drawing with front and back ref, value mask or write mask that differ in the
        bound stencil plane's ``bits`` (ref clamped to its range) is INVALID_OPERATION."""
        top = (1 << bits) - 1

        def key(f: StencilFace) -> tuple[int, int, int]:
            return min(max(f.ref, 0), top), f.value_mask & top, f.write_mask & top
        if key(self._state.stencil_front) != key(self._state.stencil_back):
            self._record(E.INVALID_OPERATION)
            return False
        return True
