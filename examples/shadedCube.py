"""shadedCube (book 6.8-6.9, shadedCube.js): a cube lit by a distant light with per-vertex Blinn-Phong,
each face with its own normal, turning about the x, y and z axes together as the book's does.
"""
import numpy as np

import shadedSphere1
from tinygl import app
from tinygl.models import color_cube
from tinygl.shaders import book
from tinygl.mv import flatten, mult, normal_matrix, ortho, rotate_x, rotate_y, rotate_z, translate, vec4

FRAMES = 60
DEGREES_PER_FRAME = 2.0
INITIAL_THETA = (30.0, 40.0, 0.0)
# shadedCube.js's material (its light is shadedSphere1's).
MATERIAL = {"ambientProduct": vec4(1.0, 0.0, 1.0, 1.0), "diffuseProduct": vec4(1.0, 0.8, 0.0, 1.0),
            "specularProduct": vec4(1.0, 0.8, 0.0, 1.0)}
MATERIAL_SHININESS = 100.0


def init(gl):
    program = app.setup_program(gl, *book.gouraud_blinn_phong, depth_test=True)
    points, _colors = color_cube()
    app.attribute(gl, program, "vPosition", points, 4)
    app.attribute(gl, program, "vNormal", shadedSphere1.face_normals(points), 4)
    for name, material in MATERIAL.items():
        light = {"ambientProduct": shadedSphere1.LIGHT_AMBIENT, "diffuseProduct": shadedSphere1.LIGHT_DIFFUSE,
                 "specularProduct": shadedSphere1.LIGHT_SPECULAR}[name]
        gl.uniform4fv(gl.getUniformLocation(program, name), mult(light, material))
    gl.uniform4fv(gl.getUniformLocation(program, "lightPosition"), shadedSphere1.LIGHT_POSITION)
    gl.uniform1f(gl.getUniformLocation(program, "shininess"), MATERIAL_SHININESS)
    gl.uniformMatrix4fv(gl.getUniformLocation(program, "projectionMatrix"), False,
                        flatten(ortho(-1.0, 1.0, -1.0, 1.0, -10, 10)))
    return {"count": len(points), "theta": np.array(INITIAL_THETA),
            "modelView": gl.getUniformLocation(program, "modelViewMatrix"),
            "normalMatrix": gl.getUniformLocation(program, "normalMatrix")}


def render(gl, scene, frame):
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
    tx, ty, tz = scene["theta"] + DEGREES_PER_FRAME * frame
    model_view = mult(translate(0, 0, -2), mult(rotate_z(tz), mult(rotate_y(ty), rotate_x(tx))))
    gl.uniformMatrix4fv(scene["modelView"], False, flatten(model_view))
    gl.uniformMatrix3fv(scene["normalMatrix"], False, flatten(normal_matrix(model_view, True)))
    gl.drawArrays(gl.TRIANGLES, 0, scene["count"])


if __name__ == "__main__":
    app.run(__import__(__name__))
