"""Mitsuba's texture parameterisations of the built-in shapes, from object-space hit points.

Our built-in shapes are tessellated, but their UVs are computed from the hit point mapped back
to the shape's object space, so they are exact (no seam where the tessellation wraps around):

- sphere (unit, centred): u = atan2(y, x)/2π in [0, 1), v = θ/π with θ from +z;
- rectangle ([-1, 1]² in z = 0): u = (x + 1)/2, v = (y + 1)/2;
- disk (unit, z = 0): u = r, v = φ/2π in [0, 1);
- cylinder (unit radius, z from 0 to 1): u = φ/2π, v = z;
- cube ([-1, 1]³): per face, (u, v) of its two in-face coordinates as Mitsuba orders them:
  +Z ((y+1)/2, (x+1)/2), −Z ((1−y)/2, (x+1)/2), +X ((y+1)/2, (1−z)/2), −X ((y+1)/2, (z+1)/2),
  +Y ((1−x)/2, (1−z)/2), −Y ((z+1)/2, (x+1)/2).

Each function takes object-space points p (3, m) float64 and returns uv (2, m) float32.
`UV_TANGENTS` holds, per shape, the surface tangents ∂p/∂u, ∂p/∂v (3, m) float64 in object
space at the same points: the derivatives of the inverse of that parameterisation, as Mitsuba
computes `dp_du`/`dp_dv` for its analytic shapes (the shading frame's first axis follows ∂p/∂u,
and bump maps perturb both).
"""
from __future__ import annotations

import numpy as np


def _frac_angle(y, x):
    return np.mod(np.arctan2(y, x) / (2 * np.pi), 1.0)


def sphere_uv(p: np.ndarray) -> np.ndarray:
    r = np.sqrt((p * p).sum(0))
    z = np.clip(p[2] / np.where(r > 0, r, 1.0), -1.0, 1.0)
    return np.stack([_frac_angle(p[1], p[0]), np.arccos(z) / np.pi]).astype(np.float32)


def rectangle_uv(p: np.ndarray) -> np.ndarray:
    return np.stack([(p[0] + 1) / 2, (p[1] + 1) / 2]).astype(np.float32)


def disk_uv(p: np.ndarray) -> np.ndarray:
    return np.stack([np.hypot(p[0], p[1]), _frac_angle(p[1], p[0])]).astype(np.float32)


def cylinder_uv(p: np.ndarray) -> np.ndarray:
    return np.stack([_frac_angle(p[1], p[0]), p[2]]).astype(np.float32)


def cube_uv(p: np.ndarray) -> np.ndarray:
    x, y, z = p
    # the face is the axis the point is farthest along
    axis = np.argmax(np.abs(p), axis=0)
    positive = np.take_along_axis(p, axis[None, :], 0)[0] > 0
    face_uv = {
        (2, True): ((y + 1) / 2, (x + 1) / 2), (2, False): ((1 - y) / 2, (x + 1) / 2),
        (0, True): ((y + 1) / 2, (1 - z) / 2), (0, False): ((y + 1) / 2, (z + 1) / 2),
        (1, True): ((1 - x) / 2, (1 - z) / 2), (1, False): ((z + 1) / 2, (x + 1) / 2),
    }
    uv = np.zeros((2, p.shape[1]))
    for (a, pos), (u, v) in face_uv.items():
        on = (axis == a) & (positive == pos)
        uv[0, on], uv[1, on] = u[on], v[on]
    return uv.astype(np.float32)


UV_MAPS = {"sphere": sphere_uv, "rectangle": rectangle_uv, "disk": disk_uv,
           "cylinder": cylinder_uv, "cube": cube_uv}


def _azimuth_tangent(p):
    """∂p/∂φ·2π for φ = 2πu about the z axis: 2π(−y, x, 0)."""
    return 2 * np.pi * np.stack([-p[1], p[0], np.zeros_like(p[0])])


