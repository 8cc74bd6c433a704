"""`principledthin` (Mitsuba's thin-sheet Disney BSDF) checked as chapter 9's BSDFs are.

- eval and pdf against Mitsuba 3's own (scalar_rgb) on random pairs, both sides, over a grid of
  parameter sets (one with all four sampling rates ≠ 1) and with every parameter (η included)
  a checkerboard: rtol 1e-4 + 1e-6·max.
- χ² of the sampler against its own pdf (4e5 samples, 32 × 64 cells, lobe number drawn with
  the direction), from above and below; α = 0.01, Šidák over the family.
- the sample's pdf and weight eval·|cos|/pdf; η = 1 (a sheet does not bend light).
- reciprocity f(wo, wi) = f(wi, wo), across the sheet too (the same medium on both sides),
  except on the few crossing pairs where Mitsuba's facet test passes in one direction only.
- white furnace against quadrature, ≤ 1 where the model conserves energy; diff_trans = 2 is a
  Lambertian transmitter, whose albedo is base_color exactly.
"""

import numpy as np
import pytest
from scipy import stats as sps

from renderer.bsdfs.base import HitAttributes
from renderer.bsdfs.principled_lobes import compatible
from renderer.verify import sidak, z_test_estimate

from .chi2_family import case_id, case_params, result_of, run_selected, sampler_chi2
from .mitsuba_kit import assert_close, directions, eval_pdf, mitsuba_scalar
from .test_bsdfs_sampling import direction, sphere_quadrature

pytestmark = pytest.mark.chapter(9)

RED = {"type": "rgb", "value": [0.8, 0.3, 0.2]}
CASES = {
    "defaults": {},
    "sheen-flat": {"base_color": RED, "roughness": 0.3, "sheen": 0.6, "sheen_tint": 0.4,
                   "flatness": 0.5},
    "leaf": {"base_color": RED, "spec_trans": 0.7, "roughness": 0.3, "eta": 1.33},
    "tinted-aniso": {"base_color": RED, "spec_trans": 0.4, "diff_trans": 0.8, "spec_tint": 0.5,
                     "anisotropic": 0.6},
    "mitsuba-docs": {"base_color": {"type": "rgb", "value": [0.7, 0.1, 0.1]}, "roughness": 0.15,
                     "spec_tint": 0.1, "anisotropic": 0.5, "spec_trans": 0.8, "diff_trans": 0.3,
                     "eta": 1.33},
    "lambert-transmitter": {"diff_trans": 2.0},
    # sampling rates ≠ 1 change the lobe probabilities (the pdf), never the value
    "rates": {"base_color": RED, "roughness": 0.3, "spec_trans": 0.5, "diff_trans": 0.6, "eta": 1.4,
              "specular_reflectance_sampling_rate": 0.5, "specular_transmittance_sampling_rate": 2.0,
              "diffuse_reflectance_sampling_rate": 0.25, "diffuse_transmittance_sampling_rate": 3.0},
}


def build(d):
    d = CASES[d] if isinstance(d, str) else d
    from ch09_variance_reduction.test_bsdf_pdf_matches_sampler import bsdf_from_dict
    return bsdf_from_dict({"type": "principledthin", **d})


def probe_pairs(bsdf, seed, n=300, hit=None):
    rng = np.random.default_rng(seed)
    wo = directions(n, rng)
    wo[2, ::2] *= -1
    s = bsdf.sample(wo, rng.random((2, n)).astype(np.float32), rng.random(n).astype(np.float32), hit)
    spread = directions(n, rng)
    spread[2, rng.random(n) < 0.5] *= -1
    wi = np.where(np.arange(n) % 2 == 0, s.wi, spread).astype(np.float32)
    keep = np.abs(wi[2]) > 0.02
    return wo[:, keep], wi[:, keep], keep


@pytest.mark.mitsuba
@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("name", list(CASES))
def test_principledthin_matches_mitsuba(name):
    mi = mitsuba_scalar()
    ours, theirs = build(name), mi.load_dict({"type": "principledthin", **CASES[name]})
    wo, wi, _ = probe_pairs(ours, seed=list(CASES).index(name))
    f, p = eval_pdf(mi, theirs, wo, wi)
    assert np.count_nonzero(f[0] > 0) > 100
    assert_close(ours.eval(wo, wi) * np.abs(wi[2]), f, 1e-4, f"principledthin {name} f·|cos|")
    assert_close(ours.pdf(wo, wi), p, 1e-4, f"principledthin {name} pdf")


