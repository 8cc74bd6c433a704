"""Chapter 3: the variance of a pixel mean when the samples are correlated.

- the film's randomisation estimate is the formula Σ_r (m_r − m̄)² / (K (K − 1)) (exact numbers);
- over many independent renders of a test image, the film's estimated variance of each pixel
  mean agrees with the spread of the means across renders, for independent samples (per-sample
  variance) and for correlated samplers with K randomisations; for a stratified sampler the
  per-sample variance does not (it overstates the error several times): the reason for K;
- (slow) the image z-test stays calibrated: over 100 pairs of independent renders a correct pair
  is rejected no more often than α (binomial test);
- sobol with ONE randomisation (the default): each of its four blocks is a net of its own in
  every draw; the variance from the spread of the block means is conservative (not below the
  spread across renders) and tight (under 3× it: the per-sample variance is 5–7×); and the
  image z-test stays calibrated with it (rejection rate at α over 100 pairs of fixed seeds).
α = 0.01, Šidák-corrected over the statistical tests of this file.
"""
from __future__ import annotations

import warnings

import numpy as np
import pytest

from renderer.film import Film
from renderer.samplers import make_sampler
from renderer.samplers.calibration import render_test_image, rejection_rate
from renderer.verify import sidak, two_estimate_test

pytestmark = pytest.mark.chapter(3)

HONEST = [("independent", 1), ("stratified", 4), ("sobol", 4),
          pytest.param("orthogonal", 4, marks=pytest.mark.slow),
          pytest.param("multijitter", 4, marks=pytest.mark.slow),
          pytest.param("ldsampler", 4, marks=pytest.mark.slow)]
#: sobol's block variance at these sample counts (4 blocks of 4 and of 16 points)
BLOCKS = [16, 64]
ALPHA = sidak(0.01, len(HONEST) + 3 + len(BLOCKS) + 1)


def test_randomisation_variance_is_the_spread_of_the_means():
    film = Film(2, 1, 1, replicates=2)
    # pixel 0: randomisation 0 has samples 1, 3 (mean 2), randomisation 1 has 5, 7 (mean 6)
    film.add(np.array([0, 0, 0, 0, 1, 1, 1]), np.array([[1.0, 3.0, 5.0, 7.0, 1.0, 2.0, 4.0]]),
             np.array([0, 0, 1, 1, 0, 1, 1]))
    mean, var = film.mean()[0, :, 0], film.variance_of_mean()[0, :, 0]
    assert mean[0] == 4.0 and var[0] == pytest.approx(((2 - 4) ** 2 + (6 - 4) ** 2) / 2)
    # pixel 1: means 1 and 3 with weights 1/3 and 2/3; m̄ = 7/3
    w = np.array([1 / 3, 2 / 3])
    expected = 2 * (w**2 * (np.array([1.0, 3.0]) - 7 / 3) ** 2).sum()
    assert mean[1] == pytest.approx(7 / 3) and var[1] == pytest.approx(expected)


def variance_check(sampler, renders=100, width=8, seed=11):
    """Two independent estimates of Σ_p Var[mean_p], each as (value, its variance): from the
    film's variance layers of `renders` renders, and from the spread of the means of `renders`
    other renders."""
    estimates = np.array([render_test_image(sampler, width, seed + r)[1][..., 0].sum()
                          for r in range(renders)], np.float64)
    means = np.array([render_test_image(sampler, width, seed + renders + r)[0][..., 0].ravel()
                      for r in range(renders)], np.float64)            # (R, P)
    film_side = (estimates.mean(), estimates.var(ddof=1) / renders)
    # the sample variance across renders, per pixel, and its standard error from the 4th moment
    centred = means - means.mean(0)
    s2 = (centred**2).sum(0) / (renders - 1)
    m4 = (centred**4).mean(0)
    var_s2 = np.maximum(m4 - s2**2 * (renders - 3) / (renders - 1), 0) / renders
    spread_side = (s2.sum(), var_s2.sum())
    return film_side, spread_side


@pytest.mark.item("ch03.stratification")
@pytest.mark.parametrize("name,K", HONEST)
def test_estimated_variance_matches_the_spread_across_renders(name, K):
    warnings.simplefilter("ignore")
    s = make_sampler(name, 16, randomizations=K)
    film_side, spread_side = variance_check(s)
    r = two_estimate_test(film_side, spread_side, alpha=ALPHA)
    assert r.passed, f"{name} with {K} randomisations: film says Σ Var = {film_side[0]:.4g}, " \
                     f"the spread across renders {spread_side[0]:.4g}: {r}"


