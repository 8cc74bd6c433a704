"""Chapter 2: solid angles of a cap, a sphere, a triangle and a rectangle.

Each closed form in `renderer.radiometry` is checked twice:
- against an independent derivation done here (numerical quadrature of dω = sin θ dθ dφ or of
  dω = cos θ dA / ρ², or Girard's spherical excess for triangles), to floating-point accuracy;
- against a Monte Carlo estimate with a fixed seed. The estimate's mean must lie within
  z·σ/√N of the closed form, σ being the sample standard deviation; z is the two-sided
  normal quantile for α = 0.01 Šidák-corrected over every Monte Carlo comparison in this file.
"""

import numpy as np
import pytest
from scipy import integrate

from renderer import radiometry as rad

from .mc_check import assert_mc_agrees as check_mc, critical_z

pytestmark = pytest.mark.chapter(2)

# --- the Monte Carlo cases of this file (their number sets the Šidák correction) ---
CAP_MC = [0.1, 0.7, 0.5 * np.pi, 2.5]
SPHERE_MC = [(1.0, 1.5), (0.5, 4.0), (2.0, 2.2)]
TRIANGLES = {
    # viewpoint, v0, v1, v2
    "moderate": ([0.2, 0.1, 0.0], [-0.5, -0.4, 1.0], [1.2, -0.3, 1.3], [0.1, 0.9, 0.8]),
    # a large triangle just above the viewpoint: Ω > π, the Van Oosterom denominator is < 0
    "wide": ([0.0, 0.0, 0.0], [-3.0, -2.0, 0.3], [3.0, -2.0, 0.3], [0.0, 3.0, 0.3]),
    # the same triangle with the opposite winding, seen from its front side
    "reversed": ([0.0, 0.0, 0.0], [-3.0, -2.0, 0.3], [0.0, 3.0, 0.3], [3.0, -2.0, 0.3]),
    "far": ([1.0, -2.0, 0.5], [2.0, 1.0, 3.0], [3.5, 1.5, 3.0], [2.2, 2.8, 3.6]),
}
RECTANGLE_MC = [(2.0, 1.0, 0.5, "centre"), (1.0, 3.0, 2.0, "corner"), (0.3, 0.3, 5.0, "centre")]

M_TESTS = len(CAP_MC) + len(SPHERE_MC) + len(TRIANGLES) + len(RECTANGLE_MC)
ALPHA = 0.01
Z = critical_z(M_TESTS, ALPHA)
N = 1_000_000


def assert_mc_agrees(samples, expected):
    """The sample mean lies within Z·σ/√N of `expected`, Z Šidák-corrected over this file."""
    check_mc(samples, expected, Z)


def uniform_sphere_directions(rng, n):
    """Unit directions, uniform on the sphere: (3, n), pdf 1/(4π) per steradian."""
    u = rng.random((2, n))
    z = 1.0 - 2.0 * u[0]
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = 2.0 * np.pi * u[1]
    return np.stack((r * np.cos(phi), r * np.sin(phi), z))


def uniform_sphere_points(rng, n, radius):
    """Points uniform on a sphere of `radius` centred at 0, and their outward normals.

    Returns (points (3, n), normals (3, n)); pdf 1/(4π r²) per unit area.
    """
    g = rng.standard_normal((3, n))
    normals = g / np.linalg.norm(g, axis=0)
    return radius * normals, normals


def ray_hits_triangle(origin, dirs, v0, v1, v2):
    """Möller–Trumbore test of rays from one origin (3,) along dirs (3, n) against a triangle, both faces."""
    e1, e2 = v1 - v0, v2 - v0
    p = np.cross(dirs.T, e2).T
    det = e1 @ p
    s = origin - v0
    u = (s @ p) / det
    q = np.cross(s, e1)
    v = (q @ dirs) / det
    t = (e2 @ q) / det
    return (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)


