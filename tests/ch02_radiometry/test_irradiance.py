"""Chapter 2: irradiance from a sky, a sphere, a disk, a point light and a polygon.

E = ∫ L_i cos θ dω. Each closed form is checked against an independent derivation done here
(quadrature over directions or over the emitter's surface with dω = cos θ_y dA / ρ², or a
different closed form), and against a Monte Carlo estimate with a fixed seed whose mean must
lie within z·σ/√N of the closed form (σ the sample standard deviation, z the two-sided normal
quantile for α = 0.01 Šidák-corrected over every Monte Carlo comparison in this file).
"""

import numpy as np
import pytest
from scipy import integrate

from renderer import radiometry as rad

from .mc_check import assert_mc_agrees as check_mc, critical_z

pytestmark = pytest.mark.chapter(2)

# --- emitters used below -----------------------------------------------------------------
# polygons are (3, k), counter-clockwise seen from the side they light
SQUARE_DOWN = np.array([[-1.0, -1.0, 1.0, 1.0], [-1.0, 1.0, 1.0, -1.0], [1.0, 1.0, 1.0, 1.0]])
TILTED_TRIANGLE = np.array([[0.0, 0.3, 1.5], [0.0, 1.2, 0.2], [1.0, 0.8, 1.4]])
L_SHAPE_UP = np.array([[0.0, 2.0, 2.0, 1.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0, 2.0, 2.0], [1.0] * 6])
# the same regions as triangles, for quadrature and for sampling points
TRIANGLES = {
    "square": [SQUARE_DOWN[:, [0, 1, 2]], SQUARE_DOWN[:, [0, 2, 3]]],
    "triangle": [TILTED_TRIANGLE],
    "l-shape": [L_SHAPE_UP[:, [0, i, i + 1]] for i in range(1, 5)],
}
POLYGONS = {"square": SQUARE_DOWN, "triangle": TILTED_TRIANGLE, "l-shape": L_SHAPE_UP}


def unit(v):
    """`v` scaled to unit length."""
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


# receiving points (3,) and unit normals (3,) for each polygon, all lit and above the horizon
RECEIVERS = {
    "square": [([0.0, 0.0, 0.0], [0, 0, 1]), ([0.5, -0.3, -0.5], unit([0.2, 0.1, 1]))],
    "triangle": [([0.4, 0.3, 0.0], unit([0.0, 0.0, 1.0])), ([-0.5, 0.2, -0.3], unit([0.4, 0.1, 1.0]))],
    "l-shape": [([0.5, 0.5, 2.0], [0, 0, -1]), ([1.5, 1.5, 1.8], unit([-0.2, -0.3, -1.0]))],
}

# --- the Monte Carlo cases of this file (their number sets the Šidák correction) ---
SKY_MC = [0.7]
SPHERE_MC = [(1.0, 0.5, 2.0, 1.0), (3.0, 1.0, 1.5, 1.0), (0.5, 0.3, 1.0, 0.6)]   # L, r, d, cos θ
DISK_MC = [(1.0, 1.0, 0.2), (2.0, 0.5, 1.0), (0.5, 3.0, 10.0)]                # L, R, h
POINT_MC = [(2.0, 1.5, 1.0), (5.0, 3.0, 0.4)]                                 # I, r, cos θ
POLYGON_MC = ["square", "triangle", "l-shape"]

M_TESTS = len(SKY_MC) + len(SPHERE_MC) + len(DISK_MC) + len(POINT_MC) + len(POLYGON_MC)
ALPHA = 0.01
Z = critical_z(M_TESTS, ALPHA)
N = 1_000_000


def assert_mc_agrees(samples, expected):
    """The sample mean lies within Z·σ/√N of `expected`, Z Šidák-corrected over this file."""
    check_mc(samples, expected, Z)


def tilted_normal(cos_theta):
    """A unit normal at angle θ from +z, in the xz-plane."""
    return np.array([np.sqrt(1.0 - cos_theta ** 2), 0.0, cos_theta])


