"""cartoon (book 6.11): the sphere of shadedSphere4 with the two-tone toon fragment shader -- yellow where
the light hits it (L.N > 0.5), red elsewhere, black on the silhouette (|E.N| < 0.01).

The shader's view vector is E = -position (the eye at the origin), so the view here is a perspective one
from that eye: under shadedSphere1's orthographic view the E.N = 0 circle would fall inside the disc.
"""
import shadedSphere1

from tinygl import app
from tinygl.mv import perspective
from tinygl.shaders import book

FRAMES = shadedSphere1.FRAMES
render = shadedSphere1.render


def init(gl):
    return shadedSphere1.init(gl, book.toon, shadedSphere1.true_normals, perspective(45.0, 1.0, 0.5, 10.0), 3.0)


if __name__ == "__main__":
    app.run(__import__(__name__))