@pytest.mark.mitsuba
@pytest.mark.item("ch09.microfacet")
def test_textured_principledthin_matches_mitsuba():
    mi = mitsuba_scalar()

    def board(a, b):
        return {"type": "checkerboard", "color0": a, "color1": b}
    d = {"base_color": board(RED, {"type": "rgb", "value": [0.2, 0.6, 0.9]}),
         "roughness": board(0.2, 0.7), "spec_trans": board(0.7, 0.1), "eta": 1.4,
         "anisotropic": board(0.6, 0.0), "spec_tint": board(0.5, 0.1), "sheen": board(0.9, 0.2),
         "sheen_tint": board(0.3, 0.8), "flatness": board(0.6, 0.0), "diff_trans": board(0.4, 0.9)}
    ours, theirs = build(d), mi.load_dict({"type": "principledthin", **d})
    rng = np.random.default_rng(4)
    n = 400
    uv = rng.uniform(0, 1, (2, n)).astype(np.float32)
    wo, wi, keep = probe_pairs(ours, seed=5, n=n, hit=HitAttributes(uv))
    uv = uv[:, keep]
    f, p = eval_pdf(mi, theirs, wo, wi, uv)
    hit = HitAttributes(uv)
    assert_close(ours.eval(wo, wi, hit) * np.abs(wi[2]), f, 1e-4, "textured principledthin f·|cos|")
    assert_close(ours.pdf(wo, wi, hit), p, 1e-4, "textured principledthin pdf")


# (case, θ_o — > 90 from below —, in the default run?)
CHI2_CASES = [("defaults", 40, False), ("sheen-flat", 130, False), ("leaf", 30, True),
              ("leaf", 160, False), ("tinted-aniso", 60, True), ("mitsuba-docs", 110, True),
              ("mitsuba-docs", 20, False), ("lambert-transmitter", 70, False), ("rates", 60, True),
              ("rates", 120, False)]
CHI2_M = len(CHI2_CASES)
_BUILT = {}


def _bsdf(name):
    if name not in _BUILT:
        _BUILT[name] = build(name)
    return _BUILT[name]


def _chi2(case):
    name, theta, _ = case
    return sampler_chi2(_bsdf(name), direction(theta), seed=[81, CHI2_CASES.index(case)], m=CHI2_M,
                        quad=(8, 6))


@pytest.fixture(scope="module")
def chi2_results(request):
    return run_selected(CHI2_CASES, _chi2, request)


@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("case", case_params(CHI2_CASES), ids=case_id)
def test_principledthin_sampler_chi2(case, chi2_results, request):
    r = result_of(case, chi2_results, _chi2, request)
    print(f"principledthin {case[0]} θ_o = {case[1]}°: {r.message}")
    assert r.passed, r.message


