"""Sampling a rectangle by the solid angle it subtends (Ureña, Fajardo, King 2013).

Seen from a shading point o, a rectangle covers a spherical rectangle Q on the unit sphere
around o. Area sampling draws points with density 1/A per unit area, r²/(A·|cos θ_light|) per
steradian: it varies across a large or nearby light. Sampling Q uniformly gives the constant
density 1/S per steradian, S = the solid angle of the whole rectangle (not of one of its two
triangles, as `spherical_triangle` would: one density for the light, whatever its two halves
subtend).

The construction (C. Ureña, M. Fajardo, A. King, "An area-preserving parametrization for
spherical rectangles", EGSR 2013): in the rectangle's frame (x, y along its edges, z toward o's
side flipped so that the rectangle lies at z₀ < 0), with o at the origin, the rectangle spans
[x₀, x₁] × [y₀, y₁] at height z₀. The planes through o and each edge cut the sphere in great
circles; their inner normals n₀…n₃ give the corner angles γ₀…γ₃, and Girard's theorem the
area S = Σγᵢ − 2π. u₀ fixes the abscissa xᵤ: the part of Q left of the plane through o and the
line x = xᵤ has area u₀·S (a closed form in the angles); u₁ then places the point along that
line with the height h = y/√(x²+y²+z²)·… linear in u₁ (the solid angle of a slice of the line
is linear in h). All of it in float64. Below `MIN_SOLID_ANGLE` (a far or edge-on rectangle, a
shading point in its plane) the closed forms lose accuracy and area sampling is as good: the
caller falls back to it there (`AreaEmitter`).
"""
from __future__ import annotations

import numpy as np

from .spherical_triangle import MIN_SOLID_ANGLE

__all__ = ["MIN_SOLID_ANGLE", "SphericalRectangles"]


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return (a * b).sum(0)


class SphericalRectangles:
    """The spherical rectangles of rectangles seen from points o.

    o: (3, m) shading points; corner: (3, m) one corner of each rectangle; ex, ey: (3, m) its two
    edges from that corner (perpendicular). All converted to float64. `solid_angle` (m,) is S in
    sr (0 for a point in the rectangle's plane).
    """

    def __init__(self, o, corner, ex, ey):
        o, corner = o.astype(np.float64), corner.astype(np.float64)
        ex, ey = ex.astype(np.float64), ey.astype(np.float64)
        self.o = o
        self.len_x = np.sqrt(_dot(ex, ex))
        self.len_y = np.sqrt(_dot(ey, ey))
        self.x = ex / self.len_x
        self.y = ey / self.len_y
        z = np.cross(self.x, self.y, axis=0)
        d = corner - o
        z0 = _dot(d, z)
        # the frame's z points away from the rectangle: z₀ ≤ 0
        flip = z0 > 0
        self.z = np.where(flip, -z, z)
        self.z0 = np.where(flip, -z0, z0)
        self.x0 = _dot(d, self.x)
        self.y0 = _dot(d, self.y)
        self.x1 = self.x0 + self.len_x
        self.y1 = self.y0 + self.len_y
        z0 = self.z0
        z0sq = z0 * z0
        with np.errstate(divide="ignore", invalid="ignore"):
            # the z components of the inner normals of the four planes through o and an edge
            n0z = -self.y0 / np.sqrt(z0sq + self.y0 ** 2)
            n1z = self.x1 / np.sqrt(z0sq + self.x1 ** 2)
            n2z = self.y1 / np.sqrt(z0sq + self.y1 ** 2)
            n3z = -self.x0 / np.sqrt(z0sq + self.x0 ** 2)
        # the corner angles between consecutive planes
        g0 = np.arccos(np.clip(-n0z * n1z, -1.0, 1.0))
        g1 = np.arccos(np.clip(-n1z * n2z, -1.0, 1.0))
        g2 = np.arccos(np.clip(-n2z * n3z, -1.0, 1.0))
        g3 = np.arccos(np.clip(-n3z * n0z, -1.0, 1.0))
        self.b0, self.b1 = n0z, n2z
        self.k = 2.0 * np.pi - g2 - g3
        # Girard: S = γ₀ + γ₁ + γ₂ + γ₃ − 2π (NaN in the rectangle's plane: 0 there)
        self.solid_angle = np.nan_to_num(g0 + g1 - self.k, nan=0.0)
        self.solid_angle = np.where(z0 < 0, np.maximum(self.solid_angle, 0.0), 0.0)

    def usable(self) -> np.ndarray:
        """(m,) where the construction is accurate: S ≥ MIN_SOLID_ANGLE."""
        return self.solid_angle >= MIN_SOLID_ANGLE

    def sample(self, u: np.ndarray) -> np.ndarray:
        """Points (3, m) float64 on the rectangles, uniform in the solid angle seen from o
        (density 1/S per steradian) for u (2, m) in [0, 1). Only meaningful where `usable`."""
        xu, yv = self.sample_plane(u)
        return self.o + xu * self.x + yv * self.y + self.z0 * self.z

    def sample_fractions(self, u: np.ndarray):
        """The points of `sample` as fractions (s, t) (m,) in [0, 1] of the two edges from the
        corner: the point is corner + s·ex + t·ey."""
        xu, yv = self.sample_plane(u)
        return (xu - self.x0) / self.len_x, (yv - self.y0) / self.len_y

    def sample_plane(self, u: np.ndarray):
        """The points of `sample` in the rectangle's frame around o: (x, y) (m,) float64, in
        [x₀, x₁] × [y₀, y₁] at height z₀."""
        u0, u1 = u[0].astype(np.float64), u[1].astype(np.float64)
        z0 = self.z0
        with np.errstate(divide="ignore", invalid="ignore"):
            # u₀: the abscissa xᵤ whose left part of Q has the area u₀·S
            au = u0 * self.solid_angle + self.k
            fu = (np.cos(au) * self.b0 - self.b1) / np.sin(au)
            cu = np.clip(np.copysign(1.0, fu) / np.sqrt(fu * fu + self.b0 * self.b0), -1.0, 1.0)
            xu = -(cu * z0) / np.sqrt(np.maximum(1.0 - cu * cu, 1e-300))
            xu = np.clip(np.nan_to_num(xu, nan=self.x0), self.x0, self.x1)
            # u₁: the height h along the line x = xᵤ, linear in u₁
            dist = np.sqrt(xu * xu + z0 * z0)
            h0 = self.y0 / np.sqrt(dist * dist + self.y0 ** 2)
            h1 = self.y1 / np.sqrt(dist * dist + self.y1 ** 2)
            hv = h0 + u1 * (h1 - h0)
            hv2 = hv * hv
            yv = np.where(hv2 < 1.0 - 1e-12, hv * dist / np.sqrt(np.maximum(1.0 - hv2, 1e-300)),
                          self.y1)
        yv = np.clip(np.nan_to_num(yv, nan=self.y0), self.y0, self.y1)
        return xu, yv
