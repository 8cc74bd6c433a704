"""`principled` (Mitsuba's Disney BSDF) checked as chapter 9's BSDFs are.

- eval and pdf against Mitsuba 3's own `eval`/`pdf` (scalar_rgb) on random direction pairs
  (half from our sampler, half spread; both sides where there is a glass part) over a grid of
  parameter sets (sampling rates ≠ 1 and a rate of 0 among them: they shape the pdf), textured
  parameters included: float32 agreement (rtol 1e-4 plus 1e-6 of the
  largest value, and near total internal reflection the 1 − F tolerance of roughdielectric's
  test). Seen from inside without a glass part f = 0 on both sides; there Mitsuba's pdf is the
  reflection lobe's density, ours 0 (the sampler draws nothing): checked as such.
- χ² of the sampler against its own pdf over the sphere (4e5 samples, 32 × 64 cells, the lobe
  number drawn with the direction), several parameter sets and incident directions, from
  below for the glass; α = 0.01 for the family, Šidák over its cases.
- the sample's pdf is pdf(wo, wi) and its weight eval·|cos|/pdf; η of the crossing reported.
- reciprocity: f(wo, wi) = f(wi, wo) for reflection, f(wo, wi)/η_wo² = f(wi, wo)/η_wi² across.
- white furnace: the albedo from the sample weights (transmitted energy weight·η²) against a
  Gauss–Legendre quadrature of eval·|cos| over the sphere; ≤ 1 where the model conserves
  energy (metal, glass, the default grey). Burley's dielectric base adds its diffuse lobe on
  top of the specular one without taking away what the coating reflects, so a white
  (base_color 1) dielectric principled reflects more than it receives — in Mitsuba as here:
  Mitsuba's own sample weights average to our quadrature (`test_white_principled_..._mitsuba`).
"""

import numpy as np
import pytest
from scipy import stats as sps

from renderer.bsdfs.base import HitAttributes
from renderer.bsdfs.fresnel import fresnel_dielectric
from renderer.bsdfs.principled import RATES, Principled
from renderer.verify import sidak, z_test_estimate

from .chi2_family import case_id, case_params, result_of, run_selected, sampler_chi2
from .mitsuba_kit import assert_close, directions, mitsuba_scalar
from .test_bsdfs_sampling import direction, sphere_quadrature

pytestmark = pytest.mark.chapter(9)

RED = {"type": "rgb", "value": [0.8, 0.3, 0.2]}

#: name → Mitsuba dict of the parameter grid (our BSDF is built from the same dict)
CASES = {
    "defaults": {},
    "rough-red": {"base_color": RED, "roughness": 0.3},
    "metal-tint": {"base_color": RED, "metallic": 0.6, "spec_tint": 0.4, "roughness": 0.2},
    "sheen-flat": {"base_color": RED, "sheen": 0.8, "sheen_tint": 0.5, "flatness": 0.4,
                   "roughness": 0.9},
    "clearcoat": {"clearcoat": 0.7, "clearcoat_gloss": 0.4, "roughness": 0.6},
    "aniso-metal": {"anisotropic": 0.7, "roughness": 0.4, "metallic": 0.3},
    "glass": {"spec_trans": 1.0, "roughness": 0.2, "eta": 1.4,
              "base_color": {"type": "rgb", "value": [0.9, 0.7, 0.5]}},
    "half-glass": {"spec_trans": 0.6, "roughness": 0.3, "specular": 0.7, "clearcoat": 0.4,
                   "base_color": {"type": "rgb", "value": [0.8, 0.5, 0.2]}},
    "everything": {"base_color": RED, "metallic": 0.3, "specular": 0.6, "roughness": 0.35,
                   "spec_tint": 0.4, "anisotropic": 0.5, "sheen": 0.3, "sheen_tint": 0.2,
                   "clearcoat": 0.6, "clearcoat_gloss": 0.3, "spec_trans": 0.4,
                   "flatness": 0.3},
    # η < 1: Schlick's approximations take the refracted angle on the front side
    "eta-below-one": {"spec_trans": 0.8, "eta": 0.75, "roughness": 0.25, "metallic": 0.2,
                      "spec_tint": 0.5, "clearcoat": 0.5},
    # sampling rates ≠ 1 change the lobe probabilities (the pdf), never the value
    "rates": {"base_color": RED, "metallic": 0.2, "roughness": 0.4, "clearcoat": 0.6,
              "spec_trans": 0.5, "eta": 1.45, "diffuse_reflectance_sampling_rate": 0.3,
              "main_specular_sampling_rate": 2.5, "clearcoat_sampling_rate": 0.6},
    # a rate of 0 leaves its lobe out of the sampler (the others still cover its support)
    "rates-no-clearcoat": {"clearcoat": 0.7, "clearcoat_gloss": 0.4, "roughness": 0.6,
                           "clearcoat_sampling_rate": 0.0, "diffuse_reflectance_sampling_rate": 2.0},
}
GLASSY = {"glass", "half-glass", "everything", "eta-below-one", "rates"}


