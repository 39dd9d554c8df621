"""A draw of compiled shaders in one compiled call (fused.draw_program) and the plan it keeps (draw.CompiledDraw):
frames equal the batch path's, and a plan is never stale.

The plan is the draw's arguments as derived from frozen inputs; a draw that differs in any input (uniforms, mode,
primitive stream, attribute arrays, state, target, its planes, the program) must draw what a fresh DrawContext
draws from the same inputs, and differ from the unchanged frame (or the case would prove nothing).
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from reference import compiled_scenes as CS
from reference import scenes as S

from tinygl.core import enums as E
from tinygl.core.state import RenderState
from tinygl.gl.framebuffer import Framebuffer
from tinygl.gl.program import Program
from tinygl.pipeline import draw as D

W, H = 20, 16


def frozen(a: np.ndarray) -> np.ndarray:
    """A read-only array owning its memory, as the context hands its attribute arrays and streams to the pipeline."""
    a = np.array(a)
    a.flags.writeable = False
    return a


def mvp(angle: float) -> np.ndarray:
    return frozen(S.perspective(60.0, W / H, 0.5, 10.0) @ S.translation(0, 0, -2.6) @ S.rotation((1.0, 0.7, 0.2), angle))


_POS3, _COL = S.cube()
POS = frozen(np.column_stack([_POS3, np.ones(36)]))     # the attribute rows as the context fills them: w = 1
COL = frozen(np.asarray(_COL, np.float64))
STATE = RenderState(viewport=(0, 0, W, H), depth_test=True, cull_face=True, dither=False)
PROGRAM = Program(CS.COLOR_COMPILED.vertex, CS.COLOR_COMPILED.fragment)


def draw(context: D.DrawContext | None, fb: Framebuffer | None = None, program: Program = PROGRAM,
         attributes: dict | None = None, uniforms: dict | None = None, mode: int = E.TRIANGLES,
         indices: np.ndarray | None = None, state: RenderState = STATE) -> np.ndarray:
    """The frame (colour and depth planes side by side) of one draw of the cube after clearing ``fb``."""
    fb = Framebuffer(W, H) if fb is None else fb
    fb.color565[...] = 0x0841
    fb.depth[...] = 0xFFFF
    D.draw(program, {"vPosition": POS, "vColor": COL} if attributes is None else attributes,
           {"mvp": mvp(40.0), "pointSize": 1.0} if uniforms is None else uniforms, mode,
           frozen(np.arange(36)) if indices is None else indices, state, fb, context)
    return np.concatenate([fb.color565, fb.depth], axis=1)


SEQUENCE = frozen(np.arange(36))
# Each change: the keyword arguments of draw() that differ from the unchanged draw.
CHANGES = {
    "uniforms": lambda: dict(uniforms={"mvp": mvp(75.0), "pointSize": 1.0}),
    "mode": lambda: dict(mode=E.TRIANGLE_STRIP, indices=SEQUENCE),
    "primitive stream": lambda: dict(indices=frozen(np.arange(36)[::-1].copy())),
    "attribute array": lambda: dict(attributes={"vPosition": POS, "vColor": frozen(COL[::-1])}),
    "state": lambda: dict(state=replace(STATE, cull_face_mode=E.FRONT)),
    "viewport": lambda: dict(state=replace(STATE, viewport=(3, 2, 12, 10))),
    "program": lambda: dict(program=Program(CS.TWINS[S.FRAG_COORD.name].vertex, CS.TWINS[S.FRAG_COORD.name].fragment),
                            uniforms={"mvp": mvp(40.0), "pointSize": 1.0, "size": (float(W), float(H))}),
}


@pytest.mark.parametrize("name", list(CHANGES))
def test_a_draw_with_one_input_changed_draws_like_a_fresh_context(name: str) -> None:
    context = D.DrawContext()
    fb = Framebuffer(W, H)
    unchanged = draw(context, fb, indices=SEQUENCE)
    plan = context.compiled_draw
    assert plan is not None
    np.testing.assert_array_equal(draw(context, fb, indices=SEQUENCE), unchanged)
    assert context.compiled_draw is plan                          # the unchanged draw used the plan
    kwargs = {"indices": SEQUENCE, **CHANGES[name]()}
    changed = draw(context, fb, **kwargs)
    expected = draw(D.DrawContext(), **kwargs)
    assert not np.array_equal(expected, unchanged), f"{name}: the change does not show, the case proves nothing"
    np.testing.assert_array_equal(changed, expected)
    np.testing.assert_array_equal(draw(context, fb, indices=SEQUENCE), unchanged)   # and back


def test_another_target_or_new_planes_are_drawn_into() -> None:
    """A plan holds its target's planes: another target, or the same target with a new depth plane, gets the
    frame (and the old planes are left alone)."""
    context = D.DrawContext()
    fb = Framebuffer(W, H)
    expected = draw(None)
    draw(context, fb, indices=SEQUENCE)
    old_depth = fb.depth
    fb.depth = np.full((H, W), 0xFFFF, np.uint16)
    old_depth[...] = 7
    np.testing.assert_array_equal(draw(context, fb, indices=SEQUENCE), expected)
    assert (old_depth == 7).all()
    np.testing.assert_array_equal(draw(context, Framebuffer(W, H), indices=SEQUENCE), expected)


def test_writable_inputs_changed_in_place_are_seen() -> None:
    """Arrays that are not frozen may change between draws: no plan is kept for them."""
    context = D.DrawContext()
    col = np.array(COL)
    indices = np.arange(36)
    first = draw(context, attributes={"vPosition": POS, "vColor": col}, indices=indices)
    assert context.compiled_draw is None
    col[:] = col[::-1].copy()
    indices[:] = indices[::-1].copy()
    second = draw(context, attributes={"vPosition": POS, "vColor": col}, indices=indices)
    assert not np.array_equal(first, second)
    np.testing.assert_array_equal(second, draw(None, attributes={"vPosition": POS, "vColor": frozen(col)},
                                               indices=frozen(indices)))


def awkward_frames() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(compiled, batch, compiled without the awkward vertices) frames of a cube near enough to be clipped, with
    vertices beyond float32, NaN and infinite."""
    pos = np.array(POS)
    pos[19, 0] = np.nan
    pos[31, 1] = np.inf
    pos[34, 2] = 4e38
    attributes = {"vPosition": frozen(pos), "vColor": COL}
    compiled = draw(D.DrawContext(), attributes=attributes, uniforms=NEAR)
    batch = draw(D.DrawContext(), program=Program(S.COLOR.vertex, S.COLOR.fragment), attributes=attributes,
                 uniforms=NEAR)
    return compiled, batch, draw(D.DrawContext(), uniforms=NEAR)


