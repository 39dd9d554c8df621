"""Conformance: the same scenes through tinygl and through Mesa's llvmpipe (moderngl, headless EGL).

The contract: with dithering off, both renderings agree exactly in coverage
(the set of pixels differing from the clear colour) and within one RGB565 step per channel in
colour. A failing scene writes tinygl's image, llvmpipe's and a diff (red: coverage differs,
yellow: colour off by more than one step) to tests/_failures/ and names the first differing pixel.

Only pixels GL itself leaves to the implementation are exempt, each computed independently in float64
or exact arithmetic (tests/reference/): pixels where the two nearest surfaces' depths differ by less
than two 16-bit steps; and on lines, pixels where llvmpipe departs from the exact diamond-exit rule
(GL's relaxed line rules allow it; tinygl is held to those rules separately). Depth buffers are
compared too, within one step, except under polygon offset units (r differs: 1/65535 vs 2/65535).
Near/far clipping is compared exactly: tinygl clips in float32 in Mesa's order (clip.py), so even
clipped vertices snap as llvmpipe's do (GL itself would allow them to differ by a rounding).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, seed, settings
from hypothesis import strategies as st
from reference import llvmpipe
from reference import scenes as S
from reference.compiled_scenes import compiled_scenes
from reference.diamond_exit import diamond_exit, relaxed_rule_violations

from tinygl.color import to_image
from tinygl.core import enums as E

FAILURE_DIR = Path(__file__).parent / "_failures"
TOLERANCE = 1  # RGB565 steps per channel


@pytest.fixture(scope="module")
def ref() -> llvmpipe.Llvmpipe:
    return llvmpipe.required()


@pytest.fixture(scope="module")
def tiny() -> S.TinyglRenderer:
    return S.TinyglRenderer()


def _clear565(scene: S.Scene) -> int:
    """The scene's first clear colour in RGB565 (round(c * 255), then exact rounding to 5/6/5 bits)."""
    rgba8 = np.round(np.clip(np.array(scene.steps[0].color), 0, 1) * 255).astype(np.uint8)
    return int(llvmpipe.rgba8_to_rgb565(rgba8))


def _channels(fb: np.ndarray) -> np.ndarray:
    fb = fb.astype(np.int32)
    return np.stack([fb >> 11, (fb >> 5) & 63, fb & 31], axis=-1)


def _describe(fb: np.ndarray, row: int, col: int) -> str:
    r, g, b = _channels(fb)[row, col]
    return f"{fb[row, col]:#06x} (r5={r}, g6={g}, b5={b})"


def _write_failure(name: str, got: np.ndarray, expected: np.ndarray, coverage: np.ndarray,
                   colour: np.ndarray) -> None:
    FAILURE_DIR.mkdir(exist_ok=True)
    to_image(got, zoom=2).save(FAILURE_DIR / f"conformance-{name}-tinygl.png")
    to_image(expected, zoom=2).save(FAILURE_DIR / f"conformance-{name}-llvmpipe.png")
    diff = np.where(coverage, np.uint16(0xF800), np.where(colour, np.uint16(0xFFE0), (expected >> 2) & 0x39E7))
    to_image(diff.astype(np.uint16), zoom=2).save(FAILURE_DIR / f"conformance-{name}-diff.png")


def _pixel_set(mask: np.ndarray) -> set[tuple[int, int]]:
    """Window (x, y) of the True pixels of an (H, W) mask whose row 0 is the top."""
    h = mask.shape[0]
    return {(int(c), h - 1 - int(r)) for r, c in np.argwhere(mask)}


def _mask(pixels: set[tuple[int, int]], width: int, height: int) -> np.ndarray:
    out = np.zeros((height, width), dtype=bool)
    for x, y in pixels:
        if 0 <= x < width and 0 <= y < height:
            out[height - 1 - y, x] = True
    return out


def _llvmpipe_line_quirks(scene: S.Scene, covered: np.ndarray) -> np.ndarray:
    """Pixels where llvmpipe's lines depart from the exact diamond-exit rule (which GL's relaxed rules allow)."""
    exact = set().union(*(diamond_exit(a, b) for a, b in scene.segments))
    return _mask(_pixel_set(covered) ^ exact, scene.width, scene.height)