def build(name_or_dict):
    d = CASES[name_or_dict] if isinstance(name_or_dict, str) else name_or_dict
    from ch09_variance_reduction.test_bsdf_pdf_matches_sampler import bsdf_from_dict
    return bsdf_from_dict({"type": "principled", **d})


def probe_pairs(bsdf, seed, n=300, both_sides=False, hit=None):
    rng = np.random.default_rng(seed)
    wo = directions(n, rng)
    if both_sides:
        wo[2, ::2] *= -1
    s = bsdf.sample(wo, rng.random((2, n)).astype(np.float32), rng.random(n).astype(np.float32), hit)
    spread = directions(n, rng)
    if both_sides:
        spread[2, rng.random(n) < 0.5] *= -1
    wi = np.where(np.arange(n) % 2 == 0, s.wi, spread).astype(np.float32)
    keep = np.abs(wi[2]) > 0.02
    return wo[:, keep], wi[:, keep], keep


def near_tir_rtol(bsdf, wo, wi):
    """rtol 1e-4, widened by Mitsuba's float32 1 − F where transmission meets total internal
    reflection (as for roughdielectric): 3e-7 / (1 − F) at the pair's half vector."""
    w64, v64 = wo.astype(np.float64), wi.astype(np.float64)
    *_, F = bsdf._geometry(w64, v64)
    return 1e-4 + 3e-7 / np.maximum(1.0 - F, 1e-7)


def _mitsuba_eval_pdf(mi, theirs, wo, wi, uv=None):
    from .mitsuba_kit import eval_pdf
    return eval_pdf(mi, theirs, wo, wi, uv)


@pytest.mark.mitsuba
@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("name", list(CASES))
def test_principled_matches_mitsuba(name):
    mi = mitsuba_scalar()
    d = {"type": "principled", **CASES[name]}
    ours, theirs = build(name), mi.load_dict(d)
    both = name in GLASSY
    wo, wi, _ = probe_pairs(ours, seed=list(CASES).index(name), both_sides=both)
    f, p = _mitsuba_eval_pdf(mi, theirs, wo, wi)
    assert np.count_nonzero(f[0] > 0) > 100, "too few pairs where f > 0 to compare"
    rtol = near_tir_rtol(ours, wo, wi)
    assert_close(ours.eval(wo, wi) * np.abs(wi[2]), f, rtol, f"principled {name} f·|cos|")
    assert_close(ours.pdf(wo, wi), p, rtol, f"principled {name} pdf")


@pytest.mark.mitsuba
@pytest.mark.item("ch09.microfacet")
def test_opaque_principled_seen_from_inside():
    """No glass part, viewer below: f = 0 in both; our pdf 0, Mitsuba's the reflection lobe's."""
    mi = mitsuba_scalar()
    d = {"type": "principled", **CASES["everything"], "spec_trans": 0.0}
    ours, theirs = build(d), mi.load_dict(d)
    rng = np.random.default_rng(3)
    wo = directions(200, rng, lower=True)
    wi = directions(200, rng)
    wi[2, ::2] *= -1
    f, p = _mitsuba_eval_pdf(mi, theirs, wo, wi)
    assert np.all(f == 0) and np.all(ours.eval(wo, wi) == 0)
    assert np.count_nonzero(p > 0) > 20 and np.all(ours.pdf(wo, wi) == 0)


