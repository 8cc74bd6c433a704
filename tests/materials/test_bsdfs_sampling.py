"""The new BSDFs' samplers and energy: plastic, roughplastic, roughdielectric, blendbsdf, mask,
twosided with a back BSDF (chapter 9's checks, for the BSDFs real scenes use).

- χ² goodness of fit of `sample` against `pdf` over the sphere (32 × 64 equal cells of
  cos θ × φ, 4e5 samples, the lobe number drawn with the direction numbers: u is (3, n)), from several
  incident directions — below the surface too for the dielectric — and roughnesses. Delta
  lobes (plastic's coating, mask's null pass) and rejected samples land in one extra cell whose
  expected count is 1 − ∫ pdf. α = 0.01 for the family, Šidák over its cases;
- the sample's pdf is `pdf(wo, wi)` and its weight `eval·|cos|/pdf` (to float32 rounding);
  plastic's delta lobe weighs F·specular/p_s;
- reciprocity: f(wo, wi) = f(wi, wo) for the reflecting BSDFs, and for refraction the
  radiance form f(wo, wi)/η_wo² = f(wi, wo)/η_wi²;
- the white furnace: the albedo ∫ f |cos| dω_i measured from the sample weights equals the
  albedo computed here without sampling — plastic in closed form F + ρ(1 − F)(1 − F̄_ext)/
  (η²(1 − F_dr)), the others by Gauss–Legendre quadrature of `eval` over the sphere (plus the
  null pass 1 − opacity for `mask`) — and stays
  ≤ 1 (for the dielectric the energy is weight·η², radiance being scaled by 1/η² on refraction).
"""

import numpy as np
import pytest
from scipy import integrate
from scipy import stats as sps

from renderer.bsdfs.blend import BlendBSDF
from renderer.bsdfs.diffuse import Diffuse
from renderer.bsdfs.fresnel import fresnel_dielectric
from renderer.bsdfs.mask import Mask
from renderer.bsdfs.plastic import Plastic
from renderer.bsdfs.roughconductor import RoughConductor
from renderer.bsdfs.roughdielectric import RoughDielectric
from renderer.bsdfs.roughplastic import RoughPlastic
from renderer.bsdfs.twosided import TwoSided
from renderer.verify import sidak, z_test_estimate

from .chi2_family import case_id, case_params, result_of, run_selected, sampler_chi2
from .mitsuba_kit import directions

pytestmark = pytest.mark.chapter(9)


def direction(theta_deg, n=1, phi=0.3):
    """(3, n) float32 at polar angle θ (degrees; > 90 is below the surface)."""
    t = np.radians(theta_deg)
    w = np.array([[np.sin(t) * np.cos(phi)], [np.sin(t) * np.sin(phi)], [np.cos(t)]])
    return np.repeat(w, n, axis=1).astype(np.float32)


BSDFS = {
    "plastic": lambda: Plastic(diffuse_reflectance=[0.7, 0.5, 0.2]),
    "roughplastic-beckmann-0.2": lambda: RoughPlastic("beckmann", 0.2),
    "roughplastic-ggx-0.5-nonlinear": lambda: RoughPlastic("ggx", 0.5, nonlinear=True,
                                                           diffuse_reflectance=[0.9, 0.5, 0.1]),
    "roughdielectric-beckmann-0.3": lambda: RoughDielectric("beckmann", 0.3),
    "roughdielectric-ggx-0.3": lambda: RoughDielectric("ggx", 0.3),
    "roughdielectric-ggx-0.8": lambda: RoughDielectric("ggx", 0.8),
    "roughdielectric-beckmann-0.5-dcos": lambda: RoughDielectric("beckmann", 0.5, sample_visible=False),
    "roughdielectric-ggx-aniso": lambda: RoughDielectric("ggx", alpha_u=0.15, alpha_v=0.5, int_ior=1.33),
    "blend": lambda: BlendBSDF(0.4, Diffuse([0.8, 0.8, 0.8]), RoughConductor("ggx", alpha=0.3, material="Cu")),
    "mask": lambda: Mask(RoughPlastic("ggx", 0.3), 0.7),
    "twosided-back": lambda: TwoSided(Diffuse([0.5, 0.5, 0.5]), RoughPlastic("beckmann", 0.4)),
}
_MADE = {}


def bsdf(name):
    if name not in _MADE:
        _MADE[name] = BSDFS[name]()
    return _MADE[name]


# (bsdf, θ_o in degrees — > 90 from below —, in the default run?)
CHI2_CASES = [
    ("plastic", 0, True), ("plastic", 60, False), ("plastic", 85, False),
    ("roughplastic-beckmann-0.2", 30, True), ("roughplastic-beckmann-0.2", 80, False),
    ("roughplastic-ggx-0.5-nonlinear", 0, False), ("roughplastic-ggx-0.5-nonlinear", 70, True),
    ("roughdielectric-beckmann-0.3", 30, True), ("roughdielectric-beckmann-0.3", 140, False),
    ("roughdielectric-ggx-0.3", 120, True), ("roughdielectric-ggx-0.3", 75, False),
    ("roughdielectric-ggx-0.8", 0, False), ("roughdielectric-ggx-0.8", 170, False),
    ("roughdielectric-beckmann-0.5-dcos", 45, False), ("roughdielectric-beckmann-0.5-dcos", 130, True),
    ("roughdielectric-ggx-aniso", 50, False), ("roughdielectric-ggx-aniso", 110, False),
    ("blend", 40, True), ("mask", 20, True), ("twosided-back", 150, True), ("twosided-back", 30, False),
]
CHI2_M = len(CHI2_CASES)
CHI2_SAMPLES = 400_000


