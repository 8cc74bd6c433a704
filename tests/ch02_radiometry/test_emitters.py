"""Chapter 2: Lambertian emitters, and radiance versus irradiance.

Closed forms are checked against quadrature done here, and against Monte Carlo estimates with
fixed seeds whose mean must lie within z·σ/√N of the closed form (σ the sample standard
deviation, z the two-sided normal quantile for α = 0.01 Šidák-corrected over every Monte
Carlo comparison in this file).
"""

import numpy as np
import pytest
from scipy import integrate

from renderer import radiometry as rad

from .mc_check import assert_mc_agrees as check_mc, critical_z

pytestmark = pytest.mark.chapter(2)

# --- the Monte Carlo cases of this file (their number sets the Šidák correction) ---
EMITTER_MC = [(10.0, 0.25), (3.0, 2.0)]                       # (power W, area m²)
# the disk seen on axis: radiance, radius, detector area, pixel half-angle, and distances
VIEW = dict(radiance=2.0, radius=1.0, detector_area=1e-4, pixel_half_angle=0.1)
PIXEL_MC = [1.0, 9.9, 25.0]             # fills the pixel, just fills it, smaller than the pixel
WHOLE_DISK_MC = [("irradiance", 0.5), ("irradiance", 30.0), ("solid_angle", 0.5), ("solid_angle", 30.0)]

M_TESTS = len(EMITTER_MC) + len(PIXEL_MC) + len(WHOLE_DISK_MC)
ALPHA = 0.01
Z = critical_z(M_TESTS, ALPHA)
N = 1_000_000


def assert_mc_agrees(samples, expected):
    """The sample mean lies within Z·σ/√N of `expected`, Z Šidák-corrected over this file."""
    check_mc(samples, expected, Z)


def power_by_quadrature(radiance, area):
    """Φ = A ∫_0^{2π} ∫_0^{π/2} L cos θ sin θ dθ dφ, integrated numerically."""
    inner = integrate.dblquad(lambda theta, phi: radiance * np.cos(theta) * np.sin(theta),
                              0.0, 2 * np.pi, 0.0, 0.5 * np.pi, epsrel=1e-12)[0]
    return area * inner


# ------------------------------------------------------------------- Lambertian emitters

@pytest.mark.item("ch02.emitter-radiance")
@pytest.mark.parametrize("power, area", EMITTER_MC + [(1.0, 1.0)])
def test_radiance_from_power_matches_quadrature(power, area):
    """The radiance we get back, integrated over the emitter and its hemisphere, returns the power."""
    radiance = rad.lambertian_radiance(power, area)
    assert power_by_quadrature(radiance, area) == pytest.approx(power, rel=1e-10, abs=1e-14)


@pytest.mark.item("ch02.emitter-radiance")
def test_radiance_from_power_on_arrays():
    power = np.array([[1.0, 2.0, 4.0]])
    area = np.array([[1.0], [2.0]])
    radiance = rad.lambertian_radiance(power, area)
    assert radiance.shape == (2, 3)
    np.testing.assert_allclose(radiance * np.pi * area, np.broadcast_to(power, (2, 3)), rtol=1e-14)
    with pytest.raises(ValueError, match="area"):
        rad.lambertian_radiance(1.0, 0.0)


@pytest.mark.item("ch02.emitter-radiance")
@pytest.mark.parametrize("radiance, area", [(1.0, 1.0), (0.3, 7.0)])
def test_power_from_radiance_matches_quadrature(radiance, area):
    assert rad.lambertian_power(radiance, area) == pytest.approx(power_by_quadrature(radiance, area), rel=1e-10)


@pytest.mark.item("ch02.emitter-radiance")
@pytest.mark.parametrize("case", range(len(EMITTER_MC)))
def test_emitted_power_monte_carlo(case):
    """Directions uniform on the hemisphere (pdf 1/(2π) per sr): Φ = A · E[L cos θ / pdf]."""
    power, area = EMITTER_MC[case]
    radiance = rad.lambertian_radiance(power, area)
    rng = np.random.default_rng([2, 10, case])
    cos_theta = rng.random(N)                 # z of a uniform hemisphere direction is uniform
    samples = area * radiance * cos_theta * (2 * np.pi)
    assert_mc_agrees(samples, power)


# ------------------------------------------------- radiance versus irradiance (the disk)

def view(distance):
    return rad.disk_emitter_view(distance=distance, **VIEW)


@pytest.mark.item("ch02.radiance-vs-irradiance")
def test_pixel_radiance_does_not_depend_on_distance():
    """While the disk fills the pixel the pixel reads L; Ω, E and Φ all fall with distance."""
    L, R, a, delta = VIEW["radiance"], VIEW["radius"], VIEW["detector_area"], VIEW["pixel_half_angle"]
    fills = np.array([0.2, 1.0, 3.0, R / np.tan(delta)])
    seen = view(fills)
    np.testing.assert_allclose(seen.pixel_radiance, L, rtol=1e-12)
    np.testing.assert_allclose(seen.pixel_power, L * a * np.pi * np.sin(delta) ** 2, rtol=1e-12)
    for falling in (seen.solid_angle, seen.irradiance, seen.power):
        assert np.all(np.diff(falling) < 0)


