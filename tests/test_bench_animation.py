"""bench/animation.py draws the frames the harness draws: an animated program's loop (state set once, per frame the
changed uniforms, clear and draw) gives every frame byte for byte as a full render of the scene does, on tinygl
(its compiled and batch forms) and on llvmpipe, so bench/raster.py --model times the same frames."""
from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from reference import compiled_scenes as C
from reference import llvmpipe
from reference import scenes as S

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench"))
import animation as A  # noqa: E402 - bench/animation.py

ANGLES = (0.0, 7.0, 40.0, 95.0)


def _frames(make) -> list[S.Scene]:
    return [make(a) for a in ANGLES]


def _indexed(scene: S.Scene) -> S.Scene:
    """The scene with its draw as drawElements of 0..n-1."""
    clear, draw = scene.steps
    return replace(scene, steps=[clear, replace(draw, indices=np.arange(draw.vertex_count(), dtype=np.uint16))])


SCENES = {
    "cube 16x16": lambda a: S.cube_scene("cube", 16, 16, a),
    "cube 16x16, drawElements": lambda a: _indexed(S.cube_scene("cube", 16, 16, a)),
    "sphere 48x32, far": lambda a: S.sphere_scene("sphere", 48, 32, 3, a, cull=True, distance=6.0),
}


@pytest.mark.parametrize("form", ["batch", "compiled"])
@pytest.mark.parametrize("name", list(SCENES))
def test_tinygl_animation_draws_the_scenes_frames(form: str, name: str) -> None:
    scenes = _frames(SCENES[name])
    if form == "compiled":
        scenes = [C.compiled_twin(s) for s in scenes]
    animation = A.TinyglAnimation(S.TinyglRenderer(), scenes)
    harness = S.TinyglRenderer()
    frames = [animation.frame(i).copy() for i in range(len(scenes))]
    for i in (2, 0, 3, 1):  # out of order too: each frame sets what it changes from any other
        expected = harness.render(scenes[i])
        assert np.array_equal(animation.frame(i), expected), f"frame {i}"
        assert np.array_equal(frames[i], expected), f"frame {i}, first pass"
    assert len({f.tobytes() for f in frames}) == len(frames)   # the frames differ: the uniforms were set


@pytest.mark.parametrize("name", ["sphere 48x32, far", "cube 16x16, drawElements"])
def test_llvmpipe_animation_draws_the_scenes_frames(name: str) -> None:
    ref = llvmpipe.required()
    scenes = _frames(SCENES[name])
    animation = A.LlvmpipeAnimation(ref, scenes)
    try:
        frames = [animation.frame(i) for i in range(len(scenes))]
    finally:
        animation.release()
    for i, frame in enumerate(frames):
        assert np.array_equal(frame, ref.render(scenes[i])), f"frame {i}"
    assert len({f.tobytes() for f in frames}) == len(frames)


def test_an_animation_refuses_frames_that_differ_in_more_than_uniforms() -> None:
    scenes = [S.cube_scene("cube", 16, 16, 0.0), S.sphere_scene("sphere", 16, 16, 2, 0.0)]
    with pytest.raises(ValueError, match="uniforms only"):
        A.TinyglAnimation(S.TinyglRenderer(), scenes)