def _chi2(case):
    name, theta, _ = case
    return sampler_chi2(bsdf(name), direction(theta), seed=21, m=CHI2_M, n=CHI2_SAMPLES)


@pytest.fixture(scope="module")
def chi2_results(request):
    return run_selected(CHI2_CASES, _chi2, request)


@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("case", case_params(CHI2_CASES), ids=case_id)
def test_sampler_chi2(case, chi2_results, request):
    r = result_of(case, chi2_results, _chi2, request)
    assert r.passed, r.message


# ---------------------------------------------------------------------------------------------
# the sample's pdf and weight
# ---------------------------------------------------------------------------------------------

def _wo_both_sides(n, rng, two_sided):
    wo = directions(n, rng, z_min=0.01)
    if two_sided:
        wo[2, ::2] *= -1
    return wo


TWO_SIDED = {"roughdielectric", "twosided"}


@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("name", list(BSDFS))
def test_weight_is_eval_cos_over_pdf(name):
    b = bsdf(name)
    rng = np.random.default_rng(31)
    n = 20000
    wo = _wo_both_sides(n, rng, name.split("-")[0] in TWO_SIDED)
    s = b.sample(wo, rng.random((2, n)).astype(np.float32), rng.random(n).astype(np.float32))
    smooth = ~s.is_delta & (s.pdf > 0)
    assert smooth.mean() > 0.2, f"only {smooth.mean():.1%} smooth samples"
    np.testing.assert_allclose(s.pdf[smooth], b.pdf(wo[:, smooth], s.wi[:, smooth]), rtol=2e-5)
    expected = b.eval(wo[:, smooth], s.wi[:, smooth]) * np.abs(s.wi[2, smooth]) / s.pdf[smooth]
    np.testing.assert_allclose(s.weight[:, smooth], expected, rtol=5e-5, atol=1e-7)
    lost = ~s.is_delta & ~(s.pdf > 0)
    assert np.all(s.weight[:, lost] == 0), "a rejected sample must carry no weight"
    assert np.all(np.isfinite(s.weight)) and np.all(s.weight >= 0)
    assert np.all(np.abs(np.linalg.norm(s.wi, axis=0) - 1) < 1e-5)


@pytest.mark.item("ch09.bsdf-sampling")
def test_plastic_delta_lobe_weight():
    b = bsdf("plastic")
    rng = np.random.default_rng(32)
    wo = directions(5000, rng)
    s = b.sample(wo, rng.random((2, 5000)).astype(np.float32), rng.random(5000).astype(np.float32))
    d = s.is_delta
    assert 0.02 < d.mean() < 0.9
    np.testing.assert_allclose(s.wi[:, d], wo[:, d] * np.array([[-1], [-1], [1]]), atol=1e-7)
    F = fresnel_dielectric(wo[2, d], b.eta)[0].astype(np.float64)
    ws = b.specular_sampling_weight
    p_s = F * ws / (F * ws + (1 - F) * (1 - ws))
    np.testing.assert_allclose(s.weight[:, d], np.broadcast_to(F / p_s, (3, d.sum())), rtol=1e-5)
    # the delta lobe has no density: pdf() is the diffuse part, and 0 below the surface
    below = wo * np.array([[1], [1], [-1]], np.float32)
    assert np.all(b.eval(below, wo) == 0) and np.all(b.pdf(wo, below) == 0)


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("name", [n for n in BSDFS if n != "mask"])
def test_reciprocity(name):
    b = bsdf(name)
    rng = np.random.default_rng(33)
    n = 20000
    two = name.split("-")[0] in TWO_SIDED
    wo = _wo_both_sides(n, rng, two)
    wi = b.sample(wo, rng.random((2, n)).astype(np.float32), rng.random(n).astype(np.float32)).wi
    wi[:, ::2] = _wo_both_sides(n, rng, two)[:, ::2]
    keep = np.abs(wi[2]) > 0.01
    wo, wi = wo[:, keep], wi[:, keep]
    if name == "twosided-back":
        # the back BSDF differs from the front: reciprocity holds side by side
        same = wo[2] * wi[2] > 0
        wo, wi = wo[:, same], wi[:, same]
    f, g = b.eval(wo, wi).astype(np.float64), b.eval(wi, wo).astype(np.float64)
    if name.startswith("roughdielectric"):
        # radiance form: f(wo, wi)/η_wo² = f(wi, wo)/η_wi², η of the medium each one is in
        eta_o = np.where(wo[2] > 0, b.ext_ior, b.int_ior)
        eta_i = np.where(wi[2] > 0, b.ext_ior, b.int_ior)
        f, g = f / eta_o**2, g / eta_i**2
    assert np.count_nonzero(f[0] > 0) > 1000
    np.testing.assert_allclose(f, g, rtol=2e-4, atol=1e-6 * f.max())


