"""Chapter 8: the phase functions `isotropic` and `hg` (Henyey–Greenstein).

A phase function is a density over the sphere of new directions, so it is checked like a sampler:
- χ² goodness of fit of `sample` against the closed-form density written out here (float64,
  independent of renderer.phase), 1e6 samples in 101 × 50 cells of (cos θ, φ) about an oblique
  incoming direction, for isotropic and for g ∈ {−0.9, −0.5, 0.3, 0.8, 0.9} — a flipped sign of g
  puts the forward lobe backward and fails at once;
- the sampled cosines: E[cos θ] = g and E[cos² θ] = (1 + 2g²)/3 (z-tests of the sample means);
- a Kolmogorov–Smirnov test of the sampled cos θ against the closed-form CDF;
- the returned pdf equals `eval`, the weight is 1, and p integrates to 1 (quadrature).
α = 0.01 for the file, Šidák-corrected over its M statistical tests; fixed seeds.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate, stats as sps

from renderer.phase import HenyeyGreenstein, Isotropic
from renderer.verify import chi2_sphere, sidak, z_test_mean

pytestmark = pytest.mark.chapter(8)

G_VALUES = (-0.9, -0.5, 0.3, 0.8, 0.9)
# χ²: isotropic + one per g; moments: two per g; KS: one per g
M = 1 + len(G_VALUES) + 2 * len(G_VALUES) + len(G_VALUES) + 1  # + rayleigh χ²
ALPHA = 0.01
N = 1_000_000
#: an incoming direction not aligned with any axis: wo points back toward the previous vertex
WO = np.array([0.3, -0.5, 0.81], np.float64)
WO /= np.linalg.norm(WO)


def hg_density(g, cos_theta):
    """(1 − g²) / (4π (1 + g² − 2g cos θ)^{3/2}) in float64; θ = 0 is forward scattering."""
    return (1 - g * g) / (4 * np.pi * (1 + g * g - 2 * g * cos_theta) ** 1.5)


def hg_cdf(g, mu):
    """P(cos θ ≤ μ) for the HG density: ∫_{−1}^{μ} 2π p dμ'."""
    return (1 - g * g) / (2 * g) * (1 / np.sqrt(1 + g * g - 2 * g * mu) - 1 / (1 + g))


def wo_batch(k):
    return np.tile(WO.astype(np.float32)[:, None], (1, k))


def scatter_cosine(w):
    """cos θ of directions w (3, k) against the forward direction −wo."""
    return -(np.asarray(w, np.float64) * WO[:, None]).sum(0)


def sampler(phase):
    def sample(u):
        s = phase.sample(wo_batch(u.shape[1]), u.astype(np.float32))
        return s.wi, s.pdf
    return sample


@pytest.mark.item("ch08.hg-sampling")
def test_isotropic_chi2():
    r = chi2_sphere(sampler(Isotropic()), lambda w: np.full(w.shape[1], 1 / (4 * np.pi)), n=N,
                    res=(101, 50), seed=11, alpha=ALPHA, m=M)
    print(f"isotropic χ²: {r.message}")
    assert r.passed, r.message


@pytest.mark.item("ch08.hg-sampling")
@pytest.mark.parametrize("g", G_VALUES)
def test_hg_chi2(g):
    r = chi2_sphere(sampler(HenyeyGreenstein(g)), lambda w: hg_density(g, scatter_cosine(w)), n=N,
                    res=(101, 50), seed=int(100 * g) + 200, alpha=ALPHA, m=M)
    print(f"hg g = {g} χ²: {r.message}")
    assert r.passed, f"hg g = {g}: {r.message}"


def sampled_cosines(g, n, seed):
    u = np.random.default_rng(seed).random((2, n), dtype=np.float32)
    s = HenyeyGreenstein(g).sample(wo_batch(n), u)
    return scatter_cosine(s.wi), s


