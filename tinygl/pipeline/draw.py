"""One draw call through the whole pipeline: vertex -> assembly -> clip -> window -> raster -> fragment -> ops.

``draw`` is what gl.drawArrays/drawElements call after validating their arguments, with the context's
:class:`DrawContext` (what the pipeline keeps between one context's draws). Set its ``stage_times`` to a
dict to have each draw add its seconds per stage to it (for bench/ scripts); left at None, timing costs
nothing. A program whose fragment shader is compiled (tinygl.shaders.compiled) draws triangles through
the fused loop (tinygl.pipeline.fused); everything else takes the batch path.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from time import perf_counter
from typing import TYPE_CHECKING, Any

import numpy as np

from tinygl.pipeline import assemble as A
from tinygl.pipeline import fused
from tinygl.pipeline.band_threads import BandPool
from tinygl.pipeline.clip import Geometry, Viewport, clip_and_project
from tinygl.pipeline.fragment import shade_and_write
from tinygl.pipeline.ops import ops_codes
from tinygl.pipeline.raster import (Fragments, early_depth_plane, primitive_chunks, rasterize_lines,
                                   rasterize_points, rasterize_triangles)
from tinygl.core.state import FrozenUniforms, RenderState
from tinygl.core.targets import kernel_args
from tinygl.pipeline.vertex import (MAX_CLIP_COORD, VertexCache, compiled_table, is_frozen, kernel_primitives,
                                    primitive_rows, run_vertex_stage)

if TYPE_CHECKING:
    from tinygl.core.targets import RenderTarget
    from tinygl.gl.program import Program



@dataclass
class CompiledDraw:
    """What a draw of triangles by a program of compiled shaders derived from its inputs (fused.program_draw_args),
    reused while a draw comes with the very same ones: the program at the same link, the same mode, frozen primitive
    stream and frozen attribute arrays, the same state snapshot (never mutated) and target with the same planes,
    size, row order and colour bits. Only the uniforms are packed again."""

    program: Any
    generation: int
    mode: int
    indices: np.ndarray
    attributes: tuple        # the draw's (name, array) pairs
    state: RenderState
    target: Any
    target_size: tuple       # (width, height, flip_y, bits)
    module: Any
    layout: dict
    args: fused.ProgramDraw  # fused.program_draw_args'
    bands: BandPool | None   # the context's band threads when args are fused_draw.draw_banded's

    def fits(self, program: Program, attributes: dict, mode: int, indices: np.ndarray, state: RenderState,
             target: RenderTarget) -> bool:
        """True when a draw of these inputs would derive the same arguments."""
        if not (program is self.program and indices is self.indices and state is self.state and target is self.target
                and mode == self.mode and program.generation == self.generation
                and len(attributes) == len(self.attributes)):
            return False
        for name, array in self.attributes:
            if attributes.get(name) is not array:
                return False
        return _same_target(target, self.target_size, self.args.target)


def _same_target(target: RenderTarget, size: tuple, kargs: tuple) -> bool:
    """True while ``target`` has this (width, height, flip_y, bits) and the very planes of its kernel_args ``kargs``."""
    return ((target.width, target.height, target.flip_y, target.bits) == size and kargs[0] is target.color565
            and kargs[1] is target.color8 and kargs[2] is target.depth and kargs[3] is target.stencil)


@dataclass
class DrawContext:
    """Per-context pipeline state: the vertex stage's reuse cache, optional stage timing and band threads.

    ``stage_times``: accumulated seconds per stage ("assemble", "vertex", "clip", "raster", "fragment", "ops";
    the fused path's whole triangle loop is "fused") when a dict.
    """

    vertex_cache: VertexCache = field(default_factory=VertexCache)
    stage_times: dict[str, float] | None = None
    # Band threads for the fused path's triangles (tinygl.pipeline.band_threads), or None: one thread.
    band_pool: BandPool | None = None
    # The fused path's last (state, target, its size, row order and colour bits) and target_plan for them: reused while an equal state draws
    # into the same target (comparing two states costs a twentieth of building the plan).
    last_ops: tuple | None = None
    # The last draw's (mode, read-only indices, N) and its (kind, prims): the same stream assembles once.
    last_assembly: tuple | None = None
    # The last program's (program, link generation) and its (compiled vs?, compiled fs?, module, uniform layout).
    last_program: tuple | None = None
    # The last (frozen uniform table, layout) and its packed float64 array (compiled shaders), with the views of that
    # array the table's array values were written through (name -> view shaped as the value).
    last_packed: tuple | None = None
    # The last (viewport, sample offset, depth range) and its (clip.Viewport, clip planes float32, kernel params).
    last_viewport: tuple | None = None
    # The last draw of compiled shaders whose inputs were all frozen, as derived (a draw fitting it packs only uniforms).
    compiled_draw: CompiledDraw | None = None

    def assemble(self, mode: int, indices: np.ndarray, n: int) -> tuple[str, np.ndarray]:
        """assemble_primitives(mode, indices), checking (when a primitive is complete) every id lies in 0..n-1
        (ValueError if not);
        reused while the same read-only indices array comes back for the same mode and N."""
        last = self.last_assembly
        if last is not None and last[1] is indices and last[0] == mode and last[2] == n:
            return last[3]
        ids = np.asarray(indices, dtype=np.int64).reshape(-1)
        assembled = A.assemble_primitives(mode, ids)
        if assembled[1].shape[0]:
            lo, hi = int(ids.min()), int(ids.max())
            if lo < 0 or hi >= n:
                raise ValueError(f"draw: vertex ids must lie in 0..{n - 1}, got {lo}..{hi}")
        if isinstance(indices, np.ndarray) and not indices.flags.writeable:  # a writeable one may change
            self.last_assembly = (mode, indices, n, assembled)
        return assembled

    def program_info(self, program: Program) -> tuple[bool, bool, Any, dict | None]:
        """(vertex shader compiled?, fragment shader compiled?, the compiled module or None, uniform layout or
        None) of a linked program, found once per link."""
        last = self.last_program
        if last is not None and last[0] is program and last[1] == program.generation:
            return last[2]
        compiled_vs, compiled_fs = fused.is_compiled(program.vertex), fused.is_compiled(program.fragment)
        module = layout = None
        if compiled_vs or compiled_fs:
            module = fused.program_module(program)
            layout = fused.uniform_layout(program.uniform_types)
        info = (compiled_vs, compiled_fs, module, layout)
        self.last_program = (program, program.generation, info)
        return info

    def packed_uniforms(self, layout: dict, uniforms: dict) -> np.ndarray:
        """fused.pack_uniforms(layout, uniforms), reused while the same FrozenUniforms table comes back; a new table
        of the same layout is written into the previous packing (only the values that are new objects), which it
        then is: a packing holds the last table's values (draws use it during their call only)."""
        last = self.last_packed
        if last is not None and last[0] is uniforms and last[1] is layout:
            return last[2]
        if type(uniforms) is not FrozenUniforms or not uniforms.keys() >= layout.keys():
            return fused.pack_uniforms(layout, uniforms)
        views: dict[str, np.ndarray] = {}
        if last is not None and last[1] is layout:  # packed before, so it has no samplers
            views = last[3]
            packed = _pack_coerced(layout, uniforms, (last[0], last[2]), views)
        elif any(gtype.kind == "sampler" for _, gtype in layout.values()):   # samplers: their textures
            return fused.pack_uniforms(layout, uniforms)
        else:
            packed = _pack_coerced(layout, uniforms, None, views)
        self.last_packed = (uniforms, layout, packed, views)
        return packed

    def viewport(self, state: RenderState) -> Viewport:
        """clip.Viewport.from_state of the state's viewport moved by -sample_offset (an antialiased sample's pass)
        and its depth range, reused while all three are equal."""
        return self._viewport_plan(state)[0]

    def clip_inputs(self, state: RenderState) -> tuple[np.ndarray, tuple]:
        """(the viewport's clip planes as float32, its kernel_params): what clipping in the fused call reads."""
        return self._viewport_plan(state)[1:]

    def _viewport_plan(self, state: RenderState) -> tuple[Viewport, np.ndarray, tuple]:
        key = (state.viewport, state.sample_offset, state.depth_range)
        last = self.last_viewport
        if last is not None and last[0] == key:
            return last[1]
        (vx, vy, vw, vh), (dx, dy) = state.viewport, state.sample_offset
        viewport = Viewport.from_state((vx - dx, vy - dy, vw, vh), state.depth_range)
        plan = (viewport, viewport.clip_planes().astype(np.float32), viewport.kernel_params())
        self.last_viewport = (key, plan)
        return plan

    def target_plan(self, state: RenderState, target: RenderTarget) -> tuple:
        """(ops.ops_codes(state, target), fused.triangle_params(state, target), core.targets.kernel_args(target)),
        reused from the previous draw while an equal state draws into the same target, with the same planes
        (the very arrays), size, row order and colour bits."""
        last = self.last_ops
        if (last is not None and last[1] is target and (last[0] is state or last[0] == state)
                and _same_target(target, last[2], last[3][2])):
            if last[0] is not state:  # an equal snapshot: the next draw of it is found by identity
                self.last_ops = (state, *last[1:])
            return last[3]
        plan = (ops_codes(state, target), fused.triangle_params(state, target), kernel_args(target))
        self.last_ops = (state, target, (target.width, target.height, target.flip_y, target.bits), plan)
        return plan


def _pack_coerced(layout: dict, uniforms: FrozenUniforms, previous: tuple[FrozenUniforms, np.ndarray] | None = None,
                  views: dict[str, np.ndarray] | None = None) -> np.ndarray:
    """fused.pack_uniforms for a table the context made: its values are already in the form GLSLType.coerce
    gives (floats, ints, bools, arrays of the uniform's shape), so they go in without coercing again. With
    ``previous`` (an earlier table of this layout and its packing), that packing with only the values that are not
    the very objects of the earlier table written into it (the context's tables never change). ``views`` (kept
    with that packing) holds a view of it per array value, shaped as the value: writing one is a single copy."""
    if previous is None:
        out = np.zeros(max(sum(gtype.components for _, gtype in layout.values()), 1), np.float64)
    else:
        out = previous[1]
    for name, (offset, gtype) in layout.items():
        value = uniforms[name]
        if previous is not None and previous[0].get(name, out) is value:
            continue
        if gtype.components == 1 and not isinstance(value, np.ndarray):
            out[offset] = value
            continue
        shape = value.shape if type(value) is np.ndarray else np.shape(value)
        view = None if views is None else views.get(name)
        if view is None or view.shape != shape:
            view = out[offset:offset + gtype.components].reshape(shape)
            if views is not None:
                views[name] = view
        view[...] = value
    return out


def _vertex_count(attributes: dict[str, np.ndarray], indices: np.ndarray) -> int:
    """N: the attribute arrays' length, or (no attributes) one past the largest vertex id used."""
    for arr in attributes.values():
        return int(arr.shape[0]) if isinstance(arr, np.ndarray) else len(arr)
    return int(indices.max()) + 1 if indices.size else 0


def draw(program: Program, attributes: dict[str, np.ndarray], uniforms: dict, mode: int, indices: np.ndarray,
         state: RenderState, fb: RenderTarget, context: DrawContext | None = None) -> None:
    """Render ``indices`` (vertex ids into ``attributes``, in draw order) as primitives of ``mode`` into ``fb``.

    ``context`` is the calling GL context's DrawContext (a fresh one, remembering nothing, when None).
    """
    context = DrawContext() if context is None else context
    times = context.stage_times
    clock = perf_counter() if times is not None else 0.0
    plan = context.compiled_draw
    if plan is not None and plan.fits(program, attributes, mode, indices, state, fb):
        nan_colors = fused.draw_program(plan.module, context.packed_uniforms(plan.layout, uniforms), plan.args,
                                        plan.bands)
        if times is not None:
            times["fused"] = times.get("fused", 0.0) + (perf_counter() - clock)
        if nan_colors:
            raise program.fragment.nan_error(nan_colors)
        return

    def lap(stage: str) -> None:
        nonlocal clock
        if times is not None:
            now = perf_counter()
            times[stage] = times.get(stage, 0.0) + (now - clock)
            clock = now

    def add(stage: str, seconds: float) -> None:
        times[stage] = times.get(stage, 0.0) + seconds

    vx, vy, vw, vh = state.viewport
    if vw <= 0 or vh <= 0 or fb.width <= 0 or fb.height <= 0:
        return
    n = _vertex_count(attributes, indices)
    kind, prims = context.assemble(mode, indices, n)
    if prims.shape[0] == 0:
        return
    compiled_vs, compiled_fs, module, layout = context.program_info(program)
    uarr = context.packed_uniforms(layout, uniforms) if layout is not None else None
    lap("assemble")
    bands = context.band_pool
    if bands is not None:   # the rows it would split: the clip rectangle's (fused.triangle_params)
        clip = context.target_plan(state, fb)[1][0]
        if not bands.may_split(int(clip[3] - clip[1])):
            bands = None
    if compiled_vs and compiled_fs and kind == A.TRIANGLES:   # the draw is one compiled call (its bands inside it)
        table, row = compiled_table(program, attributes, n, context.vertex_cache)
        tris = kernel_primitives(row, prims, context.vertex_cache)
        args = fused.program_draw_args(module, table, tris, sum(w for _, w in program.varying_layout),
                                       context.target_plan(state, fb), context.clip_inputs(state), MAX_CLIP_COORD,
                                       bands)
        if is_frozen(indices) and all(is_frozen(a) for a in attributes.values()):
            context.compiled_draw = CompiledDraw(program, program.generation, mode, indices, tuple(attributes.items()),
                                                 state, fb, (fb.width, fb.height, fb.flip_y, fb.bits), module, layout,
                                                 args, bands)
        lap("vertex")
        nan_colors = fused.draw_program(module, uarr, args, bands)
        lap("fused")
        if nan_colors:
            raise program.fragment.nan_error(nan_colors)
        return
    viewport = context.viewport(state)
    verts = run_vertex_stage(program, attributes, uniforms, n, context.vertex_cache,
                             (module, uarr) if compiled_vs else None, viewport)
    prims = primitive_rows(verts.row, prims, context.vertex_cache)
    if not verts.all_valid:
        prims = A.drop_invalid(prims, verts.valid)
    lap("vertex")
    if prims.shape[0] == 0:
        return
    if compiled_fs and kind == A.TRIANGLES:   # a batch vertex shader: clipped here, then fused
        geo = clip_and_project(kind, verts.position, verts.varyings, prims, viewport)
        lap("clip")
        nan_colors = fused.draw_triangles(module, geo.win, geo.inv_w, geo.prims, geo.varyings, uarr,
                                          context.target_plan(state, fb), bands)
        lap("fused")
        if nan_colors:
            raise program.fragment.nan_error(nan_colors)
        return
    geo = clip_and_project(kind, verts.position, verts.varyings, prims, viewport, verts.projected)
    lap("clip")
    if geo.prims.shape[0] == 0:
        return
    hinted = _with_discard_hint(state, program)
    # Bounded memory: primitives in chunks of at most FRAGMENT_BUDGET estimated fragments, each rasterized,
    # shaded and written before the next (in primitive order, so every later fragment sees earlier writes).
    for lo, hi in primitive_chunks(kind, geo.win, geo.prims, verts.point_size, fb.width, fb.height):
        chunk = replace(geo, prims=geo.prims[lo:hi])
        frags = _rasterize(kind, chunk, verts.point_size, hinted, fb, program.needs_quads)
        lap("raster")
        if frags.x.shape[0]:
            shade_and_write(program, uniforms, chunk.varyings, chunk.prims, frags, state, fb,
                            add if times is not None else None)
        del frags  # frees the rasterizer's pooled buffers for the next chunk
        if times is not None:
            clock = perf_counter()  # shade_and_write timed its own stages


def _with_discard_hint(state: RenderState, program: Program) -> RenderState:
    """state with fragment_never_discards True exactly when the program's fragment shader cannot discard.

    The hint lets the rasterizer run the exact depth test (writes included, on a private copy of the depth
    buffer) before shading, so hidden fragments are never shaded; with a shader that may discard it would
    be wrong (a discarded fragment must not write depth), so it is also cleared if a caller set it.
    """
    never = not program.may_discard
    return state if state.fragment_never_discards == never else replace(state, fragment_never_discards=never)


def _rasterize(kind: str, geo: Geometry, point_size: np.ndarray | None, state: RenderState,
               fb: RenderTarget, quads: bool) -> Fragments:
    """Gather window coordinates per primitive and call the matching rasterizer.

    The depth buffer goes along as ``early_depth`` so the rasterizer can drop fragments certain to
    fail the depth test before they are shaded (it decides when that is safe).
    """
    early = early_depth_plane(state, fb)
    if kind == A.TRIANGLES:
        return rasterize_triangles(np.take(geo.win, geo.prims, axis=0), np.take(geo.inv_w, geo.prims), state,
                                   fb.width, fb.height, early, quads=quads)
    if kind == A.LINES:
        return rasterize_lines(np.take(geo.win, geo.prims, axis=0), np.take(geo.inv_w, geo.prims), state,
                               fb.width, fb.height, early, quads=quads)
    ids = geo.prims[:, 0]
    size = np.ones(ids.shape[0]) if point_size is None else point_size[ids]   # gl_PointSize defaults to 1
    return rasterize_points(geo.win[ids], geo.inv_w[ids], size, state, fb.width, fb.height, early, quads=quads)
