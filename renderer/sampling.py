"""Warps: turn uniform random numbers into directions and points with a known density.

Every warp takes `u`, a `(2, n)` array of uniform numbers in [0, 1), and returns the samples
together with their pdf, because a Monte Carlo estimator divides by exactly that number:

    directions  (3, n) float32 unit vectors, pdf (n,) float32 per steradian (solid angle)
    points      (3, n) float32 (or (2, n) on the unit disk), pdf (n,) float32 per unit area

The local frame has the normal along +z, so cos θ of a direction w is `w[2]`.

The pdf functions (`cosine_hemisphere_pdf`, ...) give the density of the matching warp at any
direction, including 0 where the warp never goes; multiple importance sampling needs them to
ask "how likely would the *other* strategy have produced this sample?". `balance_heuristic`
and `power_heuristic` turn two such densities into MIS weights (chapter 9).

All arithmetic is float32, like the rest of the wavefront. Where 1 − x² would cancel badly near
a pole it is factored as (1 − x)(1 + x) instead.
"""
from __future__ import annotations

import numpy as np

__all__ = [
    "uniform_hemisphere", "uniform_hemisphere_pdf",
    "uniform_sphere", "uniform_sphere_pdf",
    "cosine_hemisphere", "cosine_hemisphere_pdf",
    "uniform_cone", "uniform_cone_pdf",
    "uniform_disk", "uniform_disk_pdf",
    "uniform_triangle", "uniform_triangle_barycentric",
    "uniform_rectangle",
    "balance_heuristic", "power_heuristic",
]

_TWO_PI = np.float32(2.0 * np.pi)
_INV_PI = np.float32(1.0 / np.pi)
_INV_TWO_PI = np.float32(0.5 / np.pi)
_INV_FOUR_PI = np.float32(0.25 / np.pi)
# u is clamped to [2⁻²⁴, 1 − 2⁻²⁴] (1 − 2⁻²⁴ is the largest float32 below 1): rounding a
# float64 u to float32 could otherwise reach 1, and u = 0 or 1 maps onto the boundary of a
# domain (the horizon z = 0, the rim of the disk), where a density such as cos θ/π is 0
_U_MIN = np.float32(2.0 ** -24)
_U_MAX = np.float32(1.0) - np.float32(2.0 ** -24)


def _uniform_pair(u) -> np.ndarray:
    """`u` as a (2, n) float32 array clamped to [2⁻²⁴, 1 − 2⁻²⁴]; a clear error for any other shape."""
    u = np.asarray(u, dtype=np.float32)
    if u.ndim != 2 or u.shape[0] != 2:
        raise ValueError(f"u must be a (2, n) array of uniform numbers in [0, 1), got shape {u.shape}")
    return np.clip(u, _U_MIN, _U_MAX)