@pytest.mark.item("ch08.hg-sampling")
@pytest.mark.parametrize("g", G_VALUES)
def test_hg_moments(g):
    """E[cos θ] = g (the asymmetry is the mean cosine) and E[cos² θ] = (1 + 2g²)/3."""
    mu, _ = sampled_cosines(g, 200_000, seed=int(1000 * g) + 5000)
    r1 = z_test_mean(mu, g, alpha=ALPHA, m=M)
    r2 = z_test_mean(mu * mu, (1 + 2 * g * g) / 3, alpha=ALPHA, m=M)
    print(f"hg g = {g} E[cos]: {r1.message}; E[cos²]: {r2.message}")
    assert r1.passed, f"g = {g}, E[cos θ]: {r1.message}"
    assert r2.passed, f"g = {g}, E[cos² θ]: {r2.message}"


@pytest.mark.item("ch08.hg-sampling")
@pytest.mark.parametrize("g", G_VALUES)
def test_hg_cosine_distribution_ks(g):
    mu, _ = sampled_cosines(g, 200_000, seed=int(1000 * g) + 9000)
    p = sps.kstest(mu, lambda x: hg_cdf(g, np.clip(x, -1, 1))).pvalue
    a = sidak(ALPHA, M)
    print(f"hg g = {g} KS p = {p:.3g} (α = {a:.3g})")
    assert p >= a, f"g = {g}: KS test of cos θ against the HG CDF: p = {p:.3g} < {a:.3g}"


@pytest.mark.parametrize("g", (-0.999, -0.9, 0.0, 0.5, 0.9, 0.999))
def test_hg_returns_its_density_and_unit_weight(g):
    mu, s = sampled_cosines(g, 10_000, seed=3)
    assert np.all(np.isfinite(s.wi)) and np.all(np.isfinite(s.pdf)), f"g = {g}: non-finite samples"
    np.testing.assert_allclose(np.linalg.norm(s.wi, axis=0), 1, atol=1e-5)
    np.testing.assert_array_equal(s.weight, 1)
    if abs(g) < 0.99:
        # the pdf returned is the density at the sampled direction, and what eval/pdf say there
        # (for |g| → 1 a float32 direction cannot resolve the lobe's peak: only finiteness)
        np.testing.assert_allclose(s.pdf, hg_density(g, mu), rtol=2e-3)
        phase = HenyeyGreenstein(g)
        np.testing.assert_allclose(phase.eval(wo_batch(mu.size), s.wi), s.pdf, rtol=2e-3)
        np.testing.assert_allclose(phase.pdf(wo_batch(mu.size), s.wi), s.pdf, rtol=2e-3)


@pytest.mark.parametrize("g", (-0.9, 0.0, 0.8))
def test_hg_integrates_to_one(g):
    phase = HenyeyGreenstein(g)

    def p_of_mu(mu):
        # a direction at cos θ = μ from the forward direction −WO
        s = np.sin(np.arccos(mu))
        t1 = np.cross(WO, [1.0, 0, 0]); t1 /= np.linalg.norm(t1)
        w = -WO * mu + t1 * s
        return float(phase.eval(wo_batch(1), w.astype(np.float32)[:, None])[0])

    total, _ = integrate.quad(lambda mu: 2 * np.pi * p_of_mu(mu), -1, 1, points=[0.99, 0.999], limit=200,
                              epsabs=1e-5, epsrel=1e-5)
    assert abs(total - 1) < 1e-4, f"∫ p dω = {total} for g = {g}"


def test_hg_rejects_g_outside_the_open_interval():
    for g in (1.0, -1.0, 1.5, float("nan")):
        with pytest.raises(ValueError, match="between -1 and 1"):
            HenyeyGreenstein(g)


def test_rayleigh_chi2():
    """Mitsuba's rayleigh, 3/(16π)(1 + cos²θ), sampled by Cardano's root of its cubic CDF."""
    from renderer.phase import Rayleigh

    density = lambda w: 3 / (16 * np.pi) * (1 + scatter_cosine(w) ** 2)
    r = chi2_sphere(sampler(Rayleigh()), density, n=N, res=(101, 50), seed=12, alpha=ALPHA, m=M)
    print(f"rayleigh χ²: {r.message}")
    assert r.passed, r.message
