"""The precision the microfacet BSDFs evaluate in (renderer/bsdfs/microfacet.py's docstring):
float32 for lobes with α ≥ FLOAT32_ALPHA_MIN, float64 for narrower ones, and the bound that
choice rests on — D's relative error from a float32 half vector is about 4 ε₃₂/α — checked
against the float64 evaluation of the same pairs; the coating's F-only Fresnel
(`fresnel_dielectric_reflectance`) against `fresnel_dielectric`; and the float32 helpers'
edge cases (a zero vector normalises to zero, not NaN)."""

import numpy as np
import pytest

from renderer.bsdfs.fresnel import fresnel_dielectric, fresnel_dielectric_reflectance
from renderer.bsdfs.microfacet import FLOAT32_ALPHA_MIN, MicrofacetDistribution, _normalize
from renderer.bsdfs.roughconductor import RoughConductor
from renderer.bsdfs.roughplastic import RoughPlastic

pytestmark = pytest.mark.chapter(9)

EPS32 = float(np.finfo(np.float32).eps) / 2  # the unit roundoff 2⁻²⁴


def lobe_pairs(bsdf, n, seed):
    """(wo, wi) float32 (3, n): wo in the upper hemisphere (cos θ ≥ 0.05), wi from the
    BSDF's own sampler, where f is large and most sensitive to rounding."""
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(3, n))
    v[2] = np.abs(v[2]) + 0.05
    wo = (v / np.linalg.norm(v, axis=0)).astype(np.float32)
    wi = bsdf.sample(wo, rng.random((2, n)).astype(np.float32), rng.random(n).astype(np.float32)).wi
    return wo, wi


def test_the_precision_follows_the_narrowest_roughness():
    assert MicrofacetDistribution("ggx", 0.15).dtype == np.float32
    assert MicrofacetDistribution("beckmann", FLOAT32_ALPHA_MIN).dtype == np.float32
    assert MicrofacetDistribution("ggx", 0.01).dtype == np.float64
    # anisotropic: the narrower axis decides
    assert MicrofacetDistribution("ggx", 0.3, 0.02).dtype == np.float64
    # per-ray roughness (a texture): the narrowest ray decides
    d = MicrofacetDistribution("ggx", 0.2)
    assert d.with_alpha(np.array([0.2, 0.5])).dtype == np.float32
    assert d.with_alpha(np.array([0.2, 0.01])).dtype == np.float64


@pytest.mark.parametrize("alpha", [0.05, 0.15, 0.5])
def test_float32_D_is_within_its_bound_of_float64(alpha):
    """D at float32 half vectors of sampled pairs against D in float64 at the same pairs: the
    relative error stays under 8 ε₃₂/α + 32 ε₃₂ (twice the docstring's 4 ε₃₂/α, plus the
    rounding of the ~15 float32 operations)."""
    b = RoughConductor("ggx", alpha=alpha)
    wo, wi = lobe_pairs(b, 20000, seed=4)
    d = b.distribution
    h32 = _normalize(wo + wi)
    h64 = _normalize(wo.astype(np.float64) + wi.astype(np.float64))
    D32, D64 = d._D(h32), d._D(h64)
    assert D32.dtype == np.float32 and D64.dtype == np.float64
    on = D64 > 0
    assert on.mean() > 0.9
    rel = np.abs(D32[on] - D64[on]) / D64[on]
    assert rel.max() <= (8 / alpha + 32) * EPS32, rel.max()


@pytest.mark.parametrize("make", [lambda: RoughConductor("ggx", alpha=0.15, material="Al"),
                                  lambda: RoughConductor("beckmann", alpha=0.3, material="Cu"),
                                  lambda: RoughPlastic("ggx", 0.1, diffuse_reflectance=[0.6, 0.55, 0.5])],
                         ids=["roughconductor-ggx", "roughconductor-beckmann", "roughplastic-ggx"])
def test_float32_eval_and_pdf_agree_with_float64(make, monkeypatch):
    """The BSDF evaluated in float32 (its default at these roughnesses) against the same BSDF
    forced to float64: value and density agree to 1e-4 relative where they are not tiny."""
    b = make()
    assert b.distribution.dtype == np.float32
    wo, wi = lobe_pairs(b, 20000, seed=9)
    f32, p32 = b.eval_pdf(wo, wi)
    monkeypatch.setattr(MicrofacetDistribution, "dtype", property(lambda self: np.float64))
    f64, p64 = b.eval_pdf(wo, wi)
    big = p64 > 1e-3 * p64.max()
    assert big.mean() > 0.5
    np.testing.assert_allclose(p32[big], p64[big], rtol=1e-4)
    np.testing.assert_allclose(f32[:, big], f64[:, big], rtol=1e-4)


@pytest.mark.parametrize("eta", [1.49, 1.33, 1 / 1.49])
def test_coating_fresnel_is_fresnel_dielectric_from_outside(eta):
    cos = np.linspace(0.0, 1.0, 2001)
    F = fresnel_dielectric(cos, eta)[0]
    np.testing.assert_array_equal(fresnel_dielectric_reflectance(cos, eta), F)
    # float32 cosines: evaluated in float32, within a few ε₃₂ of the float64 value at the same
    # (rounded) cosines, away from the critical angle (where cos θ_t = √(cos²θ_t) amplifies
    # the rounding of cos²θ_t without bound)
    c32 = cos.astype(np.float32)
    F32 = fresnel_dielectric_reflectance(c32, eta)
    assert F32.dtype == np.float32
    F = fresnel_dielectric(c32.astype(np.float64), eta)[0]
    away = np.abs(cos - np.sqrt(max(0.0, 1 - eta * eta))) > 0.05 if eta < 1 else np.ones_like(cos, bool)
    np.testing.assert_allclose(F32[away], F[away], rtol=2e-6, atol=1e-7)
    if eta < 1:
        # total internal reflection beyond the critical angle
        assert np.all(fresnel_dielectric_reflectance(np.float32([0.05, 0.3]), eta) == 1)


def test_a_zero_vector_normalises_to_zero_in_both_precisions():
    for dtype in (np.float32, np.float64):
        v = np.zeros((3, 2), dtype)
        v[:, 1] = [3, 0, 4]
        out = _normalize(v)
        assert out.dtype == dtype
        np.testing.assert_array_equal(out[:, 0], 0)
        np.testing.assert_allclose(out[:, 1], [0.6, 0, 0.8], rtol=1e-6)