def assert_conforms(scene: S.Scene, got: np.ndarray, expected: np.ndarray, check_coverage: bool = True) -> None:
    """Coverage equal, colour within TOLERANCE steps; otherwise write images and name the first bad pixel.

    ``check_coverage=False`` compares colour only, for scenes whose drawn pixels may equal the clear colour.
    """
    assert got.shape == expected.shape == (scene.height, scene.width), (got.shape, expected.shape)
    clear = _clear565(scene)
    coverage = ((got != clear) != (expected != clear)) & check_coverage
    colour = (np.abs(_channels(got) - _channels(expected)) > TOLERANCE).any(axis=-1) & ~coverage
    exempt = np.zeros_like(coverage) if scene.exempt is None else scene.exempt.copy()
    if scene.segments is not None:
        exempt |= _llvmpipe_line_quirks(scene, expected != clear)
    coverage &= ~exempt
    colour &= ~exempt
    bad = coverage | colour
    if not bad.any():
        for stale in FAILURE_DIR.glob(f"conformance-{scene.name}-*.png"):
            stale.unlink()
        return
    _write_failure(scene.name, got, expected, coverage, colour)
    row, col = (int(v) for v in np.argwhere(bad)[0])
    what = "coverage" if coverage[row, col] else "colour"
    raise AssertionError(
        f"{scene.name}: {int(coverage.sum())} pixels differ in coverage, {int(colour.sum())} in colour "
        f"(> {TOLERANCE} RGB565 step); first ({what}) at window x={col}, y={scene.height - 1 - row} "
        f"(row {row} from top): llvmpipe {_describe(expected, row, col)}, tinygl {_describe(got, row, col)}"
        f"{'; ' + scene.note if scene.note else ''}; images in {FAILURE_DIR}")


SCENES = {s.name: s for s in S.conformance_scenes()}


@pytest.mark.parametrize("name", list(SCENES))
def test_scene_matches_llvmpipe(name: str, ref: llvmpipe.Llvmpipe, tiny: S.TinyglRenderer) -> None:
    scene = SCENES[name]
    expected = ref.render(scene)
    assert (expected != _clear565(scene)).any() or name.startswith(("cull_front_and_back", "depth_NEVER")), \
        f"{name}: llvmpipe drew nothing — the scene is broken"
    assert_conforms(scene, tiny.render(scene), expected)


COMPILED_SCENES = {s.name: s for s in compiled_scenes()}


@pytest.mark.parametrize("name", list(COMPILED_SCENES))
def test_compiled_form_scene_matches_llvmpipe(name: str, ref: llvmpipe.Llvmpipe, tiny: S.TinyglRenderer) -> None:
    """The same scenes with their shaders in the compiled form (the fused path for triangles)."""
    scene = COMPILED_SCENES[name]
    assert_conforms(scene, tiny.render(scene), ref.render(scene))


def _grid_coordinate(lo: float, hi: float) -> st.SearchStrategy[float]:
    """A window coordinate on the 1/256-pixel snap grid, or 0.3 grid steps off it (never near a rounding tie)."""
    return st.tuples(st.integers(int(lo * 256), int(hi * 256)), st.sampled_from([0.0, 0.3, -0.3])).map(
        lambda t: (t[0] + t[1]) / 256.0)


_vertex = st.tuples(_grid_coordinate(-12, S.W + 12), _grid_coordinate(-12, S.H + 12))
_small_offset = st.tuples(_grid_coordinate(-9, 9), _grid_coordinate(-9, 9))
_colour = st.tuples(*(st.floats(0.15, 1.0),) * 3)


@st.composite
def _triangle(draw: st.DrawFn) -> list[tuple[float, float]]:
    """Either three free vertices, or a small/thin triangle around one vertex (where fill-rule cases cluster)."""
    a = draw(_vertex)
    if draw(st.booleans()):
        return [a, draw(_vertex), draw(_vertex)]
    return [a] + [(a[0] + dx, a[1] + dy) for dx, dy in (draw(_small_offset), draw(_small_offset))]