def _directions(r: np.ndarray, phi: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Unit vectors (3, n) float32 from the radius in the xy-plane r = sin θ, azimuth φ and z."""
    return np.stack([r * np.cos(phi), r * np.sin(phi), z]).astype(np.float32, copy=False)


def _concentric_polar(u: np.ndarray):
    """Shirley–Chiu concentric map of the square [0,1)² onto the unit disk, as (r, φ).

    Square rings map to circles, so areas keep their proportions (the density is uniform) and
    neighbouring u stay neighbours (stratification survives, unlike with r = √u₀, φ = 2π u₁).
    r may be negative: (r, φ) and (−r, φ + π) are the same point, which saves a branch.
    """
    # recentre the square onto [-1, 1)²
    a = np.float32(2) * u[0] - np.float32(1)
    b = np.float32(2) * u[1] - np.float32(1)
    # the wedge |a| > |b| (left/right quarters) is parametrised by a, the other one by b
    use_a = np.abs(a) > np.abs(b)
    r = np.where(use_a, a, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        phi = np.where(use_a,
                       np.float32(np.pi / 4) * (b / a),
                       np.float32(np.pi / 2) - np.float32(np.pi / 4) * (a / b))
    # the centre of the square (a = b = 0) has no angle: any value will do
    phi = np.where(r == 0, np.float32(0), phi)
    return r.astype(np.float32, copy=False), phi.astype(np.float32, copy=False)


# ---------------------------------------------------------------------------------------------
# directions
# ---------------------------------------------------------------------------------------------

def uniform_hemisphere(u):
    """Directions spread evenly over the hemisphere around +z.

    u: (2, n) uniform in [0, 1). Returns (w (3, n) float32 unit vectors with w[2] > 0,
    pdf (n,) float32) with pdf = 1/(2π) per steradian (the hemisphere has 2π sr).

    Archimedes: the area of a sphere slice is proportional to its height, so z = cos θ uniform
    in (0, 1] with φ uniform in [0, 2π) is uniform in solid angle.
    """
    u = _uniform_pair(u)
    # BEGIN EXERCISE ch05.uniform-hemisphere
    # cos θ uniform in (0, 1]: 1 − u₀ (not u₀) keeps z > 0 even for u₀ = 0
    z = np.float32(1) - u[0]
    # sin θ = √(1 − z²) = √(u₀ (2 − u₀)): the factored form stays accurate near the pole
    r = np.sqrt(u[0] * (np.float32(2) - u[0]))
    phi = _TWO_PI * u[1]
    w = _directions(r, phi, z)
    pdf = np.full(u.shape[1], _INV_TWO_PI, dtype=np.float32)
    # END EXERCISE
    return w, pdf


def uniform_hemisphere_pdf(w):
    """Density of `uniform_hemisphere` at directions w (3, n): 1/(2π) per sr where w[2] > 0, else 0.

    Returns (n,) float32.
    """
    w = np.asarray(w)
    return np.where(w[2] > 0, _INV_TWO_PI, np.float32(0)).astype(np.float32)


def uniform_sphere(u):
    """Directions spread evenly over the whole sphere.

    u: (2, n) uniform in [0, 1). Returns (w (3, n) float32 unit vectors, pdf (n,) float32) with
    pdf = 1/(4π) per steradian. As for the hemisphere, z uniform in [−1, 1] is uniform in area.
    """
    u = _uniform_pair(u)
    # z = 1 − 2u₀ in (−1, 1]; 1 − z² = 4 u₀ (1 − u₀) without cancellation at either pole
    z = np.float32(1) - np.float32(2) * u[0]
    r = np.float32(2) * np.sqrt(u[0] * (np.float32(1) - u[0]))
    phi = _TWO_PI * u[1]
    return _directions(r, phi, z), np.full(u.shape[1], _INV_FOUR_PI, dtype=np.float32)


def uniform_sphere_pdf(w):
    """Density of `uniform_sphere`: 1/(4π) per steradian for every direction w (3, n). Returns (n,)."""
    w = np.asarray(w)
    return np.full(w.shape[1], _INV_FOUR_PI, dtype=np.float32)


def cosine_hemisphere(u):
    """Cosine-weighted directions around +z (Malley's method).

    u: (2, n) uniform in [0, 1). Returns (w (3, n) float32 unit vectors with w[2] > 0,
    pdf (n,) float32) with pdf = cos θ / π per steradian.

    Malley's method: a point uniform on the unit disk (density 1/π per unit area), lifted
    straight up onto the hemisphere, has density cos θ/π per steradian, because the projection
    of a patch of solid angle dω onto the disk has area cos θ dω. Sampling ∝ cos θ cancels
    Lambert's cosine in the estimator: for a diffuse BRDF, f·cos/pdf = ρ exactly.
    """
    u = _uniform_pair(u)
    # BEGIN EXERCISE ch05.cosine-sampling
    # a uniform point on the unit disk in polar form: the area inside radius r grows as r²,
    # so r = √u₀; our samples are independent, so the concentric map's stratification buys nothing
    r = np.sqrt(u[0])
    phi = _TWO_PI * u[1]
    # lift it onto the hemisphere: z = √(1 − r²) = √(1 − u₀), and z > 0 for clamped u
    z = np.sqrt(np.float32(1) - u[0])
    w = _directions(r, phi, z)
    # the density per steradian is the disk's 1/π times the projection factor cos θ = z
    pdf = z * _INV_PI
    # END EXERCISE
    return w, pdf.astype(np.float32, copy=False)


def cosine_hemisphere_pdf(w):
    """Density of `cosine_hemisphere` at directions w (3, n): max(cos θ, 0)/π per steradian.

    Returns (n,) float32; 0 below the horizon (w[2] ≤ 0), where the warp never goes.
    """
    w = np.asarray(w)
    return (np.maximum(w[2], np.float32(0)) * _INV_PI).astype(np.float32)


def _cone_params(cos_max):
    """(cos θ_max as float32, the cap's height h = 1 − cos θ_max, its density 1/(2πh) per sr).

    The rim test of the warp and of its pdf both use the float32 cos θ_max, so they agree on
    every sample. h is computed from cos_max as given (float64 if it is) before rounding:
    a cone narrower than ~3e-4 rad has a float32 cos θ_max of 1, but a perfectly good h.
    """
    c64 = np.asarray(cos_max, dtype=np.float64)
    if np.any(~(c64 >= -1)) or np.any(~(c64 < 1)):
        raise ValueError(f"cos_max must lie in [-1, 1) (a cone with a non-empty opening), got {cos_max!r}")
    h = (1.0 - c64).astype(np.float32)
    return c64.astype(np.float32), h, (np.float32(1) / (_TWO_PI * h)).astype(np.float32)


def uniform_cone(u, cos_max):
    """Directions spread evenly over the spherical cap θ ≤ θ_max around +z.

    u: (2, n) uniform in [0, 1); cos_max: cos θ_max in [−1, 1), a scalar or (n,) (one cone per
    sample). Returns (w (3, n) float32 unit vectors with w[2] ≥ cos_max, pdf (n,) float32) with
    pdf = 1/(2π(1 − cos θ_max)) per steradian: the cap's solid angle is 2π(1 − cos θ_max).
    Used to sample the cone of directions a sphere subtends from an outside point.
    """
    u = _uniform_pair(u)
    c, h, density = _cone_params(cos_max)
    # cos θ uniform on [cos θ_max, 1] (the Archimedes argument again, on a slice of height h)
    t = u[0] * h
    # keep rounding from stepping over the rim: the pdf function tests w[2] ≥ cos_max
    z = np.maximum(np.float32(1) - t, c)
    # sin θ from 1 − z² = t (2 − t): exact for small cones, where 1 − z² would cancel
    r = np.sqrt(np.maximum(np.float32(0), t * (np.float32(2) - t)))
    phi = _TWO_PI * u[1]
    pdf = np.broadcast_to(density, (u.shape[1],)).astype(np.float32)
    return _directions(r, phi, z), pdf


def uniform_cone_pdf(w, cos_max):
    """Density of `uniform_cone` at directions w (3, n): 1/(2π(1 − cos θ_max)) per steradian
    inside the cap (w[2] ≥ cos_max), 0 outside. cos_max: scalar or (n,). Returns (n,) float32."""
    w = np.asarray(w)
    c, _, density = _cone_params(cos_max)
    return np.where(w[2] >= c, density, np.float32(0)).astype(np.float32)


# ---------------------------------------------------------------------------------------------
# points
# ---------------------------------------------------------------------------------------------

def uniform_disk(u):
    """Points spread evenly over the unit disk (concentric mapping).

    u: (2, n) uniform in [0, 1). Returns (p (2, n) float32 with |p| < 1, pdf (n,) float32) with
    pdf = 1/π per unit area (the disk's area is π).
    """
    u = _uniform_pair(u)
    r, phi = _concentric_polar(u)
    p = np.stack([r * np.cos(phi), r * np.sin(phi)]).astype(np.float32, copy=False)
    return p, np.full(u.shape[1], _INV_PI, dtype=np.float32)


def uniform_disk_pdf(p):
    """Density of `uniform_disk` at points p (2, n): 1/π per unit area inside the unit disk, else 0."""
    p = np.asarray(p)
    return np.where(p[0] * p[0] + p[1] * p[1] <= 1, _INV_PI, np.float32(0)).astype(np.float32)


def uniform_triangle_barycentric(u):
    """Barycentric coordinates (b0, b1, b2) (3, n) float32, uniform in area on any triangle.

    The square-root warp: s = √u₀ picks the distance from vertex 0 with density ∝ s (the
    triangle's width grows linearly away from a vertex), u₁ then splits that segment evenly:
    b0 = 1 − s, b1 = s·u₁, b2 = s·(1 − u₁). The map is affine-invariant, so uniform on the
    reference triangle means uniform on every triangle.
    """
    u = _uniform_pair(u)
    s = np.sqrt(u[0])
    # each coordinate computed into its row (the same floats as stacking them)
    b = np.empty((3, s.size), np.float32)
    np.subtract(np.float32(1), s, out=b[0])
    np.multiply(s, u[1], out=b[1])
    np.subtract(s, b[1], out=b[2])
    return b


def _vertices(v) -> np.ndarray:
    """A vertex or edge given as (3,) or (3, n), as float32 (3, 1) or (3, n)."""
    v = np.asarray(v, dtype=np.float32)
    if v.ndim == 1:
        v = v[:, None]
    if v.ndim != 2 or v.shape[0] != 3:
        raise ValueError(f"vertices and edges must have shape (3,) or (3, n), got {v.shape}")
    return v


def uniform_triangle(u, v0, v1, v2):
    """Points spread evenly over the triangle (v0, v1, v2).

    u: (2, n) uniform in [0, 1); v0, v1, v2: (3,) for one triangle or (3, n) for one triangle
    per sample. Returns (p (3, n) float32, pdf (n,) float32) with pdf = 1/area per unit area,
    area = |(v1 − v0) × (v2 − v0)| / 2. A degenerate triangle (area 0) gives pdf = inf.
    """
    u = _uniform_pair(u)
    v0, v1, v2 = _vertices(v0), _vertices(v1), _vertices(v2)
    b = uniform_triangle_barycentric(u)
    p = b[0] * v0 + b[1] * v1 + b[2] * v2
    # half the norm of the edge cross product is the triangle's area
    area = np.float32(0.5) * np.linalg.norm(np.cross(v1 - v0, v2 - v0, axis=0), axis=0)
    with np.errstate(divide="ignore"):
        pdf = np.broadcast_to(np.float32(1) / area, (u.shape[1],)).astype(np.float32)
    return p.astype(np.float32, copy=False), pdf


def uniform_rectangle(u, corner, edge0, edge1):
    """Points spread evenly over the parallelogram corner + s·edge0 + t·edge1, s, t in [0, 1).

    u: (2, n) uniform in [0, 1); corner, edge0, edge1: (3,) or (3, n). Returns (p (3, n)
    float32, pdf (n,) float32) with pdf = 1/area per unit area, area = |edge0 × edge1|
    (for a rectangle, the product of the edge lengths). A degenerate one gives pdf = inf.
    """
    u = _uniform_pair(u)
    corner, edge0, edge1 = _vertices(corner), _vertices(edge0), _vertices(edge1)
    # the map (s, t) -> corner + s·edge0 + t·edge1 is affine: uniform in, uniform out
    p = corner + u[0] * edge0 + u[1] * edge1
    area = np.linalg.norm(np.cross(edge0, edge1, axis=0), axis=0)
    with np.errstate(divide="ignore"):
        pdf = np.broadcast_to(np.float32(1) / area, (u.shape[1],)).astype(np.float32)
    return p.astype(np.float32, copy=False), pdf


# ---------------------------------------------------------------------------------------------
# multiple importance sampling (chapter 9)
# ---------------------------------------------------------------------------------------------

def _mis_inputs(pdf_a, pdf_b):
    """Both densities as float64 (squares of large float32 pdfs would overflow float32)."""
    return np.asarray(pdf_a, dtype=np.float64), np.asarray(pdf_b, dtype=np.float64)


def _mis_edge_cases(a, b, w):
    """Fix the weights where the formula divides 0 by 0 or inf by inf; returns float32.

    - both densities 0: neither strategy produces this sample, weight 0;
    - one density infinite (a delta strategy, e.g. a point light): it takes the whole weight;
    - both infinite: split evenly, so the two weights still sum to 1.
    """
    # every case the fix-ups change makes the formula's w NaN (0/0, inf/inf); a finite density
    # against an infinite one already gives 0. Most batches have none: one test over w then
    # saves the four passes over the densities
    if not np.isnan(w).any():
        return w.astype(np.float32)
    a_inf, b_inf = np.isinf(a), np.isinf(b)
    if a_inf.any() or b_inf.any():
        w = np.where(a_inf & b_inf, 0.5, np.where(a_inf, 1.0, np.where(b_inf, 0.0, w)))
    both_zero = (a == 0) & (b == 0)
    if both_zero.any():
        w = np.where(both_zero, 0.0, w)
    return w.astype(np.float32)


def balance_heuristic(pdf_a, pdf_b):
    """MIS weight of strategy a for a sample that either strategy could have drawn:
    w_a = p_a / (p_a + p_b).

    pdf_a, pdf_b: densities (n,) of the same sample under both strategies, in the same measure
    (both per steradian, say). w_a + w_b = 1 wherever p_a + p_b > 0. Returns (n,) float32.
    """
    a, b = _mis_inputs(pdf_a, pdf_b)
    with np.errstate(divide="ignore", invalid="ignore"):
        w = a / (a + b)
    return _mis_edge_cases(a, b, w)


def power_heuristic(pdf_a, pdf_b):
    """MIS weight of strategy a with Veach's power heuristic, β = 2: w_a = p_a² / (p_a² + p_b²).

    pdf_a, pdf_b: densities (n,) of the same sample under both strategies, in the same measure.
    Squaring pushes the weight further toward the strategy with the larger density than the
    balance heuristic does, which cuts variance where one strategy is clearly better.
    w_a + w_b = 1 wherever p_a + p_b > 0; safe when both are 0 (weight 0) or inf (1/2).
    Returns (n,) float32.
    """
    a, b = _mis_inputs(pdf_a, pdf_b)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # BEGIN EXERCISE ch09.mis-weights
        a2 = a * a
        b2 = b * b
        w = a2 / (a2 + b2)
        # END EXERCISE
    return _mis_edge_cases(a, b, w)
