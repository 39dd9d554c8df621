"""The fragment shader's ``discard`` declaration: enforced by run_fragment, and the early-depth hint draw() derives from it.

Expected frames are worked out by hand: 8x8 full-screen quads, red where the near quad stays, green where the far
quad shows through, pixel (x, y) of the checkerboard discarded when x + y is odd.
"""
import numpy as np
import pytest

from tinygl.core import enums as E
from tinygl.gl.framebuffer import Framebuffer
from tinygl.gl.program import FragmentBuiltins, Program, ShaderError, fragment_shader, vertex_shader
from tinygl.pipeline import draw as D
from tinygl.core.state import RenderState

N = 8
RED, GREEN = 0xF800, 0x07E0


@vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4"}, varyings={"fColor": "vec4"})
def vs(a, u):
    return a["vPosition"], {"fColor": a["vColor"]}


def near_checker(v, b):
    """Fragments of the near quad (window z < 0.4) on odd checkerboard squares."""
    x, y = np.floor(b.FragCoord[:, 0]), np.floor(b.FragCoord[:, 1])
    return (b.FragCoord[:, 2] < 0.4) & ((x + y) % 2 == 1)


@fragment_shader(varyings={"fColor": "vec4"}, discard=True)
def discarding(v, u, b):
    return v["fColor"], near_checker(v, b)


def counting(log):
    """A shader that cannot discard, logging how many fragments it shades."""
    @fragment_shader(varyings={"fColor": "vec4"})
    def fs(v, u, b):
        log.append(len(b.FragCoord))
        return v["fColor"]
    return fs


def two_quads():
    """One draw: a red full-screen quad at NDC z -0.5 (window 0.25), then a green one behind it at z 0 (0.5)."""
    corners = [(-1, -1), (1, -1), (1, 1), (-1, -1), (1, 1), (-1, 1)]
    pos = np.array([(x, y, z, 1.0) for z in (-0.5, 0.0) for x, y in corners])
    color = np.array([(1.0, 0, 0, 1)] * 6 + [(0, 1.0, 0, 1)] * 6)
    return {"vPosition": pos, "vColor": color}


def render(fs, never_discards=False):
    fb = Framebuffer(N, N)
    fb.depth[:] = 0xFFFF
    state = RenderState(viewport=(0, 0, N, N), dither=False, depth_test=True, depth_func=E.LESS,
                        fragment_never_discards=never_discards)
    D.draw(Program(vs, fs), two_quads(), {}, E.TRIANGLES, np.arange(12), state, fb)
    return fb


def checker_expected():
    """Panel rows top-down: window row y is panel row N-1-y; odd x + y shows the far (green) quad."""
    y, x = np.mgrid[N - 1:-1:-1, 0:N]
    return np.where((x + y) % 2 == 1, GREEN, RED).astype(np.uint16)


@pytest.mark.parametrize("never_discards", [False, True])
def test_discarding_shader_lets_later_fragments_behind_through(never_discards):
    # If draw() ran the exact early depth test for this shader (or kept a caller's hint), the near quad's
    # discarded fragments would already have written depth on the rasterizer's copy and hidden the far quad.
    fb = render(discarding, never_discards)
    np.testing.assert_array_equal(fb.color, checker_expected())


def test_shader_without_discard_never_shades_hidden_fragments():
    log = []
    fb = render(counting(log))
    assert (fb.color == RED).all()
    assert sum(log) == N * N  # the far quad's 64 fragments are all hidden behind the near one


def test_draw_sets_the_hint_from_the_declaration(monkeypatch):
    seen = []
    real = D.rasterize_triangles

    def spy(win, inv_w, state, *args):
        seen.append(state.fragment_never_discards)
        return real(win, inv_w, state, *args)

    monkeypatch.setattr(D, "rasterize_triangles", spy)
    render(counting([]))
    render(discarding)
    render(discarding, True)
    assert seen == [True, False, False]


def builtins(m):
    coord = np.zeros((m, 4))
    coord[:, 0] = np.arange(m) + 0.5
    return FragmentBuiltins(coord, np.ones(m, bool), np.zeros((m, 2)))


def test_undeclared_discard_mask_is_a_shader_error():
    @fragment_shader(varyings={"fColor": "vec4"})
    def sneaky(v, u, b):
        return v["fColor"], np.zeros(len(b.FragCoord), bool)  # even an all-False mask: the declaration is static

    with pytest.raises(ShaderError, match=r"'sneaky' returned a discard mask .*discard=True"):
        Program(vs, sneaky).run_fragment({"fColor": np.zeros((3, 4))}, {}, builtins(3))
    with pytest.raises(ShaderError, match="discard=True"):
        render(sneaky)


def test_declaration_defaults_and_validation():
    assert fragment_shader(lambda v, u, b: np.ones(4)).discard is False
    assert fragment_shader(varyings={"fColor": "vec4"})(lambda v, u, b: v["fColor"]).discard is False
    assert Program(vs, discarding).may_discard and not Program(vs, counting([])).may_discard
    with pytest.raises(ShaderError, match="discard must be True or False"):
        fragment_shader(varyings={"fColor": "vec4"}, discard="yes")(lambda v, u, b: v["fColor"])
    colors, mask = Program(vs, discarding).run_fragment({"fColor": np.ones((3, 4))}, {}, builtins(3))
    assert mask.tolist() == [False, True, False]  # z = 0 < 0.4; x + y = 0, 1, 2: only the middle is odd