@seed(20261213)
@settings(max_examples=50, derandomize=True, database=None)
@given(xy=_triangle(), colors=st.tuples(_colour, _colour, _colour))
def test_random_triangles_match_llvmpipe(xy, colors, ref, tiny) -> None:
    scene = S.random_triangle_scene(xy, list(colors))
    scene.note = f"vertices {xy}"
    assert_conforms(scene, tiny.render(scene), ref.render(scene))


def test_read_pixels_orientation_matches_llvmpipe(ref: llvmpipe.Llvmpipe, tiny: S.TinyglRenderer) -> None:
    """readPixels of a window rectangle (bottom-left origin, rows bottom to top) agrees with llvmpipe's."""
    scene = SCENES["scissor_draw"]
    ref.render(scene)  # leaves the scene in llvmpipe's bound framebuffer
    x, y, w, h = 13, 29, 61, 40
    expected = llvmpipe.rgba8_to_rgb565(ref.read_pixels(x, y, w, h))
    gl = tiny.render_context(scene)
    got = llvmpipe.rgba8_to_rgb565(np.asarray(gl.readPixels(x, y, w, h, E.RGBA, E.UNSIGNED_BYTE)).reshape(h, w, 4))
    # Rows of both are window rows y..y+h-1, bottom first; present them top-down for the shared checker.
    sub = S.Scene("read_pixels", w, h, scene.steps)
    assert (expected != _clear565(scene)).any() and (expected == _clear565(scene)).any()
    assert_conforms(sub, got[::-1], expected[::-1])


_quarter = st.integers(8, 4 * (S.W - 2)).map(lambda k: k / 4.0)  # quarter pixels: diamond boundaries and centres
_on_panel = st.tuples(st.one_of(_quarter, _grid_coordinate(2, S.W - 2)),
                      st.one_of(_quarter.filter(lambda v: v < S.H - 2), _grid_coordinate(2, S.H - 2)))


@st.composite
def _segment(draw: st.DrawFn) -> tuple[tuple[float, float], tuple[float, float]]:
    """A segment inside the panel, at least half a pixel long: free, or short (where the end rules dominate).

    Shorter ones are left out: a pixel centre beyond such a segment's end extrapolates its colour with
    t ~ 1 / length, so float32 (llvmpipe) and float64 (tinygl) round far-off values differently.
    """
    a = draw(_on_panel)
    if draw(st.booleans()):
        b = draw(_on_panel)
    else:
        dx, dy = draw(_small_offset)
        b = (min(max(a[0] + dx, 2.0), S.W - 2.0), min(max(a[1] + dy, 2.0), S.H - 2.0))
    assume(np.hypot(b[0] - a[0], b[1] - a[1]) >= 0.5)
    return a, b


@seed(20261214)
@settings(max_examples=50, derandomize=True, database=None)
@given(seg=_segment())
def test_random_lines_match_llvmpipe(seg, ref, tiny) -> None:
    """Coverage and colour as llvmpipe, except where llvmpipe departs from the exact diamond-exit rule."""
    scene = S.line_scene("random_line", list(seg), [(1.0, 0.5, 0.2, 1.0), (0.2, 0.6, 1.0, 1.0)], E.LINES)
    scene.note = f"segment {seg}; {scene.note}"
    assert_conforms(scene, tiny.render(scene), ref.render(scene))


@seed(20261215)
@settings(max_examples=50, derandomize=True, database=None)
@given(seg=_segment())
def test_random_lines_obey_relaxed_diamond_exit_rules(seg, tiny) -> None:
    """What GL pins for any line algorithm (ES 2.0 3.4.1 rules 1-3), against the exact diamond-exit rule."""
    scene = S.line_scene("random_line", list(seg), (1.0, 1.0, 1.0, 1.0), E.LINES)
    got = _pixel_set(tiny.render(scene) != 0)
    assert relaxed_rule_violations(seg[0], seg[1], got) == [], f"segment {seg}: {sorted(got)}"


