"""MV.js of the book in Python: vectors, row-major matrices, transformations, viewing, quaternions.

Angel & Shreiner's MV.js (chapters 2-5, Appendix C.8) mirrors GLSL's types in the application.
Here a vector (vec2/vec3/vec4) is a plain 1-D float64 numpy array and a matrix (mat2/mat3/mat4)
is a :class:`Mat`, a square 2-D float64 array whose ``.matrix`` is True (MV.js's flag), built
row-major: ``m[i][j]`` is row i, column j, and ``mult(m, v)`` is the column-vector product M v.
``flatten`` transposes matrices to the column-major order ``uniformMatrix4fv(loc, false, data)``
expects. Angles are in degrees, as in MV.js. Products are explicit elementwise sums (no BLAS),
so results are bit-identical on every machine. Both snake_case names and MV.js's camelCase
names (``lookAt``, ``rotateX``, ``normalMatrix``...) are provided.

Quaternions (4.14) are vec4s (q0, q1, q2, q3) with the scalar first, as the book writes them:
``quat(angle, axis)``, ``multq``, ``addq``, ``conjugateq``, ``inverseq``, ``rotateq``,
``quatToMatrix``, ``matrixToQuat`` and ``slerp`` (the names of the book's Exercise 4.28).

Where the book's printed formulas have slips this module follows OpenGL:
``perspective`` uses top = near * tan(fovy / 2); ``ortho(-1, 1, -1, 1, -1, 1)`` is
diag(1, 1, -1, 1); ``mix`` is GLSL's (1 - s) a + s b.
"""
from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

__all__ = [
    "Mat", "is_matrix", "vec2", "vec3", "vec4", "mat2", "mat3", "mat4",
    "add", "subtract", "mult", "scale", "scalem", "negate", "dot", "cross", "length",
    "normalize", "mix", "equal", "transpose", "det", "determinant", "inverse",
    "translate", "rotate", "rotate_x", "rotate_y", "rotate_z", "look_at", "ortho",
    "perspective", "frustum", "normal_matrix", "flatten", "sizeof", "radians",
    "quat", "multq", "addq", "conjugateq", "inverseq", "rotateq", "quat_to_matrix",
    "matrix_to_quat", "slerp",
    "rotateX", "rotateY", "rotateZ", "lookAt", "normalMatrix", "quatToMatrix", "matrixToQuat",
]

#: Bytes per MV.js type in a Float32Array, for buffer offsets (MV.js's ``sizeof``).
sizeof: dict[str, int] = {"vec2": 8, "vec3": 12, "vec4": 16, "mat2": 16, "mat3": 36, "mat4": 64}


class Mat(np.ndarray):
    """A square (2, 3 or 4) float64 matrix, row-major: ``m[i][j]`` is row i, column j.

    Indexing a row gives a plain 1-D vector view (so ``m[1][2] = 0`` writes into m); any numpy
    result that is not a square 2-D array decays to a plain ndarray, so a list of vectors is never
    mistaken for a matrix. ``a @ b`` is :func:`mult`.
    """

    matrix = True

    def __new__(cls, rows: Any) -> "Mat":
        arr = np.array(rows, dtype=np.float64)
        if arr.ndim != 2 or arr.shape[0] != arr.shape[1] or arr.shape[0] not in (2, 3, 4):
            raise ValueError(f"a matrix must be 2x2, 3x3 or 4x4, got shape {arr.shape}")
        return arr.view(cls)

    def __getitem__(self, key: Any) -> Any:
        return _decay(super().__getitem__(key))

    def __array_wrap__(self, arr: np.ndarray, context: Any = None, return_scalar: bool = False) -> Any:
        return _decay(super().__array_wrap__(arr, context, return_scalar))

    def __matmul__(self, other: Any) -> Any:
        return mult(self, other)


