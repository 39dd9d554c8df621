"""shadedSphere4 (book 6.9-6.10, shadedSphere4.js): shadedSphere1's sphere, light and camera, lit with
Blinn-Phong per fragment (Phong shading) with *true* normals: the smooth sphere with a round highlight.
"""
import shadedSphere1

from tinygl import app
from tinygl.shaders import book

FRAMES = shadedSphere1.FRAMES
render = shadedSphere1.render


def init(gl):
    return shadedSphere1.init(gl, book.phong_per_fragment, shadedSphere1.true_normals)


if __name__ == "__main__":
    app.run(__import__(__name__))