def girard_solid_angle(point, v0, v1, v2):
    """Solid angle of a triangle from Girard's theorem: the spherical excess A + B + C − π.

    The vertices are projected onto the unit sphere around the viewpoint; the angle of the
    spherical triangle at a vertex is the angle between the tangents of its two sides there.
    """
    a, b, c = (np.asarray(v, float) - point for v in (v0, v1, v2))
    a, b, c = (v / np.linalg.norm(v) for v in (a, b, c))

    def corner(p, q, r):
        tq, tr = q - (p @ q) * p, r - (p @ r) * p
        return np.arccos(np.clip(tq @ tr / np.linalg.norm(tq) / np.linalg.norm(tr), -1, 1))

    return corner(a, b, c) + corner(b, c, a) + corner(c, a, b) - np.pi


# ------------------------------------------------------------------------------- caps

@pytest.mark.item("ch02.solid-angle")
@pytest.mark.parametrize("half_angle", [0.0, 0.1, 0.7, 0.5 * np.pi, 2.5, np.pi])
def test_cap_matches_quadrature(half_angle):
    """Ω = ∫_0^{2π} ∫_0^θ sin θ' dθ' dφ, integrated numerically."""
    expected = 2.0 * np.pi * integrate.quad(np.sin, 0.0, half_angle)[0]
    assert rad.spherical_cap_solid_angle(half_angle) == pytest.approx(expected, rel=1e-10, abs=1e-14)


@pytest.mark.item("ch02.solid-angle")
def test_cap_landmarks_and_arrays():
    """Hemisphere 2π, sphere 4π, and an array in gives the same array out."""
    assert rad.spherical_cap_solid_angle(0.5 * np.pi) == pytest.approx(2 * np.pi, rel=1e-12)
    assert rad.spherical_cap_solid_angle(np.pi) == pytest.approx(4 * np.pi, rel=1e-12)
    angles = np.linspace(0.0, np.pi, 7).reshape(7, 1)
    values = rad.spherical_cap_solid_angle(angles)
    assert values.shape == (7, 1)
    assert np.all(np.diff(values[:, 0]) > 0)


@pytest.mark.item("ch02.solid-angle")
@pytest.mark.parametrize("case", range(len(CAP_MC)))
def test_cap_monte_carlo(case):
    """Uniform directions on the sphere (pdf 1/(4π) per sr): Ω = 4π · P(direction inside the cap)."""
    half_angle = CAP_MC[case]
    rng = np.random.default_rng([2, 1, case])
    w = uniform_sphere_directions(rng, N)
    samples = 4.0 * np.pi * (w[2] >= np.cos(half_angle))
    assert_mc_agrees(samples, rad.spherical_cap_solid_angle(half_angle))


# ------------------------------------------------------------------------------ spheres

def sphere_solid_angle_by_area(radius, distance):
    """Ω = ∫ cos θ_y / ρ² dA over the part of the sphere facing the viewer, by quadrature.

    Viewer on the +z axis at `distance`; a sphere point at polar angle φ from +z has
    ρ² = d² + r² − 2 d r cos φ and cos θ_y = (d cos φ − r) / ρ; it faces the viewer while
    cos φ > r/d. The ring at φ has area 2π r² sin φ dφ.
    """
    def integrand(phi):
        rho = np.sqrt(distance ** 2 + radius ** 2 - 2 * distance * radius * np.cos(phi))
        return 2 * np.pi * radius ** 2 * np.sin(phi) * (distance * np.cos(phi) - radius) / rho ** 3

    return integrate.quad(integrand, 0.0, np.arccos(radius / distance))[0]


@pytest.mark.item("ch02.solid-angle")
@pytest.mark.parametrize("radius, distance", [(1.0, 1.5), (0.5, 4.0), (2.0, 2.2), (1e-3, 10.0)])
def test_sphere_matches_area_integral(radius, distance):
    expected = sphere_solid_angle_by_area(radius, distance)
    assert rad.sphere_solid_angle(radius, distance) == pytest.approx(expected, rel=1e-8)


@pytest.mark.item("ch02.solid-angle")
def test_sphere_from_inside_and_far_away():
    """Inside, every direction sees the sphere; on it, a hemisphere; far away Ω → π r²/d²."""
    assert rad.sphere_solid_angle(1.0, 0.3) == pytest.approx(4 * np.pi)
    assert rad.sphere_solid_angle(1.0, 1.0) == pytest.approx(2 * np.pi)
    values = rad.sphere_solid_angle(np.array([1.0, 1.0]), np.array([0.5, 1e3]))
    assert values.shape == (2,)
    assert values[0] == pytest.approx(4 * np.pi)
    assert values[1] == pytest.approx(np.pi / 1e6, rel=1e-5)


