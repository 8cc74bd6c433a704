"""The new BSDFs against Mitsuba 3's own `eval` and `pdf`, value for value (needs `mitsuba`).

Directions are random pairs: half drawn from our own sampler (so narrow lobes are probed where
they are large), half spread over the sphere. Both sides compute in float32 (we in float64,
rounded), so the tolerance is float32 rounding: rtol 1e-4, plus a floor of 1e-6 of the largest
value. Two places lose more digits in Mitsuba's float32 and get a tolerance that says why:
1 − F near total internal reflection (roughdielectric from inside), where the relative error of
1 − F is ~1e-7/(1 − F). Beckmann uses Mitsuba's rational G1 fit (`beckmann_g1="mitsuba"`).

Also: roughplastic's tables computed by our own quadrature reproduce Mitsuba's numbers at the
defaults — t(1) = 0.9613, R_int = 0.5747, and the diffuse part of eval at the normal 0.15585.
"""
import numpy as np
import pytest

from renderer.bsdfs import Conductor
from renderer.bsdfs.blend import BlendBSDF
from renderer.bsdfs.diffuse import Diffuse
from renderer.bsdfs.fresnel import fresnel_dielectric
from renderer.bsdfs.mask import Mask
from renderer.bsdfs.plastic import Plastic
from renderer.bsdfs.roughconductor import CONDUCTOR_PRESETS, RoughConductor
from renderer.bsdfs.roughdielectric import RoughDielectric
from renderer.bsdfs.roughplastic import RoughPlastic
from renderer.bsdfs.twosided import TwoSided

from .mitsuba_kit import assert_close, directions, eval_pdf, mitsuba_scalar

pytestmark = [pytest.mark.chapter(9), pytest.mark.mitsuba]

KINDS = ("beckmann", "ggx")


def rgb(v):
    return {"type": "rgb", "value": list(v)}


def probe_pairs(bsdf, seed, n=200, both_sides=False):
    """(wo, wi) (3, k): wo random (also below the surface with `both_sides`), wi half from
    the BSDF's sampler, half random over the sphere (or the upper hemisphere), |z| > 0.02."""
    rng = np.random.default_rng(seed)
    wo = directions(n, rng)
    if both_sides:
        wo[2, ::2] *= -1
    s = bsdf.sample(wo, rng.random((2, n)).astype(np.float32), rng.random(n).astype(np.float32))
    spread = directions(n, rng)
    if both_sides:
        spread[2, rng.random(n) < 0.5] *= -1
    wi = np.where(np.arange(n) % 2 == 0, s.wi, spread).astype(np.float32)
    keep = np.abs(wi[2]) > 0.02
    return wo[:, keep], wi[:, keep]


def check(ours, theirs_dict, seed, both_sides=False, rtol=None):
    mi = mitsuba_scalar()
    theirs = mi.load_dict(theirs_dict)
    wo, wi = probe_pairs(ours, seed, both_sides=both_sides)
    f, p = eval_pdf(mi, theirs, wo, wi)
    assert np.count_nonzero(f[0] > 0) > 40, "too few pairs where f > 0 to compare"
    rtol = 1e-4 if rtol is None else rtol(wo, wi)
    assert_close(ours.eval(wo, wi) * np.abs(wi[2]), f, rtol, f"{theirs_dict['type']} f·|cos|")
    assert_close(ours.pdf(wo, wi), p, rtol, f"{theirs_dict['type']} pdf")


@pytest.mark.item("ch09.microfacet")
def test_roughplastic_tables_reproduce_mitsubas_numbers():
    b = RoughPlastic(beckmann_g1="mitsuba")
    assert b.external_transmittance[-1] == pytest.approx(0.9613, abs=5e-5)
    assert b.internal_reflectance == pytest.approx(0.5747, abs=5e-5)
    # ρ = 0.5 at wi = wo = n: the diffuse part of Mitsuba's eval (cos = 1)
    w = np.array([[0.0], [0.0], [1.0]], np.float32)
    diffuse_only = RoughPlastic(beckmann_g1="mitsuba", specular_reflectance=0.0)
    assert diffuse_only.eval(w, w)[0, 0] == pytest.approx(0.15585, abs=5e-6)


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("case", [{}, {"nonlinear": True, "diffuse_reflectance": (0.9, 0.3, 0.1)},
                                  {"int_ior": 1.8, "specular_reflectance": 0.5},
                                  {"int_ior": "water", "ext_ior": "vacuum"}],
                         ids=["defaults", "nonlinear", "ior-spec", "named-ior"])
def test_plastic_matches_mitsuba(case):
    theirs = {"type": "plastic", **{k: rgb(v) if isinstance(v, tuple) else v for k, v in case.items()}}
    check(Plastic(**case), theirs, seed=len(case))


