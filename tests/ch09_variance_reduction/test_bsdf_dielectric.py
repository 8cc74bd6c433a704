"""Chapter 9: the smooth dielectric (Mitsuba's `dielectric`), a sampler of two delta lobes.

Checked here, from outside (wo.z > 0) and from inside (wo.z < 0):
- every sample is exactly one of the two lobes: the mirror direction or the refracted one;
- the lobe is chosen with probabilities F and 1 − F (χ² of the counts; α = 0.01, Šidák);
- Snell's law η_near sin θ_o = η_far sin θ_i, with the refracted direction on the far side
  and its tangential part opposite to wo's;
- energy: the transmitted weight is the radiance factor (η_near/η_far)², so that
  F + (1 − F) · weight_t · (η_far/η_near)² = 1;
- total internal reflection from inside beyond the critical angle: always the mirror, F = 1;
- the Fresnel reflectance: the Fresnel equations at every angle from both sides (and at
  Brewster's angle), the closed form at normal incidence, and its symmetry F(θ) = F(θ_t);
- delta bookkeeping: eval and pdf are 0, `is_delta` is set, tints scale the two lobes.
"""
import numpy as np
import pytest

from renderer.bsdfs import BSDFFlags
from renderer.bsdfs.dielectric import IOR_PRESETS, Dielectric, lookup_ior
from renderer.verify import chi2_from_counts

pytestmark = [pytest.mark.chapter(9), pytest.mark.item("ch09.bsdf-sampling")]

# incident angles of wo from the normal, degrees: > 90 means from inside the medium
ANGLES = (0.0, 20.0, 45.0, 70.0, 89.0, 100.0, 130.0, 140.0, 150.0, 179.0)
IORS = ((1.5046, 1.000277), (1.333, 1.0), (1.0, 1.5), (2.419, 1.0))


def direction(theta_deg, phi=0.3, n=1):
    t = np.radians(theta_deg)
    w = np.array([[np.sin(t) * np.cos(phi)], [np.sin(t) * np.sin(phi)], [np.cos(t)]])
    return np.repeat(w, n, axis=1).astype(np.float32)


def sides(b, wo):
    """(η_near, η_far) (n,) for wo (3, n): the medium wo lies in, and the one across."""
    outside = wo[2] >= 0
    return (np.where(outside, b.ext_ior, b.int_ior), np.where(outside, b.int_ior, b.ext_ior))


def test_dielectric_parameters_follow_mitsuba():
    b = Dielectric()
    assert (b.int_ior, b.ext_ior) == (1.5046, 1.000277)
    assert b.eta == pytest.approx(1.5046 / 1.000277)
    assert b.flags == BSDFFlags.DELTA | BSDFFlags.TRANSMISSION and b.is_delta
    assert Dielectric(int_ior="water", ext_ior="vacuum").eta == pytest.approx(1.333)
    assert lookup_ior("Diamond") == 2.419 and len(IOR_PRESETS) == 23
    with pytest.raises(ValueError, match="unknown int_ior"):
        Dielectric(int_ior="unobtainium")
    with pytest.raises(ValueError, match="positive"):
        Dielectric(ext_ior=-1.0)


def test_dielectric_eval_and_pdf_are_zero_and_samples_are_delta():
    b = Dielectric()
    rng = np.random.default_rng(1)
    w = rng.normal(size=(3, 1000)).astype(np.float32)
    w /= np.linalg.norm(w, axis=0)
    assert np.all(b.eval(w, w[:, ::-1]) == 0) and np.all(b.pdf(w, w[:, ::-1]) == 0)
    s = b.sample(w, rng.random((2, 1000)))
    assert s.is_delta.all() and np.all(s.pdf == 0)


