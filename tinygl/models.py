"""The book's procedural models as numpy arrays: the colour cube (4.6), the subdivided tetrahedron
of the 3-D gasket (2.10) and of the sphere (6.6), and the sombrero height field (5.9).

Each returns float32 arrays laid out as the book's programs push them, ready for ``bufferData``.
"""
from __future__ import annotations

import numpy as np

#: The cube's eight corners (book 4.6.1), homogeneous.
CUBE_VERTICES = np.array([
    [-0.5, -0.5, 0.5, 1.0], [-0.5, 0.5, 0.5, 1.0], [0.5, 0.5, 0.5, 1.0], [0.5, -0.5, 0.5, 1.0],
    [-0.5, -0.5, -0.5, 1.0], [-0.5, 0.5, -0.5, 1.0], [0.5, 0.5, -0.5, 1.0], [0.5, -0.5, -0.5, 1.0],
], dtype=np.float32)

#: The corners of the colour solid, one per cube vertex (book 4.6.4).
CUBE_COLORS = np.array([
    [0.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, 1.0], [1.0, 1.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0],
    [0.0, 0.0, 1.0, 1.0], [1.0, 0.0, 1.0, 1.0], [1.0, 1.0, 1.0, 1.0], [0.0, 1.0, 1.0, 1.0],
], dtype=np.float32)

#: The six outward faces, each as the four vertex indices of the book's quad() calls.
CUBE_FACES = ((1, 0, 3, 2), (2, 3, 7, 6), (3, 0, 4, 7), (6, 5, 1, 2), (4, 5, 6, 7), (5, 4, 0, 1))

#: The 36 element indices of 4.6.7 (two triangles per face, outward CCW).
CUBE_INDICES = np.array([i for a, b, c, d in CUBE_FACES for i in (a, b, c, a, c, d)], dtype=np.uint8)


def color_cube(face_colors: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """colorCube() of 4.6.4: 36 positions and colours; per-vertex colours, or the first vertex's per face."""
    points = CUBE_VERTICES[CUBE_INDICES]
    if face_colors:
        colors = np.repeat(CUBE_COLORS[[face[0] for face in CUBE_FACES]], 6, axis=0)
    else:
        colors = CUBE_COLORS[CUBE_INDICES]
    return points, colors


#: Texture coordinates of each face's corners a, b, c, d (book 7.5.3: (0, 0), (0, 1), (1, 1), (1, 0)).
QUAD_TEX_COORDS = np.array([[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]], dtype=np.float32)


def cube_tex_coords() -> np.ndarray:
    """The 36 texture coordinates quad() pushes beside color_cube()'s points (a, b, c, a, c, d per face; the printed
    code pushes ``vertexColors[a]`` for d, a slip for ``texCoord[3]``)."""
    return np.tile(QUAD_TEX_COORDS[[0, 1, 2, 0, 2, 3]], (len(CUBE_FACES), 1))


def _mid(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return 0.5 * (a + b)


def gasket_tetrahedra(vertices: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """divideTetra of 2.10.3 (with ``--count`` before recursing, which the printed code misplaces).

    Returns (points (4^count * 12, 3), colour index per point 0..3): each kept tetrahedron's four
    faces as triangles, coloured by face as the book's tetra() does.
    """
    tetras = [tuple(np.asarray(v, dtype=np.float64) for v in vertices)]
    for _ in range(count):
        nxt = []
        for a, b, c, d in tetras:
            ab, ac, ad, bc, bd, cd = _mid(a, b), _mid(a, c), _mid(a, d), _mid(b, c), _mid(b, d), _mid(c, d)
            nxt += [(a, ab, ac, ad), (ab, b, bc, bd), (ac, bc, c, cd), (ad, bd, cd, d)]
        tetras = nxt
    points, colors = [], []
    for a, b, c, d in tetras:
        for tri, color in (((a, c, b), 0), ((a, c, d), 1), ((a, b, d), 2), ((b, c, d), 3)):
            points.extend(tri)
            colors.extend([color] * 3)
    return np.array(points, dtype=np.float32), np.array(colors, dtype=np.int64)


#: The regular tetrahedron the sphere program starts from (6.6).
SPHERE_TETRAHEDRON = np.array([
    [0.0, 0.0, -1.0], [0.0, 0.942809, 0.333333], [-0.816497, -0.471405, 0.333333],
    [0.816497, -0.471405, 0.333333],
], dtype=np.float64)


def sphere(subdivisions: int) -> np.ndarray:
    """tetrahedron(n) of 6.6: 4 * 4^n triangles on the unit sphere, outward CCW, as (4 * 4^n * 3, 4) points.

    Each face is split into four by its edge midpoints pushed out to the sphere (the printed
    divideTriangle pushes ``a`` three times; this follows the intended ``a, b, c``). The book's
    faces wind clockwise seen from outside; they are reversed here so that front faces are CCW,
    GL's default. The points double as normals (the same xyz with w = 0).
    """
    a, b, c, d = SPHERE_TETRAHEDRON
    tris = np.array([(a, c, b), (d, b, c), (a, b, d), (a, d, c)], dtype=np.float64)
    for _ in range(subdivisions):
        p, q, r = tris[:, 0], tris[:, 1], tris[:, 2]
        pq, pr, qr = (_normalize(p + q), _normalize(p + r), _normalize(q + r))
        tris = np.stack([np.stack(t, axis=1) for t in ((p, pq, pr), (pq, q, qr), (pr, qr, r), (pq, qr, pr))],
                        axis=1).reshape(-1, 3, 3)
    xyz = tris.reshape(-1, 3)
    return np.concatenate([xyz, np.ones((len(xyz), 1))], axis=1).astype(np.float32)


def _normalize(v: np.ndarray) -> np.ndarray:
    return v / np.sqrt(v[:, 0] ** 2 + v[:, 1] ** 2 + v[:, 2] ** 2)[:, None]


def sombrero(n_rows: int = 25, n_columns: int = 25) -> np.ndarray:
    """The sinc height field of 5.9 as one quad (4 vertices, fan/loop order) per grid cell, (cells * 4, 4).

    x and z span [-1, 1], y = sin(r) / r with r over [-2 pi, 2 pi] (1 at r = 0), scaled into [-0.5, 1].
    """
    i = np.arange(n_rows)[:, None]
    j = np.arange(n_columns)[None, :]
    x = np.pi * (4.0 * i / n_rows - 2.0)
    y = np.pi * (4.0 * j / n_columns - 2.0)
    r = np.sqrt(x * x + y * y)
    with np.errstate(invalid="ignore", divide="ignore"):
        data = np.where(r != 0, np.sin(r) / np.where(r != 0, r, 1.0), 1.0)
    gx = 2.0 * i / n_rows - 1.0 + 0.0 * j
    gz = 2.0 * j / n_columns - 1.0 + 0.0 * i
    quads = []
    for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)):
        sl = (slice(di, n_rows - 1 + di), slice(dj, n_columns - 1 + dj))
        quads.append(np.stack([gx[sl], data[sl], gz[sl], np.ones_like(gx[sl])], axis=-1))
    return np.stack(quads, axis=2).reshape(-1, 4).astype(np.float32)