def _decay(r: Any) -> Any:
    """Keep Mat only for square 2-D results; everything else becomes a plain array or scalar."""
    if isinstance(r, Mat) and (r.ndim != 2 or r.shape[0] != r.shape[1]):
        return r.view(np.ndarray) if r.ndim else r.view(np.ndarray)[()]
    return r


def is_matrix(x: Any) -> bool:
    """True for MV.js matrices (MV.js tests ``x.matrix``)."""
    return isinstance(x, Mat)


def _components(args: Sequence[Any], what: str) -> list[float]:
    """Numbers and vectors (and matrices, row by row) flattened into one list of floats."""
    out: list[float] = []
    for a in args:
        try:
            arr = np.asarray(a, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise TypeError(f"{what}: argument {a!r} is not a number or a vector") from exc
        out.extend(arr.ravel().tolist())
    return out


def _vecn(n: int, args: Sequence[Any]) -> np.ndarray:
    comps = _components(args, f"vec{n}")
    # MV.js pads missing components with 0 (w with 1 for vec4) and drops extra ones.
    pad = [0.0, 0.0, 0.0, 1.0] if n == 4 else [0.0] * n
    comps = (comps + pad[len(comps):])[:n]
    return np.array(comps, dtype=np.float64)


def vec2(*args: Any) -> np.ndarray:
    """MV.js vec2: numbers/vectors flattened; missing components are 0, extra ones dropped."""
    return _vecn(2, args)


def vec3(*args: Any) -> np.ndarray:
    """MV.js vec3: numbers/vectors flattened; missing components are 0, extra ones dropped."""
    return _vecn(3, args)


def vec4(*args: Any) -> np.ndarray:
    """MV.js vec4: numbers/vectors flattened; missing x, y, z are 0 and a missing w is 1."""
    return _vecn(4, args)


def _matn(n: int, args: Sequence[Any]) -> Mat:
    if not args:
        return Mat(np.eye(n))
    if len(args) == 1:
        a = args[0]
        if isinstance(a, Mat):
            # GLSL matN(matM): upper-left block copied, the rest from the identity.
            out = np.eye(n)
            k = min(n, a.shape[0])
            out[:k, :k] = np.asarray(a)[:k, :k]
            return Mat(out)
        if np.ndim(a) == 0:
            return Mat(np.eye(n) * float(_components([a], f"mat{n}")[0]))
    comps = _components(args, f"mat{n}")
    if len(comps) != n * n:
        raise ValueError(f"mat{n}() needs 0, 1 or {n * n} components (row-major), got {len(comps)}")
    return Mat(np.array(comps).reshape(n, n))


def mat2(*args: Any) -> Mat:
    """MV.js mat2: identity; a scalar times the identity; 4 numbers or 2 vec2 rows, row-major."""
    return _matn(2, args)


def mat3(*args: Any) -> Mat:
    """MV.js mat3: identity; a scalar times the identity; 9 numbers or 3 vec3 rows, row-major."""
    return _matn(3, args)


def mat4(*args: Any) -> Mat:
    """MV.js mat4: identity; a scalar times the identity; 16 numbers or 4 vec4 rows, row-major.

    ``mat4(m)`` copies a matrix (a mat3 lands in the upper-left block, as GLSL's mat4(mat3)).
    """
    return _matn(4, args)


def _vec(x: Any, what: str) -> np.ndarray:
    if isinstance(x, Mat):
        raise TypeError(f"{what}: expected a vector, got a matrix")
    try:
        arr = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{what}: {x!r} is not a vector") from exc
    if arr.ndim != 1 or arr.size == 0:
        raise TypeError(f"{what}: expected a vector, got shape {arr.shape}")
    return arr


def _mat(x: Any, what: str) -> Mat:
    if not isinstance(x, Mat):
        raise TypeError(f"{what}: expected a matrix (mat2/mat3/mat4), got {type(x).__name__}")
    return x


def _operands(u: Any, v: Any, what: str) -> tuple[np.ndarray, np.ndarray, bool]:
    """Both matrices or both vectors of the same size (MV.js's add/subtract/mix rule)."""
    if is_matrix(u) != is_matrix(v):
        raise TypeError(f"{what}(): one operand is a matrix and the other is not")
    if is_matrix(u):
        a, b = np.asarray(u), np.asarray(v)
    else:
        a, b = _vec(u, what), _vec(v, what)
    if a.shape != b.shape:
        raise ValueError(f"{what}(): sizes differ ({a.shape} vs {b.shape})")
    return a, b, is_matrix(u)


def _wrap(arr: np.ndarray, matrix: bool) -> Any:
    return Mat(arr) if matrix else np.array(arr, dtype=np.float64)


def add(u: Any, v: Any) -> Any:
    """u + v for two matrices or two vectors of the same size."""
    a, b, m = _operands(u, v, "add")
    return _wrap(a + b, m)


def subtract(u: Any, v: Any) -> Any:
    """u - v for two matrices or two vectors of the same size."""
    a, b, m = _operands(u, v, "subtract")
    return _wrap(a - b, m)


def _matmat(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(n,n) @ (n,n) by explicit sums in a fixed order (no BLAS)."""
    out = a[:, 0:1] * b[0:1, :]
    for k in range(1, a.shape[1]):
        out = out + a[:, k:k + 1] * b[k:k + 1, :]
    return out


def _matvec(a: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(n,n) @ (n,) by explicit sums in a fixed order (no BLAS)."""
    out = a[:, 0] * v[0]
    for k in range(1, a.shape[1]):
        out = out + a[:, k] * v[k]
    return out


def mult(u: Any, v: Any) -> Any:
    """MV.js mult: matrix x matrix, matrix x column vector, vector x vector component-wise, or
    number x vector/matrix (the book's ``mult(d, diffuseProduct)``, 6.8.1, as :func:`scale`).

    Component-wise products are how the book forms ambientProduct etc. (6.8.1).
    """
    if np.ndim(u) == 0 and np.ndim(v) != 0:
        return scale(u, v)
    if np.ndim(u) == 0 or np.ndim(v) == 0:
        raise TypeError("mult(): operands must be matrices or vectors, or a number first (mult(s, v))")
    if is_matrix(u):
        a = np.asarray(u)
        if is_matrix(v):
            b = np.asarray(v)
            if a.shape != b.shape:
                raise ValueError(f"mult(): matrix sizes differ ({a.shape} vs {b.shape})")
            return Mat(_matmat(a, b))
        x = _vec(v, "mult")
        if x.size != a.shape[1]:
            raise ValueError(f"mult(): a mat{a.shape[0]} needs a vec{a.shape[0]}, got {x.size} components")
        return _matvec(a, x)
    if is_matrix(v):
        raise TypeError("mult(): vector times matrix is not defined; use mult(transpose(m), v)")
    a, b, _ = _operands(u, v, "mult")
    return a * b


def scalem(*args: Any) -> Mat:
    """Scale matrix: ``scalem(x, y, z)`` or ``scalem(vec3)`` (MV.js's name for the matrix form)."""
    comps = _components(args, "scalem")
    if len(comps) != 3:
        raise ValueError(f"scalem() needs three factors, got {len(comps)}")
    return Mat(np.diag(comps + [1.0]))


def scale(*args: Any) -> Any:
    """``scale(s, u)``: scalar times vector (or matrix), as MV.js.

    The book also writes ``scale(scaleVector)`` / ``scale(x, y, z)`` for the scale matrix
    (4.11.3); those forms return :func:`scalem`.
    """
    if len(args) == 2 and np.ndim(args[0]) == 0:
        s = float(args[0])
        if is_matrix(args[1]):
            return Mat(np.asarray(args[1]) * s)
        return _vec(args[1], "scale") * s
    return scalem(*args)


def negate(u: Any) -> Any:
    """-u for a vector or a matrix."""
    if is_matrix(u):
        return Mat(-np.asarray(u))
    return -_vec(u, "negate")


def dot(u: Any, v: Any) -> float:
    """Dot product of two vectors of the same length, summed left to right."""
    a, b, m = _operands(u, v, "dot")
    if m:
        raise TypeError("dot(): operands must be vectors")
    s = 0.0
    for x, y in zip(a.tolist(), b.tolist()):
        s += x * y
    return s


def cross(u: Any, v: Any) -> np.ndarray:
    """Cross product of the first three components (a vec3), as MV.js; vec4 inputs are allowed."""
    a, b = _vec(u, "cross"), _vec(v, "cross")
    if a.size < 3 or b.size < 3:
        raise ValueError("cross(): both vectors need at least three components")
    ax, ay, az = a[:3].tolist()
    bx, by, bz = b[:3].tolist()
    return np.array([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx])


def length(u: Any) -> float:
    """Euclidean length of a vector."""
    return math.sqrt(dot(u, u))


def normalize(u: Any, exclude_last_component: bool = False) -> np.ndarray:
    """Unit vector along u; with ``exclude_last_component`` (MV.js's flag) w is kept as is.

    A zero vector has no direction: ValueError (MV.js would return NaNs).
    """
    a = _vec(u, "normalize").copy()
    part = a[:-1] if exclude_last_component else a
    n = length(part)
    if n == 0.0 or not math.isfinite(n):
        raise ValueError(f"normalize(): vector {a.tolist()} has zero or non-finite length")
    part /= n
    return a


def mix(u: Any, v: Any, s: float) -> Any:
    """GLSL mix: (1 - s) u + s v (2.2 prints it as s a + (1 - s) b, reversed)."""
    if np.ndim(s) != 0:
        raise TypeError("mix(u, v, s): s must be a number (GLSL order: mix(a, b, 0.5))")
    a, b, m = _operands(u, v, "mix")
    s = float(s)
    return _wrap((1.0 - s) * a + s * b, m)


def equal(u: Any, v: Any) -> bool:
    """True when u and v are both matrices or both vectors with identical components."""
    if is_matrix(u) != is_matrix(v):
        return False
    a, b = np.asarray(u, dtype=np.float64), np.asarray(v, dtype=np.float64)
    return a.shape == b.shape and bool(np.all(a == b))


def transpose(m: Any) -> Mat:
    """Transpose of a matrix."""
    return Mat(np.asarray(_mat(m, "transpose")).T)


def _det3(a: list[list[float]]) -> float:
    return (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))


def _minors4(a: list[list[float]]) -> tuple[list[float], list[float]]:
    """The 2x2 minors of rows 0-1 (s) and rows 2-3 (c) used by Laplace expansion of a 4x4."""
    s = [a[0][0] * a[1][1] - a[1][0] * a[0][1], a[0][0] * a[1][2] - a[1][0] * a[0][2],
         a[0][0] * a[1][3] - a[1][0] * a[0][3], a[0][1] * a[1][2] - a[1][1] * a[0][2],
         a[0][1] * a[1][3] - a[1][1] * a[0][3], a[0][2] * a[1][3] - a[1][2] * a[0][3]]
    c = [a[2][0] * a[3][1] - a[3][0] * a[2][1], a[2][0] * a[3][2] - a[3][0] * a[2][2],
         a[2][0] * a[3][3] - a[3][0] * a[2][3], a[2][1] * a[3][2] - a[3][1] * a[2][2],
         a[2][1] * a[3][3] - a[3][1] * a[2][3], a[2][2] * a[3][3] - a[3][2] * a[2][3]]
    return s, c


def det(m: Any) -> float:
    """Determinant of a mat2/mat3/mat4 by cofactor expansion (book 4.11.2 calls it determinant)."""
    a = np.asarray(_mat(m, "det")).tolist()
    n = len(a)
    if n == 2:
        return a[0][0] * a[1][1] - a[0][1] * a[1][0]
    if n == 3:
        return _det3(a)
    s, c = _minors4(a)
    return s[0] * c[5] - s[1] * c[4] + s[2] * c[3] + s[3] * c[2] - s[4] * c[1] + s[5] * c[0]


determinant = det


def inverse(m: Any) -> Mat:
    """Inverse of a mat2/mat3/mat4 by the adjugate; a singular matrix raises ValueError."""
    d = det(m)
    if d == 0.0 or not math.isfinite(d):
        raise ValueError("inverse(): matrix is singular")
    a = np.asarray(m).tolist()
    n = len(a)
    if n == 2:
        adj = [[a[1][1], -a[0][1]], [-a[1][0], a[0][0]]]
    elif n == 3:
        adj = [[a[(j + 1) % 3][(i + 1) % 3] * a[(j + 2) % 3][(i + 2) % 3]
                - a[(j + 1) % 3][(i + 2) % 3] * a[(j + 2) % 3][(i + 1) % 3]
                for j in range(3)] for i in range(3)]
    else:
        s, c = _minors4(a)
        adj = [
            [a[1][1] * c[5] - a[1][2] * c[4] + a[1][3] * c[3],
             -a[0][1] * c[5] + a[0][2] * c[4] - a[0][3] * c[3],
             a[3][1] * s[5] - a[3][2] * s[4] + a[3][3] * s[3],
             -a[2][1] * s[5] + a[2][2] * s[4] - a[2][3] * s[3]],
            [-a[1][0] * c[5] + a[1][2] * c[2] - a[1][3] * c[1],
             a[0][0] * c[5] - a[0][2] * c[2] + a[0][3] * c[1],
             -a[3][0] * s[5] + a[3][2] * s[2] - a[3][3] * s[1],
             a[2][0] * s[5] - a[2][2] * s[2] + a[2][3] * s[1]],
            [a[1][0] * c[4] - a[1][1] * c[2] + a[1][3] * c[0],
             -a[0][0] * c[4] + a[0][1] * c[2] - a[0][3] * c[0],
             a[3][0] * s[4] - a[3][1] * s[2] + a[3][3] * s[0],
             -a[2][0] * s[4] + a[2][1] * s[2] - a[2][3] * s[0]],
            [-a[1][0] * c[3] + a[1][1] * c[1] - a[1][2] * c[0],
             a[0][0] * c[3] - a[0][1] * c[1] + a[0][2] * c[0],
             -a[3][0] * s[3] + a[3][1] * s[1] - a[3][2] * s[0],
             a[2][0] * s[3] - a[2][1] * s[1] + a[2][2] * s[0]],
        ]
    return Mat(np.array(adj) / d)


def radians(degrees: float) -> float:
    """Degrees to radians (MV.js: degrees * PI / 180)."""
    return degrees * math.pi / 180.0


def _xyz(args: Sequence[Any], what: str) -> list[float]:
    comps = _components(args, what)
    if len(comps) != 3:
        raise ValueError(f"{what}() needs x, y, z or a vec3, got {len(comps)} components")
    return comps


def translate(*args: Any) -> Mat:
    """Translation matrix: ``translate(x, y, z)`` or ``translate(vec3)``.

    The book's 4.11.4 also writes ``translate(ctm, d)``, meaning ``mult(ctm, translate(d))``.
    """
    if args and is_matrix(args[0]):
        return mult(args[0], translate(*args[1:]))
    x, y, z = _xyz(args, "translate")
    return mat4(1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z, 0, 0, 0, 1)


def rotate(angle: float, *axis: Any) -> Mat:
    """Rotation by ``angle`` degrees about ``axis`` (a vec3, or x, y, z) through the origin.

    Right-handed: a positive angle turns counter-clockwise looking down the axis at the origin.
    """
    x, y, z = normalize(_xyz(axis, "rotate")).tolist()
    c, s = math.cos(radians(angle)), math.sin(radians(angle))
    omc = 1.0 - c
    return mat4(x * x * omc + c, x * y * omc - z * s, x * z * omc + y * s, 0.0,
                x * y * omc + z * s, y * y * omc + c, y * z * omc - x * s, 0.0,
                x * z * omc - y * s, y * z * omc + x * s, z * z * omc + c, 0.0,
                0.0, 0.0, 0.0, 1.0)


def rotate_x(theta: float) -> Mat:
    """Rotation by theta degrees about the x axis."""
    c, s = math.cos(radians(theta)), math.sin(radians(theta))
    return mat4(1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 0, 0, 0, 0, 1)


def rotate_y(theta: float) -> Mat:
    """Rotation by theta degrees about the y axis."""
    c, s = math.cos(radians(theta)), math.sin(radians(theta))
    return mat4(c, 0, s, 0, 0, 1, 0, 0, -s, 0, c, 0, 0, 0, 0, 1)


def rotate_z(theta: float) -> Mat:
    """Rotation by theta degrees about the z axis."""
    c, s = math.cos(radians(theta)), math.sin(radians(theta))
    return mat4(c, -s, 0, 0, s, c, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1)


def look_at(eye: Any, at: Any, up: Any) -> Mat:
    """Camera (model-view) matrix: eye to the origin, at onto the -z axis, up in the y-z plane (5.3.3).

    ``eye == at`` gives the identity, as in MV.js; an up vector parallel to the view raises.
    """
    e, a, u = (_vec(x, "lookAt") for x in (eye, at, up))
    if e.size != 3 or a.size != 3 or u.size != 3:
        raise ValueError("lookAt(): eye, at and up must be vec3")
    if equal(e, a):
        return mat4()
    v = normalize(subtract(a, e))
    try:
        n = normalize(cross(v, u))
    except ValueError:
        raise ValueError("lookAt(): up is parallel to the view direction (or zero)") from None
    u2 = normalize(cross(n, v))
    v = negate(v)
    return mat4(vec4(n, -dot(n, e)), vec4(u2, -dot(u2, e)), vec4(v, -dot(v, e)), vec4())


def _check_range(what: str, **pairs: tuple[float, float]) -> None:
    for name, (lo, hi) in pairs.items():
        if lo == hi:
            raise ValueError(f"{what}(): {name} planes coincide ({lo})")


def ortho(left: float, right: float, bottom: float, top: float, near: float, far: float) -> Mat:
    """Orthographic projection of the box to the cube [-1, 1]^3 (5.4.4), z negated like glOrtho."""
    _check_range("ortho", left_right=(left, right), bottom_top=(bottom, top), near_far=(near, far))
    w, h, d = right - left, top - bottom, far - near
    return mat4(2.0 / w, 0, 0, -(left + right) / w,
                0, 2.0 / h, 0, -(top + bottom) / h,
                0, 0, -2.0 / d, -(near + far) / d,
                0, 0, 0, 1)


def frustum(left: float, right: float, bottom: float, top: float, near: float, far: float) -> Mat:
    """Perspective projection of the frustum to the clip cube, as glFrustum (5.6.1, 5.7.2)."""
    _check_range("frustum", left_right=(left, right), bottom_top=(bottom, top), near_far=(near, far))
    if near <= 0 or far <= 0:
        raise ValueError("frustum(): near and far must be positive")
    w, h, d = right - left, top - bottom, far - near
    return mat4(2.0 * near / w, 0, (right + left) / w, 0,
                0, 2.0 * near / h, (top + bottom) / h, 0,
                0, 0, -(far + near) / d, -2.0 * far * near / d,
                0, 0, -1, 0)


def perspective(fovy: float, aspect: float, near: float, far: float) -> Mat:
    """Symmetric perspective projection, fovy in degrees (5.6.1, 5.7.2).

    Uses top = near * tan(fovy / 2), not the misprinted tan(fovy).
    """
    if not 0.0 < fovy < 180.0:
        raise ValueError(f"perspective(): fovy must lie in (0, 180) degrees, got {fovy}")
    if aspect == 0:
        raise ValueError("perspective(): aspect must be non-zero")
    if near <= 0 or far <= 0 or near == far:
        raise ValueError("perspective(): near and far must be positive and different")
    f = 1.0 / math.tan(radians(fovy) / 2.0)
    d = far - near
    return mat4(f / aspect, 0, 0, 0,
                0, f, 0, 0,
                0, 0, -(near + far) / d, -2.0 * near * far / d,
                0, 0, -1, 0)


def normal_matrix(m: Any, as_mat3: bool = False) -> Mat:
    """Normal matrix: inverse transpose of the upper-left 3x3 of a model-view matrix (6.8.3).

    With ``as_mat3`` (MV.js's ``flag``) the mat3 is returned; otherwise it sits in the upper-left
    block of a mat4 with no translation, so ``mult(N, vec4(n, 0))`` transforms a normal.
    For an affine m this equals MV.js's ``inverse(transpose(m))`` in the upper 3x3.
    """
    a = np.asarray(_mat(m, "normalMatrix"))
    if a.shape[0] < 3:
        raise ValueError("normalMatrix(): needs a mat3 or mat4")
    n3 = transpose(inverse(Mat(a[:3, :3])))
    return n3 if as_mat3 else mat4(n3)


def _flat_parts(v: Any, out: list[np.ndarray]) -> None:
    if isinstance(v, Mat):
        out.append(np.asarray(v).T.ravel())
    elif isinstance(v, (list, tuple)):
        for item in v:
            _flat_parts(item, out)
    else:
        try:
            out.append(np.asarray(v, dtype=np.float64).ravel())
        except (TypeError, ValueError) as exc:
            raise TypeError(f"flatten(): {v!r} is not a number, vector or matrix") from exc


def flatten(v: Any) -> np.ndarray:
    """Data for bufferData/uniform*fv as a float32 array (MV.js flatten).

    Matrices are transposed to column-major order, as uniformMatrix4fv(loc, false, ...) expects;
    a list (or 2-D array) of vectors is laid out one vector after the other.
    """
    parts: list[np.ndarray] = []
    _flat_parts(v, parts)
    if not parts:
        return np.zeros(0, dtype=np.float32)
    return np.concatenate(parts).astype(np.float32)


# --- quaternions (4.14): vec4 (q0, q1, q2, q3) with the scalar q0 first, as the book writes them.

def quat(angle: float, axis: Any) -> np.ndarray:
    """Unit quaternion (cos(theta/2), sin(theta/2) v) rotating by ``angle`` degrees about ``axis``."""
    v = normalize(_xyz([axis], "quat"))
    half = radians(angle) / 2.0
    return np.array([math.cos(half)] + (v * math.sin(half)).tolist())


def _q(x: Any, what: str) -> np.ndarray:
    a = _vec(x, what)
    if a.size != 4:
        raise ValueError(f"{what}(): a quaternion has 4 components (q0, q1, q2, q3), got {a.size}")
    return a


def multq(a: Any, b: Any) -> np.ndarray:
    """Quaternion product ab = (q0 p0 - q.p, q0 p + p0 q + q x p) for a = (q0, q), b = (p0, p)."""
    qa, qb = _q(a, "multq"), _q(b, "multq")
    q0, p0 = float(qa[0]), float(qb[0])
    q, p = qa[1:], qb[1:]
    return np.array([q0 * p0 - dot(q, p)] + (q0 * p + p0 * q + cross(q, p)).tolist())


def addq(a: Any, b: Any) -> np.ndarray:
    """Quaternion sum."""
    return _q(a, "addq") + _q(b, "addq")


def conjugateq(a: Any) -> np.ndarray:
    """Conjugate (q0, -q); the inverse of a unit quaternion."""
    q = _q(a, "conjugateq")
    return np.array([q[0], -q[1], -q[2], -q[3]])


def inverseq(a: Any) -> np.ndarray:
    """Inverse (q0, -q) / |a|^2; the zero quaternion raises ValueError."""
    n2 = dot(_q(a, "inverseq"), a)
    if n2 == 0.0:
        raise ValueError("inverseq(): the zero quaternion has no inverse")
    return conjugateq(a) / n2


def rotateq(r: Any, p: Any) -> np.ndarray:
    """Rotate the point p (vec3, or vec4 whose w is kept) by the quaternion r: r (0, p) r^-1."""
    pv = _vec(p, "rotateq")
    if pv.size not in (3, 4):
        raise ValueError("rotateq(): the point must be a vec3 or vec4")
    rotated = multq(multq(r, [0.0] + pv[:3].tolist()), inverseq(r))[1:]
    return rotated if pv.size == 3 else np.append(rotated, pv[3])


def quat_to_matrix(r: Any) -> Mat:
    """The mat4 rotation of the quaternion r (normalized first), the matrix of 4.14.2."""
    q = _q(r, "quatToMatrix")
    n = length(q)
    if n == 0.0:
        raise ValueError("quatToMatrix(): the zero quaternion is not a rotation")
    w, x, y, z = (q / n).tolist()
    return mat4(1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y), 0,
                2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x), 0,
                2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y), 0,
                0, 0, 0, 1)


