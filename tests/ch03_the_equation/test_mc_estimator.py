"""Chapter 3: the Monte Carlo estimator F_N = (1/N) Σ f(x_i)/p(x_i) and its standard error.

Every integral here has a closed form computed in the test. The estimator is tested as a
hypothesis: if it is unbiased, z = (F_N − I)/SE is approximately standard normal, and we reject
when |z| is beyond the two-sided threshold of α = 0.01, Šidák-corrected over the M statistical
tests of this file. The samples are float64, so the only other error is float64 rounding; it is
added to the uncertainty as a standard deviation of ROUNDING·|I| (it matters only where the
estimator has zero variance, p ∝ f, and every ratio equals I up to rounding).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats as sps

from renderer import montecarlo as mc
from renderer.verify import sidak, z_test_estimate

pytestmark = pytest.mark.chapter(3)

# --- the statistical tests of this file ------------------------------------------------------
# ∫_H cosⁿθ dω = 2π/(n+1) with uniform and cosine-weighted directions. Not ∫ dω with cosine
# sampling: its ratio π/cos θ has infinite variance (∫ (π/μ)² (μ/π) dμ diverges at the horizon),
# the central limit theorem does not apply and no z-test can be trusted.
HEMISPHERE_CASES = [("uniform", n) for n in (0, 1, 2, 3, 5)] + [("cosine", n) for n in (1, 2, 3, 5)]


def _x2(w):
    return w[0] ** 2 * (w[2] > 0)


def _cos_one_plus_x(w):
    return np.maximum(w[2], 0) * (1 + w[0])


def _t2(x):
    return x * x


def _t_one_minus_t(x):
    return x * (1 - x)


# (name, integrand, its integral, samplers): every sampler is positive wherever the integrand is
# and gives a finite-variance ratio f/p (so that the z-test is valid)
FAMILY = [
    ("x² over the hemisphere", _x2, 2 * math.pi / 3,
     [mc.uniform_sphere, mc.uniform_hemisphere]),
    ("cos θ (1 + x) over the hemisphere", _cos_one_plus_x, math.pi,
     [mc.uniform_sphere, mc.uniform_hemisphere, mc.cosine_hemisphere]),
    ("cos³θ over the hemisphere", mc.cos_power(3), math.pi / 2,
     [mc.uniform_sphere, mc.uniform_hemisphere, mc.cosine_hemisphere,
      mc.cosine_power_hemisphere(2), mc.cosine_power_hemisphere(3)]),
    ("t² over (0, 1]", _t2, 1 / 3,
     [mc.power_interval(0), mc.power_interval(1), mc.power_interval(2), mc.power_interval(3)]),
    ("t (1 − t) over (0, 1]", _t_one_minus_t, 1 / 6,
     [mc.power_interval(0), mc.power_interval(1)]),
]
FAMILY_CASES = [(name, f, exact, s) for name, f, exact, samplers in FAMILY for s in samplers]
CALIBRATION_CASES = ["uniform", "cosine"]

M = len(HEMISPHERE_CASES) + len(FAMILY_CASES) + len(CALIBRATION_CASES)
ALPHA = 0.01
ALPHA_TEST = sidak(ALPHA, M)
N = 200_000
ROUNDING = 1e-12   # relative float64 rounding of a ratio and of the sum of N of them


def assert_unbiased(est: mc.Estimate, exact: float, what: str):
    variance = est.stderr ** 2 + (ROUNDING * abs(exact)) ** 2
    r = z_test_estimate((est.mean, variance), exact, alpha=ALPHA, m=M)
    assert r.passed, f"{what}: {r.message}"
    return r


@pytest.mark.item("ch03.mc-estimator")
@pytest.mark.parametrize("sampling, n", HEMISPHERE_CASES)
def test_hemisphere_integral_of_cos_power(sampling, n):
    """∫_H cosⁿθ dω = 2π/(n + 1): 2π is the hemisphere's solid angle (n = 0), π its projected
    solid angle (n = 1)."""
    rng = np.random.default_rng([3, n, len(sampling)])
    est = mc.hemisphere_integral(mc.cos_power(n), N, rng, sampling)
    assert_unbiased(est, mc.cos_power_integral(n), f"∫ cos^{n} dω with {sampling} sampling")


@pytest.mark.item("ch03.mc-estimator")
@pytest.mark.parametrize("name, f, exact, sampler", FAMILY_CASES,
                         ids=[f"{c[0]} | {c[3].__name__}" for c in FAMILY_CASES])
def test_estimator_is_unbiased_for_every_pdf(name, f, exact, sampler):
    """Why we divide by the pdf: E[f(X)/p(X)] = ∫ (f/p) p = ∫ f, whichever density p draws X.
    The same integral, estimated with densities that favour very different regions, must come
    out the same; without the division each density would give its own (wrong) answer."""
    rng = np.random.default_rng([31, FAMILY_CASES.index((name, f, exact, sampler))])
    est = mc.estimate(f, sampler, N, rng)
    assert_unbiased(est, exact, f"∫ {name} with {sampler.__name__}")


@pytest.mark.item("ch03.mc-estimator")
@pytest.mark.parametrize("sampling", CALIBRATION_CASES)
def test_standard_error_matches_the_spread_of_repeated_estimates(sampling):
    """The reported standard error is the standard deviation of the estimate itself.

    Repeat a small estimate R times (n samples each) with independent draws. Their sample
    variance s² compared with the average reported SE², σ̂² (which rests on R·n samples, so it
    is essentially exact), gives (R − 1) s²/σ̂² ~ χ²(R − 1) when the SE is right.
    """
    runs, n = 400, 64
    rng = np.random.default_rng([37, len(sampling)])
    ests = [mc.hemisphere_integral(mc.cos_power(2), n, rng, sampling) for _ in range(runs)]
    means = np.array([e.mean for e in ests])
    reported = float(np.mean([e.stderr ** 2 for e in ests]))
    statistic = (runs - 1) * means.var(ddof=1) / reported
    p = 2 * min(sps.chi2.cdf(statistic, runs - 1), sps.chi2.sf(statistic, runs - 1))
    assert p >= ALPHA_TEST, (
        f"spread of {runs} estimates {means.std(ddof=1):.4g} vs reported standard error "
        f"{math.sqrt(reported):.4g}: χ² = {statistic:.1f} on {runs - 1} dof "
        f"(p = {p:.3g} < α = {ALPHA_TEST:.3g})")


@pytest.mark.item("ch03.mc-estimator")
def test_a_pdf_proportional_to_the_integrand_has_zero_variance():
    """Importance sampling taken to the limit: with p = f/I every ratio f/p equals I exactly."""
    rng = np.random.default_rng(41)
    est = mc.estimate(mc.cos_power(1), mc.cosine_hemisphere, 1000, rng)
    assert abs(est.mean - math.pi) <= ROUNDING * math.pi, f"mean {est.mean!r} vs π"
    assert est.stderr <= ROUNDING * math.pi, f"standard error {est.stderr:.3g}, expected 0"


@pytest.mark.item("ch03.mc-estimator")
def test_estimate_returns_mean_and_stderr_of_the_ratios():
    """A hand-made sampler with known points and densities: the estimate is plain arithmetic."""
    x = np.array([0.1, 0.4, 0.5, 0.9])
    pdf = np.array([0.5, 1.0, 2.0, 4.0])

    def sample(rng, n):
        return x[:n], pdf[:n]

    est = mc.estimate(lambda t: 2 * t, sample, 4, np.random.default_rng(0))
    ratios = 2 * x / pdf
    assert est.mean == pytest.approx(ratios.mean(), rel=1e-15)
    assert est.stderr == pytest.approx(ratios.std(ddof=1) / 2, rel=1e-14)