def sphere_area_samples(rng, n, radius, centre, x, normal, radiance):
    """E-estimator samples from points uniform on a sphere (pdf 1/(4π r²) per area).

    Each sample is L cos θ_x cos θ_y / ρ² / pdf; a point is seen from x when its outward
    normal faces x (a sphere is convex), and counts when it is above x's horizon.
    """
    g = rng.standard_normal((3, n))
    n_y = g / np.linalg.norm(g, axis=0)
    to_x = x[:, None] - (centre[:, None] + radius * n_y)
    rho = np.linalg.norm(to_x, axis=0)
    cos_y = np.maximum(np.sum(n_y * to_x, axis=0) / rho, 0.0)
    cos_x = np.maximum(-(normal @ to_x) / rho, 0.0)
    return 4 * np.pi * radius ** 2 * radiance * cos_x * cos_y / rho ** 2


# ---------------------------------------------------------------------------------- sky

@pytest.mark.item("ch02.irradiance")
@pytest.mark.parametrize("radiance", [1.0, 0.7, 12.5])
def test_sky_matches_quadrature(radiance):
    """E = ∫_0^{2π} ∫_0^{π/2} L cos θ sin θ dθ dφ."""
    expected = integrate.dblquad(lambda t, p: radiance * np.cos(t) * np.sin(t),
                                 0, 2 * np.pi, 0, 0.5 * np.pi, epsrel=1e-12)[0]
    assert rad.uniform_sky_irradiance(radiance) == pytest.approx(expected, rel=1e-10)


@pytest.mark.item("ch02.irradiance")
@pytest.mark.parametrize("case", range(len(SKY_MC)))
def test_sky_monte_carlo(case):
    """Directions uniform on the hemisphere (pdf 1/(2π) per sr): E = E[L cos θ / pdf]."""
    radiance = SKY_MC[case]
    rng = np.random.default_rng([2, 20, case])
    samples = radiance * rng.random(N) * 2 * np.pi
    assert_mc_agrees(samples, rad.uniform_sky_irradiance(radiance))


# ------------------------------------------------------------------------- tilted cones

@pytest.mark.item("ch02.irradiance")
@pytest.mark.parametrize("half_angle, cos_axis", [(0.3, 1.0), (0.3, 0.5), (1.0, np.cos(0.5)), (0.05, 0.1)])
def test_cap_irradiance_matches_quadrature(half_angle, cos_axis):
    """E = L ∫∫ (n·ω) sin θ' dθ' dφ' in coordinates around the cone's axis.

    With the axis at angle θ_c from the normal, n·ω = cos θ_c cos θ' + sin θ_c sin θ' cos φ'.
    """
    radiance = 1.7
    s = np.sqrt(1.0 - cos_axis ** 2)
    expected = integrate.dblquad(
        lambda t, p: radiance * (cos_axis * np.cos(t) + s * np.sin(t) * np.cos(p)) * np.sin(t),
        0, 2 * np.pi, 0, half_angle, epsrel=1e-12)[0]
    assert rad.cap_irradiance(radiance, half_angle, cos_axis) == pytest.approx(expected, rel=1e-9)


@pytest.mark.item("ch02.irradiance")
def test_cap_below_the_horizon_is_refused():
    with pytest.raises(ValueError, match="horizon"):
        rad.cap_irradiance(1.0, 0.6, np.cos(1.2))
    with pytest.raises(ValueError, match="horizon"):
        rad.sphere_irradiance(1.0, 1.0, 2.0, cos_theta=0.3)
    with pytest.raises(ValueError, match="outside"):
        rad.sphere_irradiance(1.0, 2.0, 1.0)


# ------------------------------------------------------------------------------ spheres

def sphere_by_quadrature(radiance, radius, distance, cos_theta):
    """E = ∫ L cos θ_x cos θ_y / ρ² dA over the sphere's visible cap, by quadrature.

    The receiver is at the origin with its normal at angle θ from +z; the centre is at
    (0, 0, d). A sphere point at polar angle φ from the direction toward the receiver and
    azimuth ψ has outward normal n_y = (sin φ cos ψ, sin φ sin ψ, −cos φ); it is visible
    while cos φ > r/d.
    """
    n = tilted_normal(cos_theta)

    def integrand(psi, phi):
        n_y = np.array([np.sin(phi) * np.cos(psi), np.sin(phi) * np.sin(psi), -np.cos(phi)])
        y = np.array([0.0, 0.0, distance]) + radius * n_y
        rho = np.linalg.norm(y)
        cos_x = max(n @ y / rho, 0.0)
        cos_y = max(-(n_y @ y) / rho, 0.0)
        return radiance * cos_x * cos_y / rho ** 2 * radius ** 2 * np.sin(phi)

    return integrate.dblquad(integrand, 0, np.arccos(radius / distance), 0, 2 * np.pi,
                             epsrel=1e-10)[0]


