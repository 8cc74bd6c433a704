"""Chapter 5: the rendering equation as a recursive function.

    trace(x, ω_o) = L_e(x, ω_o) + f·|cos θ_i|/p · trace(x', −ω_i),   stopped at max_depth

Mitsuba counts `max_depth` in path vertices: 1 is the emitters the camera sees, 2 adds direct
light, k adds light that bounced k − 1 times. In the white furnace (a closed box, albedo a,
every face emitting L_e toward the inside) every path keeps hitting walls, and vertex j adds
a^(j−1)·L_e, so L = L_e (1 − a^k)/(1 − a). With BSDF (cosine) sampling of a Lambertian wall
f·cos/p = a exactly, so every sample is that number: zero variance, and the image is checked
to float32 rounding (about one rounding per multiply and add, 2k of them). Other checks are
z-tests on pixel averages at α = 0.01, Šidák-corrected over the M statistical tests here.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.verify import z_test_estimate

from scenes_for_tests import (agree_with_closed_form, agree_with_each_other, cornell_box,
                              failures, furnace_box, furnace_radiance, pixel_average,
                              plane_expected_image, quadrants, square_light_over_plane, summary)

pytestmark = pytest.mark.chapter(5)

DEPTHS = (1, 2, 3, 5, 8)
UNIFORM_DEPTHS = (2, 4)
# statistical tests: furnace with uniform sampling (2), plane (4 quadrants), recursive vs
# iterative on the Cornell box (4 quadrants × 3 channels)
M = len(UNIFORM_DEPTHS) + 4 + 12
ALPHA = 0.01
FLOAT32 = 2.0 ** -24


@pytest.mark.item("ch05.recursive-path")
@pytest.mark.parametrize("sampling", ["bsdf", "cosine"])
@pytest.mark.parametrize("max_depth", DEPTHS)
def test_white_furnace_truncated_series(max_depth, sampling):
    a, Le = 0.7, 1.0
    result = renderer.render(furnace_box(a, Le), spp=16, seed=max_depth, integrator="path_recursive",
                             max_depth=max_depth, rr="none", sampling=sampling)
    expected = furnace_radiance(a, Le, max_depth)
    err = np.abs(result.image.astype(float) - expected).max() / expected
    assert err <= 2 * (max_depth + 1) * FLOAT32, (
        f"max_depth {max_depth}: pixels {result.image.min():.7g}–{result.image.max():.7g} vs "
        f"L_e (1 − a^k)/(1 − a) = {expected:.7g} (a = {a}); "
        f"k − 1 bounces give {furnace_radiance(a, Le, max_depth - 1):.7g}, "
        f"k + 1 give {furnace_radiance(a, Le, max_depth + 1):.7g}")


@pytest.mark.item("ch05.recursive-path")
@pytest.mark.parametrize("max_depth", UNIFORM_DEPTHS)
def test_white_furnace_with_uniform_sampling(max_depth):
    """Uniform hemisphere sampling is noisy (f·cos/p = 2a cos θ) but has the same mean."""
    a, Le = 0.7, 1.0
    result = renderer.render(furnace_box(a, Le, res=16), spp=64, seed=40 + max_depth,
                             integrator="path_recursive", max_depth=max_depth, rr="none",
                             sampling="uniform")
    mean, var = pixel_average(result)
    r = z_test_estimate((mean[0], var[0]), furnace_radiance(a, Le, max_depth), alpha=ALPHA, m=M)
    assert r.passed, f"max_depth {max_depth}: {r.message}"


@pytest.mark.item("ch05.recursive-path")
def test_direct_light_on_a_plane_matches_lambert():
    """max_depth = 2 under a square light: L = ρ/π · E (Lambert's polygon formula)."""
    albedo, radiance = 0.8, 4.0
    scene = square_light_over_plane(albedo, radiance, res=12)
    result = renderer.render(scene, spp=256, seed=44, integrator="path_recursive", max_depth=2)
    results = agree_with_closed_form(result, plane_expected_image(scene, albedo, radiance),
                                     quadrants(12, 12), ALPHA, M, channels=(0,))
    print(summary(results))
    assert all(r.passed for r in results), failures(results)


@pytest.mark.item("ch05.recursive-path")
def test_recursive_and_iterative_path_tracers_agree():
    """The same estimator written twice: recursion (this chapter) and the loop with a
    throughput (chapter 7). Independent seeds; up to 6 vertices, no Russian roulette."""
    scene = cornell_box(res=16)
    recursive = renderer.render(scene, spp=256, seed=50, integrator="path_recursive",
                                max_depth=6, rr="none")
    iterative = renderer.render(scene, spp=256, seed=51, integrator="path_bsdf", max_depth=6, rr="none")
    results = agree_with_each_other(recursive, iterative, quadrants(16, 16), ALPHA, M)
    print(summary(results))
    assert all(r.passed for r in results), failures(results)
