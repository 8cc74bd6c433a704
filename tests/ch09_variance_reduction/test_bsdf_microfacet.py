"""Chapter 9: the microfacet distributions (Beckmann, GGX) and their normal samplers.

Checked here, deterministically by quadrature over the hemisphere:
- D is a density of normals whose projected area is the macro area: ∫ D(m) cos θ_m dω_m = 1;
- D at the normal is the closed form 1/(π α_u α_v) (α is Mitsuba's α, not α²);
- Smith's Λ is the right one for D: ∫ max(0, wo·m) D(m) dω_m = cos θ_o (1 + Λ(wo)), which is
  the statement that the visible-normal density D_wo integrates to 1;
- Mitsuba's rational fit of the Beckmann G1 stays within its stated 0.35 % of the exact one.
And statistically: χ² goodness of fit of `sample_visible` and `sample_normal` against their
pdfs (1e6 samples each, in the plane of stretched slopes; α = 0.01 for the family, Šidák over
its tests).
"""
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from renderer.bsdfs.microfacet import MicrofacetDistribution
from renderer.verify import chi2_planar

pytestmark = pytest.mark.chapter(9)

KINDS = ("beckmann", "ggx")
ALPHAS = (0.01, 0.1, 0.5, 1.0)


def direction(theta_deg, phi=0.0, n=1):
    """The unit vector at polar angle θ (degrees) and azimuth φ (radians), repeated: (3, n) float32."""
    t = np.radians(theta_deg)
    w = np.array([[np.sin(t) * np.cos(phi)], [np.sin(t) * np.sin(phi)], [np.cos(t)]])
    return np.repeat(w, n, axis=1).astype(np.float32)


def hemisphere_integral(f, alpha, pieces=60, order=6, n_phi=128):
    """∫ f(w) dω over the upper hemisphere; f maps float64 directions (3, k) to values (k,).

    A product rule in (θ, φ): Gauss–Legendre on θ-pieces whose edges grow geometrically from
    α/1000 (a lobe of width ~α around the normal is resolved) to π/2, and the trapezoid rule
    in φ (exact to round-off for smooth periodic integrands).
    """
    edges = np.concatenate([[0.0], np.geomspace(alpha * 1e-3, np.pi / 2, pieces)])
    x, w = np.polynomial.legendre.leggauss(order)
    half = 0.5 * np.diff(edges)
    theta = (0.5 * (edges[:-1] + edges[1:])[:, None] + half[:, None] * x).ravel()
    w_theta = (half[:, None] * w).ravel() * np.sin(theta)
    phi = (np.arange(n_phi) + 0.5) * (2 * np.pi / n_phi)
    T, P = np.meshgrid(theta, phi, indexing="ij")
    dirs = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)]).reshape(3, -1)
    values = np.asarray(f(dirs), dtype=np.float64).reshape(T.shape)
    return float(np.sum(values.sum(axis=1) * w_theta) * (2 * np.pi / n_phi))


# ---------------------------------------------------------------------------------------------
# the model: D, Λ, G1
# ---------------------------------------------------------------------------------------------

