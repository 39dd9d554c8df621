"""Picking without a second colour buffer (book 3.9): a ray from the eye through the tapped
point, tested against bounding boxes (extents) and against an object's triangles.

The ray comes from un-projecting the clip point at the near (z = -1) and far (z = +1) planes
through the inverse of projection * modelView, so it works for ortho and perspective alike.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from tinygl.mv import inverse, mult


def _unproject(inv: np.ndarray, x: float, y: float, z: float) -> np.ndarray:
    p = inv @ np.array([x, y, z, 1.0])
    if abs(p[3]) < 1e-12:
        raise ValueError("the point (%g, %g, %g) un-projects to infinity" % (x, y, z))
    return p[:3] / p[3]


def ray_from_clip(x: float, y: float, projection_model_view) -> tuple[np.ndarray, np.ndarray]:
    """(origin, unit direction) in the space the matrix maps from, for clip point (x, y)."""
    inv = np.asarray(inverse(projection_model_view), dtype=np.float64)
    near, far = _unproject(inv, x, y, -1.0), _unproject(inv, x, y, 1.0)
    d = far - near
    return near, d / np.linalg.norm(d)


def ray_aabb(origin, direction, lo, hi) -> tuple[float, int] | None:
    """Slab test: (t of entry, face) for the box lo..hi, or None. Faces: 0 -x, 1 +x, 2 -y, 3 +y,
    4 -z, 5 +z (the side the ray enters through; a ray starting inside reports where it leaves)."""
    o, d = np.asarray(origin, float), np.asarray(direction, float)
    t_near, t_far, near_face, far_face = -np.inf, np.inf, -1, -1
    for axis in range(3):
        if abs(d[axis]) < 1e-12:
            if not lo[axis] <= o[axis] <= hi[axis]:
                return None
            continue
        t1, t2 = (lo[axis] - o[axis]) / d[axis], (hi[axis] - o[axis]) / d[axis]
        f1, f2 = 2 * axis, 2 * axis + 1
        if t1 > t2:
            t1, t2, f1, f2 = t2, t1, f2, f1
        if t1 > t_near:
            t_near, near_face = t1, f1
        if t2 < t_far:
            t_far, far_face = t2, f2
        if t_near > t_far or t_far < 0:
            return None
    return (t_near, near_face) if t_near >= 0 else (t_far, far_face)


def ray_triangles(origin, direction, triangles) -> tuple[float, int] | None:
    """Möller–Trumbore against (N, 3, 3) triangles: (t, index) of the nearest hit in front, or None."""
    tri = np.asarray(triangles, dtype=np.float64)[:, :, :3]
    o, d = np.asarray(origin, float), np.asarray(direction, float)
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    p = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > 1e-12
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = o - tri[:, 0]
    u = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    v = (q @ d) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-9)
    if not hit.any():
        return None
    i = int(np.argmin(np.where(hit, t, np.inf)))
    return float(t[i]), i


@dataclass
class Pickable:
    """An object for pick(): its model matrix, its extent (lo, hi) in object space and optionally
    its triangles ((N, 3, 3) or (N, 3, 4), object space) for an exact test after the box."""
    name: Any
    model: Any
    lo: Sequence[float]
    hi: Sequence[float]
    triangles: Any = None


@dataclass
class Hit:
    name: Any
    t: float                 # distance along the ray in object space (comparable within one object)
    face: int                # the box face (ray_aabb), or the triangle index when triangles are given
    point: np.ndarray        # where the ray hits, in object space
    depth: float             # clip-space z of the hit point (smaller is nearer), for comparing objects


def pick(x: float, y: float, projection, view, objects: Sequence[Pickable]) -> Hit | None:
    """The nearest object under clip point (x, y) with projection * view * model, or None."""
    best = None
    for obj in objects:
        pmv = mult(projection, mult(view, obj.model))
        o, d = ray_from_clip(x, y, pmv)
        box = ray_aabb(o, d, obj.lo, obj.hi)
        if box is None:
            continue
        t, face = box
        if obj.triangles is not None:
            tri = ray_triangles(o, d, obj.triangles)
            if tri is None:
                continue
            t, face = tri
        point = o + t * d
        clip = np.asarray(pmv, dtype=np.float64) @ np.append(point, 1.0)
        hit = Hit(obj.name, t, face, point, clip[2] / clip[3])
        if best is None or hit.depth < best.depth:
            best = hit
    return best
