"""shadedSphere1 (book 6.9, shadedSphere1.js): the subdivided sphere lit by one distant light, Blinn-Phong
per vertex (Gouraud), with *face* normals: each triangle's three vertices share its normal, so the facets show.

The camera orbits the sphere (the book's theta/phi buttons become a slow turn of theta); the light is
fixed in eye coordinates, as the book's lightPosition is. shadedSphere2-4 reuse this file with true
normals and/or lighting per fragment.
"""
import numpy as np

from tinygl import app
from tinygl.models import sphere
from tinygl.mv import flatten, look_at, mult, normal_matrix, ortho, vec3, vec4
from tinygl.shaders import book

FRAMES = 60
SUBDIVISIONS = 4
RADIUS, PHI = 1.5, 0.3  # eye distance and elevation (radians)
DEGREES_PER_FRAME = 3.0
# The book's light and material (shadedSphere1.js).
LIGHT_POSITION = vec4(1.0, 1.0, 1.0, 0.0)
LIGHT_AMBIENT, LIGHT_DIFFUSE, LIGHT_SPECULAR = vec4(0.2, 0.2, 0.2, 1.0), vec4(1.0, 1.0, 1.0, 1.0), vec4(1.0, 1.0, 1.0, 1.0)
MATERIAL_AMBIENT, MATERIAL_DIFFUSE = vec4(1.0, 0.0, 1.0, 1.0), vec4(1.0, 0.8, 0.0, 1.0)
MATERIAL_SPECULAR, MATERIAL_SHININESS = vec4(1.0, 1.0, 1.0, 1.0), 20.0


def face_normals(points: np.ndarray) -> np.ndarray:
    """Each triangle's normal (b - a) x (c - a), normalized, for its three vertices (w = 0)."""
    tri = points[:, :3].astype(np.float64).reshape(-1, 3, 3)
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.sqrt((n * n).sum(axis=1))[:, None]
    return np.concatenate([np.repeat(n, 3, axis=0), np.zeros((len(points), 1))], axis=1)


def true_normals(points: np.ndarray) -> np.ndarray:
    """The unit sphere's normal at each vertex is its position (w = 0)."""
    return np.concatenate([points[:, :3], np.zeros((len(points), 1))], axis=1)


def init(gl, shaders=book.gouraud_blinn_phong, normals=face_normals, projection=None, radius=RADIUS):
    """The program, sphere, light and material; ``projection`` defaults to the book's ortho."""
    program = app.setup_program(gl, *shaders, depth_test=True)
    points = sphere(SUBDIVISIONS)
    app.attribute(gl, program, "vPosition", points, 4)
    app.attribute(gl, program, "vNormal", normals(points), 4)
    products = {"ambientProduct": mult(LIGHT_AMBIENT, MATERIAL_AMBIENT),
                "diffuseProduct": mult(LIGHT_DIFFUSE, MATERIAL_DIFFUSE),
                "specularProduct": mult(LIGHT_SPECULAR, MATERIAL_SPECULAR)}
    for name, value in products.items():
        location = gl.getUniformLocation(program, name)
        if location is not None:  # the toon shader has no material
            gl.uniform4fv(location, value)
    for name, value in (("lightPosition", LIGHT_POSITION),):
        gl.uniform4fv(gl.getUniformLocation(program, name), value)
    shininess = gl.getUniformLocation(program, "shininess")
    if shininess is not None:
        gl.uniform1f(shininess, MATERIAL_SHININESS)
    if projection is None:
        projection = ortho(-1.2, 1.2, -1.2, 1.2, -10, 10)
    gl.uniformMatrix4fv(gl.getUniformLocation(program, "projectionMatrix"), False, flatten(projection))
    return {"count": len(points), "radius": radius, "modelView": gl.getUniformLocation(program, "modelViewMatrix"),
            "normalMatrix": gl.getUniformLocation(program, "normalMatrix")}


def render(gl, scene, frame):
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
    theta = np.radians(DEGREES_PER_FRAME * frame)
    r = scene["radius"]
    eye = vec3(r * np.sin(theta) * np.cos(PHI), r * np.sin(PHI), r * np.cos(theta) * np.cos(PHI))
    model_view = look_at(eye, vec3(0, 0, 0), vec3(0, 1, 0))
    gl.uniformMatrix4fv(scene["modelView"], False, flatten(model_view))
    gl.uniformMatrix3fv(scene["normalMatrix"], False, flatten(normal_matrix(model_view, True)))
    gl.drawArrays(gl.TRIANGLES, 0, scene["count"])


if __name__ == "__main__":
    app.run(__import__(__name__))
