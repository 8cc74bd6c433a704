"""Chapter 4: f_r for a matte surface, the Lambertian BRDF f = ρ/π.

The BSDF works in float32, so values are compared to a relative FLOAT32 = 4·2⁻²⁴ (a few
roundings of ρ/π); the energy integral uses a Gauss–Legendre rule that integrates the correct
(constant) BRDF times cos θ exactly, so it too is checked to float32 rounding. Nothing here is
random except the test directions, drawn once from a fixed seed.
"""
from __future__ import annotations

import numpy as np
import pytest

from renderer.bsdfs import Diffuse, TwoSided

pytestmark = pytest.mark.chapter(4)

RHO = np.array([0.2, 0.5, 0.9], np.float32)
FLOAT32 = 4 * 2.0 ** -24


def sphere_directions(n, seed):
    """n directions uniform on the sphere (normalised Gaussians), (3, n) float32."""
    g = np.random.default_rng(seed).standard_normal((3, n))
    return (g / np.linalg.norm(g, axis=0)).astype(np.float32)


def upper(w):
    w = w.copy()
    w[2] = np.abs(w[2])
    return w


@pytest.mark.item("ch04.lambertian-brdf")
def test_value_is_albedo_over_pi_in_every_direction():
    wo, wi = upper(sphere_directions(1000, 1)), upper(sphere_directions(1000, 2))
    f = Diffuse(RHO).eval(wo, wi)
    assert f.shape == (3, 1000)
    expected = (RHO.astype(float) / np.pi)[:, None]
    err = np.abs(f - expected).max(1) / expected[:, 0]
    assert np.all(err <= FLOAT32), f"f differs from ρ/π = {expected[:, 0]} by up to {err.max():.2g} (relative)"


@pytest.mark.item("ch04.lambertian-brdf")
def test_reciprocity():
    """Helmholtz reciprocity: swapping the two directions leaves f unchanged, on every side."""
    wo, wi = sphere_directions(1000, 3), sphere_directions(1000, 4)
    bsdf = Diffuse(RHO)
    assert np.array_equal(bsdf.eval(wo, wi), bsdf.eval(wi, wo))


@pytest.mark.item("ch04.lambertian-brdf")
@pytest.mark.parametrize("cos_o", [1.0, 0.6, 0.05])
def test_reflects_exactly_the_albedo(cos_o):
    """Energy: ∫_H f(ω_o, ω_i) cos θ_i dω_i = ρ (for the constant ρ/π: ρ/π · π).

    The integral is a product rule on (μ = cos θ_i, φ): Gauss–Legendre in μ (exact for the
    polynomial μ) and the midpoint rule in φ (exact for a constant in φ).
    """
    g, w = np.polynomial.legendre.leggauss(8)
    mu, w_mu = 0.5 * (g + 1), 0.5 * w
    phi = (np.arange(16) + 0.5) * 2 * np.pi / 16
    MU, PHI = np.meshgrid(mu, phi, indexing="ij")
    s = np.sqrt(1 - MU ** 2)
    wi = np.stack([s * np.cos(PHI), s * np.sin(PHI), MU]).reshape(3, -1).astype(np.float32)
    wo = np.tile(np.array([[np.sqrt(1 - cos_o ** 2)], [0.0], [cos_o]], np.float32), (1, wi.shape[1]))
    f = Diffuse(RHO).eval(wo, wi).astype(float)
    weights = (np.outer(w_mu, np.full(16, 2 * np.pi / 16))).ravel()
    reflected = (f * wi[2].astype(float) * weights).sum(1)
    err = np.abs(reflected - RHO) / RHO
    assert np.all(err <= FLOAT32), f"∫ f cos dω = {reflected} vs ρ = {RHO} (cos θ_o = {cos_o})"


@pytest.mark.item("ch04.lambertian-brdf")
def test_one_sided_nothing_below_the_surface():
    """Mitsuba's diffuse BSDF reflects only on its front side: 0 whenever wo or wi is below."""
    w = sphere_directions(2000, 5)
    wo, wi = w[:, :1000], w[:, 1000:]
    f = Diffuse(RHO).eval(wo, wi)
    below = (wo[2] <= 0) | (wi[2] <= 0)
    assert below.any() and (~below).any()
    assert np.all(f[:, below] == 0), "light below the surface must not be reflected"
    assert np.all(f[:, ~below] > 0)


@pytest.mark.item("ch04.lambertian-brdf")
def test_twosided_shades_the_back_face_like_the_front():
    """TwoSided(Diffuse) seen from below (both directions below) is the same ρ/π; light
    still cannot cross the surface (one direction on each side gives 0)."""
    wo, wi = upper(sphere_directions(500, 6)), upper(sphere_directions(500, 7))
    back_o, back_i = wo * np.array([[1], [1], [-1]], np.float32), wi * np.array([[1], [1], [-1]], np.float32)
    bsdf = TwoSided(Diffuse(RHO))
    assert np.array_equal(bsdf.eval(back_o, back_i), Diffuse(RHO).eval(wo, wi))
    assert np.all(bsdf.eval(back_o, wi) == 0)