@seed(20261216)
@settings(max_examples=30, derandomize=True, database=None)
@given(xy=st.lists(_vertex, min_size=1, max_size=6), size=st.sampled_from([1.0, 1.5, 2.0, 3.0, 4.0, 5.5, 8.0, 13.0]))
def test_random_points_match_llvmpipe(xy, size, ref, tiny) -> None:
    """Points (size x size squares around the vertex, gl_PointCoord across them) as llvmpipe draws them."""
    draw = S.win_draw(xy, (1.0, 1.0, 1.0, 1.0), E.POINTS, shaders=S.POINT_COORD, uniforms={"pointSize": size})
    scene = S.Scene("random_points", S.W, S.H, [S.Clear(S.BLACK), draw], note=f"points {xy} size {size}")
    assert_conforms(scene, tiny.render(scene), ref.render(scene))


def test_diamond_exit_reference_by_hand() -> None:
    """The spec reference itself, on cases worked by hand (start pixel drawn, end pixel not; eps tie-break)."""
    assert diamond_exit((10.5, 10.5), (20.5, 10.5)) == {(x, 10) for x in range(10, 20)}
    assert diamond_exit((20.5, 10.5), (10.5, 10.5)) == {(x, 10) for x in range(11, 21)}
    assert diamond_exit((10.5, 20.5), (10.5, 10.5)) == {(10, y) for y in range(11, 21)}
    # The end (51.75, 50.25) lies on the boundary of (51, 50)'s diamond; moved by -eps it is inside: not drawn.
    assert diamond_exit((50.25, 50.75), (51.75, 50.25)) == {(50, 50)}
    # y = 40.0 runs along pixel boundaries: the -eps**2 shift puts it in row 39.
    assert diamond_exit((12.25, 40.0), (15.75, 40.0)) == {(12, 39), (13, 39), (14, 39), (15, 39)}
    assert relaxed_rule_violations((10.5, 10.5), (20.5, 10.5), {(x, 10) for x in range(10, 21)}) == []
    assert relaxed_rule_violations((10.5, 10.5), (20.5, 10.5), {(x, 10) for x in range(10, 22)}) != []
    assert relaxed_rule_violations((10.5, 10.5), (20.5, 10.5), {(x, 10) for x in range(10, 20)} | {(12, 12)}) != []
    assert relaxed_rule_violations((10.5, 10.5), (20.5, 10.5), {(x, 10) for x in range(10, 19)} | {(19, 11)}) == []
    assert relaxed_rule_violations((10.5, 10.5), (20.5, 10.5), {(x, 10) for x in range(10, 19)} | {(18, 11)}) != []


def test_reference_is_llvmpipe_with_16_bit_depth(ref: llvmpipe.Llvmpipe) -> None:
    ref.target(S.W, S.H)
    assert "llvmpipe" in ref.renderer
    assert ref.depth_bits == 16


def test_reference_rgb565_rounding_by_hand() -> None:
    rgba = np.array([[255, 255, 255, 255], [4, 2, 4, 0], [5, 3, 5, 0], [132, 130, 132, 255]], dtype=np.uint8)
    # r5 = round(r8 * 31 / 255): 4 -> 0, 5 -> 1; g6: 2 -> 0, 3 -> 1; 132 -> 16, 130 -> 32
    assert llvmpipe.rgba8_to_rgb565(rgba).tolist() == [0xFFFF, 0x0000, 0x0821, 0x8410]


def test_reference_frame_has_row_0_at_the_top(ref: llvmpipe.Llvmpipe) -> None:
    """A band drawn at window y 120..128 (the top of a 128-row panel) lands in rows 0..7 of the frame."""
    band = S.win_draw([(0, 120), (S.W, 120), (S.W, S.H), (0, 120), (S.W, S.H), (0, S.H)], (1.0, 1.0, 1.0, 1.0))
    frame = ref.render(S.Scene("band", S.W, S.H, [S.Clear(S.BLACK), band]))
    assert (frame[:8] == 0xFFFF).all() and (frame[8:] == 0).all()


_eye_xyz = st.tuples(st.integers(-300, 300), st.integers(-250, 250), st.integers(-1200, 150)).map(
    lambda t: (t[0] / 100.0, t[1] / 100.0, t[2] / 100.0))