@pytest.mark.mitsuba
@pytest.mark.item("ch09.microfacet")
def test_textured_principled_matches_mitsuba():
    """Every scalar parameter and base_color as a checkerboard: the lookups per hit."""
    mi = mitsuba_scalar()

    def board(a, b):
        return {"type": "checkerboard", "color0": a, "color1": b}
    d = {"type": "principled", "base_color": board(RED, {"type": "rgb", "value": [0.2, 0.6, 0.9]}),
         "roughness": board(0.2, 0.7), "metallic": board(0.0, 0.8), "spec_trans": board(0.7, 0.1),
         "anisotropic": board(0.6, 0.0), "spec_tint": board(0.5, 0.1), "sheen": board(0.9, 0.2),
         "sheen_tint": board(0.3, 0.8), "flatness": board(0.6, 0.0), "clearcoat": board(0.2, 0.9),
         "clearcoat_gloss": board(0.9, 0.1), "eta": 1.33}
    ours, theirs = build({k: v for k, v in d.items() if k != "type"}), mi.load_dict(d)
    rng = np.random.default_rng(4)
    n = 400
    uv = rng.uniform(0, 1, (2, n)).astype(np.float32)
    wo, wi, keep = probe_pairs(ours, seed=5, n=n, both_sides=True, hit=HitAttributes(uv))
    uv = uv[:, keep]
    f, p = _mitsuba_eval_pdf(mi, theirs, wo, wi, uv)
    hit = HitAttributes(uv)
    rtol = 1e-4 + 3e-7 / np.maximum(1.0 - ours._geometry(wo.astype(np.float64), wi.astype(np.float64))[-1], 1e-7)
    assert_close(ours.eval(wo, wi, hit) * np.abs(wi[2]), f, rtol, "textured principled f·|cos|")
    assert_close(ours.pdf(wo, wi, hit), p, rtol, "textured principled pdf")


# ---------------------------------------------------------------------------------------------
# the sampler against its own pdf
# ---------------------------------------------------------------------------------------------

# (case, θ_o in degrees — > 90 from below —, in the default run?)
CHI2_CASES = [("defaults", 30, True), ("metal-tint", 70, False), ("sheen-flat", 10, False),
              ("clearcoat", 50, True), ("aniso-metal", 60, False), ("glass", 40, True),
              ("glass", 150, True), ("half-glass", 75, False), ("half-glass", 120, False),
              ("everything", 45, True), ("everything", 160, False), ("eta-below-one", 30, False),
              ("eta-below-one", 125, False), ("rates", 40, True), ("rates", 140, False),
              ("rates-no-clearcoat", 35, False)]
CHI2_M = len(CHI2_CASES)
_BUILT = {}


def _bsdf(name):
    if name not in _BUILT:
        _BUILT[name] = build(name)
    return _BUILT[name]


def _chi2(case):
    name, theta, _ = case
    return sampler_chi2(_bsdf(name), direction(theta), seed=[51, CHI2_CASES.index(case)], m=CHI2_M,
                        quad=(8, 6))


@pytest.fixture(scope="module")
def chi2_results(request):
    return run_selected(CHI2_CASES, _chi2, request)


@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("case", case_params(CHI2_CASES), ids=case_id)
def test_principled_sampler_chi2(case, chi2_results, request):
    r = result_of(case, chi2_results, _chi2, request)
    print(f"principled {case[0]} θ_o = {case[1]}°: {r.message}")
    assert r.passed, r.message