@pytest.mark.item("ch03.stratification")
def test_per_sample_variance_overstates_a_stratified_error():
    warnings.simplefilter("ignore")
    s = make_sampler("stratified", 16, randomizations=1)
    (film_sum, film_var), (spread, spread_var) = variance_check(s)
    film_se, spread_se = np.sqrt(film_var), np.sqrt(spread_var)
    # the claim is a factor, not a fluctuation: more than 1.5 × with 5 standard errors to spare
    assert film_sum - 5 * film_se > 1.5 * (spread + 5 * spread_se), \
        f"per-sample variance {film_sum:.4g} vs the true {spread:.4g}"


@pytest.mark.slow
@pytest.mark.parametrize("name", ["sobol", "stratified", "orthogonal"])
def test_image_test_stays_calibrated_with_randomisations(name):
    warnings.simplefilter("ignore")
    s = make_sampler(name, 64, randomizations=4)
    rejected, p = rejection_rate(s, trials=100, width=16)
    assert p >= ALPHA, f"{name}: {rejected} of 100 correct pairs rejected at α = 0.01 (binomial p = {p:.3g})"


@pytest.mark.item("ch03.stratification")
@pytest.mark.parametrize("spp", [16, 64, 12])
def test_each_sobol_block_is_a_net_in_every_draw(spp):
    """Sample k of a pixel is in group k div L (L = 2^(⌈log2 N⌉−2)); the L points of a full
    block occupy every dyadic box of area 1/L once, in every 2D draw."""
    s = make_sampler("sobol", spp)
    bits = (spp - 1).bit_length() - 2
    L = 2**bits
    assert s.randomizations == 1 and (s.group_block, s.variance_groups) == (L, -(-spp // L))
    P = 3
    stream = s.stream(np.arange(P * spp), P, seed=7)
    k = np.arange(P * spp) // P
    np.testing.assert_array_equal(stream.group, k // L)
    for _ in range(4):
        u = stream.next_2d()
        for pixel in range(P):
            for g in range(spp // L):
                mine = (stream.pixel == pixel) & (stream.group == g)
                for a in range(bits + 1):
                    box = np.floor(u[0, mine] * 2**a) * 2**(bits - a) + np.floor(u[1, mine] * 2**(bits - a))
                    assert np.unique(box).size == L, f"block {g} of pixel {pixel}: not a net in boxes 2^-{a} x 2^-{bits - a}"


@pytest.mark.item("ch03.stratification")
@pytest.mark.parametrize("spp", BLOCKS)
def test_sobol_block_variance_is_conservative_and_tight(spp):
    warnings.simplefilter("ignore")
    s = make_sampler("sobol", spp)
    assert s.randomizations == 1 and s.variance_groups == 4 and s.honest_variance
    film_side, spread_side = variance_check(s)
    (film_sum, film_var), (spread, spread_var) = film_side, spread_side
    # conservative: not significantly below the spread across renders (one-sided)
    from scipy import stats
    z = (film_sum - spread) / np.sqrt(film_var + spread_var)
    assert stats.norm.cdf(z) >= ALPHA, f"{spp} spp: the block variance {film_sum:.4g} is below " \
                                       f"the spread across renders {spread:.4g} (z = {z:.2f})"
    # tight: under 3× the truth with 5 standard errors to spare (the per-sample variance and
    # blocks of single points are 5–7×)
    assert film_sum - 5 * np.sqrt(film_var) < 3 * (spread + 5 * np.sqrt(spread_var)), \
        f"{spp} spp: the block variance {film_sum:.4g} vs the true {spread:.4g}"


@pytest.mark.item("ch03.stratification")
def test_image_test_stays_calibrated_with_sobols_blocks():
    """100 pairs of correct renders (seeds fixed in advance), image z-test at α_test = 0.1 (a
    larger α than the default so that 100 pairs can see a miscalibration): the number rejected
    is at most Binomial(100, 0.1) (one-sided binomial test), reported with its 95 % interval.
    The same pairs with variance layers a quarter of the film's (an anti-conservative estimate)
    are rejected more often than that: the test can fail."""
    from scipy import stats
    warnings.simplefilter("ignore")
    s = make_sampler("sobol", 64)
    rejected, _ = rejection_rate(s, trials=100, width=16, alpha=0.1, seed=5000)
    test = stats.binomtest(rejected, 100, 0.1, alternative="greater")
    ci = test.proportion_ci(0.95, method="exact")
    assert test.pvalue >= ALPHA, f"{rejected} of 100 correct pairs rejected at α = 0.1 " \
                                 f"(95 % interval {ci.low:.3f}–{ci.high:.3f}, binomial p = {test.pvalue:.3g})"
    under, p_under = rejection_rate(s, trials=100, width=16, alpha=0.1, seed=5000,
                                    variance_scale=0.25)
    assert p_under < ALPHA, f"a quarter of the variance: only {under} of 100 pairs rejected"