@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("alphas", [(a, a) for a in ALPHAS] + [(0.05, 0.3), (0.7, 0.2)])
def test_microfacet_projected_area_is_one(kind, alphas):
    d = MicrofacetDistribution(kind, *alphas)
    total = hemisphere_integral(lambda m: d._D(m) * m[2], min(alphas))
    # the rule is accurate to ~1e-9 here (measured against a 16× finer one)
    assert total == pytest.approx(1.0, abs=1e-6), f"∫ D cos θ_m dω_m = {total:.8f}, should be 1"


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("kind", KINDS)
def test_microfacet_density_at_the_normal_is_one_over_pi_alpha_squared(kind):
    for au, av in [(0.01, 0.01), (0.1, 0.1), (0.5, 0.5), (1.0, 1.0), (0.2, 0.6)]:
        d = MicrofacetDistribution(kind, au, av)
        got = d.D(direction(0.0))[0]
        # slopes 0: both formulas reduce to 1/(π α_u α_v)
        assert got == pytest.approx(1.0 / (np.pi * au * av), rel=1e-6), (au, av, got)


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("theta", [0.0, 30.0, 60.0, 85.0])
def test_microfacet_lambda_makes_visible_normals_integrate_to_one(kind, alpha, theta):
    """Λ is defined by ∫ max(0, wo·m) D(m) dω_m = cos θ_o (1 + Λ): the visible projected area
    of the microsurface (front faces) exceeds the macro area by the back faces' share Λ."""
    d = MicrofacetDistribution(kind, alpha, alpha)
    wo = direction(theta, 0.4).astype(np.float64)
    visible = hemisphere_integral(lambda m: d._pdf_visible(np.broadcast_to(wo, m.shape), m), alpha)
    lam = float(d.smith_lambda(wo)[0])
    projected = hemisphere_integral(
        lambda m: np.maximum(0.0, np.tensordot(wo[:, 0], m, axes=1)) * d._D(m), alpha)
    # the kink of max(0, wo·m) limits the rule to ~4e-6 here (measured against a 16× finer one)
    assert visible == pytest.approx(1.0, abs=2e-5), f"∫ D_wo dω = {visible:.6f}, should be 1"
    assert projected == pytest.approx(np.cos(np.radians(theta)) * (1 + lam), abs=2e-5), \
        f"∫ max(0, wo·m) D dω = {projected:.6f}, cos θ_o (1 + Λ) = {np.cos(np.radians(theta)) * (1 + lam):.6f}"


@pytest.mark.item("ch09.microfacet")
def test_microfacet_smith_lambda_limits_and_closed_form():
    for kind in KINDS:
        d = MicrofacetDistribution(kind, 0.3, 0.3)
        # straight down nothing is hidden; at the horizon everything is
        assert d.smith_lambda(direction(0.0))[0] == 0.0
        assert np.isinf(d.smith_lambda(np.array([[1.0], [0.0], [0.0]], np.float32))[0])
    # GGX: Λ = (√(1 + α² tan²θ) − 1)/2, here with α tan θ = 0.3 · tan 60°
    t = 0.3 * np.tan(np.radians(60))
    ggx = MicrofacetDistribution("ggx", 0.3)
    assert ggx.smith_lambda(direction(60.0))[0] == pytest.approx((np.sqrt(1 + t * t) - 1) / 2, rel=1e-6)
    # G1 = 1/(1 + Λ) for a facet facing the viewer, 0 for one facing away
    m = direction(10.0, np.pi)
    assert ggx.G1(direction(60.0), direction(0.0))[0] == pytest.approx(2 / (1 + np.sqrt(1 + t * t)), rel=1e-6)
    assert ggx.G1(direction(85.0), direction(20.0, np.pi))[0] == 0.0
    assert ggx.G(direction(60.0), direction(60.0, np.pi), m)[0] == pytest.approx(
        ggx.G1(direction(60.0), m)[0] * ggx.G1(direction(60.0, np.pi), m)[0])


@pytest.mark.item("ch09.microfacet")
def test_microfacet_mitsuba_beckmann_g1_fit_is_within_its_stated_error():
    exact = MicrofacetDistribution("beckmann", 0.5)
    fit = MicrofacetDistribution("beckmann", 0.5, beckmann_g1="mitsuba")
    theta = np.linspace(0.0, 89.9, 2000)
    w = np.concatenate([direction(t) for t in theta], axis=1)
    n = direction(0.0, n=w.shape[1])
    g_exact, g_fit = exact.G1(w, n), fit.G1(w, n)
    ok = g_exact > 1e-3
    assert np.max(np.abs(g_fit[ok] / g_exact[ok] - 1)) < 0.0035


# ---------------------------------------------------------------------------------------------
# the normal samplers: χ² goodness of fit
# ---------------------------------------------------------------------------------------------

