"""Trackball, picking and model building, checked against hand geometry."""
import math

import numpy as np
import pytest

from tinygl.interact import PolygonBuilder, Pickable, RubberBand, Trackball, pick, ray_aabb, ray_from_clip, \
    ray_triangles, trackball_view
from tinygl.models import CUBE_INDICES, CUBE_VERTICES
from tinygl.mv import mat4, ortho, perspective, rotateY, translate, rotateq, vec3


def test_trackball_view_lifts_onto_the_hemisphere():
    assert np.allclose(trackball_view(0, 0), (0, 0, 1))
    assert np.allclose(trackball_view(0.6, 0), (0.6, 0, 0.8))
    assert np.allclose(trackball_view(2, 0), (1, 0, 0))          # outside: onto the rim


def test_drag_across_the_ball_turns_about_y_by_the_arc():
    tb = Trackball()
    tb.start(0.0, 0.0, 0)
    tb.move(0.5, 0.0, 10)                   # (0,0,1) -> (0.5,0,0.866): 30 degrees about +y
    p = rotateq(tb.q, vec3(0, 0, 1))
    assert np.allclose(p, (0.5, 0, math.sqrt(0.75)), atol=1e-9)
    m = np.asarray(tb.matrix())
    assert np.allclose(m[:3, :3] @ (0, 0, 1), p)


def test_coasting_keeps_the_last_velocity_and_stops_on_touch():
    tb = Trackball()
    tb.start(0.0, 0.0, 0)
    tb.move(0.5, 0.0, 100)                  # 30 degrees in 100 ms
    tb.end(110)
    tb.update(210)                          # 100 ms more: another 30 degrees
    assert np.allclose(rotateq(tb.q, vec3(0, 0, 1)), (math.sin(math.radians(60)), 0, 0.5), atol=1e-9)
    tb.start(0.2, 0.2, 220)
    assert not tb.moving
    tb.end(400)                             # rested 180 ms before lifting: no coast
    q = tb.q.copy()
    tb.update(600)
    assert np.array_equal(q, tb.q)


def test_stick_turns_at_a_rate():
    tb = Trackball(stick_rate=90.0)
    tb.stick = (1.0, 0.0)
    tb.update(0)
    tb.update(1000)                         # 90 degrees about +y
    assert np.allclose(rotateq(tb.q, vec3(0, 0, 1)), (1, 0, 0), atol=1e-9)


def test_ray_from_clip_ortho_and_perspective():
    o, d = ray_from_clip(0.5, -0.5, ortho(-2, 2, -2, 2, -10, 10))
    assert np.allclose(o, (1, -1, 10)) and np.allclose(d, (0, 0, -1))
    o, d = ray_from_clip(0.0, 0.0, perspective(90, 1, 1, 10))
    assert np.allclose(d, (0, 0, -1)) and np.allclose(o, (0, 0, -1))
    o, d = ray_from_clip(1.0, 0.0, perspective(90, 1, 1, 10))   # right edge of a 90 degree frustum
    assert np.allclose(d, np.array([1, 0, -1]) / math.sqrt(2))


def test_ray_aabb_faces_and_misses():
    assert ray_aabb((0, 0, 5), (0, 0, -1), (-1, -1, -1), (1, 1, 1)) == (4.0, 5)   # enters +z
    assert ray_aabb((-5, 0.5, 0), (1, 0, 0), (-1, -1, -1), (1, 1, 1)) == (4.0, 0)  # enters -x
    assert ray_aabb((0, 2, 5), (0, 0, -1), (-1, -1, -1), (1, 1, 1)) is None
    assert ray_aabb((0, 0, 0), (0, 1, 0), (-1, -1, -1), (1, 1, 1)) == (1.0, 3)     # from inside: leaves +y
    assert ray_aabb((0, 0, 5), (0, 0, 1), (-1, -1, -1), (1, 1, 1)) is None          # box behind


def test_ray_triangles_nearest_in_front():
    tris = np.array([[[-1, -1, 0], [1, -1, 0], [0, 1, 0]], [[-1, -1, -2], [1, -1, -2], [0, 1, -2]]], float)
    assert ray_triangles((0, 0, 3), (0, 0, -1), tris) == (3.0, 0)
    assert ray_triangles((0, 0, -1), (0, 0, -1), tris) == (1.0, 1)
    assert ray_triangles((5, 0, 3), (0, 0, -1), tris) is None


def test_pick_returns_the_nearer_object_and_the_cube_face():
    cube_tris = CUBE_VERTICES[CUBE_INDICES].reshape(12, 3, 4)
    near = Pickable("near", translate(0, 0, 1), (-0.5,) * 3, (0.5,) * 3, cube_tris)
    far = Pickable("far", translate(0, 0, -1), (-0.5,) * 3, (0.5,) * 3, cube_tris)
    proj = ortho(-2, 2, -2, 2, -10, 10)
    hit = pick(0.0, 0.0, proj, mat4(), [far, near])
    assert hit.name == "near" and hit.face // 2 == 0        # CUBE_FACES[0] is the +z face (z = 0.5)
    assert np.allclose(hit.point[2], 0.5)
    assert pick(0.9, 0.9, proj, mat4(), [far, near]) is None
    turned = Pickable("cube", rotateY(90), (-0.5,) * 3, (0.5,) * 3, cube_tris)
    hit = pick(0.0, 0.0, proj, mat4(), [turned])  # Ry(90) takes object (-0.5, 0, 0) to (0, 0, 0.5): -x faces us
    assert np.allclose(hit.point, (-0.5, 0, 0), atol=1e-9) and hit.face // 2 == 5   # CUBE_FACES[5]: x = -0.5


def test_rubber_band_and_polygon_builder():
    rb = RubberBand()
    rb.begin(0, 0)
    rb.stretch(0.5, 0.5)
    assert rb.active == ((0, 0), (0.5, 0.5))
    rb.finish(0.6, 0.4)
    assert rb.active is None and rb.done == [((0, 0), (0.6, 0.4))]
    pb = PolygonBuilder(capacity=8)
    for p in ((0, 0), (1, 0), (1, 1)):
        pb.add(*p, (1, 0, 0, 1))
    pb.close()
    pb.add(0.5, 0.5, (0, 1, 0, 1))
    pb.add(0.6, 0.5, (0, 1, 0, 1))
    pb.close()                               # two points: dropped
    pb.add(-1, -1, (0, 0, 1, 1))
    assert pb.polygons() == [(0, 3), (3, 1)] and pb.index == 4
    with pytest.raises(ValueError, match="full"):
        for _ in range(10):
            pb.add(0, 0, (0, 0, 0, 1))
