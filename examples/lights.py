"""lights (book 6.2-6.7, 6.10): a sphere on a floor lit per fragment by three lights held in uniform arrays --
two coloured point lights with distance attenuation 1 / (a + b d + c d^2) circling the sphere, and a white
spotlight from above (cutoff cone with exponent falloff, 6.2.4) -- with Blinn-Phong terms summed per light.

The light arrays are GLSL ``uniform vec4 lightPosition[3]`` etc.: set with one uniform4fv call each
(the locations "lightPosition" / "lightPosition[0]"), read by the shader as (3, 4) arrays.
"""
import numpy as np

import shadedSphere1
from tinygl import app, fragment_shader, vertex_shader
from tinygl.mv import flatten, look_at, mult, normal_matrix, perspective, vec3, vec4
from tinygl.models import sphere
from tinygl.shaders.glsl import dot, max, mul, normalize, pow

FRAMES = 60
LIGHTS = 3
ATTENUATION = np.array([[1.0, 0.1, 0.4], [1.0, 0.1, 0.4], [1.0, 0.0, 0.0]])  # constant, linear, quadratic
LIGHT_COLOR = np.array([[1.0, 0.3, 0.2, 1.0], [0.2, 0.5, 1.0, 1.0], [1.0, 1.0, 1.0, 1.0]])
SPOT_LIGHT = 2  # lightPosition[2] is the spotlight
SPOT_DIRECTION = (0.0, -1.0, 0.0)  # world space, straight down
SPOT_COS_CUTOFF, SPOT_EXPONENT = np.cos(np.radians(25.0)), 8.0
AMBIENT, DIFFUSE, SPECULAR, SHININESS = 0.08, 0.9, 0.6, 40.0
EYE, AT = vec3(0.0, 2.2, 4.0), vec3(0.0, 0.0, 0.0)
_LIGHT_UNIFORMS = {"lightPosition": "vec4[3]", "lightColor": "vec4[3]", "attenuation": "vec3[3]",
                   "spotDirection": "vec3", "spotCosCutoff": "float", "spotExponent": "float"}


@vertex_shader(attributes={"vPosition": "vec4", "vNormal": "vec4", "vColor": "vec4"},
               uniforms={"modelViewMatrix": "mat4", "projectionMatrix": "mat4", "normalMatrix": "mat3"},
               varyings={"pos": "vec3", "N": "vec3", "fColor": "vec4"})
def vshader(a, u):
    eye = mul(u["modelViewMatrix"], a["vPosition"])
    normal = mul(u["normalMatrix"], a["vNormal"][:, :3])
    return mul(u["projectionMatrix"], eye), {"pos": eye[:, :3], "N": normal, "fColor": a["vColor"]}


@fragment_shader(varyings={"pos": "vec3", "N": "vec3", "fColor": "vec4"}, uniforms=_LIGHT_UNIFORMS)
def fshader(v, u, b):
    """sum over lights of attenuation * spot * (diffuse + specular) * lightColor, plus ambient, per fragment."""
    n, e = normalize(v["N"]), normalize(-v["pos"])
    base = v["fColor"][:, :3]
    color = AMBIENT * base
    for i in range(LIGHTS):
        to_light = u["lightPosition"][i][:3] - v["pos"]
        d = np.sqrt(dot(to_light, to_light))
        ln = to_light / d
        diffuse = max(dot(n, ln), 0.0)
        specular = np.where(diffuse > 0.0, pow(max(dot(n, normalize(ln + e)), 0.0), SHININESS), 0.0)
        a0, a1, a2 = u["attenuation"][i]
        factor = 1.0 / (a0 + a1 * d + a2 * d * d)
        if i == SPOT_LIGHT:
            cos_angle = dot(-ln, u["spotDirection"])
            factor = factor * np.where(cos_angle >= u["spotCosCutoff"], pow(max(cos_angle, 0.0), u["spotExponent"]), 0.0)
        light = u["lightColor"][i][:3]
        color = color + factor * (DIFFUSE * diffuse * base + SPECULAR * specular) * light
    return np.concatenate([np.clip(color, 0.0, 1.0), np.ones((len(color), 1))], axis=1)


def geometry() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The unit sphere (true normals, white-ish) resting on a 6 x 6 floor at y = -1 (grey)."""
    ball = sphere(4).astype(np.float64)
    floor = np.array([[-3, -1, -3, 1], [-3, -1, 3, 1], [3, -1, 3, 1], [-3, -1, -3, 1], [3, -1, 3, 1], [3, -1, -3, 1]],
                     np.float64)
    points = np.concatenate([ball, floor])
    normals = np.concatenate([shadedSphere1.true_normals(ball), np.tile([0.0, 1.0, 0.0, 0.0], (6, 1))])
    colors = np.concatenate([np.tile([0.9, 0.9, 0.85, 1.0], (len(ball), 1)), np.tile([0.6, 0.6, 0.6, 1.0], (6, 1))])
    return points, normals, colors


def init(gl):
    program = app.setup_program(gl, vshader, fshader, clear_color=(0.0, 0.0, 0.0, 1.0), depth_test=True)
    points, normals, colors = geometry()
    for name, data in (("vPosition", points), ("vNormal", normals), ("vColor", colors)):
        app.attribute(gl, program, name, data, 4)
    model_view = look_at(EYE, AT, vec3(0, 1, 0))
    gl.uniformMatrix4fv(gl.getUniformLocation(program, "modelViewMatrix"), False, flatten(model_view))
    gl.uniformMatrix3fv(gl.getUniformLocation(program, "normalMatrix"), False, flatten(normal_matrix(model_view, True)))
    aspect = gl.drawingBufferWidth / gl.drawingBufferHeight
    gl.uniformMatrix4fv(gl.getUniformLocation(program, "projectionMatrix"), False,
                        flatten(perspective(45.0, aspect, 0.5, 20.0)))
    gl.uniform4fv(gl.getUniformLocation(program, "lightColor"), LIGHT_COLOR.ravel())
    gl.uniform3fv(gl.getUniformLocation(program, "attenuation[0]"), ATTENUATION.ravel())
    spot = mult(model_view, vec4(*SPOT_DIRECTION, 0.0))[:3]
    gl.uniform3fv(gl.getUniformLocation(program, "spotDirection"), spot)
    gl.uniform1f(gl.getUniformLocation(program, "spotCosCutoff"), SPOT_COS_CUTOFF)
    gl.uniform1f(gl.getUniformLocation(program, "spotExponent"), SPOT_EXPONENT)
    return {"program": program, "modelView": model_view, "count": len(points),
            "lightPosition": gl.getUniformLocation(program, "lightPosition")}


def light_positions(frame: int) -> np.ndarray:
    """World positions: the two point lights circle the sphere in opposite phase; the spotlight stays above."""
    t = np.radians(6.0 * frame)
    return np.array([[2.0 * np.cos(t), 0.3, 2.0 * np.sin(t), 1.0], [-2.0 * np.cos(t), 0.3, -2.0 * np.sin(t), 1.0],
                     [0.0, 3.5, 0.0, 1.0]])


def render(gl, scene, frame):
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
    eye_space = np.array([mult(scene["modelView"], vec4(*p)) for p in light_positions(frame)])
    gl.uniform4fv(scene["lightPosition"], eye_space.ravel())
    gl.drawArrays(gl.TRIANGLES, 0, scene["count"])


if __name__ == "__main__":
    app.run(__import__(__name__))
