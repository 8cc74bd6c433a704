"""Chapter 7: the path tracer as a loop with a throughput β (the form GPUs and numpy like).

    L = Σ_k β_k L_e(x_k),   β_0 = 1,   β_{k+1} = β_k · f·|cos θ|/p

Checked, as in chapters 5 and 6, in the white furnace (closed box of albedo a emitting L_e
inward: L = L_e (1 − a^k)/(1 − a) for k path vertices, L_e/(1 − a) without a limit) and under a
square light over a plane (L = ρ/π·E, Lambert's formula). Without roulette the furnace is exact
per sample (f·cos/p = a for BSDF sampling), so it is checked to float32 rounding, and the path
length is exactly max_depth rays per sample. The other checks are z-tests on pixel averages at
α = 0.01, Šidák-corrected over the M statistical tests of this file.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.verify import z_test_estimate

from scenes_for_tests import (agree_with_closed_form, facing_emitter, failures, furnace_box,
                              furnace_radiance, mirror_to_emitter, pixel_average,
                              plane_expected_image, quadrants, square_light_over_plane, summary)

pytestmark = pytest.mark.chapter(7)

DEPTHS = (1, 2, 3, 5, 8, 20)
ALBEDO = np.array([0.8, 0.5, 0.3])
RADIANCE = np.array([1.0, 2.0, 0.5])
RR_MODES = ("mitsuba", "seed")
# statistical tests: the unlimited furnace (2 modes × 3 channels), the plane (4 quadrants)
M = len(RR_MODES) * 3 + 4
ALPHA = 0.01
FLOAT32 = 2.0 ** -24


@pytest.mark.item("ch07.iterative-path")
@pytest.mark.parametrize("max_depth", DEPTHS)
def test_white_furnace_truncated_series(max_depth):
    """Each vertex adds its L_e once, weighted by the throughput so far; the loop stops after
    max_depth vertices, having traced exactly max_depth rays per camera sample."""
    result = renderer.render(furnace_box(ALBEDO, RADIANCE), spp=16, seed=max_depth, integrator="path_bsdf",
                             max_depth=max_depth, rr="none")
    expected = furnace_radiance(ALBEDO, RADIANCE, max_depth)
    err = (np.abs(result.image.astype(float) - expected) / expected).max()
    assert err <= 2 * (max_depth + 1) * FLOAT32, (
        f"max_depth {max_depth}: pixel {result.image[0, 0]} vs L_e (1 − a^k)/(1 − a) = {expected} "
        f"(k − 1 vertices: {furnace_radiance(ALBEDO, RADIANCE, max_depth - 1)}, "
        f"k + 1: {furnace_radiance(ALBEDO, RADIANCE, max_depth + 1)})")
    rays = result.stats["rays"] / result.stats["samples"]
    assert rays == max_depth, f"{rays} rays per sample for max_depth {max_depth}"


@pytest.mark.item("ch07.iterative-path")
@pytest.mark.parametrize("rr", RR_MODES)
def test_white_furnace_with_roulette_converges_to_the_infinite_series(rr):
    """No depth limit, Russian roulette from the fifth vertex (Mitsuba's default): every
    channel converges to L_e/(1 − a). The throughput's largest channel sets q for all three."""
    result = renderer.render(furnace_box(ALBEDO, RADIANCE, res=16), spp=64, seed=30 + RR_MODES.index(rr),
                             integrator="path_bsdf", max_depth=-1, rr=rr)
    mean, var = pixel_average(result)
    expected = furnace_radiance(ALBEDO, RADIANCE, -1)
    results = [z_test_estimate((mean[c], var[c]), expected[c], alpha=ALPHA, m=M) for c in range(3)]
    for c, r in zip("RGB", results):
        print(f"furnace with rr {rr}, channel {c}: {r.message}")
    print(f"  {result.stats['rays'] / result.stats['samples']:.3f} rays per sample")
    print(summary(results))
    assert all(r.passed for r in results), failures(results)


@pytest.mark.item("ch07.iterative-path")
def test_square_light_over_a_plane_matches_lambert():
    albedo, radiance = 0.8, 4.0
    scene = square_light_over_plane(albedo, radiance, res=12)
    result = renderer.render(scene, spp=256, seed=33, integrator="path_bsdf")
    results = agree_with_closed_form(result, plane_expected_image(scene, albedo, radiance),
                                     quadrants(12, 12), ALPHA, M, channels=(0,))
    print(summary(results))
    assert all(r.passed for r in results), failures(results)


@pytest.mark.item("ch07.iterative-path")
@pytest.mark.item("ch07.environment")
def test_hide_emitters_hides_only_what_the_camera_sees_directly():
    """hide_emitters blacks out an emitter in front of the camera, but light that reaches
    the camera by a bounce (here through a mirror) still counts."""
    hidden = renderer.render(facing_emitter(2.0), spp=4, seed=34, integrator="path_bsdf", hide_emitters=True)
    assert np.all(hidden.image == 0), f"a directly visible emitter shows {hidden.image.max()}"
    seen = renderer.render(mirror_to_emitter(3.0), spp=4, seed=35, integrator="path_bsdf", hide_emitters=True)
    assert np.abs(seen.image - 3.0).max() <= 4 * FLOAT32 * 3.0, \
        f"the emitter seen in a mirror shows {seen.image.min()}–{seen.image.max()} vs L_e = 3"