@seed(20261217)
@settings(max_examples=30, derandomize=True, database=None)
@given(tri=st.tuples(_eye_xyz, _eye_xyz, _eye_xyz), colors=st.tuples(_colour, _colour, _colour))
def test_random_perspective_triangles_match_llvmpipe(tri, colors, ref, tiny) -> None:
    """Eye-space triangles under a perspective matrix: near/far clipping, perspective-correct colour, facing."""
    proj = S.perspective(70.0, S.W / S.H, 0.5, 9.0)
    pos = S.f32([(*p, 1.0) for p in tri])
    draw = S.Draw(S.FACING, {"vPosition": pos, "vColor": S.f32([(*c, 1.0) for c in colors])}, E.TRIANGLES,
                  {"mvp": proj, "pointSize": 1.0})
    scene = S.Scene("random_perspective_triangle", S.W, S.H, [S.Clear(S.BLACK), draw],
                    note=f"eye-space vertices {tri}")
    assert_conforms(scene, tiny.render(scene), ref.render(scene))


DEPTH_SCENES = [name for name, s in SCENES.items()
                if any(not step.is_clear and E.DEPTH_TEST in step.state.enable for step in s.steps)]
# polygonOffset's unit r is implementation-defined (ES 2.0 3.5.2): tinygl's is 1/65535, llvmpipe's 2/65535.
OFFSET_UNITS = {"polygon_offset_units", "polygon_offset_away"}


@pytest.mark.parametrize("name", [n for n in DEPTH_SCENES if n not in OFFSET_UNITS])
def test_depth_buffer_matches_llvmpipe(name: str, ref: llvmpipe.Llvmpipe, tiny: S.TinyglRenderer) -> None:
    """The 16-bit depth buffers agree within one unit (depth ties, where either surface may win, exempt)."""
    scene = SCENES[name]
    ref.render(scene)
    expected = ref.read_depth(scene.width, scene.height).astype(np.int64)
    got = tiny.render_context(scene).default_framebuffer.depth.astype(np.int64)
    off = np.abs(got - expected) > 1
    if scene.exempt is not None:
        off &= ~scene.exempt
    if off.any():
        row, col = (int(v) for v in np.argwhere(off)[0])
        raise AssertionError(f"{name}: {int(off.sum())} depth values differ by more than 1 (max "
                             f"{int(np.abs(got - expected)[off].max())}); first at window x={col}, "
                             f"y={scene.height - 1 - row}: llvmpipe {expected[row, col]}, tinygl {got[row, col]}")


def test_polygon_offset_units_by_hand(tiny: S.TinyglRenderer) -> None:
    """polygonOffset(0, u) on a parallel triangle moves tinygl's stored depth by exactly u units of 1/65535."""
    tri = [(10.5, 10.25), (150.0, 30.75), (60.125, 120.0)]
    z = [-0.6, 0.4, 0.1]
    depth = S.State(enable=(E.DEPTH_TEST,), depth_func=E.ALWAYS)  # depth is written only with the test on
    plain = S.Scene("plain", S.W, S.H, [S.Clear(S.BLACK), S.win_draw(tri, (1, 1, 1, 1), z=z, state=depth)])
    base = tiny.render_context(plain).default_framebuffer.depth.astype(np.int64).copy()
    drawn = base != 0xFFFF
    for units in (-4.0, -1.0, 3.0):
        st_ = S.State(enable=(E.DEPTH_TEST, E.POLYGON_OFFSET_FILL), depth_func=E.ALWAYS, polygon_offset=(0.0, units))
        scene = S.Scene("offset", S.W, S.H, [S.Clear(S.BLACK), S.win_draw(tri, (1, 1, 1, 1), z=z, state=st_)])
        moved = tiny.render_context(scene).default_framebuffer.depth.astype(np.int64) - base
        assert drawn.sum() > 1000 and (moved[drawn] == units).all(), (units, np.unique(moved[drawn]))


_FACTORS = [E.ZERO, E.ONE, E.SRC_COLOR, E.ONE_MINUS_SRC_COLOR, E.DST_COLOR, E.ONE_MINUS_DST_COLOR, E.SRC_ALPHA,
            E.ONE_MINUS_SRC_ALPHA, E.DST_ALPHA, E.ONE_MINUS_DST_ALPHA, E.CONSTANT_COLOR, E.ONE_MINUS_CONSTANT_COLOR,
            E.CONSTANT_ALPHA, E.ONE_MINUS_CONSTANT_ALPHA]
