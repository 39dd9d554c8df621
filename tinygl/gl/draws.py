"""The context's draw calls: drawArrays / drawElements validation, vertex gathering and the hand-off to the pipeline.

A draw validates as WebGL 1.0 does (sections 6.4-6.5: no out-of-bounds array reads, ever), decodes
the attributes the program reads for the vertices the primitive stream uses (tinygl.gl.buffers; the
latest decode of each attribute is kept and reused while its buffer and pointer are unchanged), and
calls ``tinygl.pipeline.draw.draw`` with relative indices and a snapshot of the fixed-function state.

What a draw derives from the context's state is kept in a draw plan and reused while the version
counters it was made under are unchanged: the validated attribute arrays (vertex_key: the version of
the pointers, current values, buffer stores and the bound VAO, and which arrays are enabled), the
uniform table (the program, its link generation and uniform_version), the state snapshot (one per
recent state: tinygl.gl.state), the primitive stream (the element buffer's version) and the stencil
rule's verdict. Every mutation bumps its counter, so a plan is never stale; the checks that depend on
something unversioned (an incomplete framebuffer object, textures bound to samplers) run on every draw.
"""
from __future__ import annotations

import importlib
import sys
from typing import Any, Callable

import numpy as np

from tinygl.gl import buffers as B
from tinygl.core import enums as E
from tinygl.gl.arguments import as_glint
from tinygl.gl.errors import ErrorState
from tinygl.gl.limits import MAX_DRAW_VERTICES
from tinygl.gl.program import PER_VERTEX_WIDTHS, Program
from tinygl.gl.vertex_arrays import VertexAttrib
from tinygl.core.state import FrozenUniforms, RenderState
from tinygl.core.targets import RenderTarget
from tinygl.pipeline.band_threads import BandPool

MODES = (E.POINTS, E.LINES, E.LINE_LOOP, E.LINE_STRIP, E.TRIANGLES, E.TRIANGLE_STRIP, E.TRIANGLE_FAN)


def pipeline_module(name: str) -> Any:
    """The pipeline module ``name`` (tinygl.pipeline.draw, .ops) as sys.modules holds it at this call (tests swap in
    a recorder there), imported on first use: a dictionary lookup, where an import statement per call costs a
    microsecond or more."""
    module = sys.modules.get(name)
    return module if module is not None else importlib.import_module(name)