@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("name", ["everything", "glass", "clearcoat"])
def test_principled_weight_pdf_and_eta(name):
    b = _bsdf(name)
    rng = np.random.default_rng(61)
    n = 20000
    wo = directions(n, rng, z_min=0.01)
    wo[2, ::2] *= -1
    s = b.sample(wo, rng.random((2, n)).astype(np.float32), rng.random(n).astype(np.float32))
    drawn = s.pdf > 0
    assert drawn.mean() > 0.3
    np.testing.assert_allclose(s.pdf[drawn], b.pdf(wo[:, drawn], s.wi[:, drawn]), rtol=2e-5)
    expected = b.eval(wo[:, drawn], s.wi[:, drawn]) * np.abs(s.wi[2, drawn]) / s.pdf[drawn]
    np.testing.assert_allclose(s.weight[:, drawn], expected, rtol=5e-5, atol=1e-7)
    assert np.all(s.weight[:, ~drawn] == 0)
    crossing = drawn & (s.wi[2] * wo[2] < 0)
    eta = np.where(wo[2] > 0, b.eta, 1 / b.eta)
    np.testing.assert_allclose(s.eta[crossing], eta[crossing], rtol=1e-6)
    assert np.all(s.eta[drawn & ~crossing] == 1)
    if name == "glass":
        assert crossing.mean() > 0.3


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("name", ["everything", "sheen-flat", "glass"])
def test_principled_reciprocity(name):
    b = _bsdf(name)
    rng = np.random.default_rng(62)
    n = 20000
    wo = directions(n, rng, z_min=0.01)
    wi = directions(n, rng, z_min=0.01)
    if name in GLASSY:
        wo[2, ::2] *= -1
        wi[2, rng.random(n) < 0.5] *= -1
    wi[:, ::3] = b.sample(wo, rng.random((2, n)).astype(np.float32),
                          rng.random(n).astype(np.float32)).wi[:, ::3]
    keep = np.abs(wi[2]) > 0.01
    wo, wi = wo[:, keep], wi[:, keep]
    f, g = b.eval(wo, wi).astype(np.float64), b.eval(wi, wo).astype(np.float64)
    # radiance form across the surface: f(wo, wi)/η_wo² = f(wi, wo)/η_wi² (outside index 1)
    eta_o = np.where(wo[2] > 0, 1.0, b.eta)
    eta_i = np.where(wi[2] > 0, 1.0, b.eta)
    f, g = f / eta_o ** 2, g / eta_i ** 2
    assert np.count_nonzero(f[0] > 0) > 1000
    np.testing.assert_allclose(f, g, rtol=2e-4, atol=1e-6 * f.max())


# ---------------------------------------------------------------------------------------------
# the white furnace
# ---------------------------------------------------------------------------------------------

FURNACE = {"white-dielectric": {"base_color": 1.0, "roughness": 0.5},
           "metal": {"base_color": 1.0, "metallic": 1.0, "roughness": 0.3},
           "white-glass": {"base_color": 1.0, "spec_trans": 1.0, "roughness": 0.3, "eta": 1.5},
           "grey-defaults": {}, "everything": CASES["everything"]}
# (case, θ_o, does the model keep the albedo ≤ 1 there?)
FURNACE_CASES = [("white-dielectric", 45, False), ("metal", 0, True), ("metal", 75, True),
                 ("white-glass", 30, True), ("white-glass", 140, True), ("grey-defaults", 60, True),
                 ("everything", 20, True), ("everything", 150, True)]
FURNACE_M = 2 * len(FURNACE_CASES)
FURNACE_VALUES = {}


def _energy_integrand(b, wo1):
    eta = b.eta if wo1[2, 0] > 0 else 1 / b.eta

    def integrand(w):
        k = w.shape[1]
        f = b.eval(np.repeat(wo1, k, axis=1), w)[0].astype(np.float64) * np.abs(w[2])
        return f * np.where(w[2] * wo1[2] < 0, eta ** 2, 1.0)
    return integrand


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("case", FURNACE_CASES, ids=lambda c: f"{c[0]}-t{c[1]}")
def test_principled_white_furnace(case):
    name, theta, conserving = case
    b = build(FURNACE[name])
    n = 400_000
    rng = np.random.default_rng([71, FURNACE_CASES.index(case)])
    wo = direction(theta, n)
    s = b.sample(wo, rng.random((2, n)).astype(np.float32), rng.random(n).astype(np.float32))
    # energy that crosses is weight·η² (refraction scales radiance by 1/η²)
    energy = s.weight[0].astype(np.float64) * s.eta.astype(np.float64) ** 2
    mean, var = energy.mean(), energy.var(ddof=1) / n
    expected = sphere_quadrature(_energy_integrand(b, direction(theta)))
    FURNACE_VALUES[case] = (mean, np.sqrt(var), expected)
    print(f"principled {name} θ_o = {theta}°: {mean:.5f} ± {np.sqrt(var):.5f} vs quadrature {expected:.5f}")
    r = z_test_estimate((mean, var), expected, alpha=0.01, m=FURNACE_M)
    assert r.passed, f"{name} θ = {theta}: sampled albedo vs quadrature: {r.message}"
    if conserving:
        p = float(sps.norm.sf((mean - 1.0) / np.sqrt(var)))
        assert p >= sidak(0.01, FURNACE_M), f"{name}: albedo {mean:.5f} exceeds 1 (p = {p:.3g})"
        assert expected <= 1 + 1e-6


