"""Chapter 9: the rough conductor (Mitsuba's `roughconductor`), its sampler and its energy.

Checked here:
- χ² goodness of fit of `sample` against `pdf` (1e6 samples each) for Beckmann and GGX,
  θ_o ∈ {0°, 30°, 60°, 85°}, α ∈ {0.01, 0.1, 0.5, 1}, visible-normal sampling, plus D·cos
  sampling and anisotropic roughness. The cells are equal steps of (cos θ_i, φ_i) — equal
  solid angles — over a window around the mirror direction a few α wide, so that even the
  α = 0.01 lobe spans many cells; what falls outside the window, or is rejected, is one more
  cell whose expected count is the pdf's mass outside the window (α = 0.01, Šidák);
- the sample's weight is eval·cos/pdf and its pdf is `pdf(wo, wi)`, to float32 rounding;
- reciprocity f(wo, wi) = f(wi, wo), and pdf > 0 wherever f > 0;
- the albedo ∫ f cos dω_i ≤ 1 (one-sided z-test), measured from the sample weights and
  cross-checked against an estimate from `eval` alone (Welch's test);
- the white furnace: GGX with F = 1 at normal incidence has albedo 0.9883 / 0.6877 / 0.3068
  at α = 0.1 / 0.5 / 1 (values measured with Mitsuba 3, given to 4 decimals); the same albedo
  by quadrature of the closed-form integrand is 0.988304 / 0.687849 / 0.306853 (= 1 − ln 2).
"""
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from scipy import integrate
from scipy import stats as sps

from renderer.bsdfs import BSDFFlags
from renderer.bsdfs.roughconductor import RoughConductor, conductor_ior
from renderer.sampling import cosine_hemisphere
from renderer.verify import chi2_planar, sidak, two_sample_test, z_test_estimate

pytestmark = pytest.mark.chapter(9)

KINDS = ("beckmann", "ggx")
ALPHAS = (0.01, 0.1, 0.5, 1.0)
THETAS = (0.0, 30.0, 60.0, 85.0)


def direction(theta_deg, phi=0.0, n=1):
    """The unit vector at polar angle θ (degrees) and azimuth φ (radians), repeated: (3, n) float32."""
    t = np.radians(theta_deg)
    w = np.array([[np.sin(t) * np.cos(phi)], [np.sin(t) * np.sin(phi)], [np.cos(t)]])
    return np.repeat(w, n, axis=1).astype(np.float32)


def upper_directions(n, rng, z_min=0.0):
    """n random directions (3, n) float32 spread over the upper hemisphere, z > z_min."""
    w = rng.normal(size=(3, n))
    w /= np.linalg.norm(w, axis=0)
    w[2] = np.abs(w[2])
    w = w[:, w[2] > z_min]
    return w.astype(np.float32)


def grazing_directions(n, rng, z=1e-3):
    """n directions (3, n) float32 at height z above the horizon, at random azimuths."""
    phi = rng.uniform(0, 2 * np.pi, n)
    r = np.sqrt(1 - z * z)
    return np.stack([r * np.cos(phi), r * np.sin(phi), np.full(n, z)]).astype(np.float32)


