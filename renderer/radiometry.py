"""Chapter 2: radiometry in closed form.

Each function is a formula that fits on paper. The chapter 2 exercises live here, and later
chapters use these functions as exact answers to test their Monte Carlo estimators against.

Quantities and their SI units, as used in every docstring below:

    Q  radiant energy   J
    Φ  radiant flux     W                 (energy per second)
    I  intensity        W sr⁻¹            (flux per solid angle, for a point source)
    E  irradiance       W m⁻²             (flux arriving per unit area)
    L  radiance         W m⁻² sr⁻¹        (flux per unit projected area per solid angle)

Conventions of this module:
- Arguments are Python scalars or numpy arrays that broadcast against each other; the result
  has the broadcast shape (a numpy scalar when every argument is a scalar).
- A point or vector is a `(3,)` array or a `(3, n)` batch (axis 0 holds x, y, z, as everywhere
  in the renderer). Batches of points return `(n,)` values.
- Angles are in radians, solid angles in steradians (sr), lengths in any unit used
  consistently (metres when the result is quoted in W m⁻²).
- The arithmetic is done in float64: these are reference values, not a hot path.
- Inputs that are NaN or infinite, and lengths or areas outside their domain, raise `ValueError`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = [
    "spherical_cap_solid_angle",
    "sphere_solid_angle",
    "triangle_solid_angle",
    "rectangle_solid_angle",
    "lambertian_radiance",
    "lambertian_power",
    "cap_irradiance",
    "uniform_sky_irradiance",
    "sphere_irradiance",
    "disk_irradiance",
    "point_light_irradiance",
    "polygon_irradiance",
    "EmitterView",
    "disk_emitter_view",
]


# --------------------------------------------------------------------------------------------
# input checks: a bad argument is reported here, by name, not as a NaN three functions later
# --------------------------------------------------------------------------------------------

def _finite(name, value):
    """`value` as a float64 array; raises ValueError if any entry is NaN or infinite."""
    array = np.asarray(value, dtype=np.float64)
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return array


def _at_least(name, value, lower, strict=False):
    """`value` as a finite float64 array whose entries are >= lower (> lower if strict)."""
    array = _finite(name, value)
    bad = array <= lower if strict else array < lower
    if np.any(bad):
        relation = ">" if strict else ">="
        raise ValueError(f"{name} must be {relation} {lower}, got {value!r}")
    return array


def _points(name, value):
    """A point or vector argument as a `(3, m)` float64 array, and whether it was a single `(3,)`."""
    array = _finite(name, value)
    if array.ndim == 1 and array.shape[0] == 3:
        return array[:, None], True
    if array.ndim == 2 and array.shape[0] == 3:
        return array, False
    raise ValueError(f"{name} must have shape (3,) or (3, n), got {array.shape}")


def _dot(a, b):
    """Dot product of two `(3, m)` batches along axis 0 -> `(m,)`."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    """Cross product of two `(3, m)` batches along axis 0 -> `(3, m)`."""
    return np.stack((a[1] * b[2] - a[2] * b[1],
                     a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]))


def _norm(a):
    """Euclidean length of each column of a `(3, m)` batch -> `(m,)`."""
    return np.sqrt(_dot(a, a))


# --------------------------------------------------------------------------------------------
# solid angle: the area a set of directions covers on the unit sphere
# --------------------------------------------------------------------------------------------

def spherical_cap_solid_angle(half_angle):
    """Solid angle (sr) of a cone of directions, i.e. of a spherical cap, of half-angle θ.

    In spherical coordinates around the cone's axis the solid-angle element is
    dω = sin θ dθ dφ, so

        Ω = ∫_0^{2π} ∫_0^{θ} sin θ' dθ' dφ = 2π (1 − cos θ).

    θ = π/2 gives the hemisphere (2π sr) and θ = π the whole sphere (4π sr).

    half_angle: θ in radians, in [0, π]; scalar or array. Returns Ω with the same shape.
    """
    half_angle = _finite("half_angle", half_angle)
    if np.any((half_angle < 0) | (half_angle > np.pi)):
        raise ValueError(f"half_angle must lie in [0, pi], got {half_angle!r}")
    # BEGIN EXERCISE ch02.solid-angle
    return 2.0 * np.pi * (1.0 - np.cos(half_angle))
    # END EXERCISE


def sphere_solid_angle(radius, distance):
    """Solid angle (sr) that a sphere of radius r covers seen from a point at distance d from its centre.

    The lines of sight that graze the sphere form a cone around the direction to the centre;
    in the right triangle (viewer, centre, tangent point) the half-angle α satisfies
    sin α = r / d. The sphere therefore covers a cap of half-angle α:

        Ω = 2π (1 − cos α) = 2π (1 − √(1 − (r/d)²))      (≈ π r² / d² when d ≫ r).

    A viewer inside the sphere (d < r) sees it in every direction: Ω = 4π.

    radius: r ≥ 0; distance: d ≥ 0, from the viewer to the centre (same length unit).
    Scalars or arrays that broadcast. Returns Ω with the broadcast shape.
    """
    radius = _at_least("radius", radius, 0.0)
    distance = _at_least("distance", distance, 0.0)
    inside = distance < radius
    # sin α = r/d, clamped to 1 for the viewers inside (their value is replaced below)
    sin_alpha = np.divide(radius, distance, out=np.ones(np.broadcast(radius, distance).shape),
                          where=~inside & (distance > 0))
    omega = spherical_cap_solid_angle(np.arcsin(np.minimum(sin_alpha, 1.0)))
    return np.where(inside, 4.0 * np.pi, omega)[()]


def triangle_solid_angle(points, v0, v1, v2, signed=False):
    """Solid angle (sr) of the triangle (v0, v1, v2) seen from each point (Van Oosterom–Strackee).

    With a, b, c the vectors from the viewpoint to the three vertices (lengths a, b, c):

        tan(Ω/2) = |a · (b × c)| / (abc + (a·b) c + (a·c) b + (b·c) a).

    The numerator is six times the volume of the tetrahedron (viewpoint, triangle), which is
    never negative once the absolute value is taken. The denominator turns negative when the
    triangle covers more than π sr, half a hemisphere (a viewpoint close to a large
    triangle): Ω/2 then lies in (π/2, π], and a plain arctan of the ratio would fold it back
    into (−π/2, 0). `arctan2(numerator, denominator)` keeps the right quadrant.

    signed=True returns Ω with the sign of the triple product a·(b×c): positive when the
    triangle's geometric normal (v1 − v0) × (v2 − v0) points away from the viewpoint (the
    viewer looks at its back face), negative when it points toward the viewer, and zero for a
    viewpoint in the triangle's plane.

    points: `(3,)` or `(3, n)` viewpoints. v0, v1, v2: `(3,)` (one triangle) or `(3, n)` (one
    triangle per viewpoint). Returns `(n,)`, or a scalar when every argument is `(3,)`.
    Ω lies in [0, 2π] (in [−2π, 2π] when signed).
    """
    p, single_p = _points("points", points)
    a, single_a = _points("v0", v0)
    b, single_b = _points("v1", v1)
    c, single_c = _points("v2", v2)
    single = single_p and single_a and single_b and single_c
    # vectors from the viewpoint to each vertex
    a, b, c = a - p, b - p, c - p
    # BEGIN EXERCISE ch02.triangle-solid-angle
    la, lb, lc = _norm(a), _norm(b), _norm(c)
    triple = _dot(a, _cross(b, c))
    denominator = la * lb * lc + _dot(a, b) * lc + _dot(a, c) * lb + _dot(b, c) * la
    # the quadrant matters: Ω/2 passes π/2 when the denominator turns negative
    omega = 2.0 * np.arctan2(np.abs(triple), denominator)
    if signed:
        omega = np.sign(triple) * omega
    return omega[0] if single else omega
    # END EXERCISE


def rectangle_solid_angle(width, height, distance, foot="centre"):
    """Solid angle (sr) of a w × h rectangle seen from a point on a normal line through its centre or a corner.

    Put the rectangle in the plane z = 0 and the viewer at height d above a corner, at the
    origin of (x, y). A patch dA at (x, y) is seen at distance ρ = √(x² + y² + d²) with
    cos θ = d / ρ, so its solid angle is dω = cos θ dA / ρ² = d dx dy / ρ³ (area → solid angle).
    Integrating over y and then x:

        Ω_corner(w, h, d) = ∫_0^w ∫_0^h d / (x² + y² + d²)^{3/2} dy dx
                          = arctan( w h / (d √(w² + h² + d²)) ).

    With α = arctan(w/d) and β = arctan(h/d) (the angles at which the two edges through the
    corner are seen) this is the same as arcsin(sin α sin β): take the sine of the arctan and
    use (w² + d²)(h² + d²) − w²h² = d²(w² + h² + d²).

    Seen from above its centre the rectangle is four w/2 × h/2 rectangles that share the
    corner under the viewer:

        Ω_centre(w, h, d) = 4 Ω_corner(w/2, h/2, d) = 4 arcsin(sin α sin β),
        now with α = arctan(w / 2d), β = arctan(h / 2d).

    width, height: w, h ≥ 0; distance: d > 0 (same length unit). Scalars or arrays.
    foot: "centre" (or "center") or "corner": where the normal through the viewer meets the
    rectangle. Returns Ω with the broadcast shape; Ω → 2π (centre) or π/2 (corner) as d → 0.
    """
    width = _at_least("width", width, 0.0)
    height = _at_least("height", height, 0.0)
    distance = _at_least("distance", distance, 0.0, strict=True)

    def corner(w, h, d):
        # arctan2 of the same ratio: no division, and exact at w = 0 or h = 0
        return np.arctan2(w * h, d * np.sqrt(w * w + h * h + d * d))

    if foot in ("centre", "center"):
        return 4.0 * corner(0.5 * width, 0.5 * height, distance)
    if foot == "corner":
        return corner(width, height, distance)
    raise ValueError(f"foot must be 'centre' or 'corner', got {foot!r}")


# --------------------------------------------------------------------------------------------
# Lambertian emitters: the same radiance in every direction of the hemisphere
# --------------------------------------------------------------------------------------------

def lambertian_radiance(power, area):
    """Radiance (W m⁻² sr⁻¹) of a one-sided Lambertian emitter of total power Φ and area A.

    Radiance is flux per unit projected area per solid angle, so the flux leaving the emitter
    is the radiance integrated over its area and over the hemisphere above it, weighted by
    the projection cosine:

        Φ = ∫_A ∫_{H²} L cos θ dω dA = L A ∫_0^{2π} ∫_0^{π/2} cos θ sin θ dθ dφ = π L A,

    hence L = Φ / (π A). The factor is π, not 2π: the cosine halves the hemisphere's 2π sr.

    power: Φ ≥ 0 in W; area: A > 0 in m². Scalars or arrays. Returns L with the broadcast shape.
    """
    power = _at_least("power", power, 0.0)
    area = _at_least("area", area, 0.0, strict=True)
    # BEGIN EXERCISE ch02.emitter-radiance
    return power / (np.pi * area)
    # END EXERCISE


def lambertian_power(radiance, area):
    """Total power (W) of a one-sided Lambertian emitter of radiance L and area A: Φ = π L A.

    The inverse of `lambertian_radiance` (see its docstring for the integral).
    radiance: L ≥ 0 in W m⁻² sr⁻¹; area: A ≥ 0 in m². Returns Φ with the broadcast shape.
    """
    radiance = _at_least("radiance", radiance, 0.0)
    area = _at_least("area", area, 0.0)
    return np.pi * radiance * area


# --------------------------------------------------------------------------------------------
# irradiance: E = ∫ L_i cos θ dω, the incoming radiance weighted by the projection cosine
# --------------------------------------------------------------------------------------------

def cap_irradiance(radiance, half_angle, cos_axis=1.0):
    """Irradiance (W m⁻²) from a cone of directions of uniform radiance L, wholly above the horizon.

    On axis (the cone's axis along the surface normal):

        E = ∫_0^{2π} ∫_0^{α} L cos θ sin θ dθ dφ = π L sin² α.

    Tilted by an angle θ_c between the axis and the normal: as long as the cone stays above
    the horizon (θ_c + α ≤ π/2), Nusselt's analogue says E/L is the area of the cap projected
    onto the tangent plane. The cap is a circle of radius sin α on the unit sphere; it
    projects onto an ellipse with semi-axes sin α and sin α cos θ_c, so

        E = π L sin² α cos θ_c.

    The disk, the sphere and the sky below are all this formula with a particular α.

    radiance: L ≥ 0 in W m⁻² sr⁻¹; half_angle: α in [0, π/2]; cos_axis: cos θ_c in [0, 1],
    with θ_c + α ≤ π/2 (ValueError otherwise: part of the cone would be below the horizon and
    this closed form no longer holds). Returns E with the broadcast shape.
    """
    radiance = _at_least("radiance", radiance, 0.0)
    half_angle = _finite("half_angle", half_angle)
    cos_axis = _finite("cos_axis", cos_axis)
    if np.any((half_angle < 0) | (half_angle > 0.5 * np.pi)):
        raise ValueError(f"half_angle must lie in [0, pi/2], got {half_angle!r}")
    if np.any((cos_axis < 0) | (cos_axis > 1)):
        raise ValueError(f"cos_axis must lie in [0, 1], got {cos_axis!r}")
    # the cone stays above the horizon when θ_c ≤ π/2 − α, i.e. cos θ_c ≥ sin α
    if np.any(cos_axis < np.sin(half_angle) - 1e-12):
        raise ValueError("the cone of directions crosses the horizon (need cos_axis >= "
                         "sin(half_angle)); the closed form pi L sin^2(a) cos(t) does not apply")
    # BEGIN EXERCISE ch02.irradiance
    return np.pi * radiance * np.sin(half_angle) ** 2 * cos_axis
    # END EXERCISE


def uniform_sky_irradiance(radiance):
    """Irradiance (W m⁻²) on a surface open to a sky of uniform radiance L: E = π L.

    The sky fills the whole hemisphere, a cone of half-angle π/2: E = π L sin²(π/2) = π L.
    radiance: L ≥ 0 in W m⁻² sr⁻¹. Returns E with the same shape.
    """
    return cap_irradiance(radiance, 0.5 * np.pi)


def sphere_irradiance(radiance, radius, distance, cos_theta=1.0):
    """Irradiance (W m⁻²) from a uniform spherical emitter of radiance L on a small patch.

    The sphere (radius r, centre at distance d from the patch) covers a cone of half-angle α
    with sin α = r/d (see `sphere_solid_angle`). A uniform sphere looks like a uniform disk
    from every side, so every direction in that cone carries L and

        E = π L sin² α cos θ = π L (r/d)² cos θ,

    where θ is the angle between the patch normal and the direction to the centre
    (cos θ = 1 for a patch facing the sphere). Far away this is I cos θ / d² with the
    sphere's intensity I = π r² L (radiance times its projected area).

    radiance: L ≥ 0 in W m⁻² sr⁻¹; radius: r ≥ 0; distance: d > r; cos_theta in [0, 1]
    with the whole sphere above the horizon (cos θ ≥ r/d, ValueError otherwise).
    Returns E with the broadcast shape.
    """
    radius = _at_least("radius", radius, 0.0)
    distance = _at_least("distance", distance, 0.0, strict=True)
    if np.any(distance <= radius):
        raise ValueError("distance must exceed radius: the patch must lie outside the sphere")
    return cap_irradiance(radiance, np.arcsin(radius / distance), cos_theta)


def disk_irradiance(radiance, radius, height):
    """Irradiance (W m⁻²) on axis under a coaxial uniform disk of radius R at height h.

    Seen from the point on the axis, the disk fills a cone of half-angle α with tan α = R/h,
    so sin² α = R² / (h² + R²) and

        E = π L sin² α = π L R² / (h² + R²).

    The same follows from integrating over the disk with the area-to-solid-angle Jacobian:
    dω = cos θ dA / ρ², cos θ = h/ρ at both ends, ρ² = h² + s²:
    E = ∫_0^R L (h/ρ)² / ρ² · 2π s ds = π L h² (1/h² − 1/(h² + R²)).

    radiance: L ≥ 0 in W m⁻² sr⁻¹ (the disk's side facing the point); radius: R ≥ 0;
    height: h > 0 (same length unit). Returns E with the broadcast shape.
    """
    radius = _at_least("radius", radius, 0.0)
    height = _at_least("height", height, 0.0, strict=True)
    return cap_irradiance(radiance, np.arctan2(radius, height))


def point_light_irradiance(intensity, distance, cos_theta=1.0):
    """Irradiance (W m⁻²) from a point light of intensity I at distance r: E = I cos θ / r².

    A patch dA tilted by θ from the direction to the light covers the solid angle
    dω = dA cos θ / r² as seen from the light, so it receives the flux I dω, and
    E = I dω / dA = I cos θ / r². Light arriving from behind the patch (cos θ < 0) is not
    received: the cosine is clamped at 0.

    intensity: I ≥ 0 in W sr⁻¹; distance: r > 0 in m; cos_theta in [−1, 1] (cosine between
    the patch normal and the direction toward the light). Returns E with the broadcast shape.
    """
    intensity = _at_least("intensity", intensity, 0.0)
    distance = _at_least("distance", distance, 0.0, strict=True)
    cos_theta = _finite("cos_theta", cos_theta)
    if np.any(np.abs(cos_theta) > 1):
        raise ValueError(f"cos_theta must lie in [-1, 1], got {cos_theta!r}")
    # BEGIN EXERCISE ch02.irradiance
    return intensity * np.maximum(cos_theta, 0.0) / distance ** 2
    # END EXERCISE


def polygon_irradiance(points, normals, vertices, radiance):
    """Irradiance (W m⁻²) at each point from a planar polygon of uniform radiance (Lambert's formula).

    Project the polygon onto the unit sphere around the point x. Each edge k, from vertex
    v_k to v_{k+1}, becomes a great-circle arc of angle Θ_k, lying in the plane through x
    and the edge, whose unit normal is Γ_k. Stokes' theorem turns the integral of
    L (n·ω) over the polygon's solid angle into a sum over these arcs:

        E(x) = (L / 2) Σ_k Θ_k (n · Γ_k),
        u_k = v_k − x,   Θ_k = angle between u_k and u_{k+1},
        Γ_k = (u_{k+1} × u_k) / |u_{k+1} × u_k|.

    The order in the cross product makes the sum positive for the polygons described below;
    the formula holds for convex and non-convex simple polygons alike.

    The emitter is one-sided, as Mitsuba's `area` emitter: it radiates to the side of its
    normal, the right-hand normal of the vertex order (vertices counter-clockwise seen from
    the lit side). Points behind it, or in its plane, receive E = 0.

    points: `(3, n)` receiving points x. normals: `(3, n)` unit normals n at those points.
    vertices: `(3, k)` with k ≥ 3, a planar simple polygon, listed once (not closed).
    radiance: L ≥ 0 in W m⁻² sr⁻¹ (scalar). Returns E, shape `(n,)`.
    Every vertex must lie on or above each point's tangent plane ((v − x)·n ≥ 0); a polygon
    cut by the horizon would have to be clipped first, and raises ValueError instead.
    """
    x, _ = _points("points", points)
    n, _ = _points("normals", normals)
    if n.shape[1] != x.shape[1]:
        raise ValueError(f"normals must match points: got {n.shape} for {x.shape}")
    verts = _finite("vertices", vertices)
    if verts.ndim != 2 or verts.shape[0] != 3 or verts.shape[1] < 3:
        raise ValueError(f"vertices must have shape (3, k) with k >= 3, got {verts.shape}")
    radiance = float(_at_least("radiance", radiance, 0.0))
    k = verts.shape[1]

    # the horizon test: every vertex above each point's tangent plane
    heights = np.einsum("in,ik->nk", n, verts) - _dot(n, x)[:, None]
    scale = np.max(np.abs(verts)) + np.max(np.abs(x))
    if np.any(heights < -1e-9 * scale):
        below = int(np.count_nonzero(np.any(heights < -1e-9 * scale, axis=1)))
        raise ValueError(f"the polygon crosses the horizon of {below} point(s); clip it to "
                         "the upper hemisphere before using Lambert's formula")

    # one-sided emission: the lit side is where the polygon's area vector points.
    # Newell's formula: the area vector is half the sum of v_k × v_{k+1}
    area_vector = 0.5 * sum(np.cross(verts[:, i], verts[:, (i + 1) % k]) for i in range(k))
    lit = _dot(area_vector[:, None], x - verts[:, :1]) > 0

    # BEGIN EXERCISE ch02.polygon-irradiance
    total = np.zeros(x.shape[1])
    for i in range(k):
        u0 = verts[:, i, None] - x
        u1 = verts[:, (i + 1) % k, None] - x
        gamma = _cross(u1, u0)
        length = _norm(gamma)
        # Θ_k: the angle the edge subtends at x, from its sine and cosine (stable near 0 and π)
        theta = np.arctan2(length, _dot(u0, u1))
        # n·Γ_k: how much the plane of the edge faces the normal; an edge whose line passes
        # through x subtends no solid angle and contributes nothing
        facing = np.divide(_dot(n, gamma), length, out=np.zeros_like(length), where=length > 0)
        total += theta * facing
    return np.where(lit, 0.5 * radiance * total, 0.0)
    # END EXERCISE


# --------------------------------------------------------------------------------------------
# radiance versus irradiance: what changes with distance and what does not
# --------------------------------------------------------------------------------------------

class EmitterView(NamedTuple):
    """What a small detector on the axis of a Lambertian disk measures (see `disk_emitter_view`).

    solid_angle: Ω of the whole disk seen from the detector (sr).
    irradiance: E at the detector from the whole disk (W m⁻²).
    power: Φ = E a, the flux from the whole disk on the detector of area a (W).
    pixel_power: the part of Φ that arrives inside the pixel's cone of directions (W).
    pixel_radiance: pixel_power / (a × projected solid angle of the pixel), the radiance the
        pixel reports (W m⁻² sr⁻¹).
    """

    solid_angle: np.ndarray
    irradiance: np.ndarray
    power: np.ndarray
    pixel_power: np.ndarray
    pixel_radiance: np.ndarray


def disk_emitter_view(radiance, radius, distance, detector_area, pixel_half_angle):
    """A disk emitter seen on axis from a distance: radiance stays, solid angle and power fall.

    Setting: a Lambertian disk of radiance L and radius R faces a small detector of area a at
    distance d on its axis (a is small enough that every point of the detector sees the same
    thing). The detector is a camera pixel: it only accepts light from a cone of half-angle δ
    around the axis.

    - The disk covers a cone of half-angle θ_d = arctan(R/d): Ω = 2π(1 − cos θ_d) ≈ πR²/d².
    - The whole disk gives E = π L sin² θ_d and Φ = E a: both fall like 1/d² far away.
    - The pixel receives the light of the directions inside both cones:
      Φ_pix = π L sin²(min(δ, θ_d)) a, and it reports the radiance
      Φ_pix / (a π sin² δ), dividing by its own projected solid angle π sin² δ.

    Every ray that reaches the pixel from the disk carries L, whatever d is (radiance is
    constant along a ray in vacuum). So as long as the disk fills the pixel (θ_d ≥ δ) the
    pixel reads exactly L: a wall does not get darker as the camera backs away. Only when
    the disk becomes smaller than the pixel does the reading fall, as the pixel then
    averages the disk with the darkness around it.

    radiance: L ≥ 0 in W m⁻² sr⁻¹; radius: R ≥ 0; distance: d > 0; detector_area: a > 0;
    pixel_half_angle: δ in (0, π/2). Scalars or arrays that broadcast.
    Returns an `EmitterView` whose fields have the broadcast shape.
    """
    radiance = _at_least("radiance", radiance, 0.0)
    radius = _at_least("radius", radius, 0.0)
    distance = _at_least("distance", distance, 0.0, strict=True)
    detector_area = _at_least("detector_area", detector_area, 0.0, strict=True)
    delta = _finite("pixel_half_angle", pixel_half_angle)
    if np.any((delta <= 0) | (delta >= 0.5 * np.pi)):
        raise ValueError(f"pixel_half_angle must lie in (0, pi/2), got {pixel_half_angle!r}")
    # BEGIN EXERCISE ch02.radiance-vs-irradiance
    theta_disk = np.arctan2(radius, distance)
    # Ω of the disk: the cap of directions it covers, 2π (1 − cos θ_d)
    solid_angle = 2.0 * np.pi * (1.0 - np.cos(theta_disk))
    # E = ∫ L cos θ dω over that cap = π L sin² θ_d, and the flux on the detector
    irradiance = np.pi * radiance * np.sin(theta_disk) ** 2
    power = irradiance * detector_area
    # the pixel only integrates the directions inside its own cone of half-angle δ
    pixel_power = np.pi * radiance * np.sin(np.minimum(theta_disk, delta)) ** 2 * detector_area
    # radiance = flux / (area × projected solid angle): divide by the pixel's π sin² δ
    pixel_radiance = pixel_power / (detector_area * np.pi * np.sin(delta) ** 2)
    return EmitterView(solid_angle, irradiance, power, pixel_power, pixel_radiance)
    # END EXERCISE