@pytest.mark.item("ch02.irradiance")
@pytest.mark.parametrize("radiance, radius, distance, cos_theta", SPHERE_MC + [(1.0, 0.1, 5.0, 0.05)])
def test_sphere_matches_surface_quadrature(radiance, radius, distance, cos_theta):
    expected = sphere_by_quadrature(radiance, radius, distance, cos_theta)
    assert rad.sphere_irradiance(radiance, radius, distance, cos_theta) == pytest.approx(expected, rel=1e-7)


@pytest.mark.item("ch02.irradiance")
@pytest.mark.parametrize("case", range(len(SPHERE_MC)))
def test_sphere_monte_carlo_area_sampling(case):
    radiance, radius, distance, cos_theta = SPHERE_MC[case]
    rng = np.random.default_rng([2, 21, case])
    samples = sphere_area_samples(rng, N, radius, np.array([0.0, 0.0, distance]), np.zeros(3),
                                  tilted_normal(cos_theta), radiance)
    assert_mc_agrees(samples, rad.sphere_irradiance(radiance, radius, distance, cos_theta))


# -------------------------------------------------------------------------------- disks

@pytest.mark.item("ch02.irradiance")
@pytest.mark.parametrize("radiance, radius, height", DISK_MC + [(1.0, 1e-3, 1.0)])
def test_disk_matches_radial_quadrature(radiance, radius, height):
    """E = ∫_0^R L (h/ρ)² / ρ² 2π s ds with ρ² = h² + s²: both cosines are h/ρ on the axis."""
    expected = integrate.quad(lambda s: radiance * height ** 2 / (height ** 2 + s ** 2) ** 2 * 2 * np.pi * s,
                              0, radius, epsrel=1e-12)[0]
    assert rad.disk_irradiance(radiance, radius, height) == pytest.approx(expected, rel=1e-9)


@pytest.mark.item("ch02.irradiance")
def test_disk_limits():
    """An infinite disk is a sky (π L); far away the disk is a point of intensity π R² L."""
    assert rad.disk_irradiance(1.0, 1e8, 1.0) == pytest.approx(np.pi, rel=1e-12)
    h = np.array([1e3, 1e4])
    np.testing.assert_allclose(rad.disk_irradiance(2.0, 1.0, h), 2.0 * np.pi / h ** 2, rtol=1e-6)


@pytest.mark.item("ch02.irradiance")
@pytest.mark.parametrize("case", range(len(DISK_MC)))
def test_disk_monte_carlo_area_sampling(case):
    """Points uniform on the disk (pdf 1/(π R²) per area), Jacobian dω = cos θ_y dA / ρ²."""
    radiance, radius, height = DISK_MC[case]
    rng = np.random.default_rng([2, 22, case])
    u = rng.random((2, N))
    s, phi = radius * np.sqrt(u[0]), 2 * np.pi * u[1]
    y = np.stack((s * np.cos(phi), s * np.sin(phi), np.full(N, height)))
    rho = np.linalg.norm(y, axis=0)
    cos_x = y[2] / rho                   # receiver normal +z at the origin
    cos_y = y[2] / rho                   # disk normal −z, facing the receiver
    samples = np.pi * radius ** 2 * radiance * cos_x * cos_y / rho ** 2
    assert_mc_agrees(samples, rad.disk_irradiance(radiance, radius, height))


# ------------------------------------------------------------------------- point lights

@pytest.mark.item("ch02.irradiance")
@pytest.mark.parametrize("intensity, distance, cos_theta", POINT_MC + [(1.0, 0.1, 0.9)])
def test_point_light_matches_flux_through_a_small_patch(intensity, distance, cos_theta):
    """E = flux through a tiny tilted square / its area, the flux being I ∫ dω = I ∫ cos θ_y / ρ² dA."""
    side = 1e-3 * distance
    m = np.array([np.sqrt(1 - cos_theta ** 2), 0.0, -cos_theta])    # patch normal, toward the light
    t1 = np.array([cos_theta, 0.0, np.sqrt(1 - cos_theta ** 2)])
    t2 = np.array([0.0, 1.0, 0.0])
    centre = np.array([0.0, 0.0, distance])                          # the light is at the origin

    def integrand(b, a):
        y = centre + a * t1 + b * t2
        rho = np.linalg.norm(y)
        return intensity * (-(m @ y) / rho) / rho ** 2

    half = 0.5 * side
    flux = integrate.dblquad(integrand, -half, half, -half, half, epsrel=1e-12)[0]
    assert rad.point_light_irradiance(intensity, distance, cos_theta) == pytest.approx(flux / side ** 2, rel=1e-5)