@pytest.mark.parametrize("ior", IORS, ids=lambda p: f"{p[0]:g}/{p[1]:g}")
def test_dielectric_every_sample_is_the_mirror_or_snell_refraction(ior):
    b = Dielectric(*ior)
    for theta in ANGLES:
        wo = direction(theta, n=2000)
        s = b.sample(wo, np.random.default_rng(2).random((2, 2000)))
        np.testing.assert_allclose(np.linalg.norm(s.wi, axis=0), 1.0, atol=1e-6)
        mirror = np.stack([-wo[0], -wo[1], wo[2]])
        reflected = np.all(np.abs(s.wi - mirror) < 1e-6, axis=0)
        t = ~reflected
        if not t.any():
            continue
        near, far = sides(b, wo)
        wi, o = s.wi[:, t], wo[:, t]
        # the refracted direction is on the far side of the interface
        assert np.all(wi[2] * o[2] < 0)
        # Snell: η_near sin θ_o = η_far sin θ_i, and the tangential parts point opposite ways
        sin_o = np.hypot(o[0], o[1])
        sin_i = np.hypot(wi[0], wi[1])
        np.testing.assert_allclose(far[t] * sin_i, near[t] * sin_o, rtol=1e-5, atol=1e-6)
        along = wi[0] * o[0] + wi[1] * o[1]
        assert np.all(along <= 1e-7), "the refracted tangential part must oppose wo's"


@pytest.mark.parametrize("ior", IORS, ids=lambda p: f"{p[0]:g}/{p[1]:g}")
def test_dielectric_energy_radiance_scaling_on_refraction(ior):
    b = Dielectric(*ior, specular_reflectance=1.0, specular_transmittance=1.0)
    for theta in ANGLES:
        wo = direction(theta, n=1)
        F = float(b.reflect_probability(wo)[0])
        # u₀ = 1 − 2⁻²⁴ picks refraction whenever F < 1; u₀ = 0 always picks the mirror
        t = b.sample(wo, np.array([[1 - 2.0 ** -24], [0.5]]))
        r = b.sample(wo, np.array([[0.0], [0.5]]))
        np.testing.assert_allclose(r.weight[:, 0], 1.0, rtol=1e-6)
        if F >= 1.0:
            continue
        near, far = (float(v[0]) for v in sides(b, wo))
        # radiance from the far side arrives scaled by (η_near/η_far)²
        np.testing.assert_allclose(t.weight[:, 0], (near / far) ** 2, rtol=1e-5)
        energy = F + (1 - F) * float(t.weight[0, 0]) * (far / near) ** 2
        assert energy == pytest.approx(1.0, abs=1e-6), f"θ = {theta}: F + (1 − F) T = {energy}"


def test_dielectric_total_internal_reflection_beyond_the_critical_angle():
    b = Dielectric(1.5, 1.0)
    critical = np.degrees(np.arcsin(1 / 1.5))          # from inside, measured from −z
    for past in (0.01, 1.0, 10.0, 40.0):
        wo = direction(180.0 - (critical + past), n=5000)
        assert np.all(b.reflect_probability(wo) == 1.0)
        s = b.sample(wo, np.random.default_rng(3).random((2, 5000)))
        np.testing.assert_allclose(s.wi, np.stack([-wo[0], -wo[1], wo[2]]), atol=1e-7)
        np.testing.assert_array_equal(s.weight, 1.0)
    # just inside the critical angle some light still gets out
    wo = direction(180.0 - (critical - 0.5), n=5000)
    F = b.reflect_probability(wo)[0]
    assert 0.2 < F < 1.0
    s = b.sample(wo, np.random.default_rng(3).random((2, 5000)))
    assert np.any(s.wi[2] > 0)


def test_dielectric_fresnel_closed_form_and_symmetry():
    for eta_int, eta_ext in IORS:
        b = Dielectric(eta_int, eta_ext)
        eta = eta_int / eta_ext
        # normal incidence: F = ((η − 1)/(η + 1))², from either side
        f0 = ((eta - 1) / (eta + 1)) ** 2
        assert b.reflect_probability(direction(0.0))[0] == pytest.approx(f0, rel=1e-5)
        assert b.reflect_probability(direction(180.0))[0] == pytest.approx(f0, rel=1e-5)
        # light retraces its path: F seen from wo equals F seen from the refracted direction
        # (a viewer across the interface looking back along the same ray)
        for theta in (10.0, 35.0, 60.0, 80.0):
            wo = direction(theta)
            t = b.sample(wo, np.array([[1 - 2.0 ** -24], [0.5]])).wi
            back = b.reflect_probability(t)[0]
            assert back == pytest.approx(b.reflect_probability(wo)[0], rel=1e-4, abs=1e-7)


