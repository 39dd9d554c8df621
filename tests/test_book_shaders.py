"""The book's shaders (tinygl.shaders.book) run on small arrays and compared with hand-computed values."""
import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from tinygl import mv
from tinygl.gl.program import FragmentBuiltins, Program
from tinygl.shaders import book

AMBIENT = np.array([0.1, 0.2, 0.3, 1.0])
DIFFUSE = np.array([0.2, 0.1, 0.05, 1.0])
SPECULAR = np.array([0.3, 0.3, 0.3, 1.0])
ALL_PAIRS = [book.color_passthrough, book.uniform_color, book.gasket3_position_colour, book.transform_color,
             book.gouraud_blinn_phong, book.phong_per_fragment, book.toon, book.shadow]


def builtins(m):
    return FragmentBuiltins(FragCoord=np.zeros((m, 4)), FrontFacing=np.ones(m, bool), PointCoord=None)


def lighting_uniforms(model_view, light, shininess=20.0):
    return {"ambientProduct": AMBIENT, "diffuseProduct": DIFFUSE, "specularProduct": SPECULAR,
            "shininess": shininess, "lightPosition": np.asarray(light, dtype=float),
            "modelViewMatrix": np.asarray(model_view), "projectionMatrix": np.eye(4),
            "normalMatrix": np.asarray(mv.normalMatrix(model_view, True))}


def lit(pair, positions, normals, u):
    """fColor of a lighting pair: the vertex colour (Gouraud) or the fragment shader on the vertex varyings (Phong)."""
    a = {"vPosition": np.asarray(positions, float), "vNormal": np.asarray(normals, float)}
    _, varyings = pair.vertex(a, u)
    if "fColor" in varyings:
        return varyings["fColor"]
    return pair.fragment(varyings, u, builtins(len(positions)))


@pytest.mark.parametrize("pair", ALL_PAIRS)
def test_every_pair_links(pair):
    program = Program(pair.vertex, pair.fragment)
    assert program.linked


def test_color_passthrough():
    a = {"vPosition": np.array([[0.0, 1.0, 0.0, 1.0], [-1.0, -1.0, 0.0, 1.0]]),
         "vColor": np.array([[1.0, 0.0, 0.0, 1.0], [0.0, 0.5, 1.0, 1.0]])}
    pos, out = book.color_passthrough.vertex(a, {})
    assert np.array_equal(pos, a["vPosition"]) and np.array_equal(out["fColor"], a["vColor"])
    assert np.array_equal(book.color_passthrough.fragment({"fColor": a["vColor"]}, {}, builtins(2)), a["vColor"])


def test_uniform_color_through_program_with_vec2_buffer():
    program = Program(*book.uniform_color)
    pos, varyings, size = program.run_vertex({"vPosition": np.array([[0.5, -0.25], [1.0, 1.0]])}, {})
    assert pos.tolist() == [[0.5, -0.25, 0.0, 1.0], [1.0, 1.0, 0.0, 1.0]]  # vec2 read as (x, y, 0, 1)
    colors, discard = program.run_fragment({}, {"fColor": [1.0, 0.0, 0.0, 1.0]}, builtins(3))
    assert colors.tolist() == [[1.0, 0.0, 0.0, 1.0]] * 3 and discard is None


def test_gasket3_colour_is_one_plus_position_over_two():
    p = np.array([[-1.0, 0.0, 1.0, 1.0], [0.5, -0.5, 0.0, 1.0]])
    pos, out = book.gasket3_position_colour.vertex({"vPosition": p}, {})
    assert np.array_equal(pos, p)
    assert out["fColor"].tolist() == [[0.0, 0.5, 1.0, 1.0], [0.75, 0.25, 0.5, 1.0]]