@pytest.mark.item("ch02.irradiance")
def test_point_light_behind_the_surface_and_arrays():
    assert rad.point_light_irradiance(3.0, 2.0, -0.5) == 0.0
    values = rad.point_light_irradiance(4.0, np.array([1.0, 2.0, 4.0]), np.array([1.0, 0.5, -1.0]))
    np.testing.assert_allclose(values, [4.0, 0.5, 0.0], rtol=1e-14)


@pytest.mark.item("ch02.irradiance")
@pytest.mark.parametrize("case", range(len(POINT_MC)))
def test_point_light_as_a_tiny_sphere_monte_carlo(case):
    """A uniform sphere of radius ε and radiance L has intensity I = π ε² L in every direction.

    While it stays above the horizon its irradiance is exactly I cos θ / d², so sampling its
    surface (pdf 1/(4π ε²) per area) estimates the point light's E without a delta function.
    """
    intensity, distance, cos_theta = POINT_MC[case]
    eps = 0.01 * distance
    rng = np.random.default_rng([2, 23, case])
    samples = sphere_area_samples(rng, N, eps, np.array([0.0, 0.0, distance]), np.zeros(3),
                                  tilted_normal(cos_theta), intensity / (np.pi * eps ** 2))
    assert_mc_agrees(samples, rad.point_light_irradiance(intensity, distance, cos_theta))


# ----------------------------------------------------------------------------- polygons

def polygon_by_quadrature(name, x, n, radiance):
    """E = ∫ L cos θ_x cos θ_y / ρ² dA over the polygon's triangles, one-sided, by quadrature."""
    total = 0.0
    for tri in TRIANGLES[name]:
        v0, e1, e2 = tri[:, 0], tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
        normal = np.cross(e1, e2)
        area2 = np.linalg.norm(normal)
        normal = normal / area2

        def integrand(t, s):
            d = v0 + s * e1 + t * e2 - x
            rho2 = d @ d
            cos_x = max(n @ d, 0.0) / np.sqrt(rho2)
            cos_y = max(-(normal @ d), 0.0) / np.sqrt(rho2)
            return radiance * cos_x * cos_y / rho2 * area2

        total += integrate.dblquad(integrand, 0, 1, 0, lambda s: 1 - s, epsrel=1e-10, epsabs=1e-13)[0]
    return total


def corner_form_factor(a, b, h):
    """Form factor from a point to a parallel a × b rectangle whose corner is h above it (a textbook closed form)."""
    A, B = a / h, b / h
    return (A / np.sqrt(1 + A * A) * np.arctan(B / np.sqrt(1 + A * A))
            + B / np.sqrt(1 + B * B) * np.arctan(A / np.sqrt(1 + B * B))) / (2 * np.pi)


@pytest.mark.item("ch02.polygon-irradiance")
def test_polygon_parallel_square_matches_form_factors():
    """A batch of points under the square, normals up: E = π L Σ F over the four corner rectangles."""
    radiance = 1.3
    rng = np.random.default_rng(2024)
    n = 16
    xy = rng.uniform(-0.95, 0.95, (2, n))
    depth = rng.uniform(0.1, 2.0, n)
    points = np.vstack((xy, 1.0 - depth))
    normals = np.tile([[0.0], [0.0], [1.0]], n)
    expected = np.zeros(n)
    for sx in (-1.0, 1.0):
        for sy in (-1.0, 1.0):
            expected += np.pi * radiance * corner_form_factor(1.0 - sx * xy[0], 1.0 - sy * xy[1], depth)
    np.testing.assert_allclose(rad.polygon_irradiance(points, normals, SQUARE_DOWN, radiance),
                               expected, rtol=1e-10)