def test_dielectric_tints_scale_their_lobes():
    b = Dielectric(1.5, 1.0, specular_reflectance=[0.9, 0.5, 0.1], specular_transmittance=[0.2, 0.4, 0.8])
    wo = direction(30.0)
    r = b.sample(wo, np.array([[0.0], [0.5]]))
    t = b.sample(wo, np.array([[1 - 2.0 ** -24], [0.5]]))
    np.testing.assert_allclose(r.weight[:, 0], [0.9, 0.5, 0.1], rtol=1e-6)
    np.testing.assert_allclose(t.weight[:, 0], np.array([0.2, 0.4, 0.8]) / 1.5 ** 2, rtol=1e-5)


LOBE_CASES = [(IORS[0], theta) for theta in ANGLES] + [(IORS[1], theta) for theta in (30.0, 80.0, 140.0)]


@pytest.mark.parametrize("ior, theta", LOBE_CASES, ids=[f"eta{i[0]:g}-t{t:g}" for i, t in LOBE_CASES])
def test_dielectric_lobe_choice_chi2(ior, theta):
    """Reflection with probability F, refraction with 1 − F: a χ² test of the counts
    (1e6 samples; a TIR direction has expected count 0 for refraction, so any refraction fails)."""
    b = Dielectric(*ior)
    n = 1_000_000
    wo = direction(theta, n=n)
    s = b.sample(wo, np.random.default_rng(4).random((2, n)))
    reflected = int(np.count_nonzero(s.wi[2] * wo[2] > 0))
    F = float(b.reflect_probability(wo[:, :1])[0])
    observed = np.array([reflected, n - reflected])
    expected = n * np.array([F, 1 - F])
    if min(F, 1 - F) * n < 5:
        # a single cell cannot be tested: everything must fall into the certain lobe
        assert observed[np.argmin(expected)] == 0
        return
    r = chi2_from_counts(observed, expected, alpha=0.01, m=len(LOBE_CASES))
    assert r.passed, f"θ_o = {theta}°: {r.message} (F = {F:.5f})"


def fresnel_equations(theta_i_deg, eta_near, eta_far):
    """Unpolarised reflectance of a smooth interface, from the Fresnel equations written out:
    r_s = (η₁ cos θ_i − η₂ cos θ_t)/(η₁ cos θ_i + η₂ cos θ_t),
    r_p = (η₂ cos θ_i − η₁ cos θ_t)/(η₂ cos θ_i + η₁ cos θ_t), F = (r_s² + r_p²)/2, with
    η₁ sin θ_i = η₂ sin θ_t (1 beyond the critical angle)."""
    ti = np.radians(theta_i_deg)
    s = eta_near / eta_far * np.sin(ti)
    if s >= 1:
        return 1.0
    ci, ct = np.cos(ti), np.sqrt(1 - s * s)
    rs = (eta_near * ci - eta_far * ct) / (eta_near * ci + eta_far * ct)
    rp = (eta_far * ci - eta_near * ct) / (eta_far * ci + eta_near * ct)
    return 0.5 * (rs * rs + rp * rp)


@pytest.mark.parametrize("ior", IORS, ids=lambda p: f"{p[0]:g}/{p[1]:g}")
def test_dielectric_fresnel_at_every_angle_from_both_sides(ior):
    """F at oblique incidence, from outside and from inside, against the Fresnel equations
    (normal incidence and reciprocity alone would let r_p be replaced by r_s); at Brewster's
    angle tan θ_B = η_far/η_near the p-polarised part vanishes and F = r_s²/2."""
    b = Dielectric(*ior)
    for theta in (10.0, 30.0, 50.0, 65.0, 80.0, 88.0):
        for inside in (False, True):
            near, far = (ior[0], ior[1]) if inside else (ior[1], ior[0])
            wo = direction(180.0 - theta if inside else theta)
            got = float(b.reflect_probability(wo)[0])
            want = fresnel_equations(theta, near, far)
            assert got == pytest.approx(want, rel=1e-4, abs=1e-6), (
                f"η {near:g} → {far:g}, θ = {theta}°: F = {got:.6g}, Fresnel's equations {want:.6g}")
    near, far = ior[1], ior[0]
    brewster = np.degrees(np.arctan(far / near))
    ct = np.cos(np.radians(90.0 - brewster))          # θ_t = 90° − θ_B at Brewster's angle
    ci = np.cos(np.radians(brewster))
    rs = (near * ci - far * ct) / (near * ci + far * ct)
    got = float(b.reflect_probability(direction(brewster))[0])
    assert got == pytest.approx(0.5 * rs * rs, rel=1e-4), f"Brewster's angle {brewster:.2f}°"
