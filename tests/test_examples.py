"""Golden frames of the book's examples, plus checks that need no golden image at all.

Each golden PNG in tests/golden/ was looked at (and compared with the book's figures) before its
CRC was pinned; a failure writes the frame it got beside the expected one in tests/_failures/.
"""
import numpy as np
import pytest
from golden import check_golden

import tinygl
from tinygl.app import frames, load_example

SIZE = 240
WHITE = 0xFFFF
# (example, frames to check): first frames, and one further into each animation
GOLDEN = [
    ("gasket1", [0]), ("gasket2", [0]), ("gasket3", [0]), ("gasket4", [0]),
    ("cube", [0, 20]), ("cubev", [20]), ("cube_spin", [20]),
    ("ortho_viewer", [0, 9]), ("perspective_viewer", [0, 9]),
    ("shadow", [0, 15]), ("sombrero", [0]),
    ("shadedCube", [0, 20]), ("shadedSphere1", [0]), ("shadedSphere2", [0]), ("shadedSphere3", [0]),
    ("shadedSphere4", [0]), ("cartoon", [0]), ("translucent", [0, 15]),
    ("lights", [0, 10]),
]


def render(name: str, wanted: list[int], size: int = SIZE) -> dict[int, np.ndarray]:
    """Frames ``wanted`` of example ``name`` on a fresh context, as copies."""
    gl = tinygl.create_context(size, size)
    out = {}
    for n, fb in enumerate(frames(load_example(name), gl, max(wanted) + 1)):
        if n in wanted:
            out[n] = fb.copy()
    assert gl.getError() == gl.NO_ERROR
    return out


@pytest.mark.parametrize("name,wanted", GOLDEN, ids=[g[0] for g in GOLDEN])
def test_golden_frames(name, wanted):
    for n, fb in render(name, wanted).items():
        check_golden(f"{name}-{n:03d}", fb)


def test_matrix_uniform_and_shader_built_rotation_agree():
    """cube builds its rotation in the shader, cube_spin sends it as a column-major uniform: same frames."""
    a, b = render("cube", [0, 7, 31]), render("cube_spin", [0, 7, 31])
    for n in a:
        assert np.array_equal(a[n], b[n]), f"frame {n} differs"


def test_drawelements_cube_equals_drawarrays_cube():
    a, b = render("cube", [0, 13]), render("cubev", [0, 13])
    for n in a:
        assert np.array_equal(a[n], b[n]), f"frame {n} differs"


def test_gasket2_covers_the_expected_fraction_of_its_triangle():
    """Five subdivisions keep (3/4)^5 of the big triangle's area; the big triangle covers half the panel.

    243 triangles of ~28 pixels each cannot match their area exactly (edge pixels), hence 6 %;
    a missing or doubled level would be off by 25 % or more. Exact coverage is the conformance suite's job.
    """
    fb = render("gasket2", [0])[0]
    covered = np.count_nonzero(fb != WHITE) / fb.size
    assert covered == pytest.approx(0.5 * 0.75 ** 5, rel=0.06)


def test_gasket1_draws_one_pixel_per_distinct_point_inside_the_triangle():
    fb = render("gasket1", [0])[0]
    ys, xs = np.nonzero(fb != WHITE)
    assert set(np.unique(fb[ys, xs]).tolist()) == {0xF800}  # pure red
    # every lit pixel lies in the triangle (-1,-1), (0,1), (1,-1): |x| <= (1 - y) / 2 in NDC
    x_ndc = (xs + 0.5) / SIZE * 2 - 1
    y_ndc = 1 - (ys + 0.5) / SIZE * 2
    assert np.all(np.abs(x_ndc) <= (1 - y_ndc) / 2 + 2.0 / SIZE)
    assert 2000 < len(xs) <= 5000


def test_shadow_is_black_and_below_the_square():
    fb = render("shadow", [0])[0]
    red_rows = np.nonzero((fb == 0xF800).any(axis=1))[0]
    black_rows = np.nonzero((fb == 0x0000).any(axis=1))[0]
    assert red_rows.size and black_rows.size
    assert black_rows.max() > red_rows.max()  # the shadow reaches further down the panel