def matrix_to_quat(m: Any) -> np.ndarray:
    """Unit quaternion (with q0 >= 0) of the rotation in a mat3 or a mat4's upper-left 3x3.

    Shepperd's method (largest diagonal term first) for accuracy; a matrix that is not a rotation
    (not orthonormal within 1e-6, or a reflection) raises ValueError.
    """
    a = np.asarray(_mat(m, "matrixToQuat"))
    if a.shape[0] < 3:
        raise ValueError("matrixToQuat(): needs a mat3 or mat4")
    r = Mat(a[:3, :3])
    gram = np.asarray(mult(transpose(r), r))
    if not np.all(np.abs(gram - np.eye(3)) <= 1e-6) or det(r) <= 0:
        raise ValueError("matrixToQuat(): the matrix is not a rotation")
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = np.asarray(r).tolist()
    tr = m00 + m11 + m22
    if tr > 0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = [s / 4, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s]
    elif m00 > m11 and m00 > m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        q = [(m21 - m12) / s, s / 4, (m01 + m10) / s, (m02 + m20) / s]
    elif m11 > m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        q = [(m02 - m20) / s, (m01 + m10) / s, s / 4, (m12 + m21) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
        q = [(m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, s / 4]
    out = np.array(q)
    out = -out if out[0] < 0 else out
    return out / length(out)


def slerp(a: Any, b: Any, t: float) -> np.ndarray:
    """Spherical linear interpolation between unit quaternions along the shorter arc (Shoemake).

    t = 0 gives a, t = 1 gives b (or -b, the same rotation); nearly equal inputs fall back to a
    normalized linear blend.
    """
    qa = normalize(_q(a, "slerp"))
    qb = normalize(_q(b, "slerp"))
    d = dot(qa, qb)
    if d < 0.0:
        qb, d = -qb, -d
    if d > 1.0 - 1e-12:
        return normalize((1.0 - t) * qa + t * qb)
    theta = math.acos(d)
    s = math.sin(theta)
    return (math.sin((1.0 - t) * theta) / s) * qa + (math.sin(t * theta) / s) * qb


# MV.js spellings.
rotateX = rotate_x
rotateY = rotate_y
rotateZ = rotate_z
lookAt = look_at
normalMatrix = normal_matrix
quatToMatrix = quat_to_matrix
matrixToQuat = matrix_to_quat