@pytest.mark.item("ch02.polygon-irradiance")
@pytest.mark.parametrize("name", sorted(POLYGONS))
def test_polygon_matches_surface_quadrature(name):
    radiance = 0.8
    points = np.array([p for p, _ in RECEIVERS[name]], float).T
    normals = np.array([m for _, m in RECEIVERS[name]], float).T
    values = rad.polygon_irradiance(points, normals, POLYGONS[name], radiance)
    assert values.shape == (points.shape[1],)
    expected = [polygon_by_quadrature(name, p, m, radiance) for p, m in zip(points.T, normals.T)]
    np.testing.assert_allclose(values, expected, rtol=1e-7)


@pytest.mark.item("ch02.polygon-irradiance")
def test_polygon_brackets_the_disk():
    """Regular k-gons inscribed in and circumscribed about a disk bracket the disk's on-axis E."""
    radius, height, k = 1.0, 0.7, 64
    angles = -2 * np.pi * np.arange(k) / k                 # clockwise from above: lights downward
    ring = np.stack((np.cos(angles), np.sin(angles), np.full(k, height)))
    x, n = np.zeros((3, 1)), np.array([[0.0], [0.0], [1.0]])
    inner = rad.polygon_irradiance(x, n, ring * [[radius], [radius], [1]], 1.0)[0]
    outer_r = radius / np.cos(np.pi / k)
    outer = rad.polygon_irradiance(x, n, ring * [[outer_r], [outer_r], [1]], 1.0)[0]
    disk = np.pi * radius ** 2 / (height ** 2 + radius ** 2)        # π L R² / (h² + R²), L = 1
    assert inner < disk < outer
    assert outer - inner < 2e-3


@pytest.mark.item("ch02.polygon-irradiance")
def test_polygon_is_one_sided():
    """Behind the polygon, or with its winding reversed, a point receives nothing."""
    x = np.array([[0.2, 0.3], [0.1, -0.2], [2.0, 1.5]])
    up, down = np.tile([[0.0], [0.0], [1.0]], 2), np.tile([[0.0], [0.0], [-1.0]], 2)
    np.testing.assert_array_equal(rad.polygon_irradiance(x, down, SQUARE_DOWN, 1.0), 0.0)
    lit_from_above = rad.polygon_irradiance(x, down, SQUARE_DOWN[:, ::-1], 1.0)
    mirrored = x * [[1], [1], [-1]] + [[0], [0], [2]]
    np.testing.assert_allclose(lit_from_above, rad.polygon_irradiance(mirrored, up, SQUARE_DOWN, 1.0),
                               rtol=1e-12)
    assert np.all(lit_from_above > 0)


@pytest.mark.item("ch02.polygon-irradiance")
def test_polygon_cut_by_the_horizon_is_refused():
    x = np.zeros((3, 1))
    sideways = np.array([[1.0], [0.0], [0.0]])
    with pytest.raises(ValueError, match="horizon"):
        rad.polygon_irradiance(x, sideways, SQUARE_DOWN, 1.0)


@pytest.mark.item("ch02.polygon-irradiance")
@pytest.mark.parametrize("name", POLYGON_MC)
def test_polygon_monte_carlo_area_sampling(name):
    """Points uniform on the polygon (pdf 1/A per area: a triangle chosen by area, then uniform in it)."""
    radiance = 0.8
    x, n = (np.asarray(v, float) for v in RECEIVERS[name][-1])
    tris = TRIANGLES[name]
    areas = np.array([0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])) for t in tris])
    rng = np.random.default_rng([2, 24, POLYGON_MC.index(name)])
    which = rng.choice(len(tris), size=N, p=areas / areas.sum())
    u = rng.random((2, N))
    su = np.sqrt(u[0])
    b1, b2 = 1 - su, u[1] * su                                   # uniform barycentrics
    corners = np.stack(tris)                                      # (T, 3, 3)
    v0, v1, v2 = (corners[which, :, j].T for j in range(3))
    y = b1 * v0 + b2 * v1 + (1 - b1 - b2) * v2
    normals = np.stack([unit(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])) for t in tris])[which].T
    d = y - x[:, None]
    rho = np.linalg.norm(d, axis=0)
    cos_x = np.maximum(n @ d, 0.0) / rho
    cos_y = np.maximum(-np.sum(normals * d, axis=0), 0.0) / rho
    samples = areas.sum() * radiance * cos_x * cos_y / rho ** 2
    expected = rad.polygon_irradiance(x[:, None], n[:, None], POLYGONS[name], radiance)[0]
    assert_mc_agrees(samples, expected)