def sphere_tangents(p: np.ndarray):
    r = np.sqrt((p * p).sum(0))
    q = p / np.where(r > 0, r, 1.0)
    rho = np.hypot(q[0], q[1])
    safe = np.where(rho > 0, rho, 1.0)
    cos_phi, sin_phi = np.where(rho > 0, q[0] / safe, 1.0), np.where(rho > 0, q[1] / safe, 0.0)
    # p = (sin θ cos φ, sin θ sin φ, cos θ), θ = πv: ∂p/∂v = π(cos θ cos φ, cos θ sin φ, −sin θ)
    dp_dv = np.pi * np.stack([q[2] * cos_phi, q[2] * sin_phi, -rho])
    return _azimuth_tangent(q), dp_dv


def rectangle_tangents(p: np.ndarray):
    m = p.shape[1]
    return (np.tile(np.array([[2.0], [0.0], [0.0]]), (1, m)),
            np.tile(np.array([[0.0], [2.0], [0.0]]), (1, m)))


def disk_tangents(p: np.ndarray):
    r = np.hypot(p[0], p[1])
    safe = np.where(r > 0, r, 1.0)
    # u = r: the radial direction; v = φ/2π: the azimuth
    dp_du = np.stack([np.where(r > 0, p[0] / safe, 1.0), np.where(r > 0, p[1] / safe, 0.0),
                      np.zeros_like(r)])
    return dp_du, _azimuth_tangent(p)


def cylinder_tangents(p: np.ndarray):
    m = p.shape[1]
    return _azimuth_tangent(p), np.tile(np.array([[0.0], [0.0], [1.0]]), (1, m))


def cube_tangents(p: np.ndarray):
    axis = np.argmax(np.abs(p), axis=0)
    positive = np.take_along_axis(p, axis[None, :], 0)[0] > 0
    # per face, the object-space step of (u, v) from `cube_uv` inverted: u = (y+1)/2 gives
    # ∂p/∂u = 2 ŷ, u = (1−y)/2 gives −2 ŷ, and so on
    e = np.eye(3) * 2
    face_tangents = {
        (2, True): (e[1], e[0]), (2, False): (-e[1], e[0]),
        (0, True): (e[1], -e[2]), (0, False): (e[1], e[2]),
        (1, True): (-e[0], -e[2]), (1, False): (e[2], e[0]),
    }
    dp_du, dp_dv = np.zeros((3, p.shape[1])), np.zeros((3, p.shape[1]))
    for (a, pos), (tu, tv) in face_tangents.items():
        on = (axis == a) & (positive == pos)
        dp_du[:, on], dp_dv[:, on] = tu[:, None], tv[:, None]
    return dp_du, dp_dv


UV_TANGENTS = {"sphere": sphere_tangents, "rectangle": rectangle_tangents, "disk": disk_tangents,
               "cylinder": cylinder_tangents, "cube": cube_tangents}


def triangle_tangents(e1: np.ndarray, e2: np.ndarray, uv0, uv1, uv2):
    """∂p/∂u, ∂p/∂v (T, 3) of triangles with edges e1 = p1 − p0, e2 = p2 − p0 (T, 3) and corner
    uv (T, 2): the solution of e1 = Δu₁·∂p/∂u + Δv₁·∂p/∂v, e2 = Δu₂·∂p/∂u + Δv₂·∂p/∂v.
    Returns also `valid` (T,): False where the uv triangle is degenerate (the caller then picks
    any two tangents perpendicular to the normal, as Mitsuba does)."""
    d1, d2 = (uv1 - uv0).astype(np.float64), (uv2 - uv0).astype(np.float64)
    det = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    valid = det != 0
    inv = np.where(valid, 1.0 / np.where(valid, det, 1.0), 0.0)[:, None]
    dp_du = (d2[:, 1:2] * e1 - d1[:, 1:2] * e2) * inv
    dp_dv = (d1[:, 0:1] * e2 - d2[:, 0:1] * e1) * inv
    return dp_du, dp_dv, valid