@pytest.mark.item("ch02.radiance-vs-irradiance")
def test_whole_disk_quantities_match_quadrature():
    """Ω = ∫ cos θ / ρ² dA and E = ∫ L cos² θ / ρ² dA over the disk, integrated over its radius s."""
    L, R, a = VIEW["radiance"], VIEW["radius"], VIEW["detector_area"]
    for d in (0.3, 2.0, 40.0):
        omega = integrate.quad(lambda s: 2 * np.pi * s * d / (d * d + s * s) ** 1.5, 0, R)[0]
        irradiance = integrate.quad(lambda s: 2 * np.pi * s * L * d * d / (d * d + s * s) ** 2, 0, R)[0]
        seen = view(d)
        assert seen.solid_angle == pytest.approx(omega, rel=1e-9)
        assert seen.irradiance == pytest.approx(irradiance, rel=1e-9)
        assert seen.power == pytest.approx(irradiance * a, rel=1e-9)


@pytest.mark.item("ch02.radiance-vs-irradiance")
def test_inverse_square_far_away_and_a_pixel_that_sees_a_dot():
    """Far away Φ·d² → L π R² a (the disk's intensity times a); the pixel then averages in darkness."""
    L, R, a, delta = VIEW["radiance"], VIEW["radius"], VIEW["detector_area"], VIEW["pixel_half_angle"]
    d = np.array([100.0, 1000.0])
    seen = view(d)
    np.testing.assert_allclose(seen.power * d ** 2, L * np.pi * R ** 2 * a, rtol=(R / d[0]) ** 2)
    # the disk is smaller than the pixel: only the fraction sin²θ_d / sin²δ of it is lit
    sin2_disk = R ** 2 / (R ** 2 + d ** 2)
    np.testing.assert_allclose(seen.pixel_radiance, L * sin2_disk / np.sin(delta) ** 2, rtol=1e-10)
    assert np.all(seen.pixel_radiance < L)


@pytest.mark.item("ch02.radiance-vs-irradiance")
@pytest.mark.parametrize("case", range(len(PIXEL_MC)))
def test_pixel_radiance_monte_carlo_rays(case):
    """Trace rays from the detector into the pixel's cone and average what they carry.

    Directions uniform in the cone of half-angle δ (pdf 1/Ω_pix per sr, Ω_pix = 2π(1 − cos δ)).
    A ray that meets the disk (plane z = d, radius R) carries L, whatever d is; the pixel
    reading is ∫ L_i cos θ dω / (π sin² δ), estimated by L_i cos θ / pdf / (π sin² δ).
    """
    distance = PIXEL_MC[case]
    L, R, delta = VIEW["radiance"], VIEW["radius"], VIEW["pixel_half_angle"]
    rng = np.random.default_rng([2, 11, case])
    u = rng.random((2, N))
    cos_theta = 1.0 - u[0] * (1.0 - np.cos(delta))
    sin_theta = np.sqrt(1.0 - cos_theta ** 2)
    phi = 2 * np.pi * u[1]
    t = distance / cos_theta                            # where the ray meets the disk's plane
    hit_x, hit_y = t * sin_theta * np.cos(phi), t * sin_theta * np.sin(phi)
    radiance_in = np.where(hit_x ** 2 + hit_y ** 2 <= R * R, L, 0.0)
    pdf = 1.0 / (2 * np.pi * (1.0 - np.cos(delta)))
    samples = radiance_in * cos_theta / pdf / (np.pi * np.sin(delta) ** 2)
    assert_mc_agrees(samples, view(distance).pixel_radiance)


@pytest.mark.item("ch02.radiance-vs-irradiance")
@pytest.mark.parametrize("case", range(len(WHOLE_DISK_MC)))
def test_whole_disk_monte_carlo_area_sampling(case):
    """Points uniform on the disk (pdf 1/(π R²) per area), Jacobian dω = cos θ_y dA / ρ².

    Both cosines equal d/ρ on the axis, so Ω is estimated by π R² (d/ρ) / ρ² and E by
    π R² L (d/ρ)² / ρ².
    """
    quantity, distance = WHOLE_DISK_MC[case]
    L, R = VIEW["radiance"], VIEW["radius"]
    rng = np.random.default_rng([2, 12, case])
    s = R * np.sqrt(rng.random(N))                     # radius of a uniform point on the disk
    rho2 = distance ** 2 + s ** 2
    cos = distance / np.sqrt(rho2)
    if quantity == "solid_angle":
        samples = np.pi * R ** 2 * cos / rho2
    else:
        samples = np.pi * R ** 2 * L * cos * cos / rho2
    assert_mc_agrees(samples, getattr(view(distance), quantity))
