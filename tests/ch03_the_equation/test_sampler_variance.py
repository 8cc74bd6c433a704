"""Chapter 3: the variance of a pixel mean when the samples are correlated.

- the film's randomisation estimate is the formula Σ_r (m_r − m̄)² / (K (K − 1)) (exact numbers);
- over many independent renders of a test image, the film's estimated variance of each pixel
  mean agrees with the spread of the means across renders, for independent samples (per-sample
  variance) and for correlated samplers with K randomisations; for a stratified sampler the
  per-sample variance does not (it overstates the error several times): the reason for K;
- (slow) the image z-test stays calibrated: over 100 pairs of independent renders a correct pair
  is rejected no more often than α (binomial test).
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
ALPHA = sidak(0.01, len(HONEST) + 3)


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