def test_transform_color_is_projection_times_model_view():
    mvm = mv.mult(mv.translate(1, 2, -3), mv.rotate_y(30))
    proj = mv.perspective(60, 1.5, 0.5, 20)
    v = np.array([[0.1, 0.2, 0.3, 1.0], [1.0, -1.0, 2.0, 1.0], [0.0, 0.0, 0.0, 1.0]])
    col = np.array([[1.0, 0.0, 0.0, 1.0]] * 3)
    pos, out = book.transform_color.vertex({"vPosition": v, "vColor": col},
                                           {"modelViewMatrix": np.asarray(mvm), "projectionMatrix": np.asarray(proj)})
    assert np.allclose(pos, (np.asarray(proj) @ np.asarray(mvm) @ v.T).T, rtol=1e-12, atol=1e-12)
    assert np.array_equal(out["fColor"], col)


@pytest.mark.parametrize("pair", [book.gouraud_blinn_phong, book.phong_per_fragment])
def test_light_and_eye_along_the_normal_give_the_full_sum(pair):
    # Vertex at (0, 0, -5) in eye space facing the viewer; the light straight in front of it.
    u = lighting_uniforms(mv.translate(0, 0, -5), [0.0, 0.0, 10.0, 1.0])
    color = lit(pair, [[0.0, 0.0, 0.0, 1.0]], [[0.0, 0.0, 1.0, 0.0]], u)
    expected = AMBIENT + DIFFUSE + SPECULAR
    expected[3] = 1.0
    assert np.allclose(color, [expected], rtol=0, atol=1e-15)


@pytest.mark.parametrize("pair", [book.gouraud_blinn_phong, book.phong_per_fragment])
def test_light_at_45_degrees_by_hand(pair):
    # Normal +y, viewer along +z (E . N = 0), light along (1, 1, 0)/sqrt 2: L.N = 1/sqrt 2,
    # H = normalize(L + E) = (1/2, 1/2, 1/sqrt 2), N.H = 1/2, so Ks = (1/2)^2 with shininess 2.
    u = lighting_uniforms(mv.translate(0, 0, -5), [10.0, 10.0, -5.0, 1.0], shininess=2.0)
    color = lit(pair, [[0.0, 0.0, 0.0, 1.0]], [[0.0, 1.0, 0.0, 0.0]], u)
    expected = AMBIENT + DIFFUSE / math.sqrt(2) + 0.25 * SPECULAR
    expected[3] = 1.0
    assert np.allclose(color, [expected], rtol=0, atol=1e-14)


@pytest.mark.parametrize("pair", [book.gouraud_blinn_phong, book.phong_per_fragment])
def test_light_behind_the_surface_leaves_ambient_only(pair):
    u = lighting_uniforms(mv.translate(0, 0, -5), [0.0, 0.0, -20.0, 1.0])
    color = lit(pair, [[0.0, 0.0, 0.0, 1.0]], [[0.0, 0.0, 1.0, 0.0]], u)
    assert np.allclose(color, [[0.1, 0.2, 0.3, 1.0]], rtol=0, atol=1e-15)


@pytest.mark.parametrize("pair", [book.gouraud_blinn_phong, book.phong_per_fragment])
def test_directional_light_when_w_is_zero(pair):
    u = lighting_uniforms(mv.translate(3, -2, -5), [0.0, 0.0, 1.0, 0.0])
    # Viewer not along the normal: vertex at (3, -2, -5). Diffuse is full (L = N); H is off N.
    color = lit(pair, [[0.0, 0.0, 0.0, 1.0]], [[0.0, 0.0, 1.0, 0.0]], u)
    e = np.array([-3.0, 2.0, 5.0]) / math.sqrt(38)
    h = (np.array([0.0, 0.0, 1.0]) + e) / np.linalg.norm(np.array([0.0, 0.0, 1.0]) + e)
    expected = AMBIENT + DIFFUSE + h[2] ** 20 * SPECULAR
    expected[3] = 1.0
    assert np.allclose(color, [expected], rtol=0, atol=1e-14)


