"""Chapter 8: free-flight sampling and transmittance in a homogeneous medium.

- free-flight distances have the density σ exp(−σ t): mean 1/σ (z-test) and a KS test of the
  distances against the exponential CDF;
- a slab of thickness d: the probability of flying through is exp(−σ d) (Beer–Lambert), a
  Bernoulli count z-tested against it; exp(−1) = 0.3678794 and exp(−2) = 0.1353353 appear here;
- spectral tracking with an RGB σ_t and a uniformly chosen channel: per channel, the mean
  escape weight is T = exp(−σ_t d) and the mean collision weight is ∫₀ᵈ T σ_s dt =
  α (1 − exp(−σ_t d)) — both unbiased whichever channel drew the distance;
- a grey medium: every escape weight is exactly 1 and every collision weight exactly α;
- closed-form transmittance: exp(−σ_t t) per channel;
- stress: σ_t from 1e-6 to 1e4, albedo 0 and 1: finite weights, the closed forms still hold.
α = 0.01 for the file, Šidák-corrected over its M statistical tests; fixed seeds.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import stats as sps

from renderer.media import Homogeneous
from renderer.verify import sidak, z_test_mean

pytestmark = pytest.mark.chapter(8)

ALPHA = 0.01
SIGMAS = (0.5, 2.0)
SLABS = ((1.0, 1.0), (2.0, 1.0), (1.0, 2.0))      # (σ, d): σd = 1, 2, 2
STRESS = (1e-6, 1e-2, 1.0, 1e2, 1e4)
# mean + KS per σ; one slab count each; spectral: 3 channels × 2 estimators; stress: one per σ
M = 2 * len(SIGMAS) + len(SLABS) + 6 + len(STRESS)
N = 200_000


def draw(medium, t_max, n, seed, channel=None):
    rng = np.random.default_rng(seed)
    if channel is None:
        channel = np.minimum((3 * rng.random(n)).astype(np.int64), 2)
    return medium.sample_distance_u(np.full(n, t_max, np.float32), channel, rng.random(n, dtype=np.float32))


@pytest.mark.item("ch08.free-flight")
@pytest.mark.parametrize("sigma", SIGMAS)
def test_free_flight_density(sigma):
    s = draw(Homogeneous(sigma_t=sigma, albedo=0.5), np.inf, N, seed=int(10 * sigma))
    assert s.scattered.all(), "in an unbounded medium every flight ends in a collision"
    r = z_test_mean(s.t, 1 / sigma, alpha=ALPHA, m=M)
    p = sps.kstest(s.t.astype(np.float64), sps.expon(scale=1 / sigma).cdf).pvalue
    print(f"free flight σ = {sigma}: mean {r.message}; KS p = {p:.3g}")
    assert r.passed, f"mean free path for σ = {sigma}: {r.message}"
    assert p >= sidak(ALPHA, M), f"σ = {sigma}: KS test of the free-flight distances: p = {p:.3g}"


@pytest.mark.item("ch08.free-flight")
@pytest.mark.parametrize("sigma, d", SLABS)
def test_beer_lambert_probability_of_passing(sigma, d):
    s = draw(Homogeneous(sigma_t=sigma, albedo=0.0), d, N, seed=int(100 * sigma + d))
    passed = (~s.scattered).astype(np.float64)
    expected = np.exp(-sigma * d)
    # a Bernoulli estimator of T: variance T(1 − T) per sample
    r = z_test_mean(passed, expected, alpha=ALPHA, m=M)
    print(f"slab σd = {sigma * d}: {r.message}")
    assert r.passed, f"P(no collision in a slab of σd = {sigma * d}) vs exp(−σd) = {expected:.7f}: {r.message}"
    np.testing.assert_array_equal(s.t[~s.scattered], np.float32(d))


@pytest.mark.item("ch08.free-flight")
def test_spectral_tracking_is_unbiased_per_channel():
    sigma_t, albedo, d = np.array([0.2, 1.0, 3.0]), 0.6, 1.0
    s = draw(Homogeneous(sigma_t=sigma_t, albedo=albedo), d, 3 * N, seed=77)
    escape = np.where(s.scattered, 0.0, s.weight)
    collide = np.where(s.scattered, s.weight, 0.0)
    for c in range(3):
        T = np.exp(-sigma_t[c] * d)
        r = z_test_mean(escape[c], T, alpha=ALPHA, m=M)
        print(f"spectral tracking channel {c} escape: {r.message}")
        assert r.passed, f"channel {c}: mean escape weight vs T = {T:.5f}: {r.message}"
        r = z_test_mean(collide[c], albedo * (1 - T), alpha=ALPHA, m=M)
        print(f"spectral tracking channel {c} collision: {r.message}")
        assert r.passed, f"channel {c}: mean collision weight vs α(1 − T) = {albedo * (1 - T):.5f}: {r.message}"


@pytest.mark.item("ch08.free-flight")
def test_grey_medium_weights_are_exact():
    s = draw(Homogeneous(sigma_t=1.7, albedo=0.4), 0.8, 10_000, seed=5)
    np.testing.assert_array_equal(s.weight[:, ~s.scattered], 1)
    np.testing.assert_allclose(s.weight[:, s.scattered], 0.4, rtol=1e-6)


@pytest.mark.item("ch08.transmittance")
def test_closed_form_transmittance():
    m = Homogeneous(sigma_t=[0.5, 1.0, 2.0], albedo=0.5, scale=2.0)
    t = np.array([0.0, 0.5, 1.0, 3.0], np.float32)
    T = m.transmittance(None, None, t)
    np.testing.assert_allclose(T, np.exp(-np.array([1.0, 2.0, 4.0])[:, None] * t[None, :]), rtol=1e-6)
    np.testing.assert_allclose(m.transmittance(None, None, np.array([1.0], np.float32))[1], 0.1353353, rtol=1e-6)
    np.testing.assert_allclose(Homogeneous(sigma_t=1.0).transmittance(None, None, np.array([1.0]))[0], 0.3678794,
                               rtol=1e-6)


@pytest.mark.parametrize("sigma", STRESS)
def test_stress_extreme_extinction(sigma):
    d = 1.0
    for albedo in (0.0, 1.0):
        s = draw(Homogeneous(sigma_t=sigma, albedo=albedo), d, N, seed=int(np.log10(sigma) + 50))
        assert np.all(np.isfinite(s.weight)) and np.all(np.isfinite(s.t)), f"σ = {sigma}: non-finite sample"
        assert np.all(s.weight >= 0)
    passed = (~s.scattered).astype(np.float64)
    T = np.exp(-sigma * d)
    if min(T, 1 - T) * passed.size > 50:
        r = z_test_mean(passed, T, alpha=ALPHA, m=M)
        assert r.passed, f"σ = {sigma}: {r.message}"
    else:
        # (almost) all or (almost) none pass: a binomial bound on the count instead of a z-test
        k = int(passed.sum())
        p = min(sps.binom.cdf(k, passed.size, T), sps.binom.sf(k - 1, passed.size, T))
        assert p >= sidak(ALPHA, M) / 2, f"σ = {sigma}: {k} of {passed.size} passed, T = {T:.3g}"