class DrawCalls(ErrorState):
    """drawArrays and drawElements over the context's vertex arrays, current program and state."""

    _bindings: dict[int, B.Buffer | None]  # buffer_objects.BufferObjects: the ELEMENT_ARRAY_BUFFER
    _attribs: list[VertexAttrib]  # vertex_arrays.VertexArrays
    _program: Program | None  # program_objects.ProgramObjects
    vertex_key: Callable[[], tuple[int, int]]  # vertex_arrays.VertexArrays: pointers' version, enabled arrays
    uniform_version: int  # uniforms.UniformCalls
    _render_state: Callable[[], RenderState]  # state.FixedFunctionState: the snapshot of the live state
    _bound_target: Callable[[], RenderTarget | None]  # framebuffer_objects.FramebufferObjects
    # This context's tinygl.pipeline.draw.DrawContext (vertex reuse cache, stage timing), made on the first draw.
    pipeline = None
    # create_context's ``threads``: the fused path's triangles drawn in that many row bands at once (band_threads).
    render_threads = 1
    # The draw plan's parts: each (key, value), reused while its key (the versions it was made under) matches.
    _covered: tuple | None = None  # (program, generation, vertex_key, vertices, instances) of the last valid check
    _rows: tuple | None = None  # (program, generation, vertex_key, first, count) -> per-vertex attribute arrays
    _uniform_plan: tuple | None = None  # (program, generation, uniform_version) -> (frozen uniform table, samplers?)
    _stencil_plan: tuple | None = None  # (state snapshot, stencil bits) whose faces agree
    _sequence: np.ndarray | None = None  # 0..n-1 read-only: drawArrays' primitive stream
    _elements: tuple | None = None  # (buffer, version, type, offset, count) -> (relative indices, lo, hi)
    # The last one-pass drawArrays without samplers: ((mode, first, count), program, (its generation, linked,
    # vertex_key), state snapshot, target, (program, attribute rows, primitive stream)). The same call with all of
    # these unchanged validates the same and draws the same vertices (with the uniform table of the moment).
    _again: tuple | None = None

    def _band_pool(self) -> Any:
        """A tinygl.pipeline.band_threads.BandPool of render_threads threads, or None for one."""
        return BandPool(self.render_threads) if self.render_threads > 1 else None

    def drawArrays(self, mode: int, first: int, count: int) -> None:
        """Draw vertices first..first+count-1 as primitives of mode."""
        self._draw_arrays(mode, first, count, None)

    def drawElements(self, mode: int, count: int, type: int, offset: int) -> None:
        """Draw count indices of type (UNSIGNED_BYTE, UNSIGNED_SHORT; UNSIGNED_INT with OES_element_index_uint)
        from byte offset of the ELEMENT_ARRAY_BUFFER."""
        self._draw_elements(mode, count, type, offset, None)

    def _draw_arrays(self, mode: int, first: int, count: int, instances: int | None) -> None:
        """drawArrays, or with ``instances`` (ANGLE_instanced_arrays' primcount) drawArraysInstancedANGLE."""
        again = self._again
        if (again is not None and instances is None and again[0] == (mode, first, count) and again[1] is self._program
                and again[2] == (again[1].generation, again[1].linked, self.vertex_key())
                and again[3] is self._render_state()):   # a state set again to its values gets its snapshot back
            target = self._bound_target()   # the framebuffer's completeness is not versioned: checked every draw
            if target is again[4]:
                program, per_vertex, indices = again[5]   # and the mode as validated (an int), not as passed
                return self._run(program, per_vertex, self._uniform_table(program)[0], again[0][0], indices, again[3],
                                 target)
            if target is None:
                return None
        if not (type(mode) is int and type(first) is int and type(count) is int):
            mode, first, count = as_glint(mode), as_glint(first), as_glint(count)
        if mode not in MODES:
            return self._record(E.INVALID_ENUM)
        if first < 0 or count < 0 or (instances is not None and instances < 0):
            return self._record(E.INVALID_VALUE)
        program = self._draw_program()
        if program is None or not self._attribs_cover(program, first + count if count else 0, instances):
            return None
        if count == 0 or instances == 0:
            return None
        if count > MAX_DRAW_VERTICES:
            return self._record(E.OUT_OF_MEMORY)
        return self._draw(program, mode, first, count, self._arange(count), instances)

    def _arange(self, count: int) -> np.ndarray:
        """0..count-1 as read-only int64, the same array while count repeats (the pipeline then reuses its assembly)."""
        seq = self._sequence
        if seq is None or seq.shape[0] != count:
            seq = np.arange(count, dtype=np.int64)
            seq.flags.writeable = False
            self._sequence = seq
        return seq

    def _draw_elements(self, mode: int, count: int, type: int, offset: int, instances: int | None) -> None:
        """drawElements, or with ``instances`` drawElementsInstancedANGLE."""
        mode, count, gl_type, offset = as_glint(mode), as_glint(count), as_glint(type), as_glint(offset)
        index_dtypes = self._index_dtypes()
        if mode not in MODES or gl_type not in index_dtypes:
            return self._record(E.INVALID_ENUM)
        if count < 0 or offset < 0 or (instances is not None and instances < 0):
            return self._record(E.INVALID_VALUE)
        item = index_dtypes[gl_type].itemsize
        if offset % item:
            return self._record(E.INVALID_OPERATION)
        elements = self._bindings[E.ELEMENT_ARRAY_BUFFER]
        if elements is None or offset + count * item > len(elements.data):
            return self._record(E.INVALID_OPERATION)
        program = self._draw_program()
        if program is None:
            return None
        if count > MAX_DRAW_VERTICES:
            return self._record(E.OUT_OF_MEMORY)
        relative, lo, hi = self._element_stream(elements, index_dtypes[gl_type], gl_type, offset, count)
        if not self._attribs_cover(program, hi + 1, instances) or count == 0 or instances == 0:
            return None
        return self._draw(program, mode, lo, hi - lo + 1, relative, instances)

    def _element_stream(self, elements: B.Buffer, dtype: np.dtype, gl_type: int, offset: int,
                        count: int) -> tuple[np.ndarray, int, int]:
        """The indices relative to their smallest (read-only int64), the smallest and the largest; decoded again
        only when the element buffer's store (its version) or the range read changed."""
        key = (elements, elements.version, gl_type, offset, count)
        cached = self._elements
        if cached is not None and cached[0] == key:
            return cached[1]
        indices = B.decode_indices(elements.data, dtype, offset, count)
        lo, hi = (int(indices.min()), int(indices.max())) if count else (0, -1)
        relative = indices - lo
        relative.flags.writeable = False
        self._elements = (key, (relative, lo, hi))
        return relative, lo, hi

    def _draw_program(self) -> Program | None:
        """The current program, or INVALID_OPERATION when there is none (or it no longer links)."""
        if self._program is None or not self._program.linked:
            self._record(E.INVALID_OPERATION)
            return None
        return self._program

    def _attribs_cover(self, program: Program, vertices: int, instances: int | None = None) -> bool:
        """WebGL 1.0 section 6.5: every enabled array needs a buffer, and those the program reads must
        hold ``vertices`` vertices (an instanced array: ceil(instances / divisor) elements); otherwise
        INVALID_OPERATION (never an out-of-bounds read). An instanced draw also needs one enabled array the
        program reads with divisor 0 (ANGLE_instanced_arrays in WebGL). A success is remembered for the same
        program, vertex state and counts."""
        key = (program, program.generation, self.vertex_key(), vertices, instances)
        if self._covered == key:
            return True
        used = set(program.attrib_locations.values())
        per_vertex = False
        for index, attrib in enumerate(self._attribs):
            if not attrib.enabled:
                continue
            if attrib.buffer is None:
                self._record(E.INVALID_OPERATION)
                return False
            elements = vertices if not attrib.divisor else -(-(instances or 1) // attrib.divisor)
            need = B.attrib_bytes_needed(attrib.size, attrib.type, attrib.stride, attrib.offset, elements)
            if index in used and need > len(attrib.buffer.data):
                self._record(E.INVALID_OPERATION)
                return False
            per_vertex |= index in used and attrib.divisor == 0
        if instances is not None and not per_vertex:
            self._record(E.INVALID_OPERATION)
            return False
        self._covered = key
        return True

    def _stencil_ok(self, state: RenderState, target: RenderTarget) -> bool:
        """WebGL's stencil rule (stencil.StencilCalls._stencil_faces_agree) for this snapshot and target's plane,
        remembered while both stay the same."""
        bits = 8 if target.has_stencil else 0
        if self._stencil_plan is not None and self._stencil_plan[0] is state and self._stencil_plan[1] == bits:
            return True
        if not self._stencil_faces_agree(bits):
            return False
        self._stencil_plan = (state, bits)
        return True

    def _vertex_rows(self, program: Program, first: int, count: int) -> dict[str, np.ndarray]:
        """Vertices first..first+count-1 of every attribute the program reads per vertex (divisor 0, or a
        disabled array's current value), remade only when the vertex state or the range changed."""
        key = (program, program.generation, self.vertex_key(), first, count)
        if self._rows is not None and self._rows[0] == key:
            return self._rows[1]
        assert program.vertex is not None
        attributes = program.vertex.attributes
        rows = {name: _attribute_rows(self._attribs[location], PER_VERTEX_WIDTHS[attributes[name]], first, count)
                for name, location in program.attrib_locations.items()
                if not (self._attribs[location].enabled and self._attribs[location].divisor)}
        self._rows = (key, rows)
        return rows

    def _uniform_table(self, program: Program) -> tuple[FrozenUniforms, bool]:
        """The program's uniform values as the pipeline gets them, a frozen copy (of read-only arrays: GLSL uniforms
        are read-only) remade only after a uniform set or a relink, and whether any of them is a sampler."""
        key = (program, program.generation, self.uniform_version)
        plan = self._uniform_plan
        if plan is not None and plan[0] == key:
            return plan[1]
        table = FrozenUniforms(program.uniform_values)   # linking and the setters store read-only arrays or scalars
        if plan is not None and plan[0][:2] == key[:2]:
            samplers = plan[1][1]  # the same link: the same uniform types
        else:
            samplers = any(t.kind == "sampler" for t in program.uniform_types.values())
        self._uniform_plan = (key, (table, samplers))
        return table, samplers

    def _draw(self, program: Program, mode: int, first: int, count: int, indices: np.ndarray,
              instances: int | None = None) -> None:
        """Decode vertices first..first+count-1 of every attribute the program reads and run the pipeline
        into the bound framebuffer (INVALID_FRAMEBUFFER_OPERATION if incomplete; WebGL's stencil rule), once
        per instance for an instanced draw (an array with divisor d gives every vertex its element i // d)."""
        assert program.vertex is not None
        target = self._bound_target()
        if target is None:
            return None
        state = self._render_state()
        if not self._stencil_ok(state, target):
            return None
        per_vertex = self._vertex_rows(program, first, count)
        uniforms, samplers = self._uniform_table(program)
        if samplers:  # textures.TextureCalls: units -> bound textures, looked up at every draw
            uniforms = dict(uniforms)
            if not self._sampler_uniforms(program, uniforms):
                return None
        pipeline = pipeline_module("tinygl.pipeline.draw")
        if self.pipeline is None:
            self.pipeline = pipeline.DrawContext(band_pool=self._band_pool())
        if instances is None and not target.samples:  # the common draw: one pass, one instance
            if not samplers and indices is self._sequence:   # drawArrays: the same call again skips to _run
                self._again = ((mode, first, count), program, (program.generation, program.linked, self.vertex_key()),
                               state, target, (program, per_vertex, indices))
            return self._run(program, per_vertex, uniforms, mode, indices, state, target)
        draw = pipeline.draw
        for instance in range(instances or 1):
            attributes = per_vertex
            if instances is not None:
                attributes = dict(per_vertex)
                for name, location in program.attrib_locations.items():
                    attrib = self._attribs[location]
                    if name not in attributes:  # instanced: this instance's element for every vertex
                        element = _attribute_rows(attrib, PER_VERTEX_WIDTHS[program.vertex.attributes[name]],
                                                  instance // attrib.divisor, 1)
                        attributes[name] = np.repeat(element, count, axis=0)
            try:
                for pass_target, pass_state in target.passes(state):  # once per sample (antialias)
                    draw(program, attributes, uniforms, mode, indices, pass_state, pass_target,
                         context=self.pipeline)
            except MemoryError:  # GL lets any command fail so; what was drawn before the failure stays drawn
                self._record(E.OUT_OF_MEMORY)
                return None
        return None

    def _run(self, program: Program, per_vertex: dict, uniforms: Any, mode: int, indices: np.ndarray,
             state: RenderState, target: RenderTarget) -> None:
        """One pass of the pipeline (OUT_OF_MEMORY if it runs out)."""
        try:
            pipeline_module("tinygl.pipeline.draw").draw(program, per_vertex, uniforms, mode, indices, state, target,
                                                         context=self.pipeline)
        except MemoryError:
            self._record(E.OUT_OF_MEMORY)
        return None


def _attribute_rows(attrib: VertexAttrib, width: int, first: int, count: int) -> np.ndarray:
    """Vertices first..first+count-1 of one attribute as a read-only (count, width) float64 array.

    The array is cached on the attribute and returned again while its source is unchanged: the
    buffer (and its version, bumped by bufferData / bufferSubData / deleteBuffer), the pointer's
    parameters, or for a disabled array its current value (by its bytes: -0.0 is not 0.0).
    Read-only, so neither the pipeline nor a shader can alter what later draws reuse.
    """
    if attrib.enabled:
        buffer = attrib.buffer
        assert buffer is not None
        key: tuple = (buffer, buffer.version, attrib.size, attrib.type, attrib.normalized, attrib.stride,
                      attrib.offset, width, first, count)
    else:
        current = np.array(attrib.current, dtype=np.float64)
        key = (None, current.tobytes(), width, count)
    if attrib.decoded is not None and attrib.decoded[0] == key:
        return attrib.decoded[1]
    if attrib.enabled:
        values = B.decode_attribute(buffer.data, attrib.size, attrib.type, attrib.normalized, attrib.stride,
                                    attrib.offset, first, count)
    else:
        values = np.repeat(current.reshape(1, 4), count, axis=0)
    rows = B.fill_to_width(values, width)
    rows.flags.writeable = False
    attrib.decoded = (key, rows)
    return rows