@pytest.mark.parametrize("pair", [book.gouraud_blinn_phong, book.phong_per_fragment])
def test_normals_go_through_the_normal_matrix(pair):
    # The plane x + y = 0 (normal (1, 1, 0)/sqrt 2) scaled by (1, 2, 1) becomes x + y/2 = 0, whose
    # normal is (2, 1, 0)/sqrt 5; the model-view matrix would give (1, 2, 0)/sqrt 5 (L.N = 0.8).
    n_true = np.array([2.0, 1.0, 0.0]) / math.sqrt(5)
    p = -5.0 * n_true  # the vertex sits on the eye's line of sight along the true normal
    model_view = mv.mult(mv.translate(*p), mv.scalem(1, 2, 1))
    u = lighting_uniforms(model_view, np.append(p + 10 * n_true, 1.0))
    color = lit(pair, [[0.0, 0.0, 0.0, 1.0]], [[3.0, 3.0, 0.0, 0.0]], u)  # unnormalized on purpose
    expected = AMBIENT + DIFFUSE + SPECULAR
    expected[3] = 1.0
    assert np.allclose(color, [expected], rtol=0, atol=1e-12)


def test_lighting_vertices_are_independent_rows():
    u = lighting_uniforms(mv.translate(0, 0, -5), [0.0, 0.0, 10.0, 1.0])
    normals = [[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0]]
    color = lit(book.gouraud_blinn_phong, [[0.0, 0.0, 0.0, 1.0]] * 3, normals, u)
    full = AMBIENT + DIFFUSE + SPECULAR
    # A zero normal gives no diffuse (no NaN); with N = 0, H.N = 0 and 0^20 = 0: ambient only.
    assert np.allclose(color, [np.append(full[:3], 1), np.append(AMBIENT[:3], 1), np.append(AMBIENT[:3], 1)])


def test_phong_fragment_normalizes_interpolated_vectors():
    u = lighting_uniforms(mv.mat4(), [0.0, 0.0, 0.0, 1.0])
    v = {"N": np.array([[0.0, 0.0, 7.0]]), "L": np.array([[0.0, 0.0, 3.0]]), "E": np.array([[0.0, 0.0, 0.5]])}
    color = book.phong_per_fragment.fragment(v, u, builtins(1))
    assert np.allclose(color, [np.append((AMBIENT + DIFFUSE + SPECULAR)[:3], 1.0)], rtol=0, atol=1e-15)


def test_phong_varyings_are_unnormalized_eye_vectors():
    u = lighting_uniforms(mv.translate(0, 0, -4), [0.0, 2.0, 0.0, 1.0])
    a = {"vPosition": np.array([[1.0, 0.0, 0.0, 1.0]]), "vNormal": np.array([[0.0, 0.0, 2.0, 0.0]])}
    _, out = book.phong_per_fragment.vertex(a, u)
    assert out["L"].tolist() == [[-1.0, 2.0, 4.0]]  # light - pos, pos = (1, 0, -4)
    assert out["E"].tolist() == [[-1.0, 0.0, 4.0]]  # -pos
    assert out["N"].tolist() == [[0.0, 0.0, 2.0]]


def test_shadow_matrix_projects_onto_the_ground_along_light_rays():
    light = mv.vec3(0.0, 2.0, 0.0)
    m = book.shadow_matrix(light)
    h = np.asarray(m) @ np.array([0.5, 0.5, 0.5, 1.0])
    # Ray light + t (p - light) meets y = 0 at t = 4/3: (2/3, 0, 2/3).
    assert np.allclose(h[:3] / h[3], [2 / 3, 0.0, 2 / 3])
    light = mv.vec3(0.3, 1.5, -0.7)
    p = np.array([-0.4, 0.6, 0.2])
    h = np.asarray(book.shadow_matrix(light)) @ np.append(p, 1.0)
    t = light[1] / (light[1] - p[1])
    assert np.allclose(h[:3] / h[3], light + t * (p - light))
    with pytest.raises(ValueError):
        book.shadow_matrix([1.0, 0.0, 1.0])


