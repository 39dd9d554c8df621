"""shadedSphere2 (book 6.9-6.10, shadedSphere2.js): shadedSphere1's sphere, light and camera, lit with
Blinn-Phong per vertex (Gouraud) with *true* normals (the vertex positions): the facets disappear, the specular highlight stays blocky.
"""
import shadedSphere1

from tinygl import app
from tinygl.shaders import book

FRAMES = shadedSphere1.FRAMES
render = shadedSphere1.render


def init(gl):
    return shadedSphere1.init(gl, book.gouraud_blinn_phong, shadedSphere1.true_normals)


if __name__ == "__main__":
    app.run(__import__(__name__))