# (kind, (α_u, α_v), sampler, θ_o in degrees, φ_o)
# In stretched slopes the visible-normal problem only depends on the stretched view angle
# (atan(α tan θ_o)), so the cases spread that angle from 0 to 85° rather than α and θ_o apart.
SAMPLER_CASES = (
    [(k, (a, a), "visible", t, 0.3) for k in KINDS
     for a, t in ((0.01, 85.0), (0.3, 60.0), (0.3, 85.0), (1.0, 0.0), (1.0, 60.0), (1.0, 85.0))]
    + [(k, (a, a), "normal", 0.0, 0.0) for k in KINDS for a in (0.01, 0.5)]
    + [(k, (0.05, 0.3), s, 70.0, 0.5) for k in KINDS for s in ("visible", "normal")]
)
SAMPLER_ALPHA = 0.01          # the family's significance; Šidák over its tests below


def _sampler_chi2(case):
    """χ² of a normal sampler in the plane of stretched slopes (x̃, ỹ) = (−m_x/(α_u m_z),
    −m_y/(α_v m_z)), where every α gives a lobe of the same width ~1, resolved by the cells.

    A density per steradian of m becomes one per unit (x̃, ỹ) area through the Jacobian of the
    map: dω_m = cos³θ_m dx dy for the slopes (x, y) = (α_u x̃, α_v ỹ), so p(x̃, ỹ) =
    p(m) cos³θ_m α_u α_v.
    """
    kind, (au, av), sampler, theta, phi = case
    d = MicrofacetDistribution(kind, au, av)
    wo = direction(theta, phi).astype(np.float64)

    def density(m):
        if sampler == "visible":
            return d._pdf_visible(np.broadcast_to(wo, m.shape), m)
        return d._pdf_normal(m)

    def to_plane(m):
        m = np.asarray(m, dtype=np.float64)
        return np.stack([-m[0] / (au * m[2]), -m[1] / (av * m[2])])

    def from_plane(p):
        p = np.asarray(p, dtype=np.float64)
        v = np.stack([-au * p[0], -av * p[1], np.ones_like(p[0])])
        return v / np.linalg.norm(v, axis=0)

    def sample(u):
        if sampler == "visible":
            m, pdf = d.sample_visible(np.repeat(wo, u.shape[1], axis=1), u)
        else:
            m, pdf = d.sample_normal(u)
        m = m.astype(np.float64)
        return to_plane(m), pdf * m[2] ** 3 * au * av

    def pdf(p):
        m = from_plane(p)
        return density(m) * m[2] ** 3 * au * av

    # a square of stretched slopes: all but e⁻¹⁶ of Beckmann's mass, ~6 % of GGX's heavy tail
    # goes to the test's extra cell
    return chi2_planar(sample, pdf, domain=((-4.0, 4.0), (-4.0, 4.0)), n=1_000_000, res=(32, 32),
                       seed=9, alpha=SAMPLER_ALPHA, m=len(SAMPLER_CASES), integral_tol=1e-6)


@pytest.fixture(scope="module")
def sampler_results():
    """All χ² runs of the family, two at a time (numpy releases the GIL: both cores work)."""
    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = {case: pool.submit(_sampler_chi2, case) for case in SAMPLER_CASES}
        return {case: f.result() for case, f in futures.items()}


@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("case", SAMPLER_CASES, ids=lambda c: f"{c[0]}-a{c[1][0]}x{c[1][1]}-{c[2]}-t{c[3]:g}")
def test_microfacet_normal_sampler_chi2(case, sampler_results):
    result = sampler_results[case]
    assert result.passed, result.message


@pytest.mark.item("ch09.bsdf-sampling")
def test_microfacet_sampled_pdf_is_the_pdf_function():
    rng = np.random.default_rng(4)
    u = rng.random((2, 20000))
    for kind in KINDS:
        d = MicrofacetDistribution(kind, 0.2, 0.05)
        wo = direction(75.0, 2.0, n=u.shape[1])
        m, pdf = d.sample_visible(wo, u)
        np.testing.assert_allclose(pdf, d.pdf_visible(wo, m), rtol=1e-6)
        assert np.all(pdf > 0) and np.all(np.abs(np.linalg.norm(m, axis=0) - 1) < 1e-6)
        m, pdf = d.sample_normal(u)
        np.testing.assert_allclose(pdf, d.pdf_normal(m), rtol=1e-6)
        assert np.all(m[2] > 0)