NEAR = {"mvp": frozen(S.perspective(60.0, W / H, 0.5, 10.0) @ S.translation(0.3, 0, -2.2)
                      @ S.rotation((1.0, 0.7, 0.2), 40.0)), "pointSize": 1.0}


def test_invalid_and_clipped_vertices_draw_the_batch_frame() -> None:
    """Vertices beyond float32, NaN and infinite drop their triangles, and vertices outside the clip volume are
    clipped, inside the one compiled call, as the batch path does it (the batch colour pair's frame)."""
    clip = POS @ NEAR["mvp"].T
    assert (np.abs(clip[:, :3]) > clip[:, 3:]).any()                 # some vertices are outside: clipping runs
    compiled, batch, whole = awkward_frames()
    np.testing.assert_array_equal(compiled, batch)
    assert not np.array_equal(compiled, whole)                      # the dropped triangles show
    assert (compiled[:, :W] != 0x0841).any()                        # and the rest is drawn


def test_the_same_frame_with_numba_disabled() -> None:
    """The one compiled call run as plain Python (NUMBA_DISABLE_JIT=1) draws the awkward frame bit for bit."""
    script = ("import json, sys; sys.path[:0] = ['tests']; import test_compiled_draw as T; "
              "print(json.dumps(T.awkward_frames()[0].tolist()))")
    out = subprocess.run([sys.executable, "-c", script], env={**os.environ, "NUMBA_DISABLE_JIT": "1"},
                         cwd=Path(__file__).resolve().parent.parent, capture_output=True, text=True, check=True).stdout
    np.testing.assert_array_equal(np.array(json.loads(out.splitlines()[-1]), np.uint16), awkward_frames()[0])