def test_shadow_pair_draws_projected_vertices_in_the_uniform_colour():
    shadow_mv = mv.mult(mv.lookAt([1, 1, 1], [0, 0, 0], [0, 1, 0]), book.shadow_matrix([0.0, 2.0, 0.0]))
    proj = mv.ortho(-1.5, 1.5, -1.5, 1.5, -4, 4)
    square = np.array([[-0.5, 0.5, -0.5, 1.0], [0.5, 0.5, 0.5, 1.0]])
    u = {"modelViewMatrix": np.asarray(shadow_mv), "projectionMatrix": np.asarray(proj), "fColor": np.zeros(4)}
    pos = book.shadow.vertex({"vPosition": square}, u)
    assert np.allclose(pos, (np.asarray(proj) @ np.asarray(shadow_mv) @ square.T).T, rtol=1e-12, atol=1e-12)
    black = book.shadow.fragment({}, {"fColor": np.array([0.0, 0.0, 0.0, 1.0])}, builtins(2))
    assert np.array_equal(black, [[0.0, 0.0, 0.0, 1.0]] * 2)


coords = st.floats(-3, 3, allow_nan=False)
points3 = st.tuples(coords, coords, coords)
directions = points3.filter(lambda v: math.hypot(*v) > 0.1)


@given(st.floats(-180, 180), directions, points3, directions, points3)
def test_lighting_is_invariant_under_a_rigid_motion_of_the_scene(angle, axis, p, n, light):
    """Rotating the vertex, its normal and the light together about the eye leaves every dot product,
    hence the colour, unchanged; Gouraud and per-fragment Phong agree at the vertex. Grazing light is left out:
    where N.L is 0 the shader's specular switches off, so a rotation's rounding (1e-16) can flip it."""
    to_light = np.subtract(light, p)
    assume(abs(np.dot(n, to_light)) > 1e-9 * np.linalg.norm(n) * np.linalg.norm(to_light))
    base = mv.translate(0, 0, -8)
    r = mv.rotate(angle, axis)
    light4 = np.append(light, 1.0)
    a_pos, a_nrm = [list(p) + [1.0]], [list(n) + [0.0]]
    before = lit(book.gouraud_blinn_phong, a_pos, a_nrm, lighting_uniforms(base, light4, shininess=8.0))
    u_rot = lighting_uniforms(mv.mult(r, base), np.asarray(mv.mult(r, light4)), shininess=8.0)
    after = lit(book.gouraud_blinn_phong, a_pos, a_nrm, u_rot)
    per_fragment = lit(book.phong_per_fragment, a_pos, a_nrm, u_rot)
    assert np.allclose(before, after, atol=1e-9)
    assert np.allclose(after, per_fragment, atol=1e-12)
    assert np.all(before >= AMBIENT - 1e-12) and np.all(before <= AMBIENT + DIFFUSE + SPECULAR + 1e-12)


def test_toon_two_tones_and_silhouette_by_hand():
    n = np.array([[0.0, 0.0, 1.0]] * 3)
    # L.N = 1 (lit), L.N = cos 75 deg ~ 0.26 (dark), and E perpendicular to N (silhouette).
    c75, s75 = math.cos(math.radians(75)), math.sin(math.radians(75))
    l = np.array([[0.0, 0.0, 4.0], [s75, 0.0, c75], [0.0, 0.0, 1.0]])
    e = np.array([[0.0, 0.0, 2.0], [0.0, 0.0, 2.0], [0.0, 3.0, 0.0]])
    colors = book.toon.fragment({"N": n, "L": l, "E": e}, {}, builtins(3))
    assert colors.tolist() == [[1.0, 1.0, 0.0, 1.0], [1.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0]]