@pytest.mark.item("ch02.solid-angle")
@pytest.mark.parametrize("case", range(len(SPHERE_MC)))
def test_sphere_monte_carlo_area_sampling(case):
    """Points uniform on the sphere (pdf 1/(4π r²) per area), Jacobian dω = cos θ_y dA / ρ²."""
    radius, distance = SPHERE_MC[case]
    rng = np.random.default_rng([2, 2, case])
    y, n_y = uniform_sphere_points(rng, N, radius)
    to_viewer = np.array([0.0, 0.0, distance])[:, None] - y
    rho = np.linalg.norm(to_viewer, axis=0)
    cos_y = np.sum(n_y * to_viewer, axis=0) / rho
    # only the points facing the viewer are seen (a sphere is convex)
    samples = 4 * np.pi * radius ** 2 * np.maximum(cos_y, 0.0) / rho ** 2
    assert_mc_agrees(samples, rad.sphere_solid_angle(radius, distance))


# ---------------------------------------------------------------------------- triangles

@pytest.mark.item("ch02.triangle-solid-angle")
@pytest.mark.parametrize("name", sorted(TRIANGLES))
def test_triangle_matches_girard(name):
    point, v0, v1, v2 = (np.array(v) for v in TRIANGLES[name])
    expected = girard_solid_angle(point, v0, v1, v2)
    assert rad.triangle_solid_angle(point, v0, v1, v2) == pytest.approx(expected, rel=1e-9)


@pytest.mark.item("ch02.triangle-solid-angle")
def test_triangle_batch_of_random_viewpoints():
    """A (3, n) batch of viewpoints, on both sides and close to the triangle, against Girard."""
    rng = np.random.default_rng(202)
    v0, v1, v2 = np.array([0.0, 0.0, 0.0]), np.array([2.0, 0.0, 0.0]), np.array([0.3, 1.5, 0.0])
    points = rng.uniform([-1, -1, -1], [3, 2.5, 1], size=(64, 3)).T
    points[2, :8] = rng.uniform(1e-3, 1e-2, 8) * np.sign(rng.standard_normal(8))
    points[:2, :8] = np.array([[0.8], [0.5]])          # just above/below the interior: Ω → 2π
    values = rad.triangle_solid_angle(points, v0, v1, v2)
    assert values.shape == (64,)
    expected = np.array([girard_solid_angle(p, v0, v1, v2) for p in points.T])
    np.testing.assert_allclose(values, expected, rtol=1e-8)
    assert np.any(values > np.pi)


@pytest.mark.item("ch02.triangle-solid-angle")
def test_triangle_signed_follows_the_normal():
    """Positive when the geometric normal (v1−v0)×(v2−v0) points away from the viewpoint."""
    v0, v1, v2 = np.array([0.0, 0, 1]), np.array([1.0, 0, 1]), np.array([0.0, 1, 1])
    below, above = np.zeros(3), np.array([0.0, 0.0, 2.0])    # the normal is +z
    magnitude = rad.triangle_solid_angle(below, v0, v1, v2)
    assert magnitude > 0
    assert rad.triangle_solid_angle(below, v0, v1, v2, signed=True) == pytest.approx(magnitude)
    assert rad.triangle_solid_angle(above, v0, v1, v2, signed=True) == pytest.approx(-magnitude)
    assert rad.triangle_solid_angle(below, v0, v2, v1, signed=True) == pytest.approx(-magnitude)
    assert rad.triangle_solid_angle(below, v0, v2, v1) == pytest.approx(magnitude)


@pytest.mark.item("ch02.triangle-solid-angle")
@pytest.mark.parametrize("name", sorted(TRIANGLES))
def test_triangle_monte_carlo_directions(name):
    """Uniform directions (pdf 1/(4π) per sr) traced against the triangle: Ω = 4π · P(hit)."""
    point, v0, v1, v2 = (np.array(v) for v in TRIANGLES[name])
    rng = np.random.default_rng([2, 3, sorted(TRIANGLES).index(name)])
    hits = ray_hits_triangle(point, uniform_sphere_directions(rng, N), v0, v1, v2)
    assert_mc_agrees(4 * np.pi * hits, rad.triangle_solid_angle(point, v0, v1, v2))