# ---------------------------------------------------------------------------------------------
# the white furnace
# ---------------------------------------------------------------------------------------------

def sphere_quadrature(fn, z_pieces=96, phi_pieces=64, order=8):
    """∫ fn(w) dω over the sphere by composite Gauss–Legendre in (z = cos θ, φ): fn takes
    directions (3, k) float32 and returns (k,)."""
    x, wq = np.polynomial.legendre.leggauss(order)
    def nodes(lo, hi, pieces):
        edges = np.linspace(lo, hi, pieces + 1)
        h = np.diff(edges) / 2
        pts = (edges[:-1, None] + h[:, None] * (x[None, :] + 1)).ravel()
        return pts, (h[:, None] * wq[None, :]).ravel()
    z, wz = nodes(-1.0, 1.0, z_pieces)
    phi, wp = nodes(0.0, 2 * np.pi, phi_pieces)
    Z, P = np.meshgrid(z, phi, indexing="ij")
    r = np.sqrt(np.maximum(0, 1 - Z * Z))
    w = np.stack([r * np.cos(P), r * np.sin(P), Z]).reshape(3, -1).astype(np.float32)
    values = np.concatenate([fn(w[:, i:i + 200_000]) for i in range(0, w.shape[1], 200_000)])
    return float((values.reshape(Z.shape) * wz[:, None] * wp[None, :]).sum())


def plastic_albedo(b, theta):
    """F_o + ρ/(1 − F_dr)·(1/η²)(1 − F_o)·2∫(1 − F(μ))μ dμ: the coating's reflection plus the
    diffuse lobe integrated in closed form over φ, by 1-D quadrature over μ (channel 0)."""
    cos_o = np.cos(np.radians(theta))
    F_o = float(fresnel_dielectric(np.array([cos_o]), b.eta)[0][0])
    one_minus = integrate.quad(lambda mu: 2 * mu * (1 - float(fresnel_dielectric(np.array([mu]), b.eta)[0][0])),
                               0, 1, epsabs=1e-12, limit=200)[0]
    rho = float(b.diffuse_reflectance.eval(None)[0, 0])
    return F_o + rho / (1 - b.fdr_int) / b.eta**2 * (1 - F_o) * one_minus


FURNACE_CASES = [("plastic", 0), ("plastic", 70), ("roughplastic-beckmann-0.2", 45),
                 ("roughplastic-ggx-0.5-nonlinear", 10), ("roughdielectric-ggx-0.3", 30),
                 ("roughdielectric-ggx-0.3", 150), ("roughdielectric-ggx-0.8", 60),
                 ("blend", 50), ("twosided-back", 160), ("mask", 35)]
FURNACE_M = 2 * len(FURNACE_CASES)
FURNACE_VALUES = {}


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("case", FURNACE_CASES, ids=case_id)
def test_white_furnace(case):
    name, theta = case
    b = bsdf(name)
    n = 400_000
    rng = np.random.default_rng(41)
    wo = direction(theta, n)
    s = b.sample(wo, rng.random((2, n)).astype(np.float32), rng.random(n).astype(np.float32))
    energy = s.weight[0].astype(np.float64)
    dielectric = name.startswith("roughdielectric")
    if dielectric:
        # radiance is scaled by 1/η² on refraction; the energy that crosses is weight·η²
        energy = energy * s.eta.astype(np.float64) ** 2
    mean, var = energy.mean(), energy.var(ddof=1) / n
    if name == "plastic":
        expected = plastic_albedo(b, theta)
    else:
        wo1 = direction(theta)

        def integrand(w):
            k = w.shape[1]
            wo_k = np.repeat(wo1, k, axis=1)
            f = b.eval(wo_k, w)[0].astype(np.float64) * np.abs(w[2])
            if dielectric:
                crossing = w[2] * wo1[2] < 0
                eta = b.eta if wo1[2, 0] > 0 else 1 / b.eta
                f = f * np.where(crossing, eta**2, 1.0)
            return f
        expected = sphere_quadrature(integrand)
        if name == "mask":
            # the null pass carries the rest straight through: (1 − opacity) of the light
            expected += 1 - float(b.opacity.eval_1(None)[0])
    FURNACE_VALUES[case] = (mean, np.sqrt(var), expected)
    r = z_test_estimate((mean, var), expected, alpha=0.01, m=FURNACE_M)
    assert r.passed, f"{name} θ = {theta}: sampled albedo vs quadrature: {r.message}"
    # ≤ 1, one-sided
    p = float(sps.norm.sf((mean - 1.0) / np.sqrt(var))) if var > 0 else float(mean <= 1)
    assert p >= sidak(0.01, FURNACE_M), f"{name}: albedo {mean:.5f} exceeds 1 (p = {p:.3g})"
    assert expected <= 1 + 1e-6