# every (distribution, α, visible) runs with -m slow; two of them in the default run (each
# roughplastic costs a table quadrature on both sides)
ROUGHPLASTIC_CASES = [
    pytest.param(k, a, v, marks=() if (k, a, v) in (("beckmann", 0.3, True), ("ggx", 0.05, False))
                 else pytest.mark.slow)
    for k in KINDS for a in (0.05, 0.3, 0.8) for v in (True, False)]


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("kind, alpha, visible", ROUGHPLASTIC_CASES)
def test_roughplastic_matches_mitsuba(kind, alpha, visible, request):
    slow = (kind, alpha, visible) not in (("beckmann", 0.3, True), ("ggx", 0.05, False))
    if slow and "slow" not in (request.config.getoption("-m") or ""):
        pytest.skip("a slow case: run with -m slow")
    extra = {"diffuse_reflectance": (0.8, 0.4, 0.1), "nonlinear": alpha > 0.5}
    ours = RoughPlastic(kind, alpha, beckmann_g1="mitsuba", sample_visible=visible, **extra)
    theirs = {"type": "roughplastic", "distribution": kind, "alpha": alpha, "sample_visible": visible,
              "diffuse_reflectance": rgb(extra["diffuse_reflectance"]), "nonlinear": extra["nonlinear"]}
    check(ours, theirs, seed=int(alpha * 100) + visible)


def _near_tir_tolerance(eta):
    """rtol per pair: 1e-4, widened where Mitsuba's float32 1 − F(wo·m) loses digits."""
    def rtol(wo, wi):
        wo64, wi64 = wo.astype(np.float64), wi.astype(np.float64)
        e = np.where(wo64[2] > 0, eta, 1 / eta)
        transmit = wo64[2] * wi64[2] < 0
        m = wo64 + wi64 * np.where(transmit, e, 1.0)
        m /= np.linalg.norm(m, axis=0)
        one_minus_f = 1 - fresnel_dielectric((wo64 * m).sum(0), eta)[0].astype(np.float64)
        return 1e-4 + np.where(transmit, 3e-7 / np.maximum(one_minus_f, 1e-7), 0)
    return rtol


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("alpha", [(0.05, 0.05), (0.3, 0.3), (0.8, 0.8), (0.1, 0.4)])
@pytest.mark.parametrize("visible", [True, False])
def test_roughdielectric_matches_mitsuba_on_both_sides(kind, alpha, visible):
    ours = RoughDielectric(kind, alpha_u=alpha[0], alpha_v=alpha[1], beckmann_g1="mitsuba",
                           sample_visible=visible, specular_transmittance=(0.9, 0.8, 0.7))
    theirs = {"type": "roughdielectric", "distribution": kind, "alpha_u": alpha[0], "alpha_v": alpha[1],
              "sample_visible": visible, "specular_transmittance": rgb((0.9, 0.8, 0.7))}
    check(ours, theirs, seed=int(alpha[0] * 100 + alpha[1] * 10) + visible, both_sides=True,
          rtol=_near_tir_tolerance(ours.eta))


@pytest.mark.item("ch09.microfacet")
def test_every_conductor_preset_matches_mitsuba():
    """conductor and roughconductor accept every named material, converted as Mitsuba's rgb
    variants do: the smooth conductor's sampled weight is the Fresnel factor (Mitsuba's
    sample weight at the mirror direction), the rough one's eval·cos equals Mitsuba's."""
    mi = mitsuba_scalar()
    ctx = mi.BSDFContext()
    rng = np.random.default_rng(4)
    wo = directions(6, rng)
    for material in CONDUCTOR_PRESETS:
        ours = Conductor(material=material)
        theirs = mi.load_dict({"type": "conductor", "material": material})
        s = ours.sample(wo, np.zeros((2, 6), np.float32))
        for j in range(6):
            si = mi.SurfaceInteraction3f()
            si.sh_frame = mi.Frame3f(mi.Vector3f(1, 0, 0), mi.Vector3f(0, 1, 0), mi.Vector3f(0, 0, 1))
            si.wi = mi.Vector3f(*(float(x) for x in wo[:, j]))
            bs, w = theirs.sample(ctx, si, 0.5, mi.Point2f(0.5, 0.5))
            np.testing.assert_allclose(s.weight[:, j], np.array(w), rtol=1e-5, atol=1e-7, err_msg=material)
            np.testing.assert_allclose(s.wi[:, j], np.array(bs.wo), atol=1e-6)
        check(RoughConductor("ggx", alpha=0.3, material=material),
              {"type": "roughconductor", "distribution": "ggx", "alpha": 0.3, "material": material}, seed=9)


@pytest.mark.item("ch09.bsdf-sampling")
def test_adapters_match_mitsuba():
    """blendbsdf (weight 0.3: 0.7·first + 0.3·second), mask (opacity 0.6), twosided with a
    back BSDF — seen from both sides."""
    dif = ({"type": "diffuse", "reflectance": rgb((0.8, 0.2, 0.1))}, Diffuse([0.8, 0.2, 0.1]))
    rc = ({"type": "roughconductor", "distribution": "ggx", "alpha": 0.2, "material": "Au"},
          RoughConductor("ggx", alpha=0.2, material="Au"))
    rp = ({"type": "roughplastic", "distribution": "ggx", "alpha": 0.3},
          RoughPlastic("ggx", 0.3))
    check(BlendBSDF(0.3, dif[1], rc[1]), {"type": "blendbsdf", "weight": 0.3, "a": dif[0], "b": rc[0]}, seed=11)
    check(Mask(rp[1], 0.6), {"type": "mask", "opacity": 0.6, "bsdf": rp[0]}, seed=12)
    check(TwoSided(dif[1], rc[1]), {"type": "twosided", "a": dif[0], "b": rc[0]}, seed=13, both_sides=True)