_unit = st.integers(0, 20).map(lambda k: k / 20.0)
_rgba = st.tuples(_unit, _unit, _unit, _unit)


@seed(20261218)
@settings(max_examples=40, derandomize=True, database=None)
@given(src=st.sampled_from([*_FACTORS, E.SRC_ALPHA_SATURATE]), dst=st.sampled_from(_FACTORS),
       equation=st.sampled_from([E.FUNC_ADD, E.FUNC_SUBTRACT, E.FUNC_REVERSE_SUBTRACT]),
       colours=st.tuples(_rgba, _rgba, _rgba), constant=_rgba)
def test_random_blending_matches_llvmpipe(src, dst, equation, colours, constant, ref, tiny) -> None:
    """Every WebGL blend factor and equation over a Gouraud base (llvmpipe blends against RGB8, tinygl
    against its RGB565 pixels: one step of colour tolerance covers that)."""
    base = S.win_draw([(10, 10), (150, 20), (80, 120)], [(0.9, 0.3, 0.1, 1), (0.2, 0.8, 0.4, 1), (0.5, 0.5, 1, 1)])
    state = S.State(enable=(E.BLEND,), blend_func_separate=(src, dst, src, dst), blend_equation=equation,
                    blend_color=constant)
    over = S.win_draw([(20, 110), (40, 5), (155, 70)], colours, state=state)
    scene = S.Scene("random_blend", S.W, S.H, [S.Clear((0.1, 0.1, 0.1, 1.0)), base, over],
                    note=f"blendFunc({src:#x}, {dst:#x}) equation {equation:#x} colours {colours} constant {constant}")
    # colour only: a blend result may equal the clear colour in one renderer and be a step off in the other
    assert_conforms(scene, tiny.render(scene), ref.render(scene), check_coverage=False)


_rect = st.tuples(st.integers(-40, S.W - 10), st.integers(-40, S.H - 10), st.integers(1, S.W + 40),
                  st.integers(1, S.H + 40))
_ndc = st.integers(-1400, 1400).map(lambda k: k / 1000.0)


@seed(20261219)
@settings(max_examples=30, derandomize=True, database=None)
@given(viewport=_rect, scissor=st.one_of(st.none(), _rect), depth_range=st.tuples(_unit, _unit).map(sorted),
       tri=st.lists(st.tuples(_ndc, _ndc, _ndc), min_size=3, max_size=3),
       points=st.lists(st.tuples(_ndc, _ndc), min_size=1, max_size=4), size=st.sampled_from([1.0, 3.0, 6.5]))
def test_random_viewport_scissor_depth_range_match_llvmpipe(viewport, scissor, depth_range, tri, points, size,
                                                            ref, tiny) -> None:
    """Viewports partly off the panel, scissor boxes, depth ranges: a triangle (gl_FragCoord as colour) and
    points, whose fragments may fall outside the viewport (GL clips points by their centre only).
    WebGL 1 (6.12) refuses zNear > zFar, so depth ranges are ordered."""
    state = S.State(enable=(E.SCISSOR_TEST,) if scissor else (), viewport=viewport, scissor=scissor,
                    depth_range=depth_range)
    uniforms = {"mvp": S.IDENTITY, "pointSize": size, "size": np.array([S.W, S.H], dtype=np.float64)}
    t = S.Draw(S.FRAG_COORD, {"vPosition": S.f32(tri), "vColor": S.f32(np.ones((3, 4)))}, E.TRIANGLES, uniforms,
               state)
    p = S.Draw(S.COLOR, {"vPosition": S.f32(points), "vColor": S.f32(np.ones((len(points), 4)))}, E.POINTS, uniforms,
               state)
    scene = S.Scene("random_viewport", S.W, S.H, [S.Clear(S.BLACK), t, p],
                    note=f"viewport {viewport} scissor {scissor} depthRange {depth_range} triangle {tri} "
                         f"points {points}")
    assert_conforms(scene, tiny.render(scene), ref.render(scene))
