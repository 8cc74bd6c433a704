"""Sampling a triangle by the solid angle it subtends (Arvo 1995).

Seen from a shading point x, a triangle covers a spherical triangle on the unit sphere around x,
with corners a, b, c (the unit vectors toward its vertices). Area sampling draws points uniformly
on the triangle, so the density per steradian, r²/(A·|cos θ_light|), varies across a large or
nearby light and with it the estimate. Sampling the spherical triangle uniformly gives the
constant density 1/Ω per steradian, where Ω is the triangle's solid angle: the r² and cos θ_light
factors of the direct-light integral are then exact, and only the BSDF's cos θ_i · f varies.

Arvo's construction (J. Arvo, "Stratified sampling of spherical triangles", SIGGRAPH 1995):
with α, β, γ the spherical triangle's angles at a, b, c, its area is Ω = α + β + γ − π (Girard).
u₀ chooses the sub-triangle (a, b, ĉ) of area u₀·Ω, whose corner ĉ lies on the arc from a to c;
u₁ then chooses a point on the arc from b to ĉ, with the cosine to b linear in u₁, which makes
the density uniform in solid angle. All of it in float64: the closed forms cancel digits near
small or thin triangles. Below `MIN_SOLID_ANGLE` (a far or edge-on triangle) the construction
loses accuracy and area sampling is as good: the caller falls back to it there.
"""
from __future__ import annotations

import numpy as np

#: spherical triangles smaller than this (sr) are sampled by area instead (pbrt-v4's threshold)
MIN_SOLID_ANGLE = 3e-4


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.maximum(np.sqrt((v * v).sum(0)), 1e-300)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return (a * b).sum(0)


def _corners(x: np.ndarray, p0: np.ndarray, p1: np.ndarray, p2: np.ndarray):
    """Unit vectors (3, m) float64 from points x (3, m) toward the three vertices."""
    x = x.astype(np.float64)
    return (_unit(p0.astype(np.float64) - x), _unit(p1.astype(np.float64) - x),
            _unit(p2.astype(np.float64) - x))


def solid_angle(x: np.ndarray, p0: np.ndarray, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """Ω (m,) float64 in sr of the triangles (p0, p1, p2) (3, m) seen from x (3, m).

    Van Oosterom & Strackee (1983): tan(Ω/2) = |a·(b×c)| / (1 + a·b + b·c + c·a), stable for
    small triangles where Girard's formula would subtract nearly equal angles."""
    a, b, c = _corners(x, p0, p1, p2)
    triple = np.abs(_dot(a, np.cross(b, c, axis=0)))
    return 2.0 * np.arctan2(triple, 1.0 + _dot(a, b) + _dot(b, c) + _dot(c, a))


def _angle_between(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The angle between unit vectors, accurate near 0 and π (via the chord length)."""
    same = _dot(u, v) >= 0
    half = np.where(same, np.sqrt(_dot(u - v, u - v)), np.sqrt(_dot(u + v, u + v))) / 2
    theta = 2.0 * np.arcsin(np.clip(half, 0.0, 1.0))
    return np.where(same, theta, np.pi - theta)


def _orthogonal(v: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The unit part of v orthogonal to the unit vector w (Gram–Schmidt)."""
    return _unit(v - _dot(v, w) * w)


def sample_spherical_triangle(x: np.ndarray, p0: np.ndarray, p1: np.ndarray, p2: np.ndarray,
                              u: np.ndarray):
    """Directions uniform in the solid angle of the triangles (p0, p1, p2) seen from x.

    x, p0, p1, p2: (3, m); u: (2, m) in [0, 1). Returns (w (3, m) float64 unit directions,
    Ω (m,) float64 the solid angle in sr): the density is 1/Ω per steradian.
    """
    a, b, c = _corners(x, p0, p1, p2)
    # the normals of the great circles through each side, and the angles at the corners
    n_ab = _unit(np.cross(a, b, axis=0))
    n_bc = _unit(np.cross(b, c, axis=0))
    n_ca = _unit(np.cross(c, a, axis=0))
    alpha = _angle_between(n_ab, -n_ca)
    beta = _angle_between(n_bc, -n_ab)
    gamma = _angle_between(n_ca, -n_bc)
    # Girard: Ω = α + β + γ − π; the sub-triangle (a, b, ĉ) gets the area u₀·Ω
    area_pi = alpha + beta + gamma
    sub_pi = np.pi + u[0].astype(np.float64) * (area_pi - np.pi)
    # ĉ on the arc from a to c: Arvo's closed form for cos of the arc length from a
    cos_alpha, sin_alpha = np.cos(alpha), np.sin(alpha)
    sin_phi = np.sin(sub_pi) * cos_alpha - np.cos(sub_pi) * sin_alpha
    cos_phi = np.cos(sub_pi) * cos_alpha + np.sin(sub_pi) * sin_alpha
    k1 = cos_phi + cos_alpha
    k2 = sin_phi - sin_alpha * _dot(a, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        cos_b = (k2 + (k2 * cos_phi - k1 * sin_phi) * cos_alpha) / ((k2 * sin_phi + k1 * cos_phi) * sin_alpha)
    cos_b = np.clip(np.nan_to_num(cos_b, nan=1.0), -1.0, 1.0)
    c_hat = cos_b * a + np.sqrt(np.maximum(0.0, 1.0 - cos_b * cos_b)) * _orthogonal(c, a)
    # the point on the arc from b to ĉ: cos θ to b linear in u₁ (uniform in solid angle)
    cos_t = 1.0 - u[1].astype(np.float64) * (1.0 - _dot(c_hat, b))
    w = cos_t * b + np.sqrt(np.maximum(0.0, 1.0 - cos_t * cos_t)) * _orthogonal(c_hat, b)
    return _unit(w), area_pi - np.pi