# --------------------------------------------------------------------------- rectangles

def rectangle_by_quadrature(width, height, distance, foot):
    """Ω = ∫∫ d / (x² + y² + d²)^{3/2} dx dy over the rectangle, the viewer above the origin."""
    x0, y0 = (-width / 2, -height / 2) if foot == "centre" else (0.0, 0.0)
    return integrate.dblquad(lambda y, x: distance / (x * x + y * y + distance ** 2) ** 1.5,
                             x0, x0 + width, y0, y0 + height, epsabs=1e-13, epsrel=1e-11)[0]


@pytest.mark.item("ch02.solid-angle")
@pytest.mark.parametrize("width, height, distance, foot",
                         RECTANGLE_MC + [(4.0, 0.5, 0.1, "centre"), (1.0, 1.0, 0.2, "corner")])
def test_rectangle_matches_quadrature(width, height, distance, foot):
    expected = rectangle_by_quadrature(width, height, distance, foot)
    assert rad.rectangle_solid_angle(width, height, distance, foot) == pytest.approx(expected, rel=1e-8)


@pytest.mark.item("ch02.solid-angle")
def test_rectangle_arcsin_form_and_limits():
    """The centred form equals 4 arcsin(sin α sin β), α = atan(w/2d), β = atan(h/2d); d → 0 gives 2π."""
    w, h, d = np.array([1.0, 3.0, 0.2]), np.array([2.0, 0.5, 0.2]), np.array([0.7, 1.0, 4.0])
    alpha, beta = np.arctan(w / (2 * d)), np.arctan(h / (2 * d))
    np.testing.assert_allclose(rad.rectangle_solid_angle(w, h, d),
                               4 * np.arcsin(np.sin(alpha) * np.sin(beta)), rtol=1e-12)
    assert rad.rectangle_solid_angle(1.0, 1.0, 1e-9) == pytest.approx(2 * np.pi, rel=1e-6)
    assert rad.rectangle_solid_angle(1.0, 1.0, 1e-9, "corner") == pytest.approx(np.pi / 2, rel=1e-6)
    with pytest.raises(ValueError, match="foot"):
        rad.rectangle_solid_angle(1.0, 1.0, 1.0, "edge")


@pytest.mark.item("ch02.solid-angle")
@pytest.mark.parametrize("case", range(len(RECTANGLE_MC)))
def test_rectangle_monte_carlo_area_sampling(case):
    """Points uniform on the rectangle (pdf 1/(w h) per area), Jacobian dω = cos θ dA / ρ² = d dA / ρ³."""
    width, height, distance, foot = RECTANGLE_MC[case]
    rng = np.random.default_rng([2, 4, case])
    u = rng.random((2, N))
    x0, y0 = (-width / 2, -height / 2) if foot == "centre" else (0.0, 0.0)
    x, y = x0 + width * u[0], y0 + height * u[1]
    rho = np.sqrt(x * x + y * y + distance ** 2)
    samples = width * height * distance / rho ** 3
    assert_mc_agrees(samples, rad.rectangle_solid_angle(width, height, distance, foot))


@pytest.mark.item("ch02.solid-angle")
def test_bad_input_is_a_clear_error():
    with pytest.raises(ValueError, match="half_angle"):
        rad.spherical_cap_solid_angle(np.nan)
    with pytest.raises(ValueError, match="half_angle"):
        rad.spherical_cap_solid_angle(4.0)
    with pytest.raises(ValueError, match="radius"):
        rad.sphere_solid_angle(-1.0, 2.0)


@pytest.mark.item("ch02.triangle-solid-angle")
def test_triangle_bad_shape_is_a_clear_error():
    with pytest.raises(ValueError, match="shape"):
        rad.triangle_solid_angle(np.zeros(2), np.zeros(3), np.ones(3), np.ones(3))