def probe_pairs(bsdf, n, seed):
    """(wo, wi) pairs (3, n) each: half from the BSDF's own lobe, half uniform — so that narrow
    lobes (α = 0.01) are probed where f is large, not only where it is 0."""
    rng = np.random.default_rng(seed)
    wo = upper_directions(2 * n, rng, 0.02)[:, :n]
    wi = bsdf.sample(wo, rng.random((2, n))).wi
    wi[:, : n // 2] = upper_directions(n, rng, 0.02)[:, : n // 2]
    return wo, wi


# ---------------------------------------------------------------------------------------------
# the parameters
# ---------------------------------------------------------------------------------------------

@pytest.mark.item("ch09.microfacet")
def test_roughconductor_parameters_follow_mitsuba():
    b = RoughConductor()
    assert b.distribution.kind == "beckmann" and b.distribution.alpha_u == 0.1
    assert b.distribution.alpha_v == 0.1 and b.sample_visible and b.flags == BSDFFlags.GLOSSY
    # Mitsuba's default material "none" is η = 0, k = 1: a Fresnel factor of exactly 1
    assert b.perfect_mirror
    np.testing.assert_array_equal(b.fresnel(np.linspace(0, 1, 7)), 1.0)
    eta, k = conductor_ior("Cu")
    assert eta.shape == (3,) and k.shape == (3,) and np.all(k > 2)
    a = RoughConductor("ggx", alpha_u=0.1, alpha_v=0.3)
    assert (a.distribution.alpha_u, a.distribution.alpha_v) == (0.1, 0.3)
    with pytest.raises(ValueError, match="both alpha_u and alpha_v"):
        RoughConductor(alpha_u=0.1)
    with pytest.raises(ValueError, match="either alpha or alpha_u"):
        RoughConductor(alpha=0.2, alpha_u=0.1, alpha_v=0.1)
    with pytest.raises(ValueError, match="not both"):
        RoughConductor(material="Au", eta=0.2, k=3.0)
    with pytest.raises(ValueError, match="unknown conductor material"):
        RoughConductor(material="unobtainium")
    with pytest.raises(ValueError, match="beckmann' or 'ggx"):
        RoughConductor("phong")


@pytest.mark.item("ch09.microfacet")
def test_roughconductor_is_one_sided():
    b = RoughConductor("ggx", alpha=0.3, material="Au")
    rng = np.random.default_rng(2)
    up = upper_directions(1000, rng)[:, :500]
    # independent of `up` (a mirror image would make every half vector horizontal, D = 0)
    down = upper_directions(1000, rng)[:, :500] * np.array([[1], [1], [-1]], np.float32)
    assert np.all(b.eval(down, up) == 0) and np.all(b.eval(up, down) == 0)
    assert np.all(b.pdf(down, up) == 0) and np.all(b.pdf(up, down) == 0)
    s = b.sample(down, rng.random((2, 500)))
    assert np.all(s.pdf == 0) and np.all(s.weight == 0) and not s.is_delta.any()


# ---------------------------------------------------------------------------------------------
# the sampler: χ² goodness of fit
# ---------------------------------------------------------------------------------------------

def lobe_window(theta_o, alpha, spread=6.0):
    """((z_lo, z_hi), (φ_lo, φ_hi)): a window of (cos θ_i, φ_i) around the mirror direction of
    wo = (θ_o, φ = 0) — at φ = π — that covers the cap of angular radius `spread`·α around it;
    the whole hemisphere when that cap is wide."""
    psi = spread * alpha
    t = np.radians(theta_o)
    if psi >= 1.2:
        return (0.0, 1.0), (0.0, 2 * np.pi)
    z = (float(np.cos(min(np.pi / 2, t + psi))), float(np.cos(max(0.0, t - psi))))
    if t <= psi:
        return z, (0.0, 2 * np.pi)
    half = float(np.arcsin(np.sin(psi) / np.sin(t)))
    return z, (np.pi - half, np.pi + half)


# (distribution, (α_u, α_v), sample_visible, θ_o in degrees, φ_o)
CHI2_CASES = (
    [(k, (a, a), True, t, 0.0) for k in KINDS for a in ALPHAS for t in THETAS]
    + [(k, (a, a), False, t, 0.0) for k in KINDS for a in (0.01, 0.5) for t in (0.0, 60.0)]
    + [(k, (0.05, 0.3), True, 60.0, 0.7) for k in KINDS]
)
CHI2_ALPHA = 0.01     # the family's significance, Šidák over len(CHI2_CASES) tests


def _chi2(case):
    kind, (au, av), visible, theta, phi_o = case
    b = RoughConductor(kind, alpha_u=au, alpha_v=av, sample_visible=visible)
    wo = direction(theta, phi_o)

    def to_plane(w):
        w = np.asarray(w, dtype=np.float64)
        return np.stack([w[2], np.mod(np.arctan2(w[1], w[0]), 2 * np.pi)])

    def sample(u):
        s = b.sample(np.repeat(wo, u.shape[1], axis=1), u)
        return to_plane(s.wi), s.pdf

    def pdf(p):
        # (cos θ, φ) back to directions; dω = d(cos θ) dφ, so the pdf per sr is the planar one
        z, phi = np.asarray(p, dtype=np.float64)
        r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
        w = np.stack([r * np.cos(phi), r * np.sin(phi), z]).astype(np.float32)
        return b.pdf(np.repeat(wo, w.shape[1], axis=1), w)

    domain = lobe_window(theta, max(au, av)) if au == av else ((0.0, 1.0), (0.0, 2 * np.pi))
    # pdf_rtol: (cos θ, φ) round-trips through float64 and back to a float32 direction, which
    # moves a narrow lobe's pdf by up to ~1e-4; `test_..._weight_is_eval_cos_over_pdf` checks
    # the returned pdf against pdf() on the very same direction to 1e-5
    return chi2_planar(sample, pdf, domain=domain, n=1_000_000, res=(32, 32), seed=3,
                       alpha=CHI2_ALPHA, m=len(CHI2_CASES), pdf_rtol=1e-3, integral_tol=1e-6)


@pytest.fixture(scope="module")
def chi2_results():
    """All χ² runs of the family, two at a time (numpy releases the GIL: both cores work)."""
    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = {case: pool.submit(_chi2, case) for case in CHI2_CASES}
        return {case: f.result() for case, f in futures.items()}


def _case_id(c):
    return f"{c[0]}-a{c[1][0]:g}x{c[1][1]:g}-{'visible' if c[2] else 'dcos'}-t{c[3]:g}"


@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("case", CHI2_CASES, ids=_case_id)
def test_roughconductor_sampler_chi2(case, chi2_results):
    result = chi2_results[case]
    assert result.passed, result.message


@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("visible", [True, False])
def test_roughconductor_weight_is_eval_cos_over_pdf(kind, visible):
    for alpha in (0.01, 0.1, 0.5, 1.0):
        b = RoughConductor(kind, alpha=alpha, material="Cu", sample_visible=visible,
                           specular_reflectance=[0.9, 0.8, 0.7])
        rng = np.random.default_rng(5)
        wo = upper_directions(40000, rng, 0.01)[:, :20000]
        s = b.sample(wo, rng.random((2, wo.shape[1])))
        ok = s.pdf > 0
        assert ok.mean() > 0.3, f"α = {alpha}: only {ok.mean():.1%} of the samples are valid"
        # the pdf returned is the pdf of the direction returned
        np.testing.assert_allclose(s.pdf, b.pdf(wo, s.wi), rtol=1e-5)
        expected = b.eval(wo[:, ok], s.wi[:, ok]) * s.wi[2, ok] / s.pdf[ok]
        np.testing.assert_allclose(s.weight[:, ok], expected, rtol=2e-5, atol=1e-7,
                                   err_msg=f"weight ≠ f cos / pdf for α = {alpha}")
        assert np.all(s.weight[:, ~ok] == 0), "a rejected sample must carry no weight"
        assert np.all(np.abs(np.linalg.norm(s.wi, axis=0) - 1) < 1e-5)


# ---------------------------------------------------------------------------------------------
# the BRDF itself
# ---------------------------------------------------------------------------------------------

@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("kind", KINDS)
def test_roughconductor_reciprocity(kind):
    for alpha in ((0.01, 0.01), (0.2, 0.2), (1.0, 1.0), (0.1, 0.4)):
        b = RoughConductor(kind, alpha_u=alpha[0], alpha_v=alpha[1], material="Cu")
        wo, wi = probe_pairs(b, 20000, seed=6)
        f, f_swapped = b.eval(wo, wi), b.eval(wi, wo)
        assert np.count_nonzero(f[0] > 0) > 1000
        # evaluated in float32 (α ≥ FLOAT32_ALPHA_MIN), the two orders differ by F's argument:
        # wo·h and wi·h round differently by a few ε₃₂ ≈ 6e-8 absolute, which near a grazing
        # half vector (wo·h down to ~0.02 for these pairs) is ~1e-5 of it
        rtol = 1e-5 if b.distribution.dtype == np.float64 else 4e-5
        np.testing.assert_allclose(f, f_swapped, rtol=rtol, atol=1e-30,
                                   err_msg=f"f(wo, wi) ≠ f(wi, wo) for α = {alpha}")


@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("visible", [True, False])
def test_roughconductor_pdf_is_positive_wherever_f_is(kind, visible):
    for alpha in (0.01, 0.1, 0.5, 1.0):
        b = RoughConductor(kind, alpha=alpha, sample_visible=visible)
        wo, wi = probe_pairs(b, 20000, seed=7)
        # grazing pairs too, where G1 and the Jacobian are smallest
        rng = np.random.default_rng(8)
        wo = np.concatenate([wo, grazing_directions(2000, rng), upper_directions(4000, rng)[:, :2000]], axis=1)
        wi = np.concatenate([wi, upper_directions(4000, rng)[:, :2000], grazing_directions(2000, rng)], axis=1)
        f = b.eval(wo, wi)[0]
        p = b.pdf(wo, wi)
        bad = (f > 0) & ~(p > 0)
        assert not bad.any(), f"α = {alpha}: f > 0 but pdf = 0 for {bad.sum()} pairs"
        assert np.all(np.isfinite(p)) and np.all(p >= 0)


# α for the energy family: Šidák over its tests
ALBEDO_CASES = [(k, a, t) for k in KINDS for a in ALPHAS for t in (0.0, 60.0, 85.0)]
ALBEDO_M = 2 * len(ALBEDO_CASES)


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("case", ALBEDO_CASES, ids=lambda c: f"{c[0]}-a{c[1]:g}-t{c[2]:g}")
def test_roughconductor_albedo_at_most_one(case):
    """With F = 1 the rough mirror can only lose energy (to masking): ∫ f cos dω_i ≤ 1."""
    kind, alpha, theta = case
    b = RoughConductor(kind, alpha=alpha)
    n = 250_000
    rng = np.random.default_rng(11)
    wo = direction(theta, 0.0, n)
    # estimate 1: the sampler's weights f cos / pdf
    w = b.sample(wo, rng.random((2, n))).weight[0].astype(np.float64)
    mean, se = w.mean(), w.std(ddof=1) / np.sqrt(n)
    # one-sided: is the albedo above 1? (with no spread at all, as for Beckmann α = 0.01 at
    # normal incidence, where every weight G1(wi) rounds to 1, the mean itself decides)
    p = float(sps.norm.sf((mean - 1.0) / se)) if se > 0 else float(mean <= 1.0)
    a = sidak(0.01, ALBEDO_M)
    assert p >= a, f"albedo {mean:.5f} ± {se:.2g} exceeds 1 (one-sided p = {p:.3g} < {a:.3g})"
    assert 0.0 < mean and np.all(w >= 0)
    # estimate 2: f alone, with cosine-weighted directions (f cos / (cos/π) = π f); broad
    # lobes only, a narrow one would need far more samples than the sampler does
    if alpha >= 0.1:
        wi, _ = cosine_hemisphere(rng.random((2, n)))
        e = np.pi * b.eval(wo, wi)[0].astype(np.float64)
        r = two_sample_test(w, e, alpha=0.01, m=ALBEDO_M)
        assert r.passed, f"sample weights vs eval: {r.message}"


# the white furnace: GGX, F = 1, wo = +z; albedos measured with Mitsuba 3, to 4 decimals
FURNACE = {0.1: 0.9883, 0.5: 0.6877, 1.0: 0.3068}
FURNACE_SAMPLES = 1_000_000


def furnace_albedo(alpha, n=FURNACE_SAMPLES, seed=12):
    """(mean, variance of the mean) of the sample weight of GGX with F = 1 at normal incidence."""
    b = RoughConductor("ggx", alpha=alpha)
    w = b.sample(direction(0.0, 0.0, n), np.random.default_rng(seed).random((2, n))).weight[0]
    w = w.astype(np.float64)
    return float(w.mean()), float(w.var(ddof=1) / n)


def ggx_albedo_closed_form(alpha):
    """∫ f cos dω_i for GGX, F = 1, wo = +z, by adaptive quadrature of the textbook formula.

    At normal incidence the half vector of wi = (θ, φ) has θ_h = θ/2, G1(wo) = 1, and nothing
    depends on φ: E = 2π ∫₀^{π/2} D(θ/2) G1(θ) / (4 cos θ) cos θ sin θ dθ, with
    D(θ_h) = 1/(π α² cos⁴θ_h (1 + tan²θ_h/α²)²) and G1(θ) = 2/(1 + √(1 + α² tan²θ)).
    """
    def integrand(theta):
        th = theta / 2
        D = 1 / (np.pi * alpha**2 * np.cos(th) ** 4 * (1 + np.tan(th) ** 2 / alpha**2) ** 2)
        g1 = 2 / (1 + np.sqrt(1 + alpha**2 * np.tan(theta) ** 2))
        return 2 * np.pi * D * g1 / 4 * np.sin(theta)

    value, error = integrate.quad(integrand, 0, np.pi / 2, points=[alpha / 5, 2 * alpha],
                                  epsabs=1e-12, epsrel=1e-12, limit=400)
    assert error < 1e-9
    return value


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("alpha", sorted(FURNACE))
def test_roughconductor_ggx_furnace_matches_measured_albedo(alpha):
    mean, var = furnace_albedo(alpha)
    # the quoted value is rounded to 1e-4: a uniform error of variance (1e-4)²/12 joins ours
    r = z_test_estimate((mean, var + 1e-8 / 12), FURNACE[alpha], alpha=0.01, m=2 * len(FURNACE))
    assert r.passed, f"GGX α = {alpha}, F = 1, normal incidence: {r.message}"
    # and against the closed form computed here (the quoted values agree with it to 1.5e-4,
    # the size of the Monte Carlo error they were measured with)
    exact = ggx_albedo_closed_form(alpha)
    assert abs(exact - FURNACE[alpha]) < 2e-4
    r = z_test_estimate((mean, var), exact, alpha=0.01, m=2 * len(FURNACE))
    assert r.passed, f"GGX α = {alpha}, F = 1, normal incidence, against quadrature: {r.message}"
