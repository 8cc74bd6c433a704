"""Chapter 5: one bounce of the rendering equation by sampling the hemisphere.

    L_o ≈ L_e + f(ω_o, ω_i) L_i(ω_i) |cos θ_i| / p(ω_i),   ω_i ~ p (uniform or cosine-weighted)

The `hemisphere` integrator is checked against closed forms (a square light over a plane, the
white furnace, a two-sided plane under the sky), against itself with the other strategy, and
against the path tracer with max_depth = 2 (BSDF sampling, the same expectation for diffuse
scenes). Every comparison is a z-test on pixel averages, with the variance of the mean from
the renderer's film, at α = 0.01 Šidák-corrected over all M tests of this file. Renders that
are compared use different seeds, so that the two estimates are independent.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.verify import two_estimate_test, z_test_estimate

from scenes_for_tests import (agree_with_closed_form, agree_with_each_other, cornell_box,
                              failures, furnace_box, furnace_radiance, pixel_average,
                              plane_expected_image, quadrants, square_light_over_plane, summary,
                              twosided_plane_under_sky)

pytestmark = pytest.mark.chapter(5)

STRATEGIES = ("uniform", "cosine")
# the statistical tests of this file: plane (2 strategies × 4 quadrants), furnace (1),
# two-sided plane (1), Cornell box (uniform vs cosine and cosine vs path: 2 × 4 quadrants × 3
# channels), variance comparisons (2 scenes)
M = 2 * 4 + 1 + 1 + 2 * 12 + 2
ALPHA = 0.01
FLOAT32 = 2.0 ** -24


@pytest.fixture(scope="module")
def cornell():
    scene = cornell_box(res=16)
    renders = {s: renderer.render(scene, spp=256, seed=10 + i, integrator="hemisphere", sampling=s)
               for i, s in enumerate(STRATEGIES)}
    renders["path"] = renderer.render(scene, spp=256, seed=20, integrator="path_bsdf", max_depth=2)
    return scene, renders


@pytest.mark.item("ch05.hemisphere-estimator")
@pytest.mark.parametrize("sampling", STRATEGIES)
def test_square_light_over_a_plane_matches_lambert(sampling):
    """L = ρ/π · E on the plane, with E from Lambert's polygon formula (exact for a square),
    averaged over each pixel's footprint; compared on the four quadrants of the image."""
    albedo, radiance = 0.8, 4.0
    scene = square_light_over_plane(albedo, radiance, res=12)
    result = renderer.render(scene, spp=256, seed=3, integrator="hemisphere", sampling=sampling)
    expected = plane_expected_image(scene, albedo, radiance)
    results = agree_with_closed_form(result, expected, quadrants(12, 12), ALPHA, M, channels=(0,))
    print(summary(results))
    assert all(r.passed for r in results), failures(results)


@pytest.mark.item("ch05.hemisphere-estimator")
@pytest.mark.parametrize("sampling", STRATEGIES)
def test_white_furnace_one_bounce(sampling):
    """In the glowing box every direction sees L_e, so one bounce gives L_e (1 + a). With
    cosine sampling f·cos/p = a exactly: zero variance, checked to float32 rounding."""
    a, Le = 0.7, 1.0
    result = renderer.render(furnace_box(a, Le), spp=64, seed=5, integrator="hemisphere",
                             sampling=sampling)
    expected = furnace_radiance(a, Le, 2)
    if sampling == "cosine":
        err = np.abs(result.image - expected).max() / expected
        assert err <= 8 * FLOAT32, f"pixels {result.image.min()}–{result.image.max()} vs {expected}"
    else:
        mean, var = pixel_average(result)
        r = z_test_estimate((mean[0], var[0]), expected, alpha=ALPHA, m=M)
        assert r.passed, r.message


