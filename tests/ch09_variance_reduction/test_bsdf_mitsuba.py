"""Chapter 9: our BSDFs against Mitsuba 3's, value for value (needs the optional `mitsuba`).

Mitsuba names the directions the other way round: its `si.wi` is our wo (toward the viewer)
and the `wo` it takes is our wi (toward the light); its `eval` includes the cosine of that
direction, so it is compared with our f · cos θ_i. Both are deterministic: the tolerance is
float32 rounding (Mitsuba computes in float32, we in float64 rounded to float32), except for
Beckmann's exact G1 against Mitsuba's rational fit of it (0.35 % per G1).

Also here: the white furnace from Mitsuba's own sampler, against ours (two-sample z-test).
"""
import numpy as np
import pytest

from renderer.bsdfs.dielectric import IOR_PRESETS, Dielectric
from renderer.bsdfs.roughconductor import CONDUCTOR_PRESETS, RoughConductor
from renderer.verify import two_estimate_test, z_test_estimate

mi = pytest.importorskip("mitsuba")

pytestmark = [pytest.mark.chapter(9), pytest.mark.mitsuba]

KINDS = ("beckmann", "ggx")
ALPHAS = (0.01, 0.1, 0.5, 1.0)


@pytest.fixture(scope="module")
def scalar():
    """Mitsuba's scalar_rgb variant for this module (the previous variant is put back after)."""
    previous = mi.variant()
    mi.set_variant("scalar_rgb")
    yield mi
    if previous is not None:
        mi.set_variant(previous)


def _vec(mi, w):
    return mi.Vector3f(float(w[0]), float(w[1]), float(w[2]))


def _interaction(mi, wo):
    si = mi.SurfaceInteraction3f()
    # the local frame is the identity: our x, y, z are Mitsuba's s, t, n
    si.sh_frame = mi.Frame3f(mi.Vector3f(1, 0, 0), mi.Vector3f(0, 1, 0), mi.Vector3f(0, 0, 1))
    si.wi = _vec(mi, wo)
    return si


def mitsuba_eval_pdf(mi, bsdf, wo, wi):
    """Mitsuba's (eval (3, n), pdf (n,)) for our (wo, wi): eval is f · cos θ_i."""
    ctx = mi.BSDFContext()
    n = wo.shape[1]
    f, p = np.empty((3, n)), np.empty(n)
    for j in range(n):
        si = _interaction(mi, wo[:, j])
        v = _vec(mi, wi[:, j])
        f[:, j] = np.array(bsdf.eval(ctx, si, v))
        p[j] = float(bsdf.pdf(ctx, si, v))
    return f, p


