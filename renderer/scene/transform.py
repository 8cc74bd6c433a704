"""4×4 affine transforms with Mitsuba 3's conventions, in float64.

A transform maps object space to world space and acts on column vectors: a point p becomes
`M @ [p, 1]`. Building a transform step by step follows Mitsuba's XML `<transform>`: each new
step is applied *after* the ones before it, so a `<scale>` followed by a `<translate>` gives
`M = translate @ scale` (scale first, then move).

Normals do not transform like points: a normal n becomes `(M⁻¹)ᵀ n` (then renormalised), which
keeps it perpendicular to the transformed surface even under non-uniform scaling.

The helpers raise `ValueError` with a one-line reason; the scene loaders turn it into a
`SceneError` that names the element or key.
"""
from __future__ import annotations

import math

import numpy as np


def _vec3(v, what: str) -> np.ndarray:
    a = np.asarray(v, np.float64).reshape(-1)
    if a.size == 1:
        a = np.repeat(a, 3)
    if a.size != 3:
        raise ValueError(f"{what} needs 3 components, got {a.size}")
    if not np.isfinite(a).all():
        raise ValueError(f"{what} is not finite: {a.tolist()}")
    return a


def identity() -> np.ndarray:
    """The 4×4 identity."""
    return np.eye(4)


def translate(v) -> np.ndarray:
    """Translation by the 3-vector v."""
    m = np.eye(4)
    m[:3, 3] = _vec3(v, "translate")
    return m


def scale(v) -> np.ndarray:
    """Scaling by a scalar (uniform) or a 3-vector (per axis)."""
    return np.diag(np.append(_vec3(v, "scale"), 1.0))


def rotate(axis, angle_deg: float) -> np.ndarray:
    """Right-handed rotation by `angle_deg` degrees around `axis` (normalised here).

    Rodrigues' formula: R = cos θ·I + sin θ·[a]ₓ + (1 − cos θ)·a aᵀ.
    """
    a = _vec3(axis, "rotate axis")
    length = float(np.linalg.norm(a))
    if length == 0:
        raise ValueError("rotate axis is the zero vector")
    a = a / length
    angle = float(angle_deg)
    if not math.isfinite(angle):
        raise ValueError(f"rotate angle is not finite: {angle}")
    theta = math.radians(angle)
    c, s = math.cos(theta), math.sin(theta)
    cross = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    m = np.eye(4)
    m[:3, :3] = c * np.eye(3) + s * cross + (1 - c) * np.outer(a, a)
    return m