@pytest.mark.item("ch05.hemisphere-estimator")
@pytest.mark.parametrize("sampling", STRATEGIES)
def test_back_of_a_twosided_plane_samples_the_viewers_side(sampling):
    """Seen from below, a two-sided diffuse plane under a constant sky reflects ρ·L_env: the
    sampled directions must lie on the viewer's side of the surface (flipped below it)."""
    albedo, sky = 0.6, 2.0
    result = renderer.render(twosided_plane_under_sky(albedo, sky), spp=64, seed=7,
                             integrator="hemisphere", sampling=sampling)
    expected = albedo * sky
    if sampling == "cosine":
        err = np.abs(result.image - expected).max() / expected
        assert err <= 8 * FLOAT32, f"pixels {result.image.min()}–{result.image.max()} vs ρ·L_env = {expected}"
    else:
        mean, var = pixel_average(result)
        r = z_test_estimate((mean[0], var[0]), expected, alpha=ALPHA, m=M)
        assert r.passed, r.message


@pytest.mark.item("ch05.hemisphere-estimator")
def test_uniform_and_cosine_sampling_agree(cornell):
    """Two densities, one integral: the two estimators have the same expectation."""
    _, renders = cornell
    results = agree_with_each_other(renders["uniform"], renders["cosine"], quadrants(16, 16), ALPHA, M)
    print(summary(results))
    assert all(r.passed for r in results), failures(results)


@pytest.mark.item("ch05.hemisphere-estimator")
def test_hemisphere_agrees_with_path_tracer_at_depth_two(cornell):
    """`path_bsdf` with max_depth = 2 samples the BSDF instead (the same cosine density for diffuse
    surfaces, but with its own code path): the same expectation as hemisphere sampling."""
    _, renders = cornell
    results = agree_with_each_other(renders["cosine"], renders["path"], quadrants(16, 16), ALPHA, M)
    print(summary(results))
    assert all(r.passed for r in results), failures(results)


def per_sample_variance(scene, sampling, seeds, spp=1024):
    """The per-sample variance of the estimator, summed over the colour channels and averaged
    over the pixels, from two independent renders (seeds), with the variance of that number.

    Each render gives per pixel an unbiased estimate v_i of the per-sample variance (the film's
    variance of the mean times spp). With two independent estimates per pixel, (v¹ − v²)²/2
    is an unbiased estimate of Var[v_i], so the average S = Σ (v¹ + v²)/(2P) has the estimated
    variance Σ (v¹ − v²)²/(4P²): the pixels are independent. The per-pixel variances are
    themselves heavy-tailed (rare hits of a small light with a large weight), so each pixel
    gets many samples (1024) for that estimate of their spread to be trustworthy.
    """
    v = [renderer.render(scene, spp=spp, seed=s, integrator="hemisphere", sampling=sampling)
         .variance.astype(float).sum(2).ravel() * spp for s in seeds]
    P = v[0].size
    return (v[0] + v[1]).sum() / (2 * P), ((v[0] - v[1]) ** 2).sum() / (4 * P * P)


@pytest.mark.item("ch05.hemisphere-estimator")
@pytest.mark.parametrize("name", ["plane", "cornell"])
def test_cosine_sampling_has_lower_variance_on_a_diffuse_scene(name):
    """Importance sampling: p ∝ cos θ cancels the cosine of the integrand, so on diffuse
    surfaces lit from above the estimate is less noisy. The per-sample variances of the two
    strategies are compared with a two-sample z-test: it must reject "equal", with uniform
    the noisier."""
    scene = square_light_over_plane(res=12) if name == "plane" else cornell_box(res=16)
    uniform = per_sample_variance(scene, "uniform", (60, 61))
    cosine = per_sample_variance(scene, "cosine", (62, 63))
    r = two_estimate_test(uniform, cosine, alpha=ALPHA, m=M)
    ratio = uniform[0] / cosine[0]
    print(f"{name}: per-sample variance uniform {uniform[0]:.4g}, cosine {cosine[0]:.4g}, "
          f"ratio {ratio:.3f}")
    assert uniform[0] > cosine[0] and not r.passed, (
        f"{name}: cosine sampling is not less noisy than uniform (variance ratio {ratio:.3f}): "
        f"{r.message}")