def rgb565(color):
    """TEAM.md's conversion by hand: 8 bit by round(c * 255), then r5 = (r8 * 31 + 127) // 255 etc."""
    r8, g8, b8 = (int(round(c * 255)) for c in color[:3])
    return ((r8 * 31 + 127) // 255) << 11 | ((g8 * 63 + 127) // 255) << 5 | ((b8 * 31 + 127) // 255)


def test_gouraud_through_the_webgl_api_uses_the_uploaded_normal_matrix():
    """The book's application side (flatten, uniformMatrix3fv of normalMatrix(m, true)) and the
    shader together: a quad tilted 30 degrees about x, lit along its tilted normal, is lit fully.
    A transposed normal matrix would tilt the normal the other way and halve the diffuse term."""
    import tinygl

    gl = tinygl.create_context(16, 16)
    gl.disable(gl.DITHER)
    program = tinygl.create_program(gl, *book.gouraud_blinn_phong)
    gl.useProgram(program)
    quad = [mv.vec4(-1, -1, 0, 1), mv.vec4(1, -1, 0, 1), mv.vec4(1, 1, 0, 1),
            mv.vec4(-1, -1, 0, 1), mv.vec4(1, 1, 0, 1), mv.vec4(-1, 1, 0, 1)]
    for name, data in (("vPosition", quad), ("vNormal", [mv.vec3(0, 0, 1)] * 6)):
        gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer())
        gl.bufferData(gl.ARRAY_BUFFER, mv.flatten(data), gl.STATIC_DRAW)
        loc = gl.getAttribLocation(program, name)
        gl.vertexAttribPointer(loc, len(data[0]), gl.FLOAT, False, 0, 0)
        gl.enableVertexAttribArray(loc)
    model_view = mv.mult(mv.translate(0, 0, -5), mv.rotateX(30))
    tilted = [0.0, -math.sin(math.radians(30)), math.cos(math.radians(30)), 0.0]
    uniforms = {"ambientProduct": [0.1, 0.2, 0.3, 1.0], "diffuseProduct": [0.5, 0.25, 0.125, 1.0],
                "specularProduct": [0.0, 0.0, 0.0, 1.0], "lightPosition": tilted}
    for name, value in uniforms.items():
        gl.uniform4fv(gl.getUniformLocation(program, name), mv.flatten(value))
    gl.uniform1f(gl.getUniformLocation(program, "shininess"), 10.0)
    gl.uniformMatrix4fv(gl.getUniformLocation(program, "modelViewMatrix"), False, mv.flatten(model_view))
    gl.uniformMatrix4fv(gl.getUniformLocation(program, "projectionMatrix"), False,
                        mv.flatten(mv.ortho(-1, 1, -1, 1, 1, 10)))
    gl.uniformMatrix3fv(gl.getUniformLocation(program, "normalMatrix"), False,
                        mv.flatten(mv.normalMatrix(model_view, True)))
    gl.clearColor(0, 0, 0, 1)
    gl.clear(gl.COLOR_BUFFER_BIT)
    gl.drawArrays(gl.TRIANGLES, 0, 6)
    fb = tinygl.framebuffer(gl)
    assert fb[8, 8] == rgb565([0.6, 0.45, 0.425]) == 39821  # ambient + diffuse, float32 uniforms
    assert fb[0, 8] == 0  # the tilted quad is foreshortened to |y| < cos 30: the top row stays clear


# --- the same shaders in GLSL, run by Mesa's llvmpipe (transform feedback) as an independent reference ---

_GLSL_LIGHTING = """#version 330
uniform vec4 ambientProduct, diffuseProduct, specularProduct;
uniform float shininess;
vec4 blinnPhong(vec3 n, vec3 l, vec3 e) {
    vec3 N = normalize(n), L = normalize(l), E = normalize(e);
    vec3 H = normalize(L + E);
    float Kd = max(dot(L, N), 0.0);
    vec4 specular = pow(max(dot(N, H), 0.0), shininess) * specularProduct;
    if (dot(L, N) < 0.0) specular = vec4(0.0, 0.0, 0.0, 1.0);
    vec4 color = ambientProduct + Kd * diffuseProduct + specular;
    color.a = 1.0;
    return color;
}
"""
_GLSL_GOURAUD = _GLSL_LIGHTING + """
in vec4 vPosition; in vec4 vNormal;
uniform mat4 modelViewMatrix; uniform mat4 projectionMatrix; uniform mat3 normalMatrix;
uniform vec4 lightPosition;
out vec4 fColor; out vec4 clip;
void main() {
    vec3 pos = (modelViewMatrix * vPosition).xyz;
    vec3 L = lightPosition.w == 0.0 ? lightPosition.xyz : lightPosition.xyz - pos;
    fColor = blinnPhong(normalMatrix * vNormal.xyz, L, -pos);
    clip = projectionMatrix * modelViewMatrix * vPosition;
}
"""