@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("name", ["mitsuba-docs", "leaf"])
def test_principledthin_weight_pdf_and_eta(name):
    b = _bsdf(name)
    rng = np.random.default_rng(91)
    n = 20000
    wo = directions(n, rng, z_min=0.01)
    wo[2, ::2] *= -1
    s = b.sample(wo, rng.random((2, n)).astype(np.float32), rng.random(n).astype(np.float32))
    drawn = s.pdf > 0
    assert drawn.mean() > 0.5
    np.testing.assert_allclose(s.pdf[drawn], b.pdf(wo[:, drawn], s.wi[:, drawn]), rtol=2e-5)
    expected = b.eval(wo[:, drawn], s.wi[:, drawn]) * np.abs(s.wi[2, drawn]) / s.pdf[drawn]
    np.testing.assert_allclose(s.weight[:, drawn], expected, rtol=5e-5, atol=1e-7)
    assert np.all(s.weight[:, ~drawn] == 0) and np.all(s.eta == 1)
    assert (drawn & (s.wi[2] * wo[2] < 0)).mean() > 0.1, "the sheet lets light through"


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("name", ["mitsuba-docs", "sheen-flat"])
def test_principledthin_reciprocity(name):
    b = _bsdf(name)
    rng = np.random.default_rng(92)
    n = 20000
    wo = directions(n, rng, z_min=0.01)
    wo[2, ::2] *= -1
    wi = directions(n, rng, z_min=0.01)
    wi[2, rng.random(n) < 0.5] *= -1
    wi[:, ::3] = b.sample(wo, rng.random((2, n)).astype(np.float32),
                          rng.random(n).astype(np.float32)).wi[:, ::3]
    keep = np.abs(wi[2]) > 0.01
    wo, wi = wo[:, keep], wi[:, keep]
    f, g = b.eval(wo, wi).astype(np.float64), b.eval(wi, wo).astype(np.float64)
    assert np.count_nonzero(f[0] > 0) > 1000
    # Mitsuba's facet test for the transmission (wi'·h < 0, h from wi' mirrored up) is not
    # symmetric in the two directions: crossing pairs away from the straight-through peak may
    # pass one way only (about 12 % of these random pairs); reciprocity holds on the others
    def passes(a, b_):
        a_t, b_t, h = b._turned(a.astype(np.float64), b_.astype(np.float64))
        return compatible(h, a_t, b_t, np.ones(1), False) & (b_t[2] < 0)
    one_way = passes(wo, wi) != passes(wi, wo)
    assert np.count_nonzero(~one_way & (f[0] > 0)) > 1000
    np.testing.assert_allclose(f[:, ~one_way], g[:, ~one_way], rtol=2e-4, atol=1e-6 * f.max())


# (the quadrature resolves lobes of α ≳ 0.05: "mitsuba-docs"' transmission has α = 0.006)
FURNACE = {"white-glass-sheet": {"base_color": 1.0, "spec_trans": 1.0, "roughness": 0.3},
           "grey-defaults": {}, "tinted-aniso": CASES["tinted-aniso"],
           "white-lambert-transmitter": {"base_color": 1.0, "diff_trans": 2.0}}
# (case, θ_o, is the albedo ≤ 1 there?)
FURNACE_CASES = [("white-glass-sheet", 30, True), ("white-glass-sheet", 150, True),
                 ("grey-defaults", 60, True), ("tinted-aniso", 120, True),
                 ("white-lambert-transmitter", 50, True)]
FURNACE_M = 2 * len(FURNACE_CASES)


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("case", FURNACE_CASES, ids=lambda c: f"{c[0]}-t{c[1]}")
def test_principledthin_white_furnace(case):
    name, theta, conserving = case
    b = build(FURNACE[name])
    n = 400_000
    rng = np.random.default_rng([93, FURNACE_CASES.index(case)])
    wo = direction(theta, n)
    s = b.sample(wo, rng.random((2, n)).astype(np.float32), rng.random(n).astype(np.float32))
    energy = s.weight[0].astype(np.float64)
    mean, var = energy.mean(), energy.var(ddof=1) / n
    wo1 = direction(theta)
    if name == "white-lambert-transmitter":
        expected = 1.0
    else:
        expected = sphere_quadrature(lambda w: b.eval(np.repeat(wo1, w.shape[1], axis=1), w)[0]
                                     .astype(np.float64) * np.abs(w[2]))
    print(f"principledthin {name} θ_o = {theta}°: {mean:.5f} ± {np.sqrt(var):.5f} vs {expected:.5f}")
    if var == 0:
        assert mean == pytest.approx(expected, rel=1e-6)
    else:
        r = z_test_estimate((mean, var), expected, alpha=0.01, m=FURNACE_M)
        assert r.passed, f"{name} θ = {theta}: {r.message}"
    if conserving and var > 0:
        p = float(sps.norm.sf((mean - 1.0) / np.sqrt(var)))
        assert p >= sidak(0.01, FURNACE_M), f"{name}: albedo {mean:.5f} exceeds 1 (p = {p:.3g})"
        assert expected <= 1 + 1e-6


def test_principledthin_refuses_all_zero_sampling_rates():
    from renderer.bsdfs.principledthin import RATES, PrincipledThin

    with pytest.raises(ValueError, match="cannot all be 0"):
        PrincipledThin(rates={name: 0.0 for name in RATES})
    PrincipledThin(rates={**{name: 0.0 for name in RATES}, "diffuse_transmittance_sampling_rate": 1.0})
