"""shadedSphere3 (book 6.9-6.10, shadedSphere3.js): shadedSphere1's sphere, light and camera, lit with
Blinn-Phong per fragment (Phong shading) with *face* normals: flat facets, but each lit by the exact per-fragment light and view vectors.
"""
import shadedSphere1

from tinygl import app
from tinygl.shaders import book

FRAMES = shadedSphere1.FRAMES
render = shadedSphere1.render


def init(gl):
    return shadedSphere1.init(gl, book.phong_per_fragment, shadedSphere1.face_normals)


if __name__ == "__main__":
    app.run(__import__(__name__))