@pytest.fixture(scope="module")
def mesa():
    from reference import llvmpipe

    try:
        import moderngl

        ctx = moderngl.create_standalone_context(backend="egl")
    except Exception as exc:  # noqa: BLE001 - no moderngl/EGL/llvmpipe here: nothing to compare with
        llvmpipe.require_or_skip(f"{type(exc).__name__}: {exc}")
    ctx.simple_framebuffer((1, 1)).use()  # transform feedback needs a complete framebuffer bound
    yield ctx
    ctx.release()


def f32(x):
    return np.asarray(x, dtype=np.float32).astype(np.float64)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_gouraud_matches_the_glsl_shader_in_llvmpipe(mesa, seed):
    import moderngl

    rng = np.random.default_rng(seed)
    n = 256
    pos = f32(np.column_stack([rng.uniform(-2, 2, (n, 3)), np.ones(n)]))
    nrm = f32(np.column_stack([rng.normal(size=(n, 3)), np.zeros(n)]))
    model_view = f32(mv.mult(mv.translate(0.3, -0.2, -6), mv.mult(mv.rotate(rng.uniform(0, 360), rng.normal(size=3)),
                                                              mv.scalem(*rng.uniform(0.5, 2, 3)))))
    light = f32([*rng.uniform(-5, 5, 3), float(seed != 1)])  # seed 1: a directional light
    u = {"ambientProduct": f32(rng.uniform(0, 0.3, 4)), "diffuseProduct": f32(rng.uniform(0, 0.5, 4)),
         "specularProduct": f32(rng.uniform(0, 0.5, 4)), "shininess": float(np.float32(rng.uniform(1, 60))),
         "lightPosition": light, "modelViewMatrix": model_view,
         "projectionMatrix": f32(mv.perspective(50, 1.2, 1, 20)),
         "normalMatrix": f32(mv.normalMatrix(mv.mat4(model_view), True))}
    prog = mesa.program(vertex_shader=_GLSL_GOURAUD, varyings=["fColor", "clip"])
    for name, value in u.items():
        arr = np.asarray(value, dtype=np.float32)
        prog[name].write((arr.T if arr.ndim == 2 else arr).tobytes())  # matrices column-major
    vbo = mesa.buffer(np.hstack([pos, nrm]).astype("f4").tobytes())
    vao = mesa.vertex_array(prog, [(vbo, "4f 4f", "vPosition", "vNormal")])
    out = mesa.buffer(reserve=n * 8 * 4)
    vao.transform(out, mode=moderngl.POINTS)
    got = np.frombuffer(out.read(), dtype="f4").reshape(n, 8).astype(np.float64)
    clip, varyings = book.gouraud_blinn_phong.vertex({"vPosition": pos, "vNormal": nrm}, u)
    # Skip vertices on the L.N = 0 edge, where float32 and float64 may switch the specular term differently.
    eye = (model_view @ pos.T).T[:, :3]
    lvec = np.broadcast_to(light[:3], eye.shape) if light[3] == 0 else light[:3] - eye
    nn = (u["normalMatrix"] @ nrm[:, :3].T).T
    ln = np.sum(lvec * nn, axis=1) / (np.linalg.norm(lvec, axis=1) * np.linalg.norm(nn, axis=1))
    keep = np.abs(ln) > 1e-4
    assert keep.sum() > n * 0.9
    assert np.allclose(varyings["fColor"][keep], got[keep, :4], rtol=0, atol=2e-5)
    assert np.allclose(clip, got[:, 4:], rtol=1e-5, atol=1e-5)
    for resource in (out, vao, vbo, prog):
        resource.release()