def coordinate_system(n) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors (s, t) completing the unit vector n to an orthonormal basis.

    The branch-free construction of Duff et al. (2017), which Mitsuba uses too; `look_at` takes
    `s` as the up vector when none is given.
    """
    n = np.asarray(n, np.float64)
    sign = math.copysign(1.0, n[2])
    a = -1.0 / (sign + n[2])
    b = n[0] * n[1] * a
    s = np.array([1.0 + sign * n[0] * n[0] * a, sign * b, -sign * n[0]])
    t = np.array([b, sign + n[1] * n[1] * a, -n[1]])
    return s, t


def look_at(origin, target, up=None) -> np.ndarray:
    """Camera-to-world transform looking from `origin` toward `target`.

    Columns [left, new_up, dir, origin] with dir = normalize(target − origin),
    left = normalize(cross(up, dir)) and new_up = cross(dir, left), as Mitsuba. Without `up`
    (or with a zero one) an arbitrary perpendicular is chosen as Mitsuba does.
    """
    o = _vec3(origin, "look_at origin")
    d = _vec3(target, "look_at target") - o
    length = float(np.linalg.norm(d))
    if length == 0:
        raise ValueError("look_at origin and target are the same point")
    d /= length
    u = None if up is None else _vec3(up, "look_at up")
    if u is None or not np.any(u):
        u = coordinate_system(d)[0]
    left = np.cross(u, d)
    left_length = float(np.linalg.norm(left))
    if left_length < 1e-12 * float(np.linalg.norm(u)):
        raise ValueError("look_at up vector is parallel to the viewing direction")
    left /= left_length
    new_up = np.cross(d, left)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = left, new_up, d, o
    return m


def as_matrix(value) -> np.ndarray:
    """A 4×4 float64 copy of `value`.

    Accepts anything array-like of 16 numbers (nested lists, numpy arrays, the helpers above)
    or an object with a `.matrix` attribute (Mitsuba's `ScalarTransform4f`); a 3×3 matrix is
    embedded as the linear part. Raises ValueError for other shapes or non-finite entries.
    """
    if hasattr(value, "matrix") and not isinstance(value, np.ndarray):
        value = value.matrix
    try:
        m = np.array(value, np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"expected a 4x4 matrix, got {type(value).__name__}") from None
    if m.shape == (3, 3):
        full = np.eye(4)
        full[:3, :3] = m
        m = full
    elif m.size == 16:
        m = m.reshape(4, 4)
    else:
        raise ValueError(f"expected a 4x4 matrix (16 numbers), got shape {m.shape}")
    if not np.isfinite(m).all():
        raise ValueError("the matrix has non-finite entries (NaN or Inf)")
    return m


_LAST_ROW = np.array([0.0, 0.0, 0.0, 1.0])


def check_affine(m: np.ndarray) -> None:
    """Raise ValueError unless `m` is a finite, invertible affine transform.

    Singular means the 3×3 linear part squashes space onto a plane, a line or a point (a scale
    of 0, say): normals are then undefined and surfaces lose their area.
    """
    if not np.isfinite(m).all():
        raise ValueError("the matrix has non-finite entries (NaN or Inf)")
    # |m[3] − (0 0 0 1)| ≤ 1e-9 entry by entry (np.allclose costs 40× more: once per shape)
    if np.abs(m[3] - _LAST_ROW).max() > 1e-9:
        raise ValueError(f"the last row must be 0 0 0 1 (an affine transform), got {m[3].tolist()}")
    linear = m[:3, :3]
    size = float(np.abs(linear).max())
    det = determinant3(linear)
    if size == 0 or abs(det) <= 1e-12 * size ** 3:
        raise ValueError(f"the matrix is singular (determinant {det:.3g}): it flattens space, "
                         "for example a scale of 0")


def determinant3(a: np.ndarray) -> float:
    """det of a 3×3 matrix by cofactors along its first row, in Python floats (a fifth of
    np.linalg.det's cost on one small matrix; its sign and size are what the loader tests)."""
    (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = a.tolist()
    return (a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20)
            + a02 * (a10 * a21 - a11 * a20))


def normal_matrix(m: np.ndarray) -> np.ndarray:
    """The 3×3 matrix (M⁻¹)ᵀ that transforms normals."""
    return np.linalg.inv(m[:3, :3]).T


def apply_points(m: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Transform points p (n, 3): rotation/scale then translation."""
    return p @ m[:3, :3].T + m[:3, 3]


def apply_normals(m: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Transform unit normals n (n, 3) by (M⁻¹)ᵀ and renormalise them."""
    out = n @ normal_matrix(m).T
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def has_scale(m: np.ndarray, tol: float = 1e-3) -> bool:
    """True when a column of the linear part is not unit length (Mitsuba's test for cameras)."""
    return bool(np.any(np.abs(np.linalg.norm(m[:3, :3], axis=0) - 1) > tol))


def is_similarity(m: np.ndarray, tol: float = 1e-5) -> bool:
    """True for rotation + uniform scale (+ translation, possibly a mirror): no shear or stretch."""
    linear = m[:3, :3]
    gram = linear.T @ linear
    s2 = float(np.trace(gram)) / 3
    return bool(np.allclose(gram, s2 * np.eye(3), rtol=0, atol=tol * s2))
