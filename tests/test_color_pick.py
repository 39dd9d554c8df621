"""Colour-ID picking (book 7.14, examples/color_pick.py): the ID read back from the RGBA8 FBO is the face
that hand math of the cube's projection puts under the pixel.

The independent side: the pose's rotation written out with cos/sin (Rz Ry Rx, then z negated, the identity
projection, the 240x240 viewport), a face visible when its rotated outward normal points at the viewer
(+z before the negation), and a pixel inside a visible face's projected parallelogram by edge tests.
"""
import numpy as np
import pytest
from golden import check_golden
from test_interactive_examples import drive

import tinygl
from tinygl.app import load_example

SIZE = 240
NORMALS = [(0, 0, 1), (1, 0, 0), (0, -1, 0), (0, 1, 0), (0, 0, -1), (-1, 0, 0)]   # FACE_NAMES order
MARGIN = 1.0   # pixels: centres this close to a projected cube edge are left out of the exhaustive check


def rotation(theta_deg):
    """Rz(tz) Ry(ty) Rx(tx) of the book's rotation shader, as a 3x3 array."""
    tx, ty, tz = np.radians(theta_deg)
    rx = np.array([[1, 0, 0], [0, np.cos(tx), -np.sin(tx)], [0, np.sin(tx), np.cos(tx)]])
    ry = np.array([[np.cos(ty), 0, np.sin(ty)], [0, 1, 0], [-np.sin(ty), 0, np.cos(ty)]])
    rz = np.array([[np.cos(tz), -np.sin(tz), 0], [np.sin(tz), np.cos(tz), 0], [0, 0, 1]])
    return rz @ ry @ rx


def to_window(p):
    """Rotated object point -> window pixel coordinates (x, y up): orthographic, viewport 0, 0, 240, 240."""
    return (p[0] + 1) * SIZE / 2, (p[1] + 1) * SIZE / 2


def face_corners(normal):
    """The four corners of the unit cube's face with this outward normal, in order around the face."""
    n = np.array(normal, float)
    axis = int(np.flatnonzero(n)[0])
    u, w = [a for a in range(3) if a != axis]
    corners = []
    for su, sw in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        c = 0.5 * n.copy()
        c[u], c[w] = 0.5 * su, 0.5 * sw
        corners.append(c)
    return np.array(corners)


def visible_faces(theta):
    r = rotation(theta)
    return [f for f, n in enumerate(NORMALS) if (r @ np.array(n, float))[2] > 1e-9]


def hand_face_image(theta):
    """(H, W) int: the visible face (0..5) whose projection holds each pixel centre by more than MARGIN,
    -1 for the background by more than MARGIN, -2 where a centre is within MARGIN of a projected edge."""
    r = rotation(theta)
    ys, xs = np.mgrid[0:SIZE, 0:SIZE] + 0.5
    out = np.full((SIZE, SIZE), -1)
    near_edge = np.zeros((SIZE, SIZE), bool)
    for f in visible_faces(theta):
        quad = np.array([to_window(r @ c) for c in face_corners(NORMALS[f])])
        inside = np.ones((SIZE, SIZE), bool)
        for k in range(4):
            (x0, y0), (x1, y1) = quad[k], quad[(k + 1) % 4]
            length = np.hypot(x1 - x0, y1 - y0)
            signed = ((x1 - x0) * (ys - y0) - (y1 - y0) * (xs - x0)) / length
            (ax, ay), (bx, by) = quad[1] - quad[0], quad[2] - quad[1]
            area_sign = np.sign(ax * by - ay * bx)
            d = signed * area_sign
            inside &= d > 0
            near_edge |= (np.abs(d) <= MARGIN) & _within_segment(xs, ys, quad[k], quad[(k + 1) % 4])
        out[inside] = f
    out[near_edge] = -2
    return out   # rows are window y (bottom-up)


def _within_segment(xs, ys, a, b):
    """Pixel centres whose projection onto segment a-b falls within it (widened by MARGIN)."""
    d = b - a
    t = ((xs - a[0]) * d[0] + (ys - a[1]) * d[1]) / (d @ d)
    pad = MARGIN / np.sqrt(d @ d)
    return (t >= -pad) & (t <= 1 + pad)


@pytest.fixture(scope="module")
def example():
    return load_example("color_pick")


@pytest.fixture(scope="module")
def picker(example):
    gl = tinygl.create_context(SIZE, SIZE)
    return example.ColorPicker(gl)


def test_hand_math_sees_three_faces_of_the_pose(example):
    assert visible_faces(example.THETA) == [0, 3, 5]     # front (+z), top (+y), left (-x)


def test_each_visible_face_is_picked_at_its_projected_centre(example, picker):
    r = rotation(example.THETA)
    for f in visible_faces(example.THETA):
        x, y = to_window(r @ (0.5 * np.array(NORMALS[f], float)))
        assert picker.read_id(int(x), int(y)) == f + 1, example.FACE_NAMES[f]
        assert picker.pick(int(x), int(y)) == f
    assert picker.pick(5, 5) is None and picker.read_id(5, 5) == 0          # a corner: background
    assert picker.gl.getError() == picker.gl.NO_ERROR


def test_the_whole_id_image_matches_the_hand_projection(example, picker):
    gl = picker.gl
    picker.read_id(0, 0)
    gl.bindFramebuffer(gl.FRAMEBUFFER, picker.framebuffer)
    ids = gl.readPixels(0, 0, SIZE, SIZE, gl.RGBA, gl.UNSIGNED_BYTE)   # rows bottom-up, as hand_face_image
    gl.bindFramebuffer(gl.FRAMEBUFFER, None)
    want = hand_face_image(example.THETA)
    decided = want != -2
    assert decided.mean() > 0.95
    got = ids[..., 0].astype(int) - 1                                    # ID 0 -> -1 background
    assert np.array_equal(got[decided], want[decided])
    assert not ids[..., 1:3].any() and np.all(ids[..., 3][got >= 0] == 255)


def test_ids_on_the_565_panel_would_all_read_as_background(example):
    """The reason for the RGBA8 attachment: red 1/255..6/255 rounds to 0 in five bits."""
    gl = tinygl.create_context(16, 16)
    out = []
    for object_id in range(1, 7):
        gl.clearColor(*example.id_color(object_id))
        gl.clear(gl.COLOR_BUFFER_BIT)
        out.append(example.decode_id(gl.readPixels(8, 8, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE)[0, 0]))
    assert out == [0] * 6


def test_id_colours_round_trip_24_bits(example):
    for object_id in (0, 1, 6, 255, 256, 0x123456, 0xFFFFFF):
        assert example.decode_id(np.round(example.id_color(object_id) * 255)) == object_id


def test_taps_pick_and_highlight_faces_on_the_simulated_board(example):
    """Scripted taps (panel pixels, top-left origin) at the hand-computed centres of the left face, then
    the front face: the last one picked is highlighted and named."""
    r = rotation(example.THETA)
    taps = []
    for f in (5, 0):
        x, y = to_window(r @ (0.5 * np.array(NORMALS[f], float)))
        taps.append((int(x), SIZE - 1 - int(y)))
    lines = ['{"t": %d, "tap": [%d, %d]}' % (100 + 300 * k, x, y) for k, (x, y) in enumerate(taps)]
    picker, window, glass = drive("color_pick", lines, 0.8)
    assert picker.picked == 0
    assert window.layers[0].widgets[0].text == "front (+z): ID 1"
    check_golden("input-color_pick", glass)