@pytest.mark.mitsuba
@pytest.mark.item("ch09.microfacet")
def test_white_principled_exceeds_one_in_mitsuba_too():
    """The white dielectric's albedo > 1 is the model's: Mitsuba's own sample weights (θ_o =
    45°, 20000 samples) average to our quadrature, and it is above 1."""
    mi = mitsuba_scalar()
    theirs = mi.load_dict({"type": "principled", **FURNACE["white-dielectric"]})
    ours = build(FURNACE["white-dielectric"])
    wo = direction(45)
    expected = sphere_quadrature(_energy_integrand(ours, wo))
    rng = np.random.default_rng(72)
    n = 20000
    u = rng.random((3, n))
    si = mi.SurfaceInteraction3f()
    si.sh_frame = mi.Frame3f(mi.Vector3f(1, 0, 0), mi.Vector3f(0, 1, 0), mi.Vector3f(0, 0, 1))
    si.wi = mi.Vector3f(*(float(x) for x in wo[:, 0]))
    ctx = mi.BSDFContext()
    w = np.array([float(theirs.sample(ctx, si, float(u[0, j]), mi.Point2f(float(u[1, j]), float(u[2, j])))[1][0])
                  for j in range(n)])
    r = z_test_estimate((w.mean(), w.var(ddof=1) / n), expected, alpha=0.01)
    print(f"Mitsuba's white principled θ_o = 45°: {w.mean():.4f} ± {w.std() / np.sqrt(n):.4f} vs our quadrature {expected:.4f}")
    assert r.passed, r.message
    assert expected > 1.02


def test_principled_refuses_eta_with_specular():
    with pytest.raises(ValueError, match="eta or specular"):
        Principled(eta=1.5, specular=0.5)
    with pytest.raises(ValueError, match="no parameter"):
        Principled(alpha=0.1)


def test_sampling_rates_all_zero_or_negative_are_refused():
    """With every rate 0 no lobe can be drawn (Mitsuba's pdf is NaN, its sampler draws nothing);
    one rate 0 is fine ("rates-no-clearcoat" above), a negative one is not."""
    from renderer.scene.errors import SceneError
    from renderer.scene.load_xml import load_string

    zero = {name: 0.0 for name in RATES}
    with pytest.raises(ValueError, match="cannot all be 0"):
        Principled(rates=zero)
    with pytest.raises(ValueError, match="≥ 0"):
        Principled(rates={"clearcoat_sampling_rate": -1.0})
    rates = "".join(f'<float name="{name}" value="0"/>' for name in zero)
    with pytest.raises(SceneError, match="cannot all be 0") as info:
        load_string(f'<scene version="3.0.0"><bsdf type="principled" id="m">{rates}</bsdf>'
                             '<shape type="sphere"><ref id="m"/></shape></scene>', source="rates.xml")
    assert "rates.xml" in str(info.value) and "principled" in str(info.value)
    Principled(rates={**zero, "clearcoat_sampling_rate": 0.5})


def test_specular_sets_eta_and_spec_trans_avoids_one():
    assert Principled().eta == pytest.approx(1.5, abs=1e-6)
    assert Principled(specular=0.25).eta == pytest.approx(2 / (1 - np.sqrt(0.02)) - 1, rel=1e-6)
    # η = 1 would make the glass part vanish: Mitsuba moves it to 1.001
    assert Principled(eta=1.0, spec_trans=0.5).eta == pytest.approx(1.001, rel=1e-6)
    assert Principled(eta=1.0).eta == 1.0
    F = fresnel_dielectric(np.array([1.0]), Principled().eta)[0][0]
    assert F == pytest.approx(0.04, abs=1e-6)