def probe_pairs(bsdf, seed, n=240):
    """(wo, wi) (3, n) float32: wo on a grid θ ∈ {0°, 30°, 60°, 80°} × 3 azimuths, wi half from
    the BSDF's lobe and half spread over the hemisphere (all at least 1° above the horizon,
    where float32 rounding in Mitsuba's half vector stays below 1e-4)."""
    rng = np.random.default_rng(seed)
    grid = [(t, p) for t in (0.0, 30.0, 60.0, 80.0) for p in (0.0, 1.1, 2.5)]
    wo = np.concatenate([
        np.repeat(np.array([[np.sin(np.radians(t)) * np.cos(p)], [np.sin(np.radians(t)) * np.sin(p)],
                            [np.cos(np.radians(t))]]), n // len(grid), axis=1) for t, p in grid],
        axis=1).astype(np.float32)
    wi = bsdf.sample(wo, rng.random((2, wo.shape[1]))).wi
    spread = rng.normal(size=(3, wo.shape[1]))
    spread /= np.linalg.norm(spread, axis=0)
    spread[2] = np.abs(spread[2])
    wi[:, ::2] = spread[:, ::2].astype(np.float32)
    keep = wi[2] > np.sin(np.radians(1.0))
    return wo[:, keep], wi[:, keep]


def assert_close(ours, theirs, rtol, what):
    """|ours − theirs| ≤ rtol |theirs| + a floor of 1e-6 of the largest value (float32 noise
    on values that are 0 up to rounding)."""
    ours, theirs = np.asarray(ours, np.float64), np.asarray(theirs, np.float64)
    tol = rtol * np.abs(theirs) + 1e-6 * np.max(np.abs(theirs))
    bad = np.abs(ours - theirs) > tol
    if bad.any():
        j = np.unravel_index(np.argmax(np.abs(ours - theirs) / tol), ours.shape)
        pytest.fail(f"{what}: {bad.sum()} of {bad.size} values differ beyond rtol {rtol:g}; "
                    f"worst ours {ours[j]:.7g} vs Mitsuba {theirs[j]:.7g}")


# ---------------------------------------------------------------------------------------------
# roughconductor
# ---------------------------------------------------------------------------------------------

CONDUCTOR_CASES = [(k, (a, a), v, mat) for k in KINDS for a in ALPHAS for v in (True, False)
                   for mat in ("none", "Cu")] + [
    (k, (0.05, 0.4), v, "Au") for k in KINDS for v in (True, False)]


def _mitsuba_conductor(mi, kind, alphas, visible, material, extra=None):
    d = {"type": "roughconductor", "distribution": kind, "sample_visible": visible,
         "material": material}
    if alphas[0] == alphas[1]:
        d["alpha"] = alphas[0]
    else:
        d["alpha_u"], d["alpha_v"] = alphas
    d.update(extra or {})
    return mi.load_dict(d)


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("case", CONDUCTOR_CASES,
                         ids=lambda c: f"{c[0]}-a{c[1][0]:g}x{c[1][1]:g}-{'vis' if c[2] else 'dcos'}-{c[3]}")
def test_mitsuba_roughconductor_eval_and_pdf(case, scalar):
    kind, alphas, visible, material = case
    ours = RoughConductor(kind, alpha_u=alphas[0], alpha_v=alphas[1], material=material,
                          sample_visible=visible, beckmann_g1="mitsuba")
    theirs = _mitsuba_conductor(scalar, kind, alphas, visible, material)
    wo, wi = probe_pairs(ours, seed=CONDUCTOR_CASES.index(case))
    f, p = mitsuba_eval_pdf(scalar, theirs, wo, wi)
    assert np.count_nonzero(f[0] > 0) > 50
    assert_close(ours.eval(wo, wi) * wi[2], f, 1e-4, "f·cos")
    assert_close(ours.pdf(wo, wi), p, 1e-4, "pdf")


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("alpha", ALPHAS)
def test_mitsuba_roughconductor_exact_beckmann_g1_is_within_the_fit_error(alpha, scalar):
    """With our exact Beckmann G1 (the default) the values differ from Mitsuba's only by its
    rational fit: ≤ 0.35 % per G1, so ≤ 0.7 % for f (two G1) and ≤ 0.35 % for the pdf (one)."""
    ours = RoughConductor("beckmann", alpha=alpha)
    wo, wi = probe_pairs(ours, seed=17)
    f, p = mitsuba_eval_pdf(scalar, _mitsuba_conductor(scalar, "beckmann", (alpha, alpha), True, "none"),
                            wo, wi)
    assert_close(ours.eval(wo, wi) * wi[2], f, 7.1e-3, "f·cos")
    assert_close(ours.pdf(wo, wi), p, 3.6e-3, "pdf")


@pytest.mark.item("ch09.microfacet")
def test_mitsuba_roughconductor_specular_reflectance_and_presets(scalar):
    for material in CONDUCTOR_PRESETS:
        ours = RoughConductor("ggx", alpha=0.3, material=material, specular_reflectance=[0.9, 0.6, 0.3])
        theirs = _mitsuba_conductor(scalar, "ggx", (0.3, 0.3), True, material,
                                    {"specular_reflectance": {"type": "rgb", "value": [0.9, 0.6, 0.3]}})
        wo, wi = probe_pairs(ours, seed=5, n=48)
        f, _ = mitsuba_eval_pdf(scalar, theirs, wo, wi)
        assert_close(ours.eval(wo, wi) * wi[2], f, 1e-4, f"material {material}")
    # explicit eta/k instead of a preset
    ours = RoughConductor("beckmann", alpha=0.2, eta=[0.2, 0.9, 1.1], k=[3.9, 2.4, 2.1], beckmann_g1="mitsuba")
    theirs = _mitsuba_conductor(scalar, "beckmann", (0.2, 0.2), True, "none",
                                {"eta": {"type": "rgb", "value": [0.2, 0.9, 1.1]},
                                 "k": {"type": "rgb", "value": [3.9, 2.4, 2.1]}})
    wo, wi = probe_pairs(ours, seed=6, n=48)
    assert_close(ours.eval(wo, wi) * wi[2], mitsuba_eval_pdf(scalar, theirs, wo, wi)[0], 1e-4, "eta/k")


@pytest.mark.item("ch09.bsdf-sampling")
def test_mitsuba_roughconductor_sample_weights(scalar):
    """Both samplers give every direction the weight f cos / pdf: compare ours at Mitsuba's
    sampled directions (the samplers themselves differ: Mitsuba's Beckmann inversion stops
    after three Newton steps)."""
    for kind in KINDS:
        ours = RoughConductor(kind, alpha=0.3, material="Cu", beckmann_g1="mitsuba")
        theirs = _mitsuba_conductor(scalar, kind, (0.3, 0.3), True, "Cu")
        ctx = scalar.BSDFContext()
        rng = np.random.default_rng(3)
        wo, _ = probe_pairs(ours, seed=8, n=96)
        for j in range(wo.shape[1]):
            u = rng.random(2)
            bs, w = theirs.sample(ctx, _interaction(scalar, wo[:, j]), 0.5, scalar.Point2f(*u))
            wi = np.array(bs.wo, np.float32)[:, None]
            if not (float(bs.pdf) > 0 and wi[2, 0] > 0):
                # below the horizon: Mitsuba keeps a pdf but zeroes the weight; ours has pdf 0
                assert np.all(np.array(w) == 0) and ours.pdf(wo[:, j:j + 1], wi)[0] == 0
                continue
            expected = ours.eval(wo[:, j:j + 1], wi)[:, 0] * wi[2, 0] / ours.pdf(wo[:, j:j + 1], wi)[0]
            np.testing.assert_allclose(np.array(w), expected, rtol=2e-4, atol=1e-6)


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("alpha", [0.1, 0.5, 1.0])
def test_mitsuba_ggx_furnace_albedo(alpha, scalar):
    """GGX with F = 1 at normal incidence: our albedo against Mitsuba's own estimate (1e6
    samples of its sampler's weights) and both against the quoted measurement."""
    from .test_bsdf_roughconductor import FURNACE, FURNACE_SAMPLES, furnace_albedo

    n = FURNACE_SAMPLES
    theirs = _mitsuba_conductor(scalar, "ggx", (alpha, alpha), True, "none")
    ctx = scalar.BSDFContext()
    si = _interaction(scalar, np.array([0.0, 0.0, 1.0]))
    u = np.random.default_rng(77).random((2, n)).tolist()
    w = np.array([theirs.sample(ctx, si, 0.5, scalar.Point2f(a, b))[1][0] for a, b in zip(*u)])
    mitsuba = (float(w.mean()), float(w.var(ddof=1) / n))
    ours = furnace_albedo(alpha)
    r = two_estimate_test(ours, mitsuba, alpha=0.01, m=3)
    assert r.passed, f"α = {alpha}: ours vs Mitsuba: {r.message}"
    # the quoted value is rounded to 1e-4: a uniform error of variance (1e-4)²/12
    q = z_test_estimate((mitsuba[0], mitsuba[1] + 1e-8 / 12), FURNACE[alpha], alpha=0.01, m=3)
    assert q.passed, f"α = {alpha}: Mitsuba's own estimate vs the quoted value: {q.message}"


# ---------------------------------------------------------------------------------------------
# dielectric
# ---------------------------------------------------------------------------------------------

@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("iors", [("bk7", "air"), (1.333, 1.0), (1.0, 1.5), ("diamond", "water")])
def test_mitsuba_dielectric_sample(iors, scalar):
    tints = {"specular_reflectance": [0.9, 0.7, 0.5], "specular_transmittance": [0.4, 0.6, 0.8]}
    ours = Dielectric(*iors, **tints)
    theirs = scalar.load_dict({"type": "dielectric", "int_ior": iors[0], "ext_ior": iors[1],
                               **{k: {"type": "rgb", "value": v} for k, v in tints.items()}})
    ctx = scalar.BSDFContext()
    for theta in (0.0, 15.0, 40.0, 41.5, 60.0, 85.0, 95.0, 120.0, 135.0, 140.0, 160.0, 180.0):
        t = np.radians(theta)
        wo = np.array([[np.sin(t) * np.cos(0.7)], [np.sin(t) * np.sin(0.7)], [np.cos(t)]], np.float32)
        for u0 in (0.001, 0.03, 0.2, 0.5, 0.9, 0.999):
            s = ours.sample(wo, np.array([[u0], [0.5]]))
            bs, w = theirs.sample(ctx, _interaction(scalar, wo[:, 0]), u0, scalar.Point2f(0.5, 0.5))
            where = f"θ_o = {theta}°, u = {u0}"
            np.testing.assert_allclose(s.wi[:, 0], np.array(bs.wo), atol=2e-6, err_msg=where)
            np.testing.assert_allclose(s.weight[:, 0], np.array(w), rtol=1e-5, err_msg=where)


@pytest.mark.item("ch09.bsdf-sampling")
def test_mitsuba_dielectric_named_iors(scalar):
    for name, value in IOR_PRESETS.items():
        theirs = scalar.traverse(scalar.load_dict({"type": "dielectric", "int_ior": name, "ext_ior": 1.0}))
        assert float(theirs["eta"]) == pytest.approx(Dielectric(name, 1.0).eta, rel=1e-6), name
    default = scalar.traverse(scalar.load_dict({"type": "dielectric"}))
    assert float(default["eta"]) == pytest.approx(Dielectric().eta, rel=1e-6)
